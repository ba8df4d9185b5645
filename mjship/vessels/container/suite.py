"""Container domain: the 175 m Son & Nomoto container ship with roll, steered by its rudder.

Tasks
    ``course_keep``: hold a course a few degrees from the initial heading.
    ``turn``: change course by 30 to 90 degrees to either side, without heeling much.
    ``track_route``: follow a random multi-leg waypoint route; the goal shown and observed is
    the line-of-sight (LOS) point of :mod:`mjship.controllers.los` (lookahead by default,
    ``psi_LOS = gamma - atan(e / Delta)``; paper A's enclosure LOS with ``guidance="enclosure"``).

The plant is :class:`mjship.vessels.container.dynamics.ContainerShip` in :class:`mjship.vessels.container.plant.RudderVessel`
(hull, steering machine and shaft applied exactly every physics step).  The action is the
rudder command, normalised to [-1, 1] over the steering machine's angle limit (the rudder's
``ctrlrange``); the rudder follows it through the servo's rate limit.  The shaft turns at
``shaft_rpm`` throughout.  Positive rudder turns the ship clockwise (``r < 0``), see
:mod:`mjship.vessels.container.dynamics`.

Observations: heading error to the goal (sine, cosine), body velocities ``[u, v, p, r]``
[m/s, m/s, rad/s, rad/s], roll ``phi`` [rad] and the rudder angle ``delta`` [rad]; the route
task adds the cross-track error [m] and the heading error to the current leg.  Rewards are
products of ``rewards.tolerance`` terms; ``env.task.reward_terms(env.physics)`` names them.
"""

from __future__ import annotations

import collections
import functools
import math

import numpy as np
from dm_control.utils import containers, rewards

from mjship.controllers.los import EnclosureLOS, LookaheadLOS, Route
from mjship.core.simulate import model_path
from mjship.environment.loads import EnvironmentLoad
from mjship.suite import base
from mjship.vessels.container.dynamics import ContainerShip
from mjship.vessels.container.params import APPROACH_RPM, ContainerParams, SteeringMachine, steering_machine
from mjship.vessels.container.plant import RudderVessel

SUITE = containers.TaggedTasks()

#: Bump when the dynamics, observations or rewards of the domain's tasks change.
#: Changelog: 1 (2026-12) first release.
VERSION = 1
#: The Gymnasium ids' vessel part (``mjship/ContainerShip-...-v0``, :mod:`mjship.gym`); no vector entry point.
GYM_NAME = "ContainerShip"

_CONTROL_TIMESTEP = 1.0  # s: autopilot period, 20 steps of the scene's 0.05 s
_DEG = math.pi / 180.0
# Reward shaping (task design, not physics).
_HEADING_BOUND, _HEADING_MARGIN = 0.5 * _DEG, 5.0 * _DEG  # autopilots hold about +-0.5 deg
_ROLL_BOUND, _ROLL_MARGIN = 2.0 * _DEG, 10.0 * _DEG
_TRACK_BOUND, _TRACK_MARGIN = 0.1, 1.0  # x the hull length: full within 0.1 L, 0.1 at 1.1 L
_LOOKAHEAD, _SWITCH = 3.0, 2.0  # x the hull length: LOS lookahead, leg switching distance


class Physics(base.VesselPhysics):
    """Container-ship physics: ``q = [x, y, psi, phi]``, ``nu = [u, v, p, r]``, machinery ``[delta, n]``."""

    def roll(self) -> float:
        """Roll ``phi`` [rad] (positive starboard down)."""
        return float(self.q()[3])

    def rudder_angle(self) -> float:
        """Rudder angle ``delta`` [rad] (the servo's output, not the command)."""
        return float(self.vessel.machinery[0])

    def shaft_speed(self) -> float:
        """Shaft speed ``n`` [rpm]."""
        return float(self.vessel.machinery[1])


def make_physics(
    *,
    params: ContainerParams | None = None,
    steering: str | SteeringMachine = "paper_a_4.6",
    physics_timestep: float | None = None,
) -> Physics:
    """The container scene with the suite's target marker and top camera, following the ship model."""
    if isinstance(steering, str):
        steering = steering_machine(steering)
    if steering.ideal or not math.isfinite(steering.delta_max):
        raise ValueError(f"steering machine {steering.name!r} has no rudder limit: normalised actions need one")
    spec = base.scene_spec(model_path("container/scene.xml"), hull="container")
    return Physics.from_spec(
        spec, ContainerShip(params, steering=steering), timestep=physics_timestep, vessel_type=RudderVessel
    )


class _Steering(base.VesselTask):
    """Shared by the container tasks: start at speed, the shaft at ``shaft_rpm``, rudder action."""

    def __init__(self, *, shaft_rpm: float, heading_noise: float, **kwargs):
        if not (math.isfinite(shaft_rpm) and shaft_rpm > 0):
            raise ValueError(f"shaft_rpm must be positive and finite, got {shaft_rpm!r}")
        if not (math.isfinite(heading_noise) and heading_noise >= 0):
            raise ValueError(f"heading_noise must be non-negative and finite, got {heading_noise!r}")
        self.shaft_rpm, self.heading_noise = float(shaft_rpm), float(heading_noise)
        self._goal_heading = 0.0
        super().__init__(actuators=("rudder",), **kwargs)

    def _start(self, physics, position, psi, r: float = 0.0) -> None:
        """At ``position`` heading ``psi`` turning at ``r`` [rad/s], at the steady speed of
        ``shaft_rpm``, rudder amidships."""
        u = physics.vessel.dynamics.steady_speed(self.shaft_rpm)
        physics.vessel.set_state([position[0], position[1], psi, 0.0], [u, 0.0, 0.0, r, 0.0, self.shaft_rpm])
        physics.named.data.ctrl["shaft"] = self.shaft_rpm

    def _common_observation(self, physics, heading_error):
        obs = collections.OrderedDict()
        obs["heading_error"] = np.array([math.sin(heading_error), math.cos(heading_error)])
        obs["velocity"] = physics.nu()
        obs["roll"] = np.array([physics.roll()])
        obs["rudder_angle"] = np.array([physics.rudder_angle()])
        return obs

    def _common_terms(self, physics, heading_error):
        terms = collections.OrderedDict()
        terms["heading"] = float(
            rewards.tolerance(abs(heading_error), bounds=(0.0, _HEADING_BOUND), margin=_HEADING_MARGIN)
        )
        terms["small_roll"] = float(
            rewards.tolerance(abs(physics.roll()), bounds=(0.0, _ROLL_BOUND), margin=_ROLL_MARGIN)
        )
        terms["small_control"] = float(
            np.mean(
                rewards.tolerance(
                    self.normalised_control(physics), margin=1.0, value_at_margin=0.0, sigmoid="quadratic"
                )
            )
        )
        return terms


class Course(_Steering):
    """Steer onto a course ``change`` away from the initial heading and hold it.

    Each episode draws the heading ``psi0 ~ U(-pi, pi)``, the course change uniformly in
    ``[change_min, change_max]`` [rad] to either side, and an initial yaw rate uniformly within
    ``+-yaw_rate_noise`` [rad/s].  Reward
    ``heading * (1 + small_roll) / 2 * (4 + small_control) / 5``.
    """

    position_goal = False  # the goal is a course; the marker only rides under the ship
    REWARD_FLOORS = {"heading": 0.0, "small_roll": 1.0, "small_control": 4.0}

    def __init__(self, *, change_min: float, change_max: float, yaw_rate_noise: float = 0.0, **kwargs):
        if not 0 <= change_min <= change_max <= math.pi:
            raise ValueError(f"need 0 <= change_min <= change_max <= pi, got {change_min!r}, {change_max!r}")
        if not (math.isfinite(yaw_rate_noise) and yaw_rate_noise >= 0):
            raise ValueError(f"yaw_rate_noise must be non-negative and finite, got {yaw_rate_noise!r}")
        self.change_min, self.change_max = float(change_min), float(change_max)
        self.yaw_rate_noise = float(yaw_rate_noise)
        super().__init__(**kwargs)

    def _initialize(self, physics):
        psi0 = self.random.uniform(-math.pi, math.pi)
        change = self.random.uniform(self.change_min, self.change_max) * self.random.choice([-1.0, 1.0])
        self._goal_heading = base.wrap_angle(psi0 + change)
        self._start(
            physics,
            (0.0, 0.0),
            psi0 + self.random.uniform(-self.heading_noise, self.heading_noise),
            r=self.random.uniform(-self.yaw_rate_noise, self.yaw_rate_noise),
        )

    def _update_target(self, physics):
        physics.set_target(physics.position(), self._goal_heading)  # the goal course, under the ship

    def _observe(self, physics):
        return self._common_observation(physics, physics.heading_error())

    def _reward_terms(self, physics):
        terms = self._common_terms(physics, physics.heading_error())
        terms["reward"] = base.combined_reward(terms, self.REWARD_FLOORS)
        return terms


def _lookahead(route: Route, length: float) -> LookaheadLOS:
    return LookaheadLOS(route, lookahead=_LOOKAHEAD * length, switch_distance=_SWITCH * length)


def _enclosure(route: Route, length: float) -> EnclosureLOS:
    # Farther than d from the path it heads straight for it (the law's limit, continuous).
    return EnclosureLOS(route, radius=_LOOKAHEAD * length, outside="perpendicular", switch_distance=_SWITCH * length)


#: The route task's line-of-sight laws (:mod:`mjship.controllers.los`), by name: ``(route, L [m]) -> guidance``.
GUIDANCE = {"lookahead": _lookahead, "enclosure": _enclosure}


class TrackRoute(_Steering):
    """Follow a random route of ``legs`` legs of ``leg_length`` [m], turning ``turn_min..turn_max`` [rad].

    Guidance is :mod:`mjship.controllers.los` on the route (leg angle ``gamma``, cross-track error
    ``e`` positive left of the leg), chosen by ``guidance``: ``"lookahead"``, the heading
    ``gamma - atan(e / Delta)`` with ``Delta = 3 L``, or ``"enclosure"`` (paper A section 5),
    the bearing to the path point ``d = 3 L`` from the ship.  Legs switch when the
    along-track position comes within ``2 L`` of the leg's end; the goal heading is the LOS
    heading and the target marker sits at the LOS point.  The ship starts at the first
    waypoint displaced sideways by up to ``offset`` [m], its heading within ``heading_noise``
    of the first leg.  Reward
    ``track * (1 + heading) / 2 * (1 + small_roll) / 2 * (4 + small_control) / 5``, ``track`` on
    the cross-track error (full within 0.1 L, 0.1 at 1.1 L) and ``heading`` on the LOS heading.
    """

    REWARD_FLOORS = {"track": 0.0, "heading": 1.0, "small_roll": 1.0, "small_control": 4.0}

    def __init__(
        self,
        *,
        legs: int = 3,
        leg_length: float = 1500.0,
        turn_min: float = 30 * _DEG,
        turn_max: float = 60 * _DEG,
        offset: float = 50.0,
        guidance: str = "lookahead",
        **kwargs,
    ):
        if not (isinstance(legs, int) and legs >= 1):
            raise ValueError(f"legs must be a positive integer, got {legs!r}")
        if not (math.isfinite(leg_length) and leg_length > 0):
            raise ValueError(f"leg_length must be positive and finite, got {leg_length!r}")
        if not 0 <= turn_min <= turn_max < math.pi:
            raise ValueError(f"need 0 <= turn_min <= turn_max < pi, got {turn_min!r}, {turn_max!r}")
        if not (math.isfinite(offset) and offset >= 0):
            raise ValueError(f"offset must be non-negative and finite, got {offset!r}")
        if guidance not in GUIDANCE:
            raise ValueError(f"unknown guidance {guidance!r} (known: {', '.join(GUIDANCE)})")
        self.legs, self.leg_length = legs, float(leg_length)
        self.turn_min, self.turn_max, self.offset = float(turn_min), float(turn_max), float(offset)
        self._make_guidance = GUIDANCE[guidance]
        # Until the first episode draws one (observation_spec may be asked before): turns of turn_min.
        self.route = self._make_route(0.0, [turn_min] * (legs - 1))
        self.guidance: LookaheadLOS | EnclosureLOS | None = None  # the episode's, built at reset
        super().__init__(**kwargs)

    def _make_route(self, gamma: float, turns) -> Route:
        points = [np.zeros(2)]
        for i in range(self.legs):
            gamma += turns[i - 1] if i else 0.0
            points.append(points[-1] + self.leg_length * np.array([math.cos(gamma), math.sin(gamma)]))
        return Route(points)

    @property
    def leg(self) -> int:
        """Index of the leg being followed."""
        return 0 if self.guidance is None else self.guidance.leg

    def _initialize(self, physics):
        gamma = self.random.uniform(-math.pi, math.pi)
        turns = [
            self.random.uniform(self.turn_min, self.turn_max) * self.random.choice([-1.0, 1.0])
            for _ in range(self.legs - 1)
        ]
        self.route = self._make_route(gamma, turns)
        self.guidance = self._make_guidance(self.route, physics.length)
        g0 = self.route.gamma[0]
        side = self.random.uniform(-self.offset, self.offset)
        start = side * np.array([-math.sin(g0), math.cos(g0)])
        self._start(physics, start, g0 + self.random.uniform(-self.heading_noise, self.heading_noise))

    def cross_track_error(self, physics) -> float:
        """Cross-track error ``e`` [m] to the current leg, positive when the ship is left of it."""
        return self.route.leg_frame(self.leg, physics.position())[1]

    def _update_target(self, physics):
        los = self.guidance(physics.position(), physics.ground_velocity())
        physics.set_target(los.target, los.psi_o)

    def _observe(self, physics):
        obs = self._common_observation(physics, physics.heading_error())
        obs["cross_track_error"] = np.array([self.cross_track_error(physics)])
        leg_error = base.wrap_angle(self.route.gamma[self.leg] - physics.heading())
        obs["leg_heading_error"] = np.array([math.sin(leg_error), math.cos(leg_error)])
        return obs

    def _reward_terms(self, physics):
        terms = collections.OrderedDict()
        terms["track"] = float(
            rewards.tolerance(
                abs(self.cross_track_error(physics)) / physics.length, bounds=(0.0, _TRACK_BOUND), margin=_TRACK_MARGIN
            )
        )
        terms.update(self._common_terms(physics, physics.heading_error()))
        terms["reward"] = base.combined_reward(terms, self.REWARD_FLOORS)
        return terms


# ------------------------------------------------------------------ task factories
def _environment(
    task_cls,
    task_args: dict,
    *,
    time_limit,
    random,
    params,
    steering,
    shaft_rpm,
    heading_noise,
    load,
    observe_reward_terms,
    control_timestep,
    physics_timestep,
    environment_kwargs,
):
    physics = make_physics(params=params, steering=steering, physics_timestep=physics_timestep)
    task = task_cls(
        time_limit=time_limit,
        random=random,
        shaft_rpm=shaft_rpm,
        heading_noise=heading_noise,
        load=load,
        observe_reward_terms=observe_reward_terms,
        **task_args,
    )
    return base.environment(
        physics, task, time_limit=time_limit, control_timestep=control_timestep, environment_kwargs=environment_kwargs
    )


def course(
    time_limit: float = 300.0,
    random=None,
    *,
    change_min: float = 0.0,
    change_max: float = 10 * _DEG,
    yaw_rate_noise: float = 0.0,
    params: ContainerParams | None = None,
    steering: str | SteeringMachine = "paper_a_4.6",
    shaft_rpm: float = APPROACH_RPM,
    heading_noise: float = 0.0,
    load: EnvironmentLoad | None = None,
    observe_reward_terms: bool = False,
    control_timestep: float = _CONTROL_TIMESTEP,
    physics_timestep: float | None = None,
    environment_kwargs=None,
):
    """A container-ship course task (see :class:`Course`).

    Parameters
    ----------
    time_limit : episode length [s]; random : seed or ``RandomState``.
    change_min, change_max : course change range [rad].
    yaw_rate_noise : bound of the initial yaw rate [rad/s].
    params : ship data (``ContainerParams``; Son & Nomoto's by default).
    steering : steering-machine preset name or ``SteeringMachine`` (paper A: 35 deg, 4.6 deg/s).
    shaft_rpm : shaft speed [rpm]; the ship starts at its steady speed.
    load : environmental load ``[X, Y, K, N]`` (any ``EnvironmentLoad``), every physics step.
    """
    args = dict(change_min=change_min, change_max=change_max, yaw_rate_noise=yaw_rate_noise)
    return _environment(
        Course,
        args,
        time_limit=time_limit,
        random=random,
        params=params,
        steering=steering,
        shaft_rpm=shaft_rpm,
        heading_noise=heading_noise,
        load=load,
        observe_reward_terms=observe_reward_terms,
        control_timestep=control_timestep,
        physics_timestep=physics_timestep,
        environment_kwargs=environment_kwargs,
    )


_variant = functools.partial(base.task_variant, "Container ship")


course_keep = SUITE.add("benchmarking")(
    _variant("course_keep", course, change_min=0.0, change_max=10 * _DEG, yaw_rate_noise=0.3 * _DEG)
)
turn = SUITE.add("benchmarking")(_variant("turn", course, change_min=30 * _DEG, change_max=90 * _DEG))


@SUITE.add("benchmarking", "tracking")
def track_route(
    time_limit: float = 600.0,
    random=None,
    *,
    legs: int = 3,
    leg_length: float = 1500.0,
    turn_min: float = 30 * _DEG,
    turn_max: float = 60 * _DEG,
    offset: float = 50.0,
    guidance: str = "lookahead",
    params: ContainerParams | None = None,
    steering: str | SteeringMachine = "paper_a_4.6",
    shaft_rpm: float = APPROACH_RPM,
    heading_noise: float = 10 * _DEG,
    load: EnvironmentLoad | None = None,
    observe_reward_terms: bool = False,
    control_timestep: float = _CONTROL_TIMESTEP,
    physics_timestep: float | None = None,
    environment_kwargs=None,
):
    """Container ship along a random waypoint route with LOS guidance (see :class:`TrackRoute`).

    ``offset`` [m] bounds the initial cross-track error; ``guidance`` is ``"lookahead"`` or
    ``"enclosure"`` (:data:`GUIDANCE`); the rest as in :func:`course`.
    """
    args = dict(
        legs=legs, leg_length=leg_length, turn_min=turn_min, turn_max=turn_max, offset=offset, guidance=guidance
    )
    return _environment(
        TrackRoute,
        args,
        time_limit=time_limit,
        random=random,
        params=params,
        steering=steering,
        shaft_rpm=shaft_rpm,
        heading_noise=heading_noise,
        load=load,
        observe_reward_terms=observe_reward_terms,
        control_timestep=control_timestep,
        physics_timestep=physics_timestep,
        environment_kwargs=environment_kwargs,
    )
