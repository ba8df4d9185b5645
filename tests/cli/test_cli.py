"""The command line: outputs, exit statuses, nothing partial on bad input."""

import json
import os
import shutil
import subprocess

import numpy as np
import pytest

from mjship.cli.main import main
from mjship.core.output import read_log_csv
from mjship.scenario.scenario import shipped_scenarios


def _short(tmp_path, name="eight", duration=20.0, extra=""):
    src = shipped_scenarios()[name]  # the installed package's copy, not the source tree's
    text = src.read_text().replace("duration = 400.0", f"duration = {duration}")
    text = text.replace("duration = 300.0", f"duration = {duration}")
    path = tmp_path / f"{name}.toml"
    path.write_text(text + extra)
    return path


def test_run_writes_log_summary_and_figures(tmp_path):
    out = tmp_path / "out"
    assert main(["run", str(_short(tmp_path)), "--out", str(out)]) == 0
    assert {p.name for p in out.iterdir()} == {
        "log.csv",
        "summary.json",
        "tracking.png",
        "states.png",
        "columns.json",
        ".mjship-manifest.json",
    }
    header = (out / "log.csv").read_text().splitlines()[0].split(",")
    assert header[:10] == ["t", "x", "y", "psi", "u", "v", "r", "x_ref", "y_ref", "surge_cmd"]
    log = read_log_csv(out / "log.csv")
    summary = json.loads((out / "summary.json").read_text())
    err2 = (log["x"] - log["x_ref"]) ** 2 + (log["y"] - log["y_ref"]) ** 2
    assert summary["cost_eq29"] == pytest.approx(err2.mean(), rel=1e-6, abs=1e-15)  # eq. 29
    assert summary["max_position_error"] == pytest.approx(np.sqrt(err2.max()), rel=1e-6)
    assert len(log["t"]) == summary["samples"] == 201


def test_overrides_change_the_run(tmp_path):
    out = tmp_path / "o"
    assert (
        main(
            [
                "run",
                str(_short(tmp_path)),
                "--out",
                str(out),
                "--set",
                "controller.integrators=0",
                "--set",
                "controller.roots=[0.9]",
            ]
        )
        == 0
    )
    assert json.loads((out / "summary.json").read_text())["controller"] == "C1"


@pytest.mark.parametrize(
    "extra,message",
    [
        ("\n[weather]\nwind = 1\n", "unknown section"),
        ("", "no scenario file"),
    ],
)
def test_bad_input_exit_2_and_no_output(tmp_path, capsys, extra, message):
    path = _short(tmp_path, extra=extra) if extra else tmp_path / "missing.toml"
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("mjship: error:") and message in err and len(err.splitlines()) == 1
    assert not out.exists()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".out")]


def test_timestep_that_does_not_divide_the_period_exits_2(tmp_path, capsys):
    out = tmp_path / "out"
    code = main(["run", str(_short(tmp_path)), "--out", str(out), "--set", "scenario.timestep=0.03"])
    assert code == 2 and "does not divide" in capsys.readouterr().err
    assert not out.exists()


def test_blow_up_exit_3_and_no_output(tmp_path, capsys):
    """A 1 s physics step makes semi-implicit Euler unstable in yaw (dt d33/m33 = 2.4 > 2):
    MuJoCo flags BADQACC and resets silently; mjship must report it."""
    out = tmp_path / "out"
    code = main(
        [
            "run",
            "open-loop-turn",
            "--out",
            str(out),
            "--set",
            "scenario.control_period=1.0",
            "--set",
            "scenario.timestep=1.0",
            "--set",
            "scenario.integrator=euler",
        ]
    )
    err = capsys.readouterr().err.strip()
    assert code == 3 and "mjWARN_BADQACC" in err and len(err.splitlines()) == 1
    assert not out.exists()


def test_compare_runs_c1_c2_c3(tmp_path):
    out = tmp_path / "cmp"
    assert (
        main(["compare", str(_short(tmp_path, "paper-b-4.3-sinusoid", 30.0)), "--out", str(out), "--roots", "0.95"])
        == 0
    )
    summary = json.loads((out / "summary.json").read_text())
    assert set(summary["controllers"]) == {"C1", "C2", "C3"}
    assert (out / "compare.png").stat().st_size > 10000


def test_list_names_the_shipped_scenarios(capsys):
    assert main(["list"]) == 0
    assert "paper-b-4.3-sinusoid" in capsys.readouterr().out


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("mjship") is None, reason="console script not installed")
def test_installed_demo_runs_from_anywhere(tmp_path):
    """The README's quick start: the installed `mjship demo`, run outside the source tree."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    result = subprocess.run(
        ["mjship", "demo", "--out", str(tmp_path / "demo")],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert result.returncode == 0, result.stderr
    assert "outputs in" in result.stdout
    assert (tmp_path / "demo" / "eight" / "log.csv").exists()
    last = result.stdout.strip().splitlines()[-1]
    listed = set(last[last.index("(") + 1 : last.rindex(")")].split(", "))
    written = {
        p.relative_to(tmp_path / "demo").as_posix()
        for p in (tmp_path / "demo").rglob("*")
        if p.is_file() and p.name != ".mjship-manifest.json"
    }
    assert listed == written  # the last line names every file the demo wrote
