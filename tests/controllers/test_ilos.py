"""Integral LOS, wheel-over points and per-leg metrics (controllers.ilos, controllers.wheel_over, mjship.metrics.legs)."""

import math

import numpy as np
import pytest

from mjship.controllers.ilos import IntegralLOS, equilibrium_integral, plain_los_offset
from mjship.controllers.los import LookaheadLOS, Route
from mjship.controllers.wheel_over import TurnData, route_course_changes, turn_data, wheel_over_distance

ROUTE = Route([[0.0, 0.0], [3000.0, 0.0], [5000.0, 2000.0], [5000.0, 5000.0], [2500.0, 7000.0]])


def test_sigma_zero_is_lookahead_los():
    rng = np.random.default_rng(1)
    a = IntegralLOS(ROUTE, lookahead=400.0, sigma=0.0, period=0.1)
    b = LookaheadLOS(ROUTE, lookahead=400.0)
    for _ in range(200):
        p, v = rng.uniform(-500, 3500, 2), rng.normal(0, 5, 2)
        oa, ob = a(p, v), b(p, v)
        assert oa.psi_o == pytest.approx(ob.psi_o, abs=1e-12) and oa.psi_o_rate == pytest.approx(ob.psi_o_rate)
        assert oa.leg == ob.leg


def _kinematic(sigma, *, vc=0.3, speed=7.0, lookahead=400.0, duration=4000.0, h=0.5):
    """A ship that holds psi_o exactly at speed U through the water, in a cross current vc (to the left)."""
    route = Route([[0.0, 0.0], [1e6, 0.0]])
    g = IntegralLOS(route, lookahead=lookahead, sigma=sigma, period=h)
    pos = np.array([0.0, 0.0])
    vel = np.array([speed, vc])
    for _ in range(int(duration / h)):
        psi = g(pos, vel).psi_o
        vel = np.array([speed * math.cos(psi), speed * math.sin(psi) + vc])
        pos = pos + h * vel
    return pos[1], g, psi


def test_ilos_equilibrium_closed_form():
    """e -> 0, sigma y_i -> Delta tan(asin(Vc/U)) and the crab angle psi - gamma -> -asin(Vc/U)."""
    e, g, psi = _kinematic(1.75)
    assert abs(e) < 1e-3
    assert g.integral == pytest.approx(equilibrium_integral(0.3, 7.0, lookahead=400.0, sigma=1.75), rel=1e-4)
    assert psi == pytest.approx(-math.asin(0.3 / 7.0), rel=1e-4)


def test_plain_los_steady_offset_closed_form():
    e, _, psi = _kinematic(0.0)
    assert e == pytest.approx(plain_los_offset(0.3, 7.0, lookahead=400.0), rel=1e-4)
    assert e == pytest.approx(400.0 * math.tan(math.asin(0.3 / 7.0)), rel=1e-4)
    assert psi == pytest.approx(-math.asin(0.3 / 7.0), rel=1e-4)


def test_integral_frozen_outside_band_and_reset_on_leg_change():
    g = IntegralLOS(ROUTE, lookahead=400.0, sigma=2.0, period=1.0)
    g((100.0, -300.0), (7.0, 0.0))  # 300 m off: outside the 100 m band
    assert g.integral == 0.0
    g((100.0, -50.0), (7.0, 0.0))
    assert g.integral == pytest.approx(400.0 * -50.0 / (50.0**2 + 400.0**2))
    out = g((3001.0, 10.0), (7.0, 0.0))  # past the end of leg 0: leg 1, integral reset, then one step
    e1 = ROUTE.leg_frame(1, (3001.0, 10.0))[1]
    assert g.leg == 1 and out.cross_track == pytest.approx(e1)
    assert g.integral == pytest.approx(400.0 * e1 / (e1**2 + 400.0**2))


def test_per_waypoint_switch_distances():
    g = IntegralLOS(ROUTE, lookahead=400.0, sigma=0.0, period=0.1, switch_distances=[500.0, 0.0, 0.0])
    g((2400.0, 0.0), (7.0, 0.0))
    assert g.leg == 0
    g((2510.0, 0.0), (7.0, 0.0))
    assert g.leg == 1
    with pytest.raises(ValueError):
        IntegralLOS(ROUTE, lookahead=400.0, sigma=0.0, period=0.1, switch_distances=[1.0])


def test_wheel_over_on_a_circle_is_r_tan_half_alpha():
    R = 300.0
    th = np.linspace(0, math.pi, 2001)
    data = TurnData(th, R * np.sin(th), R * (1 - np.cos(th)))
    for deg in (10, 45, 90, 135):
        a = math.radians(deg)
        assert wheel_over_distance(data, a) == pytest.approx(R * math.tan(a / 2), rel=1e-5)
    assert np.allclose(
        np.degrees(route_course_changes(ROUTE)), [45.0, 45.0, math.degrees(math.atan2(2000, -2500)) - 90]
    )


def test_wheel_over_at_90_deg_is_the_manoeuvre_modules_advance():
    from mjship.metrics import manoeuvres
    from mjship.vessels.container.control_design import turning_trajectory
    from mjship.vessels.container.dynamics import ContainerShip
    from mjship.vessels.container.params import ContainerParams, steering_machine

    dyn = ContainerShip(ContainerParams(), steering=steering_machine("paper_a_2.3"))
    t, x, y, psi = turning_trajectory(dyn, rudder=math.radians(35.0), n_rpm=70.0)
    m = manoeuvres.turning_circle(t, x, y, psi, execute=0.0)
    data = turn_data(t, x, y, psi)
    assert wheel_over_distance(data, math.pi / 2) == pytest.approx(m["advance_m"], rel=1e-3)
    # a turn anticipates less than the advance for smaller course changes, and at least the geometric R tan(a/2)
    d45 = wheel_over_distance(data, math.radians(45))
    assert m["steady_turning_radius_m"] * math.tan(math.radians(22.5)) < d45 < m["advance_m"]


def test_leg_metrics_synthetic_track():
    """A track that enters leg 1 from 200 m left, overshoots 30 m to the right, then sits 2 m left."""
    from mjship.metrics.legs import leg_metrics

    route = Route([[0.0, 0.0], [1000.0, 0.0], [1000.0, 5000.0]])  # leg 1 along +y; left of it is -x
    t = np.arange(0, 1000.0, 1.0)
    e = np.where(t < 100, 200 - 2.3 * t, np.where(t < 200, -30 * np.sin(np.pi * (t - 100) / 100), 2.0))
    x, y = 1000.0 - e, 5.0 * t
    legs = np.ones_like(t, int)
    (m,) = leg_metrics(route, t, x, y, legs, band=10.0)
    assert m["entry_cross_track"] == pytest.approx(200.0)
    assert m["overshoot"] == pytest.approx(30.0, rel=1e-3)
    # |e| last leaves the band at t = 100 + 100 asin(10/30)/pi ... the falling side: 200 - asin(1/3)*100/pi
    assert m["settle_time"] == pytest.approx(200 - 100 * math.asin(1 / 3) / math.pi, abs=1.0)
    assert m["late_mean"] == pytest.approx(2.0) and m["late_rms"] == pytest.approx(2.0)


def _legs(name, **changes):
    from mjship.metrics.track import track_metrics
    from mjship.scenario.scenario import load_scenario, resolve_scenario

    sc = load_scenario(resolve_scenario(name))
    if changes:
        sc = sc.with_changes("controller", **changes)
    log, setup = sc.run()
    return track_metrics(setup, log)


@pytest.mark.slow
def test_container_route_ilos_wheel_over_calm_targets():
    """Issue 14: straight-leg RMS < 5 m and turn overshoot < 50 m on the container route (calm)."""
    m = _legs("container-ilos-route")
    turns = [leg for leg in m["legs"] if leg["leg"] >= 1]
    assert len(turns) == 3 and all(leg["settled"] for leg in turns)
    assert max(leg["steady_rms"] for leg in turns) < 5.0
    assert max(leg["overshoot"] for leg in turns) < 50.0
    assert m["rate_limited_rudder"] < 0.05


@pytest.mark.slow
def test_cross_current_ilos_removes_the_plain_los_offset():
    """0.3 m/s cross current: ILOS steady offset < 2 m; plain LOS keeps ~Delta tan(asin(Vc/U)) (closed form)."""
    ilos = _legs("container-ilos-cross-current")["legs"][0]
    plain = _legs("container-ilos-cross-current", sigma=0.0)["legs"][0]
    assert ilos["settled"] and abs(ilos["late_mean"]) < 2.0
    expected = plain_los_offset(0.3, 7.18, lookahead=400.0)
    assert plain["late_mean"] == pytest.approx(expected, rel=0.15)


def test_leg_cut_by_the_run_end_is_not_complete():
    from mjship.metrics.legs import leg_metrics

    route = Route([[0.0, 0.0], [1000.0, 0.0], [1000.0, 5000.0], [0.0, 5000.0]])
    t = np.arange(0, 100.0, 1.0)
    legs = np.where(t < 50, 0, 1)
    ms = leg_metrics(route, t, 10.0 * t, np.zeros_like(t), legs)
    assert [m["complete"] for m in ms] == [True, False]


def test_scenario_keys_of_ilos_are_checked():
    from mjship.scenario.scenario import ScenarioError, load_scenario

    sc = load_scenario("container-ilos-route")
    with pytest.raises(ScenarioError, match=r"\[controller\].wheel_over"):
        sc.with_changes("controller", guidance="lookahead").build()
    with pytest.raises(ScenarioError, match=r"\[controller\].k"):
        sc.with_changes("controller", k=-3.0)
    setup = sc.build()
    g = setup.controller.guidance
    assert isinstance(g, IntegralLOS) and g.sigma == pytest.approx(7.3296 / 4, rel=1e-3)  # U/4 at 70 rpm
    assert np.all(g.switch_distances > 300) and setup.controller.autopilot.design is not None
