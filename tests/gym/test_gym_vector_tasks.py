"""Every vector task of every domain (``mjship.gym.VECTOR_TASKS``: the vessels' own tracking tasks and the
generic one of each vessel as data) equals its single environment sub-env by sub-env, in calm water and in
a current with waves, across an autoreset.  The same check as test_gym_vector.py's (which holds the
CyberShip's and the Otter's in more detail), with the sizes taken from each env: the action's width, the
control period, and a sea scaled to the hull (Froude: heights with L, periods and speeds with sqrt(L))."""

import math

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")

import mjship  # noqa: E402
import mjship.gym  # noqa: E402
from mjship.environment import Waves  # noqa: E402
from mjship.environment.current import Current  # noqa: E402
from mjship.environment.loads import SumOfLoads  # noqa: E402
from mjship.gym import TrackVectorEnv  # noqa: E402

#: As test_gym_vector.py: the same model and state, so the states agree bit for bit and the observations
#: and rewards to the reference's vectorised evaluation (a few ulps of O(10) values); the supply's
#: observations are O(100) m, so the bound is relative to the hull's length.
ROUND_OFF = 1e-13
STEPS = 10  # control steps an episode: 22 steps cross two autoresets


def _sea(domain):
    """A varying current and an irregular sea on ``domain``'s hull, sized by its length L."""
    length = mjship.vessels.get(domain).hull.length
    g_l = math.sqrt(9.81 * length)
    current = Current(
        speed=0.03 * g_l, direction=0.5, speed_std=0.01 * g_l, direction_std=0.2, time_constant=3.0 * length / g_l
    )
    waves = Waves(
        hs=0.04 * length,
        tp=1.8 * math.sqrt(length),
        direction=1.0,
        hull=mjship.vessels.get(domain).hull,
        n_components=20,
    )
    return SumOfLoads([current, waves])


TASKS = [pytest.param(d, t, id=f"{d}-{t}") for (d, t) in mjship.gym.VECTOR_TASKS]


@pytest.mark.parametrize("sea", [False, True], ids=["calm", "sea"])
@pytest.mark.parametrize("domain, task", TASKS)
def test_each_sub_env_is_the_single_env(domain, task, sea):
    n = 2
    env_id = mjship.gym.env_id(domain, task)
    single = gym.make(env_id)
    period, width = single.unwrapped.dm_env.control_timestep(), single.action_space.shape[0]
    length = mjship.vessels.get(domain).hull.length
    kwargs = dict(time_limit=STEPS * period)
    if sea:
        kwargs["load"] = _sea(domain)
    actions = np.random.default_rng(3).uniform(-1.2, 1.2, (2 * STEPS + 2, n, width))  # some beyond the limits
    vec = TrackVectorEnv(n, domain=domain, task=task, **kwargs)
    vec.reset(seed=7)
    rows, rewards = [vec.fleet.obs.copy()], []
    for a in actions:
        _, reward, terminated, _, _ = vec.step(a)
        assert not terminated.any()
        rows.append(vec.fleet.obs.copy())
        rewards.append(reward)
    rows, rewards = np.array(rows), np.array(rewards)
    if sea:
        calm = TrackVectorEnv(n, domain=domain, task=task, time_limit=STEPS * period)
        calm.reset(seed=7)
        for a in actions[:5]:
            calm.step(a)
        assert np.abs(calm.fleet.obs[:, :2] - rows[5, :, :2]).max() > 1e-4 * length  # the sea moves the hulls
    for i in range(n):
        env = gym.make(env_id, **kwargs)
        env.reset(seed=7 + i)
        ref_rows, ref_rewards, done = [env.unwrapped.observation64], [], False
        for a in actions[:, i]:
            if done:
                env.reset()
                reward, done = 0.0, False
            else:
                _, reward, terminated, truncated, _ = env.step(a)
                done = terminated or truncated
            ref_rows.append(env.unwrapped.observation64)
            ref_rewards.append(reward)
        scale = np.maximum(1.0, np.abs(np.array(ref_rows)))  # round-off relative to the value, absolute below 1
        assert np.all(np.abs(rows[:, i] - np.array(ref_rows)) <= ROUND_OFF * scale), domain
        np.testing.assert_allclose(rewards[:, i], ref_rewards, rtol=0, atol=ROUND_OFF)


@pytest.mark.parametrize("domain, task", TASKS)
def test_make_vec_gives_the_fleet_with_the_single_envs_spaces_and_start(domain, task):
    env_id = mjship.gym.env_id(domain, task)
    vec = gym.make_vec(env_id, num_envs=3, vectorization_mode="vector_entry_point")
    single = gym.make(env_id)
    obs, _ = vec.reset(seed=[4, 4, 5])
    first, _ = single.reset(seed=5)
    assert np.array_equal(obs[0], obs[1]) and np.array_equal(obs[2], first)  # the start drawn the same way
    assert vec.single_observation_space == single.observation_space
    assert vec.single_action_space == single.action_space
    assert vec.unwrapped.fleet.step_limit == gym.spec(env_id).max_episode_steps
    vec.close()


def test_make_vec_engine_is_checked_and_mjx_without_jax_names_the_extra(monkeypatch):
    """engine= names the physics: anything but "mujoco" or "mjx" is refused; "mjx" where jax or mujoco-mjx is
    missing raises the install line (the MJX vector env itself is tested in tests/mjx)."""
    import mjship.mjx

    env_id = mjship.gym.env_id("cybership", "track_circle")
    with pytest.raises(ValueError, match="engine must be 'mujoco' or 'mjx', got 'warp'"):
        gym.make_vec(env_id, num_envs=2, vectorization_mode="vector_entry_point", engine="warp")
    monkeypatch.setattr(mjship.mjx, "missing", lambda: "mjship.mjx needs jax: pip install 'mjship[mjx]'")
    with pytest.raises(ImportError, match=r"pip install 'mjship\[mjx\]'"):
        gym.make_vec(env_id, num_envs=2, vectorization_mode="vector_entry_point", engine="mjx")
