"""The Otter's command chain on plain floats equals its numpy path.

The chain is :class:`~mjship.controllers.allocation.AllocatedController` around
:class:`~mjship.controllers.control_point.ControlPointController` around the inner controller
(otter-eight: paper B's C2).  Given one vessel's state as a list of floats it runs without numpy.
The allocation's float path does :func:`~mjship.controllers.allocation.allocate`'s operations in
its order (``np.clip`` is ``minimum(maximum(.))``, the same IEEE operations): bit for bit.  The
point's shift ``x + l cos psi`` is bit for bit where numpy's float64 ``cos``/``sin`` give the C
library's value; numpy has its own SIMD loops on some CPUs (within 4 ulp of the exact value, as
is glibc within 1 ulp), so there the shifted coordinate may differ by ``4 ulp * |l|`` and the
commands by that times the controller's gain: bounded below, and checked exactly where the two
functions agree on the inputs (this is tested, not assumed).
"""

from __future__ import annotations

import math

import numpy as np

from mjship.controllers.allocation import AllocatedController, allocate, generalised_force
from mjship.controllers.control_point import ControlPointController
from mjship.core.hotpath import SampledReference
from mjship.scenario.scenario import load_scenario
from mjship.vessels.otter.params import otter_params

P = otter_params()
EPS = np.finfo(float).eps


def _libm_agrees(angles) -> bool:
    """numpy's float64 cos and sin give math's value on every angle (then the shift is bit for bit)."""
    a = np.asarray(angles, float)
    return np.cos(a).tolist() == [math.cos(x) for x in a.tolist()] and np.sin(a).tolist() == [
        math.sin(x) for x in a.tolist()
    ]


class _Demand:
    """An inner controller returning a fixed list of demands in turn (the float path's input)."""

    period = 0.1

    def __init__(self, demands):
        self.demands, self.i = demands, 0

    def reset(self) -> None:
        self.i = 0

    def __call__(self, t, state, reference):
        d = self.demands[self.i]
        self.i += 1
        return list(d) if type(state) is list else np.array(d)


def test_allocation_float_path_is_allocate_bit_for_bit():
    """Attainable and saturated demands (both limits, yaw moment beyond the attainable): the same
    thrusts, the same kept demand and the same saturation flag as the numpy path."""
    rng = np.random.default_rng(7)
    tau = np.column_stack([rng.uniform(-500, 500, 2000), rng.uniform(-150, 150, 2000)])
    tau[:5] = [[0.0, 0.0], [2 * P.thrust_max, 0.0], [2 * P.thrust_min, 0.0], [0.0, 1e4], [-1e4, -1e4]]
    limits = dict(lever=P.propeller_y, t_min=P.thrust_min, t_max=P.thrust_max)
    slow = AllocatedController(_Demand(tau.tolist()), **limits)
    fast = AllocatedController(_Demand(tau.tolist()), **limits)
    state = [0.0] * 6
    flags = []
    for row in tau:
        a = slow(0.0, np.zeros(6), None)
        b = fast(0.0, state, None)
        assert type(b) is list and b == a.tolist() == allocate(row, **limits).tolist()
        assert fast.saturated is slow.saturated and fast.demand == slow.demand.tolist()
        flags.append(fast.saturated)
    assert 200 < sum(flags) < 1900  # both kinds of demand were exercised
    # a saturated flag means the thrusts give another [Tu, Tr] than asked, an unsaturated one the same
    achieved = generalised_force(allocate(tau, **limits), lever=P.propeller_y)
    off = np.any(np.abs(achieved - tau) > 1e-9 * (1.0 + np.abs(tau)), axis=1)
    assert off.tolist() == flags


def test_control_point_float_path_hands_the_points_state_as_floats():
    lever = P.decoupling_point
    seen = []
    wrapper = ControlPointController(lambda t, s, r: seen.append(s) or [0.0, 0.0], lever=lever)
    rng = np.random.default_rng(8)
    states = rng.normal(0.0, [20.0, 20.0, 4.0, 1.0, 0.3, 0.5], (500, 6))
    for s in states:
        wrapper(0.0, s.tolist(), None)
    fast = np.array(seen)
    assert all(type(s) is list for s in seen)
    slow = wrapper.point_state(states)
    np.testing.assert_array_equal(fast[:, 2:], slow[:, 2:])  # psi, u, v + l r, r: the same operations
    # x + l cos psi: at most 4 ulp of the cosine (numpy's own loops) times l, plus the sum's rounding
    bound = 4 * EPS * abs(lever) + EPS * np.abs(slow[:, :2])
    assert np.all(np.abs(fast[:, :2] - slow[:, :2]) <= bound)
    if _libm_agrees(states[:, 2]):
        np.testing.assert_array_equal(fast, slow)


def _otter_chain(**changes):
    scenario = load_scenario("otter-eight")
    if changes:
        scenario = scenario.with_changes("scenario", **changes)
    return scenario, scenario.build()


def test_otter_eight_chain_float_path_equals_the_numpy_path():
    """otter-eight's chain (C2 at the control point, then the allocation) called with the same
    states as lists and as arrays, memory and all, along a wandering state sequence: the
    commands agree to 1e-9 of the thrust limit (the cosine's few ulp times l ~ 7e-2 m, amplified
    by the loop's gain m11 (1 + k) / Ts^2 ~ 1e4 N/m, are ~1e-13 N; 1e-9 N leaves room for the
    heading's atan2 near small demands), and bit for bit where numpy's cos/sin are libm's."""
    _, a = _otter_chain()
    _, b = _otter_chain()
    slow, fast = a.controller, b.controller
    times = np.arange(0.0, 60.0 + 1e-9, 0.1)
    table = SampledReference(b.reference, times[:-1], 0.1)
    rng = np.random.default_rng(9)
    state = np.array([0.0, -2.0, math.radians(45.0), 0.0, 0.0, 0.0])
    for t in times[:-1].tolist():
        state = state + rng.normal(0.0, [0.05, 0.05, 0.03, 0.02, 0.01, 0.02])
        u_slow = slow(t, state.copy(), a.reference)
        u_fast = fast(t, state.tolist(), table)
        assert type(u_fast) is list and len(u_fast) == 2
        assert np.all(np.abs(np.asarray(u_fast) - u_slow) <= 1e-9 * P.thrust_max)
        assert fast.saturated == slow.saturated
        if _libm_agrees([state[2]]):
            assert u_fast == u_slow.tolist()


def test_otter_closed_loop_on_floats_equals_the_numpy_chain():
    """The native Otter hands the chain lists (its ``state_floats``); the same 30 s of otter-eight
    with the chain forced onto its numpy path (the state as an array) logs the same run: bit for
    bit where numpy's cos/sin are libm's on the run's headings, else within 1e-9 m / 1e-9 N (the
    closed loop is stable: it damps a round-off perturbation rather than growing it)."""
    scenario, fast_setup = _otter_chain(duration=30.0)
    _, slow_setup = _otter_chain(duration=30.0)
    assert hasattr(fast_setup.plant.vessel, "state_floats")  # the float path is what the run takes
    inner = slow_setup.controller

    class NumpyPath:  # the chain given arrays: its numpy reference path
        period = inner.period

        def reset(self):
            inner.reset()

        def __call__(self, t, state, reference):
            return inner(t, np.asarray(state, float), reference)

    fast = scenario.simulate(fast_setup)
    slow_setup.controller = NumpyPath()
    slow = scenario.simulate(slow_setup)
    if _libm_agrees(fast.column("psi")):
        np.testing.assert_array_equal(fast.state, slow.state)
        np.testing.assert_array_equal(fast.command, slow.command)
    np.testing.assert_allclose(fast.state, slow.state, rtol=0, atol=1e-9)
    np.testing.assert_allclose(fast.command, slow.command, rtol=0, atol=1e-9)
