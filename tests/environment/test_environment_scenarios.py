"""Environment tables in scenario files: validation, construction, determinism, the sea-compare CLI."""

import math

import numpy as np
import pytest

from mjship.cli.main import main
from mjship.environment import Current, Waves, Wind
from mjship.environment.seastate import sea_state
from mjship.scenario.scenario import Scenario, ScenarioError, load_scenario

BASE = {
    "scenario": {"name": "t", "duration": 2.0},
    "vessel": {"model": "cybership"},
    "controller": {"type": "linear_algebra", "integrators": 1, "roots": [0.9]},
    "reference": {"type": "eight", "a": 4.0, "b": 2.0, "period": 400.0},
    "initial": {"on_reference": True},
}


def _scenario(*tables, **sections):
    data = {**BASE, **sections, "disturbance": list(tables)}
    return Scenario(data)


@pytest.mark.parametrize(
    "table, key",
    [
        ({"type": "wind", "speed": 2.0, "directon_deg": 3.0}, "directon_deg"),
        ({"type": "wind", "speed": -1.0}, "speed"),
        ({"type": "waves", "tp": 1.0}, "hs"),
        ({"type": "waves", "hs": 0.02, "tp": 1.0, "spectrum": "bretschneider"}, "spectrum"),
        ({"type": "waves", "sea_state": "stormy"}, "sea_state"),
        ({"type": "waves", "hs": 0.02, "tp": 1.0, "gamma": 0.5}, "gamma"),
        ({"type": "current", "speed": 0.1, "time_constant": 0.0}, "time_constant"),
        ({"type": "current", "speed": "fast"}, "speed"),
        ({"type": "wind", "speed": 1.0, "gusts": "kaimal"}, "gusts"),
    ],
)
def test_bad_tables_name_the_key(table, key):
    with pytest.raises(ScenarioError, match=key):
        _scenario(table).build()


def test_tables_build_the_loads_in_radians_and_add_up():
    setup = _scenario(
        {"type": "current", "speed": 0.02, "direction_deg": 90.0},
        {"type": "wind", "speed": 1.0, "direction_deg": 45.0, "gusts": "harris"},
        {"type": "waves", "sea_state": "moderate", "direction_deg": -30.0},
    ).build()
    current, wind, waves = setup.load.loads
    assert isinstance(current, Current) and isinstance(wind, Wind) and isinstance(waves, Waves)
    np.testing.assert_allclose(current.current(0.0, None), [0.0, 0.02], atol=1e-15)
    assert wind.direction == pytest.approx(math.pi / 4) and waves.direction == pytest.approx(-math.pi / 6)
    expected = sea_state("moderate", scale=70.0)  # the CyberShip is a 1:70 model
    assert (waves.hs, waves.tp) == (expected.hs, expected.tp)
    assert setup.load.has_current


def test_named_sea_states_follow_pierson_moskowitz_and_froude_scaling():
    full = sea_state("moderate")
    assert full.hs == pytest.approx((1.25 + 2.5) / 2)
    # Fully developed: Hs = 0.21 U^2 / g and Tp = 2 pi U / (0.877 g) (Pierson & Moskowitz 1964), ~ 5 sqrt(Hs).
    assert full.hs == pytest.approx(0.21 * full.wind_speed**2 / 9.80665)
    assert full.tp == pytest.approx(5.0 * math.sqrt(full.hs), rel=0.01)
    model = sea_state("moderate", scale=70.0)
    assert model.hs == pytest.approx(full.hs / 70) and model.tp == pytest.approx(full.tp / math.sqrt(70))


def test_same_seed_same_run_different_seed_different_sea():
    tables = ({"type": "wind", "speed": 1.0, "gusts": "norsok"}, {"type": "waves", "hs": 0.02, "tp": 0.9})
    a, _ = _scenario(*tables).run()
    b, _ = _scenario(*tables).run()
    assert np.array_equal(a.state, b.state)
    c, _ = _scenario(*tables, scenario={"name": "t", "duration": 2.0, "seed": 1}).run()
    assert not np.array_equal(a.state, c.state)


def test_a_calm_sea_state_is_bit_identical_to_calm_water():
    """Hs = 0, no wind, no current: exactly the calm-water run."""
    calm, _ = Scenario({**BASE}).run()
    still, setup = _scenario(
        {"type": "current", "speed": 0.0},
        {"type": "wind", "speed": 0.0, "gusts": "harris"},
        {"type": "waves", "hs": 0.0, "tp": 1.0, "drift_coefficient": 1.0},
    ).run()
    assert len(setup.load.loads) == 3
    assert np.array_equal(calm.state, still.state)


def test_shipped_sea_scenarios_build_and_step():
    for name in ("cybership-eight-moderate-sea", "container-course-rough-sea"):
        scenario = load_scenario(name)
        scenario.data["scenario"]["duration"] = 4 * scenario.settings["control_period"]
        log, setup = scenario.run()
        assert np.all(np.isfinite(log.state)) and len(setup.load.loads) == 3


def test_heading_hold_needs_a_rudder_ship():
    with pytest.raises(ScenarioError, match="heading_hold"):
        Scenario({**BASE, "controller": {"type": "heading_hold"}}).build()


@pytest.mark.slow
def test_sea_compare_cli(tmp_path, capsys):
    out = tmp_path / "cmp"
    code = main(["sea-compare", "container-course-rough-sea", "--out", str(out), "--set", "scenario.duration=5.0"])
    assert code == 0
    for name in (
        "sea-vs-calm.png",
        "loads.png",
        "summary.json",
        "heading_hold/sea/log.csv",
        "heading_hold/calm/log.csv",
    ):
        assert (out / name).exists(), name
    # Bad input: exit 2, one line naming the key, no output folder.
    bad = tmp_path / "bad"
    code = main(["sea-compare", "container-course-rough-sea", "--out", str(bad), "--set", "scenario.duraton=5"])
    assert code == 2 and not bad.exists()
    assert "duraton" in capsys.readouterr().err
    calm = tmp_path / "calm"
    assert main(["sea-compare", "eight", "--out", str(calm)]) == 2 and not calm.exists()


def test_sea_surface_is_the_sea_the_hull_felt_and_apply_environment_matches_simulate():
    from mjship.environment import sea_surface

    scenario = load_scenario("cybership-eight-moderate-sea")
    scenario.data["scenario"]["duration"] = 1.0
    log, setup = scenario.run()
    waves = setup.load.loads[2]
    zeta = sea_surface(setup.load)
    x, y = np.meshgrid(np.linspace(-5, 5, 6), np.linspace(-3, 3, 4))
    np.testing.assert_array_equal(zeta(x, y, 0.7), waves.elevation(x, y, 0.7))
    assert sea_surface(None) is None and sea_surface(setup.load.loads[0]) is None
    # Vessel.apply_environment(load) = apply_loads(load(t, q, nu), load.current(t, q)), for task code.
    vessel, data = setup.plant.vessel, setup.plant.data
    vessel.apply_environment(setup.load)
    first = data.qfrc_applied.copy()
    vessel.apply_loads(setup.load(data.time, vessel.q, vessel.nu), setup.load.current(data.time, vessel.q))
    np.testing.assert_array_equal(first, data.qfrc_applied)
