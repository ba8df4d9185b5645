"""Issue 20's step study: every shipped scenario on RK4 at the candidate steps ``Ts / n`` (n in the
1-2-5 series), against its converged run (:mod:`mjship.scenario.steps`).

    python benchmarks/step_study.py [NAME ...]

Prints, per scenario, the largest position and heading error over the run at each candidate, the
converged run's own check (its difference from a run at twice its step), the candidate the rule
picks (the largest below 1e-6 m) and the step the scenario runs at now.  Scenarios of a vessel
without an RK4 step (the linear plants: Euler only) are listed and skipped.  The machine, the
versions and the load average are printed first (wall times are only indicative: the machine is
shared).
"""

import os
import platform
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import mujoco  # noqa: E402
import numpy as np  # noqa: E402

from mjship.scenario.scenario import load_scenario, shipped_scenarios  # noqa: E402
from mjship.scenario.steps import study  # noqa: E402

#: (finest candidate [s], prefix [s] or None for the whole run), where not Ts / 20 over the whole run:
#: the 1800 s routes stop at Ts / 5 (their reference at 0.0025 s is ~1.4 M steps), and the runs in
#: waves are studied over a prefix (a wave step costs ~10x a calm one in Python; their error is first
#: order in the step from the first seconds on, so a prefix shows it).
PLAN: dict[str, tuple[float, float | None]] = {
    "container-ilos-route": (0.02, None),
    "container-ilos-cross-current": (0.02, None),
    "paper-a-los-route": (0.02, None),
    "cybership-eight-moderate-sea": (0.005, 20.0),
    "container-course-rough-sea": (0.025, 60.0),
    "container-los-route-rough-sea": (0.01, 60.0),
    "container-ilos-route-rough-sea": (0.01, 60.0),
    "paper-b-4.4-circle-5.5": (0.005, 100.0),
    "paper-b-4.4-circle-7.5": (0.005, 100.0),
}


def main() -> None:
    names = sys.argv[1:] or list(shipped_scenarios())
    print(f"machine: {platform.machine()} {os.cpu_count()} cpus, {platform.platform()}")
    print(f"python {platform.python_version()}, mujoco {mujoco.__version__}, numpy {np.__version__}")
    print(f"load average (1, 5, 15 min): {' '.join(f'{x:.2f}' for x in os.getloadavg())}\n", flush=True)
    for name in names:
        scenario = load_scenario(name)
        s = scenario.settings
        if scenario.vessel()[0].timestep is None:
            print(f"{name}: vessel without an RK4 step (Euler at {s['timestep']:g} s): skipped\n", flush=True)
            continue
        smallest, prefix = PLAN.get(name, (s["control_period"] / 20, None))
        result = study(scenario, smallest=smallest, duration=prefix)
        print(result.table())
        print(f"  runs at {s['timestep']:g} s; rule picks {result.chosen:g} s\n", flush=True)
    print(f"load average at the end: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
