"""Regenerate README's "What we found reproducing paper B" table.

Runs every ``mjship compare`` command of the table (``COMMANDS``), reads each run's
``summary.json`` and prints the Markdown rows, with the versions they came from::

    PYTHONPATH=. python reports/paper-b/make_table.py

Each cell is C1 / C2 / C3: ``C`` = eq. 29 cost [m^2] to 3 significant figures, ``final`` =
position error at the end [m] to 2.  ``tests/cli/test_readme_paper_b.py`` re-runs one row's
command and compares it with the README, through :func:`cell`.
"""

from __future__ import annotations

import json
import platform
import shlex
import subprocess
import sys
import tempfile
from pathlib import Path

SCENARIOS = {
    "4.3 sinusoid, +15 % mismatch": "paper-b-4.3-sinusoid",
    "4.4 circle r = 5.5 m, eq. 32 loads": "paper-b-4.4-circle-5.5",
    "4.4 circle r = 10 m, eq. 32 loads": "paper-b-4.4-circle-10",
}
# Column header -> (suffix of its README output folder, the ``--set`` options of its command).  The controller inverts the model
# named by ``controller.nominal`` (default "paper_b"), so the Lefeber columns set both the
# plant's and the controller's parameters.
COLUMNS = {
    "damping as printed (d22 = 1, d33 = 10)": ("", []),
    "Lefeber et al. (d22 = 10, d33 = 1), no anti-windup": (
        "-lefeber",
        ["--set", 'vessel.params="lefeber"', "--set", 'controller.nominal="lefeber"'],
    ),
    "Lefeber, anti-windup": (
        "-lefeber-aw",
        ["--set", 'vessel.params="lefeber"', "--set", 'controller.nominal="lefeber"', "--set", "controller.anti_windup=true"],
    ),
}


def command(scenario: str, column: str, out: str | None = None) -> list[str]:
    """The ``mjship compare`` command line of one cell (without the interpreter), writing to
    ``out`` (by default the README's folder, ``runs/pb`` + the scenario less ``paper-b-`` + the suffix)."""
    suffix, options = COLUMNS[column]
    if out is None:
        out = f"runs/pb{scenario.removeprefix('paper-b-')}{suffix}"
    return ["mjship", "compare", scenario, *options, "--out", out]


def _sig(value: float, digits: int) -> str:
    """``value`` to ``digits`` significant figures (``11.0``, ``160``); below 0.01 as ``2.0e-3``."""
    if value != 0 and abs(value) < 0.01:
        mantissa, exponent = f"{value:.{digits - 1}e}".split("e")
        return f"{mantissa}e{int(exponent)}"
    text = f"{value:#.{digits}g}".rstrip(".")  # 11.0 keeps its zero, 160. loses its point
    return f"{float(text):.0f}" if "e+" in text else text  # 1.6e+02 -> 160


def cell(summary: dict) -> str:
    """A table cell from a ``compare`` ``summary.json``."""
    runs = [summary["controllers"][label] for label in ("C1", "C2", "C3")]
    cost = " / ".join(_sig(s["cost_eq29"], 3) for s in runs)
    final = " / ".join(_sig(s["final_position_error"], 2) for s in runs)
    saturated = " / ".join(f"{100 * s['saturated_fraction']:.0f}" for s in runs)
    return f"C {cost}; final {final} m; sat. {saturated} %"


def run_cell(scenario: str, column: str, python: str = sys.executable) -> str:
    with tempfile.TemporaryDirectory() as tmp:
        out = str(Path(tmp) / "out")
        subprocess.run([python, "-m", *command(scenario, column, out)], check=True, stdout=subprocess.DEVNULL)
        return cell(json.loads((Path(out) / "summary.json").read_text()))


def versions() -> str:
    import mujoco
    import numpy

    import mjship

    return (
        f"mjship {mjship.__version__}, mujoco {mujoco.__version__}, numpy {numpy.__version__}, "
        f"Python {platform.python_version()}"
    )


def main() -> int:
    print("| scenario | " + " | ".join(COLUMNS) + " |")
    print("|---" * (len(COLUMNS) + 1) + "|")
    for row, scenario in SCENARIOS.items():
        cells = [run_cell(scenario, column) for column in COLUMNS]
        print(f"| {row} | " + " | ".join(cells) + " |", flush=True)
    print()
    for scenario in SCENARIOS.values():
        for column in COLUMNS:
            print(shlex.join(command(scenario, column)))
    print(versions())
    return 0


if __name__ == "__main__":
    sys.exit(main())
