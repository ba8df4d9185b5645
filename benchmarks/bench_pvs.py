"""mjship's Otter against PythonVehicleSimulator's (PVS) on the same work, side by side in one process.

    python benchmarks/bench_pvs.py --pvs PATH_OR_ARCHIVE [--repeats 3] [--samples N]

``--pvs`` is PVS's source: a ``.tar.gz`` archive of the repository (extracted to a temporary
folder), or an extracted source tree (the folder holding ``src/python_vehicle_simulator``);
left out, an installed ``python_vehicle_simulator`` is imported.  PVS is not on PyPI and is not
vendored here; the figures in benchmarks/README.md are of commit c717e07 of
https://github.com/cybergalactic/PythonVehicleSimulator, obtained as

    git clone https://github.com/cybergalactic/PythonVehicleSimulator pvs
    git -C pvs archive --format=tar.gz -o pvs-c717e07.tar.gz c717e07
    python benchmarks/bench_pvs.py --pvs pvs-c717e07.tar.gz

(or ``pip install pvs-c717e07.tar.gz`` into the benchmark's venv and leave ``--pvs`` out).
It needs numpy and matplotlib (PVS's ``lib`` imports its plotting module).

The work: PVS's default Otter run (its ``main.py``, option 3: ``otter('headingAutopilot', 100.0,
0.3, -30.0, 200.0)``: a heading autopilot -- PID with a reference model, then the allocation to
the two propeller speeds -- at constant surge force 200 N in a 0.3 m/s current), ``N`` samples
of its ``sampleTime`` (both read from its ``main.py``), the controller called every step, timed

* through its own main loop (``lib.simulate``: it grows its log by ``np.vstack`` every step, so
  a sample costs more the longer the run), and
* as the same per-step work in a loop of ours that keeps the log in preallocated rows
  (``headingAutopilot``, ``dynamics``, ``attitudeEuler``: what a step of PVS computes).

mjship does the same amount of work on its Otter: the same duration and step, its controller
called every step (``control_period = timestep = sampleTime``), a 0.3 m/s current, the log at every
step: the shipped ``otter-eight`` scenario's chain (paper B's C2 on the control point, then the
differential-thrust allocation; a trajectory tracker, more work per call than PVS's heading PID)
under MuJoCo's Euler (PVS integrates with forward Euler) and under RK4 (four evaluations a step).
The models are the same kind, not the same: PVS's current ``otter.py`` is 6-DOF (heave, roll and
pitch restoring, the payload, propeller dynamics), mjship's Otter is 3-DOF and differs from it
in model details (issue 21).  Build and compile are outside the timing on both sides.

Each figure is the best of ``--repeats`` rounds run round-robin (the machine is shared: the best
round is the least disturbed, and every figure in a round sees the same load), in wall time and
in CPU time of the benchmark's thread (BLAS held to one thread on both sides; the CPU time leaves
out the time the machine gives other processes but not what they cost it in caches).  Printed: ms
per simulated second, the ratios PVS / mjship, the verdict against the >= 20x target,
and what bounds mjship's figure (a bare ``mj_step`` of the Otter scene with its plugin, and the
chain's call, numpy against plain floats).
"""

from __future__ import annotations

import argparse
import atexit
import importlib
import os
import platform
import shutil
import sys
import tarfile
import tempfile
import time
import timeit
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
for _threads in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_threads, "1")  # both sides single-threaded, so a thread's CPU time is all its work

import mujoco  # noqa: E402
import numpy as np  # noqa: E402

import mjship  # noqa: E402
from mjship.core.hotpath import SampledReference  # noqa: E402
from mjship.scenario.scenario import Scenario, load_scenario  # noqa: E402

#: PVS's main.py, option 3: otter('headingAutopilot', psi_d [deg], V_c [m/s], beta_c [deg], tau_X [N])
PVS_OTTER = ("headingAutopilot", 100.0, 0.3, -30.0, 200.0)
TARGET = 20.0


class BadInput(Exception):
    """A bad ``--pvs``: one line, exit status 2, before any timing."""


def load_pvs(source: str | None):
    """Import PVS from an archive, a source tree or the environment; returns its package and where it came from."""
    if source is not None:
        path = Path(source)
        if not path.exists():
            raise BadInput(f"--pvs: {source!r} does not exist")
        if path.is_file():
            if not tarfile.is_tarfile(path):
                raise BadInput(f"--pvs: {source!r} is neither a folder nor a tar archive")
            folder = Path(tempfile.mkdtemp(prefix="pvs-"))
            atexit.register(shutil.rmtree, folder, ignore_errors=True)
            with tarfile.open(path) as tar:
                tar.extractall(folder, filter="data")
            path = folder
        found = sorted(path.glob("**/python_vehicle_simulator/vehicles/otter.py"))
        if not found:
            raise BadInput(f"--pvs: no python_vehicle_simulator/vehicles/otter.py under {source!r}")
        sys.path.insert(0, str(found[0].parents[2]))
    try:
        pvs = importlib.import_module("python_vehicle_simulator")
    except ImportError as err:
        raise BadInput(f"--pvs: cannot import python_vehicle_simulator ({err}); give --pvs PATH_OR_ARCHIVE") from None
    return pvs, Path(list(pvs.__path__)[0])  # a namespace package: no __init__.py


def pvs_runs(pvs_main, otter, simulate, attitude_euler, n: int, h: float):
    """PVS's main loop, and its per-step work with a preallocated log."""

    def main_loop():
        simulate(n, h, otter(*PVS_OTTER))

    def lean():
        vehicle = otter(*PVS_OTTER)
        eta, nu, u_actual = np.zeros(6), vehicle.nu, vehicle.u_actual
        log = np.empty((n + 1, 12 + 2 * vehicle.dimU))
        for i in range(n + 1):
            u_control = vehicle.headingAutopilot(eta, nu, h)
            log[i, :6], log[i, 6:12], log[i, 12:14], log[i, 14:] = eta, nu, u_control, u_actual
            nu, u_actual = vehicle.dynamics(eta, nu, u_actual, u_control, h)
            eta = attitude_euler(eta, nu, h)

    return main_loop, lean


def mjship_scenario(n: int, h: float, integrator: str) -> Scenario:
    """otter-eight at PVS's step, controlled every step for n steps, in a 0.3 m/s current.

    The current flows towards 30 deg in mjship's frame (x forward, y to port, z up), as PVS's -30 deg
    in its NED frame (the sign of a heading flips between them)."""
    base = load_scenario("otter-eight").with_changes(
        "scenario", timestep=h, control_period=h, duration=n * h, integrator=integrator
    )
    data = dict(base.data)
    data["disturbance"] = [{"type": "current", "speed": PVS_OTTER[2], "direction_deg": -PVS_OTTER[3]}]
    return Scenario(data, "otter-eight at PVS's step")


class HeldThrust:
    """A controller of the two thrusts that costs nothing: what the loop costs without a control law."""

    period = None

    def reset(self) -> None:
        pass

    def __call__(self, t, state, reference):
        return [40.0, 60.0]


class NumpyPath:
    """``chain`` handed its state as an array: the chain's numpy path, as before its float path."""

    def __init__(self, chain):
        self.chain, self.period = chain, chain.period

    def reset(self) -> None:
        self.chain.reset()

    def __call__(self, t, state, reference):
        return self.chain(t, np.asarray(state, float), reference)


def mjship_run(scenario: Scenario, controller=None):
    setup = scenario.build()
    if controller is not None:
        setup.controller = controller(setup.controller)
    return lambda: scenario.simulate(setup)


def calm(scenario: Scenario) -> Scenario:
    """``scenario`` without its disturbances."""
    data = dict(scenario.data)
    data.pop("disturbance", None)
    return Scenario(data, scenario.source + ", calm")


def best_rounds(items, repeats: int) -> tuple[dict[str, float], dict[str, float]]:
    """Best wall time and best CPU time of this thread (not counting the time the shared machine
    gives to other processes) of each item over ``repeats`` round-robin rounds."""
    wall = {name: np.inf for name, _ in items}
    cpu = dict(wall)
    for _ in range(repeats):
        for name, fn in items:
            start, start_cpu = time.perf_counter(), time.thread_time()
            fn()
            wall[name] = min(wall[name], time.perf_counter() - start)
            cpu[name] = min(cpu[name], time.thread_time() - start_cpu)
    return wall, cpu


def per_call_us(fn, n: int, repeats: int = 20) -> float:
    """Best of ``repeats`` rounds of ``n`` calls, in CPU time of this thread [us a call]."""
    return min(timeit.repeat(fn, number=n, repeat=repeats, timer=time.thread_time)) / n * 1e6


def bounds(h: float) -> list[tuple[str, float]]:
    """What bounds mjship's figure: a bare mj_step of the Otter with its plugin, the chain's call."""
    out = []
    for integrator in ("euler", "auto"):
        setup = mjship_scenario(10, h, integrator).build()
        m, d = setup.plant.model, setup.plant.data
        setup.plant.reset(setup.q0, setup.nu0)
        d.ctrl[:] = [40.0, 60.0]
        label = "RK4" if m.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4 else "Euler"
        out.append(
            (
                f"bare mj_step of the Otter scene with its plugin, {label} [us]",
                per_call_us(lambda: mujoco.mj_step(m, d), 2000),
            )
        )
    setup = load_scenario("otter-eight").build()
    chain, reference = setup.controller, setup.reference
    times = np.arange(0.0, 100.0, 0.1)
    sampled = SampledReference(reference, times, 0.1)
    state = [0.3, -1.8, 0.7, 0.9, 0.02, 0.05]
    t = float(times[17])
    chain.reset()
    out.append(
        (
            "otter-eight's chain (C2 + control point + allocation), numpy state [us]",
            per_call_us(lambda: chain(t, np.array(state), reference), 200),
        )
    )
    out.append(
        (
            "otter-eight's chain, plain floats (simulate's loop) [us]",
            per_call_us(lambda: chain(t, state, sampled), 5000),
        )
    )
    inner = chain.inner.inner
    out.append(("  of which C2 alone, plain floats [us]", per_call_us(lambda: inner(t, state, sampled), 5000)))
    return out


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--pvs", metavar="PATH_OR_ARCHIVE", help="PVS's source: a .tar.gz archive or a source tree")
    parser.add_argument("--repeats", type=int, default=3, help="rounds; the best of each is kept (default 3)")
    parser.add_argument("--samples", type=int, default=None, help="steps (default: PVS main.py's N)")
    args = parser.parse_args(argv)
    for key, value in (("--repeats", args.repeats), ("--samples", args.samples)):
        if value is not None and value < 1:
            print(f"{key}: must be at least 1, got {value}", file=sys.stderr)
            return 2
    try:
        pvs, where = load_pvs(args.pvs)
    except BadInput as err:
        print(err, file=sys.stderr)
        return 2
    pvs_main = importlib.import_module("python_vehicle_simulator.main")  # its settings: sampleTime, N
    from python_vehicle_simulator.lib import simulate
    from python_vehicle_simulator.lib.gnc import attitudeEuler
    from python_vehicle_simulator.vehicles import otter

    h, n = float(pvs_main.sampleTime), int(args.samples or pvs_main.N)
    print(
        f"# {platform.processor() or platform.machine()}, {os.cpu_count()} CPUs, python {platform.python_version()}, "
        f"numpy {np.__version__}, mujoco {mujoco.__version__}, mjship {mjship.__version__}; PVS from {where}"
    )
    print(f"# load average at start {os.getloadavg()[0]:.2f} (a shared machine: best of {args.repeats} rounds)")
    print(f"# PVS's Otter {PVS_OTTER}, sampleTime {h} s, {n} steps ({n * h:g} s), control every step")
    held = lambda chain: HeldThrust()  # noqa: E731
    main_loop, lean = pvs_runs(pvs_main, otter, simulate, attitudeEuler, n, h)
    items = [
        ("PVS, its main loop (lib.simulate, log by np.vstack)", main_loop),
        ("PVS, its per-step work, log preallocated", lean),
        ("mjship otter, Euler, C2 chain every step", mjship_run(mjship_scenario(n, h, "euler"))),
        ("mjship otter, RK4 (auto), C2 chain every step", mjship_run(mjship_scenario(n, h, "auto"))),
        ("mjship otter, Euler, thrust held (no control law)", mjship_run(mjship_scenario(n, h, "euler"), held)),
        ("mjship otter, Euler, thrust held, calm water", mjship_run(calm(mjship_scenario(n, h, "euler")), held)),
        ("mjship otter, Euler, the chain on its numpy path", mjship_run(mjship_scenario(n, h, "euler"), NumpyPath)),
    ]
    wall, cpu = best_rounds(items, args.repeats)
    seconds = {name: n * h for name, _ in items}
    for name in list(seconds)[:2]:
        seconds[name] = (n + 1) * h  # PVS's loop runs range(0, N + 1)
    ms = {name: wall[name] / seconds[name] * 1e3 for name in wall}
    ms_cpu = {name: cpu[name] / seconds[name] * 1e3 for name in cpu}
    print(f"{'ms per simulated second (us a step)':60s} {'wall':>17s} {'CPU of the thread':>19s}")
    for name, value in ms.items():
        print(f"{name:60s} {value:7.2f} ({value * h * 1e3:6.1f}) {ms_cpu[name]:9.2f} ({ms_cpu[name] * h * 1e3:6.1f})")
    names = list(ms)
    print()
    for pvs_name in names[:2]:
        for mj_name in names[2:4]:
            ratio, ratio_cpu = ms[pvs_name] / ms[mj_name], ms_cpu[pvs_name] / ms_cpu[mj_name]
            verdict = "meets" if min(ratio, ratio_cpu) >= TARGET else "MISSES"
            print(
                f"{pvs_name[5:]:50s} / {mj_name[7:]:40s} wall {ratio:5.1f}x, CPU {ratio_cpu:5.1f}x "
                f"({verdict} >= {TARGET:g}x)"
            )
    print()
    parts = bounds(h)
    for name, value in parts:
        print(f"{name:78s} {value:7.2f}")
    step_us = {name: value * h * 1e3 for name, value in ms_cpu.items()}
    euler, held, still = (step_us[names[i]] for i in (2, 4, 5))
    print(
        f"mjship Euler, a step [us of CPU]: {euler:.1f} = bare mj_step {parts[0][1]:.1f} + the loop's own Python "
        f"{still - parts[0][1]:.1f} + the current's write {held - still:.1f} + the control law {euler - held:.1f}"
    )
    lean_us = step_us[names[1]]
    print(
        f"PVS's step {lean_us:.1f} us / {TARGET:g} = {lean_us / TARGET:.1f} us: the most an mjship step may cost "
        f"for {TARGET:g}x (a bare Euler mj_step alone bounds the ratio at {lean_us / parts[0][1]:.0f}x)"
    )
    print(f"# load average at the end {os.getloadavg()[0]:.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
