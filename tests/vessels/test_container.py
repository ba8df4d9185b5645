"""The container ship and the linear plants in MuJoCo against independent solutions."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.linalg import expm
from scipy.optimize import brentq
from scipy.signal import ss2tf

from mjship.controllers.manoeuvre import RudderStep
from mjship.core.simulate import model_path, simulate
from mjship.vessels.container.dynamics import ContainerShip, LinearShip, linear_model_in_mjship_frame
from mjship.vessels.container.params import ContainerParams, Shaft, SteeringMachine, steering_machine
from mjship.vessels.container.plant import RudderPlant
from mjship.vessels.linear import models as linear_models

RUDDER = math.radians(35.0)
EXECUTE = 50.0
N_RPM = 70.0


def container_run(timestep: float, duration: float, *, steering="imo_35", rudder=RUDDER):
    dyn = ContainerShip(steering=steering_machine(steering))
    plant = RudderPlant(dyn, timestep=timestep, shaft_rpm=N_RPM)
    ctl = RudderStep(rudder=rudder, at=EXECUTE, hold=[N_RPM], period=0.5)
    log = simulate(
        plant, ctl, None, duration=duration, control_period=0.5, q0=np.zeros(4), nu0=[math.nan, 0, 0, 0, 0, N_RPM]
    )
    return dyn, plant, log


def reference_solution(dyn, z0, command_pieces, t_eval):
    """Tight DOP853 solution of the same ODE, restarted at every command switch."""
    out, z = [], np.asarray(z0, float)
    for k, ((t0, t1), command) in enumerate(command_pieces):
        ts = t_eval[((t_eval >= t0) if k == 0 else (t_eval > t0)) & (t_eval <= t1)]
        sol = solve_ivp(
            dyn.rhs,
            (t0, t1),
            z,
            method="DOP853",
            rtol=1e-10,
            atol=1e-10,
            dense_output=True,
            args=(lambda t, c=command: c,),
        )
        assert sol.success
        out.append(sol.sol(ts).T)
        z = sol.y[:, -1]
    return np.vstack(out)


def test_container_follows_solve_ivp_at_first_order_in_the_timestep():
    """35 deg turn for 650 s: MuJoCo vs DOP853 of the same equations (position, heading, roll)."""
    duration = 650.0
    errors = {}
    for h in (0.1, 0.05, 0.025):
        dyn, plant, log = container_run(h, duration)
        if h == 0.1:
            u0 = dyn.steady_speed(N_RPM)
            z0 = np.array([0, 0, 0, 0, u0, 0, 0, 0, 0, N_RPM], float)
            pieces = [((0.0, EXECUTE), [0.0, N_RPM]), ((EXECUTE, duration), [RUDDER, N_RPM])]
            ref = reference_solution(dyn, z0, pieces, log.t)
            assert ref.shape == log.state.shape
        pos = np.hypot(*(log.state[:, :2] - ref[:, :2]).T).max()
        psi = np.abs(log.column("psi") - ref[:, 2]).max()
        phi = np.abs(log.column("phi") - ref[:, 3]).max()
        errors[h] = (pos, psi, phi)
    print(
        {
            h: (f"{p:.3g} m", f"{math.degrees(a):.3g} deg", f"{math.degrees(b):.3g} deg")
            for h, (p, a, b) in errors.items()
        }
    )
    # The ship really turned (> 600 deg) and rolled.
    assert abs(ref[-1, 2]) > math.radians(300) and np.abs(ref[:, 3]).max() > math.radians(2)
    for k in range(3):
        e1, e2, e3 = errors[0.1][k], errors[0.05][k], errors[0.025][k]
        assert 1.7 < e1 / e2 < 2.3 and 1.7 < e2 / e3 < 2.3, (k, e1, e2, e3)  # first order
    pos, psi, phi = errors[0.025]
    assert pos < 2.0 and psi < math.radians(0.1) and phi < math.radians(0.02)


def test_one_mujoco_step_is_the_body_frame_euler_step_exactly():
    """After mj_step: nu_{k+1} = nu_k + h nu_dot_k, delta and n by forward Euler, q by their rates."""
    h = 0.05
    dyn = ContainerShip(steering=steering_machine("mss"))
    plant = RudderPlant(dyn, timestep=h, shaft_rpm=N_RPM)
    plant.reset([10.0, -5.0, 0.4, 0.05], [7.0, 0.3, 0.002, -0.01, 0.1, 80.0])
    v, d = plant.vessel, plant.data
    d.ctrl[:] = [0.15, 90.0]
    q0, nu0, mach0 = v.q, v.nu, np.array(v.machinery)
    nu_dot = dyn.nu_dot(q0, nu0, mach0)
    v.step()
    nu1 = nu0 + h * nu_dot
    np.testing.assert_allclose(v.nu, nu1, rtol=1e-10, atol=1e-13)
    np.testing.assert_allclose(v.machinery, mach0 + h * np.array(dyn.machinery_rates(mach0, [0.15, 90.0])), rtol=1e-12)
    phi1 = q0[3] + h * nu1[2]
    np.testing.assert_allclose(v.q[2:], [q0[2] + h * nu1[3] * math.cos(phi1), phi1], rtol=1e-12)


def test_steady_heel_is_the_roll_moment_balance_and_outward():
    """After 3 circles the logged heel is the root of K(phi) = 0 at the logged u, v, r, delta, n."""
    dyn, plant, log = container_run(0.05, 1100.0)
    state = log.state[-1]
    u, v, p, r, delta, n = state[4:10]
    phi = state[3]
    assert abs(p) < 1e-5  # steady
    K = lambda f: dyn.prime_loads([u, v, 0.0, r], f, delta, n)[2]  # noqa: E731
    phi_balance = brentq(K, -0.5, 0.5, xtol=1e-14)
    assert phi == pytest.approx(phi_balance, abs=math.radians(0.01))
    # Starboard rudder: clockwise turn (r < 0), heel to port (phi < 0), i.e. outward.
    assert r < 0 and phi < 0
    assert 1.0 < math.degrees(-phi) < 5.0
    # The heel is set by the restoring moment W' GM' phi: halving GM roughly doubles it.
    soft = ContainerShip(ContainerParams(GM=0.15), steering=steering_machine("imo_35"))
    K2 = lambda f: soft.prime_loads([u, v, 0.0, r], f, delta, n)[2]  # noqa: E731
    assert 1.6 < brentq(K2, -0.9, 0.9) / phi_balance < 2.5


def test_steering_machine_ramp_and_limit_match_the_closed_form():
    """35 deg step at 5 deg/s, T = 1 s: a ramp until 30 deg, then 35 - 5 exp(-(t - t1)) deg."""
    dyn, plant, log = container_run(0.01, 80.0)
    s = dyn.steering
    t = log.t - EXECUTE
    t1 = (RUDDER - s.rate_max * s.time_constant) / s.rate_max
    exact = np.where(
        t < 0,
        0.0,
        np.where(t < t1, s.rate_max * t, RUDDER - s.rate_max * s.time_constant * np.exp(-(t - t1) / s.time_constant)),
    )
    np.testing.assert_allclose(log.column("delta"), exact, atol=2 * s.rate_max * 0.01)
    assert log.column("delta").max() <= RUDDER + 1e-12


def test_shaft_spin_up_matches_the_logistic_closed_form():
    """n_dot = (n_c - n) n / (60 * 5.65) above 0.3 rev/s: the logistic curve."""
    dyn = ContainerShip(steering=steering_machine("mss"))
    plant = RudderPlant(dyn, timestep=0.01)
    ctl = RudderStep(rudder=0.0, at=0.0, hold=[100.0], period=0.5)
    log = simulate(plant, ctl, None, duration=60.0, control_period=0.5, q0=np.zeros(4), nu0=[7.0, 0, 0, 0, 0, 70.0])
    c = 60 * Shaft().tm_high
    exact = 100.0 / (1 + (100.0 / 70.0 - 1) * np.exp(-100.0 * log.t / c))
    np.testing.assert_allclose(log.column("n"), exact, rtol=2e-4)
    # Commands above n_max are clamped by the actuator's ctrlrange.
    plant.data.ctrl[1] = 500.0
    assert plant.vessel.actuator_force()[1] == Shaft().n_max


@pytest.mark.parametrize("system", ["A1", "A2"])
def test_linear_plant_follows_the_matrix_exponential(system):
    """Ideal servo, 0.5 deg rudder step: [v, r, p, phi, psi] vs expm, x/y vs solve_ivp; first order in h.

    (A1 is unstable: after 620 s its states are ~100 times larger than A2's.)
    """
    duration, rudder = 620.0, math.radians(0.5)
    A, b = linear_model_in_mjship_frame(*linear_models.MODELS[system])
    M = np.zeros((6, 6))
    M[:5, :5], M[:5, 5] = A, b
    errors = []
    for h in (0.1, 0.05):
        dyn = LinearShip(system, steering=steering_machine("ideal"))
        plant = RudderPlant(dyn, timestep=h)
        log = simulate(
            plant,
            RudderStep(rudder=rudder, at=0.0, period=0.5),
            None,
            duration=duration,
            control_period=0.5,
            q0=np.zeros(4),
            nu0=[math.nan, 0, 0, 0],
        )
        step = expm(M * (log.t[1] - log.t[0]))  # exact over one sample
        x_exact = np.empty((len(log.t), 6))
        x_exact[0] = np.r_[np.zeros(5), rudder]
        for i in range(1, len(log.t)):
            x_exact[i] = step @ x_exact[i - 1]
        x_exact = x_exact[:, :5]
        x_log = dyn.linear_state(log.state[:, :4], log.state[:, 4:8])
        scale = np.abs(x_exact).max(axis=0)
        errors.append((np.abs(x_log - x_exact).max(axis=0) / scale).max())
        # u is constant in the model; MuJoCo's joint-space Euler step changes it at O(h) only.
        np.testing.assert_allclose(log.column("u"), dyn.speed, rtol=1e-3)
    z0 = np.r_[np.zeros(4), dyn.speed, 0, 0, 0, 0]
    sol = solve_ivp(
        dyn.rhs, (0, duration), z0, method="DOP853", rtol=1e-11, atol=1e-9, t_eval=log.t, args=(lambda t: [rudder],)
    )
    pos = np.hypot(*(log.state[:, :2] - sol.y[:2].T).T).max()
    print(system, "relative state errors", errors, "position error", pos)
    assert 1.8 < errors[0] / errors[1] < 2.2
    assert errors[1] < 3e-3  # 0.26 % (A2), 0.19 % (A1) of each state's range at h = 0.05 s
    assert pos < 0.01 * np.hypot(*sol.y[:2, -1]) + 1.0


def test_linear_frame_keeps_paper_a_rudder_to_yaw_rate_transfer_function():
    A, b = linear_models.A1, linear_models.B1
    Am, bm = linear_model_in_mjship_frame(A, b)
    c_r = np.array([[0, 1.0, 0, 0, 0]])
    num, den = ss2tf(A, b[:, None], c_r, 0)
    num_m, den_m = ss2tf(Am, bm[:, None], c_r, 0)
    np.testing.assert_allclose(num_m, num, atol=1e-14)
    np.testing.assert_allclose(den_m, den, atol=1e-14)
    np.testing.assert_allclose(
        np.sort_complex(np.linalg.eigvals(Am)), np.sort_complex(np.linalg.eigvals(A)), atol=1e-12
    )
    assert bm[1] < 0  # b_r < 0 in both frames


@pytest.mark.parametrize("scene", ["container/container.xml", "container/scene.xml"])
def test_scenes_load_and_step_without_warnings(scene):
    model = mujoco.MjModel.from_xml_path(str(model_path(scene)))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    data.ctrl[:] = [0.3, 60.0]
    for _ in range(200):
        mujoco.mj_step(model, data)
    assert not data.warning.number.any()
    for dyn in (ContainerShip(steering=steering_machine("mss")), LinearShip("A2", steering=steering_machine("ideal"))):
        plant = RudderPlant(dyn, timestep=0.05, scene=model_path(scene), shaft_rpm=N_RPM)
        plant.reset(np.zeros(4), [math.nan, 0, 0, 0])
        plant.data.ctrl[0] = 0.2
        for _ in range(200):
            plant.vessel.step()
        assert not plant.data.warning.number.any()
    for geom in ("rudder_blade", "propeller_blade_0", "hull_lower", "containers_0_0", "bridge"):
        g = model.geom(geom)
        assert g.contype == 0 and g.conaffinity == 0


def test_bad_parameters_raise_clear_errors():
    with pytest.raises(ValueError, match="GM"):
        ContainerParams(GM=-0.3)
    with pytest.raises(ValueError, match="Yv"):
        ContainerParams(Yv=math.nan)
    with pytest.raises(ValueError, match="rate limit"):
        SteeringMachine("x", 1.0, 0.1, 0.0)
    with pytest.raises(ValueError, match="unknown steering machine"):
        steering_machine("fast")
    with pytest.raises(ValueError, match="unknown linear model"):
        LinearShip("A3", steering=steering_machine("ideal"))
    with pytest.raises(ValueError, match="time constant"):
        RudderPlant(ContainerShip(steering=steering_machine("mss", time_constant=0.01)), timestep=0.05)
    dyn = ContainerShip(steering=steering_machine("mss"))
    from mjship.core.vessel import SimulationError

    with pytest.raises(SimulationError, match="turning propeller"):
        dyn.qacc_from_state([0, 0, 0, 0], [7, 0, 0, 0], [0.0, 0.0])


def test_environmental_load_enters_as_a_prime_force():
    """A body-frame sway force F: the sway-roll-yaw response is M^-1 [-F/q, 0, 0] (NED signs)."""
    dyn = ContainerShip(steering=steering_machine("mss"))
    q, nu, mach = np.zeros(4), np.array([7.0, 0.0, 0.0, 0.0]), [0.0, N_RPM]
    F = 1e5  # N, to port (mjship's +y)
    base = dyn.nu_dot(q, nu, mach)
    planar = dyn.nu_dot(q, nu, mach, [0.0, F, 0.0]) - base
    full = dyn.nu_dot(q, nu, mach, [0.0, F, 0.0, 0.0]) - base
    np.testing.assert_allclose(planar, full, rtol=1e-12)
    P = dyn.params
    m11, m22, m32, m42, m33, m44 = P.mass_matrix
    M = np.array([[m22, m32, m42], [m32, m33, 0], [m42, 0, m44]])
    qf = P.rho * P.L**2 * 7.0**2 / 2
    vpr = np.linalg.solve(M, [-F / qf, 0, 0]) * 7.0**2 / P.L  # prime -> SI, NED
    np.testing.assert_allclose(full[1:], [-vpr[0], vpr[1] / P.L, -vpr[2] / P.L], rtol=1e-9)
    assert full[1] > 0  # a force to port accelerates the hull to port
    with pytest.raises(ValueError, match="components"):
        dyn.nu_dot(q, nu, mach, [1.0, 2.0])


def test_accelerations_solve_the_spec_mass_matrix_and_mirror_port_to_starboard():
    """nu_dot against numpy.linalg.solve of the spec's 3x3 system; a mirrored state mirrors the response."""
    dyn = ContainerShip(steering=steering_machine("mss"))
    P = dyn.params
    nu, phi, delta, n = np.array([6.5, 0.4, 0.003, -0.012]), 0.04, 0.2, 75.0
    X, Y, K, N = dyn.prime_loads(nu, phi, delta, n)
    m11, m22, m32, m42, m33, m44 = P.mass_matrix
    vd, pd, rd = np.linalg.solve([[m22, m32, m42], [m32, m33, 0.0], [m42, 0.0, m44]], [Y, K, N])
    U2 = nu[0] ** 2 + nu[1] ** 2
    want = [X / m11 * U2 / P.L, -vd * U2 / P.L, pd * U2 / P.L**2, -rd * U2 / P.L**2]  # NED -> mjship
    got = dyn.nu_dot([0, 0, 0.3, phi], nu, [delta, n])
    np.testing.assert_allclose(got, want, rtol=1e-12)
    mirrored = dyn.nu_dot([0, 0, -0.3, -phi], nu * [1, -1, -1, -1], [-delta, n])
    np.testing.assert_allclose(mirrored, got * [1, -1, -1, -1], rtol=1e-12)


def test_roll_decay_period_is_the_linearised_roll_mode():
    """Free roll decay from 5 deg on a straight run: period and damping of the linearised model's roll mode."""
    dyn = ContainerShip(steering=steering_machine("mss"))
    plant = RudderPlant(dyn, timestep=0.05, shaft_rpm=N_RPM)
    log = simulate(
        plant,
        RudderStep(rudder=0.0, at=0.0, hold=[N_RPM], period=0.5),
        None,
        duration=300.0,
        control_period=0.5,
        q0=[0, 0, 0, math.radians(5.0)],
        nu0=[math.nan, 0, 0, 0, 0, N_RPM],
    )
    phi, t = log.column("phi"), log.t
    up = np.nonzero((phi[:-1] < 0) & (phi[1:] >= 0))[0]
    crossings = t[up] - phi[up] * (t[up + 1] - t[up]) / (phi[up + 1] - phi[up])
    period = np.mean(np.diff(crossings))
    # Jacobian of [v, p, r, phi] by central differences of the model at the straight run.
    u0 = dyn.steady_speed(N_RPM)

    def f(x):
        v, p, r, ph = x
        nd = dyn.nu_dot([0, 0, 0, ph], [u0, v, p, r], [0.0, N_RPM])
        return np.array([nd[1], nd[2], nd[3], p])

    eps = 1e-7
    Jac = np.column_stack([(f(eps * e) - f(-eps * e)) / (2 * eps) for e in np.eye(4)])
    roll = max(np.linalg.eigvals(Jac), key=lambda z: abs(z.imag))
    print(f"roll period {period:.2f} s, linearised {2 * math.pi / abs(roll.imag):.2f} s")
    assert period == pytest.approx(2 * math.pi / abs(roll.imag), rel=0.01)
    # The uncoupled estimate 2 pi sqrt(m33 / (W' GM')) L / U is close: restoring is W' GM' phi.
    P = dyn.params
    W = 2 * P.g * P.nabla / (P.L**2 * u0**2)
    uncoupled = 2 * math.pi * math.sqrt(P.mass_matrix[4] / (W * P.GM / P.L)) * P.L / u0
    assert period == pytest.approx(uncoupled, rel=0.15)


def test_linearisation_agrees_with_mss_lcontainer():
    """Our nonlinear ship linearised at U0 = 7 m/s vs the spec's MSS "Lcontainer" model (an independent source).

    Measured: mass matrix and roll restoring agree to their printed digits; the damping matrix to
    1-5 % (of the entry, or of its row's largest entry for the small ones); the sway/yaw
    heel derivatives to 3 and 11 %; the rudder column is 15-16 % larger here (Lcontainer's rudder
    and heel derivatives were not derived from this propeller-loading model, so for them only
    sign and size are compared).
    """
    dyn = ContainerShip(steering=steering_machine("mss"))
    P, U = dyn.params, 7.0
    n = brentq(lambda n: dyn.steady_speed(n) - U, 30.0, 100.0)

    def loads(x):  # x = [v', r', p', phi, delta], prime NED -> [Y, N, K] (Lcontainer's row order)
        v, r, p, phi, delta = x
        X, Y, K, N = dyn.prime_loads([U, -v * U, p * U / P.L, -r * U / P.L], phi, delta, n)
        return np.array([Y, N, K])

    eps = 1e-6
    J = np.column_stack([(loads(eps * e) - loads(-eps * e)) / (2 * eps) for e in np.eye(5)])
    # The spec's Lcontainer (rows sway, yaw, roll; columns v, r, p).
    M = np.array([[0.01497, 0.0003525, -0.0002205], [0.0003525, 0.000875, 0], [-0.0002205, 0, 0.0000210]])
    N = np.array([[0.012035, 0.00522, 0], [0.0038436, 0.00243, -0.000213], [-0.000314, 0.0000692, 0.0000075]])
    G_phi = np.array([0.0000704, 0.0001468, 0.0004966])
    b = np.array([-0.002578, 0.00126, 0.0000855])
    m11, m22, m32, m42, m33, m44 = P.mass_matrix
    ours_M = np.array([[m22, m42, m32], [m42, m44, 0], [m32, 0, m33]])
    np.testing.assert_allclose(ours_M, M, rtol=1e-4, atol=1.5e-7)  # within one unit of the last printed digit
    np.testing.assert_allclose(-J[2, 3], G_phi[2], rtol=1e-3)  # W' GM' - K_phi: the roll restoring
    row_scale = np.abs(N).max(axis=1, keepdims=True)
    assert np.all(np.abs(-J[:, :3] - N) <= 0.05 * np.abs(N) + 0.05 * row_scale), -J[:, :3]
    np.testing.assert_allclose(-J[:2, 3], G_phi[:2], rtol=0.12)
    np.testing.assert_allclose(J[:, 4], b, rtol=0.2)
