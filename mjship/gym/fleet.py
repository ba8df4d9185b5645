"""The CyberShip tracking tasks on a fleet of N hulls stepped together.

:class:`TrackFleet` is :class:`mjship.vessels.cybership.suite.Track` (same initial-state
distribution, observation, reward, time limit) for N independent episodes at once, on
:class:`mjship.vessels.cybership.fleet.BatchPlant` (one MjModel with N hulls, hydrodynamics in numpy over
all of them).  Episode ``i`` draws its starts from its own ``numpy.random.RandomState``,
seeded exactly as ``suite.load("cybership", task, task_kwargs={"random": seed})``, so the
fleet's episode ``i`` is the single environment's episode to round-off (the two paths round
``M qacc`` differently; tests/gym/test_gym_vector.py compares them element by element).

Two faces over the same fleet:

* :class:`mjship.gym.vector.TrackVectorEnv`, a ``gymnasium.vector.VectorEnv``;
* :class:`BatchEnvironment`, dm_env-style: ``reset()`` / ``step(actions)`` return a
  :class:`BatchTimeStep` of arrays (step types ``(N,)``, rewards ``(N,)``, discounts ``(N,)``,
  observations ``{key: (N, k)}``), and an episode that was ``LAST`` restarts at the next step
  (dm_env's own convention, per episode).

Two engines advance the hulls, tested against each other element by element:

* ``engine="mujoco"`` (default): every physics sub-step, the hydrodynamic ``qacc*`` of all
  hulls in numpy, ``qfrc_applied = diag(M) qacc*`` and one ``mj_step`` of the fleet model
  (:class:`~mjship.vessels.cybership.fleet.BatchPlant`);
* ``engine="numpy"``: the same ``qacc*`` and the same semi-implicit Euler update MuJoCo's
  ``Euler`` integrator makes for slide and hinge joints (``qvel += h qacc``, then
  ``qpos += h qvel``), on contiguous numpy arrays, without ``mj_step``'s kinematics,
  inertia and bias passes over N bodies (for these joints they change nothing: the mass
  matrix is constant and diagonal and the bias force vanishes, ``check_mass_matrix``).
  It differs from the MuJoCo engine by MuJoCo's rounding of ``(M qacc*) / M``; it is about
  5-10 times faster (benchmarks/bench_vector.py).

The MuJoCo engine on several cores: ``shards=K`` splits the fleet into K contiguous groups of
hulls, each its own fleet MjModel/MjData, and ``threads=T`` steps them on a pool of T threads
(each thread runs its shards' whole control period: the numpy loads and ``mj_step``, which
releases the GIL).  A hull's step reads only its own rows, so the result is the same bit for
bit for any K and T (tests/gym/test_gym_vector.py); the default is one shard per core.

Calm water only (no environmental load); the station-keeping task and the container ship
are single-environment only.
"""

from __future__ import annotations

import collections
import concurrent.futures
import dataclasses
import math
import os

import dm_env
import numpy as np
from dm_control.utils import rewards

from mjship.core.fleet import shard_slices
from mjship.core.loop import control_steps, substeps
from mjship.gym.env import task_random
from mjship.vessels.cybership import suite as cybership
from mjship.vessels.cybership.fleet import BatchPlant
from mjship.vessels.cybership.params import PlanarShipParams, parameter_set

#: Observation keys and sizes, in the single task's order.
OBSERVATION = collections.OrderedDict(position_error=2, heading_error=2, velocity=3, reference_velocity=3)
#: Largest joint acceleration passed to MuJoCo [m/s^2, rad/s^2]: one larger is a blow-up of this
#: hull (full thrust on 17.6 kg gives < 0.1 m/s^2); MuJoCo would reset the whole fleet past 1e10.
MAX_QACC = 1e6


@dataclasses.dataclass
class BatchTimeStep:
    """A dm_env ``TimeStep`` for N episodes: every field an array over the fleet.

    Attributes
    ----------
    step_type : (n,) ``int`` of ``dm_env.StepType`` (0 first, 1 mid, 2 last).
    reward : (n,) reward of the step (0 for a first step).
    discount : (n,) 0 where the episode ended on a physics failure, else 1.
    observation : ``{key: (n, k)}`` in :data:`OBSERVATION` order.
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
    """N CyberShip tracking episodes on one fleet model.

    Parameters
    ----------
    n : number of hulls.
    reference : ``"eight"``, ``"circle"`` or ``"sine"`` (:data:`mjship.vessels.cybership.suite.REFERENCES`).
    time_limit : episode length [s]; control_timestep : agent period [s];
    physics_timestep : MuJoCo step [s] (the scene's 0.005 s: 20 sub-steps per 0.1 s).
    params : parameter-set name or ``PlanarShipParams`` (every hull the same).
    position_noise, heading_noise : initial offset bounds [m], [rad], as the single task.
    engine : ``"mujoco"`` or ``"numpy"`` (see the module docstring).
    threads : threads stepping the MuJoCo engine's shards (default: the cores this process may
        use); shards : fleet models the hulls are split into (default: ``threads``).  Neither
        changes a result; the numpy engine ignores both.
    """

    def __init__(
        self,
        n: int,
        *,
        reference: str = "circle",
        time_limit: float = cybership._DEFAULT_TIME_LIMIT,
        control_timestep: float = cybership._CONTROL_TIMESTEP,
        physics_timestep: float = 0.005,
        params: str | PlanarShipParams = "paper_b",
        position_noise: float = 0.3,
        heading_noise: float = 0.3,
        engine: str = "mujoco",
        threads: int | None = None,
        shards: int | None = None,
    ):
        if engine not in ("mujoco", "numpy"):
            raise ValueError(f"engine must be 'mujoco' or 'numpy', got {engine!r}")
        self.engine = engine
        if not (isinstance(n, (int, np.integer)) and n >= 1):
            raise ValueError(f"n must be a positive integer, got {n!r}")
        for name, value in (("threads", threads), ("shards", shards)):
            if value is not None and not (isinstance(value, (int, np.integer)) and value >= 1):
                raise ValueError(f"{name} must be a positive integer, got {value!r}")
        if reference not in cybership.REFERENCES:
            raise ValueError(f"unknown reference {reference!r} (known: {', '.join(cybership.REFERENCES)})")
        if isinstance(params, str):
            params = parameter_set(params)
        self.n = int(n)
        self.n_sub = substeps(physics_timestep, control_timestep)
        self.step_limit = control_steps(time_limit, control_timestep, name="time_limit")
        self.control_timestep, self.time_limit = float(control_timestep), float(time_limit)
        self.reference, self.period = cybership.REFERENCES[reference]()
        self.position_noise, self.heading_noise = float(position_noise), float(heading_noise)
        self.plant = BatchPlant([params] * self.n, timestep=physics_timestep)  # the fleet's state
        threads = available_cores() if threads is None else int(threads)
        shards = min(self.n, threads if shards is None else int(shards))
        if engine == "mujoco" and shards > 1:  # the plant holds the state between control steps
            self._shards = [
                (part, BatchPlant([params] * (part.stop - part.start), timestep=physics_timestep))
                for part in shard_slices(self.n, shards)
            ]
        else:
            self._shards = [(slice(None), self.plant)]
        self.threads = min(threads, len(self._shards))
        self._pool = self._new_pool()
        self.lo, self.hi = self.plant.ctrl_lo, self.plant.ctrl_hi
        self._dt = float(physics_timestep)
        self.randoms = [np.random.RandomState() for _ in range(self.n)]
        self.t0 = np.zeros(self.n)  # each episode's start along the reference [s]
        self.substep = np.zeros(self.n, np.int64)  # physics steps since each episode began
        self.steps = np.zeros(self.n, np.int64)  # control steps since each episode began
        self.ctrl = np.zeros((self.n, 2))  # held command, physical units [N, N m]
        self.obs = np.zeros((self.n, sum(OBSERVATION.values())))
        self._previous_obs = np.zeros_like(self.obs)
        self._target = np.zeros((self.n, 2))
        self._target_heading = np.zeros(self.n)
        self._ref_velocity = np.zeros((self.n, 2))
        self._turn_rate = np.zeros(self.n)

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
        ref = self.reference
        q, nu = np.zeros((len(idx), 3)), np.zeros((len(idx), 3))
        for row, i in enumerate(idx):  # the draws of cybership.Track._initialize, in its order
            rnd = self.randoms[i]
            t0 = float(rnd.uniform(0.0, self.period))
            radius = self.position_noise * math.sqrt(rnd.uniform())
            angle = rnd.uniform(-math.pi, math.pi)
            x, y = ref.position(t0) + radius * np.array([math.cos(angle), math.sin(angle)])
            psi = float(ref.path_heading(t0)) + rnd.uniform(-self.heading_noise, self.heading_noise)
            u = float(ref.path_speed(t0)) * rnd.uniform(0.5, 1.0)
            self.t0[i], q[row], nu[row] = t0, (x, y, psi), (u, 0.0, 0.0)
        plant = self.plant
        plant.qpos[idx] = q
        plant.qvel[idx] = plant.dynamics.qvel_from_nu(q, nu)
        self.substep[idx] = 0
        self.steps[idx] = 0
        self.ctrl[idx] = 0.0
        self._update_target(idx)
        self._observe(idx)

    # -- stepping -----------------------------------------------------------------
    def step(self, actions) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Advance every hull one control period under ``actions`` ``(n, 2)`` in [-1, 1] (clipped; a row
        with an ``inf`` or ``NaN`` fails that hull, as a non-finite action ends a :class:`SuiteEnv` episode).

        Returns ``(reward (n,), failed (n,) bool, timed_out (n,) bool)``; :attr:`obs` is updated.
        A failed hull (non-finite state or acceleration) keeps its last finite observation and
        gets reward 0, as :class:`mjship.gym.SuiteEnv` does; it must be :meth:`reset`.
        """
        np.copyto(self._previous_obs, self.obs)
        a = np.array(actions, np.float64).reshape(self.n, 2)
        # a non-finite action ends that hull's episode (as SuiteEnv.step does), never clipped to a limit
        bad_action = ~np.all(np.isfinite(a), axis=1)
        a[bad_action] = 0.0
        a = np.clip(a, -1.0, 1.0)
        self.ctrl = self.lo + 0.5 * (a + 1.0) * (self.hi - self.lo)
        plant = self.plant
        force = plant.actuator_force(self.ctrl)
        failed, reward = np.zeros(self.n, bool), np.empty(self.n)
        self.substep += self.n_sub
        self.steps += 1
        if self.engine == "numpy":
            self._advance_numpy(force)
            self._finish(slice(None), reward)
        else:
            self._advance_mujoco(force, failed, reward)
        failed |= ~np.all(np.isfinite(self.obs), axis=1) | bad_action
        if failed.any():
            reward[failed] = 0.0
            self.obs[failed] = self._previous_obs[failed]
        return reward, failed, self.steps >= self.step_limit

    def _new_pool(self) -> concurrent.futures.ThreadPoolExecutor | None:
        if self.threads < 2:
            return None
        return concurrent.futures.ThreadPoolExecutor(self.threads, thread_name_prefix="mjship-fleet")

    def close(self) -> None:
        """Stop the thread pool (a later :meth:`step` steps the shards one after another)."""
        if self._pool is not None:
            self._pool.shutdown()
            self._pool = None

    def _finish(self, part: slice, reward: np.ndarray) -> None:
        """After the physics of hulls ``part``: their target, observation and ``reward[part]``."""
        self._update_target(part)
        self._observe(part)
        reward[part] = self.reward_terms(part)["reward"]

    def _advance_mujoco(self, force, failed, reward=None) -> None:
        """``n_sub`` MuJoCo steps of every shard (on the pool when there is one), then, given
        ``reward``, :meth:`_finish` of each shard's hulls (in the same thread)."""
        if len(self._shards) == 1:
            self._advance_plant(self.plant, force, failed)
            if reward is not None:
                self._finish(slice(None), reward)
            return
        fleet = self.plant

        def advance(job) -> None:
            part, plant = job
            plant.qpos[:] = fleet.qpos[part]
            plant.qvel[:] = fleet.qvel[part]
            self._advance_plant(plant, force[part], failed[part])  # failed[part]: a view, set in place
            fleet.qpos[part] = plant.qpos
            fleet.qvel[part] = plant.qvel
            if reward is not None:  # every step of a hull reads and writes its own rows only
                self._finish(part, reward)

        if self._pool is None:
            for job in self._shards:
                advance(job)
        else:
            for _ in self._pool.map(advance, self._shards):
                pass  # re-raises a shard's exception here
        fleet.data.time = self._shards[0][1].data.time

    def _advance_plant(self, plant: BatchPlant, force, failed) -> None:
        """``n_sub`` MuJoCo steps of ``plant`` under ``force``; ``failed`` (its rows) updated in place."""
        for _ in range(self.n_sub):
            qacc = plant.model_qacc(force)
            if not np.abs(qacc).max() < MAX_QACC:  # also catches NaN
                failed |= ~np.all(np.abs(qacc) < MAX_QACC, axis=1)
                qacc[failed] = 0.0
                plant.qvel[failed] = 0.0  # frozen, finite: a NaN would make MuJoCo reset the whole fleet
                plant.qpos[failed] = np.nan_to_num(plant.qpos[failed], nan=0.0, posinf=0.0, neginf=0.0)
            plant.step(qacc)

    def _advance_numpy(self, force) -> None:
        """``n_sub`` semi-implicit Euler steps of ``qacc*``.

        The operations of :meth:`BatchPlant.model_qacc` in the same order (so ``qacc*`` is the
        same bit for bit; ``x + (-y)`` is ``x - y`` exactly), written in place on contiguous
        ``(n,)`` arrays; the integration is MuJoCo's Euler for slide and hinge joints.
        """
        plant, h = self.plant, self._dt
        p = plant.params
        x, y, psi = (np.ascontiguousarray(plant.qpos[:, k]) for k in range(3))
        xd, yd, r = (np.ascontiguousarray(plant.qvel[:, k]) for k in range(3))
        tu, tr = np.ascontiguousarray(force[:, 0]), np.ascontiguousarray(force[:, 1])
        if not plant._linear:
            nu_dot = plant.dynamics._nu_dot
        c, s, u, v, t1, t2 = (np.empty(self.n) for _ in range(6))
        ud, vd, rd = np.empty(self.n), np.empty(self.n), np.empty(self.n)
        m11, m22, m33, d11, d22, d33 = p.m11, p.m22, p.m33, p.d11, p.d22, p.d33
        minus_m11, m11_minus_m22 = plant._minus_m11, plant._m11_minus_m22
        mul, add, sub, div = np.multiply, np.add, np.subtract, np.divide
        for _ in range(self.n_sub):
            np.cos(psi, out=c)
            np.sin(psi, out=s)
            add(mul(c, xd, out=u), mul(s, yd, out=t1), out=u)  # u = c xd + s yd
            sub(mul(c, yd, out=v), mul(s, xd, out=t1), out=v)  # v = -s xd + c yd
            if plant._linear:  # BatchPlant._linear_nu_dot
                mul(mul(m22, v, out=t1), r, out=t1)
                div(add(sub(t1, mul(d11, u, out=t2), out=t1), tu, out=t1), m11, out=ud)
                mul(mul(minus_m11, u, out=t1), r, out=t1)
                div(sub(t1, mul(d22, v, out=t2), out=t1), m22, out=vd)
                mul(mul(m11_minus_m22, u, out=t1), v, out=t1)
                div(add(sub(t1, mul(d33, r, out=t2), out=t1), tr, out=t1), m33, out=rd)
            else:
                ud[:], vd[:], rd[:] = nu_dot(u, v, r, tu, tr, 0.0, 0.0, 0.0)
            # qacc (mjship.core.planar.planar_qacc), then qvel += h qacc and qpos += h qvel
            sub(sub(mul(c, ud, out=t1), mul(s, vd, out=t2), out=t1), mul(r, yd, out=t2), out=t1)
            add(add(mul(s, ud, out=t2), mul(c, vd, out=u), out=t2), mul(r, xd, out=v), out=t2)
            add(xd, mul(t1, h, out=t1), out=xd)
            add(yd, mul(t2, h, out=t2), out=yd)
            add(r, mul(rd, h, out=rd), out=r)
            add(x, mul(xd, h, out=t1), out=x)
            add(y, mul(yd, h, out=t1), out=y)
            add(psi, mul(r, h, out=t1), out=psi)
        plant.qpos[:, 0], plant.qpos[:, 1], plant.qpos[:, 2] = x, y, psi
        plant.qvel[:, 0], plant.qvel[:, 1], plant.qvel[:, 2] = xd, yd, r

    def time(self) -> np.ndarray:
        """Each episode's time [s]."""
        return self.substep * self._dt

    def _update_target(self, idx) -> None:
        t = self.substep[idx] * self._dt + self.t0[idx]
        vel, acc = self.reference.velocity(t), self.reference.acceleration(t)
        vx, vy, ax, ay = vel[:, 0], vel[:, 1], acc[:, 0], acc[:, 1]
        self._target[idx] = self.reference.position(t)
        self._target_heading[idx] = np.arctan2(vy, vx)
        self._ref_velocity[idx] = vel
        self._turn_rate[idx] = (vx * ay - vy * ax) / (vx * vx + vy * vy)

    def _observe(self, idx) -> None:
        plant = self.plant
        q = plant.qpos[idx]
        psi = q[:, 2]
        c, s = np.cos(psi), np.sin(psi)
        d = self._target[idx] - q[:, :2]
        e_psi = (self._target_heading[idx] - psi + math.pi) % (2.0 * math.pi) - math.pi
        vel = plant.qvel[idx]
        rv = self._ref_velocity[idx]
        obs = self.obs
        obs[idx, 0], obs[idx, 1] = c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]
        obs[idx, 2], obs[idx, 3] = np.sin(e_psi), np.cos(e_psi)
        obs[idx, 4], obs[idx, 5], obs[idx, 6] = (
            c * vel[:, 0] + s * vel[:, 1],
            -s * vel[:, 0] + c * vel[:, 1],
            vel[:, 2],
        )
        obs[idx, 7], obs[idx, 8] = c * rv[:, 0] + s * rv[:, 1], -s * rv[:, 0] + c * rv[:, 1]
        obs[idx, 9] = self._turn_rate[idx]

    def reward_terms(self, idx=slice(None)) -> collections.OrderedDict:
        """The single task's reward terms of hulls ``idx`` (default: all), each ``(n,)`` in [0, 1]."""
        q, obs = self.plant.qpos[idx], self.obs[idx]
        d = self._target[idx] - q[:, :2]
        distance = np.hypot(d[:, 0], d[:, 1])
        e_psi = np.abs(np.arctan2(obs[:, 2], obs[:, 3]))
        norm = np.clip(2.0 * (self.ctrl[idx] - self.lo) / (self.hi - self.lo) - 1.0, -1.0, 1.0)
        terms = collections.OrderedDict()
        terms["position"] = rewards.tolerance(
            distance, bounds=(0.0, cybership._POSITION_BOUND), margin=cybership._POSITION_MARGIN
        )
        terms["heading"] = rewards.tolerance(
            e_psi, bounds=(0.0, cybership._HEADING_BOUND), margin=cybership._HEADING_MARGIN
        )
        terms["small_control"] = np.mean(
            rewards.tolerance(norm, margin=1.0, value_at_margin=0.0, sigmoid="quadratic"), axis=1
        )
        terms["reward"] = terms["position"] * (1.0 + terms["heading"]) / 2.0 * (4.0 + terms["small_control"]) / 5.0
        return terms

    def reward(self) -> np.ndarray:
        return self.reward_terms()["reward"]

    def observation_dict(self) -> collections.OrderedDict:
        """:attr:`obs` split by key: ``{key: (n, k)}`` (copies)."""
        out, start = collections.OrderedDict(), 0
        for key, size in OBSERVATION.items():
            out[key] = self.obs[:, start : start + size].copy()
            start += size
        return out


class BatchEnvironment:
    """dm_env-style batch API over a :class:`TrackFleet` (see the module docstring).

    ``env = BatchEnvironment(1024, reference="circle", seed=0)``; ``ts = env.reset()``;
    ``ts = env.step(actions)`` with actions ``(n, 2)`` in [-1, 1].  Episode ``i`` is seeded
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

        return specs.BoundedArray((self.fleet.n, 2), np.float64, -1.0, 1.0, name="surge\tyaw_moment")

    def observation_spec(self):
        from dm_env import specs

        return collections.OrderedDict(
            (k, specs.Array((self.fleet.n, size), np.float64, name=k)) for k, size in OBSERVATION.items()
        )

    def close(self) -> None:
        """Stop the fleet's thread pool (dm_env's ``close``; also on leaving a ``with`` block)."""
        self.fleet.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def available_cores() -> int:
    """The CPU cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


__all__ = ["BatchEnvironment", "BatchTimeStep", "TrackFleet", "OBSERVATION", "available_cores"]
