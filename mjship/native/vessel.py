"""What the vessels of the native hull plugins share: the Python side of the plugin's channels.

A hull plugin (``mjship/native/*_hull.c``) reads the environment load as a world-frame wrench at
the hull's centre of mass in ``xfrc_applied`` of the hull body, and the world-frame ocean
current ``[Vx, Vy]`` [m/s] from its first two ``plugin_state`` slots.  :class:`NativeHullVessel`
writes both (:meth:`~NativeHullVessel.apply_loads`) and gives the load the model puts on the hull
(:meth:`~NativeHullVessel.wrench`); a vessel says how its body-frame load becomes that wrench
(:attr:`~NativeHullVessel.world_wrench`) and which plugin it carries (:attr:`~NativeHullVessel.plugin`).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import mujoco
import numpy as np

from mjship.core.vessel import SimulationError, Vessel


class NativeHullVessel(Vessel):
    """A vessel whose hull body carries a native hull plugin (only the environment is written from Python)."""

    native = True
    #: The plugin's name (``mjship.hull``), for the error when the hull carries none.
    plugin: str = ""
    #: ``world_wrench(q, tau_env)``: the body-frame load as the world wrench at the COM, (6,).
    world_wrench: Callable[..., list[float]]

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, dynamics, *, prefix: str = ""):
        super().__init__(model, data, dynamics, prefix=prefix)
        instance = int(model.body_plugin[self.body])
        if instance < 0:
            raise ValueError(f"the hull body (id {self.body}) carries no {self.plugin} plugin")
        adr = int(model.plugin_stateadr[instance])
        self._current = data.plugin_state[adr : adr + 2]
        self._wrench = data.xfrc_applied[self.body]  # the environment's row (a view)

    def apply_environment(self, load) -> None:
        """:meth:`~mjship.core.vessel.Vessel.apply_environment`; a load that reads no state
        (``needs_state`` false) and puts no force on the hull (a current alone) is asked with
        ``q = nu = None`` and written as plain floats: the wrench row cleared, the current's two
        slots set (the same values :meth:`apply_loads` writes, without forming the state)."""
        if load is None or getattr(load, "needs_state", True):
            super().apply_environment(load)
            return
        t = self.data.time
        current = load.current(t, None) if getattr(load, "has_current", False) else None
        tau_env = load(t, None, None)
        if tau_env is not None:
            self.apply_loads(tau_env, current)
            return
        self._wrench[:] = 0.0
        if current is None:
            self._current[:] = 0.0
            return
        cx, cy = current
        if not math.isfinite(cx + cy):
            raise SimulationError(f"non-finite current {list(current)} at t = {t:.6g} s")
        slots = self._current
        slots[0], slots[1] = cx, cy

    def constant_flow_writer(self, load) -> Callable[[], None]:
        """For a load with ``constant_flow`` (no force, the same current at every time and state): a
        function that writes it as :meth:`apply_environment` does (the wrench row cleared, the
        current's two slots set: the same values), its current asked and checked once, here."""
        current = load.current(0.0, None) if getattr(load, "has_current", False) else None
        cx, cy = (0.0, 0.0) if current is None else current
        if not math.isfinite(cx + cy):
            raise SimulationError(f"non-finite current {[cx, cy]}")
        wrench, slots = self._wrench, self._current

        def write() -> None:
            wrench.fill(0.0)
            slots[0], slots[1] = cx, cy

        return write

    def apply_loads(self, tau_env=None, current=None) -> None:
        """Write the environment: ``tau_env`` (body frame) as a world wrench at the COM in
        ``xfrc_applied``, and the world-frame current."""
        d = self.data
        w = d.xfrc_applied[self.body]
        if tau_env is None:
            w[:] = 0.0
        else:
            wrench = self.world_wrench(d.qpos[self.index.qpos_slice], tau_env)
            if not math.isfinite(sum(wrench)):
                raise SimulationError(f"non-finite environment load {list(tau_env)} at t = {d.time:.6g} s")
            w[:] = wrench
        if current is None:
            self._current[:] = 0.0
        else:
            if not math.isfinite(sum(current)):
                raise SimulationError(f"non-finite current {list(current)} at t = {d.time:.6g} s")
            self._current[:] = current

    def wrench(self, data: mujoco.MjData | None = None) -> np.ndarray:
        """The load the model puts on the hull (hydrodynamics and environment), (6,).

        The world-frame wrench at the COM that the Python reference path writes
        to ``xfrc_applied``: the plugin's passive force on the hull dofs plus
        ``J' xfrc_applied`` (the environment), turned into a wrench by
        :meth:`~mjship.core.vessel.Vessel.wrench_from_qfrc`.  Runs ``mj_forward``
        first (it changes no state), so it is the load at the current state.
        """
        d, dof = self.data if data is None else data, self.index.dof_slice
        mujoco.mj_forward(self.model, d)
        env = np.zeros(self.model.nv)
        mujoco.mj_applyFT(
            self.model,
            d,
            d.xfrc_applied[self.body, :3].copy(),
            d.xfrc_applied[self.body, 3:].copy(),
            d.xipos[self.body].copy(),
            self.body,
            env,
        )
        return self.wrench_from_qfrc(d.qfrc_passive[dof] + env[dof])
