"""Issue 24: inputs that are neither a one-line table row nor silently accepted (say what was done)."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest

import mjship
from mjship.cli import main
from mjship.core.schema import ScenarioError


def test_huge_seed_is_used_and_said(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    seed = 10**200
    assert main(["run", "eight", "--set", f"scenario.seed={seed}", "--set", "scenario.duration=1", "--out", "o"]) == 0
    err = capsys.readouterr().err
    assert "mjship: note: [scenario].seed = 100000000000... (201 digits) is used in full" in err
    assert json.loads((tmp_path / "o" / "summary.json").read_text())["resolved_scenario"]["scenario"]["seed"] == seed


def test_local_folder_never_hides_a_shipped_scenario_and_a_file_is_noted(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "eight").mkdir()
    assert main(["show", "eight"]) == 0
    assert "[initial]\non_reference = true" in capsys.readouterr().out
    (tmp_path / "eight").rmdir()
    (tmp_path / "eight").write_text("not toml\n")
    assert main(["run", "eight", "--out", "o"]) == 2
    err = capsys.readouterr().err
    assert "mjship: note: 'eight' is the local file ./eight, not the shipped scenario eight" in err


def test_show_on_reference_does_not_invite_the_edit():
    resolved = mjship.load_scenario("eight").resolved()
    assert resolved["initial"] == {"on_reference": True}


def test_load_scenario_of_a_number_is_a_scenario_error():
    with pytest.raises(ScenarioError, match="load_scenario: expected a file path or a shipped scenario's name"):
        mjship.load_scenario(42)


def test_view_without_display_is_one_line(tmp_path):
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    proc = subprocess.run(
        [sys.executable, "-m", "mjship", "view", "eight"], env=env, capture_output=True, text=True, timeout=120
    )
    assert proc.returncode == 2
    assert proc.stderr.strip() == "mjship: error: no display: use xvfb-run, or `mjship render` for a video"


@pytest.mark.parametrize("display", ["", ":0"])
def test_glx_through_the_python_api_is_mjship_one_line(display):
    code = (
        "import gymnasium as gym, mjship.gym\n"
        "from mjship.render.backend import GLUnavailableError\n"
        "env = gym.make('mjship/CyberShip-TrackEight-v0', render_mode='rgb_array'); env.reset(seed=0)\n"
        "try:\n    env.render()\nexcept GLUnavailableError as err:\n    print(err)\n"
    )
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    env.update(MUJOCO_GL="glx", **({"DISPLAY": display} if display else {}))
    proc = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert "no OpenGL for rendering: MUJOCO_GL='glx'" in proc.stdout
    assert ("needs a display" if not display else "is not accepted by dm_control") in proc.stdout


def _write_run(folder):
    folder.mkdir()
    (folder / "log.csv").write_text("t,x\n0,1\n")
    (folder / "summary.json").write_text("{}")


def test_load_run_says_what_is_wrong(tmp_path):
    with pytest.raises(FileNotFoundError, match="no such folder"):
        mjship.load_run(tmp_path / "absent")
    run = tmp_path / "r"
    _write_run(run)
    assert mjship.load_run(run)["summary"] == {}
    (run / "summary.json").write_text("{not json")
    with pytest.raises(mjship.RunFolderError, match=r"r/summary.json: not valid JSON"):
        mjship.load_run(run)
    (run / "summary.json").unlink()
    with pytest.raises(mjship.RunFolderError, match=r"r/summary.json: missing; the run folder is incomplete"):
        mjship.load_run(run)
    (run / "summary.json").write_text("{}")
    (run / "log.csv").write_text("t,x\n")
    with pytest.raises(mjship.RunFolderError, match=r"r/log.csv: has its header but no rows"):
        mjship.load_run(run)
    mc = tmp_path / "mc"
    mc.mkdir()
    (mc / "samples.csv").write_text("a\n")
    with pytest.raises(mjship.RunFolderError, match=r"mc: a Monte Carlo folder \(`mjship mc`\), not one run"):
        mjship.load_run(mc)


def test_linear_plant_outside_its_small_angle_range_warns(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["run", "linear-a1-zigzag-10-10", "--out", "o"]) == 0
    line = capsys.readouterr().out
    assert "(WARNING: the linear model left its small-angle range (roll reached 195 deg" in line
    summary = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert summary["model_range"]["max_roll_deg"] > 30 and "warning" in summary["model_range"]


def test_gym_seeds_beyond_32_bits_and_inf_actions_agree():
    import gymnasium as gym

    import mjship.gym  # noqa: F401
    from mjship.gym.vector import TrackVectorEnv

    env = gym.make("mjship/CyberShip-TrackEight-v0")
    a, _ = env.reset(seed=2**40)
    b, _ = env.reset(seed=2**40)
    c, _ = env.reset(seed=2**40 + 2**32)
    assert np.array_equal(a, b) and not np.array_equal(a, c)
    _, reward, terminated, _, info = env.step(np.array([np.inf, 0.0]))
    assert terminated and reward == 0.0 and "non-finite action" in info["physics_error"]
    vec = TrackVectorEnv(2, reference="eight")
    first, _ = vec.reset(seed=2**40)
    obs, reward, terminated, truncated, _ = vec.step(np.array([[np.inf, 0.0], [0.5, 0.0]]))
    assert terminated.tolist() == [True, False] and reward[0] == 0.0 and not truncated.any()
    assert np.array_equal(obs[0], first[0])
