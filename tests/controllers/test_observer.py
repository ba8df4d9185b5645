"""The wave filter (controllers.observer) and the [observer] scenario section."""

import copy
import math

import numpy as np
import pytest
import scipy.integrate
import scipy.linalg

from mjship.controllers.observer import WaveFilter, WaveObserver, discretise, expm, wave_model
from mjship.experiments.sea_keeping.report import MODEL_OBSERVER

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


# ---------------------------------------------------------------- encounter frequency
def test_encounter_frequency_is_the_frequency_the_moving_hull_feels():
    """One harmonic of the simulated sea on a hull moving at U: the load's frequency (FFT of the wave
    force along the hull's track) is ``w - w^2 U cos(beta - psi) / g`` (head, beam, following)."""
    from mjship.controllers.observer import encounter_frequency
    from mjship.environment.waves import Waves
    from mjship.vessels.cybership.hull import CYBERSHIP

    w, speed, dt = 0.7, 7.0, 0.05
    t = np.arange(0.0, 2000.0, dt)
    for chi_deg in (180.0, 90.0, 45.0, 0.0):
        chi = math.radians(chi_deg)
        waves = Waves(hs=1.0, tp=9.0, direction=chi, hull=CYBERSHIP, band=(w, w * (1 + 1e-9)), n_components=1)
        waves.reset(np.random.default_rng(1), 2000.0)
        force = np.array([waves.wrench(ti, speed * ti, 0.0, 0.0)[0 if chi_deg != 90.0 else 1] for ti in t])
        spectrum = np.abs(np.fft.rfft(force * np.hanning(len(t))))
        felt = 2 * math.pi * np.fft.rfftfreq(len(t), dt)[np.argmax(spectrum)]
        expected = abs(w - w * w * speed * math.cos(chi) / 9.80665)
        assert felt == pytest.approx(expected, abs=2 * math.pi / 2000.0)
        assert encounter_frequency(w, speed * math.cos(chi)) == pytest.approx(max(expected, 0.2 * w), rel=1e-12)
    assert encounter_frequency(w, 7.0) == pytest.approx(w - w * w * 7.0 / 9.80665)  # following: lower
    assert encounter_frequency(w, -7.0) > w  # head sea: higher


def test_encounter_observer_retunes_to_a_fresh_filter_at_that_frequency():
    from mjship.controllers.observer import EncounterWaveObserver, encounter_frequency

    names = ("x", "y", "psi", "u", "v", "r")
    ob = EncounterWaveObserver(names, w0=W0, period=0.1, direction=math.pi / 2, lf_bandwidth=0.08, zeta=0.3)
    ob.reset()
    state = np.array([0.0, 0.0, math.pi / 2, 7.0, 0.0, 0.0])  # heading with the waves: a following sea
    for k in range(300):
        state[1] = 7.0 * 0.1 * k
        ob(state)
    we = encounter_frequency(W0, 7.0)
    assert ob.w_encounter == pytest.approx(we, rel=0.021)  # on the 2 % grid
    fresh = WaveFilter(w0=ob.w_encounter, zeta=0.3, period=0.1, sigma_w=ob.w_encounter, sigma_b=0.08**2, sigma_y=1.0)
    assert np.allclose(ob.filters["r"].K, fresh.K, rtol=1e-9) and np.allclose(ob.filters["r"].Phi, fresh.Phi)
    # at the encounter frequency it lets through less than half of what the filter tuned to the peak does
    peak = WaveFilter(w0=W0, zeta=0.3, period=0.1, sigma_w=W0, sigma_b=0.08**2, sigma_y=1.0)
    assert abs(fresh.frequency_response([we])[0]) < 0.5 * abs(peak.frequency_response([we])[0])


# ---------------------------------------------------------------- the model-based observer
def _model_observer(**kw):
    from mjship.controllers.observer import ModelObserver
    from mjship.vessels.cybership.params import parameter_set

    args = dict(
        params=parameter_set("lefeber"),
        period=0.1,
        w0=2 * math.pi / 0.82,
        direction=math.pi / 4,
        zeta=0.3,
        wave_motion=0.001,
        wave_heading=math.radians(0.15),
        position_noise=0.002,
        heading_noise=math.radians(2.0),
        accel_noise=1e-5,
        bias_noise=1e-5,
    )
    args.update(kw)
    return ModelObserver(("x", "y", "psi", "u", "v", "r"), **args)


def test_model_observer_jacobian_matches_finite_differences():
    ob = _model_observer()
    from mjship.vessels.cybership.params import parameter_set

    ob.dq = np.array([0.3, 0.5, 0.2])  # quadratic damping too
    rng = np.random.default_rng(4)
    X = rng.normal(size=15) * 0.3
    tau, we = np.array([0.4, 0.0, -0.2]), 7.5
    F = ob.jacobian(X, we)
    h = 1e-6
    num = np.column_stack([(ob._f(X + h * e, tau, we) - ob._f(X - h * e, tau, we)) / (2 * h) for e in np.eye(15)])
    assert np.allclose(F, num, atol=1e-7)
    assert parameter_set("lefeber").m11 == ob.m[0]


def _eight(observer=None, *, duration, disturbance=None, controller=None):
    from mjship.scenario.scenario import Scenario, load_scenario, resolve_scenario

    data = copy.deepcopy(load_scenario(resolve_scenario("cybership-eight-moderate-sea")).data)
    data["scenario"]["duration"] = duration
    if disturbance is not None:
        data["disturbance"] = disturbance
    if observer is not None:
        data["observer"] = observer
    if controller is not None:
        data["controller"] = controller
    return Scenario(data, "eight")


#: The sea-keeping report's tuned model observer, with the moderate sea's peak period and direction.
MODEL = {**MODEL_OBSERVER, "peak_period": 0.82, "wave_direction_deg": 45.0}


def test_model_observer_is_exact_in_calm_water_so_c2_is_unchanged():
    """Its model is the plant's and it is driven by the command: no lag, no error, C2 runs as without it."""
    calm = [{"type": "none"}]
    log, setup = _eight(MODEL, duration=30.0, disturbance=calm).run()
    plain, _ = _eight(None, duration=30.0, disturbance=calm).run()
    assert type(setup.controller.observer).__name__ == "ModelObserver"
    assert np.allclose(log.state, plain.state, rtol=0, atol=1e-9)
    assert np.allclose(log.command, plain.command, rtol=0, atol=1e-6)


def test_model_observer_recovers_the_low_frequency_motion_of_a_sea_run():
    """CyberShip, an open-loop command schedule (C2's calm-water commands), moderate beam-quartering sea
    without drift: the observer's velocities stay within a tenth of the wave motion of the calm-water
    run (the known low-frequency motion); the velocity-only wave filter does worse."""
    from mjship.controllers.observer import ObservedController
    from mjship.controllers.open_loop import CommandSchedule

    calm_sc = _eight(None, duration=40.0, disturbance=[{"type": "none"}])
    calm, _ = calm_sc.run()
    sea = [{"type": "waves", "sea_state": "moderate", "direction_deg": 45.0, "drift_coefficient": 0.0}]
    schedule = CommandSchedule(calm.t[:-1], calm.command[:-1], period=0.1)
    errors = {}
    for label, obs in (("model", MODEL), ("filter", {"type": "wave_filter", "channels": ["u", "v", "r"]})):
        sc = _eight(obs, duration=40.0, disturbance=sea)
        setup = sc.build()
        seen = []
        observer = setup.controller.observer

        class Recorder:
            def __call__(self, state):
                est = observer(state)
                seen.append(est.copy())
                return est

            def __getattr__(self, name):
                return getattr(observer, name)

        setup.controller = ObservedController(Recorder(), schedule)
        log = sc.simulate(setup)
        est = np.array(seen)
        late = log.t[: len(est)] > 10.0
        for i in (3, 4, 5):  # u, v, r
            raw = np.sqrt(np.mean((log.state[: len(est)][late, i] - calm.state[: len(est)][late, i]) ** 2))
            err = np.sqrt(np.mean((est[late, i] - calm.state[: len(est)][late, i]) ** 2))
            errors[label, i] = (err, raw)
    for i in (3, 4, 5):
        err, raw = errors["model", i]
        assert err < 0.1 * raw, (i, err, raw)
        assert err < errors["filter", i][0], (i, errors)


def test_model_observer_section_defaults_and_refusals():
    """``type = "model"`` takes its wave model from the scenario's waves (Tp, direction, Hs / 4) and
    refuses a vessel without a planar design model, naming the key."""
    from mjship.environment.seastate import sea_state
    from mjship.scenario.scenario import Scenario, ScenarioError, load_scenario, resolve_scenario

    setup = _eight({"type": "model"}, duration=1.0).build()
    ob = setup.controller.observer
    waves = next(load for load in setup.load.loads if hasattr(load, "tp"))
    assert type(ob).__name__ == "ModelObserver"
    assert ob.direction == pytest.approx(math.radians(45.0))
    assert ob.w_peak == pytest.approx(2 * math.pi / waves.tp)
    assert waves.hs == pytest.approx(sea_state("moderate").hs / 70.0)  # Froude-scaled to the 1:70 model
    assert ob._wave_rms[0] == pytest.approx(waves.hs / 4.0)
    data = copy.deepcopy(load_scenario(resolve_scenario("container-ilos-route-rough-sea")).data)
    data["observer"] = {"type": "model"}
    with pytest.raises(ScenarioError, match=r"\[observer\].type"):
        Scenario(data, "x").build()
    data = copy.deepcopy(load_scenario(resolve_scenario("container-ilos-route-rough-sea")).data)
    data.pop("disturbance")
    data["observer"] = {"type": "wave_filter", "peak_period": 9.0}
    with pytest.raises(ScenarioError, match=r"\[observer\].wave_direction_deg"):
        Scenario(data, "x").build()
