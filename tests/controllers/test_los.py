"""Line-of-sight guidance: geometry of the enclosure law, leg switching, fallbacks."""

import math

import numpy as np
import pytest

from mjship.controllers.los import EnclosureLOS, GuidanceError, GuidedAutopilot, LookaheadLOS, Route
from mjship.controllers.tytus import ship_chain

ROUTE = Route([[0, 0], [1000, 0], [1800, 600], [1800, 1600]])


def _wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


def test_enclosure_target_is_on_the_path_at_distance_d():
    rng = np.random.default_rng(1)
    d = 300.0
    for _ in range(200):
        leg = int(rng.integers(0, ROUTE.legs))
        s = rng.uniform(0, ROUTE.length[leg])
        e = rng.uniform(-0.95 * d, 0.95 * d)
        t = ROUTE.tangent[leg]
        pos = ROUTE.waypoints[leg] + s * t + e * np.array([-t[1], t[0]])
        los = EnclosureLOS(ROUTE, radius=d)
        los.leg = leg
        out = los(pos, (0.0, 0.0))
        target = np.array(out.target)
        assert ROUTE.distance(target)[0] == pytest.approx(0.0, abs=1e-6)
        assert np.hypot(*(target - pos)) == pytest.approx(d, rel=1e-9)
        assert out.psi_o == pytest.approx(math.atan2(*(target - pos)[::-1]), abs=1e-12)


def test_enclosure_on_a_straight_leg_is_gamma_minus_asin():
    route = Route([[0, 0], [1e4, 1e4]])
    los = EnclosureLOS(route, radius=200.0)
    for e in (-150.0, -20.0, 0.0, 80.0, 199.0):
        pos = np.array([3000.0, 3000.0]) + e * np.array([-1, 1]) / math.sqrt(2)
        los.reset()
        out = los(pos, (5.0, 1.0))
        assert out.cross_track == pytest.approx(e, abs=1e-9)
        assert out.psi_o == pytest.approx(math.pi / 4 - math.asin(e / 200.0), abs=1e-12)


@pytest.mark.parametrize("law", [EnclosureLOS(ROUTE, radius=250.0), LookaheadLOS(ROUTE, lookahead=250.0)])
def test_reference_rate_is_the_time_derivative(law):
    """psi_o_rate against a central difference along a straight ship motion."""
    p0, vel = np.array([600.0, -120.0]), np.array([6.0, 2.5])
    h = 1e-3
    law.reset()
    out = law(p0, vel)
    law.reset()
    ahead = law(p0 + h * vel, vel).psi_o
    law.reset()
    behind = law(p0 - h * vel, vel).psi_o
    assert out.psi_o_rate == pytest.approx(_wrap(ahead - behind) / (2 * h), rel=1e-5, abs=1e-10)


def test_corner_target_lies_on_the_next_leg():
    los = EnclosureLOS(ROUTE, radius=300.0)
    out = los((900.0, 10.0), (7.0, 0.0))  # 100 m before the first corner
    assert out.leg == 0
    target = np.array(out.target)
    s, e = ROUTE.leg_frame(1, target)
    assert e == pytest.approx(0.0, abs=1e-9) and 0 < s < ROUTE.length[1]


def test_legs_switch_when_the_waypoint_is_passed():
    los = LookaheadLOS(ROUTE, lookahead=200.0)
    assert los((999.0, 5.0), (1, 0)).leg == 0
    assert los((1001.0, 5.0), (1, 0)).leg == 1
    assert los((1790.0, 700.0), (0, 1)).leg == 2


def test_farther_than_d_is_an_error_or_the_documented_fallback():
    los = EnclosureLOS(ROUTE, radius=100.0)
    with pytest.raises(GuidanceError, match="farther than the enclosure radius"):
        los((500.0, 150.0), (7.0, 0.0))
    fallback = EnclosureLOS(ROUTE, radius=100.0, outside="perpendicular")
    out = fallback((500.0, 150.0), (7.0, 0.0))
    assert out.fallback and out.psi_o == pytest.approx(-math.pi / 2)
    # continuous with the enclosure law at |e| = d
    assert fallback((500.0, 99.9999), (7.0, 0.0)).psi_o == pytest.approx(-math.pi / 2, abs=2e-3)


def test_bad_routes_are_refused():
    with pytest.raises(ValueError, match="at least two"):
        Route([[0, 0]])
    with pytest.raises(ValueError, match="zero length"):
        Route([[0, 0], [0, 0], [1, 1]])


def test_guided_autopilot_steers_back_towards_the_path():
    names = ("x", "y", "psi", "u", "v", "r", "p", "phi")
    auto = ship_chain(period=0.1, rudder_sign=1.0, state_names=names)
    ctrl = GuidedAutopilot(EnclosureLOS(Route([[0, 0], [5000, 0]]), radius=500.0), auto, state_names=names)
    # ship 100 m left of an eastbound path, heading along it: psi_o < 0, so positive
    # yaw-rate rudder must be negative to turn right
    state = np.array([0.0, 100.0, 0.0, 7.0, 0.0, 0.0, 0.0, 0.0])
    ctrl.reset()
    delta = ctrl(0.0, state)[0]
    assert delta < 0 and ctrl.history[-1][1] == pytest.approx(100.0)
