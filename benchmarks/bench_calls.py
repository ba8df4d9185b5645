"""Controller calls on the float path, one chain at a time, and optionally against another tree.

    python benchmarks/bench_calls.py [--rounds 300] [--calls 200] [--against PATH]

Each chain is timed alone (thread CPU time, ``time.thread_time``: on a loaded machine it leaves
out the time spent waiting for a core), best of ``--rounds`` rounds of ``--calls`` calls, over a
sweep of control instants ``t = 0, 0.1, ...`` on the tabulated reference ``simulate`` hands a
controller (``SampledReference``) and the measured state as a list of floats (the single-vessel
loop's hot path), calling what ``simulate`` calls: the controller's ``float_call`` where it has
one (``controllers.base``), else the controller.  ``--against PATH`` times the same chains from the tree at ``PATH`` (another
checkout of mjship, e.g. the commit before a change) in a child process, the two trees
alternating chain by chain in the same minute: a before/after ratio in one run.

Chains: paper B's C1, C2, C3 (``eight`` with 0, 1, 2 integrators), the Tytus chain (``paper-a-fig7``),
behind the enclosure LOS (``paper-a-los-route``) and the ILOS guidance (``container-ilos-route``), and
the Otter's chain (``otter-eight``: C2 on the control point, then the allocation) with C2 alone there.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def chains(n: int):
    """``{label: fn}`` with ``fn()`` making ``n`` calls of one chain on the float path."""
    import numpy as np

    from mjship.core.hotpath import SampledReference, planar_state
    from mjship.scenario.scenario import load_scenario

    times = (np.arange(n) * 0.1).tolist()
    out = {}

    def calls(c, state, ref):  # what simulate calls: the controller's own float path where it has one
        c = getattr(c, "float_call", None) or c
        return lambda: [c(t, state, ref) for t in times]

    for p in (0, 1, 2):
        setup = load_scenario("eight").with_changes("controller", integrators=p, roots=[0.9] * (p + 1)).build()
        state = setup.plant.measured_state()
        sampled = SampledReference(setup.reference, np.asarray(times), 0.1)
        floats = planar_state(state[:3].tolist(), setup.plant.data.qvel[:3].tolist())
        out[f"C{p + 1} (eight)"] = calls(setup.controller, floats, sampled)
        if p == 1:
            c = setup.controller
            out["  C2 called as c(t, state, reference)"] = lambda c=c, s=floats, r=sampled: [c(t, s, r) for t in times]
    for scenario, label in (
        ("paper-a-fig7", "Tytus chain (paper-a-fig7)"),
        ("paper-a-los-route", "enclosure LOS + Tytus (paper-a-los-route)"),
        ("container-ilos-route", "ILOS + Tytus (container-ilos-route)"),
    ):
        setup = load_scenario(scenario).build()
        out[label] = calls(setup.controller, setup.plant.measured_state().tolist(), setup.reference)
    setup = load_scenario("otter-eight").build()
    chain = setup.controller
    sampled = SampledReference(setup.reference, np.asarray(times), chain.period)
    state = [0.3, -1.8, 0.7, 0.9, 0.02, 0.05]
    out["Otter chain (otter-eight: control point + C2 + allocation)"] = calls(chain, state, sampled)
    out["  C2 alone there"] = calls(chain.inner.inner, state, sampled)
    return out


def child(rounds: int, n: int) -> None:
    """Serve timing requests on stdin (a label a line), answer the best us a call on stdout."""
    fns = chains(n)
    print(json.dumps(list(fns)), flush=True)
    for line in sys.stdin:
        fn = fns[json.loads(line)]
        print(json.dumps(best(fn, rounds, n)), flush=True)


def best(fn, rounds: int, n: int) -> float:
    clock, out = time.thread_time, float("inf")
    for _ in range(rounds):
        start = clock()
        fn()
        out = min(out, clock() - start)
    return out / n * 1e6


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=300)
    parser.add_argument("--calls", type=int, default=200)
    parser.add_argument("--against", help="another mjship tree, timed in a child process alternately")
    parser.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.child:
        child(args.rounds, args.calls)
        return 0
    import mujoco
    import numpy as np

    print(
        f"# {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, {platform.machine()} {os.cpu_count()} cores, "
        f"Python {platform.python_version()}, MuJoCo {mujoco.__version__}, numpy {np.__version__}; "
        f"load average at start {os.getloadavg()[0]:.2f}; best of {args.rounds} rounds of {args.calls} calls, "
        "thread CPU time"
    )
    procs = {}
    for name, tree in (("this tree", ROOT), ("against", args.against)):
        if tree is None:
            continue
        env = dict(os.environ, PYTHONPATH=str(Path(tree).resolve()))
        procs[name] = subprocess.Popen(
            [
                sys.executable,
                str(Path(__file__).resolve()),
                "--child",
                "--rounds",
                str(args.rounds),
                "--calls",
                str(args.calls),
            ],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
            env=env,
            cwd=str(Path(tree).resolve()),
        )
    labels = {name: json.loads(p.stdout.readline()) for name, p in procs.items()}
    rows = []
    for label in labels["this tree"]:
        row = [label]
        for name, p in procs.items():
            if label in labels[name]:
                p.stdin.write(json.dumps(label) + "\n")
                p.stdin.flush()
                row.append(json.loads(p.stdout.readline()))
            else:
                row.append(float("nan"))
        rows.append(row)
    for p in procs.values():
        p.stdin.close()
        p.wait()
    head = "| chain | this tree [us] |" + (" against [us] | ratio |" if args.against else "")
    print(head + "\n|---|---|" + ("---|---|" if args.against else ""))
    for row in rows:
        cells = f"| {row[0]} | {row[1]:.2f} |"
        if args.against:
            cells += f" {row[2]:.2f} | {row[1] / row[2]:.2f} |"
        print(cells)
    print(f"# load average at end {os.getloadavg()[0]:.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
