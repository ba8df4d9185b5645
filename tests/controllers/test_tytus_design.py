"""The limit-aware Tytus design (controllers.tytus_design, mjship.vessels.container.control_design)."""

import math

import numpy as np
import pytest
import scipy.integrate

from mjship.controllers.tytus import HarmonicSignal, ship_chain
from mjship.controllers.tytus_design import design_chain, rate_limiter_df

RATE, DMAX, TC = math.radians(2.3), math.radians(35.0), 1.0


def test_rate_limiter_df_limits_closed_form():
    """rho >= 1: N = 1; rho -> 0: the triangle wave, N = (4 rho / pi) e^{-j pi/2}."""
    n = rate_limiter_df([1.0, 3.0])
    assert np.allclose(n, 1.0)
    rho = np.array([1e-3, 3e-3])
    n = rate_limiter_df(rho)
    assert np.allclose(np.abs(n), 4 * rho / math.pi, rtol=2e-3)
    assert np.allclose(np.angle(n), -math.pi / 2, atol=2e-2)


def test_rate_limiter_df_against_scipy_orbit():
    """Mid-range rho: the first harmonic of the limiter's periodic orbit from an adaptive ODE solve."""
    for rho in (0.3, 0.7):
        eps = 1e-4  # a stiff first-order servo whose rate is clipped at rho: the pure limiter as eps -> 0
        f = lambda t, z: [min(max((math.sin(t) - z[0]) / eps, -rho), rho)]  # noqa: E731
        sol = scipy.integrate.solve_ivp(f, (0, 6 * math.pi), [0.0], max_step=1e-3, dense_output=True, rtol=1e-9)
        th = np.linspace(4 * math.pi, 6 * math.pi, 20001)
        y = sol.sol(th)[0]
        c = scipy.integrate.trapezoid(y * np.exp(-1j * th), th) / math.pi * 1j
        assert abs(rate_limiter_df([rho])[0] - c) < 5e-3


def _container_model():
    from mjship.vessels.container.control_design import linear_design_model
    from mjship.vessels.container.dynamics import ContainerShip
    from mjship.vessels.container.params import ContainerParams, steering_machine

    dyn = ContainerShip(ContainerParams(), steering=steering_machine("paper_a_2.3"))
    return dyn, *linear_design_model(dyn, n_rpm=70.0)


def test_linear_design_model_steady_turn_gain():
    """The linearised yaw-rate gain matches the nonlinear hull's steady turn at 1 deg of rudder (scipy)."""
    dyn, A, b, u0 = _container_model()
    # steady state of [v, r, p, phi] for delta: A4 x + b4 delta = 0
    r_lin = np.linalg.solve(A[:4, :4], -b[:4])[1] * math.radians(1.0)
    z0 = np.zeros(10)
    z0[4], z0[8], z0[9] = u0, math.radians(1.0), 70.0
    sol = scipy.integrate.solve_ivp(
        lambda t, z: dyn.rhs(t, z, lambda _t: [math.radians(1.0), 70.0]), (0, 1500), z0, rtol=1e-8, atol=1e-10
    )
    r_nl = sol.y[7, -1]
    assert r_lin < 0 and r_nl < 0  # starboard rudder turns clockwise (mjship frame)
    assert abs(r_nl - r_lin) < 0.1 * abs(r_lin)


def _servo(demand, delta, h):
    c = min(max(demand, -DMAX), DMAX)
    return delta + h * min(max((c - delta) / TC, -RATE), RATE)


def _rate_limited(A, b, k, lam, duration=900.0):
    from mjship.experiments.paper_a.analysis import simulate_linear

    ctrl = ship_chain(k=k, lam=lam, period=0.1)
    ref = HarmonicSignal(offset=0.0, amplitudes=[1e-9], omegas=[1e-3])
    x0 = np.zeros(5)
    x0[4] = math.radians(5.0)  # 5 deg heading error to recover from
    t, x, demand, rudder = simulate_linear(
        A, b, ctrl, ref, duration=duration, period=0.1, rudder=_servo, substeps=10, x0=x0
    )
    rate = np.diff(rudder) / 0.1
    late = t[1:] > duration / 2
    return float(np.mean(np.abs(rate[late]) >= 0.99 * RATE)), float(np.max(np.abs(x[t > duration / 2, 4])))


def test_design_interval_and_pick_on_the_container_ship():
    """The admissible interval is not empty, the pick lies in it, and both its ends mean what they say."""
    _, A, b, u0 = _container_model()
    bw = u0 / 800.0
    d = design_chain(A, b, delta_max=DMAX, rate_max=RATE, time_constant=TC, period=0.1, bandwidth=bw)
    assert d.feasible and d.k_min <= d.k <= d.k_max
    text = "\n".join(d.lines())
    assert "admissible" in text and "picked" in text
    # accuracy (Definition 1, lower end): the unlimited linear loop tracks the 10 deg reference at the
    # bandwidth within 1 deg at k = k_min (exact ZOH simulation, steady state) ...
    from mjship.experiments.paper_a.analysis import simulate_linear

    ref = HarmonicSignal(offset=0.0, amplitudes=[d.amplitude], omegas=[bw])
    for k, ok in ((d.k_min, True), (d.k_min / 3, False)):
        ctrl = ship_chain(k=k, lam=d.lam, period=0.1)
        t, x, _, _ = simulate_linear(A, b, ctrl, ref, duration=3 * 2 * math.pi / bw, period=0.5)
        late = t > 2 * 2 * math.pi / bw
        err = np.max(np.abs(ref(t[late]) - x[late, 4]))
        assert (err <= 1.05 * d.accuracy) == ok, (k, err)
    # rate limit (upper end): with the rate-limited servo the picked gain settles, paper A's k = 100,
    # lambda = 1 on the same ship chatters at the rate limit for ever (a limit cycle)
    frac, psi = _rate_limited(A, b, d.k, d.lam)
    assert frac == 0.0 and psi < math.radians(0.1)
    frac_paper, psi_paper = _rate_limited(A, b, 100.0, 1.0)
    assert frac_paper > 0.2 and psi_paper > math.radians(0.5)


@pytest.mark.slow
def test_container_route_auto_gain_in_calm_water():
    """Issue 14 target: k = "auto" on paper A's route, rudder at its rate limit < 5 % of the time, no limit cycle."""
    from mjship.metrics.track import track_metrics
    from mjship.scenario.scenario import load_scenario, resolve_scenario

    base = load_scenario(resolve_scenario("paper-a-los-route"))
    out = {}
    for label, k in (("auto", "auto"), ("paper", 100.0)):
        log, setup = base.with_changes("controller", k=k).run()
        rate = np.abs(np.diff(log.column("delta")) / np.diff(log.t))
        late = log.t[1:] > log.t[-1] - 300.0  # the last leg, long after its turn
        out[label] = (track_metrics(setup, log)["rate_limited_rudder"], float(np.mean(rate[late] >= 0.99 * RATE)))
    assert out["auto"][0] < 0.05 and out["auto"][1] == 0.0
    assert out["paper"][0] > 0.3 and out["paper"][1] > 0.3  # the finding, for contrast
