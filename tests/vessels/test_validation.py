"""The MuJoCo vessel against an independent solve_ivp integration of paper B eq. 1.

MuJoCo integrates with semi-implicit Euler and the loads are held over a step,
so the trajectory error must be first order in the timestep.
"""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from mjship.controllers import CommandSchedule
from mjship.core.simulate import Plant, model_path, simulate
from mjship.vessels.cybership.dynamics import PlanarShip
from mjship.vessels.cybership.params import LEFEBER, PAPER_B

DURATION = 150.0  # s
PERIOD = 0.1


def _open_loop_inputs(seed=3):
    """A varied schedule: a new (Tu, Tr) every 10 s, some beyond the +-1 limits."""
    rng = np.random.default_rng(seed)
    times = np.arange(0.0, DURATION, 10.0)
    values = np.column_stack([rng.uniform(-0.4, 1.3, len(times)), rng.uniform(-0.8, 0.8, len(times))])
    return times, values


def _reference_solution(dynamics, q0, nu0, times, values, t_eval):
    """Tight DOP853 integration, restarted at every switch (inputs are piecewise constant)."""
    z = np.concatenate([q0, nu0])
    edges = np.append(times, DURATION)
    out = np.empty((len(t_eval), 6))
    for a, b, v in zip(edges[:-1], edges[1:], values):
        force = np.clip(v, -1.0, 1.0)  # the MJCF ctrlrange
        sol = solve_ivp(
            lambda t, zz: dynamics.rhs(t, zz, lambda _: force),
            (a, b),
            z,
            method="DOP853",
            rtol=1e-12,
            atol=1e-12,
            dense_output=True,
        )
        mask = (t_eval >= a) & (t_eval <= b)
        out[mask] = sol.sol(t_eval[mask]).T
        z = sol.y[:, -1]
    return out


def _errors(params, timestep):
    dynamics = PlanarShip(params)
    times, values = _open_loop_inputs()
    q0, nu0 = np.array([0.5, -0.3, 0.2]), np.array([0.05, 0.0, 0.0])
    plant = Plant(model_path("cybership/scene.xml"), dynamics, timestep=timestep)
    log = simulate(
        plant,
        CommandSchedule(times, values, period=PERIOD),
        None,
        duration=DURATION,
        control_period=PERIOD,
        q0=q0,
        nu0=nu0,
    )
    ref = _reference_solution(dynamics, q0, nu0, times, values, log.t)
    position = np.hypot(*(log.state[:, :2] - ref[:, :2]).T).max()
    heading = np.abs(log.state[:, 2] - ref[:, 2]).max()
    travelled = np.hypot(*np.diff(ref[:, :2], axis=0).T).sum()
    turned = np.abs(np.diff(ref[:, 2])).sum()
    return position, heading, travelled, turned


@pytest.mark.parametrize("params", [PAPER_B, LEFEBER], ids=lambda p: p.name)
def test_default_timestep_error_under_one_centimetre(params):
    position, heading, travelled, turned = _errors(params, 0.005)
    assert travelled > 5.0 and turned > np.pi  # the manoeuvre really goes and turns somewhere
    assert position < 0.01, f"max position error {position:.3e} m"
    # heading error relative to the total angle turned, the quantity it accumulates over
    assert heading < 1e-3 * turned, f"max heading error {heading:.3e} rad over {turned:.1f} rad turned"


@pytest.mark.slow
def test_error_is_first_order_in_timestep():
    steps = [0.01, 0.005, 0.0025]
    errors = [_errors(PAPER_B, dt)[0] for dt in steps]
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    np.testing.assert_allclose(orders, 1.0, atol=0.1)
