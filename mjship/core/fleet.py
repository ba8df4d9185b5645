"""What every fleet of planar hulls shares: its state.

:class:`PlanarFleet` gives a fleet of hulls on slide-x, slide-y and yaw-hinge joints (``qpos``/``qvel``
as ``(n, 3)`` views, ``dynamics`` a :class:`~mjship.core.planar.PlanarHull`) its reset and measured
state; the fleet itself is :class:`mjship.core.engine_fleet.EngineFleet` (N copies of the single run's
plant stepped by ``mujoco.rollout``).  The one-model numpy fleets that were here (one MjModel of N
bodies, the hydrodynamics in numpy, MuJoCo's Euler) are gone: their memory grew as N^2 and their
integrator was not the single run's.
"""

from __future__ import annotations

import mujoco
import numpy as np

from mjship.core.planar import PlanarHull


class PlanarFleet:
    """The state of a fleet of planar hulls: ``n``, ``model``, ``data``, ``qpos``/``qvel`` ``(n, 3)``
    views and a planar ``dynamics`` are set by the subclass."""

    n: int
    model: mujoco.MjModel
    data: mujoco.MjData
    qpos: np.ndarray
    qvel: np.ndarray
    dynamics: PlanarHull

    def reset(self, q0, nu0) -> None:
        """Every hull at ``q0`` with body velocity ``nu0`` (each ``(3,)`` or ``(n, 3)``)."""
        mujoco.mj_resetData(self.model, self.data)
        q0 = np.broadcast_to(np.asarray(q0, float), (self.n, 3))
        self.qpos[:] = q0
        self.qvel[:] = self.dynamics.qvel_from_nu(q0, np.broadcast_to(np.asarray(nu0, float), (self.n, 3)))
        mujoco.mj_forward(self.model, self.data)

    def measured_state(self) -> np.ndarray:
        """``[x, y, psi, u, v, r]`` of every hull, shape ``(n, 6)``."""
        q = self.qpos
        return np.concatenate([q, self.dynamics.nu_from_qvel(q, self.qvel)], axis=1)
