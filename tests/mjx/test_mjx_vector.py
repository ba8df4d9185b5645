"""The tracking task's vector environment on MJX (mjship.gym.mjx_vector), on the JAX CPU device: from the same
starts it is the CPU fleet (mjship.gym.fleet.TrackFleet, the C plugin) to round-off over a 120 s closed loop for
every planar vessel's task; its autoreset, failures, seeds and start draws are the task's."""

import math

import numpy as np
import pytest

from mjship.mjx import missing

if missing():
    pytest.skip(missing(), allow_module_level=True)

from mjship.mjx import hull as jhull  # noqa: E402

jhull.enable_x64()

import gymnasium as gym  # noqa: E402
import jax  # noqa: E402
from dm_control.utils import rewards  # noqa: E402

import mjship.gym  # noqa: E402,F401  (registers the ids)
from mjship.environment.current import Current  # noqa: E402
from mjship.environment.loads import ConstantLoad, SumOfLoads  # noqa: E402
from mjship.environment.waves import Waves, first_order_wrench, sea_tables  # noqa: E402
from mjship.gym.fleet import TrackFleet, vector_tasks  # noqa: E402
from mjship.gym.mjx_vector import MjxBatchEnvironment, MjxTrackFleet, MjxTrackVectorEnv, tolerance  # noqa: E402
from mjship.gym.vector import TrackVectorEnv  # noqa: E402
from mjship.vessels.cybership.hull import CYBERSHIP  # noqa: E402
from mjship.vessels.otter.hull import OTTER_HULL  # noqa: E402

TASKS = list(vector_tasks())


def test_tolerance_is_dm_controls():
    """:func:`tolerance` against dm_control's on a grid through and beyond both bounds, both sigmoids and a zero
    margin; within 4 ulp of 1 (exp against numpy's exp: last-bit differences)."""
    x = np.linspace(-3.0, 3.0, 601)
    for bounds in ((0.0, 0.0), (-0.5, 0.25), (0.0, 1.0)):
        for margin in (0.0, 0.3, 1.0, math.pi / 2):
            for sigmoid, value in (("gaussian", 0.1), ("quadratic", 0.0), ("quadratic", 0.2)):
                kw = dict(bounds=bounds, margin=margin, sigmoid=sigmoid, value_at_margin=value)
                np.testing.assert_allclose(
                    np.asarray(tolerance(x, **kw)), rewards.tolerance(x, **kw), rtol=0, atol=1e-15
                )
    with pytest.raises(ValueError, match="sigmoid 'linear'"):
        tolerance(x, margin=1.0, sigmoid="linear")


def _linear_policy(k: int, dim: int):
    gain = np.random.default_rng(0).normal(0.0, 0.5, (k, dim))
    return lambda obs: np.tanh(np.asarray(obs) @ gain.T)


def _sea(hull, hs, tp, **kw):
    return Waves(hs=hs, tp=tp, direction=0.8, hull=hull, n_components=40, **kw)


def _seas(cpu: TrackFleet):
    """The harmonics each CPU hull's sea drew at its episode start (its load a Waves or a sum holding one)."""
    loads = [load.loads if isinstance(load, SumOfLoads) else [load] for load in cpu.loads]
    return [next(part for part in parts if isinstance(part, Waves)).components for parts in loads]


def _closed_loop(domain, task, seconds, **kw):
    """Each fleet driven for ``seconds`` by the same feedback of its OWN observation; the largest differences."""
    n = 4
    cpu = TrackFleet(n, domain=domain, task=task, **kw)
    cpu.seed(range(10, 10 + n))
    cpu.reset()
    dev = MjxTrackFleet(n, domain=domain, task=task, **kw)
    state = cpu.plant.measured_state()  # [x, y, psi, u, v, r, ...] of a planar or a free hull
    dev.reset_to(cpu.t0, state[:, :3], state[:, 3:6], _seas(cpu) if dev.waves is not None else None)
    policy = _linear_policy(len(cpu._ids), cpu.obs.shape[1])
    scale = np.zeros(cpu.obs.shape[1])
    worst = {"obs": 0.0, "reward": 0.0, "time": 0.0}
    for _ in range(int(round(seconds / cpu.control_timestep))):
        reward, failed, timed_out = cpu.step(policy(cpu.obs))
        reward_d, terminated, truncated, terms = dev.step(policy(dev.state.obs))
        assert not (failed.any() or timed_out.any() or np.asarray(terminated).any() or np.asarray(truncated).any())
        scale = np.maximum(scale, np.abs(cpu.obs).max(0))
        worst["obs"] = max(worst["obs"], float((np.abs(np.asarray(dev.state.obs) - cpu.obs) / (1.0 + scale)).max()))
        worst["reward"] = max(worst["reward"], float(np.abs(np.asarray(reward_d) - reward).max()))
        worst["time"] = max(worst["time"], float(np.abs(np.asarray(dev.state.time) - cpu.time()).max()))
        for name, value in terms.items():
            np.testing.assert_allclose(np.asarray(value), cpu.last_terms[name], rtol=0, atol=1e-9)
    worst["final_qpos"] = cpu.plant.qpos.copy()
    return worst


@pytest.mark.parametrize("domain, task", TASKS)
def test_closed_loop_equals_the_cpu_fleet(domain, task):
    """120 s of closed loop from the CPU fleet's starts: every observation column within 1e-9 of its scale, each
    reward within 1e-9, the clocks bit for bit.  Measured: 3e-15 (CyberShip) to 1e-13 (supply, Otter) relative;
    the 6-DOF Otter's attitude and rates too;
    the bound leaves room for another platform's libm (XLA's sin/exp against numpy's) amplified over 1200 steps."""
    worst = _closed_loop(domain, task, 120.0, time_limit=130.0)
    assert worst["obs"] < 1e-9 and worst["reward"] < 1e-9, worst
    assert worst["time"] == 0.0


def test_closed_loop_in_a_constant_current_equals_the_cpu_fleet():
    """The same in a 0.05 m/s current across the CyberShip's path (the CPU fleet's per-step load route)."""
    worst = _closed_loop("cybership", "track_eight", 30.0, load=Current(speed=0.05, direction=1.0))
    assert worst["obs"] < 1e-9 and worst["reward"] < 1e-9, worst


@pytest.mark.parametrize(
    "domain, hull, hs, tp, speed", [("cybership", CYBERSHIP, 0.03, 1.0, 0.02), ("otter", OTTER_HULL, 0.5, 4.0, 0.2)]
)
def test_closed_loop_in_waves_and_a_current_equals_the_cpu_fleet(domain, hull, hs, tp, speed):
    """A JONSWAP sea (first order and mean drift) with a current across it, 120 s: the device's sea loads (the
    CPU hulls' drawn harmonics, evaluated on the device at every physics step) give the CPU fleet's run within
    the calm-water bound (measured: 6e-14 CyberShip, 4e-14 Otter); the sea moves the hulls by more than 1 cm
    from where a calm run from the same starts ends (so it is felt, not zero)."""
    waves = _sea(hull, hs, tp, drift_coefficient=0.5)
    load = SumOfLoads([waves, Current(speed=speed, direction=-1.0)])
    worst = _closed_loop(domain, "track_eight", 120.0, time_limit=130.0, load=load)
    assert worst["obs"] < 1e-9 and worst["reward"] < 1e-9, worst
    calm = _closed_loop(domain, "track_eight", 120.0, time_limit=130.0, load=Current(speed=speed, direction=-1.0))
    assert np.hypot(*(worst["final_qpos"] - calm["final_qpos"])[:, :2].T).min() > 0.01


def test_device_wrench_is_the_numpy_seas():
    """first_order_wrench on the device (every element's sinc branch tested) against Waves.wrench's numpy
    path (its branch chosen from the tables' ends), at headings putting the sea ahead, abeam and between
    (the small-argument series near 0 and pi/2), within 1e-12 of the force's scale."""
    import jax.numpy as jnp

    waves = _sea(CYBERSHIP, 0.05, 1.2)
    waves.reset(np.random.default_rng(5), 100.0)
    h = waves.components
    host = sea_tables(h.omega, h.amplitude, h.phase, hull=waves.hull, rho=waves.rho)
    device = {k: jnp.asarray(v) for k, v in host.items()}
    f = jax.jit(
        lambda t, x, y, psi: jnp.stack(
            first_order_wrench(device, t, x, y, psi, direction=0.8, hull=CYBERSHIP, xp=jnp, bounded=False)
        )
    )
    scale = 0.0
    for psi in (0.8, 0.8 + 1e-9, 0.8 + math.pi / 2, 0.8 - math.pi / 2 + 1e-9, 2.0, -2.5):
        for t, x, y in ((0.0, 0.0, 0.0), (13.7, 1.5, -2.0), (250.0, -40.0, 12.0)):
            expected = np.array(waves.wrench(t, x, y, psi))[[0, 1, 3]]
            scale = max(scale, np.abs(expected).max())
            np.testing.assert_allclose(np.asarray(f(t, x, y, psi)), expected, rtol=0, atol=1e-12 * max(1.0, scale))
    assert scale > 0.5  # [N]: a sea that pushes


def test_device_seas_are_drawn_from_the_spectrum():
    """256 seas drawn at reset: each frequency inside its bin of the band, phases on [0, 2 pi), amplitudes
    sqrt(2 S(w) dw) of the numpy spectrum at the drawn frequencies (1e-12 of the largest), and the seas' mean m0 within 2 %
    of the spectrum's integral over the band (99.8 % of Hs^2 / 16; each sea's m0 is a random-frequency Riemann sum
    of it)."""
    waves = _sea(CYBERSHIP, 0.04, 1.1)
    fleet = MjxTrackFleet(256, domain="cybership", task="track_circle", load=waves)
    sea = {k: np.asarray(v) for k, v in fleet.reset(seed=0).sea.items()}
    lo, hi = waves.band
    dw = (hi - lo) / waves.n_components
    bins = lo + dw * np.arange(waves.n_components)
    assert ((sea["omega"] >= bins) & (sea["omega"] < bins + dw)).all()
    assert (sea["phase"] >= 0).all() and (sea["phase"] < 2 * np.pi).all() and np.ptp(sea["phase"]) > 6.0
    amplitude = np.sqrt(2 * waves.spectrum(sea["omega"]) * dw)  # the band's tails reach 1e-160 m: XLA flushes those
    np.testing.assert_allclose(sea["amplitude"], amplitude, rtol=1e-12, atol=1e-12 * amplitude.max())
    from scipy import integrate

    expected = integrate.quad(lambda w: float(waves.spectrum(w)), lo, hi, limit=200, points=[2 * np.pi / waves.tp])[0]
    assert abs(expected / (waves.hs**2 / 16) - 0.998) < 1e-3  # the band holds 99.8 % of m0 (spectrum_band)
    assert abs(sea["m0"].mean() / expected - 1) < 0.02
    other = {k: np.asarray(v) for k, v in fleet.reset(seed=1).sea.items()}
    assert (other["phase"] != sea["phase"]).all()


AUTORESET = {
    "calm": dict(domain="cybership", task="track_circle"),
    "sea": dict(domain="cybership", task="track_circle", load=_sea(CYBERSHIP, 0.03, 1.0)),
    "free hull": dict(domain="otter", task="track_eight_6dof"),
}


@pytest.mark.parametrize("case", list(AUTORESET))
def test_autoreset_next_step(case):
    """At the time limit every episode is truncated; the next step is each one's first of a new episode: reward 0,
    neither terminated nor truncated, clock and step count 0, its info masked out, and its start (t0, joints, sea)
    and observation exactly the reset's from the key the episode held (so restarts draw as resets do)."""
    fleet = MjxTrackFleet(3, time_limit=1.0, **AUTORESET[case])
    fleet.reset(seed=0)
    zero = np.zeros((3, 2))
    for k in range(10):
        reward, terminated, truncated, _ = fleet.step(zero)
        assert bool(np.asarray(truncated).all()) == (k == 9) and not np.asarray(terminated).any()
        assert np.asarray(fleet.valid).all()
    held = fleet.state.key
    reward, terminated, truncated, _ = fleet.step(zero)
    s = fleet.state
    assert not np.asarray(terminated | truncated).any() and (np.asarray(reward) == 0).all()
    assert not np.asarray(fleet.valid).any()
    assert (np.asarray(s.time) == 0).all() and (np.asarray(s.steps) == 0).all() and not np.asarray(s.restart).any()
    fresh = fleet._reset(held)
    for name in ("t0", "qpos", "qvel", "obs", "key", "ctrl"):
        np.testing.assert_array_equal(np.asarray(getattr(s, name)), np.asarray(getattr(fresh, name)), err_msg=name)
    assert bool(s.sea) == (case == "sea") and set(s.sea) == set(fresh.sea)
    for name in s.sea:
        np.testing.assert_array_equal(np.asarray(s.sea[name]), np.asarray(fresh.sea[name]), err_msg=name)
    assert (np.asarray(s.key) != np.asarray(held)).any(axis=1).all()  # the next key: a new episode next time
    reward, terminated, truncated, _ = fleet.step(zero)
    assert (np.asarray(reward) > 0).all() and np.asarray(fleet.valid).all()


def test_a_non_finite_state_terminates_its_row_only():
    """A hull whose state goes NaN (as a blow-up would leave it): terminated with reward 0 and its last finite
    observation, its info masked; the others go on; at the next step it restarts from its key."""
    fleet = MjxTrackFleet(3, domain="cybership", task="track_eight")
    fleet.reset(seed=2)
    fleet.step(np.zeros((3, 2)))
    last = np.asarray(fleet.state.obs)
    fleet.state = fleet.state._replace(qvel=fleet.state.qvel.at[2, 0].set(np.nan))
    reward, terminated, truncated, _ = fleet.step(np.zeros((3, 2)))
    assert np.asarray(terminated).tolist() == [False, False, True] and float(reward[2]) == 0.0
    assert np.asarray(fleet.valid).tolist() == [True, True, False]
    np.testing.assert_array_equal(np.asarray(fleet.state.obs)[2], last[2])
    reward, terminated, truncated, _ = fleet.step(np.zeros((3, 2)))
    assert np.isfinite(np.asarray(fleet.state.qvel)).all() and int(fleet.state.steps[2]) == 0
    assert not np.asarray(terminated).any() and float(reward[2]) == 0.0


def _body(q, qvel):
    c, s = np.cos(q[2]), np.sin(q[2])
    return np.array([c * qvel[0] + s * qvel[1], -s * qvel[0] + c * qvel[1], qvel[2]])


def test_a_non_finite_action_terminates_its_row_only():
    """A NaN in row 1: that episode terminated with reward 0 and its last observation; the others go on; at the
    next step row 1 restarts (reward 0) and the others are rewarded."""
    fleet = MjxTrackFleet(3, domain="cybership", task="track_eight")
    fleet.reset(seed=4)
    fleet.step(np.zeros((3, 2)))
    last = np.asarray(fleet.state.obs)
    actions = np.zeros((3, 2))
    actions[1, 0] = np.nan
    reward, terminated, truncated, _ = fleet.step(actions)
    assert np.asarray(terminated).tolist() == [False, True, False] and not np.asarray(truncated).any()
    assert float(reward[1]) == 0.0 and (np.asarray(reward)[[0, 2]] > 0).all()
    np.testing.assert_array_equal(np.asarray(fleet.state.obs)[1], last[1])
    assert (np.asarray(fleet.state.obs)[[0, 2]] != last[[0, 2]]).any(axis=1).all()
    reward, terminated, truncated, _ = fleet.step(np.zeros((3, 2)))
    assert float(reward[1]) == 0.0 and int(fleet.state.steps[1]) == 0 and not np.asarray(terminated).any()


def test_seeds_are_per_episode_and_repeat_bit_for_bit():
    """Episode i of reset(seed=s) is seeded s + i: the same episodes whatever the fleet's size, the same bits on
    a second run; other seeds, other starts."""
    actions = np.random.default_rng(1).uniform(-1, 1, (5, 2))  # each step's, for every episode
    fleets = {n: MjxTrackFleet(n, domain="cybership", task="track_sine", time_limit=0.3) for n in (3, 5)}

    def run(n, seed):
        fleet = fleets[n]
        fleet.reset(seed=seed)
        out = [np.asarray(fleet.state.obs)]
        for a in actions:
            fleet.step(np.tile(a, (n, 1)))  # crosses the 3-step limit: the restarts draw from each episode's key
            out.append(np.asarray(fleet.state.obs))
        return np.stack(out)

    three, five = run(3, 7), run(5, 7)
    # the starts bit for bit (each from its own key); the steps to round-off, as a batched device kernel may
    # round the last bit by the batch's size (not on the CPU device: equal there)
    np.testing.assert_array_equal(three[0], five[0, :3])
    np.testing.assert_allclose(three, five[:, :3], rtol=0, atol=1e-12)
    np.testing.assert_array_equal(three, run(3, 7))
    other = run(3, 8)
    np.testing.assert_array_equal(other[0, :2], five[0, 1:3])  # seed 8 + i is seed 7 + (i + 1)
    np.testing.assert_allclose(other[:, :2], five[:, 1:3], rtol=0, atol=1e-12)
    assert (other[0, 2, :5] != three[0, 2, :5]).all()  # another start: pose errors and surge (sway, yaw rate 0)
    with pytest.raises(ValueError, match="below 2\\*\\*64"):
        MjxTrackFleet(1, domain="cybership", task="track_sine").reset(seed=2**64)


def test_start_draws_are_the_tasks():
    """512 starts: t0 in [0, period), the hull within position_noise of the path point at t0, its heading within
    heading_noise of the path tangent there, its speed 0.5-1 times the path's, no sway or yaw rate; each range
    filled (extremes within 5 % of its ends).  Checked with the numpy reference."""
    fleet = MjxTrackFleet(512, domain="cybership", task="track_eight")
    s = fleet.reset(seed=0)
    task, ref = fleet.task, fleet.reference
    t0, q, qvel = np.asarray(s.t0), np.asarray(s.qpos), np.asarray(s.qvel)
    nu = np.stack([_body(qi, vi) for qi, vi in zip(q, qvel)])
    assert 0 <= t0.min() and t0.max() < task.period and t0.max() - t0.min() > 0.95 * task.period
    radius = np.hypot(*(q[:, :2] - ref.position(t0)).T)
    assert radius.max() <= task.position_noise * (1 + 1e-12) and radius.max() > 0.95 * task.position_noise
    dpsi = np.remainder(q[:, 2] - ref.path_heading(t0) + np.pi, 2 * np.pi) - np.pi
    assert np.abs(dpsi).max() <= task.heading_noise * (1 + 1e-12) and np.abs(dpsi).max() > 0.95 * task.heading_noise
    fraction = nu[:, 0] / ref.path_speed(t0)
    assert fraction.min() >= 0.5 - 1e-12 and fraction.max() <= 1 + 1e-12 and fraction.max() - fraction.min() > 0.45
    np.testing.assert_allclose(nu[:, 1:], 0.0, atol=1e-15)


def test_refused_with_one_line():
    with pytest.raises(ValueError, match="^load: .*planar hull"):
        MjxTrackFleet(2, domain="otter", task="track_eight_6dof", load=_sea(OTTER_HULL, 0.5, 4.0))
    with pytest.raises(ValueError, match="^load: .*one Waves sea or their sum"):
        MjxTrackFleet(2, domain="cybership", task="track_circle", load=ConstantLoad([0.1, 0.0, 0.0]))
    two_seas = SumOfLoads([_sea(CYBERSHIP, 0.03, 1.0), _sea(CYBERSHIP, 0.02, 2.0)])
    with pytest.raises(ValueError, match="^load: "):
        MjxTrackFleet(2, domain="cybership", task="track_circle", load=two_seas)
    with pytest.raises(ValueError, match="^load: "):
        MjxTrackFleet(2, domain="cybership", task="track_circle", load=Current(speed=0.05, speed_std=0.01))
    with pytest.raises(ValueError, match="n must be a positive integer"):
        MjxTrackFleet(0, domain="cybership", task="track_circle")


def test_gymnasium_vector_env_of_device_arrays():
    """gym.make_vec(..., engine="mjx"): the CPU vector env's spaces, device arrays out, float32 observations in the
    observation space, rewards and info terms per sub-environment; reset(seed) repeats."""
    env = gym.make_vec(
        "mjship/CyberShip-TrackCircle-v0", num_envs=4, vectorization_mode="vector_entry_point", engine="mjx"
    )
    cpu = TrackVectorEnv(4, domain="cybership", task="track_circle")
    assert isinstance(env, MjxTrackVectorEnv)
    assert env.observation_space == cpu.observation_space and env.action_space == cpu.action_space
    obs, info = env.reset(seed=3)
    assert isinstance(obs, jax.Array) and obs.dtype == np.float32 and env.observation_space.contains(np.asarray(obs))
    obs2, reward, terminated, truncated, info = env.step(env.action_space.sample())
    assert all(isinstance(a, jax.Array) for a in (obs2, reward, terminated, truncated, info["time"]))
    terms = {"time", "reward_position", "reward_heading", "reward_small_control"}
    assert reward.shape == (4,) and reward.dtype == np.float64 and set(info) == terms | {f"_{k}" for k in terms}
    np.testing.assert_allclose(np.asarray(info["time"]), 0.1, rtol=1e-15)
    assert all(np.asarray(info[f"_{k}"]).all() for k in terms)
    np.testing.assert_array_equal(np.asarray(env.reset(seed=3)[0]), np.asarray(obs))
    cpu.close()
    kw = dict(num_envs=2, vectorization_mode="vector_entry_point", engine="mjx")
    with pytest.raises(ValueError, match="^threads: a setting of the CPU vector env"):
        gym.make_vec("mjship/CyberShip-TrackCircle-v0", threads=2, **kw)
    with pytest.raises(ValueError, match="autoreset_mode 'SameStep' is not implemented"):
        gym.make_vec("mjship/CyberShip-TrackCircle-v0", autoreset_mode="SameStep", **kw)


def test_dm_env_batch_step_types():
    """FIRST at reset, MID, LAST at the limit (discount 1: a time limit), FIRST again with reward 0."""
    env = MjxBatchEnvironment(2, seed=0, domain="cybership", task="track_circle", time_limit=0.2)
    ts = env.reset()
    assert np.asarray(ts.first()).all() and list(ts.observation) == list(env.observation_spec())
    kinds = [np.asarray(env.step(np.zeros((2, 2))).step_type).tolist() for _ in range(3)]
    assert kinds == [[1, 1], [2, 2], [0, 0]]
    ts = env.step(np.zeros((2, 2)))
    assert np.asarray(ts.step_type).tolist() == [1, 1] and (np.asarray(ts.discount) == 1).all()
    ts = env.step(np.array([[0.0, 0.0], [np.nan, 0.0]]))  # the limit (discount 1) and a failure (discount 0)
    assert np.asarray(ts.step_type).tolist() == [2, 2] and np.asarray(ts.discount).tolist() == [1.0, 0.0]
    with env:
        ts = env.step(np.zeros((2, 2)))
    assert np.asarray(ts.step_type).tolist() == [0, 0] and np.asarray(ts.reward).tolist() == [0.0, 0.0]
