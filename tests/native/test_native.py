"""The native (in-engine) hydrodynamics against the Python reference path and an independent ODE solve.

* The plugin's MuJoCo acceleration equals :meth:`PlanarShip.qacc_from_state`
  (the equations as written in Python) to round-off, with control, environment
  wrench and current.
* With Euler, a closed-loop run on the native path equals the Python reference
  path element by element (the same semi-implicit Euler, to round-off).
* The Python reference path writes its load to ``xfrc_applied`` only, and
  :meth:`Vessel.wrench` gives the same world wrench on both paths.
* With RK4, the error against ``solve_ivp`` (DOP853, tight tolerances) with the
  logged actuator forces held per control period falls 16-fold when the step
  halves (fourth order), Euler's 2-fold (first order), and meets the accuracy
  target of issue 11 at the default step.
"""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import solve_ivp

from mjship import native
from mjship.core.simulate import Plant, model_path, simulate
from mjship.environment.loads import ConstantLoad
from mjship.scenario.scenario import load_scenario
from mjship.vessels.cybership.dynamics import PlanarShip
from mjship.vessels.cybership.params import parameter_set

pytestmark = pytest.mark.skipif(
    not native.available(quiet=True), reason=f"native hydrodynamics unavailable: {native.why_unavailable()}"
)

SCENE = model_path("cybership/scene.xml")


def _params(**quadratic):
    return dataclasses.replace(parameter_set("paper_b", scale=1.15), **quadratic)


def _plant(params, integrator: str, *, timestep: float = 0.005) -> Plant:
    plant = Plant(SCENE, PlanarShip(params), timestep=timestep)
    if integrator != "python":
        assert plant.use_integrator(integrator) == integrator and plant.native
    return plant


def test_plugin_acceleration_equals_the_model():
    """MuJoCo's qacc with the plugin is PlanarShip's qacc* for random states, inputs, loads, currents."""
    params = _params(d11q=1.3, d22q=2.1, d33q=0.4)
    dyn = PlanarShip(params)
    plant = _plant(params, "rk4")
    m, d, vessel = plant.model, plant.data, plant.vessel
    rng = np.random.default_rng(1)
    for _ in range(20):
        q, nu = rng.uniform(-3, 3, 3), rng.uniform(-0.5, 0.5, 3)
        force = rng.uniform(-1.5, 1.5, 2)  # beyond ctrlrange: clamped as MuJoCo does
        tau_env, current = rng.uniform(-0.3, 0.3, 3), rng.uniform(-0.1, 0.1, 2)
        vessel.set_state(q, nu)
        d.ctrl[:] = force
        vessel.apply_loads(tau_env, current)
        mujoco.mj_forward(m, d)
        expected = dyn.qacc_from_state(q, d.qvel, np.clip(force, -1, 1), tau_env, current)
        assert_allclose(d.qacc, expected, rtol=0, atol=1e-13)


def test_python_path_writes_only_xfrc_applied_and_wrenches_agree():
    params = _params(d22q=1.0)
    ref, nat = _plant(params, "python"), _plant(params, "euler")
    q, nu = [0.4, -1.2, 2.3], [0.21, -0.05, 0.13]
    tau_env, current = [0.05, -0.02, 0.01], [0.03, -0.04]
    for plant in (ref, nat):
        plant.reset(q, nu)
        plant.data.ctrl[:] = [0.7, -0.3]
        plant.vessel.apply_loads(tau_env, current)
    assert not ref.data.qfrc_applied.any() and ref.data.xfrc_applied[ref.vessel.body].any()
    assert_allclose(nat.vessel.wrench(), ref.vessel.wrench(), rtol=0, atol=1e-14)
    # the wrench is at the COM, world frame: a vertical moment and a horizontal force only
    w = ref.vessel.wrench()
    assert w[2] == w[3] == w[4] == 0.0
    mujoco.mj_forward(ref.model, ref.data)
    assert_allclose(ref.data.qacc, nat.data.qacc, rtol=0, atol=1e-14)


# The sea state's loads go body -> world wrench -> body on the native path: one rounding per step.
# In this sea C2 saturates from ~30 s on (commands of tens of N before the limits) and the
# directionally unstable hull amplifies those roundings (2e-10 rad by 60 s): 20 s is compared.
@pytest.mark.parametrize(
    "name, load, duration",
    [
        ("paper-b-4.3-sinusoid", None, 60.0),
        ("paper-b-4.4-circle-5.5", "scenario", 60.0),
        ("eight", ConstantLoad([0.02, -0.01, 0.005], frame="world"), 60.0),
        ("cybership-eight-moderate-sea", "scenario", 20.0),
    ],
)
def test_native_euler_equals_the_python_path_element_by_element(name, load, duration):
    scenario = load_scenario(name).with_changes("scenario", duration=duration, timestep=0.005)  # the Python plant's
    logs = []
    for integrator in ("python", "euler"):
        setup = scenario.with_changes("scenario", integrator="euler").build()
        if integrator == "python":  # the reference implementation, as mjship.vessel documents it
            setup.plant = Plant(SCENE, setup.plant.dynamics, timestep=0.005)
        assert setup.plant.native == (integrator == "euler")
        s = scenario.settings
        logs.append(
            simulate(
                setup.plant,
                setup.controller,
                setup.reference,
                duration=s["duration"],
                control_period=s["control_period"],
                q0=setup.q0,
                nu0=setup.nu0,
                load=setup.load if load == "scenario" else load,
                seed=s["seed"],
            )
        )
    ref, nat = logs
    assert_allclose(nat.state[:2], ref.state[:2], rtol=0, atol=1e-15)  # one control period: round-off
    assert_allclose(nat.state, ref.state, rtol=0, atol=1e-10)
    # The commands differ only through the states: paper B's law takes a position error to a speed
    # command ((1 + k) / Ts), that to the next speed ((1 + k)) and that to a force (m / Ts), so a state
    # difference reaches the command at most m (1 + k)^2 / Ts^2 times larger (6.7e3 N/m on these
    # runs), plus the command's own rounding. A fixed atol is no bound: C2's 21 N in the sea
    # differed by 1.05e-10 N on one numpy and less on another.
    ctrl = setup.controller
    gain = max(ctrl.params.m11, ctrl.params.m33) * (1 + float(np.max(ctrl.k))) ** 2 / ctrl.period**2
    eps = np.finfo(float).eps
    bound = gain * np.abs(nat.state - ref.state).max() + 4 * eps * np.abs(ref.command).max()
    assert np.abs(nat.command - ref.command).max() <= bound


def _replay(plant: Plant, q0, nu0, forces, period: float) -> tuple[np.ndarray, np.ndarray]:
    """(n+1, 6) states of ``plant`` driven open loop by ``forces`` held per period, and solve_ivp's."""
    dyn, m, d = plant.dynamics, plant.model, plant.data
    n_sub = round(period / m.opt.timestep)
    plant.reset(q0, nu0)
    mine, exact = [plant.measured_state()], [np.concatenate([q0, nu0])]
    z = exact[0]
    for k, force in enumerate(forces):
        d.ctrl[:] = force
        for _ in range(n_sub):
            plant.vessel.apply_loads()
            mujoco.mj_step(m, d)
        mine.append(plant.measured_state())
        sol = solve_ivp(
            dyn.rhs,
            (k * period, (k + 1) * period),
            z,
            method="DOP853",
            rtol=1e-13,
            atol=1e-14,
            args=(lambda t, f=force: f,),
        )
        z = sol.y[:, -1]
        exact.append(z)
    return np.asarray(mine), np.asarray(exact)


def _replay_error(plant, q0, nu0, forces, period):
    mine, exact = _replay(plant, q0, nu0, forces, period)
    return mine - exact


@pytest.fixture(scope="module")
def sinusoid_log():
    """120 s of paper B 4.3 (plant +15 %) on the default path (RK4, native) at issue 11's 5 ms (the
    replays below step at it; the file's own step is issue 20's, tests/scenario/test_default_steps.py), logged."""
    scenario = load_scenario("paper-b-4.3-sinusoid").with_changes("scenario", duration=120.0, timestep=0.005)
    setup = scenario.build()
    assert setup.plant.integrator == "rk4" and setup.plant.native
    return scenario.simulate(setup), setup  # the scenario's own run (its seed, 0, is simulate's default)


def _errors(err):
    return np.hypot(err[:, 0], err[:, 1]).max(), np.abs(err[:, 2]).max()


def test_rk4_meets_the_accuracy_target_at_the_default_step(sinusoid_log):
    """Issue 11: < 1 mm and < 1e-4 rad over 120 s at 5 ms against solve_ivp with the logged forces."""
    log, setup = sinusoid_log
    plant = _plant(setup.plant.dynamics.params, "rk4")
    mine, exact = _replay(plant, log.state[0, :3], log.state[0, 3:], log.applied[:-1], 0.1)
    # the open-loop replay is the closed-loop run (same forces, same steps, same engine)
    assert_allclose(mine, log.state, rtol=0, atol=1e-12)
    pos, psi = _errors(log.state - exact)
    print(f"RK4 at 5 ms over 120 s: position {pos:.3g} m, heading {psi:.3g} rad")
    assert pos < 1e-3 and psi < 1e-4, (pos, psi)


@pytest.mark.parametrize("integrator, order", [("rk4", 4), ("euler", 1)])
def test_convergence_order(sinusoid_log, integrator, order):
    """Halving the step divides the error by 2**order (16 for RK4, 2 for Euler)."""
    log, setup = sinusoid_log
    n = 300  # 30 s: long enough for the error to build, short enough for the test budget
    results = []
    for dt in (0.02, 0.01):  # RK4 stays well above the reference solve's tolerance
        plant = _plant(setup.plant.dynamics.params, integrator, timestep=dt)
        results.append(_errors(_replay_error(plant, log.state[0, :3], log.state[0, 3:], log.applied[:n], 0.1)))
    for coarse, fine in zip(*results):
        ratio = coarse / fine
        print(f"{integrator}: errors at 20 ms / 10 ms {coarse:.3g} / {fine:.3g}, ratio {ratio:.2f}")
        assert 2**order * 0.8 < ratio < 2**order * 1.2, (integrator, results, ratio)


def test_engine_batch_runs_the_plugin_as_single_simulations():
    """mujoco.batch.Batch (C plugins only) steps plugin hulls exactly as mj_step does one by one."""
    pytest.importorskip("mujoco.batch", reason="mujoco.batch is new in MuJoCo 4")

    params = _params(d33q=0.3)
    plant = _plant(params, "rk4")
    rng = np.random.default_rng(5)
    qvel, ctrl = rng.uniform(-0.2, 0.2, (6, 3)), rng.uniform(-1, 1, (6, 2))
    batch = mujoco.batch.Batch(plant.model, 6, nthread=2, persistent=True)
    batch.bind("qvel")[:], batch.bind("ctrl")[:] = qvel, ctrl
    batch.step(nstep=50)
    for i in range(6):
        d = mujoco.MjData(plant.model)
        d.qvel[:], d.ctrl[:] = qvel[i], ctrl[i]
        mujoco.mj_step(plant.model, d, 50)
        assert np.array_equal(batch.bind("qpos")[i], d.qpos) and np.array_equal(batch.bind("qvel")[i], d.qvel)


def test_vessels_without_a_native_model_keep_euler_and_refuse_rk4():
    from mjship.core.schema import ScenarioError

    scenario = load_scenario("paper-a-fig7")  # paper A's linear plant: no native model
    setup = scenario.build()
    assert not setup.plant.native and setup.plant.integrator == "euler"
    assert setup.plant.model.opt.integrator == mujoco.mjtIntegrator.mjINT_EULER
    with pytest.raises(ScenarioError, match=r"\[scenario\]\.integrator: .*rk4"):
        scenario.with_changes("scenario", integrator="rk4").build()


def test_scenes_where_nothing_collides_run_without_collision_detection():
    plant = _plant(_params(), "rk4")
    assert plant.model.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_CONTACT
    assert (
        Plant(SCENE, PlanarShip(_params()), timestep=0.005).model.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_CONTACT
    )


def test_the_plugin_owns_the_hull_dofs_passive_force():
    """MJCF joint damping or stiffness on the hull does not change the model's acceleration:
    the plugin runs after MuJoCo's own passive terms and sets the hull dofs' total."""
    dyn = PlanarShip(_params())
    plant = _plant(_params(), "rk4")
    m, d = plant.model, plant.data
    m.dof_damping[:], m.jnt_stiffness[2] = 5.0, 3.0
    plant.vessel.set_state([0.3, 0.2, 0.5], [0.1, 0.05, 0.02])
    d.ctrl[:] = [0.4, -0.1]
    mujoco.mj_forward(m, d)
    assert d.qfrc_damper.any() and d.qfrc_spring.any()
    assert_allclose(d.qacc, dyn.qacc_from_state(d.qpos, d.qvel, [0.4, -0.1]), rtol=0, atol=1e-15)


def test_same_seed_same_run_bit_for_bit_on_the_native_path():
    scenario = load_scenario("cybership-eight-moderate-sea").with_changes("scenario", duration=20.0)
    (a, setup), (b, _) = scenario.run(), scenario.run()
    assert setup.plant.native and setup.plant.integrator == "rk4"
    assert np.array_equal(a.state, b.state) and np.array_equal(a.command, b.command)


@pytest.mark.parametrize("bad", [[float("nan"), 0.0], [float("inf"), float("-inf")]])
def test_non_finite_command_is_reported_on_the_float_path(bad):
    from mjship.core.vessel import SimulationError

    class Bad:
        period = 0.1

        def reset(self):
            pass

        def __call__(self, t, state, reference):
            assert type(state) is list  # the native single-vessel loop hands plain floats
            return np.array(bad) if t >= 0.2 else np.zeros(2)

    plant = _plant(_params(), "rk4")
    with pytest.raises(SimulationError, match="non-finite command"):
        simulate(plant, Bad(), None, duration=1.0, control_period=0.1, q0=[0, 0, 0], nu0=[0, 0, 0])


def test_rk4_blow_up_is_exit_3_with_one_line(tmp_path, capsys):
    """RK4's stability bound in yaw is dt d33/m33 < 2.79 (2.4 per second here): a 2.5 s step diverges,
    inside one mj_step(nstep) call; the warning counter still reports it."""
    from mjship.cli import main

    out = tmp_path / "out"
    code = main(
        [
            "run",
            "open-loop-turn",
            "--out",
            str(out),
            "--set",
            "scenario.control_period=2.5",
            "--set",
            "scenario.timestep=2.5",
            "--set",
            "scenario.integrator=rk4",
        ]
    )
    err = capsys.readouterr().err.strip()
    assert code == 3 and "diverged" in err and len(err.splitlines()) == 1
    assert not out.exists()
