"""``float_call``: a controller's list path as a closure (what ``simulate`` calls directly).

Paper B's C1/C2/C3 build it at ``reset()`` over their constants and memory; the control point and
the allocation wrap the inner controller's.  It must give what ``controller(t, list, reference)``
gives and what the numpy path gives, bit for bit (the same operations in the same order on the
same IEEE doubles: C1-C3's scalar general path uses ``math`` too), keep its memory through
``copy``/``deepcopy`` (the closure is rebuilt on the copy's own lists), and follow a reset of an
inner controller made directly (a wrapper reads the inner's ``float_call`` at each call).
"""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest

from mjship.core.hotpath import SampledReference
from mjship.scenario.scenario import load_scenario

TIMES = (np.arange(120) * 0.1).tolist()


def _eight(p: int, **controller):
    setup = load_scenario("eight").with_changes("controller", integrators=p, roots=[0.9] * (p + 1), **controller)
    return setup.build()


def _states(n: int, seed: int) -> list[list[float]]:
    """A wandering state sequence around the eight's start (headings across the +-pi cut)."""
    rng = np.random.default_rng(seed)
    state, out = np.array([0.0, 0.0, 3.0, 0.3, 0.0, 0.0]), []
    for _ in range(n):
        state = state + rng.normal(0.0, [0.05, 0.05, 0.1, 0.02, 0.01, 0.02])
        out.append(state.tolist())
    return out


@pytest.mark.parametrize("p", [0, 1, 2])
@pytest.mark.parametrize("extra", [{}, {"taylor_order": 2}, {"taylor_order": 0}, {"anti_windup": True}])
def test_float_call_equals_the_call_and_the_numpy_path_bit_for_bit(p, extra):
    try:
        setups = [_eight(p, **extra) for _ in range(3)]
    except ValueError as err:  # a key this scenario format does not take: nothing to compare
        pytest.skip(str(err))
    numpy_c, call_c, float_c = (s.controller for s in setups)
    ref = setups[0].reference
    sampled = SampledReference(ref, np.asarray(TIMES), numpy_c.period)
    assert float_c.float_call is not None
    for t, state in zip(TIMES, _states(len(TIMES), 3 + p)):
        a = numpy_c(t, np.array(state), ref).tolist()
        b = call_c(t, list(state), sampled)
        c = float_c.float_call(t, list(state), sampled)
        assert type(b) is list and type(c) is list
        assert a == b == c
        assert numpy_c.sacrificed == call_c.sacrificed == float_c.sacrificed
        assert numpy_c._saturated == call_c._saturated == float_c._saturated


def test_a_copy_keeps_its_memory_and_runs_on_its_own():
    """A copy made mid-run continues exactly as the original would, and calling it leaves the
    original's integrators and histories alone."""
    setup = _eight(2)
    c, ref = setup.controller, setup.reference
    states = _states(60, 11)
    for t, s in zip(TIMES[:30], states[:30]):
        c.float_call(t, s, ref)
    twin, deep = copy.copy(c), copy.deepcopy(c)
    assert twin.float_call is not c.float_call and deep.float_call is not c.float_call
    deep_out = [deep.float_call(t, s, ref) for t, s in zip(TIMES[30:60], states[30:60])]
    orig_out = [c.float_call(t, s, ref) for t, s in zip(TIMES[30:60], states[30:60])]
    assert deep_out == orig_out  # the deep copy had the original's memory, and did not touch it


def test_otter_chain_float_call_follows_an_inner_reset():
    """otter-eight's chain: ``float_call`` equals the chain's call; after resetting only the inner
    C2 (its closure rebuilt), the chain runs on the new one: as a fresh chain would."""
    setups = [load_scenario("otter-eight").build() for _ in range(2)]
    chain, fresh = setups[0].controller, setups[1].controller
    ref = SampledReference(setups[0].reference, np.asarray(TIMES), chain.period)
    states = _states(40, 5)
    for t, s in zip(TIMES[:20], states[:20]):
        assert chain.float_call(t, s, ref) == fresh(t, s, ref)
    chain.inner.inner.reset()
    fresh.reset()
    for t, s in zip(TIMES[20:40], states[20:40]):
        assert chain.float_call(t, s, ref) == fresh(t, s, ref)
        assert chain.saturated is fresh.saturated and chain.demand == fresh.demand


def test_simulate_on_the_float_call_equals_the_numpy_path():
    """``simulate`` on ``eight`` (C2, 20 s) calling the controller's ``float_call`` (its own
    choice) and calling the numpy path through a wrapper: the same log, bit for bit."""
    from mjship.core.simulate import simulate

    scenario = load_scenario("eight").with_changes("scenario", duration=20.0)
    s, logs = scenario.settings, []
    for numpy_path in (False, True):
        setup = scenario.build()
        controller = setup.controller
        if numpy_path:

            def controller(t, state, ref, c=setup.controller, reference=setup.reference):
                return c(t, np.array(state), reference)

            controller.period, controller.reset = setup.controller.period, setup.controller.reset
        logs.append(
            simulate(
                setup.plant,
                controller,
                setup.reference,
                duration=s["duration"],
                control_period=s["control_period"],
                q0=setup.q0,
                nu0=setup.nu0,
            )
        )
    assert math.isfinite(float(np.sum(logs[0].state)))
    np.testing.assert_array_equal(logs[0].state, logs[1].state)
    np.testing.assert_array_equal(logs[0].command, logs[1].command)


def test_simulate_calls_a_wrapper_of_a_float_path_controller_itself():
    """A subclass that wraps ``__call__`` or an observer that delegates attributes to the controller behind it
    must be called itself: its ``float_call`` (its own or the inner controller's) is not what ``__call__`` does."""
    from mjship.controllers.observer import ObservedController
    from mjship.core.simulate import direct_float_call

    setup = load_scenario("eight").build()
    c2 = setup.controller
    assert direct_float_call(c2) is c2.float_call  # the plain controller: its float path is its call

    class Wrapped(type(c2)):
        def __call__(self, t, state, reference=None):
            return super().__call__(t, state, reference)

    wrapped = Wrapped.__new__(Wrapped)
    wrapped.__dict__.update(c2.__dict__)
    assert direct_float_call(wrapped) is None

    class Identity:
        def __call__(self, state):
            return state

    assert direct_float_call(ObservedController(Identity(), c2)) is None


def test_a_chain_wrapping_an_observed_controller_runs_the_observer():
    """The control point's float path calls the inner controller's float path only where that is the inner
    controller's call: an observer in front of C2 still sees every state."""
    from mjship.controllers.control_point import ControlPointController
    from mjship.controllers.observer import ObservedController

    setup = load_scenario("eight").build()
    c2 = setup.controller
    ref = SampledReference(setup.reference, np.array([0.0, 0.1]), c2.period)
    seen = []

    class Counting:
        def __call__(self, state):
            seen.append(list(state))
            return state

    chain = ControlPointController(ObservedController(Counting(), c2), lever=0.2)
    state = [0.1, -0.2, 0.3, 0.05, 0.0, 0.01]
    chain(0.0, list(state), ref)
    chain.float_call(0.1, list(state), ref)
    assert len(seen) == 2
