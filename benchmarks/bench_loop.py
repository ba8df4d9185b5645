"""The closed-loop kernel's cost: simulate() (core/loop.py's run_periods) against the loop
written inline, as simulate() was before the kernel, on the same plant in the same run.

    python benchmarks/bench_loop.py [--repeats 5]

Prints us per physics step for both and their ratio (kernel / inline); both produce the
same log bit for bit (checked).
"""

import argparse
import sys
import time
from pathlib import Path

import mujoco
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from mjship.core.simulate import simulate  # noqa: E402
from mjship.scenario.scenario import load_scenario  # noqa: E402


def inline_loop(plant, controller, reference, *, duration, control_period, q0, nu0):
    """The pre-kernel loop of simulate() (calm water), kept here as the baseline."""
    model, data, vessel = plant.model, plant.data, plant.vessel
    n_sub = round(control_period / model.opt.timestep)
    n_control = round(duration / control_period)
    plant.reset(q0, nu0)
    controller.reset()
    t_log = np.arange(n_control + 1) * control_period
    states = np.empty((n_control + 1, len(plant.dynamics.state_names)))
    ctrl = data.ctrl[vessel.index.ctrl_slice]
    for i in range(n_control):
        state = plant.measured_state()
        states[i] = state
        ctrl[:] = np.asarray(controller(t_log[i], state, reference), float)
        vessel.actuator_force()
        for _ in range(n_sub):
            vessel.apply_environment(None)
            mujoco.mj_step(model, data)
        data.time = t_log[i + 1]
    states[-1] = plant.measured_state()
    return states


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    # at the step its figures were recorded at (20 per control period; eight's default is now 0.1 s)
    scenario = load_scenario("eight").with_changes("scenario", duration=60.0, timestep=0.005)
    setup = scenario.build()
    s = scenario.settings
    kw = dict(duration=s["duration"], control_period=s["control_period"], q0=setup.q0, nu0=setup.nu0)
    steps = round(s["duration"] / s["timestep"])
    kernel, inline = [], []
    for _ in range(args.repeats):  # alternate, keep the best of each (the machine is shared)
        started = time.perf_counter()
        log = simulate(setup.plant, setup.controller, setup.reference, **kw)
        kernel.append(time.perf_counter() - started)
        started = time.perf_counter()
        states = inline_loop(setup.plant, setup.controller, setup.reference, **kw)
        inline.append(time.perf_counter() - started)
    assert np.array_equal(log.state, states), "the kernel and the inline loop differ"
    k, b = min(kernel) / steps * 1e6, min(inline) / steps * 1e6
    print(f"eight, {steps} physics steps: kernel {k:.2f} us/step, inline {b:.2f} us/step, ratio {k / b:.3f}")


if __name__ == "__main__":
    main()
