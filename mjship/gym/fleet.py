"""A suite tracking task on a fleet of N hulls stepped together on the engine.

:class:`TrackFleet` is a tracking task of :mod:`mjship.suite` (``cybership`` ``track_eight`` /
``track_circle`` / ``track_sine``, ``otter`` ``track_eight`` and ``track_eight_6dof``: each domain's
``GYM_VECTOR_TASKS``) for N
independent episodes at once.  It builds the single environment of that task
(``suite.load(domain, task, task_kwargs)``, the one :class:`mjship.gym.SuiteEnv` steps) and runs N
copies of its physics: the same compiled model (the vessel's scene with the ``mjship.hull`` plugin,
MuJoCo's integrator and step as the single environment has them; only engine stages that change
nothing for a hull that touches nothing are switched off, :data:`IDLE_DISABLED`), each hull a row
of MuJoCo's physics state (:class:`mjship.core.engine_fleet.EngineFleet`).  The hulls are stepped
:data:`SHARD` to a MuJoCo model (``shard=``; :mod:`mjship.core.shard`: each hull its own body, joints,
actuators and plugin instance with every number of the single env's model, built from the MjSpec the
single env was compiled from; its dof-less mocap ``target`` marker is left out, the fleet computes the
target in numpy), each shard ``mj_step``-ped on a persistent ``MjData``: bit for bit the hulls stepped
one by one on the single env's own model by ``mujoco.rollout`` (``shard=1``), 1.5-2.9x cheaper
at 1024 hulls (benchmarks/README.md).  The start draws, the environmental load, the
observation and the reward are the single task's (``draw_start``, ``load``, ``fleet_reward_terms``).
Episode ``i`` draws from its own ``numpy.random.RandomState`` seeded as
``suite.load(domain, task, task_kwargs={"random": seed})``, so the fleet's episode ``i`` is the single
environment's episode to round-off (tests/gym/test_gym_vector.py compares them element by element).

Environmental loads: ``load=`` (any :class:`~mjship.environment.loads.EnvironmentLoad`: a
current, wind, waves, their sum) as for the single task.  Each hull gets its own copy, drawn at
each episode start from that episode's random state as the single task draws it; before every
physics step its load (written as the world wrench at the centre of mass) and its current (the
plugin's current channel) are evaluated at that hull's time and state, as the single
environment's sub-steps do (:mod:`mjship.core.loop`).  In calm water a control period is one
``rollout`` of all the sub-steps; with a load it is one ``rollout`` step per sub-step, and the
load itself is evaluated hull by hull in Python (the single task's load objects), so it costs more.

Two faces over the same fleet:

* :class:`mjship.gym.vector.TrackVectorEnv`, a ``gymnasium.vector.VectorEnv``;
* :class:`BatchEnvironment`, dm_env-style: ``reset()`` / ``step(actions)`` return a
  :class:`BatchTimeStep` of arrays (step types ``(N,)``, rewards ``(N,)``, discounts ``(N,)``,
  observations ``{key: (N, k)}``), and an episode that was ``LAST`` restarts at the next step
  (dm_env's own convention, per episode).

``threads`` is the number of threads stepping the shards (or the ``rollout``) (default :func:`default_threads`:
one below 1024 hulls, else one per 512 hulls up to the cores this process may use, by measurement); a hull's
step reads and writes its own state row only, so no result depends on it, nor on ``shard``
(tests/gym/test_gym_vector.py).
"""

from __future__ import annotations

import collections
import copy
import dataclasses
import math
import os

import dm_env
import mujoco
import mujoco.rollout
import numpy as np

from mjship import suite
from mjship.core.engine_fleet import EngineFleet, lean_timer
from mjship.gym.env import task_random

#: Observation keys and sizes of a tracking task, in the single task's order (``reward_terms`` is
#: appended where the task observes them).
OBSERVATION = collections.OrderedDict(position_error=2, heading_error=2, velocity=3, reference_velocity=3)
#: What a free hull's tracking task observes besides (the 6-DOF Otter's): measured-state columns by name.
FREE_OBSERVATION = collections.OrderedDict(attitude=("z", "phi", "theta"), attitude_rates=("w", "p", "q"))

#: Engine stages the fleet's copy of the single model switches off: a hull on slide and hinge joints
#: that touches nothing, with gravity normal to every joint and no sensors, has nothing for them, so
#: each step is the same bit for bit; a free-joint hull (the 6-DOF Otter) the same to round-off (the
#: hull plugin sets the accelerations whatever MuJoCo's bias holds; 2.3e-15 in qpos over 2000 steps
#: with and without gravity; its weight is the plugin's, from ``opt.gravity``):
#: tests/gym/test_gym_vector.py; ``mjDSBL_SPRING`` and
#: ``mjDSBL_DAMPER`` stay on (both off, MuJoCo skips the passive forces, the hull plugin's among them),
#: and so do actuation and the control clamp.  A name this MuJoCo does not know is skipped.
IDLE_DISABLED = (
    "mjDSBL_CONTACT",
    "mjDSBL_CONSTRAINT",
    "mjDSBL_EQUALITY",
    "mjDSBL_FRICTIONLOSS",
    "mjDSBL_LIMIT",
    "mjDSBL_GRAVITY",
    "mjDSBL_SENSOR",
    "mjDSBL_MIDPHASE",
    "mjDSBL_WARMSTART",
    "mjDSBL_FILTERPARENT",
    "mjDSBL_REFSAFE",
    "mjDSBL_EULERDAMP",
    "mjDSBL_ISLAND",
)


def idle_disableflags() -> int:
    """The ``opt.disableflags`` bits of :data:`IDLE_DISABLED` this MuJoCo knows."""
    bits = 0
    for name in IDLE_DISABLED:
        bits |= int(getattr(mujoco.mjtDisableBit, name, 0))
    return bits


def vector_tasks() -> dict[tuple[str, str], str]:
    """``(domain, task) -> reference`` of every task with a fleet (each suite domain's ``GYM_VECTOR_TASKS``)."""
    from mjship import vessels

    return {
        (domain, task): reference
        for domain in suite.TASKS_BY_DOMAIN
        for task, reference in getattr(vessels.get(domain).suite_module(), "GYM_VECTOR_TASKS", {}).items()
    }


def resolve_task(domain: str | None, task: str | None, reference: str | None) -> tuple[str, str]:
    """``(domain, task)``: the fleet task named by ``task`` or by its ``reference``; without a domain, the
    first domain (registry order) offering it; without either, that domain's first (``GYM_VECTOR_TASKS``)."""
    tasks = vector_tasks()
    if domain is None:
        offering = [d for (d, t), r in tasks.items() if (task is None or t == task) and (reference in (None, r))]
        if not offering:
            raise ValueError(f"no vector environment follows task {task!r} / reference {reference!r}")
        domain = offering[0]
    own = {t: r for (d, t), r in tasks.items() if d == domain}
    if not own:
        known = sorted({d for d, _ in tasks})
        raise ValueError(f"domain {domain!r} has no vector environment (known: {', '.join(known)})")
    if task is None:
        by_reference = {}
        for t, r in own.items():
            by_reference.setdefault(r, t)
        if reference is None:
            return domain, next(iter(own))
        if reference not in by_reference:
            raise ValueError(f"unknown reference {reference!r} for {domain} (known: {', '.join(by_reference)})")
        return domain, by_reference[reference]
    if task not in own:
        raise ValueError(f"{domain} task {task!r} has no vector environment (known: {', '.join(own)})")
    if reference is not None and own[task] != reference:
        raise ValueError(f"{domain} {task} follows the {own[task]!r} reference, not {reference!r}")
    return domain, task


def path_targets(xp, reference, t):
    """What a tracking task aims at, at the times ``t`` (n,) [s] along ``reference``: ``((x, y), heading,
    (vx, vy), turn_rate)``, the reference point [m], its path heading ``atan2(vy, vx)`` [rad], its velocity
    [m/s] and the path's turn rate ``d heading / dt`` [rad/s]; from the reference's own derivatives (what
    position/velocity/acceleration stack; a constant broadcasts).  ``xp``: numpy (:class:`TrackFleet`) or
    jax.numpy (the MJX vector environment, :mod:`mjship.gym.mjx_vector`)."""
    derivatives = reference._derivatives
    (vx, vy), (ax, ay) = derivatives(t, 1, xp), derivatives(t, 2, xp)
    return derivatives(t, 0, xp), xp.arctan2(vy, vx), (vx, vy), (vx * ay - vy * ax) / (vx * vx + vy * vy)


def track_observation(xp, q, target, target_heading, ref_velocity, turn_rate, *, qvel=None, body_velocity=None):
    """A tracking task's first ten observation columns and the heading error, for hulls at planar pose ``q``
    (n, 3) aiming at :func:`path_targets`'s ``target`` (n, 2), ``target_heading`` (n,), ``ref_velocity``
    (n, 2) and ``turn_rate`` (n,): ``(columns, e_psi)``, ``columns`` a list of ten (n,) arrays (the position
    error and the reference velocity in the body frame, the heading error's sine and cosine, the body
    velocities ``u, v, r``, the turn rate) and ``e_psi`` (n,) in [-pi, pi).  The velocities come from the planar
    joints' ``qvel`` (n, 3), turned into the body frame, or are given as ``body_velocity`` (n, 3).  ``xp``: numpy
    or jax.numpy."""
    psi = q[:, 2]
    c, s = xp.cos(psi), xp.sin(psi)
    d = target - q[:, :2]
    e_psi = xp.remainder(target_heading - psi + math.pi, 2.0 * math.pi) - math.pi
    rv = ref_velocity
    columns = [c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1], xp.sin(e_psi), xp.cos(e_psi)]
    if body_velocity is None:
        columns += [c * qvel[:, 0] + s * qvel[:, 1], -s * qvel[:, 0] + c * qvel[:, 1], qvel[:, 2]]
    else:
        columns += [body_velocity[:, 0], body_velocity[:, 1], body_velocity[:, 2]]
    columns += [c * rv[:, 0] + s * rv[:, 1], -s * rv[:, 0] + c * rv[:, 1], turn_rate]
    return columns, e_psi


@dataclasses.dataclass
class BatchTimeStep:
    """A dm_env ``TimeStep`` for N episodes: every field an array over the fleet.

    Attributes
    ----------
    step_type : (n,) ``int`` of ``dm_env.StepType`` (0 first, 1 mid, 2 last).
    reward : (n,) reward of the step (0 for a first step).
    discount : (n,) 0 where the episode ended on a physics failure, else 1.
    observation : ``{key: (n, k)}`` in :attr:`TrackFleet.observation_sizes` order.
    """

    step_type: np.ndarray
    reward: np.ndarray
    discount: np.ndarray
    observation: collections.OrderedDict

    def first(self) -> np.ndarray:
        return self.step_type == dm_env.StepType.FIRST

    def last(self) -> np.ndarray:
        return self.step_type == dm_env.StepType.LAST


class TrackFleet:
    """N episodes of a suite tracking task on the engine.

    Parameters
    ----------
    n : number of hulls.
    domain : suite domain (``"cybership"``, ``"otter"``; default: the first in the registry offering the
        task or reference); task : its tracking task (default: the one following ``reference``, or the
        domain's first ``GYM_VECTOR_TASKS`` entry); reference : ``"circle"``, ``"eight"``, ``"sine"``
        (the CyberShip's; the Otter has ``"eight"``).
    threads : threads stepping the hulls (default :func:`default_threads`: 1 below 1024 hulls, then one per 512
        hulls up to the cores); changes no result.
    shard : hulls to a MuJoCo model (default :func:`default_shard`: :data:`SHARD`; 1: each hull on the single env's
        own model, stepped by ``mujoco.rollout``); changes no result.
    fast_timer : switch the Python bindings' MuJoCo timer callback off in this process
        (:func:`mjship.core.engine_fleet.lean_timer`: 30-40 % of a small hull's step; ``data.timer``
        then reads zero everywhere in the process, so it is not the default); changes no result.
    **task_kwargs : the task factory's keyword arguments, as for :class:`mjship.gym.SuiteEnv`
        (``time_limit`` [s], ``control_timestep`` [s], ``physics_timestep`` [s], ``params``,
        ``position_noise`` [m], ``heading_noise`` [rad], ``load``, ``observe_reward_terms``).
    """

    def __init__(
        self,
        n: int,
        *,
        domain: str | None = None,
        task: str | None = None,
        reference: str | None = None,
        threads: int | None = None,
        shard: int | None = None,
        fast_timer: bool = False,
        **task_kwargs,
    ):
        if not (isinstance(n, (int, np.integer)) and n >= 1):
            raise ValueError(f"n must be a positive integer, got {n!r}")
        if threads is not None and not (isinstance(threads, (int, np.integer)) and threads >= 1):
            raise ValueError(f"threads must be a positive integer, got {threads!r}")
        if shard is not None and not (isinstance(shard, (int, np.integer)) and shard >= 1):
            raise ValueError(f"shard must be a positive integer, got {shard!r}")
        if "random" in task_kwargs:
            raise ValueError("seed the fleet with seed() / reset(seed=...), not random=")
        self.domain, self.task_name = resolve_task(domain, task, reference)
        self.single = suite.load(self.domain, self.task_name, task_kwargs=task_kwargs)  # checks every argument
        self.task, physics = self.single.task, self.single.physics
        if not getattr(physics.vessel, "native", False):
            raise ValueError("the vector environment runs the native hull plugin, which could not be built")
        if fast_timer:
            lean_timer()
        self.n = int(n)
        self.n_sub = int(round(self.single.control_timestep() / physics.timestep()))  # checked by the suite
        self.step_limit = int(self.single._step_limit)
        self.control_timestep, self.time_limit = float(self.single.control_timestep()), self.task.time_limit
        model = copy.copy(physics.model.ptr)
        model.opt.disableflags |= idle_disableflags()
        self.model = model
        threads = default_threads(int(n)) if threads is None else int(threads)
        self.threads = max(1, min(self.n, threads))
        k = default_shard(self.n) if shard is None else int(shard)
        spec = getattr(physics, "source_spec", None)
        if shard is None and (spec is None or model.nplugin != 1):
            k = 1  # a shard copies one plugin instance a hull (engine_fleet.sharding_of's rule)
        if k > 1 and spec is None:
            raise ValueError(f"shard={k}: this task's physics has no MjSpec to build shards from; use shard=1")
        sharding = {"shard": k, "spec": spec} if k > 1 else {}
        self.plant = EngineFleet([model] * self.n, physics.vessel.dynamics, nthread=self.threads, **sharding)
        self.shard = self.plant.shard  # the hulls a MuJoCo model holds (1: each hull on the single model)
        ids, lo, hi = self.task._actuation(physics)
        self._ids, self.lo, self.hi = np.asarray(ids), lo, hi
        self.load = self.task.load
        self.loads = [copy.deepcopy(self.load) for _ in range(self.n)] if self.load is not None else None
        self.observation_sizes = collections.OrderedDict(OBSERVATION)
        self._attitude = None  # a free hull's: columns of its measured state observed as attitude, rates
        if not self.plant.planar:
            names = physics.vessel.dynamics.state_names
            self._attitude = [names.index(n) for n in FREE_OBSERVATION["attitude"] + FREE_OBSERVATION["attitude_rates"]]
            self.observation_sizes.update((key, len(v)) for key, v in FREE_OBSERVATION.items())
        self._observe_terms = self.task.observe_reward_terms
        if self._observe_terms:
            self.observation_sizes["reward_terms"] = len(self.task.reward_terms(physics))
        single_keys = list(self.single.observation_spec())
        if single_keys != list(self.observation_sizes):
            raise ValueError(f"{self.domain} {self.task_name}: observation {single_keys} is not a tracking task's")
        self.reference = self.task._base_reference
        self.randoms = [np.random.RandomState() for _ in range(self.n)]
        self.t0 = np.zeros(self.n)  # each episode's start along the reference [s]
        self.steps = np.zeros(self.n, np.int64)  # control steps since each episode began
        self.ctrl = np.zeros((self.n, len(self._ids)))  # held command in action order, physical units
        self.obs = np.zeros((self.n, sum(self.observation_sizes.values())))
        self._previous_obs = np.zeros_like(self.obs)
        self._target = np.zeros((self.n, 2))
        self._target_heading = np.zeros(self.n)
        self._ref_velocity = np.zeros((self.n, 2))
        self._turn_rate = np.zeros(self.n)
        self._heading_error = np.zeros(self.n)

    # -- episodes -----------------------------------------------------------------
    def seed(self, seeds) -> None:
        """Episode ``i`` draws from ``RandomState(seeds[i])`` (the single task's ``random=seeds[i]``)."""
        seeds = list(seeds)
        if len(seeds) != self.n:
            raise ValueError(f"need {self.n} seeds, got {len(seeds)}")
        self.randoms = [task_random(s) for s in seeds]

    def reset(self, mask=None) -> None:
        """Start new episodes for the hulls in ``mask`` ((n,) bool; None: all)."""
        idx = np.arange(self.n) if mask is None else np.flatnonzero(mask)
        if not len(idx):
            return
        q, nu = np.zeros((len(idx), 3)), np.zeros((len(idx), 3))
        for row, i in enumerate(idx):  # the single task's draws, in its order (VesselTask.initialize_episode)
            rnd = self.randoms[i]
            self.t0[i], q[row], nu[row] = self.task.draw_start(rnd)
            if self.loads is not None:
                self.loads[i].reset(np.random.default_rng(rnd.randint(0, 2**31 - 1, size=4)), self.time_limit + 1.0)
        self.plant.reset_rows(idx, q, nu)
        self.steps[idx] = 0
        self.ctrl[idx] = 0.0
        self._update_target(idx)
        self._observe(idx)

    # -- stepping -----------------------------------------------------------------
    def step(self, actions) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Advance every hull one control period under ``actions`` ``(n, k)`` in [-1, 1] (clipped; a row
        with an ``inf`` or ``NaN`` fails that hull, as a non-finite action ends a :class:`SuiteEnv` episode).

        Returns ``(reward (n,), failed (n,) bool, timed_out (n,) bool)``; :attr:`obs` is updated.
        A failed hull (non-finite state, load or acceleration, or a MuJoCo reset) keeps its last finite
        observation and gets reward 0, as :class:`mjship.gym.SuiteEnv` does; it must be :meth:`reset`.
        """
        np.copyto(self._previous_obs, self.obs)
        a = np.array(actions, np.float64).reshape(self.n, len(self._ids))
        # a non-finite action ends that hull's episode (as SuiteEnv.step does), never clipped to a limit
        bad_action = ~np.isfinite(a).all(axis=1)
        if bad_action.any():
            a[bad_action] = 0.0
        np.clip(a, -1.0, 1.0, out=a)
        self.ctrl = self.lo + 0.5 * (a + 1.0) * (self.hi - self.lo)
        plant = self.plant
        plant.force[:, self._ids] = self.ctrl
        self.steps += 1
        if self.loads is None:
            failed = plant.advance(self.n_sub)
        else:
            failed = np.zeros(self.n, bool)
            for _ in range(self.n_sub):
                failed |= self._substep()
        failed |= bad_action
        self._update_target(slice(None))
        self._observe(slice(None))
        self.last_terms = self.reward_terms()  # the vector env's info: each term (n,), this step's
        reward = self.last_terms["reward"].copy()
        failed |= ~np.isfinite(self.obs).all(axis=1)
        if failed.any():
            reward[failed] = 0.0
            self.obs[failed] = self._previous_obs[failed]
        return reward, failed, self.steps >= self.step_limit

    def _substep(self) -> np.ndarray:
        """One physics step of every hull under its own load and current at its time and state."""
        plant = self.plant
        t = plant.state[:, 0]
        if plant.planar:
            q = plant.qpos
            nu = plant.dynamics.nu_from_qvel(q, plant.qvel)
        else:  # a free hull: the planar pose and velocities its single run's loads are given
            q, nu = plant.pose, plant.measured_state()[:, 3:6]
        tau, current = np.zeros((self.n, 3)), None
        if getattr(self.load, "has_current", False):
            current = np.zeros((self.n, 2))
        needs_state = getattr(self.load, "needs_state", True)
        with np.errstate(invalid="ignore"):
            for i, load in enumerate(self.loads):
                ti, qi = float(t[i]), q[i]
                f = load(ti, qi, nu[i]) if needs_state else load(ti, None, None)
                if f is not None:
                    tau[i] = f
                if current is not None:
                    current[i] = load.current(ti, qi)
        return plant.substep(tau, current)

    def close(self) -> None:
        """Stop the rollout threads (a later :meth:`step` rolls the hulls on one thread, with the same results)."""
        self.plant.close()
        self.threads = 1

    def time(self) -> np.ndarray:
        """Each episode's time [s] (MuJoCo's clock of each hull)."""
        return self.plant.state[:, 0].copy()

    def _update_target(self, idx) -> None:
        t = self.plant.state[idx, 0] + self.t0[idx]
        (x, y), heading, (vx, vy), turn_rate = path_targets(np, self.reference, t)
        self._target[idx, 0], self._target[idx, 1] = x, y
        self._target_heading[idx] = heading
        self._ref_velocity[idx, 0], self._ref_velocity[idx, 1] = vx, vy
        self._turn_rate[idx] = turn_rate

    def _observe(self, idx) -> None:
        plant = self.plant
        state = None if plant.planar else plant.measured_state()[idx]  # a free hull's measured state
        q = plant.qpos[idx] if state is None else state[:, :3]
        columns, e_psi = track_observation(
            np,
            q,
            self._target[idx],
            self._target_heading[idx],
            self._ref_velocity[idx],
            self._turn_rate[idx],
            qvel=plant.qvel[idx] if state is None else None,
            body_velocity=None if state is None else state[:, 3:6],  # the measured state's u, v, r
        )
        self._heading_error[idx] = e_psi
        obs = self.obs
        for k, column in enumerate(columns):
            obs[idx, k] = column
        end = 10
        if state is not None and self._attitude is not None:
            obs[idx, 10:16] = state[:, self._attitude]
            end = 16
        if self._observe_terms:
            obs[idx, end:] = np.stack(list(self.reward_terms(idx).values()), axis=1)

    def reward_terms(self, idx=slice(None)) -> collections.OrderedDict:
        """The single task's reward terms of hulls ``idx`` (default: all), each ``(n,)`` in [0, 1]."""
        d = self._target[idx] - self.plant.qpos[idx, :2]
        distance = np.hypot(d[:, 0], d[:, 1])
        return self.task.fleet_reward_terms(distance, self._heading_error[idx], self.ctrl[idx], self.lo, self.hi)

    def reward(self) -> np.ndarray:
        return self.reward_terms()["reward"]

    def observation_dict(self) -> collections.OrderedDict:
        """:attr:`obs` split by key: ``{key: (n, k)}`` (copies)."""
        out, start = collections.OrderedDict(), 0
        for key, size in self.observation_sizes.items():
            out[key] = self.obs[:, start : start + size].copy()
            start += size
        return out


class BatchEnvironment:
    """dm_env-style batch API over a :class:`TrackFleet` (see the module docstring).

    ``env = BatchEnvironment(1024, reference="circle", seed=0)``; ``ts = env.reset()``;
    ``ts = env.step(actions)`` with actions ``(n, k)`` in [-1, 1].  Episode ``i`` is seeded
    ``seed + i`` (or ``seeds[i]``).
    """

    def __init__(self, n: int, *, seed: int | None = None, seeds=None, **fleet_kwargs):
        self.fleet = TrackFleet(n, **fleet_kwargs)
        if seeds is None and seed is not None:
            seeds = [seed + i for i in range(n)]
        if seeds is not None:
            self.fleet.seed(seeds)
        self._last = None

    def reset(self) -> BatchTimeStep:
        self.fleet.reset()
        n = self.fleet.n
        self._last = np.zeros(n, bool)
        return BatchTimeStep(
            np.full(n, int(dm_env.StepType.FIRST)), np.zeros(n), np.ones(n), self.fleet.observation_dict()
        )

    def step(self, actions) -> BatchTimeStep:
        if self._last is None:
            return self.reset()
        fleet, restart = self.fleet, self._last
        reward, failed, timed_out = fleet.step(actions)
        fleet.reset(restart)  # episodes that were LAST start again (their step is discarded)
        last = (failed | timed_out) & ~restart
        step_type = np.where(
            restart, int(dm_env.StepType.FIRST), np.where(last, int(dm_env.StepType.LAST), int(dm_env.StepType.MID))
        )
        reward = np.where(restart, 0.0, reward)
        discount = np.where(failed & ~restart, 0.0, 1.0)
        self._last = last
        return BatchTimeStep(step_type, reward, discount, fleet.observation_dict())

    def action_spec(self):
        from dm_env import specs

        spec = self.fleet.single.action_spec()
        return specs.BoundedArray((self.fleet.n, *spec.shape), np.float64, -1.0, 1.0, name=spec.name)

    def observation_spec(self):
        from dm_env import specs

        return collections.OrderedDict(
            (k, specs.Array((self.fleet.n, size), np.float64, name=k))
            for k, size in self.fleet.observation_sizes.items()
        )

    def close(self) -> None:
        """Stop the fleet's rollout threads (dm_env's ``close``; also on leaving a ``with`` block)."""
        self.fleet.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()


#: Hulls a rollout thread is given before another one pays (:func:`default_threads`): measured with
#: ``benchmarks/bench_vector_threads.py`` (benchmarks/README.md), a second thread gained nothing below 1024 hulls
#: (median 1.03x of one thread at N = 4-512, both vessels, four runs) and a median 1.25x at N = 1024-4096.
HULLS_PER_THREAD = 512

#: Hulls to a MuJoCo model in the fleet (:mod:`mjship.core.shard`; :func:`default_shard`): measured with
#: ``benchmarks/bench_vector.py --shards`` (benchmarks/README.md), 16 was the cheapest of 4, 8, 16 and 32
#: at 1024 hulls for both vessels, and a shard of all the hulls was cheaper than none from 4 hulls on.
SHARD = 16


def default_shard(n: int) -> int:
    """The fleet's ``shard`` when none is given, for ``n`` hulls (see :data:`SHARD`)."""
    return SHARD if n >= 2 else 1


def default_threads(n: int) -> int:
    """The fleet's ``threads`` when none is given, for ``n`` hulls: one below ``2 * HULLS_PER_THREAD``, else one
    per :data:`HULLS_PER_THREAD` hulls, at most one per core this process may use."""
    return max(1, min(available_cores(), n // HULLS_PER_THREAD))


def available_cores() -> int:
    """The CPU cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


__all__ = [
    "BatchEnvironment",
    "BatchTimeStep",
    "TrackFleet",
    "OBSERVATION",
    "path_targets",
    "track_observation",
    "IDLE_DISABLED",
    "HULLS_PER_THREAD",
    "SHARD",
    "available_cores",
    "default_shard",
    "default_threads",
    "resolve_task",
    "vector_tasks",
]
