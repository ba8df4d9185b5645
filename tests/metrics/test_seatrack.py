"""Track-keeping in a sea state vs calm water (issue 7 item 7): the metrics against independent answers."""

import copy
import json
import math

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from mjship.cli.main import main
from mjship.core.output import read_log_csv
from mjship.metrics.track import _los_heading, _path_distance, track_metrics
from mjship.scenario.scenario import Scenario, load_scenario

SEA = "container-los-route-rough-sea"


def _polyline_distance(points: np.ndarray, waypoints: np.ndarray) -> np.ndarray:
    """Distance of each point (n, 2) to the polyline, the last leg continued as a ray (as LOS sails it)."""
    best = np.full(len(points), np.inf)
    for j in range(len(waypoints) - 1):
        a, b = waypoints[j], waypoints[j + 1]
        lam = ((points - a) @ (b - a)) / ((b - a) @ (b - a))
        lam = np.clip(lam, 0.0, 1.0 if j < len(waypoints) - 2 else np.inf)
        foot = a + lam[:, None] * (b - a)
        best = np.minimum(best, np.sqrt(np.sum((points - foot) ** 2, axis=1)))
    return best


@pytest.fixture(scope="module")
def compared(tmp_path_factory):
    """sea-compare of the shipped scenario (60 s) and a plain run of its calm twin."""
    root = tmp_path_factory.mktemp("seatrack")
    assert main(["sea-compare", SEA, "--out", str(root / "cmp"), "--set", "scenario.duration=60.0"]) == 0
    assert main(["run", "paper-a-los-route", "--out", str(root / "plain"), "--set", "scenario.duration=60.0"]) == 0
    return root


def test_calm_run_is_a_plain_run_of_the_calm_scenario_bit_for_bit(compared):
    calm = (compared / "cmp" / "los_tytus" / "calm" / "log.csv").read_bytes()
    assert calm == (compared / "plain" / "log.csv").read_bytes()
    sea = read_log_csv(compared / "cmp" / "los_tytus" / "sea" / "log.csv")
    assert not np.array_equal(sea["y"], read_log_csv(compared / "plain" / "log.csv")["y"])


def test_cross_track_metric_is_the_distance_to_the_route_polyline(compared):
    waypoints = np.array(load_scenario(SEA).data["reference"]["waypoints"], float)
    for kind in ("sea", "calm"):
        folder = compared / "cmp" / "los_tytus" / kind
        log = read_log_csv(folder / "log.csv")
        track = json.loads((folder / "summary.json").read_text())["track"]
        d = _polyline_distance(np.column_stack([log["x"], log["y"]]), waypoints)
        assert track["rms_cross_track"] == pytest.approx(math.sqrt(np.mean(d**2)), rel=1e-12)
        assert track["max_cross_track"] == pytest.approx(d.max(), rel=1e-12)
        assert d[0] == pytest.approx(300.0)  # the scenario starts 300 m off the first leg
        # rudder rate from the logged rudder angle, and the rate-limit fraction (2.3 deg/s machine)
        rate = np.diff(log["delta"]) / np.diff(log["t"])
        assert track["rms_rate_rudder"] == pytest.approx(math.sqrt(np.mean(rate**2)), rel=1e-12)
        assert np.max(np.abs(rate)) <= math.radians(2.3) * (1 + 1e-9)
        assert track["rate_limited_rudder"] == pytest.approx(np.mean(np.abs(rate) >= 0.99 * math.radians(2.3)))


def test_los_heading_is_the_enclosure_bearing_on_a_straight_leg():
    """On leg 0 (along x), far from its end, the enclosure LOS gives psi_o = -asin(y / d)."""
    scenario = load_scenario("paper-a-los-route")
    scenario.data["scenario"]["duration"] = 60.0
    log, setup = scenario.run()
    psi_o = _los_heading(setup.controller, log)
    y = log.column("y")
    np.testing.assert_allclose(psi_o, -np.arcsin(y / 800.0), rtol=0, atol=1e-12)
    track = track_metrics(setup, log)
    err = np.remainder(psi_o - log.column("psi") + math.pi, 2 * math.pi) - math.pi
    assert track["rms_heading_error"] == pytest.approx(math.sqrt(np.mean(err**2)), rel=1e-12)


def _beam_wind_heel(direction_deg: float) -> tuple[float, float]:
    """Mean heel [rad] of the container ship on the first leg (along x) in a steady wind, minus calm,
    and the hydrostatic estimate ``K_wind / (rho g nabla GM)`` [rad] of the wind's mean heeling moment."""
    data = copy.deepcopy(load_scenario("paper-a-los-route").data)
    data["scenario"]["duration"] = 150.0
    data["controller"]["k"] = 3.0  # a loop that settles (k = 100 rate-limits, see README)
    data["initial"] = {"y": 0.0, "psi_deg": 0.0}
    calm = Scenario(copy.deepcopy(data))
    data["disturbance"] = [{"type": "wind", "speed": 15.0, "direction_deg": direction_deg}]
    heel = []
    for scenario in (Scenario(data), calm):
        log, setup = scenario.run()
        heel.append(track_metrics(setup, log, settle=60.0)["mean_heel"])
        if setup.load is not None:
            late = log.t >= 60.0
            k_wind = [
                setup.load.wrench(t, psi, u, v)[2]
                for t, psi, u, v in zip(
                    log.t[late], log.column("psi")[late], log.column("u")[late], log.column("v")[late]
                )
            ]
            P = setup.plant.dynamics.params
            hydrostatic = float(np.mean(k_wind)) / (P.rho * P.g * P.nabla * P.GM)
    return heel[0] - heel[1], hydrostatic


def test_steady_beam_wind_heels_the_ship_to_leeward():
    """Wind blowing towards starboard (heading 0, towards -90 deg) pushes the topsides to starboard:
    starboard side down, phi > 0 (mjship's convention), by about the hydrostatic heel of the wind's
    moment; from the other side the run is the mirror image (the hull is port-starboard symmetric and
    the calm run on the leg is straight), so the heel reverses exactly."""
    (to_starboard, estimate), (to_port, _) = _beam_wind_heel(-90.0), _beam_wind_heel(90.0)
    assert to_starboard > math.radians(0.1) and estimate > 0
    assert 0.5 < to_starboard / estimate < 2.0
    assert to_port == pytest.approx(-to_starboard, rel=1e-9)


def test_cybership_metrics_are_the_distance_to_the_eight_and_its_tangent():
    scenario = load_scenario("cybership-eight-moderate-sea")
    scenario.data["scenario"]["duration"] = 20.0
    log, setup = scenario.run()
    track = track_metrics(setup, log)
    ref = setup.reference
    points = np.column_stack([log.column("x"), log.column("y")])
    d = _path_distance(ref, log)
    grid = np.linspace(0.0, ref.period, 2001)
    curve = ref.position(grid)
    for i in range(0, len(points), 40):  # the exact distance to the curve, by minimising over time
        j = int(np.argmin(np.hypot(*(curve - points[i]).T)))
        res = minimize_scalar(
            lambda s: float(np.hypot(*(ref.position(s) - points[i]))),
            bounds=(grid[max(j - 1, 0)], grid[min(j + 1, 2000)]),
            method="bounded",
            options={"xatol": 1e-10},
        )
        assert d[i] == pytest.approx(res.fun, abs=1e-6)
    # distance to the path never exceeds the distance to the moving reference point
    assert np.all(d <= log.position_error + 1e-12)
    assert track["max_cross_track"] == pytest.approx(d.max(), rel=1e-12)
    err = np.remainder(ref.path_heading(log.t) - log.column("psi") + math.pi, 2 * math.pi) - math.pi
    assert track["max_heading_error"] == pytest.approx(np.max(np.abs(err)), rel=1e-12)
    assert {"rms_rate_surge", "rms_rate_yaw_moment", "saturated_surge", "saturated_yaw_moment"} <= set(track)
    for j, name in enumerate(setup.plant.dynamics.actuators):  # rates of what the actuators delivered
        applied = log.applied[:-1, j]
        assert np.all(np.abs(applied) <= setup.limits[j] * (1 + 1e-12))
        rate = np.diff(applied) / np.diff(log.t[:-1])
        assert track[f"rms_rate_{name}"] == pytest.approx(math.sqrt(np.mean(rate**2)), rel=1e-12)
    assert "mean_heel" not in track  # the planar CyberShip does not roll
