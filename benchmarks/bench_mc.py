"""Paper B's Monte Carlo experiment end to end on the engine, against a lean bare ``mj_step`` in the same run.

    python benchmarks/bench_mc.py              # the full 3 x 1000 x 400 s experiment, and again at half the step
    python benchmarks/bench_mc.py --quick      # 3 x 100 samples
    python benchmarks/bench_mc.py --no-half    # skip the half-step run
    python benchmarks/bench_mc.py --samples 200   # 3 x 200 samples
    python benchmarks/bench_mc.py --engine mjx --samples 100   # the mjx engine against the MuJoCo engine
    python benchmarks/bench_mc.py --engine mjx --samples 100000 --no-cpu   # issue 25's 1e5-sample run (a GPU)

With ``--engine mjx`` (``mjship[mjx]``) it runs the experiment on the mjx engine (the samples' physics on the
default JAX device, named) and, unless ``--no-cpu``, on the MuJoCo engine in the same run: wall time, vessel-steps
and vessel-steps/s of each, their ratio, and how far the costs are apart (median and worst relative); nothing else.

Prints (issue 19's targets: ``mjship mc paper-b-mc-eight``, 3 x 1000 samples x 400 s at RK4 with a step
whose error is below 1e-6 m, <= 15 s wall on this 2-core machine; against the same experiment at half
the step the median sample's cost within 1e-6 relative and every sample's within 1e-4):

* the baseline: a lean bare ``mj_step`` of the CyberShip's single-hull model without the hull plugin
  (contacts off, the experiment's integrator and step, the bindings' timer callback off as in the
  experiment's workers), microseconds;
* the experiment through :func:`~mjship.experiments.paper_b.mc_run.run_experiment` with its default
  executor (one process per CPU) and default chunks: wall time, CPU time of all processes, the
  vessel-steps simulated, and the cost of one vessel-step as a multiple of the lean bare step;
* where a chunk's time goes (one C2 chunk, in this process): the fleet's rollouts (MuJoCo with the
  plugin), the batched controller, the rest of the loop;
* the same experiment at half the step: the relative change of the median cost and of every sample's
  cost per controller, and the worst sample;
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
from mjship.core.engine_fleet import EngineFleet, lean_timer  # noqa: E402
from mjship.core.simulate import load_model  # noqa: E402
from mjship.experiments.paper_b.mc_run import run_experiment  # noqa: E402
from mjship.experiments.paper_b.montecarlo import Experiment, run_chunk  # noqa: E402
from mjship.scenario.scenario import load_scenario  # noqa: E402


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
    """Seconds of one C2 chunk by part, in this process."""
    chunk = next(c for c in experiment.chunks() if c.variant.label == "C2")
    parts = {name: Timer() for name in ("rollout", "controller")}
    saved = EngineFleet._run, LinearAlgebraController.__call__
    EngineFleet._run = parts["rollout"].wrap(saved[0])
    LinearAlgebraController.__call__ = parts["controller"].wrap(saved[1])
    try:
        t = time.perf_counter()
        result = run_chunk(chunk)
        total = time.perf_counter() - t
    finally:
        EngineFleet._run, LinearAlgebraController.__call__ = saved
    out = {name: timer.seconds for name, timer in parts.items()}
    out["rest"] = total - sum(out.values())
    out["total"] = total
    out["samples"] = chunk.stop - chunk.start
    out["diverged"] = int(result["diverged"].sum())
    return out


def costs(samples_csv: Path) -> dict:
    """``{(controller, sample): cost}`` (NaN where diverged)."""
    with open(samples_csv) as fh:
        return {
            (row["controller"], int(row["sample"])): float(row["cost"]) if row["diverged"] == "0" else np.nan
            for row in csv.DictReader(fh)
        }


def lean_bare_step(scenario) -> float:
    """Seconds per ``mj_step`` of the single-hull model without the plugin (contacts off, same integrator and step)."""
    setup = scenario.with_changes("scenario", integrator="euler").build()
    model = load_model(setup.plant.scene, plugin=False)  # the scene without its hull plugin
    model.opt.timestep = scenario.settings["timestep"]
    model.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONTACT)
    data = mujoco.MjData(model)
    best = np.inf
    for _ in range(5):
        t = time.perf_counter()
        mujoco.mj_step(model, data, 20000)
        best = min(best, (time.perf_counter() - t) / 20000)
    return best


def run(scenario, samples: int, folder: Path):
    experiment = Experiment.from_scenario(scenario, samples=samples)
    s = scenario.settings
    cpu, t = cpu_times(), time.perf_counter()
    run_experiment(experiment, folder, progress=False)
    wall, cpu = time.perf_counter() - t, cpu_times() - cpu
    steps = vessel_steps(folder / "samples.csv", s["timestep"], s["duration"])
    return experiment, wall, cpu, steps


def compare_engines(scenario, samples: int, *, cpu_run: bool) -> None:
    """The experiment on the mjx engine and (``cpu_run``) on the MuJoCo engine, in this run (``--engine mjx``)."""
    import jax

    device = jax.devices()[0]
    s = scenario.settings
    runs = {}
    with tempfile.TemporaryDirectory() as tmp:
        for engine in ("mjx", "mujoco") if cpu_run else ("mjx",):
            folder = Path(tmp) / engine
            _, wall, cpu, steps = run(scenario.with_changes("montecarlo", engine=engine), samples, folder)
            runs[engine] = wall, steps, costs(folder / "samples.csv")
            where = f"JAX {jax.__version__} on {device.platform} ({device.device_kind})" if engine == "mjx" else "CPU"
            print(
                f"{engine} engine ({where}), 3 x {samples} samples x {s['duration']:g} s at RK4 {s['timestep']:g} s: "
                f"{wall:.1f} s wall, {cpu:.1f} CPU-s, {steps / 1e6:.2f} M vessel-steps, {steps / wall:,.0f} vessel-steps/s"
            )
    if cpu_run:
        (wall_x, steps_x, a), (wall_c, steps_c, b) = runs["mjx"], runs["mujoco"]
        keys = sorted(k for k in a if np.isfinite(a[k]) and np.isfinite(b[k]))
        rel = np.array([abs(a[k] - b[k]) / abs(b[k]) for k in keys])
        same = sum(np.isfinite(a[k]) == np.isfinite(b[k]) for k in a)
        print(
            f"mjx / mujoco: {wall_c / wall_x:.3g}x the speed (wall), {(steps_x / wall_x) / (steps_c / wall_c):.3g}x the "
            f"vessel-steps/s; {same} of {len(a)} samples flagged alike; costs relative: median {np.median(rel):.1e}, "
            f"worst {rel.max():.1e}"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="3 x 100 samples instead of 3 x 1000")
    parser.add_argument("--no-half", action="store_true", help="skip the experiment at half the step")
    parser.add_argument("--samples", type=int, default=1000, help="samples per controller (default 1000)")
    parser.add_argument("--engine", choices=("mujoco", "mjx"), default="mujoco", help="mjx: compare the engines")
    parser.add_argument("--no-cpu", action="store_true", help="with --engine mjx: skip the MuJoCo engine's run")
    args = parser.parse_args()
    lean_timer()  # the baseline's timer setting is the workers'
    print(
        f"# {platform.processor() or platform.machine()}, {os.cpu_count()} cores, python "
        f"{platform.python_version()}, mujoco {mujoco.__version__}; load average at start {os.getloadavg()[0]:.2f}"
    )
    scenario = load_scenario("paper-b-mc-eight")
    s = scenario.settings
    bare = lean_bare_step(scenario)
    print(
        f"lean bare mj_step, CyberShip single hull, no plugin, RK4 at {s['timestep']:g} s, no timer: {bare * 1e6:.2f} us"
    )
    samples = 100 if args.quick else args.samples
    cores = os.cpu_count() or 1
    if args.engine == "mjx":
        compare_engines(scenario, samples, cpu_run=not args.no_cpu)
        print(f"load average at end {os.getloadavg()[0]:.2f}")
        return
    with tempfile.TemporaryDirectory() as tmp:
        experiment, wall, cpu, steps = run(scenario, samples, Path(tmp) / "mc")
        chunk_files = sorted((Path(tmp) / "mc" / "chunks").glob("*.npz"))
        per_sample = sum(p.stat().st_size for p in chunk_files) / (samples * len(experiment.variants))
        print(
            f"experiment {len(experiment.variants)} x {samples} samples x {s['duration']:g} s at RK4 "
            f"{s['timestep']:g} s, {len(chunk_files)} chunks, default executor: {wall:.1f} s wall, {cpu:.1f} CPU-s "
            f"(all processes); {steps / 1e6:.2f} M vessel-steps: {wall * cores / steps * 1e6:.2f} core-us a "
            f"vessel-step wall = {wall * cores / steps / bare:.2f}x the lean bare step, {cpu / steps / bare:.2f}x in CPU time"
        )
        print(f"chunk files: {per_sample:.0f} bytes a sample")
        if samples == 1000:
            print(f"target <= 15 s wall: {'met' if wall <= 15.0 else 'missed'} ({wall:.1f} s)")
        if not args.no_half:
            half = scenario.with_changes("scenario", timestep=s["timestep"] / 2)
            _, wall2, _, _ = run(half, samples, Path(tmp) / "half")
            a, b = costs(Path(tmp) / "mc" / "samples.csv"), costs(Path(tmp) / "half" / "samples.csv")
            print(
                f"the same at {s['timestep'] / 2:g} s: {wall2:.1f} s wall; cost at {s['timestep']:g} s vs {s['timestep'] / 2:g} s:"
            )
            for label in [v.label for v in experiment.variants]:
                keys = sorted(k for k in a if k[0] == label)
                x, y = np.array([a[k] for k in keys]), np.array([b[k] for k in keys])
                both = np.isfinite(x) & np.isfinite(y)
                rel = np.abs(x[both] - y[both]) / np.abs(y[both])
                med = abs(np.median(x[both]) - np.median(y[both])) / np.median(y[both])
                worst = int(np.argmax(rel))
                print(
                    f"  {label}: {both.sum()} converged at both, diverged {np.sum(~np.isfinite(x))} / {np.sum(~np.isfinite(y))}; "
                    f"median cost rel {med:.1e}; samples: median rel {np.median(rel):.1e}, "
                    f"{np.mean(rel > 1e-4) * 100:.1f} % above 1e-4, worst {rel[worst]:.1e} "
                    f"(sample {[k for k, ok in zip(keys, both) if ok][worst][1]}, cost {y[both][worst]:.3e} m^2)"
                )
    parts = chunk_breakdown(experiment)
    total = parts["total"]
    print(f"one C2 chunk of {parts['samples']} samples ({parts['diverged']} diverged), {total:.2f} s in this process:")
    for name in ("rollout", "controller", "rest"):
        print(f"  {name:14s} {parts[name]:6.2f} s  {100 * parts[name] / total:5.1f} %")
    print(f"load average at the end {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
