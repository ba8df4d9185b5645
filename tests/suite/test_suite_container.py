"""The container domain: exact coupling of the rudder ship, its action mapping, solvable tasks."""

import os

os.environ.setdefault("MUJOCO_GL", "egl")

import copy
import math

import mujoco
import numpy as np
import pytest

from mjship import suite
from mjship.controllers.los import GuidedAutopilot
from mjship.controllers.tytus import HeadingJet, ship_chain
from mjship.environment.loads import EnvironmentLoad
from mjship.suite.base import controller_policy
from mjship.vessels.container.dynamics import ContainerShip
from mjship.vessels.container.params import steering_machine
from mjship.vessels.container.plant import RudderPlant

DEG = math.pi / 180


def test_physics_matches_the_rudder_plant_exactly():
    """The suite's Physics and mjship's RudderPlant loop agree to round-off: hull, servo and shaft."""
    env = suite.load("container", "turn", task_kwargs={"time_limit": 60.0, "random": 4})
    env.reset()
    plant = RudderPlant(ContainerShip(steering=steering_machine("paper_a_4.6")), timestep=env.physics.timestep())
    state = env.physics.state_vector()
    plant.reset(state[:4], state[4:])
    plant.data.ctrl[1] = env.physics.named.data.ctrl["shaft"]
    n_sub = round(env.control_timestep() / env.physics.timestep())
    delta_max = 35 * DEG  # paper A eq. (3), the domain's default steering machine
    for i in range(60):
        action = math.sin(0.1 * i)
        env.step([action])
        plant.data.ctrl[0] = action * delta_max
        for _ in range(n_sub):
            plant.vessel.apply_loads(None)
            mujoco.mj_step(plant.model, plant.data)
        np.testing.assert_allclose(env.physics.state_vector(), plant.measured_state(), rtol=1e-12, atol=1e-9)
    # the rudder followed the servo's 4.6 deg/s rate limit, not the command's jumps
    assert abs(env.physics.rudder_angle()) <= delta_max + 1e-12


def test_rudder_action_maps_onto_the_steering_limit_and_turns_clockwise():
    env = suite.load(
        "container",
        "course_keep",
        task_kwargs={"time_limit": 120.0, "random": 0, "steering": "mss", "yaw_rate_noise": 0.0},
    )
    lo, hi = env.task.limits(env.physics)
    np.testing.assert_allclose([lo[0], hi[0]], [-10 * DEG, 10 * DEG])  # MSS: 10 deg
    env.reset()
    psi0 = env.physics.heading()
    for _ in range(120):
        env.step([1.0])
    assert env.physics.named.data.ctrl["rudder"] == pytest.approx(10 * DEG)
    assert env.physics.rudder_angle() == pytest.approx(10 * DEG)  # reached through 5 deg/s
    assert env.physics.nu()[3] < 0 and env.physics.heading() < psi0  # positive rudder: clockwise
    assert env.physics.shaft_speed() == pytest.approx(70.0)


def test_controller_policy_maps_physical_commands_onto_actions():
    """A rudder command [rad] becomes ``delta / 35 deg``, clipped; the controller sees the time and state."""
    env = suite.load("container", "turn", task_kwargs={"time_limit": 10.0, "random": 0})
    ts = env.reset()
    seen = []

    def rudder(t, state, reference):
        seen.append((t, state, reference))
        return np.array([reference])

    for command, action in ((17.5 * DEG, 0.5), (-7 * DEG, -0.2), (50 * DEG, 1.0)):
        assert controller_policy(env, rudder, command)(ts) == pytest.approx([action], rel=1e-12)
    t, state, _ = seen[-1]
    assert t == env.physics.time() and np.array_equal(state, env.physics.state_vector())


def test_ideal_steering_and_unknown_guidance_are_refused():
    with pytest.raises(ValueError, match="no rudder limit"):
        suite.load("container", "turn", task_kwargs={"steering": "ideal"})
    with pytest.raises(ValueError, match="unknown guidance 'pure_pursuit'"):
        suite.load("container", "track_route", task_kwargs={"guidance": "pure_pursuit"})


def test_a_four_component_load_reaches_every_substep():
    class RollMoment(EnvironmentLoad):
        needs_state = False

        def __init__(self):
            self.times = []

        def __call__(self, t, q, nu):
            self.times.append(t)
            return (0.0, 0.0, 5e7, 0.0)  # [X, Y, K, N]: a heeling moment [N m]

    load = RollMoment()
    env = suite.load("container", "course_keep", task_kwargs={"time_limit": 30.0, "random": 1, "load": load})
    env.reset()
    calm = suite.load("container", "course_keep", task_kwargs={"time_limit": 30.0, "random": 1})
    calm.reset()
    for _ in range(30):
        env.step([0.0])
        calm.step([0.0])
    assert len(load.times) == 30 * round(env.control_timestep() / env.physics.timestep())
    assert env.physics.roll() > calm.physics.roll() + 0.1 * DEG  # K > 0 heels starboard down (phi > 0)


@pytest.mark.parametrize("guidance", ["lookahead", "enclosure"])
def test_route_goal_is_the_line_of_sight_point(guidance):
    """The goal on the first leg, by hand from the leg's geometry: lookahead ``psi = gamma - atan(e / 3 L)``
    with the point ``3 L`` down the leg from the ship's foot; enclosure the leg's point ``3 L`` from the ship."""
    env = suite.load(
        "container", "track_route", task_kwargs={"time_limit": 60.0, "random": 2, "offset": 300.0, "guidance": guidance}
    )
    ts, d = env.reset(), 3.0 * env.physics.length
    gamma = env.task.route.gamma[0]
    along = np.array([math.cos(gamma), math.sin(gamma)])
    for _ in range(20):
        x, y = env.physics.position()  # the first waypoint is the origin
        s, e = along @ (x, y), -along[1] * x + along[0] * y
        assert ts.observation["cross_track_error"][0] == pytest.approx(e, abs=1e-9)
        target = env.physics.target_position()
        if guidance == "lookahead":
            np.testing.assert_allclose(target, (s + d) * along, atol=1e-9)
            expected = gamma - math.atan(e / d)
        else:
            assert abs(e) < d and np.hypot(*(target - (x, y))) == pytest.approx(d, rel=1e-12)
            assert along @ target == pytest.approx(s + math.sqrt(d * d - e * e), rel=1e-12)  # on the leg, ahead
            expected = math.atan2(*(target - (x, y))[::-1])
        assert env.physics.target_heading() == pytest.approx(suite.base.wrap_angle(expected), abs=1e-12)
        ts = env.step([0.3])


def _tytus(env):
    """Paper A's Tytus chain ``delta -> r -> psi`` (:func:`mjship.controllers.tytus.ship_chain`) steering
    through the normalised action; on the route, fed by its own copy of the task's LOS law
    (:class:`mjship.controllers.los.GuidedAutopilot`).  Call after ``env.reset()`` (the route is drawn there).

    ``k = 100`` as paper A's container-ship runs (``mjship/scenario/files/paper-a-*``);
    ``lam = 0.1 1/s`` sets the heading loop's 10 s time constant.  The chain's default
    ``lam = 1 1/s`` asks for more than the 4.6 deg/s rudder can give: it falls into a
    rate-limited oscillation of +-7 deg (course_keep mean reward 0.25); ``k = 1000`` chatters
    at the 1 s control step (0.51-0.67).
    """
    dynamics, physics = env.physics.vessel.dynamics, env.physics
    chain = ship_chain(
        k=100.0, lam=0.1, rudder_sign=dynamics.yaw_sign, period=env.control_timestep(), state_names=dynamics.state_names
    )
    if getattr(env.task, "guidance", None) is None:  # a course task: the goal course, held
        return controller_policy(env, chain, HeadingJet((physics.target_heading(), 0.0)))
    guided = GuidedAutopilot(copy.copy(env.task.guidance), chain, state_names=dynamics.state_names)
    guided.reset()
    return controller_policy(env, guided)


def _rewards(env, make_policy):
    ts = env.reset()
    policy, out = make_policy(env), []
    while not ts.last():
        ts = env.step(policy(ts))
        out.append(ts.reward)
    return np.array(out)


@pytest.mark.parametrize(
    "task,time_limit,solved,held,idle",
    [
        # Tytus, measured over seeds 0-5: mean reward course_keep 0.87-1.0, turn 0.62-0.84 (about 0
        # while it turns), track_route 0.79-0.82; from the first reward above 0.5 on: 0.970-1.0,
        # 0.987-0.991, 0.79-0.82 (the route's turns cost heading and control); the last 10 steps
        # 1.0 in every case.  Doing nothing: turn 0.0, track_route 0.17-0.26.
        ("course_keep", 200.0, 0.85, 0.95, None),
        ("turn", 300.0, 0.6, 0.95, 0.05),
        ("track_route", 600.0, 0.75, 0.75, 0.35),
    ],
)
def test_tytus_solves_the_container_tasks(task, time_limit, solved, held, idle):
    for seed in (0, 1):
        env = suite.load("container", task, task_kwargs={"time_limit": time_limit, "random": seed})
        rewards = _rewards(env, _tytus)
        assert rewards.mean() >= solved, (task, seed, rewards.mean())
        reached = int(np.argmax(rewards > 0.5))
        assert rewards[reached:].mean() >= held, (task, seed, rewards[reached:].mean())  # on the goal, it stays
        assert rewards[-10:].min() > 0.99  # settled on the goal at the end
        if idle is not None:
            assert _rewards(env, lambda env: lambda ts: np.zeros(1)).mean() <= idle
