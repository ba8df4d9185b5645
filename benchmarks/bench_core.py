"""Core speed: physics steps/s of one CyberShip with hydrodynamics vs bare mj_step,
and microseconds per controller call.

    python benchmarks/bench_core.py [--json out.json]
"""

from __future__ import annotations

import argparse
import platform
import time

import mujoco
import numpy as np

from mjship.controllers import LinearAlgebraController
from mjship.core.references import EightShape
from mjship.core.simulate import Plant, model_path
from mjship.core.vessel import check_warnings
from mjship.vessels.cybership.dynamics import PlanarShip
from mjship.vessels.cybership.params import PAPER_B


def best_of(fn, n, repeats=5):
    """Best (least disturbed) seconds per call over ``repeats`` runs of ``n`` calls."""
    best = np.inf
    for _ in range(repeats):
        start = time.perf_counter()
        fn(n)
        best = min(best, (time.perf_counter() - start) / n)
    return best


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--json", default=None)
    args = parser.parse_args()
    plant = Plant(model_path("cybership/scene.xml"), PlanarShip(PAPER_B), timestep=0.005)
    plant.reset([0, 0, 0.3], [0.1, 0.0, 0.01])
    plant.data.ctrl[:] = [0.5, 0.1]
    m, d, vessel = plant.model, plant.data, plant.vessel

    def bare(n):
        for _ in range(n):
            mujoco.mj_step(m, d)

    def hydro(n):
        for _ in range(n):
            vessel.step()

    def hydro_checked_per_control(n):  # the simulator's loop: warnings checked once per Ts
        for i in range(n):
            vessel.apply_environment(None)
            mujoco.mj_step(m, d)
            if i % 20 == 19:
                check_warnings(d)

    results = {
        "machine": f"{platform.processor() or platform.machine()}, {platform.system()}, "
        f"python {platform.python_version()}, mujoco {mujoco.__version__}"
    }
    for name, fn in [
        ("bare_mj_step", bare),
        ("vessel_step", hydro),
        ("simulator_inner_step", hydro_checked_per_control),
    ]:
        plant.reset([0, 0, 0.3], [0.1, 0.0, 0.01])
        seconds = best_of(fn, 20000)
        results[name] = {"us_per_step": seconds * 1e6, "steps_per_s": 1 / seconds}
    reference = EightShape()
    state = np.array([0.1, 0.05, 0.8, 0.08, 0.0, 0.01])
    for p in (0, 1, 2):
        c = LinearAlgebraController(params=PAPER_B, period=0.1, roots=[0.9] * (p + 1))
        seconds = best_of(lambda n: [c(i * 0.1, state, reference) for i in range(n)], 5000)
        results[f"C{p + 1}_call"] = {"us_per_call": seconds * 1e6}
    for key, value in results.items():
        print(f"{key:24s} {value}")
    if args.json:
        from mjship.core.jsonout import write_json

        write_json(results, args.json)  # strict JSON, like every file mjship writes


if __name__ == "__main__":
    main()
