"""A suite tracking task for N hulls on MJX, every step on the JAX device: physics, observation, reward, autoreset.

:class:`MjxTrackFleet` is :class:`mjship.gym.fleet.TrackFleet`'s task (the same ``domain``, ``task`` and task
keyword arguments, the same single environment read for every number) with its whole control step one jitted
JAX function of a device-resident :class:`EnvState`:

* the physics: :class:`mjship.mjx.fleet.MjxFleet`'s RK4 (the hull in JAX at every stage, MJX's actuator
  loads), ``n_sub`` physics steps a control period with the command held, each hull's clock advanced as
  ``mj_step`` advances it (``time += timestep``);
* the target, observation and reward: the CPU fleet's own functions (:func:`mjship.gym.fleet.path_targets`,
  :func:`mjship.gym.fleet.track_observation`, :meth:`mjship.suite.tracking.Track.fleet_reward_terms`) given
  ``jax.numpy`` and :func:`tolerance` (dm_control's ``rewards.tolerance`` for the gaussian and quadratic sigmoids);
* autoreset (Gymnasium's ``NEXT_STEP``): the step after an episode ended returns its first observation of a
  new episode, reward 0, neither terminated nor truncated, the new start drawn on the device.

Episode starts are drawn as the single task draws them (:meth:`mjship.suite.base.PathStart.draw_start`: a
start ``t0 ~ U(0, period)`` along the path, a point within ``position_noise`` of it, uniform over the disc,
a heading off the tangent by up to ``heading_noise``, a forward speed of 0.5-1 times the path's), from each
hull's own ``jax.random`` key: hull ``i`` of ``reset(seed=s)`` is seeded ``s + i`` (a list: one seed each) and
draws the same starts whatever the fleet's size.  The draws are JAX's, not numpy's: the same seed gives
another episode than :class:`~mjship.gym.fleet.TrackFleet`'s.  :meth:`MjxTrackFleet.reset_to` starts given
episodes (the CPU fleet's, for a comparison): from the same starts the two are the same to round-off over a
120 s closed loop (``tests/mjx/test_mjx_vector.py``).

Covered: every tracking task with a vector environment (``mjship.gym.fleet.vector_tasks``: the CyberShip's, the
Otter's in 3 and 6 degrees of freedom, the supply vessel's; a free hull observed as the CPU fleet observes it, its
attitude and rates too), in calm water, a constant current (a load whose ``constant_flow`` is true), a
:class:`~mjship.environment.waves.Waves` sea, or the sum of a sea and constant currents.  A sea is drawn on the
device at each episode start (its harmonics: one frequency uniform in each of the band's bins, a uniform phase,
the amplitude of the sea's spectrum, as ``spectra.draw_harmonics`` draws them, from the episode's key) and its
first-order and mean-drift loads are evaluated on the device before every physics step at the hull's clock and
pose (:func:`mjship.environment.waves.first_order_wrench`, the CPU sea's own function), written as the world
wrench at the centre of mass (``xfrc_applied``, held over the step's RK4 stages as MuJoCo holds it), as the CPU
fleet's sub-steps do (planar hulls; a sea on the 6-DOF hull is refused).  Refused with one line: any other load
(wind, paper B's disturbance, a varying current, a subclass of a load).  MuJoCo resets a
hull whose acceleration passes 1e10 (a failure on the CPU fleet); here such a hull runs on until its state
or observation is not finite (then terminated).

Two faces: :class:`MjxTrackVectorEnv`, a ``gymnasium.vector.VectorEnv`` whose arrays stay on the device
(``jax.Array``), and :class:`MjxBatchEnvironment`, dm_env-style (:class:`mjship.gym.fleet.BatchTimeStep`
of device arrays).
"""

from __future__ import annotations

import collections
import copy
from functools import partial
from typing import NamedTuple

import dm_env
import jax
import jax.numpy as jnp
import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from mjship import suite
from mjship.core.engine_fleet import planar_world_wrench
from mjship.environment.loads import SumOfLoads
from mjship.environment.waves import Waves, first_order_wrench, sea_tables
from mjship.gym.env import SPACE_DTYPE
from mjship.gym.fleet import (
    FREE_OBSERVATION,
    OBSERVATION,
    BatchEnvironment,
    BatchTimeStep,
    path_targets,
    resolve_task,
    track_observation,
)
from mjship.gym.vector import _single_spaces, check_modes
from mjship.mjx import hull as jhull
from mjship.mjx.fleet import MjxFleet


def tolerance(x, bounds=(0.0, 0.0), margin=0.0, sigmoid="gaussian", value_at_margin=0.1):
    """``dm_control.utils.rewards.tolerance`` on JAX arrays, for the gaussian and quadratic sigmoids: 1 inside
    ``bounds``, else the sigmoid of the distance to them over ``margin``, ``value_at_margin`` at one margin."""
    lower, upper = bounds
    in_bounds = (lower <= x) & (x <= upper)
    if margin == 0:
        return jnp.where(in_bounds, 1.0, 0.0)
    d = jnp.where(x < lower, lower - x, x - upper) / margin
    if sigmoid == "gaussian":
        scale = np.sqrt(-2 * np.log(value_at_margin))
        value = jnp.exp(-0.5 * (d * scale) ** 2)
    elif sigmoid == "quadratic":
        scaled = d * np.sqrt(1 - value_at_margin)
        value = jnp.where(jnp.abs(scaled) < 1, 1 - scaled**2, 0.0)
    else:
        raise ValueError(f"sigmoid {sigmoid!r} has no JAX version here (gaussian, quadratic)")
    return jnp.where(in_bounds, 1.0, value)


class EnvState(NamedTuple):
    """The fleet's state on the device, every field over the hulls (leading axis ``n``)."""

    qpos: jax.Array  # (n, 3) the planar joints [x, y, psi] [m, m, rad]; a free joint's (n, 7) [m, quaternion]
    qvel: jax.Array  # (n, 3) their velocities [m/s, m/s, rad/s]; a free joint's (n, 6) (world linear, body angular)
    time: jax.Array  # (n,) each episode's clock [s] (MuJoCo's: time += timestep a physics step)
    t0: jax.Array  # (n,) each episode's start along the reference [s]
    steps: jax.Array  # (n,) control steps since each episode began
    ctrl: jax.Array  # (n, k) the held command in action order, physical units
    obs: jax.Array  # (n, dim) float64 observation
    key: jax.Array  # (n, 2) each hull's jax.random key (raw uint32 words)
    restart: jax.Array  # (n,) bool: the episode ended at the last step and restarts at the next
    sea: dict  # each hull's drawn sea (mjship.environment.waves.sea_tables, (n, components) arrays); {}: no waves


def device_loads(load) -> tuple[Waves | None, np.ndarray]:
    """A task's ``load`` as the device takes it: ``(waves, current)``, its :class:`Waves` (or None) and the
    constant world current [Vx, Vy] [m/s] of the rest; ``ValueError`` (one line) for any other load."""
    if load is None:
        return None, np.zeros(2)
    parts = list(load.loads) if type(load) is SumOfLoads else [load]
    waves = [part for part in parts if type(part) is Waves]
    rest = [part for part in parts if type(part) is not Waves]
    if len(waves) > 1 or not all(getattr(part, "constant_flow", False) for part in rest):
        raise ValueError(
            "load: the MJX vector environment takes calm water, a constant current, one Waves sea or their sum "
            "(wind, paper B's disturbance and varying currents are not on the device)"
        )
    if waves and waves[0].frame.has_roll:
        raise ValueError("load: the MJX vector environment's Waves act on a planar hull (frame without roll)")
    current = np.zeros(2)
    for part in rest:
        if getattr(part, "has_current", False):
            current = current + np.asarray(part.current(0.0, np.zeros(3)), float)
    return (waves[0] if waves else None), current


def _keys(seeds) -> jax.Array:
    """One raw ``jax.random.PRNGKey`` a seed (any non-negative integer below 2**64)."""
    seeds = [int(s) for s in seeds]
    for s in seeds:
        if not 0 <= s < 2**64:
            raise ValueError(f"seed must be a non-negative integer below 2**64, got {s}")
    return jax.vmap(jax.random.PRNGKey)(jnp.asarray(np.array(seeds, np.uint64)))


class MjxTrackFleet:
    """N episodes of a suite tracking task on MJX (see the module docstring).

    Parameters: ``n`` hulls; ``domain``, ``task``, ``reference`` and ``**task_kwargs`` as for
    :class:`mjship.gym.fleet.TrackFleet` (``time_limit`` [s], ``control_timestep`` [s], ``physics_timestep`` [s],
    ``params``, ``position_noise`` [m], ``heading_noise`` [rad], ``load``, ``observe_reward_terms``).

    The physics is float64 (the C plugin's ``mjtNum``): making a fleet switches JAX to float64 for the whole
    process (``jax_enable_x64``, :func:`mjship.mjx.hull.enable_x64`), so arrays a learner then makes without a
    dtype are float64 too (slower on most GPUs: give them ``jnp.float32``).
    """

    def __init__(self, n: int, *, domain: str | None = None, task: str | None = None, reference=None, **task_kwargs):
        if not (isinstance(n, (int, np.integer)) and n >= 1):
            raise ValueError(f"n must be a positive integer, got {n!r}")
        if "random" in task_kwargs:
            raise ValueError("seed the fleet with reset(seed=...), not random=")
        self.domain, self.task_name = resolve_task(domain, task, reference)
        self.single = suite.load(self.domain, self.task_name, task_kwargs=task_kwargs)  # checks every argument
        self.task, physics = self.single.task, self.single.physics
        if not getattr(physics.vessel, "native", False):
            raise ValueError(
                "the MJX vector environment reads the native hull plugin's model, which could not be built"
            )
        self.waves, self.current = device_loads(self.task.load)
        if self.waves is not None and self.waves.hs == 0.0:
            self.waves = None  # a calm sea: no load (Waves.wrench's zeros)
        jhull.enable_x64()  # the arguments are good: the physics is float64 from here on
        self.n = int(n)
        self.n_sub = int(round(self.single.control_timestep() / physics.timestep()))
        self.step_limit = int(self.single._step_limit)
        self.control_timestep, self.time_limit = float(self.single.control_timestep()), self.task.time_limit
        model = copy.copy(physics.model.ptr)
        plain = physics.source_spec.compile()  # the same MJCF without the plugin, as MJX takes it
        self.mjx = MjxFleet(model, plain)
        self.free = self.mjx.nq == 7  # a free-joint hull (the 6-DOF Otter); else planar slide, slide, hinge
        if self.free and self.waves is not None:
            raise ValueError("load: the MJX vector environment's Waves act on a planar hull (not a free joint)")
        ids, lo, hi = self.task._actuation(physics)
        self._ids, self.lo, self.hi = np.asarray(ids), np.asarray(lo, float), np.asarray(hi, float)
        self.nu = int(model.nu)
        self._body = int(np.flatnonzero(model.body_plugin >= 0)[0])  # the hull's (MjxFleet checked it)
        self._rg, self._nbody = np.array(model.body_ipos[self._body, :2]), int(model.nbody)  # COM from CO, body frame
        self.observation_sizes = collections.OrderedDict(OBSERVATION)
        if self.free:
            self.observation_sizes.update((key, len(v)) for key, v in FREE_OBSERVATION.items())
        self._observe_terms = self.task.observe_reward_terms
        if self._observe_terms:
            self.observation_sizes["reward_terms"] = len(self.task.reward_terms(physics))
        if list(self.single.observation_spec()) != list(self.observation_sizes):
            raise ValueError(
                f"{self.domain} {self.task_name}: observation {list(self.single.observation_spec())} "
                "is not a tracking task's"
            )
        self.term_names = list(self.task.reward_terms(physics))
        self.reference = self.task._base_reference
        self.state: EnvState | None = None
        self.valid = None  # (n,) bool after a step: False where a hull failed or restarted at it

    # -- pure device functions (jitted; ``self`` holds only constants) ---------------------------------------
    def _start(self, key):
        """One hull's episode start from its key: ``(key, t0, qpos, qvel, sea)`` (PathStart.draw_start's draws;
        the sea, where the task has waves, :meth:`_draw_sea`)."""
        key, *parts = jax.random.split(key, 7)
        task = self.task
        t0 = jax.random.uniform(parts[0], (), minval=0.0, maxval=task.period)
        radius = task.position_noise * jnp.sqrt(jax.random.uniform(parts[1], ()))
        angle = jax.random.uniform(parts[2], (), minval=-np.pi, maxval=np.pi)
        (x, y), heading, (vx, vy), _ = path_targets(jnp, self.reference, t0)
        noise = task.heading_noise
        psi = heading + jax.random.uniform(parts[3], (), minval=-noise, maxval=noise)
        u = jnp.hypot(vx, vy) * jax.random.uniform(parts[4], (), minval=0.5, maxval=1.0)
        q = jnp.array([x + radius * jnp.cos(angle), y + radius * jnp.sin(angle), psi])
        sea = {} if self.waves is None else self._draw_sea(parts[5])
        qpos, qvel = self._place(q, jnp.array([u, 0.0, 0.0]))
        return key, t0, qpos, qvel, sea

    def _draw_sea(self, key) -> dict:
        """One sea from ``key``, as ``spectra.draw_harmonics`` draws one: ``n`` equal bins of the band, a frequency
        uniform in each, a phase uniform on [0, 2 pi), the amplitude ``sqrt(2 S(w) dw)``; its tables."""
        w = self.waves
        lo, hi = w.band
        n = w.n_components
        dw = (hi - lo) / n
        k_omega, k_phase = jax.random.split(key)
        omega = lo + dw * (jnp.arange(n) + jax.random.uniform(k_omega, (n,)))
        phase = jax.random.uniform(k_phase, (n,), minval=0.0, maxval=2.0 * np.pi)
        amplitude = jnp.sqrt(2.0 * w.spectrum(omega, xp=jnp) * dw)
        return sea_tables(omega, amplitude, phase, hull=w.hull, rho=w.rho, xp=jnp)

    def _xfrc(self, sea, t, q):
        """The sea's load on one hull at clock ``t`` and pose ``q`` as ``xfrc_applied`` (nbody, 6): the body-frame
        ``(X, Y, N)`` about CO written as the world wrench at the centre of mass (EngineFleet.substep's)."""
        w = self.waves
        x, y, psi = q[0], q[1], q[2]
        big_x, big_y, big_n = first_order_wrench(
            sea, t, x, y, psi, direction=w.direction, hull=w.hull, xp=jnp, bounded=False
        )
        if w.drift_coefficient:
            chi = w.direction - psi
            drift_x, drift_y = w._drift(jnp.cos(chi), jnp.sin(chi), sea["m0"])
            big_x, big_y = big_x + drift_x, big_y + drift_y
        fx, fy, mz = planar_world_wrench(jnp, psi, (big_x, big_y, big_n), self._rg)
        return jnp.zeros((self._nbody, 6)).at[self._body, jnp.array([0, 1, 5])].set(jnp.stack([fx, fy, mz]))

    def _place(self, q, nu):
        """One hull's joints ``(qpos, qvel)`` at planar pose ``q`` = ``[x, y, psi]`` with body velocity ``nu`` =
        ``[u, v, r]``: the planar joints' (PlanarDynamics.qvel_from_nu), or a free joint's level at the waterline
        (Otter6Dynamics.fleet_start: the quaternion of a yaw, world linear and body angular velocity)."""
        c, s = jnp.cos(q[2]), jnp.sin(q[2])
        world = jnp.stack([c * nu[0] - s * nu[1], s * nu[0] + c * nu[1]])
        if not self.free:
            return q, jnp.concatenate([world, nu[2:3]])
        zero = 0.0 * c
        qpos = jnp.stack([q[0], q[1], zero, jnp.cos(q[2] / 2), zero, zero, jnp.sin(q[2] / 2)])
        return qpos, jnp.stack([world[0], world[1], zero, zero, zero, nu[2]])

    def _measured(self, qpos, qvel):
        """A free hull's measured state of its joints (Otter6Dynamics.fleet_state's columns, psi in (-pi, pi]):
        ``(pose, body velocity, attitude)``: ``[x, y, psi]``, ``[u, v, r]`` and ``[z, phi, theta, w, p, q]``."""
        w, x, y, z = qpos[3], qpos[4], qpos[5], qpos[6]  # six_dof.euler_rows' zyx angles (a vessel module)
        r20 = 2 * (x * z - w * y)
        r21, r22 = 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)
        r10, r00 = 2 * (x * y + w * z), 1 - 2 * (y * y + z * z)
        phi, theta, psi = jnp.arctan2(r21, r22), -jnp.arcsin(jnp.clip(r20, -1.0, 1.0)), jnp.arctan2(r10, r00)
        lin = jhull.quat_to_mat(qpos[3:7]).T @ qvel[:3]  # R' v: the body-frame linear velocity
        pose = jnp.stack([qpos[0], qpos[1], psi])
        return pose, jnp.stack([lin[0], lin[1], qvel[5]]), jnp.stack([qpos[2], phi, theta, lin[2], qvel[3], qvel[4]])

    def _observe(self, qpos, qvel, time, t0, ctrl):
        """Observations ``(n, dim)`` and reward terms ``{name: (n,)}`` of hulls in the given state."""
        target, heading, ref_velocity, turn_rate = path_targets(jnp, self.reference, time + t0)
        if self.free:
            pose, body, attitude = jax.vmap(self._measured)(qpos, qvel)
            velocity = {"body_velocity": body}
        else:
            pose, attitude, velocity = qpos, None, {"qvel": qvel}
        columns, e_psi = track_observation(
            jnp, pose, jnp.stack(target, -1), heading, jnp.stack(ref_velocity, -1), turn_rate, **velocity
        )
        if attitude is not None:
            columns = columns + [attitude[:, k] for k in range(attitude.shape[1])]
        d = jnp.stack(target, -1) - qpos[:, :2]
        terms = self.task.fleet_reward_terms(
            jnp.hypot(d[:, 0], d[:, 1]), e_psi, ctrl, self.lo, self.hi, xp=jnp, tolerance=tolerance
        )
        if self._observe_terms:
            columns = columns + list(terms.values())
        return jnp.stack(columns, axis=1), terms

    def _fresh(self, key):
        """New episodes from keys ``(n, 2)``: ``(key, qpos, qvel, time, t0, steps, ctrl, sea)`` at their starts."""
        key, t0, qpos, qvel, sea = jax.vmap(self._start)(key)
        m = key.shape[0]
        return key, qpos, qvel, jnp.zeros(m), t0, jnp.zeros(m, jnp.int64), jnp.zeros((m, len(self._ids))), sea

    @partial(jax.jit, static_argnums=0)
    def _reset(self, key) -> EnvState:
        key, qpos, qvel, time, t0, steps, ctrl, sea = self._fresh(key)
        obs, _ = self._observe(qpos, qvel, time, t0, ctrl)
        return EnvState(qpos, qvel, time, t0, steps, ctrl, obs, key, jnp.zeros(key.shape[0], bool), sea)

    @partial(jax.jit, static_argnums=0)
    def _placed(self, key, t0, qpos, nu, sea) -> EnvState:
        m = qpos.shape[0]
        time, steps, ctrl = jnp.zeros(m), jnp.zeros(m, jnp.int64), jnp.zeros((m, len(self._ids)))
        qpos, qvel = jax.vmap(self._place)(qpos, nu)
        obs, _ = self._observe(qpos, qvel, time, t0, ctrl)
        return EnvState(qpos, qvel, time, t0, steps, ctrl, obs, key, jnp.zeros(m, bool), sea)

    @partial(jax.jit, static_argnums=0)
    def _step(self, state: EnvState, actions):
        """One control period of every hull, then the restart of the episodes that ended at the last one."""
        a = jnp.asarray(actions, jnp.float64).reshape(state.ctrl.shape)
        bad_action = ~jnp.isfinite(a).all(axis=1)  # ends that hull's episode, never clipped to a limit
        a = jnp.clip(jnp.where(bad_action[:, None], 0.0, a), -1.0, 1.0)
        ctrl = self.lo + 0.5 * (a + 1.0) * (self.hi - self.lo)
        force = jnp.zeros((ctrl.shape[0], self.nu)).at[:, self._ids].set(ctrl)
        fleet, h, current = self.mjx, self.mjx.timestep, jnp.asarray(self.current)

        def period(qpos, qvel, time, command, sea):
            def one(_, s):
                xfrc = None if self.waves is None else self._xfrc(sea, s[2], s[0])  # at the step's start
                q, v = fleet.rk4(fleet.params, s[0], s[1], command, current, xfrc)
                return q, v, s[2] + h

            return jax.lax.fori_loop(0, self.n_sub, one, (qpos, qvel, time))

        qpos, qvel, time = jax.vmap(period)(state.qpos, state.qvel, state.time, force, state.sea)
        steps = state.steps + 1
        obs, terms = self._observe(qpos, qvel, time, state.t0, ctrl)
        failed = bad_action | ~jnp.isfinite(qpos).all(1) | ~jnp.isfinite(qvel).all(1) | ~jnp.isfinite(obs).all(1)
        reward = jnp.where(failed, 0.0, terms["reward"])
        obs = jnp.where(failed[:, None], state.obs, obs)
        timed_out = steps >= self.step_limit
        # NEXT_STEP autoreset: the episodes that ended at the last step start anew (this step of theirs is dropped)
        restart = state.restart
        key, q0, v0, time0, t00, steps0, ctrl0, sea0 = self._fresh(state.key)
        obs0, _ = self._observe(q0, v0, time0, t00, ctrl0)

        def pick(fresh, stepped):
            mask = restart.reshape((-1,) + (1,) * (stepped.ndim - 1))
            return jnp.where(mask, fresh, stepped)

        key = pick(key, state.key)
        qpos, qvel, time, t0 = pick(q0, qpos), pick(v0, qvel), pick(time0, time), pick(t00, state.t0)
        steps, ctrl, obs = pick(steps0, steps), pick(ctrl0, ctrl), pick(obs0, obs)
        sea = jax.tree_util.tree_map(pick, sea0, state.sea)
        reward = jnp.where(restart, 0.0, reward)
        terminated = failed & ~restart
        truncated = timed_out & ~restart & ~terminated
        new = EnvState(qpos, qvel, time, t0, steps, ctrl, obs, key, terminated | truncated, sea)
        terms = {name: value for name, value in terms.items() if name != "reward"}
        valid = ~(failed | restart)  # this step's info means something (TrackVectorEnv's Gymnasium masks)
        return new, reward, terminated, truncated, terms, valid

    # -- the host's side -----------------------------------------------------------------------------
    def reset(self, seed=None) -> EnvState:
        """New episodes for every hull: hull ``i`` seeded ``seed + i`` (a list: ``seed[i]``); ``None``: each hull's
        key continues from the last reset (the first: seeds drawn from the operating system)."""
        if seed is None:
            if self.state is None:
                key = _keys(np.random.default_rng().integers(0, 2**63, self.n))
            else:
                key = self.state.key
        else:
            seeds = [int(seed) + i for i in range(self.n)] if np.ndim(seed) == 0 else [int(s) for s in seed]
            if len(seeds) != self.n:
                raise ValueError(f"need {self.n} seeds, got {len(seeds)}")
            key = _keys(seeds)
        self.state = self._reset(key)
        return self.state

    def reset_to(self, t0, q, nu, seas=None) -> EnvState:
        """Episodes from given starts: ``t0`` (n,) [s] along the path, pose ``q`` (n, 3) [m, m, rad] and body
        velocity ``nu`` (n, 3) [m/s, m/s, rad/s] (e.g. a :class:`~mjship.gym.fleet.TrackFleet`'s after its reset);
        where the task has waves, ``seas``: each hull's drawn harmonics (n ``spectra.Harmonics``, e.g. the CPU
        fleet's ``Waves.components``)."""
        key = self.state.key if self.state is not None else _keys(range(self.n))
        arrays = [jnp.asarray(np.asarray(a, float)) for a in (t0, q, nu)]
        sea: dict = {}
        if self.waves is not None:
            if seas is None or len(seas) != self.n:
                raise ValueError(f"this task has waves: give reset_to the {self.n} hulls' seas")
            w = self.waves
            tables = [sea_tables(h.omega, h.amplitude, h.phase, hull=w.hull, rho=w.rho) for h in seas]
            sea = {name: jnp.asarray(np.stack([t[name] for t in tables])) for name in tables[0]}
        self.state = self._placed(key, *arrays, sea)
        return self.state

    def step(self, actions):
        """One control step of every hull under ``actions`` (n, k) in [-1, 1]: ``(reward, terminated, truncated,
        terms)``, device arrays; :attr:`state` (its ``obs``, float64) updated."""
        if self.state is None:
            raise RuntimeError("call reset() before step()")
        self.state, reward, terminated, truncated, terms, self.valid = self._step(self.state, actions)
        return reward, terminated, truncated, terms

    def observation_dict(self) -> collections.OrderedDict:
        """The observation split by key: ``{key: (n, k)}`` device arrays."""
        out, start = collections.OrderedDict(), 0
        for key, size in self.observation_sizes.items():
            out[key] = self.state.obs[:, start : start + size]
            start += size
        return out


class MjxTrackVectorEnv(VectorEnv):
    """``num_envs`` episodes of a suite tracking task on MJX: a ``gymnasium.vector.VectorEnv`` of device arrays.

    As :class:`mjship.gym.vector.TrackVectorEnv` (the same spaces, ``reset(seed=s)`` seeding sub-environment ``i``
    with ``s + i``, autoreset ``NEXT_STEP``, ``terminated`` on a failure or a non-finite action, ``truncated`` at
    the time limit, float32 observations and float64 rewards, ``info["reward_<term>"]``), but every array it
    returns is a ``jax.Array`` on the device and the episodes are :class:`MjxTrackFleet`'s (JAX's draws).
    ``info`` after a step: ``"time"`` [s] and every reward term as ``"reward_<term>"``, each with Gymnasium's
    ``"_<key>"`` mask, False for a sub-environment that failed or restarted at this step (as the CPU one's).
    ``autoreset_mode`` other than ``NEXT_STEP`` is refused; the CPU fleet's ``threads``, ``shard`` and
    ``fast_timer`` do not apply here and are refused naming the key.  Making one switches JAX to float64 for the
    process (:class:`MjxTrackFleet`).
    """

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": []}

    def __init__(
        self,
        num_envs: int,
        *,
        domain=None,
        task=None,
        reference=None,
        render_mode=None,
        autoreset_mode: AutoresetMode | str | None = None,
        **task_kwargs,
    ):
        check_modes(render_mode, autoreset_mode)
        for key in ("threads", "shard", "fast_timer"):
            if key in task_kwargs:
                raise ValueError(f"{key}: a setting of the CPU vector env (engine='mujoco'); the MJX one has none")
        self.fleet = MjxTrackFleet(num_envs, domain=domain, task=task, reference=reference, **task_kwargs)
        self.num_envs = self.fleet.n
        self.single_observation_space, self.single_action_space = _single_spaces(self.fleet)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.render_mode = None

    def reset(self, *, seed=None, options=None):
        if seed is not None:
            super().reset(seed=int(seed) if np.ndim(seed) == 0 else int(list(seed)[0]))
        state = self.fleet.reset(seed)
        return state.obs.astype(SPACE_DTYPE), {}

    def step(self, actions):
        reward, terminated, truncated, terms = self.fleet.step(actions)
        state, valid = self.fleet.state, self.fleet.valid
        info = {"time": state.time, "_time": valid}
        for name, value in terms.items():
            info[f"reward_{name}"], info[f"_reward_{name}"] = value, valid
        return state.obs.astype(SPACE_DTYPE), reward, terminated, truncated, info


class MjxBatchEnvironment(BatchEnvironment):
    """dm_env-style batch API over an :class:`MjxTrackFleet`, as :class:`mjship.gym.fleet.BatchEnvironment` (its
    specs and ``with`` block): ``reset()`` / ``step(actions)`` return a :class:`~mjship.gym.fleet.BatchTimeStep` of
    device arrays; an episode that was ``LAST`` restarts at the next step (FIRST, reward 0, discount 1); discount 0
    where it failed."""

    def __init__(self, n: int, *, seed: int | None = None, seeds=None, **fleet_kwargs):
        self.fleet = MjxTrackFleet(n, **fleet_kwargs)
        self._seed = seeds if seeds is not None else seed
        self._started = False

    def reset(self) -> BatchTimeStep:
        self.fleet.reset(self._seed if not self._started else None)
        self._started = True
        n = self.fleet.n
        first = jnp.full(n, int(dm_env.StepType.FIRST))
        return BatchTimeStep(first, jnp.zeros(n), jnp.ones(n), self.fleet.observation_dict())

    def step(self, actions) -> BatchTimeStep:
        if self.fleet.state is None:
            return self.reset()
        restart = self.fleet.state.restart
        reward, terminated, truncated, _ = self.fleet.step(actions)
        step_type = jnp.where(
            restart,
            int(dm_env.StepType.FIRST),
            jnp.where(terminated | truncated, int(dm_env.StepType.LAST), int(dm_env.StepType.MID)),
        )
        discount = jnp.where(terminated, 0.0, 1.0)
        return BatchTimeStep(step_type, reward, discount, self.fleet.observation_dict())

    def close(self) -> None:
        """dm_env's ``close`` (also on leaving a ``with`` block): the device fleet holds no threads or files."""


__all__ = ["device_loads", "EnvState", "MjxBatchEnvironment", "MjxTrackFleet", "MjxTrackVectorEnv", "tolerance"]
