"""A native hull's environment written on floats (a current alone) is what the general path writes.

:meth:`mjship.native.vessel.NativeHullVessel.apply_environment` takes a load that reads no state
and puts no force on the hull (:class:`~mjship.environment.current.Current`) without forming
``q`` and ``nu`` and writes the same doubles as :meth:`~mjship.core.vessel.Vessel.apply_environment`
through ``apply_loads``: the closed loop is the same run, bit for bit (nothing is computed
differently, only fewer numpy calls are made).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from mjship.core.vessel import SimulationError, Vessel
from mjship.environment.current import Current
from mjship.scenario.scenario import Scenario, load_scenario


def _with_current(name: str, duration: float, **current) -> Scenario:
    base = load_scenario(name).with_changes("scenario", duration=duration)
    data = dict(base.data)
    data["disturbance"] = [{"type": "current", **current}]
    return Scenario(data, base.source)


@pytest.mark.parametrize("name", ["otter-eight", "eight"])
def test_current_on_floats_writes_what_the_general_path_writes(name):
    setup = _with_current(name, 10.0, speed=0.3, direction_deg=30.0).build()
    vessel, data = setup.plant.vessel, setup.plant.data
    assert vessel.native
    rng = np.random.default_rng(3)
    for load in (setup.load, Current(speed=0.2, direction=1.0, speed_std=0.05, time_constant=20.0)):
        load.reset(rng, 100.0)
        for t in (0.0, 3.7, 41.2):
            data.time = t
            stale = rng.normal(size=data.xfrc_applied.shape), rng.normal(size=data.plugin_state.shape)
            data.xfrc_applied[:], data.plugin_state[:] = stale  # stale values, to be replaced alike
            vessel.apply_environment(load)
            fast = data.xfrc_applied.copy(), data.plugin_state.copy()
            data.xfrc_applied[:], data.plugin_state[:] = stale
            Vessel.apply_environment(vessel, load)
            np.testing.assert_array_equal(fast[0], data.xfrc_applied)
            np.testing.assert_array_equal(fast[1], data.plugin_state)


def test_otter_in_a_current_runs_the_same_on_both_paths():
    """10 s of otter-eight in a Gauss-Markov current: the same log on the float write as on the general one."""
    scenario = _with_current("otter-eight", 10.0, speed=0.3, direction_deg=30.0, speed_std=0.05, time_constant=10.0)
    fast_setup, slow_setup = scenario.build(), scenario.build()
    slow_vessel = slow_setup.plant.vessel
    slow_vessel.apply_environment = lambda load: Vessel.apply_environment(slow_vessel, load)
    fast, slow = scenario.simulate(fast_setup), scenario.simulate(slow_setup)
    np.testing.assert_array_equal(fast.state, slow.state)
    np.testing.assert_array_equal(fast.applied, slow.applied)
    # and the current acted: the run differs from calm water by more than the tracking error's scale
    calm = load_scenario("otter-eight").with_changes("scenario", duration=10.0).run()[0]
    assert np.max(np.abs(fast.state[:, :2] - calm.state[:, :2])) > 0.3  # measured 0.77 m


class _Broken(Current):
    """A current whose value is not finite."""

    def current(self, t, q):
        return (math.nan, 0.0)


def test_a_non_finite_current_is_refused_on_the_float_write():
    setup = _with_current("otter-eight", 10.0, speed=0.3, direction_deg=30.0).build()
    with pytest.raises(SimulationError, match="non-finite current"):
        setup.plant.vessel.apply_environment(_Broken(speed=0.1))


@pytest.mark.parametrize("name", ["otter-eight", "eight"])
def test_a_constant_current_written_once_a_period_is_the_run_written_every_step(name):
    """Under a load with ``constant_flow`` (a constant current alone) a native hull's loop writes the current once a
    control period (:func:`mjship.core.loop.vessel_advance`) and steps its sub-steps in one ``mj_step`` call; what
    it writes is what every step's write gave, so the log is the per-step general path's, bit for bit."""
    scenario = _with_current(name, 20.0, speed=0.3, direction_deg=-30.0)
    fast_setup, slow_setup = scenario.build(), scenario.build()
    assert fast_setup.load.constant_flow and fast_setup.plant.vessel.native
    slow_vessel = slow_setup.plant.vessel
    slow_vessel.constant_flow_writer = None  # the per-step path: the load before every mj_step
    slow_vessel.apply_environment = lambda load: Vessel.apply_environment(slow_vessel, load)
    fast_vessel, asked = fast_setup.plant.vessel, []
    fast_vessel.apply_environment = lambda load: asked.append(load)  # the once-a-period path never asks it
    fast, slow = scenario.simulate(fast_setup), scenario.simulate(slow_setup)
    assert not asked
    np.testing.assert_array_equal(fast.state, slow.state)
    np.testing.assert_array_equal(fast.applied, slow.applied)
    calm = load_scenario(name).with_changes("scenario", duration=20.0).run()[0]
    assert np.max(np.abs(fast.state[:, :2] - calm.state[:, :2])) > 0.1  # the current acted


def test_which_loads_are_a_constant_flow():
    """Only loads with no force whose current is the same at every time: calm water and a constant current."""
    from mjship.environment.loads import Calm, ConstantLoad, SumOfLoads

    steady, varying = Current(speed=0.3), Current(speed=0.3, speed_std=0.05)
    assert Calm().constant_flow and steady.constant_flow and not varying.constant_flow
    assert SumOfLoads([Calm(), steady]).constant_flow
    assert not SumOfLoads([steady, ConstantLoad([1.0, 0.0, 0.0])]).constant_flow
    assert not SumOfLoads([steady, varying]).constant_flow

    class Ramp(Current):  # a current of its own making: not known to be constant
        def current(self, t, q):
            return (0.03 * t, 0.0)

    class Gust(Calm):  # calm water with a force of its own
        def __call__(self, t, q, nu):
            return (1.0, 0.0, 0.0)

    assert not Ramp(speed=0.0).constant_flow and not Gust().constant_flow


def test_a_non_finite_constant_current_is_refused_by_its_writer():
    setup = _with_current("otter-eight", 10.0, speed=0.3, direction_deg=30.0).build()
    with pytest.raises(SimulationError, match="non-finite current"):
        setup.plant.vessel.constant_flow_writer(_Broken(speed=0.1))


def test_a_varying_current_is_written_before_every_physics_step():
    """A Gauss-Markov current is not a constant flow: the native hull's loop writes it before every step."""
    scenario = _with_current("otter-eight", 5.0, speed=0.3, direction_deg=30.0, speed_std=0.05, time_constant=10.0)
    setup = scenario.build()
    vessel, asked = setup.plant.vessel, []
    write = vessel.apply_environment
    vessel.apply_environment = lambda load: (asked.append(load), write(load))
    assert not setup.load.constant_flow
    scenario.simulate(setup)
    assert len(asked) == round(5.0 / setup.plant.model.opt.timestep)  # 250 steps of 0.02 s
