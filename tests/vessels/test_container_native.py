"""The container ship's native hydrodynamics (``mjship.container_hull``) against the Python path and solve_ivp.

* With Euler, runs on the native path equal the Python reference path
  (:class:`~mjship.vessels.container.plant.RudderVessel`) element by element on
  a turn, a zig-zag and with current, wind and waves (the same semi-implicit
  step and machinery sequence, to round-off).
* The machinery (rudder angle, shaft speed) is held over each physics step on
  both paths (:mod:`mjship.vessels.container.native`): the fourth-order
  reference is a DOP853 ``solve_ivp`` of the hull equations with the logged
  machinery history held per step.  RK4's error against it falls ~16-fold
  when the step halves (fourth order) and is < 5 cm over a 600 s turn at the
  default step (issue 11).
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import solve_ivp

from mjship import native
from mjship.core.simulate import simulate
from mjship.scenario.scenario import load_scenario
from mjship.vessels.container.dynamics import ContainerShip
from mjship.vessels.container.native import world_wrench
from mjship.vessels.container.params import ContainerParams, steering_machine
from mjship.vessels.container.plant import RudderPlant

pytestmark = pytest.mark.skipif(
    not native.available(quiet=True), reason=f"native hydrodynamics unavailable: {native.why_unavailable()}"
)

N_RPM = 70.0
RUDDER = math.radians(35.0)


def _plant(dyn, integrator: str, timestep: float) -> RudderPlant:
    plant = RudderPlant(dyn, timestep=timestep, shaft_rpm=N_RPM)
    if integrator != "python":
        assert plant.use_integrator(integrator) == integrator and plant.native
    return plant


def test_auto_is_rk4_for_the_container_and_euler_selectable():
    setup = load_scenario("container-turning-circle").build()
    assert setup.plant.native and setup.plant.integrator == "rk4"
    assert setup.plant.model.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4
    euler = load_scenario("container-turning-circle").with_changes("scenario", integrator="euler").build()
    assert euler.plant.native and euler.plant.model.opt.integrator == mujoco.mjtIntegrator.mjINT_EULER


def test_plugin_acceleration_equals_the_model():
    """With RK4, MuJoCo's hull qacc is ContainerShip.qacc_from_state (machinery, load, current), and
    the machinery dofs do not accelerate; random states, commands, loads and currents."""
    dyn = ContainerShip(ContainerParams().scaled(1.1), steering=steering_machine("paper_a_4.6"))
    plant = _plant(dyn, "rk4", 0.05)
    m, d, v = plant.model, plant.data, plant.vessel
    rng = np.random.default_rng(3)
    for _ in range(20):
        q = np.r_[rng.uniform(-500, 500, 2), rng.uniform(-3, 3), rng.uniform(-0.2, 0.2)]
        nu = np.r_[rng.uniform(3, 9), rng.uniform(-1, 1), rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01)]
        mach = [rng.uniform(-0.6, 0.6), rng.uniform(40, 120)]
        env = rng.uniform(-1, 1, 4) * [1e5, 3e5, 1e6, 3e7]
        current = rng.uniform(-0.8, 0.8, 2)
        plant.reset(q, np.r_[nu, mach])
        d.ctrl[:] = rng.uniform(-1, 1, 2) * [0.8, 200]  # beyond ctrlrange: clamped
        v.apply_loads(env, current)
        mujoco.mj_forward(m, d)
        expect = dyn.qacc_from_state(q, d.qvel[:4], mach, env, current)
        assert_allclose(d.qacc[:4], expect, rtol=1e-9, atol=1e-12)
        assert abs(d.qacc[v.rudder_dof]) < 1e-12 and abs(d.qacc[v.propeller_dof]) < 1e-12


def test_environment_wrench_round_trips_through_xfrc_applied():
    """The world wrench R [X, Y, 0], R [K, 0, N] of a body-frame load, read back in the body frame."""
    rng = np.random.default_rng(0)
    for _ in range(10):
        psi, phi = rng.uniform(-3, 3), rng.uniform(-0.3, 0.3)
        c, s, cp, sp = math.cos(psi), math.sin(psi), math.cos(phi), math.sin(phi)
        R = np.array([[1, 0, 0], [0, cp, -sp], [0, sp, cp]])
        R = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]]) @ R  # Rz(psi) Rx(phi), the hull body's
        load = rng.uniform(-1, 1, 4)
        w = np.array(world_wrench([0, 0, psi, phi], load))
        assert_allclose(R.T @ w[:3], [load[0], load[1], 0], atol=1e-15)
        assert_allclose(R.T @ w[3:], [load[2], 0, load[3]], atol=1e-15)


def _scenario_log(name: str, duration: float, integrator: str):
    scenario = load_scenario(name).with_changes("scenario", duration=duration, integrator="euler")
    setup = scenario.build()
    if integrator == "python":  # the reference implementation
        p = setup.plant
        setup.plant = RudderPlant(p.dynamics, timestep=p.model.opt.timestep, shaft_rpm=p.shaft_rpm)
    assert setup.plant.native == (integrator == "euler")
    s = scenario.settings
    return simulate(
        setup.plant,
        setup.controller,
        setup.reference,
        duration=s["duration"],
        control_period=s["control_period"],
        q0=setup.q0,
        nu0=setup.nu0,
        load=setup.load,
        seed=s["seed"],
    )


@pytest.mark.parametrize(
    "name, duration",
    [
        ("container-turning-circle", 400.0),  # turn
        ("container-zigzag-10-10", 400.0),  # zig-zag
        ("container-course-rough-sea", 300.0),  # current, wind (gusts) and waves, closed loop
        ("container-ilos-cross-current", 200.0),  # current, ILOS + Tytus chain at 0.01 s
    ],
)
def test_native_euler_equals_the_python_path_element_by_element(name, duration):
    ref, nat = (_scenario_log(name, duration, integrator) for integrator in ("python", "euler"))
    assert ref.state.shape == nat.state.shape
    assert_allclose(nat.state[:2], ref.state[:2], rtol=0, atol=1e-12)  # one control period: round-off
    scale = np.abs(ref.state).max(axis=0)
    assert_allclose(nat.state, ref.state, rtol=0, atol=1e-10 * max(scale.max(), 1.0))
    for k in range(ref.state.shape[1]):  # every column to ~1e-11 of its own size
        assert np.abs(nat.state[:, k] - ref.state[:, k]).max() <= 1e-10 * scale[k] + 1e-14, k
    assert_allclose(nat.command, ref.command, rtol=0, atol=1e-9)


def _run_held(dyn, integrator: str, h: float, duration: float, *, execute: float, delta0: float = 0.0):
    """Open-loop turn: rudder command 35 deg from ``execute`` [s], shaft 70 rpm.

    Returns the (n + 1, 8) states ``[q, nu]`` at every step and the (n, 2) machinery
    ``[delta, n]`` [rad, rpm] the hull saw over each step.
    """
    plant = _plant(dyn, integrator, h)
    plant.reset(np.zeros(4), [math.nan, 0, 0, 0, delta0, N_RPM])
    v, m, d = plant.vessel, plant.model, plant.data
    n = round(duration / h)
    mach, states = np.empty((n, 2)), np.empty((n + 1, 8))
    states[0] = np.r_[v.q, v.nu]
    for k in range(n):
        d.ctrl[:] = [RUDDER if k * h >= execute - 1e-9 else 0.0, N_RPM]
        mach[k] = v.machinery
        if integrator == "python":
            v.apply_loads()
        mujoco.mj_step(m, d)
        states[k + 1] = np.r_[v.q, v.nu]
    return states, mach


def _reference(dyn, z0, mach, h):
    """DOP853 of the hull equations (Python model functions) with the machinery held per step;
    steps with the same machinery are one solve."""

    def rhs(t, z, machinery):
        q, nu = z[:4], z[4:]
        return np.concatenate([dyn.qvel_from_nu(q, nu), dyn.nu_dot(q, nu, machinery)])

    out = np.empty((len(mach) + 1, 8))
    out[0] = z = np.asarray(z0, float)
    k = 0
    while k < len(mach):
        j = k
        while j + 1 < len(mach) and np.array_equal(mach[j + 1], mach[k]):
            j += 1
        ts = h * np.arange(k, j + 2)
        sol = solve_ivp(
            rhs, (ts[0], ts[-1]), z, method="DOP853", rtol=1e-12, atol=1e-10, t_eval=ts, args=(mach[k],)
        )
        assert sol.success
        out[k + 1 : j + 2] = sol.y[:, 1:].T
        z = sol.y[:, -1]
        k = j + 1
    return out


def _errors(states, ref):
    return np.hypot(*(states[:, :2] - ref[:, :2]).T).max(), np.abs(states[:, 2] - ref[:, 2]).max()


def test_rk4_meets_the_accuracy_target_over_a_600_s_turn():
    """Issue 11: within 5 cm of the fourth-order reference over a 600 s turn at the default 0.05 s
    (35 deg rudder at 50 s, 5 deg/s servo); Euler at the same step is tens of cm off."""
    dyn = ContainerShip(steering=steering_machine("imo_35"))
    errors = {}
    for integrator in ("rk4", "euler"):
        states, mach = _run_held(dyn, integrator, 0.05, 600.0, execute=50.0)
        ref = _reference(dyn, states[0], mach, 0.05)
        errors[integrator] = _errors(states, ref)
    print({k: (f"{p:.3g} m", f"{a:.3g} rad") for k, (p, a) in errors.items()})
    assert abs(ref[-1, 2]) > math.radians(300) and np.abs(ref[:, 3]).max() > math.radians(2)  # it turned, rolled
    pos, psi = errors["rk4"]
    assert pos < 0.05 and psi < 1e-5, errors
    assert errors["euler"][0] > 0.1  # the first-order path it replaces (0.64 m measured)


def test_rk4_convergence_order():
    """A steady 35 deg turn from a straight run (machinery constant): halving the step divides
    RK4's error by ~16."""
    dyn = ContainerShip(steering=steering_machine("imo_35"))
    errs = []
    for h in (0.5, 0.25, 0.125):
        states, mach = _run_held(dyn, "rk4", h, 300.0, execute=0.0, delta0=RUDDER)
        assert len(np.unique(mach, axis=0)) == 1
        errs.append(_errors(states, _reference(dyn, states[0], mach, h)))
    print(errs)
    for coarse, fine in zip(errs, errs[1:]):
        assert 16 * 0.8 < coarse[0] / fine[0] < 16 * 1.2, errs  # position
    assert 16 * 0.8 < errs[0][1] / errs[1][1] < 16 * 1.2, errs  # heading (then round-off)


def test_ideal_servo_and_model_range_on_the_native_path():
    """Ideal servo: the rudder is at the saturated command within the step, on both paths; a
    stopped shaft (outside the model) is reported as a SimulationError, not silently reset."""
    from mjship.core.vessel import SimulationError, check_warnings

    dyn = ContainerShip(steering=steering_machine("ideal"))
    out = []
    for integrator in ("python", "euler"):
        plant = _plant(dyn, integrator, 0.05)
        plant.reset(np.zeros(4), [math.nan, 0, 0, 0, 0.0, N_RPM])
        plant.data.ctrl[:] = [0.2, N_RPM]
        for _ in range(200):
            plant.vessel.step()
        out.append(plant.measured_state())
    assert out[1][8] == 0.2
    assert_allclose(out[1], out[0], rtol=1e-11, atol=1e-13)
    plant = _plant(dyn, "rk4", 0.05)
    plant.reset(np.zeros(4), [5.0, 0, 0, 0, 0.0, 0.0])
    mujoco.mj_step(plant.model, plant.data)
    with pytest.raises(SimulationError, match="diverged"):
        check_warnings(plant.data)
