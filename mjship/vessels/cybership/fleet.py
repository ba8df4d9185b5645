"""Many hulls advanced together: one MjModel with N bodies, loads as numpy arrays.

The fleet model
---------------
:func:`fleet_model` builds one MjModel holding N copies of the CyberShip hull
(read from ``models_xml/cybership/cybership.xml``), each on its own slide-x,
slide-y and yaw-hinge joints, named ``v{i}/x`` etc.  Only what the physics needs
is kept: the inertial and the joints; visual geoms, meshes, keyframes, the ``cg``
site and the two site actuators are dropped, and the engine stages these bare
hulls have nothing for are off (:data:`mjship.core.fleet.LEAN_DISABLED`).  The site actuators are what
make a many-hull model slow (``mj_transmission`` forms a dense Jacobian per
actuator, O(nu * nv): 8 ms a step for 1000 hulls instead of ~0.1 ms), so in
the fleet the actuator forces enter through the hydrodynamic model instead.

How the loads get in
--------------------
As in :mod:`mjship.core.vessel`, every physics step the model's joint
accelerations ``qacc*`` (rigid body plus added mass, Coriolis, damping,
actuator forces clamped to their ``ctrlrange``, environmental loads) are
computed, here for all hulls at once in numpy, and MuJoCo is made to produce
them.  For these joints, with the centre of mass on the yaw axis, the hull's
MuJoCo mass matrix is constant and diagonal, ``diag(m, m, Izz)``, and the bias
force vanishes, so ``qfrc_applied = diag(M) qacc*`` is what ``mj_inverse``
returns; :func:`check_mass_matrix` verifies it at construction and the tests
compare it with ``mj_inverse`` on the whole fleet.  Each hull's step then
matches :func:`mjship.core.simulate.simulate` on the single-hull plant to the last
ulps (the two paths round ``M qacc*`` and its solve differently, and the
batched controller uses numpy's ``arctan2``); a closed loop that saturates can
amplify that rounding over a long run (400 s: up to 4e-4 m measured).  Within
the fleet a hull's trajectory does not depend on the others, bit for bit.
"""

from __future__ import annotations

import dataclasses
import functools

import mujoco
import numpy as np

from mjship.core.fleet import PlanarFleet
from mjship.core.fleet import fleet_model as _fleet_model
from mjship.core.planar import planar_qacc
from mjship.core.simulate import load_model, model_path
from mjship.vessels.cybership.dynamics import PlanarShip
from mjship.vessels.cybership.params import PlanarShipParams

HULL_FILE = "cybership/cybership.xml"


def fleet_model(n: int, *, timestep: float, source: str = HULL_FILE) -> mujoco.MjModel:
    """:func:`mjship.core.fleet.fleet_model` of the CyberShip hull (``source``), lean (no sites,
    the engine stages the bare hull has nothing for off: :data:`mjship.core.fleet.LEAN_DISABLED`)."""
    return _fleet_model(n, timestep=timestep, source=source, lean=True)


_PARAM_FIELDS = ("m11", "m22", "m33", "d11", "d22", "d33", "d11q", "d22q", "d33q")


def check_mass_matrix(model: mujoco.MjModel, data: mujoco.MjData, n: int) -> np.ndarray:
    """The constant diagonal of each hull's mass matrix, shape ``(n, 3)``.

    Raises ``ValueError`` unless the full mass matrix is diagonal (checked in
    the current configuration) and every hull's centre of mass lies on its yaw
    axis (which makes it constant).
    """
    if np.any(model.body_ipos[1:, :2] != 0.0):
        raise ValueError("every hull's centre of mass must lie on its yaw axis")
    mujoco.mj_forward(model, data)
    diag = np.empty(model.nv)
    mujoco.mj_mulM(model, data, diag, np.ones(model.nv))  # row sums = the diagonal if M is diagonal
    probe = np.random.default_rng(0).uniform(0.5, 2.0, model.nv)
    product = np.empty(model.nv)
    mujoco.mj_mulM(model, data, product, probe)
    if not np.allclose(product, diag * probe, rtol=1e-14, atol=0.0):
        raise ValueError("the fleet's mass matrix is not diagonal")
    return diag.reshape(n, 3)


@dataclasses.dataclass(frozen=True)
class BatchParams:
    """Hydrodynamic coefficients of N hulls: each attribute an ``(n,)`` array.

    Same fields and units as :class:`~mjship.vessels.cybership.params.PlanarShipParams`.
    """

    m11: np.ndarray
    m22: np.ndarray
    m33: np.ndarray
    d11: np.ndarray
    d22: np.ndarray
    d33: np.ndarray
    d11q: np.ndarray
    d22q: np.ndarray
    d33q: np.ndarray

    def take(self, indices) -> "BatchParams":
        return BatchParams(**{f: getattr(self, f)[indices] for f in _PARAM_FIELDS})

    @classmethod
    def stack(cls, params: list[PlanarShipParams]) -> "BatchParams":
        return cls(**{f: np.array([getattr(p, f) for p in params], float) for f in _PARAM_FIELDS})

    def __len__(self) -> int:
        return len(self.m11)


class BatchPlant(PlanarFleet):
    """N hulls of one fleet MjModel, each obeying paper B eq. 1 with its own coefficients.

    Parameters
    ----------
    params : per-hull coefficients (``BatchParams`` or a list of ``PlanarShipParams``).
    timestep : physics timestep [s].
    limits : (2,) actuator limits ``(Tu_max [N], Tr_max [N m])``; default: the
        ``ctrlrange`` of the single-hull model's actuators.
    """

    def __init__(self, params, *, timestep: float, limits=None):
        if not isinstance(params, BatchParams):
            params = BatchParams.stack(list(params))
        self.n = len(params)
        self.params = params
        self.dynamics = PlanarShip(params)  # its component methods broadcast over arrays
        self.model = fleet_model(self.n, timestep=timestep)
        self.data = mujoco.MjData(self.model)
        self.mass = check_mass_matrix(self.model, self.data, self.n)
        lo, hi = single_hull_ctrlrange() if limits is None else (-np.asarray(limits, float), np.asarray(limits, float))
        self.ctrl_lo, self.ctrl_hi = np.asarray(lo, float), np.asarray(hi, float)
        self.limits = np.maximum(np.abs(self.ctrl_lo), np.abs(self.ctrl_hi))
        # (n, 3) views of the fleet's joint arrays: hull i owns rows i.
        self.qpos = self.data.qpos.reshape(self.n, 3)
        self.qvel = self.data.qvel.reshape(self.n, 3)
        self.qfrc = self.data.qfrc_applied.reshape(self.n, 3)
        self._qacc = np.empty((self.n, 3))
        self._linear = not any(np.any(getattr(params, f)) for f in ("d11q", "d22q", "d33q"))
        self._minus_m11, self._m11_minus_m22 = -params.m11, params.m11 - params.m22

    def take(self, indices) -> "BatchPlant":
        """A smaller fleet of hulls ``indices``, in their current state (used to drop diverged samples).

        The state of a hull here is ``qpos``, ``qvel`` and the time (no
        actuators, contacts or warm-starts), so the copy continues exactly as
        the hulls would have in this fleet.
        """
        plant = BatchPlant(self.params.take(indices), timestep=self.model.opt.timestep, limits=None)
        plant.ctrl_lo, plant.ctrl_hi, plant.limits = self.ctrl_lo, self.ctrl_hi, self.limits
        return self._continue_in(plant, indices)

    def model_qacc(self, force: np.ndarray, tau_env=None) -> np.ndarray:
        """``qacc*`` of every hull, ``(n, 3)``, for actuator forces ``force`` ``(n, 2)``.

        The same operations, in the same order, as
        :meth:`mjship.vessels.cybership.dynamics.PlanarShip.qacc_from_state` on one hull, so each
        row equals the single-hull answer bit for bit.
        """
        q, qvel = self.qpos, self.qvel
        c, s = np.cos(q[:, 2]), np.sin(q[:, 2])
        xd, yd, r = qvel[:, 0], qvel[:, 1], qvel[:, 2]
        u, v = c * xd + s * yd, -s * xd + c * yd
        env = (0.0, 0.0, 0.0) if tau_env is None else (tau_env[:, 0], tau_env[:, 1], tau_env[:, 2])
        nu_dot = self._linear_nu_dot if self._linear else self.dynamics._nu_dot
        ud, vd, rd = nu_dot(u, v, r, force[:, 0], force[:, 1], *env)
        out = self._qacc
        out[:, 0], out[:, 1], out[:, 2] = planar_qacc(c, s, xd, yd, r, ud, vd, rd)
        return out

    def _linear_nu_dot(self, u, v, r, tu, tr, fu, fv, fr):
        """:meth:`PlanarShip._nu_dot` without quadratic damping: ``dii + 0 |w| == dii`` exactly."""
        p = self.params
        u_dot = (p.m22 * v * r - p.d11 * u + tu + fu) / p.m11
        v_dot = (self._minus_m11 * u * r - p.d22 * v + fv) / p.m22
        r_dot = (self._m11_minus_m22 * u * v - p.d33 * r + tr + fr) / p.m33
        return u_dot, v_dot, r_dot

    def actuator_force(self, command: np.ndarray) -> np.ndarray:
        """Commands ``(n, 2)`` clamped to the actuators' ``ctrlrange``, as MuJoCo applies them."""
        return np.minimum(np.maximum(command, self.ctrl_lo), self.ctrl_hi)

    def step(self, qacc: np.ndarray) -> None:
        """Apply ``qfrc_applied = diag(M) qacc`` and advance one physics step."""
        np.multiply(self.mass, qacc, out=self.qfrc)
        mujoco.mj_step(self.model, self.data)


@functools.lru_cache(maxsize=1)
def single_hull_ctrlrange() -> tuple[np.ndarray, np.ndarray]:
    """``(lo, hi)`` of the hull's MJCF actuators ``(surge, yaw_moment)`` (+-inf if unlimited)."""
    model = load_model(model_path(HULL_FILE), plugin=False)
    ids = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, name) for name in PlanarShip.actuators]
    limited = model.actuator_ctrllimited[ids].astype(bool)
    lo = np.where(limited, model.actuator_ctrlrange[ids, 0], -np.inf)
    hi = np.where(limited, model.actuator_ctrlrange[ids, 1], np.inf)
    return lo, hi
