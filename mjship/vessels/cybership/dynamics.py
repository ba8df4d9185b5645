"""The CyberShip's equations of motion (paper B eq. 1), independent of MuJoCo."""

from __future__ import annotations

import math

import numpy as np

from mjship.core.dynamics import Actuator, RenderHints
from mjship.core.planar import PlanarHull, planar_qacc
from mjship.vessels.cybership.params import PlanarShipParams


class PlanarShip(PlanarHull):
    """Paper B eq. 1: ``q = [x, y, psi]``, ``nu = [u, v, r]``, inputs ``(Tu, Tr)``.

    ``x_dot = u cos psi - v sin psi``, ``y_dot = u sin psi + v cos psi``,
    ``psi_dot = r`` and

    ``m11 u_dot = m22 v r - d11 u + Tu``,
    ``m22 v_dot = -m11 u r - d22 v``,
    ``m33 r_dot = (m11 - m22) u v - d33 r + Tr``,

    with optional quadratic damping ``dii_q |w| w`` added to ``dii w``.

    **Current.**  With a body-frame current ``nu_c = [u_c, v_c, 0]`` Fossen's
    form (2021, eq. 10.138) is
    ``M_RB nu_dot + C_RB(nu) nu + M_A nu_r_dot + C_A(nu_r) nu_r + D(nu_r) nu_r = tau``,
    ``nu_r = nu - nu_c``.  For a current that is constant and irrotational in
    the world frame, ``nu_c_dot = [r v_c, -r u_c, 0]`` and the rigid-body terms
    satisfy ``M_RB nu_dot + C_RB(nu) nu = M_RB nu_r_dot + C_RB(nu_r) nu_r``
    (the property Fossen states for such currents; verified term by term
    in the test below), so the rigid/added split cancels and the model is
    paper B's eq. 1 on ``nu_r`` plus ``nu_c_dot``::

        u_dot = (m22 v_r r - d11 u_r + Tu + X) / m11 + r v_c
        v_dot = (-m11 u_r r - d22 v_r + Y) / m22 - r u_c
        r_dot = ((m11 - m22) u_r v_r - d33 r + Tr + N) / m33

    (``tests/test_environment_current.py`` checks this against the explicit
    Fossen form with ``M_RB`` from the MJCF body.)  A slowly varying current's
    world-frame acceleration is neglected, as in Fossen's treatment.
    """

    #: Paper B's generalised thrusts at the centre of gravity (the MJCF's ``surge`` and ``yaw_moment``).
    actuator_info = {
        "surge": Actuator("N", "surge force Tu"),
        "yaw_moment": Actuator("N m", "yaw moment Tr"),
    }
    actuators = tuple(actuator_info)
    render_hints = RenderHints(propeller_geoms=("propeller_port", "propeller_starboard"))
    supports_current = True
    native_hull = "mjship.vessels.cybership.native"

    def __init__(self, params: PlanarShipParams):
        self.params = params

    def tau_from_actuators(self, force, q, nu):
        force = np.asarray(force, float)
        zero = np.zeros_like(force[..., 0])
        return np.stack([force[..., 0], zero, force[..., 1]], axis=-1)

    def nu_dot(self, q, nu, tau, tau_env=None, nu_c=None):
        nu, tau = np.asarray(nu, float), np.asarray(tau, float)
        env = (0.0, 0.0, 0.0) if tau_env is None else np.moveaxis(np.asarray(tau_env, float), -1, 0)
        if nu_c is None:
            return np.stack(self._nu_dot(nu[..., 0], nu[..., 1], nu[..., 2], tau[..., 0], tau[..., 2], *env), axis=-1)
        nu_c = np.asarray(nu_c, float)
        return np.stack(
            self._nu_dot(
                nu[..., 0], nu[..., 1], nu[..., 2], tau[..., 0], tau[..., 2], *env, nu_c[..., 0], nu_c[..., 1]
            ),
            axis=-1,
        )

    def _nu_dot(self, u, v, r, tu, tr, fu, fv, fr, uc=0.0, vc=0.0):
        """Paper B eq. 1 on ``nu_r = nu - nu_c``, plus ``nu_c_dot`` (floats or arrays alike)."""
        p = self.params
        ur, vr = u - uc, v - vc
        u_dot = (p.m22 * vr * r - (p.d11 + p.d11q * abs(ur)) * ur + tu + fu) / p.m11 + r * vc
        v_dot = (-p.m11 * ur * r - (p.d22 + p.d22q * abs(vr)) * vr + fv) / p.m22 - r * uc
        r_dot = ((p.m11 - p.m22) * ur * vr - (p.d33 + p.d33q * abs(r)) * r + tr + fr) / p.m33
        return u_dot, v_dot, r_dot

    def qacc_from_state(self, q, qvel, force, tau_env=None, current=None):
        """Fused ``qacc`` for one hull, on Python floats (the single-vessel hot path).

        ``current`` is the world-frame current ``[Vx, Vy]`` [m/s] or ``None``.
        """
        c, s = math.cos(q[2]), math.sin(q[2])
        xd, yd, r = float(qvel[0]), float(qvel[1]), float(qvel[2])
        u, v = c * xd + s * yd, -s * xd + c * yd
        env = (0.0, 0.0, 0.0) if tau_env is None else tau_env
        if current is None:
            ud, vd, rd = self._nu_dot(u, v, r, float(force[0]), float(force[1]), *env)
        else:
            vx, vy = float(current[0]), float(current[1])
            ud, vd, rd = self._nu_dot(
                u, v, r, float(force[0]), float(force[1]), *env, c * vx + s * vy, -s * vx + c * vy
            )
        return planar_qacc(c, s, xd, yd, r, ud, vd, rd)


#: The bow tunnel thruster of ``models_xml/cybership/scene_dp.xml`` (an assumption, not paper B's ship):
#: its lever forward of the centre of gravity [m] and its force limit [N].
BOW_THRUSTER = {"lever": 0.45, "limit": 0.5}


class PlanarShipDP(PlanarShip):
    """:class:`PlanarShip` with a bow tunnel thruster: inputs ``(Tu, Tr, F)``.

    The thruster's sway force ``F`` [N] acts ``lever`` [m] forward of the centre of gravity, so
    ``tau = [Tu, F, Tr + lever F]``: the hull is fully actuated (dynamic positioning), within the
    thruster's limit.  Everything else is paper B's eq. 1 (the sway row gains ``+ F``).
    """

    actuator_info = {
        **PlanarShip.actuator_info,
        "bow_thruster": Actuator("N", "sway force F of the bow tunnel thruster (also a yaw moment lever F)"),
    }
    actuators = tuple(actuator_info)

    def __init__(self, params: PlanarShipParams, *, lever: float = BOW_THRUSTER["lever"]):
        super().__init__(params)
        if not math.isfinite(lever):
            raise ValueError(f"bow thruster lever must be finite, got {lever!r} m")
        self.lever = float(lever)

    def tau_from_actuators(self, force, q, nu):
        force = np.asarray(force, float)
        return np.stack([force[..., 0], force[..., 2], force[..., 1] + self.lever * force[..., 2]], axis=-1)

    def nu_dot(self, q, nu, tau, tau_env=None, nu_c=None):
        # the sway force enters like an environmental sway load: add it to tau_env's Y
        tau = np.asarray(tau, float)
        env = np.zeros_like(tau) if tau_env is None else np.array(tau_env, float)
        env[..., 1] = env[..., 1] + tau[..., 1]
        return super().nu_dot(q, nu, tau, env, nu_c)

    def qacc_from_state(self, q, qvel, force, tau_env=None, current=None):
        tu, tr, f = float(force[0]), float(force[1]), float(force[2])
        x, y, n = (0.0, 0.0, 0.0) if tau_env is None else (float(tau_env[0]), float(tau_env[1]), float(tau_env[2]))
        return super().qacc_from_state(q, qvel, (tu, tr + self.lever * f), (x, y + f, n), current)
