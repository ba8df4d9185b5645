"""Many Otters advanced together: one MjModel with N hulls, loads as numpy arrays.

The same interface as :class:`mjship.vessels.cybership.fleet.BatchPlant` (what
:func:`mjship.core.batch_sim.simulate_batch` drives), for a hull whose centre of gravity
is *off* its yaw axis (the Otter's lies 0.1375 m forward of CO).  There MuJoCo's
joint-space mass matrix depends on the heading and the bias force does not vanish,
so ``qfrc_applied = diag(M) qacc`` does not hold.  For one body on slide x, slide y
and a yaw hinge, with the centre of gravity at ``rho = R(psi) [x_g, y_g]`` from the
joint origin, the generalised force that produces ``qacc = (x_dd, y_dd, alpha)`` is
(Newton-Euler at the CG, moments about the joint axis)::

    a_cg = (x_dd - alpha rho_y - r^2 rho_x,  y_dd + alpha rho_x - r^2 rho_y)
    Q_x, Q_y = m a_cg
    Q_psi = I_zz alpha + m (rho_x a_cg,y - rho_y a_cg,x)

which is what ``mj_inverse`` returns for these joints (the tests compare the two).
"""

from __future__ import annotations

import mujoco
import numpy as np

from mjship.core.fleet import PlanarFleet, fleet_model
from mjship.core.planar import planar_qacc
from mjship.vessels.otter.dynamics import OtterDynamics
from mjship.vessels.otter.params import MJCF, OtterParams


class OtterBatchPlant(PlanarFleet):
    """N Otters of one fleet MjModel, each obeying :class:`OtterDynamics` (the same data).

    Parameters
    ----------
    n : number of hulls.
    timestep : physics timestep [s].
    params : the Otter's data (Fossen's if None).
    """

    def __init__(self, n: int, *, timestep: float, params: OtterParams | None = None):
        self.n = int(n)
        self.dynamics = OtterDynamics(params)
        p = self.dynamics.params
        self.model = fleet_model(self.n, timestep=timestep, source=MJCF)
        self.data = mujoco.MjData(self.model)
        self.ctrl_lo = np.array([p.thrust_min, p.thrust_min])
        self.ctrl_hi = np.array([p.thrust_max, p.thrust_max])
        self.limits = np.maximum(np.abs(self.ctrl_lo), np.abs(self.ctrl_hi))
        body = self.model.body_mass > 0
        self._m = float(self.model.body_mass[body][0])
        self._cg = self.model.body_ipos[body][0, :2].copy()  # (x_g, y_g) in the body frame [m]
        # I_zz about the CG along body z (the hinge axis), from the fleet model itself: its MJCF
        # is re-printed with rounded principal inertias, and the force must fit *this* model.
        rot = np.empty(9)
        mujoco.mju_quat2Mat(rot, self.model.body_iquat[body][0])
        self._izz = float(rot.reshape(3, 3)[2] ** 2 @ self.model.body_inertia[body][0])
        self.qpos = self.data.qpos.reshape(self.n, 3)
        self.qvel = self.data.qvel.reshape(self.n, 3)
        self.qfrc = self.data.qfrc_applied.reshape(self.n, 3)

    def take(self, indices) -> "OtterBatchPlant":
        """A smaller fleet of hulls ``indices`` in their current state."""
        plant = OtterBatchPlant(
            len(np.atleast_1d(indices)), timestep=self.model.opt.timestep, params=self.dynamics.params
        )
        return self._continue_in(plant, indices)

    def actuator_force(self, command: np.ndarray) -> np.ndarray:
        """Thrust commands ``(n, 2)`` clamped to the propellers' limits, as MuJoCo applies them."""
        return np.minimum(np.maximum(command, self.ctrl_lo), self.ctrl_hi)

    def model_qacc(self, force: np.ndarray, tau_env=None) -> np.ndarray:
        """``qacc*`` of every hull, ``(n, 3)``, for thrusts ``force`` ``(n, 2)``."""
        q, qvel, dyn = self.qpos, self.qvel, self.dynamics
        nu = dyn.nu_from_qvel(q, qvel)
        nu_dot = dyn.nu_dot(q, nu, dyn.tau_from_actuators(force, q, nu), tau_env)
        c, s = np.cos(q[:, 2]), np.sin(q[:, 2])
        return np.stack(
            planar_qacc(c, s, qvel[:, 0], qvel[:, 1], qvel[:, 2], nu_dot[:, 0], nu_dot[:, 1], nu_dot[:, 2]), axis=-1
        )

    def generalised_force(self, qacc: np.ndarray) -> np.ndarray:
        """The joint forces ``(n, 3)`` that give every hull ``qacc`` (see the module doc)."""
        psi, r = self.qpos[:, 2], self.qvel[:, 2]
        c, s = np.cos(psi), np.sin(psi)
        rho_x = c * self._cg[0] - s * self._cg[1]
        rho_y = s * self._cg[0] + c * self._cg[1]
        alpha = qacc[:, 2]
        ax = qacc[:, 0] - alpha * rho_y - r * r * rho_x
        ay = qacc[:, 1] + alpha * rho_x - r * r * rho_y
        m = self._m
        return np.stack([m * ax, m * ay, self._izz * alpha + m * (rho_x * ay - rho_y * ax)], axis=-1)

    def step(self, qacc: np.ndarray) -> None:
        """Apply the generalised force of ``qacc`` and advance one physics step."""
        self.qfrc[:] = self.generalised_force(qacc)
        mujoco.mj_step(self.model, self.data)
