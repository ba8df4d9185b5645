"""The container domain: exact coupling of the rudder ship, its action mapping, solvable tasks."""

import os

os.environ.setdefault("MUJOCO_GL", "egl")

import math

import mujoco
import numpy as np
import pytest

from mjship import suite
from mjship.container import ContainerShip
from mjship.container_params import steering_machine
from mjship.container_plant import RudderPlant
from mjship.disturbances import EnvironmentLoad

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
    env = suite.load("container", "course_keep", task_kwargs={"time_limit": 120.0, "random": 0,
                                                              "steering": "mss", "yaw_rate_noise": 0.0})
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


def test_ideal_steering_is_refused():
    with pytest.raises(ValueError, match="no rudder limit"):
        suite.load("container", "turn", task_kwargs={"steering": "ideal"})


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


def _autopilot(env, kp=2.0, kd=40.0):
    """PD heading autopilot on the goal heading: ``delta = -(kp e - kd r)`` (positive rudder: r < 0)."""
    _, hi = env.task.limits(env.physics)
    return lambda ts: np.clip(-(kp * env.physics.heading_error() - kd * env.physics.nu()[3]) / hi, -1, 1)


def _mean_rewards(env, policy):
    ts, out = env.reset(), []
    while not ts.last():
        ts = env.step(policy(ts))
        out.append(ts.reward)
    return np.array(out)


@pytest.mark.parametrize("task,time_limit,solved,idle", [
    # mean reward of the autopilot, measured over seeds 0-5: course_keep 0.82-1.0, turn 0.56-0.79
    # (0 while turning), track_route 0.68-0.72; doing nothing: turn 0.0, track_route 0.17-0.26
    ("course_keep", 200.0, 0.8, None),
    ("turn", 300.0, 0.5, 0.05),
    ("track_route", 600.0, 0.6, 0.35),
])
def test_pd_autopilot_solves_the_container_tasks(task, time_limit, solved, idle):
    for seed in (0, 1):
        env = suite.load("container", task, task_kwargs={"time_limit": time_limit, "random": seed})
        rewards = _mean_rewards(env, _autopilot(env))
        assert rewards.mean() >= solved, (task, seed, rewards.mean())
        assert rewards[-10:].min() > 0.6  # settled on the goal at the end
        if idle is not None:
            assert _mean_rewards(env, lambda ts: np.zeros(1)).mean() <= idle
