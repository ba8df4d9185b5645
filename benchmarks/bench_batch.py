"""Batched fleet vs a per-vessel Python loop, and the paper B Monte Carlo experiment's wall time.

    python benchmarks/bench_batch.py            # throughput + the 3 x 1000 experiment
    python benchmarks/bench_batch.py --quick    # throughput only

Work measured: the figure-eight closed loop (C2, paper B parameters, +15 % plant
mismatch, Ts = 0.1 s) at a physics timestep of 0.02 s, i.e. the shipped
``paper-b-mc-eight`` scenario.  A vessel-step is one hull advanced by one
physics step, with its hydrodynamic loads recomputed and its controller called
every Ts.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from mjship.core.batch_sim import simulate_batch  # noqa: E402
from mjship.core.simulate import simulate  # noqa: E402
from mjship.experiments.paper_b.mc_run import run_experiment  # noqa: E402
from mjship.experiments.paper_b.montecarlo import Chunk, Experiment  # noqa: E402
from mjship.scenario.scenario import load_scenario  # noqa: E402


def _timed(fn):
    """``(wall, cpu)`` seconds of ``fn()``: on a shared machine the CPU time is the steadier figure."""
    wall, cpu = time.perf_counter(), time.process_time()
    fn()
    return time.perf_counter() - wall, time.process_time() - cpu


def batch_throughput(n: int, duration: float) -> tuple[float, float]:
    """Vessel-steps per wall second and per CPU second of :func:`simulate_batch` on ``n`` samples.

    The batch (fleet model, gains, loads) is built beforehand, as the loop's plants are.
    """
    scenario = load_scenario("paper-b-mc-eight").with_changes("scenario", duration=duration)
    experiment = Experiment.from_scenario(scenario, samples=n)
    setup = experiment.chunk_setup(Chunk(scenario.data, experiment.variants[1], 0, n, experiment.seed))
    s = scenario.settings

    def run():
        simulate_batch(
            setup["plant"],
            setup["controller"],
            setup["reference"],
            duration=duration,
            control_period=s["control_period"],
            q0=setup["q0"],
            nu0=setup["nu0"],
            load=setup["load"],
            divergence_error=experiment.options["divergence_error"],
        )

    wall, cpu = _timed(run)
    steps = n * round(duration / s["timestep"])
    return steps / wall, steps / cpu


def loop_throughput(n: int, duration: float) -> tuple[float, float]:
    """The same samples run one after another with :func:`mjship.core.simulate.simulate` (built beforehand)."""
    scenario = load_scenario("paper-b-mc-eight").with_changes("scenario", duration=duration)
    experiment = Experiment.from_scenario(scenario, samples=n)
    setups = [experiment.single_scenario(experiment.variants[1], i).build() for i in range(n)]
    s = scenario.settings

    def run():
        for setup in setups:
            simulate(
                setup.plant,
                setup.controller,
                setup.reference,
                duration=duration,
                control_period=s["control_period"],
                q0=setup.q0,
                nu0=setup.nu0,
                load=setup.load,
                seed=s["seed"],
            )

    wall, cpu = _timed(run)
    steps = n * round(duration / s["timestep"])
    return steps / wall, steps / cpu


def full_experiment() -> tuple[float, float, dict]:
    """Wall time and CPU time (all processes) of ``mjship mc paper-b-mc-eight`` (3 x 1000 samples)."""
    experiment = Experiment.from_scenario(load_scenario("paper-b-mc-eight"))
    with tempfile.TemporaryDirectory() as tmp:
        before, started = os.times(), time.perf_counter()
        summary = run_experiment(experiment, Path(tmp) / "mc", progress=False)
        wall, after = time.perf_counter() - started, os.times()
    cpu = (
        after.user
        + after.system
        + after.children_user
        + after.children_system
        - before.user
        - before.system
        - before.children_user
        - before.children_system
    )
    return wall, cpu, summary


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="skip the full experiment")
    args = parser.parse_args()
    print(f"machine: {os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.1f} at start")
    loop_wall, loop_cpu = loop_throughput(4, 40.0)
    print(
        f"per-vessel Python loop (mjship.core.simulate, 4 vessels x 40 s): {loop_wall / 1e3:.1f} k vessel-steps/s "
        f"wall, {loop_cpu / 1e3:.1f} k per CPU-s"
    )
    for n in (100, 1000):
        wall, cpu = batch_throughput(n, 40.0)
        print(
            f"batch of {n:4d} (one process, 40 s): {wall / 1e6:.2f} M vessel-steps/s wall "
            f"({wall / loop_wall:.0f}x the loop), {cpu / 1e6:.2f} M per CPU-s ({cpu / loop_cpu:.0f}x)"
        )
    if not args.quick:
        wall, cpu, summary = full_experiment()
        costs = ", ".join(
            f"{label} {c['best']['cost']:.3g}" for label, c in summary["controllers"].items() if "best" in c
        )
        print(
            f"paper B experiment, 3 x 1000 samples, {os.cpu_count()} processes: {wall:.1f} s wall, "
            f"{cpu:.1f} CPU-s (min costs: {costs})"
        )
    print(f"load average {os.getloadavg()[0]:.1f} at the end")


if __name__ == "__main__":
    main()
