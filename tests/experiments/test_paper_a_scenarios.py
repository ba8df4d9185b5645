"""Paper A scenario types on the MuJoCo rudder plants, against the exact linear simulation."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from mjship.controllers.tytus import cosine_heading, ship_chain
from mjship.experiments.paper_a.analysis import design_check, fit_poles, simulate_linear
from mjship.scenario.scenario import Scenario, ScenarioError, load_scenario
from mjship.vessels.container.dynamics import linear_model_in_mjship_frame
from mjship.vessels.linear.models import A1, B1

LINEAR_ORDER = ("v", "r", "p", "phi", "psi")


def test_fig7_on_the_mujoco_plant_matches_the_exact_zoh_loop():
    sc = load_scenario("paper-a-fig7").with_changes("scenario", duration=20.0)
    log, setup = sc.run()
    t, x, demand, _ = simulate_linear(
        A1, B1, ship_chain(k=1000.0, period=0.01), cosine_heading(), duration=20.0, period=0.01
    )
    # heading obeys the same loop in mjship's frame (psi, r, p, delta map by signs)
    assert_allclose(log.column("psi"), x[:, 4], atol=5e-4)
    assert_allclose(np.abs(log.command[:-1, 0]), np.abs(demand[:-1]), rtol=0.02, atol=0.05)
    err = cosine_heading()(log.t) - log.column("psi")
    assert 0.01 < np.max(np.abs(err[log.t > 10])) < 0.02  # ~1/k of the ~20 rad rudder demand
    assert np.max(np.abs(log.command[:, 0])) > 15.0  # why no steering machine can do it


@pytest.mark.slow  # among the default suite's slowest (~10-25 s on 2 cores); CI runs it
def test_closed_loop_poles_fitted_from_mujoco_runs_match_the_analytic_ones():
    base = {
        "scenario": {"name": "poles", "duration": 6.0, "timestep": 0.002, "control_period": 0.002},
        "vessel": {"model": "linear", "system": "A1", "steering": "ideal"},
        "controller": {"type": "tytus", "k": 1000.0},
        "reference": {"type": "heading_cosine", "amplitude_deg": 0.0, "offset_deg": 0.0},
    }
    starts = [{"v": 0.5}, {"r_deg_s": 0.5}, {"p_deg_s": 0.5}, {"phi_deg": 2.0}, {"psi_deg": 5.0}]
    runs = []
    for start in starts:
        log, _ = Scenario({**base, "initial": start}).run()
        runs.append(np.column_stack([log.column(n) for n in LINEAR_ORDER]))
    fitted = fit_poles(np.array(runs), 0.002)
    A, b = linear_model_in_mjship_frame(A1, B1)
    analytic = design_check(A, b, ship_chain(k=1000.0, period=0.002)).poles
    assert_allclose(analytic, design_check(A1, B1, ship_chain(k=1000.0, period=0.002)).poles, rtol=1e-9)
    # semi-implicit Euler + zero-order hold at 2 ms: first-order error ~ |lambda|^2 h / 2
    assert_allclose(fitted, analytic, rtol=0.01, atol=1e-5)


def test_paper_a_scenario_errors_name_the_problem():
    sc = load_scenario("paper-a-los-route")
    with pytest.raises(ScenarioError, match=r"los_tytus needs a \[reference\] of type \"route\""):
        sc.with_changes("reference", type="heading_cosine", waypoints=None).build()
    with pytest.raises(ScenarioError, match=r"\[reference\].waypoints"):
        sc.with_changes("reference", waypoints=[[0.0, 0.0]]).build()
    with pytest.raises(ScenarioError, match="rudder"):
        load_scenario("eight").with_changes("controller", type="tytus", roots=None, integrators=None).build()
    with pytest.raises(ScenarioError, match="rudder_sign"):
        load_scenario("paper-a-fig7").with_changes("controller", rudder_sign=2.0)


def test_cli_run_reports_the_heading_error_of_the_logged_states(tmp_path):
    import json

    from mjship.cli.main import main
    from mjship.core.output import read_log_csv

    out = tmp_path / "f7"
    assert main(["run", "paper-a-fig7", "--out", str(out), "--set", "scenario.duration=6.0"]) == 0
    heading = json.loads((out / "summary.json").read_text())["heading"]
    cols = read_log_csv(out / "log.csv")
    err = (0.1 - 0.1 * np.cos(cols["t"])) - cols["psi"]
    assert heading["max_heading_error"] == pytest.approx(np.max(np.abs(err)), rel=1e-6)
    assert heading["max_rudder_demand"] == pytest.approx(np.max(np.abs(cols["rudder_cmd"])), rel=1e-6)
    assert main(["run", "paper-a-fig7", "--out", str(tmp_path / "bad"), "--set", "controller.k=-1.0"]) == 2
    assert not (tmp_path / "bad").exists()


def test_enclosure_guidance_without_a_solution_ends_the_run_cleanly(tmp_path, capsys):
    from mjship.cli.main import main

    out = tmp_path / "los"
    code = main(
        [
            "run",
            "paper-a-los-route",
            "--out",
            str(out),
            "--set",
            "scenario.duration=10.0",
            "--set",
            "controller.distance=100.0",
            "--set",
            'controller.outside="error"',
        ]
    )
    assert code == 3 and not out.exists()
    assert "farther than the enclosure radius d = 100 m" in capsys.readouterr().err
