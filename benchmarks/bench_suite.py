"""Control steps per second of every mjship.suite task (python benchmarks/bench_suite.py).

Each task runs ``--steps`` control steps of uniform random actions (episodes restart at their
time limit), best of ``--repeats``; physics steps/s is that times the sub-steps per control
step.  Rates are given per second of wall time and per second of this process's CPU time
(``time.process_time``): on a shared, loaded machine the second is what one idle core gives.  For reference it also times mjship's bare closed loop (Plant + Vessel, no dm_control)
on the same CyberShip sub-steps.  Prints a markdown table for benchmarks/README.md.
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco  # noqa: E402
import numpy as np  # noqa: E402

from mjship import suite  # noqa: E402
from mjship.core.simulate import Plant, model_path  # noqa: E402
from mjship.vessels.cybership.dynamics import PlanarShip  # noqa: E402
from mjship.vessels.cybership.params import PAPER_B  # noqa: E402


def _best(run, repeats: int) -> tuple[float, float]:
    """Fastest ``(wall, cpu)`` seconds of ``repeats`` calls of ``run``."""
    wall = cpu = np.inf
    for _ in range(repeats):
        w0, c0 = time.perf_counter(), time.process_time()
        run()
        wall, cpu = min(wall, time.perf_counter() - w0), min(cpu, time.process_time() - c0)
    return wall, cpu


def time_task(domain: str, task: str, steps: int, repeats: int) -> tuple[float, float, int]:
    env = suite.load(domain, task, task_kwargs={"random": 0})
    spec = env.action_spec()
    rng = np.random.RandomState(0)
    actions = rng.uniform(spec.minimum, spec.maximum, size=(steps,) + spec.shape)
    n_sub = round(env.control_timestep() / env.physics.timestep())

    def run():
        ts = env.reset()
        for a in actions:
            if ts.last():
                ts = env.reset()
            ts = env.step(a)

    wall, cpu = _best(run, repeats)
    return steps / wall, steps / cpu, n_sub


def time_bare_loop(steps: int, repeats: int, n_sub: int) -> tuple[float, float]:
    plant = Plant(model_path("cybership/scene.xml"), PlanarShip(PAPER_B), timestep=0.005)
    rng = np.random.RandomState(0)
    actions = rng.uniform(-1, 1, size=(steps, 2))

    def run():
        plant.reset([0.0, 0.0, 0.0], [0.1, 0.0, 0.0])
        for a in actions:
            plant.data.ctrl[:] = a
            for _ in range(n_sub):
                plant.vessel.apply_loads(None)
                mujoco.mj_step(plant.model, plant.data)

    wall, cpu = _best(run, repeats)
    return steps / wall, steps / cpu


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=2000, help="control steps per timing")
    parser.add_argument("--repeats", type=int, default=3, help="timings per task (best is kept)")
    args = parser.parse_args()
    print(
        f"# {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
        f"python {platform.python_version()}, mujoco {mujoco.__version__}\n"
    )
    print(
        "| domain | task | control step [s] | physics steps / control step | control steps/s (wall) "
        "| control steps/s (CPU) | physics steps/s (CPU) |"
    )
    print("|---|---|---|---|---|---|---|")
    for domain, task in suite.ALL_TASKS:
        wall, cpu, n_sub = time_task(domain, task, args.steps, args.repeats)
        dt = suite.load(domain, task).control_timestep()
        print(f"| {domain} | {task} | {dt:g} | {n_sub} | {wall:,.0f} | {cpu:,.0f} | {cpu * n_sub:,.0f} |", flush=True)
    wall, cpu = time_bare_loop(args.steps, args.repeats, 20)
    print(f"| (bare mjship loop, no dm_control) | CyberShip | 0.1 | 20 | {wall:,.0f} | {cpu:,.0f} | {cpu * 20:,.0f} |")


if __name__ == "__main__":
    main()
