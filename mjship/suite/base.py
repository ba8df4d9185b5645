"""What every mjship suite domain shares: the Physics, the Task base and the scene additions.

Physics
    :class:`VesselPhysics` is a ``dm_control.mujoco.Physics`` with one mjship hull in it.
    ``control.Environment`` steps the physics ``n_sub_steps`` times per action and has no
    hook between the sub-steps, so :meth:`VesselPhysics.step` itself runs, before *every*
    ``mj_step``, the exact coupling of :mod:`mjship.core.vessel` (model ``qacc`` ->
    ``mj_inverse`` -> ``xfrc_applied``) with the environmental load evaluated at that
    sub-step's time and state: nothing is frozen over a control step.  Where the vessel
    has a native hull (its dynamics' ``native_hull``, :mod:`mjship.core.engine`) MuJoCo evaluates the
    hydrodynamics itself at every RK4 stage (MuJoCo's RK4 at the vessel's default step, as a scenario runs), and
    in calm water
    ``nstep`` sub-steps are one ``mj_step(m, d, nstep)`` (:func:`mjship.core.loop.vessel_advance`).

Task
    :class:`VesselTask` maps actions in ``[-1, 1]`` affinely onto each actuator's
    ``ctrlrange`` (read from the MJCF), draws the environmental load's randomness from the
    episode's random state, moves the ``target`` marker to the task's goal every step, and
    builds its reward as a product of ``dm_control.utils.rewards.tolerance`` terms that
    :meth:`VesselTask.reward_terms` hands to the user one by one.
"""

from __future__ import annotations

import collections
import dataclasses
import functools
import math
from pathlib import Path

import mujoco
import numpy as np
from dm_control import mujoco as dm_mujoco
from dm_control.mujoco.wrapper import core as dm_core
from dm_control.rl import control
from dm_control.suite import base
from dm_env import specs

from mjship.core import engine, references
from mjship.core.dynamics import VesselDynamics
from mjship.core.frames import world_to_body, wrap_angle  # noqa: F401  (wrap_angle: used by the domains)
from mjship.core.loop import control_steps, substeps, vessel_advance
from mjship.core.simulate import load_spec
from mjship.core.step_rule import default_step
from mjship.core.vessel import SimulationError, Vessel, check_warnings, hull_length
from mjship.environment.loads import EnvironmentLoad


class VesselPhysicsError(control.PhysicsError, SimulationError):
    """The physics blew up or was handed a non-finite action.

    A :class:`dm_control.rl.control.PhysicsError` (dm_control's code ends the
    episode on it; ``env.reset()`` starts a fresh one) and an
    :class:`mjship.core.vessel.SimulationError` (mjship's own code catches that).
    """


#: Name of the mocap body that shows the task's goal (reference point and heading).
TARGET = "target"

# Target-marker colours for ``visualize_reward``: reward 0 -> _FAR, reward 1 -> _NEAR (RGBA).
_FAR = np.array([0.9, 0.55, 0.1, 0.6])
_NEAR = np.array([0.1, 0.85, 0.3, 0.6])


class VesselPhysics(dm_mujoco.Physics):
    """A dm_control Physics whose hull obeys an mjship :class:`~mjship.core.dynamics.VesselDynamics`.

    Build it with :meth:`from_spec`; ``physics.vessel`` is the :class:`mjship.core.vessel.Vessel`
    on the raw ``mujoco.MjModel`` / ``MjData`` (``physics.model.ptr``, ``physics.data.ptr``).
    A hull whose ``q`` has no ``x``, ``y``, ``psi`` (a free joint) needs a subclass that gives
    :meth:`position`, :meth:`ground_velocity`, :meth:`heading`, :meth:`distance_to_target` and
    :meth:`state_vector`.
    """

    _dynamics: VesselDynamics | None = None
    _load: EnvironmentLoad | None = None
    _vessel: Vessel | None = None
    _vessel_type: type[Vessel] = Vessel
    #: The MjSpec the physics was compiled from, without mjship's plugins (:meth:`from_spec`; None on a
    #: copy made otherwise): what a fleet builds its shards from (:mod:`mjship.core.shard`).
    source_spec: mujoco.MjSpec | None = None
    #: The vessel's default RK4 step [s] that :func:`environment` fits to the control period (None: the
    #: physics keeps its step: one given, or a plant without a native hull).
    rk4_step: float | None = None

    @classmethod
    def from_spec(
        cls,
        spec: mujoco.MjSpec,
        dynamics: VesselDynamics,
        *,
        timestep: float | None = None,
        vessel_type: type[Vessel] = Vessel,
        rk4_step: float | None = None,
    ) -> "VesselPhysics":
        """Compile ``spec`` and attach ``dynamics`` to the hull; ``timestep`` [s] overrides the scene's.

        ``vessel_type`` is the coupling class (:class:`mjship.core.vessel.Vessel`, or a subclass
        such as the rudder ships' ``RudderVessel`` that also drives machinery joints).
        ``rk4_step`` [s]: the vessel's default RK4 step (its ``VesselType.timestep``, issue 20's accuracy
        rule). Where the hull is native (the hydrodynamics inside MuJoCo at every RK4 stage) the physics runs
        MuJoCo's RK4, at ``timestep`` if given, else at ``rk4_step`` fitted to the task's control period by
        :func:`environment` (:func:`mjship.core.step_rule.default_step`, as a scenario's step). Without a
        native hull (no C compiler, or a coupling class of its own) it keeps the scene's Euler and step.
        """
        model = engine.native_model(spec, dynamics) if vessel_type is Vessel else None
        if model is not None:
            vessel_type = engine.native_vessel_type(dynamics)
            engine.disable_idle_contacts(model)
            if rk4_step is not None:
                model.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
        else:
            model = spec.compile()
            rk4_step = None
        if timestep is not None:
            if not (math.isfinite(timestep) and timestep > 0):
                raise ValueError(f"physics timestep must be positive and finite, got {timestep!r}")
            model.opt.timestep = timestep
        physics = cls.from_model(dm_core.MjModel(model))
        physics.attach(dynamics, vessel_type=vessel_type)
        physics.source_spec = spec
        physics.rk4_step = rk4_step if timestep is None else None
        return physics

    def attach(self, dynamics: VesselDynamics, *, vessel_type: type[Vessel] = Vessel) -> None:
        """Make the hull follow ``dynamics`` (its joints and actuators must be in the model)."""
        self._dynamics, self._vessel_type = dynamics, vessel_type
        self._vessel = vessel_type(self.model.ptr, self.data.ptr, dynamics)
        q_names = dynamics.q_names
        if all(n in q_names for n in ("x", "y", "psi")):  # planar joints; a free joint's Physics gives
            self._ix_x, self._ix_y, self._ix_psi = (q_names.index(n) for n in ("x", "y", "psi"))  # its own pose
        hull_body = int(self.model.jnt_bodyid[self.model.name2id(dynamics.joints[0], "joint")])
        self.length = hull_length(self.model.ptr, hull_body)  # [m], scales the tasks' distances
        target = mujoco.mj_name2id(self.model.ptr, mujoco.mjtObj.mjOBJ_BODY, TARGET)
        if target < 0 or self.model.body_mocapid[target] < 0:
            raise ValueError(f"the scene needs a mocap body {TARGET!r} (scene_spec adds it)")
        self._target_mocap = int(self.model.body_mocapid[target])

    def _reload_from_data(self, data):
        super()._reload_from_data(data)
        if self._dynamics is not None:  # a copy or an unpickled physics: rebuild the hull on the new data
            self.attach(self._dynamics, vessel_type=self._vessel_type)

    def copy(self, share_model: bool = False) -> "VesselPhysics":
        new = super().copy(share_model=share_model)
        new.attach(self._dynamics, vessel_type=self._vessel_type)
        new.set_load(self._load)
        new.source_spec = self.source_spec
        return new

    # -- environment -----------------------------------------------------------
    def set_load(self, load: EnvironmentLoad | None) -> None:
        """Environmental load applied at every physics sub-step (``None``: calm water)."""
        self._load = load

    @property
    def load(self) -> EnvironmentLoad | None:
        return self._load

    @property
    def vessel(self) -> Vessel:
        if self._vessel is None:
            raise RuntimeError("no vessel attached: build the physics with VesselPhysics.from_spec")
        return self._vessel

    def step(self, nstep: int = 1) -> None:
        """Advance ``nstep`` physics steps, recomputing every load before each ``mj_step``.

        Raises :class:`VesselPhysicsError` (a dm_control ``PhysicsError`` and an mjship
        ``SimulationError``) on a non-finite model acceleration or a MuJoCo instability
        warning (``mjWARN_BADQACC`` and the like).
        """
        m, d, vessel, load = self.model.ptr, self.data.ptr, self.vessel, self._load
        with self.check_invalid_state():
            try:
                # The load (and an ocean current, ``load.has_current``, which the hull model
                # applies through the relative velocity) at each sub-step's time and state, or one
                # mj_step(nstep) for a native hull in calm water: the sub-steps of every mjship loop
                # (mjship.core.loop).
                vessel_advance(vessel, load, m, d)(nstep)
                check_warnings(d, time=d.time)
            except VesselPhysicsError:
                raise
            except SimulationError as err:
                raise VesselPhysicsError(str(err)) from None
            if self.legacy_step:  # dm_control's convention: position/velocity fields up to date
                mujoco.mj_step1(m, d)

    def render(self, *args, **kwargs):
        """``dm_control`` rendering, with the OpenGL backend chosen now (:mod:`mjship.render.backend`)."""
        from mjship.render import backend

        if backend.select_backend() is not None:
            raise backend.gl_error()
        return super().render(*args, **kwargs)

    # -- named queries -----------------------------------------------------------
    def q(self) -> np.ndarray:
        """Hull coordinates in :attr:`VesselDynamics.q_names` order, e.g. ``[x, y, psi]``."""
        return self.vessel.q

    def nu(self) -> np.ndarray:
        """Body-frame velocities in :attr:`VesselDynamics.nu_names` order, e.g. ``[u, v, r]``."""
        return np.asarray(self.vessel.nu, float)

    def state_vector(self) -> np.ndarray:
        """``[q, nu(, machinery)]``: the measured state handed to ``controllers/``, in
        ``dynamics.state_names`` order (``(6,)`` for the CyberShip, ``(10,)`` for the container ship)."""
        return np.concatenate([self.q(), self.nu(), getattr(self.vessel, "machinery", [])])

    def position(self) -> np.ndarray:
        """World position of the hull ``[x, y]`` [m]."""
        q = self.vessel.q
        return np.array([q[self._ix_x], q[self._ix_y]])

    def ground_velocity(self) -> np.ndarray:
        """World velocity of the hull ``[x_dot, y_dot]`` [m/s] (the rates of its slide joints)."""
        qvel = self.data.qvel[self.vessel.index.dof_slice]
        return np.array([qvel[self._ix_x], qvel[self._ix_y]])

    def heading(self) -> float:
        """Heading ``psi`` [rad] (not wrapped)."""
        return float(self.data.qpos[self.vessel.index.qpos_slice.start + self._ix_psi])

    def actuator_force(self) -> np.ndarray:
        """What the actuators apply: ``ctrl`` clamped to ``ctrlrange`` (physical units)."""
        return np.array(self.vessel.actuator_force())

    def target_position(self) -> np.ndarray:
        """World position ``[x, y]`` [m] of the ``target`` marker (the task's goal)."""
        return self.data.mocap_pos[self._target_mocap, :2].copy()

    def target_heading(self) -> float:
        """Heading [rad] of the ``target`` marker, in (-pi, pi]."""
        w, _, _, z = self.data.mocap_quat[self._target_mocap]
        return 2.0 * math.atan2(z, w) if w >= 0 else 2.0 * math.atan2(-z, -w)

    def set_target(self, position, heading: float) -> None:
        """Put the ``target`` marker at ``position`` ``[x, y]`` [m] facing ``heading`` [rad]."""
        self.data.mocap_pos[self._target_mocap, :2] = position
        self.data.mocap_quat[self._target_mocap] = (math.cos(heading / 2), 0.0, 0.0, math.sin(heading / 2))

    def position_error(self) -> np.ndarray:
        """Target minus hull position, in the hull's body frame ``[e_surge, e_sway]`` [m]."""
        return body_frame(self.target_position() - self.position(), self.heading())

    def distance_to_target(self) -> float:
        """``|target - position|`` [m] (on floats: called every step)."""
        tx, ty = self.data.mocap_pos[self._target_mocap, :2].tolist()
        q = self.data.qpos[self.vessel.index.qpos_slice].tolist()
        return math.hypot(tx - q[self._ix_x], ty - q[self._ix_y])

    def heading_error(self) -> float:
        """Target minus hull heading, wrapped to [-pi, pi) [rad]."""
        return wrap_angle(self.target_heading() - self.heading())


def body_frame(vector, psi: float) -> np.ndarray:
    """World-frame planar ``vector`` ``(2,)`` expressed in a body frame of heading ``psi``."""
    return np.array(world_to_body(vector[0], vector[1], math.cos(psi), math.sin(psi)))


# ------------------------------------------------------------------- the scene
def scene_spec(scene: str | Path, *, hull: str) -> mujoco.MjSpec:
    """The vessel's scene with what the suite needs added: a ``target`` marker and two cameras.

    Parameters
    ----------
    scene : MJCF scene file (vessel, water, light).
    hull : name of the hull body the cameras follow; its length scales the marker and cameras.
    """
    spec = load_spec(scene, plugin=False)  # VesselPhysics.from_spec attaches the dynamics' own plugin
    model = spec.compile()
    body_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, hull)
    if body_id < 0:
        raise ValueError(f"scene {scene} has no body {hull!r}")
    length = hull_length(model, body_id)
    body = spec.body(hull)
    spec.add_material(name="target", rgba=_FAR.tolist())
    target = spec.worldbody.add_body(name=TARGET, mocap=True)
    # Flat, translucent, visual only: a hull-sized footprint with a bow marker showing the heading.
    visual = dict(material="target", contype=0, conaffinity=0, group=1, density=0)
    target.add_geom(
        name="target_footprint",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[0.5 * length, 0.08 * length, 0.002 * length],
        **visual,
    )
    target.add_geom(
        name="target_bow",
        type=mujoco.mjtGeom.mjGEOM_SPHERE,
        size=[0.06 * length, 0, 0],
        pos=[0.5 * length, 0, 0],
        **visual,
    )
    cameras = {c.name for c in spec.cameras}
    if "top" not in cameras:  # top-down, following the hull's position (world-fixed orientation)
        body.add_camera(name="top", pos=[0, 0, 5.0 * length], mode=mujoco.mjtCamLight.mjCAMLIGHT_TRACKCOM)
    if "chase" not in cameras:  # behind and above the hull, looking along its bow, pitched down 20 deg
        pitch = math.radians(20.0)
        xaxis, yaxis = np.array([0.0, -1.0, 0.0]), np.array([math.sin(pitch), 0.0, math.cos(pitch)])
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, np.column_stack([xaxis, yaxis, np.cross(xaxis, yaxis)]).ravel())
        body.add_camera(name="chase", pos=[-2.5 * length, 0, 1.0 * length], quat=quat.tolist())
    return spec


# ----------------------------------------------------------------- the task
def actuator_limits(physics: dm_mujoco.Physics, actuators) -> tuple[np.ndarray, np.ndarray]:
    """``(lo, hi)`` of the named actuators' ``ctrlrange`` (physical units); all must be limited."""
    ids = [physics.model.name2id(a, "actuator") for a in actuators]
    limited = physics.model.actuator_ctrllimited[ids].astype(bool)
    if not limited.all():
        free = [a for a, lim in zip(actuators, limited) if not lim]
        raise ValueError(f"actuators {free} have no ctrlrange: normalised actions need limits")
    lo, hi = physics.model.actuator_ctrlrange[ids].T
    return lo.copy(), hi.copy()


def action_to_ctrl(action, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Map ``action`` in ``[-1, 1]`` (clipped) affinely onto ``[lo, hi]``."""
    a = np.clip(np.asarray(action, float), -1.0, 1.0)
    return lo + 0.5 * (a + 1.0) * (hi - lo)


def ctrl_to_action(ctrl, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Inverse of :func:`action_to_ctrl` (not clipped): physical command -> normalised action."""
    return 2.0 * (np.asarray(ctrl, float) - lo) / (hi - lo) - 1.0


def controller_policy(env: control.Environment, controller, reference=None):
    """A policy ``timestep -> action`` that drives ``env`` with a controller of ``controllers/``.

    Each step ``controller(t, physics.state_vector(), reference)`` gets the physics time [s] and
    the measured state (``dynamics.state_names`` order); its physical command ``(nu_act,)``
    becomes the normalised action over the task's actuator limits, clipped to [-1, 1].
    Build it after ``env.reset()`` when the reference is drawn there.
    """
    physics = env.physics
    lo, hi = env.task.limits(physics)
    return lambda timestep: np.clip(
        ctrl_to_action(controller(physics.time(), physics.state_vector(), reference), lo, hi), -1.0, 1.0
    )


def combined_reward(terms, floors) -> float:
    """The reward of ``terms`` (each in [0, 1]): the product over ``floors`` (term name -> floor
    ``f >= 0``, in order) of ``(f + term) / (f + 1)``.  A term of floor 0 is necessary (the reward
    is 0 without it); a term of floor ``f`` scales the reward between ``f / (f + 1)`` and 1."""
    reward = 1.0
    for name, floor in floors.items():
        reward = reward * (floor + terms[name]) / (floor + 1.0)
    return reward


class VesselTask(base.Task):
    """Base of the suite's tasks on one mjship hull.

    Subclasses implement ``_initialize(physics)`` (the episode's initial state and goal),
    ``_update_target(physics)`` (the goal at the current time), ``_observe(physics)`` and
    ``_reward_terms(physics)`` (an ordered mapping of named terms in [0, 1] whose
    ``"reward"`` entry is the reward, :func:`combined_reward` of the terms and the task's
    ``REWARD_FLOORS``).

    Parameters
    ----------
    actuators : names of the actuators the action drives, in action order.
    time_limit : episode length [s]; the load's randomness is drawn for this long.
    load : environmental load, applied at every physics sub-step (``None``: calm water).
    observe_reward_terms : also put the reward terms into the observation (``reward_terms``).
    random : seed or ``numpy.random.RandomState`` of the episodes.
    """

    #: How the reward combines the terms (:func:`combined_reward`): every term but ``"reward"``, by name.
    REWARD_FLOORS: dict[str, float] = {}

    def __init__(
        self,
        *,
        actuators,
        time_limit: float,
        load: EnvironmentLoad | None = None,
        observe_reward_terms: bool = False,
        random=None,
    ):
        if load is not None and not isinstance(load, EnvironmentLoad):
            raise TypeError(f"load must be an mjship.environment.loads.EnvironmentLoad, got {type(load).__name__}")
        if not (math.isfinite(time_limit) and time_limit > 0):
            raise ValueError(f"time_limit must be positive and finite, got {time_limit!r}")
        self.actuators = tuple(actuators)
        self.time_limit = float(time_limit)
        self.load = load
        self.observe_reward_terms = bool(observe_reward_terms)
        self._limits = None
        super().__init__(random=random)

    # -- actions -------------------------------------------------------------------
    def _actuation(self, physics) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(ids, lo, hi)``: actuator ids in action order and their ``ctrlrange`` (physical units)."""
        if self._limits is None:
            ids = np.array([physics.model.name2id(a, "actuator") for a in self.actuators])
            self._limits = (ids, *actuator_limits(physics, self.actuators))
        return self._limits

    def limits(self, physics) -> tuple[np.ndarray, np.ndarray]:
        """Actuator limits ``(lo, hi)`` in physical units, from the MJCF ``ctrlrange``."""
        return self._actuation(physics)[1:]

    def action_spec(self, physics):
        n = len(self.actuators)
        return specs.BoundedArray(
            shape=(n,),
            dtype=np.float64,
            minimum=np.full(n, -1.0),
            maximum=np.full(n, 1.0),
            name="\t".join(self.actuators),
        )

    def before_step(self, action, physics):
        """Check ``action`` against the spec, then set the actuators' ``ctrl``.

        A wrong shape (also a scalar, or ``(1,)`` for two actuators: never broadcast) is a
        ``ValueError`` naming the spec; a non-finite action a :class:`VesselPhysicsError`
        (dm_control's ``PhysicsError``), raised before anything is stored in ``ctrl``.
        """
        ids, lo, hi = self._actuation(physics)
        try:
            a = np.asarray(action, dtype=float)
        except (TypeError, ValueError):
            raise ValueError(f"action {action!r} is not numeric: expected {self._spec_words()}") from None
        if a.shape != (len(self.actuators),):
            raise ValueError(f"action of shape {a.shape}: expected {self._spec_words()}")
        if not np.all(np.isfinite(a)):
            raise VesselPhysicsError(
                f"non-finite action {a.tolist()} (actuators {', '.join(self.actuators)}); "
                "the episode ends, call reset()"
            )
        physics.data.ctrl[ids] = action_to_ctrl(a, lo, hi)

    def _spec_words(self) -> str:
        n = len(self.actuators)
        return (
            f"BoundedArray(shape=({n},), dtype=float64, minimum=-1, maximum=1), "
            f"one value per actuator ({', '.join(self.actuators)})"
        )

    def normalised_control(self, physics) -> np.ndarray:
        """The actuators' current commands as normalised actions in [-1, 1]."""
        ids, lo, hi = self._actuation(physics)
        return np.clip(ctrl_to_action(physics.data.ctrl[ids], lo, hi), -1.0, 1.0)

    # -- episodes ------------------------------------------------------------------
    def initialize_episode(self, physics):
        self._initialize(physics)
        if self.load is not None:
            # The load gets its own Generator, seeded from the episode's random state.
            self.load.reset(np.random.default_rng(self.random.randint(0, 2**31 - 1, size=4)), self.time_limit + 1.0)
        physics.set_load(self.load)
        super().initialize_episode(physics)  # -> after_step: target and colours

    def after_step(self, physics):
        self._update_target(physics)
        if self.visualize_reward:
            blend = float(np.clip(self.get_reward(physics), 0.0, 1.0)) ** 4
            physics.named.model.mat_rgba["target"] = blend * _NEAR + (1.0 - blend) * _FAR

    # -- observations and rewards -----------------------------------------------------
    def get_observation(self, physics):
        obs = self._observe(physics)
        if self.observe_reward_terms:
            obs["reward_terms"] = np.array(list(self.reward_terms(physics).values()))
        return obs

    def reward_terms(self, physics) -> collections.OrderedDict:
        """Every reward term in [0, 1], by name; ``"reward"`` is the reward itself."""
        return self._reward_terms(physics)

    def get_reward(self, physics) -> float:
        return float(self._reward_terms(physics)["reward"])


# ------------------------------------------------------------ the environment
def environment(
    physics: VesselPhysics,
    task: VesselTask,
    *,
    time_limit: float,
    control_timestep: float,
    environment_kwargs: dict | None = None,
) -> control.Environment:
    """A ``control.Environment`` whose control step is a checked whole number of physics steps.

    ``environment_kwargs`` go to ``control.Environment``; ``control_timestep`` or
    ``n_sub_steps`` there replace the task's control period.  Raises ``ValueError`` when the
    physics timestep does not divide the control period, or the period the time limit.
    """
    kwargs = dict(environment_kwargs or {})
    if "n_sub_steps" in kwargs and "control_timestep" in kwargs:
        raise ValueError("environment_kwargs: give control_timestep or n_sub_steps, not both")
    if physics.rk4_step is not None and "n_sub_steps" not in kwargs:
        physics.model.opt.timestep = default_step(physics.rk4_step, kwargs.get("control_timestep", control_timestep))
    dt = physics.timestep()
    if "n_sub_steps" in kwargs:
        n = kwargs["n_sub_steps"]
        if not (isinstance(n, (int, np.integer)) and n >= 1):
            raise ValueError(f"n_sub_steps must be a positive integer, got {n!r}")
        period = n * dt
    else:
        period = kwargs.setdefault("control_timestep", control_timestep)
        substeps(dt, period)  # raises: "timestep ... does not divide the control period ..."
    n_control = control_steps(time_limit, period, name="time_limit")
    env = control.Environment(physics, task, time_limit=time_limit, **kwargs)
    # control.Environment counts steps against time_limit / period in floating point, which
    # gives one step too many when the quotient rounds up (1.1 / 0.1 = 11.000000000000002).
    env._step_limit = n_control
    return env


@dataclasses.dataclass(frozen=True)
class Shifted(references.Reference):
    """``base`` started ``t0`` seconds into itself: ``p(t) = base.p(t + t0)``."""

    base: references.Reference
    t0: float

    def _derivatives(self, t, order, xp=np):
        return self.base._derivatives(t + self.t0, order, xp)


class PathStart:
    """The start of a tracking episode, for a task with ``period``, ``_base_reference``, ``position_noise``
    [m] and ``heading_noise`` [rad]: a random point of the path, a pose near it and a forward speed."""

    def draw_start(self, random) -> tuple[float, list[float], list[float]]:
        """An episode's start drawn from ``random``: ``(t0, q0, nu0)``, the shift into the path [s],
        the pose ``[x, y, psi]`` and the body velocity ``[u, 0, 0]`` (the fleet draws the same way)."""
        t0 = float(random.uniform(0.0, self.period))  # type: ignore[attr-defined]
        ref = Shifted(self._base_reference, t0)  # type: ignore[attr-defined]
        radius = self.position_noise * math.sqrt(random.uniform())  # type: ignore[attr-defined]
        angle = random.uniform(-math.pi, math.pi)
        x, y = ref.position(0.0) + radius * np.array([math.cos(angle), math.sin(angle)])
        noise = self.heading_noise  # type: ignore[attr-defined]
        psi = float(ref.path_heading(0.0)) + random.uniform(-noise, noise)
        u = float(ref.path_speed(0.0)) * random.uniform(0.5, 1.0)
        return t0, [x, y, psi], [u, 0.0, 0.0]

    def _initialize(self, physics):
        t0, q0, nu0 = self.draw_start(self.random)  # type: ignore[attr-defined]
        self.reference = Shifted(self._base_reference, t0)  # type: ignore[attr-defined]
        physics.vessel.set_state(q0, nu0)


def task_variant(vessel: str, name: str, func, **fixed):
    """Register ``func`` with ``fixed`` arguments as task ``name`` (a partial, not a copied body)."""
    variant = functools.partial(func, **fixed)
    variant.__name__ = name
    variant.__doc__ = f"{vessel} {name.replace('_', ' ')}: {func.__doc__.splitlines()[0]}"
    return variant
