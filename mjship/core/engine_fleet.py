"""A fleet on the engine: N copies of a vessel's own single-run plant, stepped by MuJoCo.

:class:`EngineFleet` holds one compiled model per distinct plant (the vessel's scene with its
native hull plugin, at the scenario's integrator: RK4 by default) and the state of N hulls as
rows of MuJoCo's full physics state (``mj_getState``); :mod:`mujoco.rollout` advances them on
threads, each hull in its own ``MjData``.  So every hull follows exactly the equations, the
integrator and the step of its single run (:func:`mjship.core.simulate.simulate` on that plant):
a Monte Carlo sample equals its single run to round-off, and memory grows linearly in N (one
state row a hull; a model per distinct plant, not per hull).  Given the hull's MjSpec
(:func:`sharding_of`), the hulls are stepped :data:`SHARD` to a MuJoCo model instead
(:mod:`mjship.core.shard`), bit for bit the same, MuJoCo's per-step overhead shared.

The environment load (a body-frame ``[X, Y, N]`` about the body origin per hull, as the numpy
fleets take it) is written before every physics step as the world wrench at the hull's centre of
mass in ``xfrc_applied`` (what the single run's vessel writes); in calm water a control period is
one ``rollout`` of ``substeps`` steps.  A hull MuJoCo would reset (a bad acceleration: its
``MjData`` restarts at time 0) or whose state is not finite is reported to the loop, which
freezes it.

A planar hull (slide x, slide y, hinge z) has the state ``[x, y, psi, u, v, r]``.  A hull on a free joint
(``nq = 7``, ``nv = 6``) gets its measured state, its start and its loads' wrench from its dynamics' batched
forms of what its single run does (``fleet_start(q0, nu0)``, ``fleet_state(qpos, qvel, psi_near)``,
``fleet_pose(qpos)`` and ``fleet_wrench(qpos, tau_env, com)``, :class:`EngineFleet`): its measured state
is the single run's (the planar six first, which the controllers see), its start planar as the single run's.
"""

from __future__ import annotations

import copy
import multiprocessing
import os
from typing import Any, Protocol, cast

import mujoco
import mujoco.rollout
import numpy as np

from mjship.core.fleet import PlanarFleet
from mjship.core.timer import lean_process


class FreeHullForms(Protocol):
    """What a free-joint hull's dynamics give an :class:`EngineFleet`: its single run's start, measured state,
    planar pose and environment wrench, batched over hulls (rows)."""

    def fleet_start(self, q0: np.ndarray, nu0: np.ndarray) -> tuple[np.ndarray, np.ndarray]: ...

    def fleet_state(self, qpos: np.ndarray, qvel: np.ndarray, psi_near: np.ndarray) -> np.ndarray: ...

    def fleet_pose(self, qpos: np.ndarray) -> np.ndarray: ...

    def fleet_wrench(self, qpos: np.ndarray, tau_env: np.ndarray, com: np.ndarray) -> np.ndarray: ...


_FREE = ("fleet_start", "fleet_state", "fleet_pose", "fleet_wrench")
#: The physics state a hull's row holds: time, qpos, qvel, act, plugin state (the current), ...
STATE = int(mujoco.mjtState.mjSTATE_FULLPHYSICS)
CTRL = int(mujoco.mjtState.mjSTATE_CTRL)
CTRL_XFRC = CTRL | int(mujoco.mjtState.mjSTATE_XFRC_APPLIED)
#: The warnings with which ``mj_step`` resets an ``MjData`` (a non-finite or huge state or acceleration).
RESETS = [
    int(w)
    for w in (mujoco.mjtWarning.mjWARN_BADQPOS, mujoco.mjtWarning.mjWARN_BADQVEL, mujoco.mjtWarning.mjWARN_BADQACC)
]


def _offset(model: mujoco.MjModel, spec: int, part: int) -> int:
    """Where component ``part`` starts in a state vector of ``spec`` (components in bit order)."""
    spec, part = int(spec), int(part)
    start, bit = 0, 1
    while bit < part:
        if spec & bit:
            start += mujoco.mj_stateSize(model, bit)
        bit <<= 1
    return start


def lean_timer() -> None:
    """Step without the Python bindings' timer callback (``mjcb_time``) in this process.

    The bindings install a C timer that MuJoCo calls around every pipeline stage: on a small hull
    it is 40-60 % of a step.  :func:`mjship.core.timer.lean_process` sets the pointer to NULL (and
    only it: the other global callbacks stay); what is lost is ``data.timer`` (MuJoCo's profiler
    reads zero).  For mjship's Monte Carlo workers; the loops themselves run untimed anyway
    (:func:`mjship.core.timer.untimed`).
    """
    lean_process()


class EngineFleet(PlanarFleet):
    """``n`` planar hulls, hull ``i`` on ``models[i]`` (a list of compiled single-hull models of one
    size: the same object where the plants are the same), all starting at the models' own state.

    ``dynamics`` is the planar hull model of the plants (for the body-velocity transforms; the
    measured state is :class:`~mjship.core.fleet.PlanarFleet`'s, ``reset`` writes the state rows);
    ``nthread`` the rollout threads (default: the CPUs, or 1 in a worker process of a pool, whose
    processes already share the CPUs).

    A hull on a free joint (``nq = 7``, ``nv = 6``): ``dynamics`` gives the batched forms of its single run's
    start, measured state and environment wrench (rows: hulls): ``fleet_start(q0, nu0) -> (qpos, qvel)`` from
    planar starts ``(n, 3)``; ``fleet_state(qpos, qvel, psi_near) -> (n, ns)`` (``psi`` the third column,
    continuous: within pi of ``psi_near``); ``fleet_pose(qpos) -> (n, 3)`` the planar ``[x, y, psi]`` a load
    that reads the state is given; ``fleet_wrench(qpos, tau_env, com) -> (n, 6)`` the planar loads ``(n, 3)``
    as world wrenches at the COM ``com`` (body frame, ``(n, 3)``).

    ``shard``: step the hulls ``shard`` to a MuJoCo model (:mod:`mjship.core.shard`: one model of
    ``shard`` hulls, each its own body, joints, actuators and plugin instance, built from ``spec``,
    the single hull's MjSpec without mjship's plugins, with every number of each hull's own model), so
    MuJoCo's per-step overhead is shared: each hull's numbers are bit for bit its single model's (a
    shard MuJoCo would reset, one hull gone bad, is rerun hull by hull on the single models, so the
    other hulls are not touched either).  1 (the default, or without ``spec``): a model per hull.
    """

    engine = True

    def __init__(
        self,
        models,
        dynamics,
        *,
        nthread: int | None = None,
        shard: int = 1,
        spec: mujoco.MjSpec | None = None,
        _rollout=None,
        _template=None,
    ):
        self.models = list(models)
        self.n = len(self.models)
        if self.n < 1:
            raise ValueError("a fleet needs at least one hull")
        self.model = m = self.models[0]
        if any(int(x.nq) != m.nq or int(x.nv) != m.nv or int(x.nu) != m.nu for x in self.models):
            raise ValueError("every hull of an engine fleet needs a model of the same size")
        #: planar hulls (slide x, slide y, hinge z), else a free joint (its dynamics' fleet_* forms)
        self.planar = (m.nq, m.nv) == (3, 3)
        if not self.planar and not ((m.nq, m.nv) == (7, 6) and all(hasattr(dynamics, f) for f in _FREE)):
            raise ValueError(
                "the engine fleet takes planar hulls (slide x, slide y, hinge z) or a free joint whose dynamics "
                f"give {', '.join(_FREE)}"
            )
        self.dynamics = dynamics
        self._free = cast(FreeHullForms, dynamics)  # (a free hull's: its fleet_* forms)
        if nthread is None:
            nthread = 1 if multiprocessing.parent_process() is not None else (os.cpu_count() or 1)
        # a shared rollout (take) keeps its thread count: rollout wants one MjData per thread
        self.nthread = nthread if _rollout is not None else max(1, min(self.n, nthread))
        self._owns_rollout = _rollout is None  # take()'s fleets share their parent's: close() leaves it open
        self._rollout = _rollout or mujoco.rollout.Rollout(nthread=self.nthread)
        self._groups_made: list | None = None  # the hulls by model object, with their MjData (made on first use)
        self._check_datas: dict[int, mujoco.MjData] = {}  # _flag_first_step_resets' MjData by model object
        self._template = _template
        if _template is None and spec is not None and min(int(shard), self.n) > 1:
            from mjship.core import shard as sharding

            k = -(-self.n // -(-self.n // int(shard)))  # shards of at most ``shard`` hulls, evenly filled
            self._template = sharding.template(spec, m, k)
        self.shard = 1  # the hulls a shard holds (the template's)
        self._pool: Any = None  # the threads stepping the shards (made on first use)
        self._shards: tuple | None = None if self._template is None else self._shard_models()
        self.data = mujoco.MjData(m)  # the fleet's clock (simulate_batch reads and sets its time)
        size = mujoco.mj_stateSize(m, STATE)
        self.state = np.zeros((self.n, size))
        row = np.empty(size)
        mujoco.mj_getState(m, self.data, row, STATE)
        self.state[:] = row
        q, v = _offset(m, STATE, mujoco.mjtState.mjSTATE_QPOS), _offset(m, STATE, mujoco.mjtState.mjSTATE_QVEL)
        self._time = self.state[:, 0]
        self.qpos, self.qvel = self.state[:, q : q + m.nq], self.state[:, v : v + m.nv]
        self._psi = np.zeros(self.n)  # a free hull's continuous heading (its last measured psi)
        lo = np.where(m.actuator_ctrllimited.astype(bool), m.actuator_ctrlrange[:, 0], -np.inf)
        hi = np.where(m.actuator_ctrllimited.astype(bool), m.actuator_ctrlrange[:, 1], np.inf)
        self.ctrl_lo, self.ctrl_hi = lo, hi
        self.limits = np.maximum(np.abs(lo), np.abs(hi))
        body = [int(x.body_plugin.argmax()) if (x.body_plugin >= 0).any() else 1 for x in self.models]
        self._body = body[0]
        self._com = np.array([x.body_ipos[b] for x, b in zip(self.models, body)])  # (n, 3) COM from CO, body frame
        self._rg = self._com[:, :2]
        self._xfrc = _offset(m, CTRL_XFRC, mujoco.mjtState.mjSTATE_XFRC_APPLIED)
        self._control = np.zeros((self.n, 1, self._xfrc + 6 * m.nbody))
        self.force = np.zeros((self.n, m.nu))
        self._outputs: dict[int, np.ndarray] = {}  # rollout's state output per step count
        self.initial_row = row  # a hull's state at the model's reset (time 0)
        instance = int(m.body_plugin[self._body])
        self.current = None  # (n, 2) views of the rows' world-frame current [Vx, Vy] (the plugin's state)
        if instance >= 0 and m.plugin_statenum[instance] >= 2:
            adr = _offset(m, STATE, mujoco.mjtState.mjSTATE_PLUGIN) + int(m.plugin_stateadr[instance])
            self.current = self.state[:, adr : adr + 2]

    def reset(self, q0, nu0) -> None:
        """Every hull at ``q0`` with body velocity ``nu0`` (each ``(3,)`` or ``(n, 3)``), time 0."""
        q0 = np.broadcast_to(np.asarray(q0, float), (self.n, 3))
        self._time[:] = 0.0
        self.data.time = 0.0
        self._place(slice(None), q0, np.broadcast_to(np.asarray(nu0, float), (self.n, 3)))

    def _place(self, rows, q0, nu0) -> None:
        """Hulls ``rows`` at planar ``q0`` with body velocity ``nu0`` (``(len(rows), 3)`` each)."""
        if self.planar:
            self.qpos[rows] = q0
            self.qvel[rows] = self.dynamics.qvel_from_nu(q0, nu0)
            return
        self.qpos[rows], self.qvel[rows] = self._free.fleet_start(q0, nu0)
        self._psi[rows] = q0[:, 2]

    def measured_state(self) -> np.ndarray:
        """The measured state of every hull, ``(n, ns)``: ``[x, y, psi, u, v, r]`` of a planar hull, a free
        hull's ``fleet_state`` (its single run's measured state)."""
        if self.planar:
            return super().measured_state()
        state = self._free.fleet_state(self.qpos, self.qvel, self._psi)
        self._psi[:] = state[:, 2]
        return state

    @property
    def pose(self) -> np.ndarray:
        """The planar pose ``[x, y, psi]`` ``(n, 3)`` of every hull: what a load that reads the state is given."""
        return self.qpos if self.planar else self._free.fleet_pose(self.qpos)

    def reset_rows(self, rows, q0, nu0) -> None:
        """Hulls ``rows`` (indices) restart at time 0 from the model's reset state, at ``q0`` with body
        velocity ``nu0`` (each ``(len(rows), 3)``): what ``mj_resetData`` and ``set_state`` give a single run."""
        self.state[rows] = self.initial_row
        self._place(rows, np.asarray(q0, float), np.asarray(nu0, float))

    def actuator_force(self, command: np.ndarray) -> np.ndarray:
        """The held commands ``(n, nu)`` as MuJoCo applies them (clamped to ``ctrlrange``); they are
        the actuators' ``ctrl`` of the next steps."""
        self.force = np.minimum(np.maximum(command, self.ctrl_lo), self.ctrl_hi)
        return self.force

    def _groups(self) -> list:
        """The hulls by model object: ``(models, rows, datas)`` (``rows`` None: every hull), each
        with ``nthread`` ``MjData`` of its model (``rollout`` takes models of one layout at a time)."""
        if self._groups_made is None:
            by_model: dict[int, list[int]] = {}
            for i, x in enumerate(self.models):
                by_model.setdefault(id(x), []).append(i)
            groups = list(by_model.values())
            self._groups_made = [
                (
                    [self.models[i] for i in rows],
                    None if len(groups) == 1 else np.array(rows),
                    [mujoco.MjData(self.models[rows[0]]) for _ in range(self.nthread)],
                )
                for rows in groups
            ]
        return self._groups_made

    def _shard_models(self):
        """The shards: ``(models, datas, layout, padding, groups)`` (``datas``: ``(MjData, its warning
        counters, its xfrc_applied)`` by model object and thread, filled as they step), shard ``j`` holding hulls ``j k .. j k + k - 1``
        (the last one padded with hulls at rest on the first hull's model: a fleet compacted below
        ``k`` hulls is one padded shard); shards of the same hull models are one model object."""
        from mjship.core import shard as sharding

        template = self._template
        k = self.shard = int(template.nplugin)
        count = -(-self.n // k)
        pad = count * k - self.n
        hulls = self.models + [self.models[0]] * pad
        cache: dict = {}
        shards = []
        for j in range(count):
            group = hulls[j * k : (j + 1) * k]
            key = tuple(id(x) for x in group)
            if key not in cache:
                cache[key] = sharding.fill(template, group)
            shards.append(cache[key])
        layout = sharding.Layout(self.models[0], shards[0], k)
        # rollout takes models of one plugin config at a time (it compares plugin_attr)
        by_config: dict[bytes, list[int]] = {}
        for j, x in enumerate(shards):
            by_config.setdefault(bytes(np.asarray(x.plugin_attr, np.uint8)), []).append(j)
        groups = [None] if len(by_config) == 1 else [np.array(g) for g in by_config.values()]
        # an MjData per shard model object and thread, made on first use (the plugin reads its model's
        # config into its MjData; the state and inputs are set every run): an MjData costs ~0.5 MB
        # resident (measured in the bindings, whatever its arena), so one a shard took the vector env's
        # 10^4 hulls (one model object) to 46 kB a hull; shards of distinct models keep one each
        return shards, {}, layout, pad, groups

    def close(self) -> None:
        """Stop the threads; a later step runs the hulls on one thread, with the same results."""
        if self._owns_rollout:
            self._rollout.close()
        self._owns_rollout = True
        if self._pool is not None:
            self._pool.shutdown()
            self._pool = None
        self.nthread = 1
        self._rollout = mujoco.rollout.Rollout(nthread=1)
        if self._groups_made is not None:
            self._groups_made = [(models, rows, datas[:1]) for models, rows, datas in self._groups_made]

    def take(self, indices) -> EngineFleet:
        """The hulls ``indices`` in their current state (a smaller fleet sharing the models and threads)."""
        fleet = EngineFleet(
            [self.models[i] for i in indices],
            self.dynamics,
            nthread=self.nthread,
            _rollout=self._rollout,
            _template=self._template,
            shard=self.shard,
        )
        fleet.state[:] = self.state[indices]
        fleet._psi[:] = self._psi[indices]
        fleet.data.time = self.data.time
        fleet.force = self.force[indices]
        return fleet

    def _run(self, nstep: int, control: np.ndarray, spec: int) -> np.ndarray:
        """Roll every hull ``nstep`` steps with ``control`` held; returns the hulls MuJoCo reset
        or that went non-finite (their rows are left as they were)."""
        expected = self._time + nstep * self.model.opt.timestep
        if self._shards is None:
            last = self._single(nstep, control, spec, None)
        else:
            last = self._sharded(nstep, control, spec)
            gone = ~np.all(np.isfinite(last), axis=1) | ~(np.abs(last[:, 0] - expected) <= 1e-9)
            if gone.any():  # a shard MuJoCo reset: its hulls again, each on its own model
                k = self.shard
                rows = (np.unique(np.flatnonzero(gone) // k)[:, None] * k + np.arange(k)).ravel()
                rows = rows[rows < self.n]
                last[rows] = self._single(nstep, control, spec, rows)
        # not finite, or MuJoCo reset the hull (its clock is not where nstep steps take it)
        bad = ~np.isfinite(last).all(axis=1) | (np.abs(last[:, 0] - expected) > 1e-9)
        if bad.any():
            self.state[~bad] = last[~bad]
            self._time[bad] = expected[bad]
        else:
            self.state[:] = last
        return bad

    def _sharded(self, nstep: int, control: np.ndarray, spec: int) -> np.ndarray:
        """Every hull's state after ``nstep`` steps with the held ``control`` (the same every step),
        each shard stepped by ``mj_step`` on its own ``MjData`` (``mujoco.rollout`` costs ~1.5 us a
        hull-step more here, setting and reading its state every call), on ``nthread`` threads."""
        assert self._shards is not None
        shards, datas, layout, pad, _ = self._shards
        state = self.state
        if pad:
            state = np.concatenate([state, np.repeat(self.initial_row[None], pad, axis=0)])
            control = np.concatenate([control, np.zeros((pad, *control.shape[1:]))])
        rows = layout.gather(state, STATE)
        ctrl = layout.gather(control[:, 0], spec)
        out = np.empty(rows.shape)
        xfrc = bool(spec & int(mujoco.mjtState.mjSTATE_XFRC_APPLIED))
        dt = self.model.opt.timestep

        set_state, get_state, mj_step = mujoco.mj_setState, mujoco.mj_getState, mujoco.mj_step
        first, second, third = RESETS

        def step(thread: int, block) -> None:
            # the per-shard Python holds the GIL (only mj_step releases it), so it is kept to plain
            # indexing on views made once per MjData: ~0.5 us a shard where numpy calls took ~4.5
            for j in block:
                model = shards[j]
                entry = datas.get((id(model), thread))
                if entry is None:  # a block is always stepped by the same thread: no race on a key
                    data = mujoco.MjData(model)
                    entry = datas[id(model), thread] = (data, data.warning.number, data.xfrc_applied)
                data, warnings, applied = entry
                set_state(model, data, rows[j], STATE)
                if not xfrc:  # as rollout's fresh MjData: no applied force but the control's
                    applied.fill(0.0)
                set_state(model, data, ctrl[j], spec)
                # a reset clears the warning counters and then bumps one: zeroed, any count is a reset
                warnings[first] = warnings[second] = warnings[third] = 0
                clock = data.time + nstep * dt  # where the shard's clock goes unless MuJoCo resets it
                mj_step(model, data, nstep)
                get_state(model, data, out[j], STATE)
                if warnings[first] or warnings[second] or warnings[third] or not abs(data.time - clock) <= 1e-9:
                    out[j] = np.nan  # MuJoCo reset the shard (a bad state or acceleration): rerun its hulls

        if self.nthread == 1 or len(shards) == 1:
            step(0, range(len(shards)))
        else:
            if self._pool is None:
                from concurrent.futures import ThreadPoolExecutor

                self._pool = ThreadPoolExecutor(self.nthread)  # mj_step releases the GIL
            blocks = np.array_split(np.arange(len(shards)), min(self.nthread, len(shards)))
            list(self._pool.map(step, range(len(blocks)), blocks))
        hulls = layout.scatter(out, STATE)[: self.n]
        time = self._time
        if not (time == time[0]).all():
            # a shard keeps its first hull's clock; each hull's own is advanced as mj_step advances one
            # (``time += timestep`` a step: bit for bit), and nothing a hull's step computes reads it
            time = time.copy()
            for _ in range(nstep):
                time += dt
            hulls[:, 0] = np.where(np.isfinite(hulls[:, 0]), time, np.nan)
        return hulls

    def _single(self, nstep: int, control: np.ndarray, spec: int, only) -> np.ndarray:
        """The state after ``nstep`` steps of the hulls ``only`` (indices; None: all), each on its own model."""
        if only is None:
            out = self._outputs.get(nstep)
            if out is None:  # rollout writes every element: a buffer per step count, reused
                out = self._outputs[nstep] = np.empty((self.n, nstep, self.state.shape[1]))
        else:
            out = np.empty((len(only), nstep, self.state.shape[1]))
        picked = np.zeros(self.n, bool) if only is not None else None
        if picked is not None:
            picked[only] = True
        for models, rows, datas in self._groups():  # rollout takes models of one data layout at a time
            if picked is not None:  # the group's hulls among the ones asked for
                mine = np.arange(self.n) if rows is None else rows
                mine = mine[picked[mine]]
                if not len(mine):
                    continue
                where = np.searchsorted(only, mine)
                models = [self.models[i] for i in mine]
                rows = mine
            if rows is None:
                state, ctrl, result = self.state, control, out
            else:
                state, ctrl = np.ascontiguousarray(self.state[rows]), np.ascontiguousarray(control[rows])
                result = np.empty((len(rows), nstep, self.state.shape[1]))
            self._rollout.rollout(
                models, datas, state, ctrl, control_spec=spec, nstep=nstep, state=result, skip_checks=True
            )
            if rows is not None:
                out[rows if picked is None else where] = result
        last = out[:, -1]  # a view (of the reused buffer when only is None): _run copies it
        if nstep == 1:
            self._flag_first_step_resets(last, control, spec, only)
        return last

    def _flag_first_step_resets(self, last: np.ndarray, control: np.ndarray, spec: int, only) -> None:
        """Mark NaN in ``last`` the hulls MuJoCo reset in a one-step roll from time 0.

        ``mujoco.rollout`` stops a hull at a reset, so its clock stays short of where ``nstep`` steps take it
        (what :meth:`_run` reads), except in one case: one step from time 0, where the reset's clock (0, then the
        step) is the step's own.  Those hulls are stepped again with ``mj_step`` and its reset warnings read;
        the rollout's result stays what is kept (an episode's first step with a load, or a fleet whose step is
        its control period)."""
        rows = np.arange(self.n) if only is None else np.asarray(only)
        for k in np.flatnonzero(np.abs(self._time[rows]) <= 1e-9):
            i = int(rows[k])
            model = self.models[i]
            data = self._check_datas.get(id(model))
            if data is None:
                data = self._check_datas[id(model)] = mujoco.MjData(model)
            mujoco.mj_setState(model, data, self.state[i], STATE)
            data.xfrc_applied[:] = 0.0  # as rollout's fresh MjData, unless the control carries it
            mujoco.mj_setState(model, data, np.ascontiguousarray(control[i, 0]), spec)
            warnings = data.warning.number
            warnings[RESETS] = 0
            mujoco.mj_step(model, data)
            if warnings[RESETS].any():
                last[k] = np.nan

    def advance(self, nstep: int) -> np.ndarray:
        """``nstep`` physics steps in calm water with the held forces; returns the hulls gone bad."""
        return self._run(nstep, np.repeat(self.force[:, None, :], nstep, axis=1), CTRL)

    def substep(self, tau_env: np.ndarray, current: np.ndarray | None = None) -> np.ndarray:
        """One physics step under body-frame loads ``tau_env`` ``(n, 3)`` about CO (written as the world
        wrench at each hull's centre of mass, as the single run's vessel writes it) and, given, the
        world-frame currents ``current`` ``(n, 2)`` [m/s] (the plugin's state, as the single run's
        vessel writes it); returns the hulls gone bad."""
        if current is not None:
            if self.current is None:
                raise ValueError("this fleet's hulls carry no current channel (the hull plugin's state)")
            self.current[:] = current
        ctrl = self._control
        ctrl[:, 0, : self.model.nu] = self.force
        w = ctrl[:, 0, self._xfrc + 6 * self._body : self._xfrc + 6 * self._body + 6]
        if not self.planar:  # a free hull: its dynamics' wrench (roll and pitch moments of the COM's height too)
            w[:] = self._free.fleet_wrench(self.qpos, tau_env, self._com)
            return self._run(1, ctrl, CTRL_XFRC)
        w[:, 0], w[:, 1], w[:, 5] = planar_world_wrench(np, self.qpos[:, 2], tau_env.T, self._rg.T)
        return self._run(1, ctrl, CTRL_XFRC)


def planar_world_wrench(xp, psi, tau, rg):
    """A planar hull's body-frame load ``tau = (X, Y, N)`` about CO, at heading ``psi`` [rad], as the world force and
    yaw moment at its centre of mass ``rg = (x_g, y_g)`` (body frame, from CO): ``(F_x, F_y, M_z)`` [N, N, N m],
    what ``xfrc_applied`` takes (the single run's vessel writes it so).  Arrays broadcast (hulls along the last
    axis); ``xp``: numpy or jax.numpy (:mod:`mjship.gym.mjx_vector`)."""
    c, s = xp.cos(psi), xp.sin(psi)
    x, y, n = tau
    return c * x - s * y, s * x + c * y, n - (rg[0] * y - rg[1] * x)


def plant_models(plants) -> list[mujoco.MjModel]:
    """The compiled models of single-run plants (one per distinct plant object), contacts off, for
    :class:`EngineFleet`: each plant's own ``model``, the same object for the same plant."""
    out = []
    for plant in plants:
        if not getattr(plant, "native", False):
            raise ValueError(f"{type(plant.dynamics).__name__} has no native model: the engine fleet needs one")
        out.append(plant.model)
    return out


def fleet_of_plants(make_plant, scales, *, integrator: str, nthread: int | None = None) -> EngineFleet:
    """An :class:`EngineFleet` of one hull per entry of ``scales``: ``make_plant(scale)`` builds the
    single-run plant (once per distinct scale), set to ``integrator`` as a scenario sets it."""
    plants: dict = {}
    for scale in scales:
        if scale not in plants:
            plant = make_plant(scale)
            plant.use_integrator(integrator)
            plants[scale] = plant
    first = plants[scales[0]]
    return EngineFleet(
        plant_models(plants[s] for s in scales), first.dynamics, nthread=nthread, **sharding_of(first, len(scales))
    )


#: The hulls of a shard in the fleets mjship builds (:mod:`mjship.core.shard`): a shard's cost per
#: hull is flat from 8 to 16 hulls and rises past ~24 (the site Jacobians over all dofs);
#: ``benchmarks/bench_shard.py`` measures it.
SHARD = 16


def sharding_of(plant, n: int) -> dict:
    """``EngineFleet``'s ``shard`` and ``spec`` arguments for ``n`` hulls of single-run ``plant``: shards
    of :data:`SHARD` hulls built from its scene (without mjship's plugins), or none where it has no
    scene file, where its model has plugins besides the hull's (a shard copies one plugin instance a
    hull: the Otter's shaft actuators keep their hulls on their own models) or ``MJSHIP_SHARD=1`` (the
    hulls on their own models)."""
    scene = getattr(plant, "scene", None)
    k = int(os.environ.get("MJSHIP_SHARD", SHARD))
    if scene is None or k <= 1 or n <= 1 or plant.model.nplugin != 1:
        return {}
    from mjship.native.mjcf import load_spec

    return {"shard": k, "spec": lean_spec(load_spec(scene, plugin=False))}


#: The arena of a lean hull's ``MjData`` [bytes]: a planar hull with its plugin needs a few KB of
#: MuJoCo's stack (RK4 included); the scene's default (13.6 MB) times one ``MjData`` per sample's
#: model took a worker of 500 samples to 2 GB.
LEAN_ARENA = 1 << 18


def lean_spec(spec: mujoco.MjSpec) -> mujoco.MjSpec:
    """``spec`` without what only the eye needs (geoms, meshes, textures, materials, lights, cameras)
    and with a small arena (:data:`LEAN_ARENA`): its dynamics are the same for a hull whose inertial
    is explicit and that touches nothing."""
    for group in (spec.geoms, spec.meshes, spec.textures, spec.materials, spec.lights, spec.cameras):
        for element in list(group):
            spec.delete(element)
    spec.memory = LEAN_ARENA
    return spec


def configured_models(template: mujoco.MjModel, configs: dict, *, like: mujoco.MjModel) -> dict:
    """``{key: model}``: a copy of ``template`` (a lean hull compiled with a fixed-width
    ``mjship.hull`` config, :data:`mjship.core.hull.FIXED_WIDTH`) per entry of ``configs``
    (``{key: config}``, written with the same width) with that config written in, and the engine
    options of ``like`` (the single run's model: integrator, step, disabled stages).  Copying and
    rewriting costs ~0.1 ms where compiling a plant costs ~0.1 s: the way to a fleet whose hulls
    each have their own parameters."""
    from mjship.core.hull import write_plugin_config

    template.opt.timestep, template.opt.integrator = like.opt.timestep, like.opt.integrator
    template.opt.disableflags, template.opt.enableflags = like.opt.disableflags, like.opt.enableflags
    instance = int(template.body_plugin.max())
    out = {}
    for key, config in configs.items():
        model = copy.copy(template)
        write_plugin_config(model, instance, config)
        out[key] = model
    return out


__all__ = [
    "EngineFleet",
    "FreeHullForms",
    "SHARD",
    "STATE",
    "configured_models",
    "fleet_of_plants",
    "lean_spec",
    "lean_timer",
    "plant_models",
    "sharding_of",
]
