"""The CyberShip with a bow tunnel thruster (models_xml/cybership/scene_dp.xml, PlanarShipDP) and its
dynamic positioning on the suite's station_keep with the load from any side."""

import math

import mujoco
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from mjship.controllers import CommandSchedule
from mjship.controllers.dynamic_positioning import DynamicPositioning
from mjship.core.simulate import Plant, load_model, model_path, simulate
from mjship.vessels.cybership.dynamics import BOW_THRUSTER, PlanarShip, PlanarShipDP
from mjship.vessels.cybership.params import LEFEBER, PAPER_B

SCENE_DP = model_path("cybership/scene_dp.xml")


def test_the_mjcf_thruster_is_the_python_one_and_acts_as_a_sway_force_at_its_lever():
    model = load_model(SCENE_DP, plugin=False)  # the actuator alone, without the hull's hydrodynamics
    a = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, "bow_thruster")
    np.testing.assert_array_equal(model.actuator_gear[a], [0, 1, 0, 0, 0, BOW_THRUSTER["lever"]])
    np.testing.assert_array_equal(model.actuator_ctrlrange[a], [-BOW_THRUSTER["limit"], BOW_THRUSTER["limit"]])
    data = mujoco.MjData(model)
    for psi, f in ((0.0, 0.3), (0.7, -0.2), (-2.5, 0.5)):
        data.qpos[:] = [1.0, -2.0, psi]
        data.ctrl[:] = [0.0, 0.0, f]
        mujoco.mj_forward(model, data)
        # world-frame sway force R(psi) [0, F] and the moment lever * F on the yaw hinge
        np.testing.assert_allclose(
            data.qfrc_actuator, [-f * math.sin(psi), f * math.cos(psi), BOW_THRUSTER["lever"] * f], atol=1e-15
        )


def test_dp_dynamics_equal_paper_b_with_the_thruster_in_tau():
    ship, dp = PlanarShip(LEFEBER), PlanarShipDP(LEFEBER)
    rng = np.random.default_rng(4)
    lever = BOW_THRUSTER["lever"]
    for _ in range(20):
        q, qvel, env = rng.normal(size=3), rng.normal(0, 0.2, 3), rng.normal(0, 0.3, 3)
        tu, tr, f = rng.uniform(-1, 1, 3)
        tau = dp.tau_from_actuators([tu, tr, f], q, None)
        np.testing.assert_allclose(tau, [tu, f, tr + lever * f], rtol=1e-15)
        nu = ship.nu_from_qvel(q, qvel)
        expected = [
            (LEFEBER.m22 * nu[1] * nu[2] - LEFEBER.d11 * nu[0] + tu + env[0]) / LEFEBER.m11,
            (-LEFEBER.m11 * nu[0] * nu[2] - LEFEBER.d22 * nu[1] + f + env[1]) / LEFEBER.m22,
            ((LEFEBER.m11 - LEFEBER.m22) * nu[0] * nu[1] - LEFEBER.d33 * nu[2] + tr + lever * f + env[2]) / LEFEBER.m33,
        ]
        np.testing.assert_allclose(dp.nu_dot(q, nu, tau, env), expected, rtol=1e-12, atol=1e-15)
        np.testing.assert_allclose(
            dp.qacc_from_state(q, qvel, [tu, tr, f], env),
            ship.qacc_from_nu_dot(q, nu, expected),
            rtol=1e-12,
            atol=1e-15,
        )


def test_open_loop_run_in_mujoco_matches_solve_ivp():
    """Constant surge thrust, yaw moment and bow thrust from rest: the MuJoCo run (Python coupling,
    semi-implicit Euler at 1 ms) against scipy's DOP853 on the closed-form equations."""
    p, lever = PAPER_B, BOW_THRUSTER["lever"]
    cmd = [0.6, -0.2, 0.4]
    plant = Plant(SCENE_DP, PlanarShipDP(p), timestep=0.001)
    log = simulate(
        plant,
        CommandSchedule([0.0], [cmd], period=0.1),
        None,
        duration=30.0,
        control_period=0.1,
        q0=[0.0, 0.0, 0.3],
        nu0=[0.0, 0.0, 0.0],
    )

    def rhs(t, z):
        x, y, psi, u, v, r = z
        tu, tr, f = cmd
        return [
            u * math.cos(psi) - v * math.sin(psi),
            u * math.sin(psi) + v * math.cos(psi),
            r,
            (p.m22 * v * r - p.d11 * u + tu) / p.m11,
            (-p.m11 * u * r - p.d22 * v + f) / p.m22,
            ((p.m11 - p.m22) * u * v - p.d33 * r + tr + lever * f) / p.m33,
        ]

    ref = solve_ivp(
        rhs, (0.0, 30.0), [0.0, 0.0, 0.3, 0.0, 0.0, 0.0], t_eval=log.t, rtol=1e-11, atol=1e-13, method="DOP853"
    )
    got = np.column_stack([log.column(c) for c in ("x", "y", "psi", "u", "v", "r")])
    assert np.max(np.abs(got[:, :2] - ref.y[:2].T)) < 5e-3  # first order at 1 ms over 30 s
    assert np.max(np.abs(got[:, 2] - ref.y[2])) < 5e-3
    assert np.max(np.hypot(ref.y[0], ref.y[1])) > 1.0  # it went somewhere: the check is not vacuous
    assert plant.use_integrator("auto") == "euler"  # no native model of the thruster: the Python path


def _dp(**kw):
    p = PAPER_B
    args = dict(
        period=0.1, m11=p.m11, m22=p.m22, m33=p.m33, d11=p.d11, d22=p.d22, d33=p.d33,
        lever=BOW_THRUSTER["lever"], thrust_limit=1.0, moment_limit=1.0, bow_limit=BOW_THRUSTER["limit"],
    )  # fmt: skip
    return DynamicPositioning(**{**args, **kw})


def test_equilibrium_allocates_the_estimated_load():
    """At the target pose at rest, with the load estimated: the thrusters balance it, the bow
    thruster's moment taken off the yaw moment."""
    psi = 0.9
    k = _dp(heading=psi)
    k.load, k.moment = [0.1, -0.15], 0.02  # world frame [N], [N m]
    tu, tr, f = k(0.0, [0.0, 0.0, psi, 0.0, 0.0, 0.0])
    c, s = math.cos(psi), math.sin(psi)
    assert tu == pytest.approx(c * 0.1 - s * 0.15, rel=1e-12)
    assert f == pytest.approx(-s * 0.1 - c * 0.15, rel=1e-12)
    assert tr == pytest.approx(0.02 - BOW_THRUSTER["lever"] * f, rel=1e-12)


def test_integral_estimates_a_side_load_on_the_rigid_model():
    """The linear hull model (no Coriolis), heading held by the loop, pushed abeam by 0.2 N and a
    0.05 N m moment: the estimates converge to the load and the pose to the target."""
    p, lever = PAPER_B, BOW_THRUSTER["lever"]
    k = _dp(heading=0.0)
    z = np.array([0.3, -0.2, 0.1, 0.0, 0.0, 0.0])
    load = np.array([0.0, 0.2, 0.05])  # world = body at psi ~ 0 (checked below)
    for _ in range(8000):
        tu, tr, f = k(0.0, z)
        x, y, psi, u, v, r = z
        c, s = math.cos(psi), math.sin(psi)
        lb = [c * load[0] + s * load[1], -s * load[0] + c * load[1], load[2]]
        acc = [
            (tu + lb[0] - p.d11 * u) / p.m11,
            (f + lb[1] - p.d22 * v) / p.m22,
            (tr + lever * f + lb[2] - p.d33 * r) / p.m33,
        ]
        z = z + 0.1 * np.array([u * c - v * s, u * s + v * c, r, *acc])  # Euler, the control period
    assert abs(z[2]) < 1e-6 and np.hypot(z[0], z[1]) < 1e-6
    assert k.load == pytest.approx([-load[0], -load[1]], abs=1e-6)
    assert k.moment == pytest.approx(-load[2], abs=1e-6)


def _held(seeds):
    from mjship.vessels.cybership.station_keeping import DP_TASK, station_keep_runs

    return station_keep_runs(seeds, "dp", task_kwargs=DP_TASK)[2]


def test_dp_holds_station_with_the_load_from_a_few_sides():
    assert all(_held(range(3)))


@pytest.mark.slow
def test_dp_holds_station_from_95_percent_of_40_random_starts_and_sides():
    """Issue 14's station-keeping target on the DP configuration: reward > 0.9 at every step after
    60 s from >= 95 % of the starts (seeds 0-39), the load from a random side each time."""
    held = _held(range(40))
    assert np.mean(held) >= 0.95, [i for i, h in enumerate(held) if not h]


def test_the_head_load_is_the_default_and_the_bow_thruster_changes_no_draw():
    """load_angle = 0 (the default) keeps the load dead ahead of the target and draws nothing more;
    the DP hull adds an action and starts from the same pose."""
    from mjship import suite

    env = suite.load("cybership", "station_keep", task_kwargs={"random": 5})
    ts = env.reset()
    psi_t = env.task._psi_target
    np.testing.assert_allclose(env.task.load.force[:2], [-0.2 * math.cos(psi_t), -0.2 * math.sin(psi_t)], atol=1e-15)
    assert ts.observation is not None and env.action_spec().shape == (2,)
    dp = suite.load("cybership", "station_keep", task_kwargs={"random": 5, "bow_thruster": True})
    dp.reset()
    assert dp.action_spec().shape == (3,)
    assert dp.task._psi_target == psi_t  # same draws
    np.testing.assert_array_equal(dp.physics.data.qpos, env.physics.data.qpos)
