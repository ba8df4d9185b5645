"""Scenario files: every shipped one runs; bad input gets one error naming the key."""

import math

import numpy as np
import pytest

from mjship.scenario.scenario import Scenario, ScenarioError, load_scenario, shipped_scenarios

SHIPPED = shipped_scenarios()
# Every shipped scenario runs; long ones are cut to this many seconds here (their full
# runs are exercised by the commands and benchmarks that use them).
QUICK_DURATION = 30.0


@pytest.mark.parametrize("name", sorted(SHIPPED))
def test_every_shipped_scenario_runs(name):
    scenario = load_scenario(name)
    settings = scenario.settings
    duration = min(settings["duration"], QUICK_DURATION)
    duration = round(duration / settings["control_period"]) * settings["control_period"]
    log, setup = scenario.with_changes("scenario", duration=duration).run()
    assert np.all(np.isfinite(log.state))
    assert log.t[-1] == pytest.approx(duration)


def test_same_seed_same_result_bit_for_bit():
    scenario = load_scenario("paper-b-4.4-circle-5.5").with_changes("scenario", duration=40.0)
    a, _ = scenario.run()
    b, _ = scenario.run()
    np.testing.assert_array_equal(a.state, b.state)
    np.testing.assert_array_equal(a.command, b.command)
    c, _ = scenario.with_changes("scenario", seed=45).run()
    assert not np.array_equal(a.state, c.state)


def test_paper_b_disturbance_has_the_paper_mean():
    """Twu = 0.005 m11 rand etc., rand uniform on [0, 1]: mean 0.5 x amplitude."""
    from mjship.environment.loads import PaperBDisturbance
    from mjship.vessels.cybership.params import PAPER_B

    load = PaperBDisturbance(PAPER_B, hold=0.1)
    load.reset(np.random.default_rng(0), 2000.0)
    samples = np.array([load(0.1 * i, None, None) for i in range(20000)])
    amplitude = np.array([0.005 * 19.0, 0.0025 * 35.2, 0.02 * 4.2])
    np.testing.assert_allclose(samples.mean(axis=0), amplitude / 2, rtol=0.02)
    assert samples.min() >= 0 and np.all(samples.max(axis=0) <= amplitude)
    # held over one control period
    assert load(0.1 * 5 + 0.03, None, None) == load(0.1 * 5, None, None)


def _eight():
    return load_scenario("eight").data


@pytest.mark.parametrize(
    "section,change,message",
    [
        ("scenario", {"durration": 10.0}, "unknown key 'durration'"),
        ("scenario", {"timestep": 0.03}, "does not divide the control period"),
        ("scenario", {"timestep": -0.005}, "timestep: must be positive"),
        ("scenario", {"duration": math.nan}, "duration: must be finite"),
        ("scenario", {"duration": 10.05}, "whole number of control periods"),
        ("vessel", {"scale": -1.15}, "scale: must be positive"),
        ("vessel", {"params": "titanic"}, "params: must be one of"),
        ("vessel", {"model": "submarine"}, "unknown vessel 'submarine'"),
        ("controller", {"roots": [1.2]}, "roots"),
        ("controller", {"integrators": 2, "roots": [0.9, 0.8]}, "need 3 roots"),
        ("controller", {"taylor_order": 3}, "taylor_order: must be one of"),
        ("controller", {"type": "pid"}, "unknown type 'pid'"),
        ("reference", {"radius": 5.0}, "unknown key 'radius'"),
        ("initial", {"psi": 0.3}, "unknown key 'psi'"),
        ("disturbance", {"type": "paper_b", "scael": 1}, "unknown key 'scael'"),
    ],
)
def test_bad_input_names_the_problem(section, change, message):
    data = _eight()
    data.setdefault(section, {}).update(change)
    with pytest.raises(ScenarioError, match=message):
        Scenario(data).build()


def test_unknown_section_and_missing_section():
    data = _eight()
    data["weather"] = {}
    with pytest.raises(ScenarioError, match=r"unknown section \[weather\]"):
        Scenario(data)
    data = _eight()
    del data["vessel"]
    with pytest.raises(ScenarioError, match=r"missing section \[vessel\]"):
        Scenario(data)


def test_malformed_toml_file(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[scenario\nname = 1\n")
    with pytest.raises(ScenarioError, match="not valid TOML"):
        load_scenario(bad)
