"""Native (in-engine) hydrodynamics: closed-loop speed as ratios to a bare mj_step, in one run.

    python benchmarks/bench_native.py [--seconds 40] [--repeats 3] [--calls-only] [--clock wall|cpu]

``--clock cpu`` times with ``time.thread_time`` (the CPU the timing thread used: on a machine loaded
by other jobs it leaves out the time it waits for a core; the ``mujoco.batch.Batch`` fleet rows,
stepped on its own threads, are left out then); ``wall`` (default) with ``time.perf_counter``.

Prints, best of ``--repeats`` (the machine is shared: the best run is the least disturbed), with
MuJoCo's timer callback off (``mjcb_time`` NULL: how mjship's loops step, :mod:`mjship.core.timer`)
and on (the bindings' timer, ``timer=True``), each against the *lean* baseline of the same timer
setting: a bare ``mj_step`` of the scene without hydrodynamics, contacts off (what mjship's plants
use: nothing collides), the same integrator:

* bare ``mj_step`` of the CyberShip scene without hydrodynamics, contacts off, Euler and RK4 (the
  baselines), and Euler as MuJoCo loads it (contacts on: for comparison only);
* ``mj_step`` of the scene with the ``mjship.hull`` plugin (configured as the CyberShip), Euler and RK4;
* ``simulate`` of the ``eight`` scenario (controller C2 and log included) per physics
  step: Python reference path (Euler), native Euler, native RK4, also against the plugin's own
  ``mj_step`` (the plant without a loop);
* controller calls C1/C2/C3 (paper B) and the Tytus chain (paper A: alone, and behind the
  enclosure LOS and ILOS guidance of the container scenarios), numpy and plain floats, microseconds
  (``--calls-only``: these alone);
* ``env.step`` of the suite's ``cybership/track_eight`` and dm_control's ``cartpole/swingup``;
* (timer off) a fleet of 1000 CyberShips with the plugin on ``mujoco.batch.Batch`` (one and two threads)
  (the one-model numpy fleet it was compared with is gone: benchmarks/bench_vector.py measures the engine fleet);
* error against ``solve_ivp`` and cost per integrator and step (paper B 4.3, 120 s);
* the Otter (``mjship.hull`` configured as the Otter): bare ``mj_step`` of its scene (contacts off, Euler and RK4),
  ``simulate`` of ``otter-eight`` per physics step (Python reference path, native Euler, native RK4), both
  timer settings, and its error against
  ``solve_ivp`` and cost per integrator and step (120 s).  ``--only otter`` runs this part alone.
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
import mujoco.batch  # noqa: E402
import numpy as np  # noqa: E402

from mjship import native  # noqa: E402
from mjship.core.simulate import load_model, simulate  # noqa: E402
from mjship.core.timer import untimed  # noqa: E402
from mjship.scenario.scenario import load_scenario  # noqa: E402

CLOCK = {"wall": time.perf_counter, "cpu": time.thread_time}
clock = time.perf_counter  # set by --clock


class Timings:
    """Closures timed round-robin (one of each per round), best round kept: the machine's
    load then disturbs every figure alike, and ratios taken in one run stay meaningful."""

    def __init__(self):
        self.items: list[tuple[str, object, int]] = []

    def add(self, name: str, fn, per: int, timer: bool = False) -> None:
        """``fn()`` does ``per`` units of work (steps, calls), with MuJoCo's timer callback on (``timer``) or off."""

        def timed(fn=fn, timer=timer):
            with untimed(timer):
                fn()

        self.items.append((name, timed, per))

    def run(self, repeats: int) -> dict[str, float]:
        out = {name: np.inf for name, _, _ in self.items}
        for _ in range(repeats):
            for name, fn, per in self.items:
                start = clock()
                fn()
                out[name] = min(out[name], (clock() - start) / per)
        return out


def lean(model, integrator=mujoco.mjtIntegrator.mjINT_EULER):
    """``model`` with contacts off and ``integrator``: the baseline's settings (and the plants')."""
    model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONTACT)
    model.opt.integrator = integrator
    return model


def bare_steps(model, n: int):
    data = mujoco.MjData(model)
    data.qvel[:3] = [0.1, 0.0, 0.01]
    data.ctrl[:] = [0.5, 0.1]
    return lambda: mujoco.mj_step(model, data, n)


def closed_loop(integrator: str, seconds: float, name: str = "eight", timer: bool = False):
    """``simulate`` on scenario ``name`` with ``integrator`` ("python": the reference path), and its step count."""
    scenario = load_scenario(name).with_changes("scenario", duration=seconds)
    if name == "eight":  # the step these figures were recorded at (20 per control period); its default is now 0.1 s
        scenario = scenario.with_changes("scenario", timestep=0.005)
    s = scenario.settings
    setup = scenario.with_changes("scenario", integrator="euler" if integrator == "python" else integrator).build()
    if integrator == "python":
        from mjship.core.simulate import Plant

        setup.plant = Plant(setup.plant.scene, setup.plant.dynamics, timestep=s["timestep"])

    def run():
        simulate(
            setup.plant,
            setup.controller,
            setup.reference,
            duration=s["duration"],
            control_period=s["control_period"],
            q0=setup.q0,
            nu0=setup.nu0,
            load=setup.load,
            timer=timer,
        )

    return run, round(s["duration"] / s["timestep"])


def controller_calls(timings: Timings, n: int = 1000) -> None:
    """Controller calls: numpy state and reference as before, and the plain-float loop's.

    Short rounds (``n`` float calls, ``n / 4`` numpy calls), run many times: on a shared
    machine the best of many short rounds is the least disturbed."""
    from mjship.core.hotpath import SampledReference, planar_state

    times = (np.arange(n) * 0.1).tolist()
    slow = times[: n // 4]
    for p in (0, 1, 2):
        setup = load_scenario("eight").with_changes("controller", integrators=p, roots=[0.9] * (p + 1)).build()
        state, c, ref = setup.plant.measured_state(), setup.controller, setup.reference
        sampled = SampledReference(ref, np.asarray(times), 0.1)
        floats = planar_state(state[:3].tolist(), setup.plant.data.qvel[:3].tolist())
        timings.add(
            f"C{p + 1}, numpy state and reference", lambda c=c, s=state, r=ref: [c(t, s, r) for t in slow], n // 4
        )
        timings.add(
            f"C{p + 1}, plain floats (simulate's loop)", lambda c=c, s=floats, r=sampled: [c(t, s, r) for t in times], n
        )
    # paper A: the Tytus chain on its harmonic heading reference, and behind the guidance laws of the
    # container scenarios (enclosure LOS, ILOS); numpy state as before, and the list simulate's loop hands it
    for scenario, label in (
        ("paper-a-fig7", "Tytus chain (paper A)"),
        ("paper-a-los-route", "enclosure LOS + Tytus chain (paper-a-los-route)"),
        ("container-ilos-route", "ILOS + Tytus chain (container-ilos-route)"),
    ):
        setup = load_scenario(scenario).build()
        state, c, ref = setup.plant.measured_state(), setup.controller, setup.reference
        floats = state.tolist()
        timings.add(f"{label}, numpy", lambda c=c, s=state, r=ref: [c(t, s, r) for t in slow], n // 4)
        timings.add(
            f"{label}, plain floats (simulate's loop)", lambda c=c, s=floats, r=ref: [c(t, s, r) for t in times], n
        )


def suite_steps(domain: str, task: str) -> str:
    """The control step and the physics steps in it of a suite task, as words."""
    from mjship import suite

    env = suite.load(domain, task, task_kwargs={"random": 0})
    control, physics = env.control_timestep(), env.physics.timestep()
    integrator = mujoco.mjtIntegrator(env.physics.model.opt.integrator).name.removeprefix("mjINT_")
    return f"{control:g} s, {round(control / physics)} {integrator} steps of {physics:g} s"


def env_steps(domain: str, task: str, n: int = 500):
    """``env.step`` with uniform random actions."""
    if domain == "cartpole":
        from dm_control import suite as dm_suite

        env = dm_suite.load(domain, task, task_kwargs={"random": 0})
    else:
        from mjship import suite

        env = suite.load(domain, task, task_kwargs={"random": 0})
    spec = env.action_spec()
    actions = np.random.RandomState(0).uniform(spec.minimum, spec.maximum, size=(n,) + spec.shape)

    def run():
        ts = env.reset()
        for a in actions:
            if ts.last():
                ts = env.reset()
            ts = env.step(a)

    return run


CYBERSHIP_STEPS = (("euler", 0.005), ("euler", 0.001), ("rk4", 0.1), ("rk4", 0.05), ("rk4", 0.02), ("rk4", 0.005))
OTTER_STEPS = (("euler", 0.01), ("euler", 0.002), ("rk4", 0.02), ("rk4", 0.01), ("rk4", 0.005))


def accuracy_vs_cost(
    repeats: int, seconds: float = 120.0, name: str = "paper-b-4.3-sinusoid", cases=CYBERSHIP_STEPS
) -> list[tuple[str, float, float, float]]:
    """Error against solve_ivp and cost, per integrator and step, on scenario ``name``'s first ``seconds``.

    The logged actuator forces of the default run are replayed open loop (held per control
    period) through the native plant and through ``solve_ivp`` (DOP853, rtol 1e-13).
    Returns ``(label, max position error [m], max heading error [rad], us per simulated s)``.
    """
    from scipy.integrate import solve_ivp

    scenario = load_scenario(name).with_changes("scenario", duration=seconds)
    s = scenario.settings
    setup = scenario.build()
    log = simulate(
        setup.plant,
        setup.controller,
        setup.reference,
        duration=s["duration"],
        control_period=s["control_period"],
        q0=setup.q0,
        nu0=setup.nu0,
    )
    dyn, period, forces = setup.plant.dynamics, s["control_period"], log.applied[:-1]
    z, exact = log.state[0], [log.state[0]]
    for k, f in enumerate(forces):
        z = solve_ivp(
            dyn.rhs,
            (k * period, (k + 1) * period),
            z,
            method="DOP853",
            rtol=1e-13,
            atol=1e-14,
            args=(lambda t, f=f: f,),
        ).y[:, -1]
        exact.append(z)
    exact = np.asarray(exact)
    out = []
    for integrator, dt in cases:
        plant = scenario.with_changes("scenario", integrator=integrator, timestep=dt).build().plant
        m, d, n_sub = plant.model, plant.data, round(period / dt)
        states = np.empty_like(exact)

        def run():
            plant.reset(log.state[0, :3], log.state[0, 3:])
            states[0] = plant.measured_state()
            for k, f in enumerate(forces):
                d.ctrl[:] = f
                mujoco.mj_step(m, d, n_sub)
                states[k + 1] = plant.measured_state()

        timings = Timings()
        timings.add("replay", run, 1)
        cost = timings.run(repeats)["replay"] / seconds
        err = states - exact
        out.append(
            (
                f"{integrator}, dt = {dt:g} s ({n_sub} steps per Ts)",
                float(np.hypot(err[:, 0], err[:, 1]).max()),
                float(np.abs(err[:, 2]).max()),
                cost * 1e6,
            )
        )
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=40.0, help="simulated seconds per closed-loop timing")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--only", choices=("all", "otter"), default="all", help="otter: the Otter's figures alone")
    parser.add_argument("--calls-only", action="store_true", help="time the controller calls only")
    parser.add_argument("--clock", choices=tuple(CLOCK), default="wall", help="wall time or the process's CPU time")
    args = parser.parse_args()
    global clock
    clock = CLOCK[args.clock]
    if not native.available():
        sys.exit("native hydrodynamics unavailable: nothing to compare")
    load1 = os.getloadavg()[0]
    print(
        f"# {platform.processor() or platform.machine()}, {os.cpu_count()} cores, python "
        f"{platform.python_version()}, mujoco {mujoco.__version__}, numpy {np.__version__}; "
        f"load average at start {load1:.2f}; clock: {args.clock}"
    )
    if args.only == "otter":
        otter(args)
        return
    from mjship.core.simulate import model_path
    from mjship.vessels.cybership.dynamics import PlanarShip
    from mjship.vessels.cybership.native import planar_hull_model
    from mjship.vessels.cybership.params import parameter_set

    if args.calls_only:
        calls = Timings()
        controller_calls(calls)
        print("\n| controller | us per call |\n|---|---|")
        for name, sec in calls.run(10 * args.repeats).items():
            print(f"| {name} | {sec * 1e6:.2f} |")
        print(f"\n# load average at end {os.getloadavg()[0]:.2f}")
        return
    scene = model_path("cybership/scene.xml")
    n = 20000
    steps, calls, envs = Timings(), Timings(), Timings()
    euler, rk4 = mujoco.mjtIntegrator.mjINT_EULER, mujoco.mjtIntegrator.mjINT_RK4
    for timer in (False, True):
        tag = TAG[timer]
        steps.add(
            f"bare mj_step, contacts off, Euler, {tag}", bare_steps(lean(load_model(scene, plugin=False)), n), n, timer
        )
        steps.add(
            f"bare mj_step, contacts off, RK4, {tag}",
            bare_steps(lean(load_model(scene, plugin=False), rk4), n),
            n,
            timer,
        )
        steps.add(
            f"bare mj_step, scene as loaded (contacts on), Euler, {tag}",
            bare_steps(load_model(scene, plugin=False), n),
            n,
            timer,
        )
        for name, integ in (("Euler", euler), ("RK4", rk4)):
            model = lean(planar_hull_model(scene, PlanarShip(parameter_set("paper_b"))), integ)
            steps.add(f"mj_step with the hydro plugin, {name}, {tag}", bare_steps(model, n), n, timer)
        for name in ("python", "euler", "rk4"):
            label = {"python": "Python reference path, Euler", "euler": "native, Euler", "rk4": "native, RK4"}[name]
            run, per = closed_loop(name, args.seconds, timer=timer)
            steps.add(f"simulate eight (C2 + log), {label}, {tag}", run, per, timer)
    for nthread in (1, 2) if args.clock == "wall" else ():  # (its own threads: no thread_time)
        fleet = planar_hull_model(scene, PlanarShip(parameter_set("paper_b")))
        fleet.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONTACT)
        batch = mujoco.batch.Batch(fleet, 1000, nthread=nthread, persistent=True)
        batch.bind("qvel")[:] = [0.1, 0.0, 0.01]
        batch.bind("ctrl")[:] = np.random.default_rng(0).uniform(-1, 1, (1000, 2))
        steps.add(
            f"fleet of 1000 on mujoco.batch.Batch, plugin, Euler, {nthread} thread(s), per vessel-step",
            lambda b=batch: b.step(nstep=10),
            10 * 1000,
        )  # (timer off)
    rows = steps.run(args.repeats)
    print_steps(rows)
    controller_calls(calls)
    print("\n| controller | us per call |\n|---|---|")
    for name, sec in calls.run(10 * args.repeats).items():
        print(f"| {name} | {sec * 1e6:.2f} |")
    envs.add(
        f"mjship cybership/track_eight ({suite_steps('cybership', 'track_eight')})",
        env_steps("cybership", "track_eight"),
        500,
    )
    envs.add("dm_control cartpole/swingup", env_steps("cartpole", "swingup"), 500)
    env_rows = envs.run(args.repeats)
    cart = env_rows["dm_control cartpole/swingup"]
    print("\n| env.step | us per step | x cartpole/swingup |\n|---|---|---|")
    for name, sec in env_rows.items():
        print(f"| {name} | {sec * 1e6:.0f} | {sec / cart:.2f} |")
    print(
        "\n| integrator, step | position error over 120 s [m] | heading error [rad] | us per simulated s "
        "(open-loop replay) |\n|---|---|---|---|"
    )
    for label, pos, psi, cost in accuracy_vs_cost(args.repeats):
        print(f"| {label} | {pos:.2e} | {psi:.2e} | {cost:.0f} |")
    otter(args)


TAG = {False: "timer off", True: "timer on"}


def print_steps(rows: dict[str, float], prefix: str = "") -> None:
    """The step table: each row against the lean bare step (contacts off) of its integrator and timer
    setting, and a closed loop also against the plugin's own step (the plant alone) where there is one."""
    print(
        "\n| what | us per physics step | steps/s | x bare mj_step (contacts off, same integrator and timer) "
        "| x the plugin's mj_step (same integrator and timer) |\n|---|---|---|---|---|"
    )
    for name, sec in rows.items():
        tag = TAG[name.endswith(TAG[True])]
        integrator = "RK4" if "RK4" in name else "Euler"
        bare = rows.get(f"{prefix}bare mj_step, contacts off, {integrator}, {tag}")
        plugin = (
            rows.get(f"mj_step with the hydro plugin, {integrator}, {tag}")
            if not prefix and "simulate" in name
            else None
        )
        ratio = f"{sec / bare:.2f}" if bare else ""
        versus = f"{sec / plugin:.2f}" if plugin else ""
        print(f"| {name} | {sec * 1e6:.2f} | {1 / sec:,.0f} | {ratio} | {versus} |")


def otter(args) -> None:
    """The Otter's figures: closed loop per physics step against its bare scene, accuracy against cost."""
    from mjship.core.simulate import model_path
    from mjship.vessels.otter.params import SCENE

    scene, n, steps = model_path(SCENE), 20000, Timings()
    for timer in (False, True):
        tag = TAG[timer]
        steps.add(
            f"Otter: bare mj_step, contacts off, Euler, {tag}",
            bare_steps(lean(load_model(scene, plugin=False)), n),
            n,
            timer,
        )
        steps.add(
            f"Otter: bare mj_step, contacts off, RK4, {tag}",
            bare_steps(lean(load_model(scene, plugin=False), mujoco.mjtIntegrator.mjINT_RK4), n),
            n,
            timer,
        )
        for name in ("python", "euler", "rk4"):
            label = {"python": "Python reference path, Euler", "euler": "native, Euler", "rk4": "native, RK4"}[name]
            steps.add(
                f"Otter: simulate otter-eight (C2 + allocation + log), {label}, {tag}",
                *closed_loop(name, args.seconds, "otter-eight", timer=timer),
                timer,
            )
    print_steps(steps.run(args.repeats), prefix="Otter: ")
    print(
        "\n| Otter (otter-eight), integrator, step | position error over 120 s [m] | heading error [rad] | "
        "us per simulated s (open-loop replay) |\n|---|---|---|---|"
    )
    for label, pos, psi, cost in accuracy_vs_cost(args.repeats, name="otter-eight", cases=OTTER_STEPS):
        print(f"| {label} | {pos:.2e} | {psi:.2e} | {cost:.0f} |")
    print(f"\n# load average at end {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
