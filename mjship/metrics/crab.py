"""The heading a hull without a sway actuator must hold to follow a path exactly (its zero dynamics).

Paper B's CyberShip (eq. 1, ``M = diag(m11, m22, m33)``) has surge thrust and a yaw moment but no
sway force.  When it follows a planar path ``p(t)`` exactly, its heading is not free: with the
world-frame current ``V_c`` (constant and irrotational, as the plant assumes) the velocity through
the water is ``w = p_dot - V_c``, its body components are

    u_r = cos(psi) w_x + sin(psi) w_y,      v_r = -sin(psi) w_x + cos(psi) w_y,

and ``v_r_dot = -r u_r + a_perp`` with ``a_perp = -sin(psi) p_ddot_x + cos(psi) p_ddot_y``.
Putting that into the sway row ``m22 v_r_dot = -m11 u_r r - d22(v_r) v_r + Y`` leaves one
first-order equation for the heading:

    psi_dot = r = (Y(t, psi) - d22(v_r) v_r - m22 a_perp) / ((m11 - m22) u_r).

Linearised about ``v_r = 0`` it is ``psi_dot ~ d22 / (m11 - m22) (psi - chi_w)``: with
``m22 > m11`` (paper B: 35.2 > 19 kg) the heading is drawn to one solution with the time constant
``(m22 - m11) / d22`` (1.6 s for Lefeber's damping), so every controller that keeps the hull on the
path, bow first, ends up with this heading whatever it does with its yaw moment.  In a current and
under side loads (wind, wave drift) it is not the path tangent: the hull crabs.  That is the floor
of any heading error measured against the tangent.

:func:`path_following_heading` integrates this equation with :func:`scipy.integrate.solve_ivp`
on the exact path and the low-frequency part of the run's own loads (``load.low_frequency()``:
current, wind with its gusts, the waves' mean drift), evaluated on the path with the candidate
heading (mjship's loads read the pose and ``u, v``, not ``r``).  The first-order wave force is left
out: it moves the hull at wave frequency about this low-frequency motion (millimetres on the
CyberShip) and no controller should follow it.
"""

from __future__ import annotations

import math
from typing import Protocol

import numpy as np
from scipy.integrate import solve_ivp


class SurgeSwayParams(Protocol):
    """What the heading of a sway-free hull needs of paper B's model (the CyberShip's ``PlanarShipParams``):
    surge and sway masses, linear and quadratic sway damping."""

    m11: float
    m22: float
    d22: float
    d22q: float


def _current(load, t, q):
    if load is None or not getattr(load, "has_current", False):
        return 0.0, 0.0
    vc = load.current(t, q)
    return (0.0, 0.0) if vc is None else (float(vc[0]), float(vc[1]))


def _rate(params: SurgeSwayParams, reference, load, t: float, psi: float) -> float:
    p = np.asarray(reference.position(t), float)
    pd = np.asarray(reference.velocity(t), float)
    pdd = np.asarray(reference.acceleration(t), float)
    c, s = math.cos(psi), math.sin(psi)
    q = (float(p[0]), float(p[1]), psi)
    vcx, vcy = _current(load, t, q)
    wx, wy = float(pd[0]) - vcx, float(pd[1]) - vcy
    ur, vr = c * wx + s * wy, -s * wx + c * wy
    if not ur > 0.0:
        raise ValueError(
            f"the surge speed through the water reaches zero at t = {t:.6g} s: no bow-first heading follows this path"
        )
    a_perp = -s * float(pdd[0]) + c * float(pdd[1])
    side = 0.0
    if load is not None:
        nu = (c * float(pd[0]) + s * float(pd[1]), -s * float(pd[0]) + c * float(pd[1]), 0.0)
        tau = load(t, q, nu)
        if tau is not None:
            side = float(tau[1])
    damping = params.d22 + params.d22q * abs(vr)
    return (side - damping * vr - params.m22 * a_perp) / ((params.m11 - params.m22) * ur)


def water_course(reference, t, load=None) -> np.ndarray:
    """Direction of the velocity through the water, ``atan2(p_dot - V_c)`` [rad], at the times ``t``
    (the steady heading of a sway-free hull on a straight leg in a current, with no side load)."""
    t = np.atleast_1d(np.asarray(t, float))
    out = np.empty_like(t)
    for i, ti in enumerate(t):
        p, pd = np.asarray(reference.position(ti), float), np.asarray(reference.velocity(ti), float)
        vcx, vcy = _current(load, float(ti), (float(p[0]), float(p[1]), 0.0))
        out[i] = math.atan2(float(pd[1]) - vcy, float(pd[0]) - vcx)
    return out


def path_following_heading(
    params: SurgeSwayParams,
    reference,
    t,
    *,
    load=None,
    psi0: float | None = None,
    max_step: float = 0.1,
    rtol: float = 1e-8,
    atol: float = 1e-10,
) -> np.ndarray:
    """The heading [rad] (unwrapped) of a hull with paper B's model that follows ``reference``
    exactly, bow first, under the low-frequency part of ``load``, at the times ``t`` (increasing,
    from ``t[0]``).

    ``psi0`` is the heading at ``t[0]`` (default: the direction through the water there); the
    difference decays with the time constant ``(m22 - m11) / d22``.  ``max_step`` [s] resolves
    gusts (keep it below their shortest period).  Raises ``ValueError`` if the hull
    has ``m11 >= m22`` (its zero dynamics are not attracting) or if the surge speed through the
    water reaches zero on the way (the heading is not defined there).
    """
    t = np.asarray(t, float)
    if t.ndim != 1 or t.size == 0 or np.any(np.diff(t) < 0):
        raise ValueError("t must be a non-empty increasing 1-D array of times [s]")
    if not params.m22 > params.m11:
        raise ValueError(f"{params.name}: m22 = {params.m22} kg is not above m11 = {params.m11} kg")
    if load is not None and hasattr(load, "low_frequency"):
        load = load.low_frequency()  # a plain callable load is taken whole
    if psi0 is None:
        psi0 = float(water_course(reference, t[:1], load)[0])

    def rhs(ti, y):
        return [_rate(params, reference, load, float(ti), float(y[0]))]

    if t.size == 1:
        return np.array([psi0])
    sol = solve_ivp(
        rhs, (float(t[0]), float(t[-1])), [psi0], t_eval=t, max_step=max_step, rtol=rtol, atol=atol, method="DOP853"
    )
    if not sol.success or not np.all(np.isfinite(sol.y)):
        raise ValueError(f"the path-following heading could not be integrated: {sol.message}")
    return sol.y[0]
