"""The container ship's native hydrodynamics (``mjship.container_hull``) against the Python path and solve_ivp.

* With Euler, runs on the native path equal the Python reference path
  (:class:`~mjship.vessels.container.plant.RudderVessel`) element by element on
  a turn, a zig-zag and with current, wind and waves (the same semi-implicit
  step and machinery sequence, to round-off).
* With RK4 every stage sees the servo's and shaft's exact solution at its time
  (:mod:`mjship.vessels.container.native`); against a DOP853 ``solve_ivp`` of
  the whole model (hull, servo and shaft ODEs, commands held) the error falls
  ~16-fold when the step halves (fourth order) and is < 5 cm over a 600 s turn
  at the default step (issue 11); the machinery equals its ODE's solution.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import solve_ivp

from mjship import native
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


def _scenario_log(name: str, duration: float, integrator: str, step: float):
    scenario = load_scenario(name).with_changes("scenario", duration=duration, integrator="euler", timestep=step)
    setup = scenario.build()
    if integrator == "python":  # the reference implementation
        p = setup.plant
        setup.plant = RudderPlant(p.dynamics, timestep=p.model.opt.timestep, shaft_rpm=p.shaft_rpm)
    assert setup.plant.native == (integrator == "euler")
    return scenario.simulate(setup)


@pytest.mark.parametrize(
    "name, duration, step",  # each at its own Euler step (a scenario without one runs Euler at 0.005 s)
    [
        ("container-turning-circle", 400.0, 0.05),  # turn
        ("container-zigzag-10-10", 400.0, 0.05),  # zig-zag
        ("container-course-rough-sea", 300.0, 0.05),  # current, wind (gusts) and waves, closed loop
        ("container-ilos-cross-current", 200.0, 0.01),  # current, ILOS + Tytus chain at 0.01 s
    ],
)
def test_native_euler_equals_the_python_path_element_by_element(name, duration, step):
    ref, nat = (_scenario_log(name, duration, integrator, step) for integrator in ("python", "euler"))
    assert ref.state.shape == nat.state.shape
    assert_allclose(nat.state[:2], ref.state[:2], rtol=0, atol=1e-12)  # one control period: round-off
    scale = np.abs(ref.state).max(axis=0)
    assert_allclose(nat.state, ref.state, rtol=0, atol=1e-10 * max(scale.max(), 1.0))
    for k in range(ref.state.shape[1]):  # every column to ~1e-11 of its own size
        assert np.abs(nat.state[:, k] - ref.state[:, k]).max() <= 1e-10 * scale[k] + 1e-14, k
    assert_allclose(nat.command, ref.command, rtol=0, atol=1e-9)


def _run(dyn, integrator: str, h: float, duration: float, *, execute: float, delta0=0.0, n0=N_RPM, nc=N_RPM):
    """Open loop: rudder command 35 deg from ``execute`` [s], shaft command ``nc`` [rpm] throughout.

    Returns the (n + 1, 10) states ``[q, nu, delta, n]`` at every step.
    """
    plant = _plant(dyn, integrator, h)
    plant.reset(np.zeros(4), [math.nan, 0, 0, 0, delta0, n0])
    v, m, d = plant.vessel, plant.model, plant.data
    n = round(duration / h)
    states = np.empty((n + 1, 10))
    states[0] = plant.measured_state()
    for k in range(n):
        d.ctrl[:] = [RUDDER if k * h >= execute - 1e-9 else 0.0, nc]
        if integrator == "python":
            v.apply_loads()
        mujoco.mj_step(m, d)
        states[k + 1] = plant.measured_state()
    return states


def _reference(dyn, z0, h, duration, *, execute: float, nc=N_RPM):
    """DOP853 of the whole model -- hull, servo and shaft ODEs (ContainerShip.rhs, Python) -- with
    the commands held, restarted at the rudder command's switch; (n + 1, 10) at the step ends."""
    ts = h * np.arange(round(duration / h) + 1)
    pieces = [((0.0, execute), [0.0, nc]), ((execute, duration), [RUDDER, nc])] if execute > 0 else []
    pieces = pieces or [((0.0, duration), [RUDDER, nc])]
    out, z = [], np.asarray(z0, float)
    for k, ((t0, t1), command) in enumerate(pieces):
        sel = ts[((ts >= t0 - 1e-9) if k == 0 else (ts > t0 + 1e-9)) & (ts <= t1 + 1e-9)]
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
        assert sol.success
        out.append(sol.sol(sel).T)
        z = sol.y[:, -1]
    return np.vstack(out)


def _errors(states, ref):
    return np.hypot(*(states[:, :2] - ref[:, :2]).T).max(), np.abs(states[:, 2] - ref[:, 2]).max()


def test_rk4_meets_the_accuracy_target_over_a_600_s_turn():
    """Issue 11: within 5 cm of a fourth-order reference over a 600 s turn at the default 0.05 s
    (steady approach at 70 rpm, 35 deg rudder commanded at 50 s, 5 deg/s servo).  The reference
    integrates the servo and shaft ODEs too: RK4's stages see their exact solution.  Euler at the
    same step is tens of cm off (0.39 m measured)."""
    dyn = ContainerShip(steering=steering_machine("imo_35"))
    errors = {}
    for integrator in ("rk4", "euler"):
        states = _run(dyn, integrator, 0.05, 600.0, execute=50.0)
        ref = _reference(dyn, states[0], 0.05, 600.0, execute=50.0)
        errors[integrator] = _errors(states, ref)
        if integrator == "rk4":  # the machinery itself: the servo's ramp and approach, exactly
            assert np.abs(states[:, 8] - ref[:, 8]).max() < 1e-8  # 2e-9 rad at the ramp's end: the reference
    print({k: (f"{p:.3g} m", f"{a:.3g} rad") for k, (p, a) in errors.items()})
    assert abs(ref[-1, 2]) > math.radians(300) and np.abs(ref[:, 3]).max() > math.radians(2)  # it turned, rolled
    pos, psi = errors["rk4"]
    assert pos < 0.05 and psi < 1e-5, errors  # the target
    assert pos < 1e-5, errors  # fourth order leaves far less (2.6e-8 m measured)
    assert errors["euler"][0] > 0.1


@pytest.mark.parametrize(
    "n0, nc",
    [(N_RPM, N_RPM), (N_RPM, 110.0)],  # machinery constant; the shaft speeding up (the logistic law)
    ids=["steady-rudder", "shaft-up"],
)
def test_rk4_convergence_order(n0, nc):
    """A 35 deg turn from a straight run, rudder at 35 deg from the start: halving the step divides
    RK4's error against the reference by ~16."""
    dyn = ContainerShip(steering=steering_machine("imo_35"))
    errs = []
    for h in (0.5, 0.25, 0.125):
        states = _run(dyn, "rk4", h, 300.0, execute=0.0, delta0=RUDDER, n0=n0, nc=nc)
        errs.append(_errors(states, _reference(dyn, states[0], h, 300.0, execute=0.0, nc=nc)))
    print(errs)
    for coarse, fine in zip(errs, errs[1:]):
        assert 16 * 0.8 < coarse[0] / fine[0] < 16 * 1.2, errs  # position
    assert 16 * 0.8 < errs[0][1] / errs[1][1] < 16 * 1.2, errs  # heading (then round-off)


@pytest.mark.parametrize("n0, nc", [(70.0, 0.0), (12.0, 90.0)], ids=["shaft-stop", "shaft-start"])
def test_rk4_machinery_is_the_exact_solution_of_the_servo_and_shaft(n0, nc):
    """Across the shaft's switch speed (18 rpm, where its time constant changes law) and the servo's
    rate limit: the logged machinery equals DOP853 of SteeringMachine.rate and Shaft.rate."""
    dyn = ContainerShip(steering=steering_machine("paper_a_2.3"))
    h, duration = 0.05, 60.0
    states = _run(dyn, "rk4", h, duration, execute=5.0, n0=n0, nc=nc)
    ts = h * np.arange(len(states))

    def rhs(t, z):
        return [dyn.steering.rate(z[0], RUDDER if t >= 5.0 else 0.0), dyn.shaft.rate(z[1], nc)]

    sol = solve_ivp(rhs, (0, duration), [0.0, n0], method="DOP853", rtol=1e-12, atol=1e-12, t_eval=ts)
    assert (states[0, 9] - 18) * (states[-1, 9] - 18) < 0  # crossed the switch speed
    assert_allclose(states[:, 8], sol.y[0], rtol=0, atol=1e-9)
    assert_allclose(states[:, 9], sol.y[1], rtol=0, atol=1e-7)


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


def test_same_seed_same_run_bit_for_bit_on_the_native_path():
    scenario = load_scenario("container-course-rough-sea").with_changes("scenario", duration=100.0)
    (a, setup), (b, _) = scenario.run(), scenario.run()
    assert setup.plant.native and setup.plant.integrator == "rk4"
    assert np.array_equal(a.state, b.state) and np.array_equal(a.command, b.command)


def test_python_path_load_is_the_xfrc_applied_wrench_and_the_native_wrench_differs_by_the_machinery_reaction():
    """The Python reference path puts the hull's load in ``xfrc_applied`` (world wrench at the COM; the hull
    dofs' ``qfrc_applied`` stay zero) and MuJoCo's forward dynamics then returns the model's joint
    accelerations.  ``vessel.wrench()`` of the native path is the same wrench less the inertial reaction
    of the rudder's and propeller's joint accelerations on the hull, ``M[hull, machinery] qacc_machinery``,
    which only the Python path feeds through the hull (the plugin holds the machinery in its state):
    equal to round-off, and exactly equal when the machinery is at rest (command = state)."""
    dyn = ContainerShip(ContainerParams(), steering=steering_machine("paper_a_4.6"))
    py, nat = _plant(dyn, "python", 0.05), _plant(dyn, "euler", 0.05)
    v, m, d = py.vessel, py.model, py.data
    hull = np.arange(v.index.dof_slice.start, v.index.dof_slice.stop)
    machinery = [v.rudder_dof, v.propeller_dof]
    rng = np.random.default_rng(11)
    for moving in (True, False, True, False, True):
        q = np.r_[rng.uniform(-500, 500, 2), rng.uniform(-3, 3), rng.uniform(-0.2, 0.2)]
        nu = np.r_[rng.uniform(3, 9), rng.uniform(-1, 1), rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01)]
        mach = [rng.uniform(-0.6, 0.6), rng.uniform(40, 120)]
        env = rng.uniform(-1, 1, 4) * [1e5, 3e5, 1e6, 3e7]
        ctrl = rng.uniform(-1, 1, 2) * [0.6, 120] if moving else mach
        for plant in (py, nat):
            plant.reset(q, np.r_[nu, mach])
            plant.data.ctrl[:] = ctrl
        v.apply_loads(env)
        nat.vessel.apply_loads(env)
        assert not d.qfrc_applied[hull].any() and np.abs(d.xfrc_applied[v.body]).max() > 1e4
        wanted = d.qacc.copy()
        wrench_py, wrench_native = v.wrench(), nat.vessel.wrench()
        mujoco.mj_forward(m, d)  # the engine's own dynamics under that wrench
        assert_allclose(d.qacc, wanted, rtol=1e-9, atol=1e-9 * np.abs(wanted).max())
        qacc_machinery, reaction = np.zeros(m.nv), np.zeros(m.nv)
        qacc_machinery[machinery] = wanted[machinery]
        mujoco.mj_mulM(m, d, reaction, qacc_machinery)
        scale = np.abs(wrench_py).max()
        assert_allclose(wrench_py - wrench_native, v.wrench_from_qfrc(reaction[hull]), atol=1e-12 * scale)
        if not moving:
            assert_allclose(wrench_native, wrench_py, atol=1e-12 * scale)
        else:
            assert np.abs(reaction[hull]).max() > 0  # the case tested above is not the trivial one
