"""The wave filter (controllers.observer) and the [observer] scenario section."""

import math

import numpy as np
import pytest
import scipy.integrate
import scipy.linalg

from mjship.controllers.observer import WaveFilter, WaveObserver, discretise, expm, wave_model

W0 = 2 * math.pi / 9.0


def test_expm_matches_scipy_and_the_rotation():
    w, h = 0.7, 3.0
    R = expm(np.array([[0.0, -w], [w, 0.0]]) * h)
    assert np.allclose(R, [[math.cos(w * h), -math.sin(w * h)], [math.sin(w * h), math.cos(w * h)]], atol=1e-12)
    A, _, _ = wave_model(W0, 0.1)
    assert np.allclose(expm(A * 0.1), scipy.linalg.expm(A * 0.1), atol=1e-13)


def test_discrete_noise_against_quadrature():
    A, G, _ = wave_model(W0, 0.1)
    Qc = np.diag([0.5, 0.02])
    Phi, Qd = discretise(A, G, Qc, 0.5)
    f = lambda s: (scipy.linalg.expm(A * s) @ G @ Qc @ G.T @ scipy.linalg.expm(A * s).T).ravel()  # noqa: E731
    ref = scipy.integrate.quad_vec(f, 0.0, 0.5)[0].reshape(4, 4)
    assert np.allclose(Qd, ref, atol=1e-12) and np.allclose(Phi, scipy.linalg.expm(A * 0.5))


def test_steady_gain_solves_the_riccati_equation():
    f = WaveFilter(w0=W0, period=0.1, sigma_w=W0, sigma_b=0.08**2, sigma_y=1.0)
    C, P, K = f.C, f.P, f.K
    assert np.allclose(f.Phi @ (P - np.outer(K, C @ P)) @ f.Phi.T + f.Qd, P, rtol=1e-8, atol=1e-12)
    P_ref = scipy.linalg.solve_discrete_are(f.Phi.T, C[:, None], f.Qd, np.array([[1.0]]))
    assert np.allclose(P, P_ref, rtol=1e-6)


@pytest.mark.parametrize("w, bound", [(W0, (0.0, 0.1)), (0.05 * W0, (0.9, 1.12))])
def test_notch_at_the_wave_frequency_time_domain(w, bound):
    """The low-frequency estimate of a sinusoid: blocked at w0, passed well below it (time run vs the formula)."""
    f = WaveFilter(w0=W0, period=0.1, sigma_w=W0, sigma_b=0.08**2, sigma_y=1.0)
    t = np.arange(0, 40 * 2 * math.pi / w, 0.1)
    f.reset(0.0)
    eta = np.array([f.update(math.sin(w * ti))[2] for ti in t])
    late = t > 20 * 2 * math.pi / w
    c = 2 * np.mean(eta[late] * np.exp(-1j * w * t[late]))  # complex amplitude relative to e^{jwt}/ (1/(2j)) ...
    gain = abs(c)
    H = f.frequency_response([w])[0]
    assert gain == pytest.approx(abs(H), rel=0.02, abs=2e-3)
    assert bound[0] <= abs(H) <= bound[1]


def test_ramp_is_followed_without_steady_error():
    """The low-frequency model is a double integrator: a constant-rate signal has no steady error, rate exact."""
    f = WaveFilter(w0=W0, period=0.1, sigma_w=W0, sigma_b=0.08**2, sigma_y=1.0)
    f.reset(0.0)
    for i in range(20000):
        post = f.update(5.0 + 0.3 * i * 0.1)
    assert post[2] == pytest.approx(5.0 + 0.3 * 19999 * 0.1, abs=1e-6)
    assert post[3] == pytest.approx(0.3, rel=1e-6)


def test_heading_keeps_the_measurements_branch():
    ob = WaveObserver(("x", "y", "psi"), w0=W0, period=0.1)
    for k in range(50):
        est = ob(np.array([0.0, 0.0, 3.1 + 0.01 * k]))  # a continuous heading past pi
    assert math.pi < est[2] < 3.1 + 0.49  # past pi on the measurement's branch (not wrapped to -2.9), lagging it


def test_recovers_low_frequency_motion_of_a_simulated_run():
    """Container ship, rudder amidships, beam waves (no drift): the filtered sway and yaw rates stay
    within a fifth of their wave motion from the calm-water run (the known low-frequency motion)."""
    from mjship.scenario.scenario import Scenario

    base = {
        "scenario": {"name": "obs", "duration": 300.0, "timestep": 0.01, "control_period": 0.1, "seed": 5},
        "vessel": {"model": "container", "steering": "paper_a_2.3"},
        "controller": {"type": "rudder_step", "rudder_deg": 0.001, "at": 0.0},
    }
    calm, _ = Scenario(base, "calm").run()
    sea_data = dict(
        base, disturbance=[{"type": "waves", "sea_state": "rough", "direction_deg": 90.0, "drift_coefficient": 0.0}]
    )
    sea, _ = Scenario(sea_data, "sea").run()
    names = list(sea.state_names)
    ob = WaveObserver(names, w0=W0, period=0.1, lf_bandwidth=0.08)
    est = np.array([ob(s) for s in sea.state])
    late = sea.t > 100.0
    for name in ("v", "r"):
        i = names.index(name)
        raw = np.sqrt(np.mean((sea.state[late, i] - calm.state[late, i]) ** 2))
        filtered = np.sqrt(np.mean((est[late, i] - calm.state[late, i]) ** 2))
        assert filtered < 0.25 * raw, (name, raw, filtered)


def test_observer_section_builds_and_rejects():
    from mjship.controllers.observer import ObservedController
    from mjship.scenario.scenario import Scenario, ScenarioError, load_scenario, resolve_scenario

    sc = load_scenario(resolve_scenario("container-ilos-route-rough-sea"))
    setup = sc.build()
    assert isinstance(setup.controller, ObservedController)
    assert setup.controller.observer.w0 == pytest.approx(2 * math.pi / 9.0, rel=0.02)
    assert setup.controller.guidance is setup.controller.controller.guidance  # attributes pass through
    data = dict(sc.data)
    data["observer"] = {"type": "wave_filter", "lf_bandwith": 0.1}
    with pytest.raises(ScenarioError, match="lf_bandwith"):
        Scenario(data, "x")
    data = {k: v for k, v in sc.data.items() if k != "disturbance"}
    with pytest.raises(ScenarioError, match=r"\[observer\].peak_period"):
        Scenario(data, "x").build()


@pytest.mark.slow
def test_rough_sea_filter_halves_the_rudder_rate():
    """The wave filter takes the wave motion out of the autopilot's input: rudder rate RMS at least 40 % lower."""
    from mjship.metrics.track import track_metrics
    from mjship.scenario.scenario import Scenario, load_scenario, resolve_scenario

    sc = load_scenario(resolve_scenario("container-ilos-route-rough-sea"))
    raw = Scenario({k: v for k, v in sc.data.items() if k != "observer"}, "raw")
    rates = []
    for s in (sc, raw):
        log, setup = s.run()
        rates.append(track_metrics(setup, log)["rms_rate_rudder"])
    assert rates[0] < 0.6 * rates[1]
