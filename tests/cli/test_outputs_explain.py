"""Outputs explain themselves: strict JSON, documented columns, provenance, show/load_run round trips."""

from __future__ import annotations

import argparse
import json
import math
import tomllib
from importlib.metadata import version

import mujoco
import numpy as np
import pytest

import mjship
from mjship.cli import main, show
from mjship.cli.main import build_parser
from mjship.core import jsonout
from mjship.scenario.scenario import Scenario, load_scenario, shipped_scenarios


def _strict(text: str):
    def refuse(name):
        raise AssertionError(f"non-JSON constant {name}")

    return json.loads(text, parse_constant=refuse)


def test_json_writer_is_strict():
    data = {
        "nan": math.nan,
        "inf": np.inf,
        "neg": -np.inf,
        "b": np.bool_(True),
        "i": np.int64(3),
        "arr": np.array([1.0, np.nan]),
        "t": (1, 2.5),
        "f": np.float32(0.5),
    }
    text = jsonout.dumps(data)
    assert _strict(text) == {
        "nan": None,
        "inf": None,
        "neg": None,
        "b": True,
        "i": 3,
        "arr": [1.0, None],
        "t": [1, 2.5],
        "f": 0.5,
    }
    assert "NaN" not in text and "Infinity" not in text


def test_every_argument_of_every_command_has_help():
    missing = []

    def walk(parser, prefix):
        for action in parser._actions:
            if isinstance(action, argparse._SubParsersAction):
                for name, sub in action.choices.items():
                    walk(sub, f"{prefix} {name}")
            elif not isinstance(action, argparse._HelpAction) and not (action.help and action.help.strip()):
                missing.append(f"{prefix} {'/'.join(action.option_strings) or action.dest}")

    walk(build_parser(), "mjship")
    assert missing == []


def test_version(capsys):
    with pytest.raises(SystemExit) as stop:
        main(["--version"])
    assert stop.value.code == 0
    assert capsys.readouterr().out.strip() == f"mjship {version('mjship')}" == f"mjship {mjship.__version__}"


@pytest.mark.parametrize("name", list(shipped_scenarios()))
def test_show_prints_every_key_and_loads_back_identically(name, capsys):
    assert main(["show", name]) == 0
    text = capsys.readouterr().out
    original = load_scenario(name)
    back = Scenario(tomllib.loads(text))
    assert show.resolved(back) == show.resolved(original)
    for section, values in show.resolved(original).items():
        for table in values if isinstance(values, list) else [values]:
            for key in table:
                assert f"\n{key} = " in text or f"\n# {key} = " in text, f"[{section}].{key} not shown"


def _run(tmp_path, *argv):
    out = tmp_path / "run"
    assert main(["run", *argv, "--out", str(out)]) == 0
    return out


def test_run_folder_explains_itself_and_loads_back(tmp_path, capsys):
    out = _run(tmp_path, "eight", "--set", "scenario.duration=3")
    summary = _strict((out / "summary.json").read_text())
    assert summary["provenance"]["mujoco"] == mujoco.__version__
    assert summary["provenance"]["numpy"] == np.__version__
    assert summary["provenance"]["mjship"] == mjship.__version__
    assert summary["provenance"]["machine"]["system"]
    assert summary["resolved_scenario"] == show.resolved(load_scenario("eight").with_changes("scenario", duration=3))
    assert summary["resolved_scenario"]["controller"]["anti_windup"] is False  # a boolean, not 0.0
    header = (out / "log.csv").read_text().splitlines()[0].split(",")
    columns = _strict((out / "columns.json").read_text())
    assert columns["order"] == header
    assert all(columns["columns"][c]["unit"] not in ("", "?") for c in header)
    assert columns["columns"]["psi"]["unit"] == "rad" and columns["columns"]["surge"]["unit"] == "N"
    run = mjship.load_run(out)
    log = {k: np.asarray(run["log"][k]) for k in header}
    assert len(log["t"]) == summary["samples"] == 31
    err = np.hypot(log["x"] - log["x_ref"], log["y"] - log["y_ref"])
    assert np.sqrt(np.mean(err**2)) == pytest.approx(summary["rms_position_error"], rel=1e-9)
    assert run["summary"] == summary and run["columns"] == columns["columns"]


def test_heading_run_prints_and_plots_the_heading_error(tmp_path, capsys):
    out = _run(tmp_path, "paper-a-fig7", "--set", "scenario.duration=5")
    line = capsys.readouterr().out.strip()
    summary = _strict((out / "summary.json").read_text())
    rms_deg = math.degrees(summary["heading"]["rms_heading_error"])
    assert f"heading error RMS {rms_deg:.3g} deg" in line and "nan" not in line
    assert summary["kind"] == "heading" and summary["cost_eq29"] is None  # no position reference: null
    assert summary["figures"] == ["heading.png", "states.png"] and (out / "heading.png").exists()
    assert not (out / "tracking.png").exists()


def test_route_run_prints_the_cross_track_distance(tmp_path, capsys):
    out = _run(tmp_path, "paper-a-los-route", "--set", "scenario.duration=20")
    line = capsys.readouterr().out.strip()
    summary = _strict((out / "summary.json").read_text())
    assert f"cross-track RMS {summary['route']['rms_distance']:.4g} m" in line and "nan" not in line
    assert summary["figures"] == ["route.png", "states.png"]


def test_video_line_says_where_the_video_is(tmp_path, capsys):
    from mjship.render import backend

    if backend.PROBLEM is not None:
        pytest.skip(backend.PROBLEM)
    out = _run(tmp_path, "eight", "--set", "scenario.duration=1", "--video")
    assert capsys.readouterr().out.strip().splitlines()[-1] == f"video: {out / 'video.mp4'}"
    assert (out / "video.mp4").stat().st_size > 0


def test_monte_carlo_fig3_draws_diverged_trials_apart_from_the_costs(tmp_path, monkeypatch):
    """Diverged trials have no cost: they go in a strip above the cost axes, not at a made-up cost."""
    import matplotlib.pyplot as plt

    from mjship.experiments.paper_b import mc_plots

    figures = []
    monkeypatch.setattr(mc_plots.plt, "close", lambda fig: figures.append(fig))
    cost = np.array([2.0, 3.0, 5.0, 7.0])
    diverged = np.array([False, True, False, True])
    traj = np.zeros((4, 5, 2))
    traj[:, :, 0] = np.arange(5)
    result = {
        "label": "C2",
        "trajectory": traj,
        "cost": cost,
        "sample": np.arange(4),
        "diverged": diverged,
        "reference": traj[0],
    }
    mc_plots.figure3(tmp_path / "fig3.png", [result])
    ax = figures[0].axes[1]
    strip = [ln for ln in ax.get_lines() if ln.get_label().startswith("diverged")]
    assert len(strip) == 1
    np.testing.assert_array_equal(strip[0].get_xdata(), [1, 3])
    assert strip[0].get_transform() == ax.get_xaxis_transform() and np.all(strip[0].get_ydata() > 1.0)
    on_cost_axis = np.concatenate([ln.get_ydata() for ln in ax.get_lines() if ln not in strip])
    assert set(on_cost_axis) <= {2.0, 5.0}  # only converged trials' costs
    plt.close(figures[0])
