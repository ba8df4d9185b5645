"""mjship's loops step without MuJoCo's timer callback and put the user's back (mjship.core.timer)."""

from __future__ import annotations

import threading

import mujoco
import numpy as np
import pytest

from mjship.core import timer as timer_module
from mjship.core.simulate import simulate
from mjship.core.timer import untimed
from mjship.scenario.scenario import load_scenario

SECONDS = 2.0  # 20 control periods of 20 steps: enough to see a timer, cheap


@pytest.fixture(scope="module")
def eight():
    scenario = load_scenario("eight").with_changes("scenario", duration=SECONDS)
    return scenario, scenario.build()


def run(eight, **kwargs):
    scenario, setup = eight
    s = scenario.settings
    return simulate(
        setup.plant,
        kwargs.pop("controller", setup.controller),
        setup.reference,
        duration=s["duration"],
        control_period=s["control_period"],
        q0=setup.q0,
        nu0=setup.nu0,
        **kwargs,
    )


class CountingClock:
    """A user's timer callback: a clock that advances 1 s a call, counting its calls."""

    def __init__(self):
        self.calls = 0

    def __call__(self) -> float:
        self.calls += 1
        return float(self.calls)


@pytest.fixture
def user_clock():
    """A user's own ``mjcb_time`` for the test, and the process's back after it."""
    cell = timer_module._library_cell()
    before = cell.value if cell is not None else None
    clock = CountingClock()
    mujoco.set_mjcb_time(clock)
    yield clock
    mujoco.set_mjcb_time(None)
    if cell is not None:
        cell.value = before


def step_calls(clock: CountingClock, model, data) -> int:
    """How many times one mj_step calls the installed timer."""
    before = clock.calls
    mujoco.mj_step(model, data)
    return clock.calls - before


def test_a_run_steps_without_the_users_timer_and_gives_it_back(eight, user_clock):
    plant = eight[1].plant
    assert step_calls(user_clock, plant.model, plant.data) > 0  # the callback is live before the run
    calls = user_clock.calls
    log = run(eight)
    assert user_clock.calls == calls  # not one call in 400 physics steps
    assert mujoco.get_mjcb_time() is user_clock
    assert step_calls(user_clock, plant.model, plant.data) > 0  # and live again after it
    assert log.state.shape[0] == round(SECONDS / 0.1) + 1


def test_the_users_timer_comes_back_after_an_exception_in_the_run(eight, user_clock):
    scenario, setup = eight
    controller = setup.controller

    def failing(t, state, reference):
        if t > 0.5:
            raise ZeroDivisionError("a controller's bug")
        return controller(t, state, reference)

    failing.reset = controller.reset
    with pytest.raises(ZeroDivisionError):
        run(eight, controller=failing)
    assert mujoco.get_mjcb_time() is user_clock
    assert step_calls(user_clock, setup.plant.model, setup.plant.data) > 0


def test_the_raw_pointer_is_restored_exactly(eight):
    """Whatever is there (the bindings' C timer, or NULL after a lean process) is there after a run."""
    cell = timer_module._library_cell()
    if cell is None:
        pytest.skip("the MuJoCo library is not found: the API fallback has no raw pointer to compare")
    before = cell.value
    try:
        for value in (before, None):
            cell.value = value
            run(eight)
            assert cell.value == value
    finally:
        cell.value = before


def test_data_timer_stays_zero_inside_a_run_and_counts_with_timer_true(eight, user_clock, monkeypatch):
    plant = eight[1].plant
    steps = round(SECONDS / plant.model.opt.timestep)
    step = int(mujoco.mjtTimer.mjTIMER_STEP)
    run(eight)  # mj_resetData at the start zeroes data.timer; the count is MuJoCo's own, the duration the clock's
    assert plant.data.timer[step].number == steps
    assert plant.data.timer[step].duration == 0.0
    for keep in ({"timer": True}, {}):
        if not keep:
            monkeypatch.setenv("MJSHIP_TIMER", "1")
        calls = user_clock.calls
        run(eight, **keep)
        assert plant.data.timer[step].number == steps
        # each step reads the counting clock at least at its start and end: >= 1 s a step
        assert plant.data.timer[step].duration >= steps
        assert user_clock.calls - calls >= 2 * steps


def test_a_bad_mjship_timer_is_named_before_the_loop(eight, monkeypatch):
    monkeypatch.setenv("MJSHIP_TIMER", "yes")
    eight[1].plant.data.time = 123.0
    with pytest.raises(ValueError, match=r"^MJSHIP_TIMER must be 0 or 1, got 'yes'$"):
        run(eight)
    assert eight[1].plant.data.time == 123.0  # the plant was not even reset


def test_nested_and_concurrent_blocks_restore_once_at_the_end(user_clock):
    cell = timer_module._library_cell()
    if cell is None:
        pytest.skip("the MuJoCo library is not found")
    installed = cell.value
    inside, release = threading.Event(), threading.Event()

    def other_thread():
        with untimed():
            inside.set()
            release.wait(5.0)

    thread = threading.Thread(target=other_thread)
    with untimed():
        assert cell.value is None
        thread.start()
        assert inside.wait(5.0)
        with untimed():
            assert cell.value is None
        assert cell.value is None  # the inner block left it NULL: the outer one still runs
    assert cell.value is None  # and the other thread's block too
    release.set()
    thread.join(5.0)
    assert cell.value == installed
    assert mujoco.get_mjcb_time() is user_clock


def test_the_api_fallback_restores_the_users_callback(user_clock, monkeypatch):
    """Without the library's address: mj_resetCallbacks (no other callback is set), then the user's back."""
    monkeypatch.setattr(timer_module, "_cell", None)
    monkeypatch.setattr(timer_module, "_looked_up", True)
    model = mujoco.MjModel.from_xml_string(
        "<mujoco><worldbody><body><freejoint/><geom size='.1'/></body></worldbody></mujoco>"
    )
    data = mujoco.MjData(model)
    mujoco.set_mjcb_time(user_clock)  # (making an MjData reinstalls the bindings' timer on mujoco 3.x)
    with untimed():  # (get_mjcb_time() keeps its record of the callback: the call count is the fact)
        assert step_calls(user_clock, model, data) == 0
    assert mujoco.get_mjcb_time() is user_clock
    assert step_calls(user_clock, model, data) > 0


def test_the_applied_force_is_the_command_clipped_to_the_actuator_limits():
    """The plain-float loop clamps the command itself; np.clip of the logged command to the model's
    ctrlrange is the independent answer (exact: min and max round nothing).  Paper B 4.4's 5.5 m
    circle drives the thrusters into their limits."""
    scenario = load_scenario("paper-b-4.4-circle-5.5").with_changes("scenario", duration=10.0)
    log, setup = scenario.run()
    plant = setup.plant
    assert plant.vessel.state_floats  # the plain-float loop
    limits = plant.model.actuator_ctrlrange[plant.vessel.index.ctrl_slice]
    assert np.array_equal(log.applied, np.clip(log.command, limits[:, 0], limits[:, 1]))
    assert np.any(log.applied != log.command)  # the limits bound somewhere
