"""Ocean current through the relative velocity: against Fossen's form, closed forms and solve_ivp."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from mjship.controllers import CommandSchedule
from mjship.core.dynamics import VesselDynamics
from mjship.core.simulate import Plant, model_path, simulate
from mjship.environment import Current
from mjship.environment.loads import Calm, ConstantLoad, SumOfLoads
from mjship.vessels.cybership.dynamics import PlanarShip
from mjship.vessels.cybership.params import LEFEBER, PAPER_B

SCENE = model_path("cybership/scene.xml")


def _plant(params=PAPER_B, dt=0.005):
    return Plant(SCENE, PlanarShip(params), timestep=dt)


def _unpowered(duration):
    return CommandSchedule([0.0], [[0.0, 0.0]], period=0.1)


def test_relative_velocity_form_equals_fossen_form_with_mjcf_rigid_body():
    """nu_dot with a current equals M^-1 of Fossen's M_RB/M_A split, M_RB from the MJCF body."""
    plant = _plant(LEFEBER)
    m = float(plant.model.body_mass[1])  # 17.6 kg (MJCF)
    iz = float(plant.model.body_inertia[1, 2])  # yaw inertia (MJCF)
    p = LEFEBER
    a11, a22, a33 = p.m11 - m, p.m22 - m, p.m33 - iz
    rng = np.random.default_rng(3)
    for _ in range(50):
        q = rng.uniform(-3, 3, 3)
        nu = rng.normal(0, 0.3, 3)
        tau = rng.normal(0, 1, 3) * [1, 0, 1]
        env = rng.normal(0, 0.5, 3)
        vc = rng.normal(0, 0.2, 2)  # world-frame current
        c, s = math.cos(q[2]), math.sin(q[2])
        uc, vcb = c * vc[0] + s * vc[1], -s * vc[0] + c * vc[1]
        u, v, r = nu
        ur, vr = u - uc, v - vcb
        # Fossen: M_RB nu_dot + C_RB(nu) nu + M_A nu_r_dot + C_A(nu_r) nu_r + D nu_r = tau,
        # nu_r_dot = nu_dot - nu_c_dot, nu_c_dot = [r v_c, -r u_c, 0] (constant world current).
        m_rb, m_a = np.diag([m, m, iz]), np.diag([a11, a22, a33])
        c_rb = np.array([-m * v * r, m * u * r, 0.0])
        c_a = np.array([-a22 * vr * r, a11 * ur * r, (a22 - a11) * ur * vr])
        d = np.array([p.d11 * ur, p.d22 * vr, p.d33 * r])
        nu_c_dot = np.array([r * vcb, -r * uc, 0.0])
        expected = np.linalg.solve(m_rb + m_a, tau + env - c_rb - c_a - d + m_a @ nu_c_dot)
        got = plant.dynamics.nu_dot(q, nu, tau, env, nu_c=plant.dynamics.current_in_body(q, vc))
        np.testing.assert_allclose(got, expected, rtol=1e-12, atol=1e-14)


def test_unpowered_vessel_reaches_the_current_speed_closed_form():
    """Current along the hull's x axis: m11 u_r' = -d11 u_r, so u(t) = V (1 - exp(-d11 t / m11))."""
    speed = 0.05
    plant = _plant(dt=0.001)
    duration = 60.0  # 12.6 time constants m11/d11
    log = simulate(
        plant,
        _unpowered(duration),
        None,
        duration=duration,
        control_period=0.1,
        q0=[0, 0, 0],
        nu0=[0, 0, 0],
        load=Current(speed=speed, direction=0.0),
    )
    p = PAPER_B
    expected = speed * (1.0 - np.exp(-p.d11 * log.t / p.m11))
    # MuJoCo's semi-implicit Euler is first order: error ~ dt * max|u_dot| = 1e-3 * 0.0105.
    np.testing.assert_allclose(log.column("u"), expected, atol=2e-5)
    assert abs(log.column("u")[-1] - speed) < 1e-4 * speed
    np.testing.assert_allclose(log.column("v"), 0.0, atol=1e-12)


def _independent_drift_rhs(params, current):
    """The classical relative-velocity ODE on [x, y, psi, u_r, v_r, r] (paper B eq. 1 on nu_r)."""
    p = params

    def rhs(t, z):
        x, y, psi, ur, vr, r = z
        c, s = math.cos(psi), math.sin(psi)
        return [
            c * ur - s * vr + current[0],
            s * ur + c * vr + current[1],
            r,
            (p.m22 * vr * r - p.d11 * ur) / p.m11,
            (-p.m11 * ur * r - p.d22 * vr) / p.m22,
            ((p.m11 - p.m22) * ur * vr - p.d33 * r) / p.m33,
        ]

    return rhs


@pytest.mark.slow
@pytest.mark.parametrize("params", [PAPER_B, LEFEBER], ids=["paper_b", "lefeber"])
def test_oblique_current_drift_matches_solve_ivp(params):
    """An oblique current also turns the hull (Munk moment); the ship ends up moving with the water."""
    speed, direction = 0.04, math.radians(130.0)
    current = (speed * math.cos(direction), speed * math.sin(direction))
    duration = 300.0  # > 8 sway time constants m22/d22 of paper B's set
    plant = _plant(params, dt=0.005)
    log = simulate(
        plant,
        _unpowered(duration),
        None,
        duration=duration,
        control_period=0.1,
        q0=[1.0, -2.0, 0.3],
        nu0=[0.02, 0.0, 0.0],
        load=Current(speed=speed, direction=direction),
    )
    c, s = math.cos(0.3), math.sin(0.3)
    uc0, vc0 = c * current[0] + s * current[1], -s * current[0] + c * current[1]
    ref = solve_ivp(
        _independent_drift_rhs(params, current),
        (0, duration),
        [1.0, -2.0, 0.3, 0.02 - uc0, -vc0, 0.0],
        t_eval=log.t,
        rtol=1e-10,
        atol=1e-12,
    )
    np.testing.assert_allclose(log.column("x"), ref.y[0], atol=2e-3)
    np.testing.assert_allclose(log.column("y"), ref.y[1], atol=2e-3)
    np.testing.assert_allclose(log.column("psi"), ref.y[2], atol=5e-3)
    # Velocity over ground at the end = the current (the relative velocity has decayed).
    psi, u, v = log.column("psi")[-1], log.column("u")[-1], log.column("v")[-1]
    ground = (math.cos(psi) * u - math.sin(psi) * v, math.sin(psi) * u + math.cos(psi) * v)
    np.testing.assert_allclose(ground, current, atol=1e-3 * speed)


def test_zero_current_is_bit_identical_to_calm_water():
    plant_a, plant_b = _plant(), _plant()
    kw = dict(duration=10.0, control_period=0.1, q0=[0, 0, 0.2], nu0=[0.1, 0.0, 0.01])
    sched = CommandSchedule([0.0, 4.0], [[0.5, 0.1], [0.2, -0.3]], period=0.1)
    calm = simulate(plant_a, sched, None, load=ConstantLoad([0.1, 0.05, 0.01]), **kw)
    still = simulate(plant_b, sched, None, load=SumOfLoads([ConstantLoad([0.1, 0.05, 0.01]), Current(speed=0.0)]), **kw)
    assert np.array_equal(calm.state, still.state)


def test_gauss_markov_current_statistics_and_determinism():
    """Stationary std and the autocorrelation exp(-tau/T) of the sampled Gauss-Markov speed."""
    cur = Current(speed=0.5, direction=0.0, speed_std=0.05, time_constant=20.0, sample_period=1.0)
    duration = 200_000.0
    cur.reset(np.random.default_rng(11), duration)
    x = np.asarray(cur._vx) - 0.5
    # 10^4 correlation times: the sample std has relative standard error ~ sqrt(T / duration) = 1 %.
    assert abs(x.std() / 0.05 - 1.0) < 0.04
    lag = 20
    rho = np.corrcoef(x[:-lag], x[lag:])[0, 1]
    assert abs(rho - math.exp(-1.0)) < 0.03
    other = Current(speed=0.5, direction=0.0, speed_std=0.05, time_constant=20.0, sample_period=1.0)
    other.reset(np.random.default_rng(11), duration)
    assert other._vx == cur._vx
    # Linear interpolation between samples.
    assert cur.current(2.5, None)[0] == pytest.approx(0.5 * (cur._vx[2] + cur._vx[3]))


def test_current_needs_a_model_that_supports_it():
    class NoCurrent(PlanarShip):
        supports_current = False

    plant = Plant(SCENE, NoCurrent(PAPER_B), timestep=0.005)
    with pytest.raises(ValueError, match="does not model ocean currents"):
        simulate(
            plant,
            _unpowered(1.0),
            None,
            duration=1.0,
            control_period=0.1,
            q0=[0, 0, 0],
            nu0=[0, 0, 0],
            load=Current(speed=0.1),
        )
    assert not VesselDynamics.supports_current
    assert Calm().current(0.0, None) is None


def test_rhs_with_current_matches_mujoco_one_step():
    """VesselDynamics.rhs (the solve_ivp reference) takes the same current as the MuJoCo hull."""
    dyn = PlanarShip(PAPER_B)
    z = np.array([0.5, 0.2, 0.7, 0.1, -0.02, 0.03])
    out = dyn.rhs(0.0, z, lambda t: [0.3, -0.1], None, lambda t, q: (0.03, -0.02))
    qacc = dyn.qacc_from_state(z[:3], dyn.qvel_from_nu(z[:3], z[3:]), [0.3, -0.1], None, (0.03, -0.02))
    nu_dot = out[3:]
    np.testing.assert_allclose(dyn.qacc_from_nu_dot(z[:3], z[3:], nu_dot), qacc, rtol=1e-12)
