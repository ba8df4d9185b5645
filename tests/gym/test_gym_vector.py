"""The fleet vector environment against the single environment, element by element."""

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")

import mjship.gym  # noqa: E402,F401  (registers the ids)
from mjship.gym import BatchEnvironment, TrackVectorEnv  # noqa: E402

N = 4
TIME_LIMIT = 2.0  # s: 20 control steps, so 45 steps cross two autoresets


def _single_runs(seeds, actions, reference="circle"):
    """Each seed's observations/rewards from SuiteEnv, with Gymnasium's NEXT_STEP autoreset done by hand."""
    out = []
    for i, seed in enumerate(seeds):
        env = gym.make(f"mjship/CyberShip-Track{reference.capitalize()}-v0", time_limit=TIME_LIMIT)
        obs, _ = env.reset(seed=int(seed))
        rows, rewards, done = [obs], [], False
        for a in actions[:, i]:
            if done:
                obs, _ = env.reset()  # the env's own stream continues, as the fleet's does
                reward, done = 0.0, False
            else:
                obs, reward, terminated, truncated, _ = env.step(a)
                done = terminated or truncated
            rows.append(obs)
            rewards.append(reward)
        out.append((np.array(rows), np.array(rewards)))
    return out


@pytest.mark.parametrize("engine, shards", [("mujoco", 1), ("mujoco", 2), ("numpy", 1)])
@pytest.mark.parametrize("reference", ["circle", "eight"])
def test_each_sub_env_is_the_single_env(engine, shards, reference):
    actions = np.random.default_rng(3).uniform(-1.2, 1.2, (45, N, 2))  # some beyond the limits: clipped
    vec = TrackVectorEnv(N, reference=reference, time_limit=TIME_LIMIT, engine=engine, shards=shards, threads=shards)
    obs, _ = vec.reset(seed=11)
    rows, rewards, truncs = [obs], [], []
    for a in actions:
        obs, reward, terminated, truncated, _ = vec.step(a)
        rows.append(obs)
        rewards.append(reward)
        truncs.append(truncated)
        assert not terminated.any()
    rows, rewards, truncs = np.array(rows), np.array(rewards), np.array(truncs)
    assert truncs[19].all() and truncs[40].all() and truncs.sum() == 2 * N  # 20 steps, reset, 20 steps
    for i, (ref_obs, ref_rew) in enumerate(_single_runs(11 + np.arange(N), actions, reference)):
        np.testing.assert_allclose(rows[:, i], ref_obs, rtol=0, atol=1e-12)
        np.testing.assert_allclose(rewards[:, i], ref_rew, rtol=0, atol=1e-12)


def _trajectory(n, steps, broken=None, **kwargs):
    """Observations, rewards, terminated and truncated flags of ``steps`` random steps, stacked."""
    vec = TrackVectorEnv(n, reference="eight", time_limit=TIME_LIMIT, **kwargs)
    obs, _ = vec.reset(seed=21)
    out = [[obs], [], [], []]
    actions = np.random.default_rng(8).uniform(-1.2, 1.2, (steps, n, 2))
    for k, a in enumerate(actions):
        if k == 7 and broken is not None:
            vec.fleet.plant.qvel[broken] = np.nan  # a blow-up in one shard, mid-episode
        for rows, value in zip(out, vec.step(a)):
            rows.append(value)
    vec.close()
    return [np.array(rows) for rows in out]


@pytest.mark.parametrize("threads, shards", [(1, 2), (2, 2), (2, 3), (2, 7)])
def test_shards_and_threads_change_nothing_bit_for_bit(threads, shards):
    """The MuJoCo engine split over shards, stepped on threads, equals one fleet model exactly,
    through autoresets (45 steps: two episodes) and a failed hull in the last shard."""
    one = _trajectory(7, 45, broken=6, threads=1, shards=1)
    split = _trajectory(7, 45, broken=6, threads=threads, shards=shards)
    assert one[2][7].tolist() == [False] * 6 + [True]  # the blow-up terminated hull 6 alone
    for a, b in zip(one, split):
        assert np.array_equal(a, b)
    with pytest.raises(ValueError, match="threads"):
        TrackVectorEnv(2, threads=0)


def test_engines_agree_to_round_off_over_a_long_run():
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1, 1, (300, 64, 2))
    runs = {}
    for engine in ("mujoco", "numpy"):
        vec = TrackVectorEnv(64, reference="sine", engine=engine)
        vec.reset(seed=0)
        runs[engine] = np.array([vec.step(a)[0] for a in actions])
    np.testing.assert_allclose(runs["numpy"], runs["mujoco"], rtol=0, atol=1e-10)
    assert not np.array_equal(runs["numpy"][0], runs["numpy"][-1])


def test_per_env_seeds_and_make_vec():
    vec = gym.make_vec("mjship/CyberShip-TrackCircle-v0", num_envs=3, vectorization_mode="vector_entry_point")
    obs, _ = vec.reset(seed=[5, 5, 6])
    assert np.array_equal(obs[0], obs[1]) and not np.array_equal(obs[0], obs[2])
    single, _ = gym.make("mjship/CyberShip-TrackCircle-v0").reset(seed=6)
    assert np.array_equal(obs[2], single)  # the start is drawn the same way, bit for bit
    assert vec.single_observation_space.contains(obs[2])
    assert vec.observation_space.shape == (3, 10) and vec.action_space.shape == (3, 2)


@pytest.mark.parametrize("engine", ["mujoco", "numpy"])
def test_a_failed_hull_terminates_alone(engine):
    actions = np.full((N, 2), 0.3)
    ref = TrackVectorEnv(N, time_limit=TIME_LIMIT, engine=engine)
    vec = TrackVectorEnv(N, time_limit=TIME_LIMIT, engine=engine)
    ref.reset(seed=0)
    first, _ = vec.reset(seed=0)
    vec.fleet.plant.qvel[2] = np.nan
    obs_ref, _, _, _, _ = ref.step(actions)
    obs, reward, terminated, truncated, _ = vec.step(actions)
    assert terminated.tolist() == [False, False, True, False] and reward[2] == 0.0
    assert np.array_equal(obs[2], first[2])  # its last finite observation, as SuiteEnv gives
    keep = [0, 1, 3]
    assert np.array_equal(obs[keep], obs_ref[keep])  # the others are untouched, bit for bit
    obs, reward, terminated, _, _ = vec.step(actions)  # NEXT_STEP autoreset of hull 2
    assert not terminated.any() and reward[2] == 0.0 and np.all(np.isfinite(obs))


def test_dm_env_batch_api():
    env = BatchEnvironment(N, seed=11, time_limit=TIME_LIMIT, reference="circle")
    vec = TrackVectorEnv(N, time_limit=TIME_LIMIT, reference="circle")
    ts = env.reset()
    obs, _ = vec.reset(seed=11)
    assert ts.first().all()
    assert np.array_equal(np.concatenate(list(ts.observation.values()), axis=1), obs)
    kinds = []
    for _ in range(22):
        a = np.full((N, 2), 0.2)
        ts = env.step(a)
        obs, reward, _, _, _ = vec.step(a)
        kinds.append(int(ts.step_type[0]))
        assert np.array_equal(ts.reward, reward)
        assert np.array_equal(np.concatenate(list(ts.observation.values()), axis=1), obs)
    assert kinds == [1] * 19 + [2, 0, 1]  # MID ... LAST at the limit, then FIRST of the next episode
    assert env.action_spec().shape == (N, 2)


def test_batch_environment_close_stops_the_thread_pool_and_steps_on_the_same():
    """``close()`` (or leaving ``with``) shuts the fleet's pool; a closed batch still steps its shards,
    one after another, bit for bit as the pooled one does."""
    actions = np.random.default_rng(2).uniform(-1, 1, (6, 5, 2))
    runs = []
    for close_first in (False, True):
        with BatchEnvironment(5, seed=3, reference="circle", threads=2, shards=2) as env:
            env.reset()
            if close_first:
                env.close()
                assert env.fleet._pool is None
            runs.append([env.step(a).observation["position_error"].copy() for a in actions])
        assert env.fleet._pool is None
    np.testing.assert_array_equal(np.array(runs[0]), np.array(runs[1]))
