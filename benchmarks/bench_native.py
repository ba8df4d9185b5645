"""Native (in-engine) hydrodynamics: closed-loop speed as ratios to a bare mj_step, in one run.

    python benchmarks/bench_native.py [--seconds 40] [--repeats 3] [--calls-only]

Prints, best of ``--repeats`` (the machine is shared: the best run is the least disturbed):

* bare ``mj_step`` of the CyberShip scene without hydrodynamics, as MuJoCo loads it
  (contacts on) and with contacts off (what mjship's plants use: nothing collides);
* ``mj_step`` of the scene with the ``mjship.hull`` plugin (configured as the CyberShip), Euler and RK4;
* ``simulate`` of the ``eight`` scenario (controller C2 and log included) per physics
  step: Python reference path (Euler), native Euler, native RK4;
* controller calls C1/C2/C3 (paper B) and the Tytus chain (paper A: alone, and behind the
  enclosure LOS and ILOS guidance of the container scenarios), numpy and plain floats, microseconds
  (``--calls-only``: these alone);
* ``env.step`` of the suite's ``cybership/track_eight`` and dm_control's ``cartpole/swingup``;
* a fleet of 1000 CyberShips with the plugin on ``mujoco.batch.Batch`` (one and two threads)
  (the one-model numpy fleet it was compared with is gone: benchmarks/bench_vector.py measures the engine fleet);
* error against ``solve_ivp`` and cost per integrator and step (paper B 4.3, 120 s);
* the Otter (``mjship.hull`` configured as the Otter): bare ``mj_step`` of its scene, ``simulate`` of ``otter-eight``
  per physics step (Python reference path, native Euler, native RK4) and its error against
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
from mjship.scenario.scenario import load_scenario  # noqa: E402


class Timings:
    """Closures timed round-robin (one of each per round), best round kept: the machine's
    load then disturbs every figure alike, and ratios taken in one run stay meaningful."""

    def __init__(self):
        self.items: list[tuple[str, object, int]] = []

    def add(self, name: str, fn, per: int) -> None:
        """``fn()`` does ``per`` units of work (steps, calls)."""
        self.items.append((name, fn, per))

    def run(self, repeats: int) -> dict[str, float]:
        out = {name: np.inf for name, _, _ in self.items}
        for _ in range(repeats):
            for name, fn, per in self.items:
                start = time.perf_counter()
                fn()
                out[name] = min(out[name], (time.perf_counter() - start) / per)
        return out


def bare_steps(model, n: int):
    data = mujoco.MjData(model)
    data.qvel[:3] = [0.1, 0.0, 0.01]
    data.ctrl[:] = [0.5, 0.1]
    return lambda: mujoco.mj_step(model, data, n)


def closed_loop(integrator: str, seconds: float, name: str = "eight"):
    """``simulate`` on scenario ``name`` with ``integrator`` ("python": the reference path), and its step count."""
    scenario = load_scenario(name).with_changes("scenario", duration=seconds)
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
    args = parser.parse_args()
    if not native.available():
        sys.exit("native hydrodynamics unavailable: nothing to compare")
    load1 = os.getloadavg()[0]
    print(
        f"# {platform.processor() or platform.machine()}, {os.cpu_count()} cores, python "
        f"{platform.python_version()}, mujoco {mujoco.__version__}; load average at start {load1:.2f}"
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
    plain = load_model(scene, plugin=False)  # the bare scene: no hydrodynamics
    no_contact = load_model(scene, plugin=False)
    no_contact.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONTACT)
    n = 20000
    steps, calls, envs = Timings(), Timings(), Timings()
    steps.add("bare mj_step, scene as loaded (contacts on)", bare_steps(plain, n), n)
    steps.add("bare mj_step, contacts off", bare_steps(no_contact, n), n)
    for name, integ in (("Euler", mujoco.mjtIntegrator.mjINT_EULER), ("RK4", mujoco.mjtIntegrator.mjINT_RK4)):
        model = planar_hull_model(scene, PlanarShip(parameter_set("paper_b")))
        model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONTACT)
        model.opt.integrator = integ
        steps.add(f"mj_step with the hydro plugin, {name}", bare_steps(model, n), n)
    for name in ("python", "euler", "rk4"):
        label = {"python": "Python reference path, Euler", "euler": "native, Euler", "rk4": "native, RK4"}[name]
        steps.add(f"simulate eight (C2 + log), {label}", *closed_loop(name, args.seconds))

    for nthread in (1, 2):
        fleet = planar_hull_model(scene, PlanarShip(parameter_set("paper_b")))
        fleet.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONTACT)
        batch = mujoco.batch.Batch(fleet, 1000, nthread=nthread, persistent=True)
        batch.bind("qvel")[:] = [0.1, 0.0, 0.01]
        batch.bind("ctrl")[:] = np.random.default_rng(0).uniform(-1, 1, (1000, 2))
        steps.add(
            f"fleet of 1000 on mujoco.batch.Batch, plugin, Euler, {nthread} thread(s), per vessel-step",
            lambda b=batch: b.step(nstep=10),
            10 * 1000,
        )
    rows = steps.run(args.repeats)
    bare = rows["bare mj_step, scene as loaded (contacts on)"]
    print("\n| what | us per physics step | steps/s | x bare mj_step (contacts on) |\n|---|---|---|---|")
    for name, sec in rows.items():
        print(f"| {name} | {sec * 1e6:.2f} | {1 / sec:,.0f} | {sec / bare:.2f} |")
    controller_calls(calls)
    print("\n| controller | us per call |\n|---|---|")
    for name, sec in calls.run(10 * args.repeats).items():
        print(f"| {name} | {sec * 1e6:.2f} |")
    envs.add("mjship cybership/track_eight (0.1 s, 20 substeps)", env_steps("cybership", "track_eight"), 500)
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


def otter(args) -> None:
    """The Otter's figures: closed loop per physics step against its bare scene, accuracy against cost."""
    from mjship.core.simulate import model_path
    from mjship.vessels.otter.params import SCENE

    plain = load_model(model_path(SCENE), plugin=False)  # the bare scene: no hydrodynamics
    n = 20000
    steps = Timings()
    steps.add("Otter: bare mj_step, scene as loaded (contacts on)", bare_steps(plain, n), n)
    for name in ("python", "euler", "rk4"):
        label = {"python": "Python reference path, Euler", "euler": "native, Euler", "rk4": "native, RK4"}[name]
        steps.add(
            f"Otter: simulate otter-eight (C2 + allocation + log), {label}",
            *closed_loop(name, args.seconds, "otter-eight"),
        )
    rows = steps.run(args.repeats)
    bare = rows["Otter: bare mj_step, scene as loaded (contacts on)"]
    print("\n| what | us per physics step | steps/s | x bare mj_step of the Otter scene |\n|---|---|---|---|")
    for name, sec in rows.items():
        print(f"| {name} | {sec * 1e6:.2f} | {1 / sec:,.0f} | {sec / bare:.2f} |")
    print(
        "\n| Otter (otter-eight), integrator, step | position error over 120 s [m] | heading error [rad] | "
        "us per simulated s (open-loop replay) |\n|---|---|---|---|"
    )
    for label, pos, psi, cost in accuracy_vs_cost(args.repeats, name="otter-eight", cases=OTTER_STEPS):
        print(f"| {label} | {pos:.2e} | {psi:.2e} | {cost:.0f} |")
    print(f"\n# load average at end {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
