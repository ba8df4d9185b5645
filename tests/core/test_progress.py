"""Progress that reads right in a log file: no carriage returns outside a terminal, an ETA, no GLFW noise."""

from __future__ import annotations

import io
import os
import subprocess
import sys
from pathlib import Path

from tqdm import tqdm

from mjship.core.progress import LineStream, Steps, clock, stream

ROOT = Path(__file__).resolve().parents[2]


def test_a_bar_outside_a_terminal_writes_one_line_per_state():
    log = io.StringIO()
    assert isinstance(stream(log), LineStream)
    bar = tqdm(total=3, desc="job", file=stream(log), mininterval=0, miniters=1)
    for _ in range(3):
        bar.update(1)
    bar.close()
    text = log.getvalue()
    assert "\r" not in text
    lines = text.splitlines()
    assert len(lines) >= 4 and lines[0].startswith("job:   0%") and lines[-1].startswith("job: 100%")
    assert all(line.strip() for line in lines)


def test_steps_are_lines_with_elapsed_and_eta():
    log = io.StringIO()
    steps = Steps("report", 3, file=log)
    for name in ("a", "b", "c", "d"):  # one more than announced: the total grows, never a negative ETA
        steps.step(name)
    steps.close()
    lines = log.getvalue().splitlines()
    assert lines[0] == "report [1/3] a (0s elapsed)"
    assert lines[1].startswith("report [2/3] b (0s elapsed, ETA ~")
    assert lines[3].startswith("report [4/4] d (")
    assert lines[4].startswith("report: done in ")
    assert clock(3725) == "1h02m" and clock(65) == "1m05s"


def test_paper_a_report_progress_is_one_line_per_section_outside_a_terminal(capsys):
    from mjship.experiments.paper_a.report import _SectionProgress

    lines = _SectionProgress(["# title"])
    lines += ["## 1. The linear models", ""]
    lines.append("## 2. Design check")
    lines.done()
    err = capsys.readouterr().err
    assert "\r" not in err
    shown = err.splitlines()
    assert shown[0] == "paper A report [1/11] 1. The linear models (0s elapsed)"
    assert shown[1].startswith("paper A report [2/11] 2. Design check (0s elapsed, ETA ~")
    assert shown[2].startswith("paper A report: done in ")


def test_sea_keeping_report_announces_each_run_with_an_eta(capsys):
    from mjship.experiments.sea_keeping import report

    report._progress = Steps("sea-keeping report", report.RUNS[1])
    try:
        report._step("paper k=100")
        report._step("k=auto")
    finally:
        report._progress = None
    shown = capsys.readouterr().err.splitlines()
    assert shown[0] == "sea-keeping report [1/15] paper k=100 (0s elapsed)"
    assert shown[1].startswith("sea-keeping report [2/15] k=auto (0s elapsed, ETA ~")


def test_no_glfw_warning_where_mjship_opens_no_window():
    """dm_control imports glfw, which warns when there is no display: mjship opened no window, so silence."""
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY", "MUJOCO_GL")}
    env["PYTHONPATH"] = str(ROOT)
    proc = subprocess.run(
        [sys.executable, "-c", "import mjship.suite.base, mjship.gym.env"],
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    assert "GLFWError" not in proc.stderr and "DISPLAY" not in proc.stderr, proc.stderr
