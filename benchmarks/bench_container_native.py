"""The container ship's native hydrodynamics: accuracy (Euler vs RK4) and cost against the Python path.

Run: python benchmarks/bench_container_native.py

Accuracy: an open-loop 600 s turn (steady approach at 70 rpm, 35 deg starboard rudder
commanded at 50 s, the ``imo_35`` servo) against DOP853 (rtol 1e-12) of the whole model --
hull, servo and shaft ODEs with the commands held (``ContainerShip.rhs``, the Python
equations).  On RK4 the plugin's stages see the servo's and shaft's exact solution
(``mjship/vessels/container/native.py``); on Euler both paths hold the machinery over a
step and advance it by forward Euler.

Cost: ``simulate`` of the same 600 s turn (controller and log included), best of 3, on the
Python reference path, native Euler and native RK4, and a bare ``mj_step`` of the container
scene without hydrodynamics; ratios are within this run.
"""

from __future__ import annotations

import math
import os
import time

import mujoco
import numpy as np
from scipy.integrate import solve_ivp

from mjship.controllers.manoeuvre import RudderStep
from mjship.core.engine import disable_idle_contacts
from mjship.core.simulate import model_path, simulate
from mjship.vessels.container.dynamics import ContainerShip
from mjship.vessels.container.params import steering_machine
from mjship.vessels.container.plant import RudderPlant

N_RPM, RUDDER, EXECUTE, DURATION = 70.0, math.radians(35.0), 50.0, 600.0


def plant_for(path: str, h: float) -> RudderPlant:
    plant = RudderPlant(ContainerShip(steering=steering_machine("imo_35")), timestep=h, shaft_rpm=N_RPM)
    if path != "python":
        plant.use_integrator(path)
    return plant


def run(path: str, h: float):
    """(n + 1, 8) states ``[q, nu]`` at every step."""
    plant = plant_for(path, h)
    plant.reset(np.zeros(4), [math.nan, 0, 0, 0, 0.0, N_RPM])
    v, m, d = plant.vessel, plant.model, plant.data
    n = round(DURATION / h)
    states = np.empty((n + 1, 8))
    states[0] = np.r_[v.q, v.nu]
    for k in range(n):
        d.ctrl[:] = [RUDDER if k * h >= EXECUTE - 1e-9 else 0.0, N_RPM]
        if path == "python":
            v.apply_loads()
        mujoco.mj_step(m, d)
        states[k + 1] = np.r_[v.q, v.nu]
    return plant.dynamics, states


def continuous_reference(dyn, z0, h):
    ts = h * np.arange(round(DURATION / h) + 1)
    z = np.r_[z0, 0.0, N_RPM]
    out = []
    for k, ((t0, t1), command) in enumerate((((0.0, EXECUTE), [0.0, N_RPM]), ((EXECUTE, DURATION), [RUDDER, N_RPM]))):
        sel = ts[((ts >= t0) if k == 0 else (ts > t0)) & (ts <= t1 + 1e-9)]
        sol = solve_ivp(
            dyn.rhs,
            (t0, t1),
            z,
            method="DOP853",
            rtol=1e-12,
            atol=1e-10,
            dense_output=True,
            args=(lambda t, c=command: c,),
        )
        out.append(sol.sol(sel).T[:, :8])
        z = sol.y[:, -1]
    return np.vstack(out)


def errors(states, ref):
    return np.hypot(*(states[:, :2] - ref[:, :2]).T).max(), np.abs(states[:, 2] - ref[:, 2]).max()


def accuracy():
    print(f"Accuracy, open-loop {DURATION:g} s turn (35 deg at {EXECUTE:g} s), max over the run:")
    print("  step [s]  path    position [m]  heading [rad]")
    for h in (0.1, 0.05, 0.025):
        for path in ("rk4", "euler"):
            dyn, states = run(path, h)
            pos, psi = errors(states, continuous_reference(dyn, states[0], h))
            print(f"  {h:8.3f}  {path:6s}  {pos:12.3g}  {psi:13.3g}")


def cost(repeat: int = 3):
    h, period = 0.05, 0.5
    ctl = RudderStep(rudder=RUDDER, at=EXECUTE, hold=[N_RPM], period=period)
    best = {}
    for _ in range(repeat):
        for path in ("python", "euler", "rk4"):
            plant = plant_for(path, h)
            t0 = time.perf_counter()
            simulate(
                plant, ctl, None, duration=DURATION, control_period=period, q0=np.zeros(4), nu0=[math.nan, 0, 0, 0]
            )
            best[path] = min(best.get(path, math.inf), time.perf_counter() - t0)
        model = mujoco.MjModel.from_xml_path(str(model_path("container/scene.xml")))
        model.opt.timestep = h
        disable_idle_contacts(model)  # as the plants do: nothing collides
        data = mujoco.MjData(model)
        n = round(DURATION / h)
        t0 = time.perf_counter()
        mujoco.mj_step(model, data, n)
        best["bare"] = min(best.get("bare", math.inf), time.perf_counter() - t0)
    n = round(DURATION / h)
    print(f"Cost, simulate() of the {DURATION:g} s turn at {h:g} s ({n} steps), best of {repeat}:")
    for path, label in (
        ("python", "Python path (Euler)"),
        ("euler", "native Euler"),
        ("rk4", "native RK4"),
        ("bare", "bare mj_step, no hydrodynamics"),
    ):
        us = best[path] / n * 1e6
        print(
            f"  {label:32s} {us:7.2f} us/step  {best[path] / best['python']:6.3f} x Python path"
            f"  {best[path] / best['bare']:7.2f} x bare"
        )
    print(f"  RK4 / native Euler: {best['rk4'] / best['euler']:.2f}")


if __name__ == "__main__":
    print(f"load average {os.getloadavg()[0]:.2f}, MuJoCo {mujoco.__version__}")
    accuracy()
    cost()
    print(f"load average {os.getloadavg()[0]:.2f}")
