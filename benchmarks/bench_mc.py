"""Paper B's Monte Carlo experiment end to end, against a bare ``mj_step`` in the same run.

    python benchmarks/bench_mc.py              # the full 3 x 1000 x 400 s experiment (~0.5-1 min)
    python benchmarks/bench_mc.py --quick      # the baseline, the breakdown and 3 x 100 samples

Prints (issue 11's target: ``mjship mc paper-b-mc-eight``, 3 x 1000 samples x 400 s, <= 15 s wall on
this 2-core machine):

* the baseline: a bare ``mj_step`` of the CyberShip scene (no hydrodynamics, as loaded), and of the
  500-hull fleet MjModel the experiment steps (per hull), microseconds;
* the experiment through :func:`~mjship.experiments.paper_b.mc_run.run_experiment` with its default
  executor (one process per CPU) and default chunks: wall time, CPU time of all processes, the
  vessel-steps simulated, and the cost of one vessel-step as a multiple of the bare ``mj_step``;
* where a chunk's time goes (one C2 chunk of 500 samples, in this process): the fleet's ``mj_step``,
  its numpy hydrodynamics (``model_qacc``), the batched controller, the rest of the loop; and the
  output stage (``samples.csv``, ``summary.json``, ``table1.md``, ``fig3.png`` from the chunk files);
* chunk-file bytes per sample.
"""

from __future__ import annotations

import argparse
import csv
import os
import platform
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import mujoco  # noqa: E402
import numpy as np  # noqa: E402

from mjship.controllers import LinearAlgebraController  # noqa: E402
from mjship.core.simulate import load_model, model_path  # noqa: E402
from mjship.experiments.paper_b.mc_run import run_experiment  # noqa: E402
from mjship.experiments.paper_b.montecarlo import Experiment, run_chunk  # noqa: E402
from mjship.scenario.scenario import load_scenario  # noqa: E402
from mjship.vessels.cybership import fleet  # noqa: E402


def cpu_times() -> float:
    t = os.times()
    return t.user + t.system + t.children_user + t.children_system


def bare_mj_step(model: mujoco.MjModel, steps: int, repeats: int = 3) -> float:
    """Seconds per ``mj_step`` (best of ``repeats``: the machine is shared)."""
    data = mujoco.MjData(model)
    best = np.inf
    for _ in range(repeats):
        t = time.perf_counter()
        mujoco.mj_step(model, data, steps)
        best = min(best, (time.perf_counter() - t) / steps)
    return best


def vessel_steps(samples_csv: Path, timestep: float, duration: float) -> int:
    """Hull-steps the experiment simulated: each sample until it was flagged (or to the end)."""
    total = 0
    with open(samples_csv) as fh:
        for row in csv.DictReader(fh):
            end = float(row["diverged_at"]) if row["diverged"] == "1" else duration
            total += round(end / timestep)
    return total


class Timer:
    """Accumulated wall seconds of the wrapped calls."""

    def __init__(self):
        self.seconds = 0.0

    def wrap(self, fn):
        def timed(*args, **kwargs):
            t = time.perf_counter()
            try:
                return fn(*args, **kwargs)
            finally:
                self.seconds += time.perf_counter() - t

        return timed


def chunk_breakdown(experiment: Experiment) -> dict:
    """Seconds of one C2 chunk (500 samples) by part, in this process."""
    chunk = next(c for c in experiment.chunks(500) if c.variant.label == "C2")
    parts = {name: Timer() for name in ("mj_step", "hydrodynamics", "controller")}
    saved = fleet.BatchPlant.step, fleet.BatchPlant.model_qacc, LinearAlgebraController.__call__
    fleet.BatchPlant.step = parts["mj_step"].wrap(saved[0])
    fleet.BatchPlant.model_qacc = parts["hydrodynamics"].wrap(saved[1])
    LinearAlgebraController.__call__ = parts["controller"].wrap(saved[2])
    try:
        t = time.perf_counter()
        result = run_chunk(chunk)
        total = time.perf_counter() - t
    finally:
        fleet.BatchPlant.step, fleet.BatchPlant.model_qacc, LinearAlgebraController.__call__ = saved
    out = {name: timer.seconds for name, timer in parts.items()}
    out["rest"] = total - sum(out.values())
    out["total"] = total
    out["samples"] = chunk.stop - chunk.start
    out["diverged"] = int(result["diverged"].sum())
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="3 x 100 samples instead of 3 x 1000")
    args = parser.parse_args()
    print(
        f"# {platform.processor() or platform.machine()}, {os.cpu_count()} cores, python "
        f"{platform.python_version()}, mujoco {mujoco.__version__}; load average at start {os.getloadavg()[0]:.2f}"
    )
    scenario = load_scenario("paper-b-mc-eight")
    s = scenario.settings
    scene = load_model(model_path("cybership/scene.xml"), plugin=False)  # the bare scene: no hydrodynamics
    scene.opt.timestep = s["timestep"]
    bare = bare_mj_step(scene, 20000)
    hulls = fleet.fleet_model(500, timestep=s["timestep"])
    bare_fleet = bare_mj_step(hulls, 400) / 500
    print(f"bare mj_step, CyberShip scene (no hydrodynamics): {bare * 1e6:.2f} us")
    print(f"bare mj_step, 500-hull fleet model, per hull: {bare_fleet * 1e6:.3f} us")

    samples = 100 if args.quick else 1000
    experiment = Experiment.from_scenario(scenario, samples=samples)
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "mc"
        cpu, t = cpu_times(), time.perf_counter()
        run_experiment(experiment, out, progress=False)
        wall, cpu = time.perf_counter() - t, cpu_times() - cpu
        steps = vessel_steps(out / "samples.csv", s["timestep"], s["duration"])
        chunk_files = sorted((out / "chunks").glob("*.npz"))
        per_sample = sum(p.stat().st_size for p in chunk_files) / (samples * len(experiment.variants))
        t = time.perf_counter()
        run_experiment(experiment, out, resume=True, progress=False)  # every chunk done: the output stage only
        outputs = time.perf_counter() - t
    cores = os.cpu_count() or 1
    print(
        f"experiment {len(experiment.variants)} x {samples} samples x {s['duration']:g} s, "
        f"{len(chunk_files)} chunks, default executor: {wall:.1f} s wall, {cpu:.1f} CPU-s (all processes); "
        f"{steps / 1e6:.1f} M vessel-steps: {wall * cores / steps * 1e6:.3f} core-us a vessel-step wall "
        f"= {wall * cores / steps / bare:.2f}x a bare single-scene mj_step, {cpu / steps / bare:.2f}x in CPU time"
    )
    print(f"output stage alone (samples.csv, summary.json, table1.md, fig3.png from the chunk files): {outputs:.2f} s")
    print(f"chunk files: {per_sample:.0f} bytes a sample")
    parts = chunk_breakdown(experiment)
    total = parts["total"]
    print(f"one C2 chunk of {parts['samples']} samples ({parts['diverged']} diverged), {total:.2f} s in this process:")
    for name in ("mj_step", "hydrodynamics", "controller", "rest"):
        print(f"  {name:14s} {parts[name]:6.2f} s  {100 * parts[name] / total:5.1f} %")
    if not args.quick:
        verdict = "met" if wall <= 15.0 else "missed"
        print(f"target <= 15 s wall: {verdict} ({wall:.1f} s)")
    print(f"load average at the end {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
