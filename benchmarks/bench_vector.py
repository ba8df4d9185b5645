"""Env-steps per second of the fleet vector environment against N single environments.

    python benchmarks/bench_vector.py                 # N = 1024, both engines, 64 single envs
    python benchmarks/bench_vector.py --n 256 --steps 100 --threads 1 2 4

Work: ``mjship/CyberShip-TrackCircle-v0``, control steps of 0.1 s with 20 physics sub-steps
of 0.005 s, random actions in [-1, 1].  An env-step is one environment advanced one control
step (20 physics steps, observation and reward).  Baseline: :class:`mjship.gym.SuiteEnv`
instances stepped one after another in a Python loop (what ``gymnasium.vector.SyncVectorEnv``
does); each is its own MjModel, so its cost per env-step does not depend on how many there
are, and ``--single`` of them (default 64; building one takes ~0.2 s) give the rate of N.
The figures are best-of-``--repeats`` rates per wall-clock second and per CPU second of this
process (on a shared machine the CPU-time rate is the steadier one), all measured in this one
run; the ratio is the figure to compare between machines.  The MuJoCo engine runs with each of
``--threads`` (default 1 and 2; as many shards as threads, :class:`mjship.gym.fleet.TrackFleet`);
on a shared machine the wall-clock rate with several threads depends on the other processes, so
the load average (``os.getloadavg``) is printed before and after.  Also printed: ``mj_step`` of
the fleet model with the full pipeline against the lean one the fleet uses, and where a fleet
step's time goes.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from mjship.gym import SuiteEnv, TrackVectorEnv  # noqa: E402
from mjship.vessels.cybership.fleet import HULL_FILE  # noqa: E402


def _best(fn, repeats: int) -> tuple[float, float]:
    """Best ``(wall, cpu)`` seconds of ``fn()`` over ``repeats`` runs."""
    wall = cpu = np.inf
    for _ in range(repeats):
        w, c = time.perf_counter(), time.process_time()
        fn()
        wall, cpu = min(wall, time.perf_counter() - w), min(cpu, time.process_time() - c)
    return wall, cpu


def fleet_rate(n: int, steps: int, engine: str, repeats: int, threads: int = 1) -> tuple[float, float]:
    env = TrackVectorEnv(n, reference="circle", engine=engine, threads=threads)
    env.reset(seed=0)
    actions = np.random.default_rng(0).uniform(-1.0, 1.0, (steps, n, 2))

    def run():
        for a in actions:
            env.step(a)

    wall, cpu = _best(run, repeats)
    env.close()
    return n * steps / wall, n * steps / cpu


def mj_step_us(n: int, steps: int, repeats: int) -> tuple[float, float]:
    """Best CPU microseconds of one ``mj_step`` of the ``n``-hull fleet model: full pipeline, lean."""
    import mujoco

    from mjship.core import fleet as core_fleet

    out = []
    for lean in (False, True):
        model = core_fleet.fleet_model(n, timestep=0.005, source=HULL_FILE, lean=lean)
        data = mujoco.MjData(model)

        def run(model=model, data=data):
            for _ in range(steps):
                mujoco.mj_step(model, data)

        out.append(_best(run, repeats)[1] / steps * 1e6)
    return out[0], out[1]


def single_rate(count: int, steps: int, repeats: int) -> tuple[float, float]:
    envs = [SuiteEnv("cybership", "track_circle") for _ in range(count)]
    for i, env in enumerate(envs):
        env.reset(seed=i)
    actions = np.random.default_rng(0).uniform(-1.0, 1.0, (steps, count, 2))

    def run():
        for a in actions:
            for env, action in zip(envs, a):
                env.step(action)

    wall, cpu = _best(run, repeats)
    return count * steps / wall, count * steps / cpu


def breakdown(n: int, steps: int, engine: str) -> dict[str, float]:
    """Milliseconds per fleet step in each part (physics, reference, observation, reward), one thread."""
    env = TrackVectorEnv(n, reference="circle", engine=engine, threads=1)
    env.reset(seed=0)
    fleet = env.fleet
    force = fleet.plant.actuator_force(fleet.ctrl)
    parts = {
        "physics (20 sub-steps)": (lambda: fleet._advance_numpy(force))
        if engine == "numpy"
        else (lambda: fleet._advance_mujoco(force, np.zeros(n, bool))),
        "reference/target": lambda: fleet._update_target(slice(None)),
        "observation": lambda: fleet._observe(slice(None)),
        "reward": fleet.reward,
    }
    out = {}
    for name, fn in parts.items():
        start = time.perf_counter()
        for _ in range(steps):
            fn()
        out[name] = (time.perf_counter() - start) / steps * 1e3
    a = np.zeros((n, 2))
    start = time.perf_counter()
    for _ in range(steps):
        env.step(a)
    out["whole step"] = (time.perf_counter() - start) / steps * 1e3
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=1024, help="fleet size")
    parser.add_argument("--steps", type=int, default=200, help="control steps per timed fleet run")
    parser.add_argument("--single", type=int, default=64, help="single environments in the baseline")
    parser.add_argument("--single-steps", type=int, default=10)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--threads", type=int, nargs="+", default=[1, 2], help="MuJoCo-engine thread counts")
    args = parser.parse_args()

    print("load average (1, 5, 15 min) before: {:.2f} {:.2f} {:.2f}".format(*os.getloadavg()))
    base, base_cpu = single_rate(args.single, args.single_steps, args.repeats)
    print(f"{args.single} single SuiteEnvs in a loop: {base:10,.0f} env-steps/s wall, {base_cpu:10,.0f} per CPU s")
    runs = [("mujoco", t) for t in args.threads] + [("numpy", 1)]
    for engine, threads in runs:
        rate, cpu = fleet_rate(args.n, args.steps, engine, args.repeats, threads)
        print(
            f"fleet N={args.n}, engine={engine:6s}, threads={threads}: {rate:10,.0f} env-steps/s wall "
            f"({rate / base:5.1f}x the single envs), {cpu:10,.0f} per CPU s; target 200,000 wall: "
            f"{'met' if rate >= 2e5 else 'NOT met'}"
        )
    full, lean = mj_step_us(args.n, 100, args.repeats)
    print(f"mj_step of the {args.n}-hull fleet model: full pipeline {full:.0f} us, lean {lean:.0f} us (CPU time)")
    for engine in ("mujoco", "numpy"):
        parts = breakdown(args.n, max(20, args.steps // 4), engine)
        print(f"where a fleet step goes (engine={engine}, ms): " + ", ".join(f"{k} {v:.2f}" for k, v in parts.items()))
    print("load average (1, 5, 15 min) after: {:.2f} {:.2f} {:.2f}".format(*os.getloadavg()))


if __name__ == "__main__":
    main()
