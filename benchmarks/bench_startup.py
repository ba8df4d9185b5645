"""Start-up: ``import mjship; mjship.load_scenario('eight').run()`` for 10 s of simulated time, in a fresh
process each time (issue 20's target: <= 0.5 s wall on a warm cache).

    python benchmarks/bench_startup.py [--repeats 7] [--compare OTHER_SOURCE_TREE]

Each round runs, in fresh interpreters and in turn (so the machine's load falls on all alike):

* ``mjship``: the command above (``with_changes("scenario", duration=10.0)``), its wall time from this
  process (interpreter start and exit included) and its CPU time (user + system, ``RUSAGE_CHILDREN``);
  the same process reports its own phases: import (``import mjship`` and the modules that
  ``mjship.load_scenario`` needs), build (read the file, one compile, controller) and run;
* ``lean``: plain MuJoCo doing the same physics, the baseline: ``import mujoco``, load mjship's plugin
  library, compile the shipped CyberShip scene (its declared ``mjship.hull``: the default parameters
  that ``eight`` runs), RK4, contacts off, the bindings' timer as MuJoCo sets it, and
  ``mj_step`` for the same 10 s at the step ``eight`` resolves (its vessel's default RK4 step, 0.1 s
  since 22 Dec 2026; 5 ms before), no controller;
* ``python``: ``python -c pass``, the interpreter's own start;
* with ``--compare TREE``: the ``mjship`` command again on another source tree of mjship (say, a
  checkout of the commit before a change), in the same rounds: a before/after under the same load.

The warm cache: one run first (it builds the plugin library if needed, and writes Python's bytecode:
``PYTHONDONTWRITEBYTECODE`` is dropped and ``PYTHONPYCACHEPREFIX`` is a temporary folder, so nothing is
written into the trees, as for an installed package, whose ``.pyc`` pip writes; ``--as-is`` keeps
the environment's setting: without bytecode every mjship module is compiled from source in every
process).  Best of ``--repeats`` per figure.  ``MUJOCO_GL`` is passed through as it is (a user's run
has it unset).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TARGET_S = 0.5
SECONDS = 10.0

MJSHIP = f"""
import time
t0 = time.perf_counter()
import mjship
load = mjship.load_scenario
t1 = time.perf_counter()
scenario = load("eight").with_changes("scenario", duration={SECONDS!r})
setup = scenario.build()
t2 = time.perf_counter()
log = scenario.simulate(setup)
t3 = time.perf_counter()
import json, sys
print(json.dumps({{"import": t1 - t0, "build": t2 - t1, "run": t3 - t2, "rows": len(log.t),
                  "integrator": setup.plant.integrator, "timestep": setup.plant.model.opt.timestep}}))
"""

LEAN = """
import sys, time
t0 = time.perf_counter()
import mujoco
t1 = time.perf_counter()
mujoco.mj_loadPluginLibrary(sys.argv[1])
m = mujoco.MjModel.from_xml_path(sys.argv[2])
m.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
m.opt.timestep = float(sys.argv[4])
m.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONTACT)
d = mujoco.MjData(m)
d.ctrl[:] = [0.5, 0.1]
t2 = time.perf_counter()
mujoco.mj_step(m, d, int(round(float(sys.argv[3]) / m.opt.timestep)))
t3 = time.perf_counter()
import json
print(json.dumps({"import": t1 - t0, "build": t2 - t1, "run": t3 - t2}))
"""


def timed(argv: list[str], env: dict) -> tuple[float, float, dict | None]:
    """Wall seconds, CPU seconds (user + system) and the JSON the process printed (or None).  The
    process runs in the tree its ``PYTHONPATH`` names first (``python -c`` puts its working
    folder first on ``sys.path``: another tree's mjship must not be found there)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    cwd = env["PYTHONPATH"].split(os.pathsep)[0]
    done = subprocess.run(argv, env=env, cwd=cwd, capture_output=True, text=True, check=False)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode != 0:
        sys.exit(f"{argv[:2]} failed:\n{done.stderr}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    out = done.stdout.strip().splitlines()
    return wall, cpu, json.loads(out[-1]) if out else None


def load_average() -> str:
    return " ".join(f"{v:.2f}" for v in os.getloadavg())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--compare", type=Path, default=None, help="another mjship source tree, measured alike")
    parser.add_argument("--as-is", action="store_true", help="keep the environment's bytecode settings")
    args = parser.parse_args()
    pycache = tempfile.TemporaryDirectory(prefix="bench-startup-pycache-")

    def env_for(tree: Path) -> dict:
        env = dict(os.environ)
        if not args.as_is:
            env.pop("PYTHONDONTWRITEBYTECODE", None)
            env["PYTHONPYCACHEPREFIX"] = pycache.name
        env["PYTHONPATH"] = os.pathsep.join([str(tree), *filter(None, [env.get("PYTHONPATH")])])
        return env

    env = env_for(ROOT)
    sys.path.insert(0, str(ROOT))
    import mujoco
    import numpy

    from mjship.core.simulate import model_path
    from mjship.native import plugin_library

    library, scene = str(plugin_library()), str(model_path("cybership/scene.xml"))
    _, _, resolved = timed([sys.executable, "-c", MJSHIP], env)  # the step and integrator eight runs
    assert resolved is not None and resolved["integrator"] == "rk4", resolved
    step = float(resolved["timestep"])
    runs = {
        "mjship": [sys.executable, "-c", MJSHIP],
        "lean": [sys.executable, "-c", LEAN, library, scene, str(SECONDS), repr(step)],
        "python": [sys.executable, "-c", "pass"],
    }
    envs = {name: env for name in runs}
    if args.compare is not None:
        runs["compare"], envs["compare"] = runs["mjship"], env_for(args.compare.resolve())
    print(
        f"machine: {platform.machine()}, {os.cpu_count()} cores, {platform.system()}; python "
        f"{platform.python_version()}, mujoco {mujoco.__version__}, numpy {numpy.__version__}; "
        f"MUJOCO_GL={os.environ.get('MUJOCO_GL', '<unset>')}; bytecode cache "
        f"{'as the environment sets it' if args.as_is else 'on (a temporary PYTHONPYCACHEPREFIX)'}"
    )
    print(f"load average at start (1, 5, 15 min): {load_average()}")
    for name, argv in runs.items():  # the warm cache: the library and Python's bytecode
        timed(argv, envs[name])
    best: dict[str, dict[str, float]] = {name: {} for name in runs}
    for _ in range(args.repeats):
        for name, argv in runs.items():
            wall, cpu, phases = timed(argv, envs[name])
            figures = {"wall": wall, "cpu": cpu, **{k: v for k, v in (phases or {}).items() if isinstance(v, float)}}
            for key, value in figures.items():
                best[name][key] = min(best[name].get(key, float("inf")), value)
    print(f"load average at end: {load_average()}")
    m, lean, bare = best["mjship"], best["lean"], best["python"]
    steps = round(SECONDS / step)
    print(
        f"best of {args.repeats}, fresh processes, {SECONDS:g} s simulated ({steps} RK4 steps of {step:g} s, 100 control periods):"
    )
    print(f"  {'':<34}{'wall s':>9}{'cpu s':>9}{'import':>9}{'build':>9}{'run':>9}")
    rows = [("mjship: load_scenario('eight').run()", m), ("lean: plain MuJoCo, same physics", lean)]
    if args.compare is not None:
        rows.insert(1, (f"the same on {args.compare}", best["compare"]))
    for label, f in rows:
        print(f"  {label:<34}{f['wall']:9.3f}{f['cpu']:9.3f}{f['import']:9.3f}{f['build']:9.3f}{f['run']:9.3f}")
    print(f"  {'python -c pass':<34}{bare['wall']:9.3f}{bare['cpu']:9.3f}")
    print(f"  mjship / lean: wall {m['wall'] / lean['wall']:.2f}x, cpu {m['cpu'] / lean['cpu']:.2f}x")
    if args.compare is not None:
        c = best["compare"]
        print(f"  {args.compare} / lean: wall {c['wall'] / lean['wall']:.2f}x, cpu {c['cpu'] / lean['cpu']:.2f}x")
    verdict = "met" if m["wall"] <= TARGET_S else "not met"
    print(f"target: <= {TARGET_S} s wall (best of {args.repeats}): {m['wall']:.3f} s, {verdict}")


if __name__ == "__main__":
    main()
