"""An :class:`~mjship.core.engine_fleet.EngineFleet` whose physics runs on MJX (any JAX device): what
``[montecarlo] engine = "mjx"`` (``mjship mc SCENARIO --set montecarlo.engine=mjx``) steps its samples with.

Everything but the physics is the engine fleet's own (the state rows, the measured state, the
actuators' clamp, ``reset``/``reset_rows``/``take``, the flags and the reset test of its ``_run``): only
:meth:`MjxEngineFleet._single`, the hulls' ``nstep`` steps with the command held, goes to
:class:`~mjship.mjx.fleet.MjxFleet` (MuJoCo's RK4 scheme, the JAX hull at every stage).  So a sample's run is its CPU run to round-off, the rest of the
experiment (controller, scoring, files) being the same code.

Loads through ``xfrc_applied`` (paper B's disturbance, waves, wind: the fleet's ``substep``, evaluated on the host
each physics step as for the MuJoCo engine) go to the device with the commands and are held over the step: one
host-device round trip a physics step (correct, and slow on a CPU device), for hulls of one centre of mass.
What it does not run (refused with one line, before any work): MuJoCo's Euler (MJX steps RK4 only), hulls whose
actuators have their own state (the Otter's shaft speeds) and models with plugins beside the hull's.
MuJoCo resets a hull whose acceleration or state passes 1e10 (then flagged); on MJX such a hull runs on
until it is not finite or the experiment's divergence test flags it (10 m off the path, far earlier).
"""

from __future__ import annotations

import hashlib

import mujoco
import numpy as np

from mjship.core.engine_fleet import CTRL, CTRL_XFRC, STATE, EngineFleet, _offset
from mjship.core.hull import HullModel
from mjship.mjx import hull as jhull
from mjship.mjx.fleet import MjxFleet

#: The MJX fleets of one hull's numbers made in this process, by the bytes of their two models: chunks of
#: one experiment share one, and so its jitted run (cached by object and shapes; a compile costs seconds).
_SHARED: dict[tuple[str, str], MjxFleet] = {}


def _digest(model: mujoco.MjModel) -> str:
    buffer = np.empty(mujoco.mj_sizeModel(model), np.uint8)
    mujoco.mj_saveModel(model, None, buffer)
    return hashlib.sha256(buffer.tobytes()).hexdigest()


def shared_fleet(plugin_model: mujoco.MjModel, plain_model: mujoco.MjModel) -> MjxFleet:
    """The :class:`MjxFleet` of hulls that all have ``plugin_model``'s numbers (one per pair of models)."""
    key = (_digest(plugin_model), _digest(plain_model))
    if key not in _SHARED:
        _SHARED[key] = MjxFleet(plugin_model, plain_model)
    return _SHARED[key]


def bucket(n: int) -> int:
    """The rows a shared fleet's run is given for ``n`` hulls: the next power of two (at least 8), so that
    a fleet compacted as its samples are flagged reuses a few compiled shapes."""
    return max(8, 1 << (int(n) - 1).bit_length())


def unsupported(fleet: EngineFleet) -> str | None:
    """Why the MJX engine cannot run ``fleet`` (one line), or None."""
    m = fleet.model
    if m.opt.integrator != mujoco.mjtIntegrator.mjINT_RK4:
        return 'the mjx engine steps MuJoCo\'s RK4 only (set [scenario].integrator = "rk4")'
    if m.na or m.nplugin != 1:
        return "the mjx engine takes hulls without actuator state or plugins beside the hull's (the Otter's shafts)"
    return None


class MjxEngineFleet(EngineFleet):
    """The hulls of ``fleet`` (an :class:`EngineFleet`, in its current state) stepped on MJX.

    ``plain_model``: the hull's MJCF compiled without mjship's plugins
    (``mjship.native.mjcf.load_model(scene, plugin=False)``), which MJX puts on the device; every hull's
    numbers are read from its own compiled model (``HullModel.from_model``), as the C plugin reads them.
    """

    def __init__(self, fleet: EngineFleet, plain_model: mujoco.MjModel, *, _mjx: MjxFleet | None = None):
        jhull.enable_x64()
        super().__init__(fleet.models, fleet.dynamics, nthread=1)
        self.state[:] = fleet.state
        self._psi[:] = fleet._psi
        self.data.time = fleet.data.time
        self.force = np.array(fleet.force, float)
        self._plain = plain_model
        if _mjx is None:
            distinct = {id(m): m for m in self.models}
            if len(distinct) == 1:
                _mjx = shared_fleet(self.model, plain_model)
            else:  # each hull its own numbers, stacked (a fleet of its own: compiled for it)
                own = {key: HullModel.from_model(m, self._body) for key, m in distinct.items()}
                _mjx = MjxFleet(self.model, plain_model, hulls=[own[id(m)] for m in self.models])
        self._mjx = _mjx
        # the device model's one centre of mass takes every hull's xfrc_applied (MJX's J' xfrc at its xipos)
        self._one_com = all(np.array_equal(x.body_ipos, self.model.body_ipos) for x in self.models)
        m = self.model
        self._q = _offset(m, STATE, mujoco.mjtState.mjSTATE_QPOS)
        self._v = _offset(m, STATE, mujoco.mjtState.mjSTATE_QVEL)

    @classmethod
    def of_scene(cls, fleet: EngineFleet, scene) -> MjxEngineFleet:
        """The hulls of ``fleet`` on MJX, the device model compiled from ``scene`` (the hull's MJCF) without plugins."""
        from mjship.native.mjcf import load_model

        return cls(fleet, load_model(scene, plugin=False))

    def take(self, indices) -> MjxEngineFleet:
        """The hulls ``indices`` in their current state (the same device model; their own numbers)."""
        smaller = EngineFleet.take(self, indices)  # the engine fleet's copy of their rows
        # one hull's numbers for all: the same MjxFleet (its jitted run is cached by object and shapes)
        return MjxEngineFleet(smaller, self._plain, _mjx=self._mjx if self._mjx.shared else None)

    def _single(self, nstep: int, control: np.ndarray, spec: int, only) -> np.ndarray:
        """Every hull's state after ``nstep`` MJX RK4 steps with ``control`` held (``only`` is None: this fleet
        has no shards to rerun); :meth:`EngineFleet._run` keeps it and flags the hulls gone non-finite.  Loads
        through ``xfrc_applied`` (:meth:`EngineFleet.substep`'s, ``spec`` CTRL_XFRC) are held over the step as
        MuJoCo holds them."""
        import jax.numpy as jnp

        m, n = self.model, self.n
        nq, nv = int(m.nq), int(m.nv)
        current = self.current if self.current is not None else np.zeros((n, 2))
        inputs = [self.qpos, self.qvel, control[:, :1, : m.nu], current]
        if spec == CTRL_XFRC:  # the loads EngineFleet.substep wrote, as xfrc_applied (nbody, 6) a hull
            if not self._one_com:
                raise ValueError(
                    "the mjx engine applies loads at one centre of mass: these hulls' centres of mass differ"
                )
            inputs.append(control[:, :1, self._xfrc : self._xfrc + 6 * m.nbody].reshape(n, 1, m.nbody, 6))
        elif spec != CTRL:
            raise ValueError(f"the mjx engine takes the commands and xfrc_applied, not state spec {spec}")
        if self._mjx.shared and bucket(n) > n:  # rows of the first hull, run and dropped
            inputs = [np.concatenate([a, np.repeat(a[:1], bucket(n) - n, axis=0)]) for a in inputs]
        device = [jnp.asarray(np.ascontiguousarray(a, float)) for a in inputs]
        qs, vs = self._mjx.run(*device[:4], int(nstep), *device[4:])
        last = self.state.copy()
        last[:, self._q : self._q + nq] = np.asarray(qs)[:n, 0]
        last[:, self._v : self._v + nv] = np.asarray(vs)[:n, 0]
        dt = m.opt.timestep
        for _ in range(nstep):  # the clock as mj_step advances it (time += timestep a step: bit for bit)
            last[:, 0] += dt
        return last
