"""Weathervaning station keeping of the underactuated CyberShip (controllers.station_keeping)."""

import math

import numpy as np
import pytest

from mjship.controllers.station_keeping import WeathervaningStationKeeper

M11, M33, D11, D33 = 19.0, 4.2, 4.0, 10.0  # paper B's printed CyberShip


def _keeper(**kw):
    return WeathervaningStationKeeper(
        period=0.1, m11=M11, m33=M33, d11=D11, d33=D33, thrust_limit=1.0, moment_limit=1.0, **kw
    )


def test_equilibrium_bow_into_the_load():
    """At the target, at rest, bow on the axis, with the load estimated: Tu balances it, Tr = 0."""
    psi = 0.7
    k = _keeper(heading=psi)
    k.load = 0.2 * np.array([math.cos(psi), math.sin(psi)])
    cmd = k(0.0, [0.0, 0.0, psi, 0.0, 0.0, 0.0])
    assert cmd[0] == pytest.approx(0.2, rel=1e-12) and cmd[1] == pytest.approx(0.0, abs=1e-12)
    assert k.load == pytest.approx(0.2 * np.array([math.cos(psi), math.sin(psi)]))  # e = 0: no change


def test_lateral_error_turns_the_bow_towards_the_target_within_the_bound():
    k = _keeper(heading=0.0)
    k.load = np.array([0.2, 0.0])
    k(0.0, [0.0, -0.2, 0.0, 0.0, 0.0, 0.0])  # target 0.2 m to port (+y)
    assert 0.0 < k.psi_d <= math.radians(60.0)
    k(0.0, [0.0, -50.0, 0.0, 0.0, 0.0, 0.0])
    assert k.psi_d == pytest.approx(math.radians(60.0))  # capped
    k.reset()
    k.load = np.array([0.2, 0.0])
    cmd = k(0.0, [0.5, 0.0, 0.0, 0.0, 0.0, 0.0])  # target astern: astern thrust, bow stays on the axis
    assert cmd[0] < 0 and abs(k.psi_d) < 1e-12


def test_integral_estimates_the_load_on_a_point_mass():
    """A point mass with the hull's surge mass, heading ideal, pushed by 0.2 N: the estimate converges to it."""
    k = _keeper(heading=0.0)
    p, v = np.zeros(2), np.zeros(2)
    load = np.array([-0.2, 0.0])
    for _ in range(6000):
        cmd = k(0.0, [p[0], p[1], 0.0, v[0], v[1], 0.0])
        force = cmd[0] * np.array([1.0, 0.0]) + load - D11 * v
        v = v + 0.1 * force / M11
        p = p + 0.1 * v
    assert k.load == pytest.approx(-load, abs=1e-4) and np.hypot(*p) < 1e-4


def _held(seeds, settle=60.0):
    from mjship.vessels.cybership.station_keeping import station_keep_runs

    return station_keep_runs(seeds, "weathervane", settle=settle)[2]


def test_station_keep_held_from_a_few_random_starts():
    assert all(_held(range(3)))


@pytest.mark.slow
def test_station_keep_held_from_95_percent_of_40_random_starts():
    """Issue 14 target: reward > 0.9 at every step after 60 s, from >= 95 % of the task's starts (seeds 0-39)."""
    held = _held(range(40))
    assert np.mean(held) >= 0.95, [i for i, h in enumerate(held) if not h]
