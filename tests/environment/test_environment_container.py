"""The container ship (4-DOF, roll) in current, wind and waves, against independent answers."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from mjship.controllers.heading_hold import HeadingHold
from mjship.controllers.manoeuvre import RudderStep
from mjship.core.simulate import simulate
from mjship.environment import BlendermannCoefficients, Current, VesselFrame, Waves, Wind
from mjship.environment.spectra import GRAVITY
from mjship.vessels.container.dynamics import ContainerShip, LinearShip
from mjship.vessels.container.hull import CONTAINER
from mjship.vessels.container.params import steering_machine
from mjship.vessels.container.plant import RudderPlant

N_RPM = 70.0


def _ship():
    return ContainerShip(steering=steering_machine("imo_35"))


def _solve(dyn, z0, pieces, t_eval, current=None):
    out, z = [], np.asarray(z0, float)
    for k, ((t0, t1), command) in enumerate(pieces):
        ts = t_eval[((t_eval >= t0) if k == 0 else (t_eval > t0)) & (t_eval <= t1)]
        sol = solve_ivp(
            dyn.rhs,
            (t0, t1),
            z,
            method="DOP853",
            rtol=1e-11,
            atol=1e-11,
            dense_output=True,
            args=(lambda t, c=command: c, None, None if current is None else (lambda t, q: current)),
        )
        assert sol.success
        out.append(sol.sol(ts).T)
        z = sol.y[:, -1]
    return np.vstack(out)


@pytest.mark.slow
def test_turn_in_a_current_is_the_calm_turn_carried_by_the_current():
    """Uniform current: the ODE's track is the calm-water track plus V_c t, heading and roll unchanged
    (the relative-velocity form, in continuous time: two DOP853 solutions), and MuJoCo follows it."""
    dyn = _ship()
    current = np.array([0.8 * math.cos(1.0), 0.8 * math.sin(1.0)])
    u0 = dyn.steady_speed(N_RPM)
    t = np.arange(0.0, 400.0 + 1e-9, 0.5)
    pieces = [((0.0, 30.0), [0.0, N_RPM]), ((30.0, 400.0), [math.radians(20.0), N_RPM])]
    calm = _solve(dyn, [0, 0, 0, 0, u0, 0, 0, 0, 0, N_RPM], pieces, t)
    # The same water-relative start: nu = nu_r + nu_c(q0).
    nu_c0 = dyn.current_in_body(np.zeros(4), current)
    z0 = np.concatenate([[0, 0, 0, 0], [u0, 0, 0, 0] + nu_c0, [0, N_RPM]])
    drift = _solve(dyn, z0, pieces, t, current=current)
    np.testing.assert_allclose(drift[:, :2] - np.outer(t, current), calm[:, :2], atol=1e-5)
    np.testing.assert_allclose(drift[:, 2:4], calm[:, 2:4], atol=1e-9)
    assert abs(calm[-1, 2]) > math.radians(200) and np.abs(calm[:, 3]).max() > math.radians(1)  # it turned, rolled
    # MuJoCo with the current vs the carried calm track: first order in the step, like the calm model.
    plant = RudderPlant(dyn, timestep=0.05, shaft_rpm=N_RPM)
    log = simulate(
        plant,
        RudderStep(rudder=math.radians(20.0), at=30.0, hold=[N_RPM], period=0.5),
        None,
        duration=400.0,
        control_period=0.5,
        q0=np.zeros(4),
        nu0=np.concatenate([[u0, 0, 0, 0] + nu_c0, [0, N_RPM]]),
        load=Current(speed=0.8, direction=1.0),
    )
    ref = np.column_stack([calm[:, :2] + np.outer(t, current), calm[:, 2:4]])
    assert np.hypot(*(log.state[:, :2] - ref[:, :2]).T).max() < 2.0
    assert np.abs(log.column("psi") - ref[:, 2]).max() < math.radians(0.2)
    assert np.abs(log.column("phi") - ref[:, 3]).max() < math.radians(0.05)


def test_linear_plant_refuses_a_current():
    dyn = LinearShip("A1", steering=steering_machine("ideal"))
    plant = RudderPlant(dyn, timestep=0.05)
    with pytest.raises(ValueError, match="does not model ocean currents"):
        simulate(
            plant,
            RudderStep(rudder=0.1, hold=[], period=0.5),
            None,
            duration=1.0,
            control_period=0.5,
            q0=np.zeros(4),
            nu0=[12.5, 0, 0, 0, 0],
            load=Current(speed=0.5),
        )


@pytest.mark.slow
def test_steady_beam_wind_heels_the_ship_to_the_roll_moment_balance():
    """Course kept in a 20 m/s wind from port: the logged heel is the root of
    K_model(phi) + K_wind = 0 at the logged u, v, delta, n (scipy brentq), and leeward."""
    dyn = _ship()
    plant = RudderPlant(dyn, timestep=0.1, shaft_rpm=N_RPM)
    names = dyn.state_names
    autopilot = HeadingHold(
        heading=0.0,
        kp=3.0,
        kd=60.0,
        heading_index=names.index("psi"),
        yaw_rate_index=names.index("r"),
        yaw_sign=dyn.yaw_sign,
        hold=[N_RPM],
        period=0.5,
    )
    wind = Wind(
        speed=20.0, direction=-math.pi / 2, coefficients=BlendermannCoefficients(CONTAINER), frame=VesselFrame.of(dyn)
    )
    log = simulate(
        plant,
        autopilot,
        None,
        duration=900.0,
        control_period=0.5,
        q0=np.zeros(4),
        nu0=[math.nan, 0, 0, 0, 0, N_RPM],
        load=wind,
    )
    x, y, psi, phi, u, v, p, r, delta, n = log.state[-1]
    assert abs(p) < 1e-7 and abs(r) < 1e-7 and abs(log.column("phi")[-40] - phi) < 1e-6  # steady
    _, wind_y, wind_k, _ = wind.wrench(log.t[-1], psi, u, v)
    P = dyn.params
    U = math.hypot(u, v)
    moment_scale = P.rho * P.L**3 * U**2 / 2  # prime moment -> N m
    balance = brentq(
        lambda f: dyn.prime_loads([u, v, 0.0, 0.0], f, delta, n)[2] * moment_scale + wind_k, -0.6, 0.6, xtol=1e-14
    )
    assert phi == pytest.approx(balance, abs=math.radians(0.005))
    # Wind from port pushes to starboard (Y < 0 in the z-up frame) and heels to starboard (phi > 0) ...
    assert wind_y < 0 and wind_k > 0 and phi > 0 and v < 0
    # ... by about the hydrostatic estimate K_wind / (rho g nabla GM); the hull's K(v, phi) terms shift it.
    hydrostatic = wind_k / (P.rho * P.g * P.nabla * P.GM)
    assert 0.5 < phi / hydrostatic < 2.0
    print(
        f"heel {math.degrees(phi):.3f} deg, balance {math.degrees(balance):.3f} deg, "
        f"hydrostatic {math.degrees(hydrostatic):.3f} deg"
    )


def test_wave_roll_moment_is_the_restoring_moment_about_the_wave_normal():
    """Long beam waves: K_wave = rho g nabla GM * (effective slope), so K_wave + K_restoring(phi) = 0 at
    phi = the wave slope; nabla and GM are the container model's own (ContainerParams)."""
    dyn = _ship()
    P = dyn.params
    assert (CONTAINER.volume, CONTAINER.metacentric_height) == (P.nabla, P.GM)
    k = 1e-4  # a 63 km wave: the hull sees a tilting plane
    w = math.sqrt(k * GRAVITY)
    waves = Waves(
        hs=2.0,
        tp=2 * math.pi / w,
        direction=math.pi / 2,
        hull=CONTAINER,
        n_components=1,
        band=(0.9999 * w, 1.0001 * w),
        frame=VesselFrame.of(dyn),
    )
    waves.reset(np.random.default_rng(0), 1.0)
    h = waves.components
    for t in (0.0, 700.0, 1900.0):
        # Surface slope along the body y axis (heading 0, waves towards +y): d zeta / d y = a k sin(theta).
        slope = h.amplitude[0] * waves._k[0] * math.sin(h.omega[0] * t + h.phase[0])
        X, Y, K, N = waves((t), (0.0, 0.0, 0.0, 0.0), (7.0, 0.0, 0.0, 0.0))
        restoring = -P.rho * P.g * P.nabla * P.GM * slope  # the model's -W GM phi at phi = slope
        assert K + restoring == pytest.approx(0.0, abs=2e-3 * abs(restoring) + 1e-9)
        # Port side up (slope > 0) -> phi > 0 in mjship's frame: the moment has the slope's sign.
        assert np.sign(K) == np.sign(slope)


@pytest.mark.slow
def test_container_in_waves_is_deterministic_and_rolls():
    dyn = _ship()
    names = dyn.state_names

    def run():
        plant = RudderPlant(dyn, timestep=0.1, shaft_rpm=N_RPM)
        autopilot = HeadingHold(
            heading=0.0,
            kp=3.0,
            kd=60.0,
            heading_index=names.index("psi"),
            yaw_rate_index=names.index("r"),
            yaw_sign=dyn.yaw_sign,
            hold=[N_RPM],
            period=0.5,
        )
        waves = Waves(hs=4.0, tp=10.0, direction=math.radians(100.0), hull=CONTAINER, frame=VesselFrame.of(dyn))
        return simulate(
            plant,
            autopilot,
            None,
            duration=300.0,
            control_period=0.5,
            q0=np.zeros(4),
            nu0=[math.nan, 0, 0, 0, 0, N_RPM],
            load=waves,
            seed=4,
        )

    a, b = run(), run()
    assert np.array_equal(a.state, b.state)
    # Beam-ish sea: the ship rolls at wave frequency (no roll at all in calm water on a straight course).
    assert np.ptp(a.column("phi")[100:]) > math.radians(0.5)
