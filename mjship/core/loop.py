"""The closed-loop kernel: the zero-order-hold timing of every loop in mjship, written once.

The controller is called every control period ``Ts``; its command is held over the
``Ts / dt`` physics steps in between, the loads recomputed before every step; the
state is logged at every period, the clock set to ``i Ts`` after period ``i`` (no
drift from summing ``dt``).  :func:`run_periods` is that loop; :class:`Clock` its
timing.  :func:`mjship.core.simulate.simulate` (one hull),
:func:`mjship.core.batch_sim.simulate_batch` (a fleet) and the suite's
``Physics.step`` (dm_control drives the periods, :func:`vessel_advance` the sub-steps) use them.

The native fast path (:mod:`mjship.native`) lives here too: where a hull's hydrodynamics
run inside MuJoCo and the environment does not change within a period (calm water, or a
constant current alone: written once a period), :func:`vessel_advance` advances a whole
period with one ``mj_step(model, data, n)``, the same sub-steps without a Python round
trip; the times handed to ``sample`` are plain floats.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from typing import Callable

import mujoco
import numpy as np

from mjship.core.timer import untimed


def substeps(timestep: float, period: float) -> int:
    """Physics steps per control period; the timestep must divide the period."""
    for name, value in (("timestep", timestep), ("control_period", period)):
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
            raise ValueError(f"{name} must be a positive finite number, got {value!r}")
    n = round(period / timestep)
    if n < 1 or abs(n * timestep - period) > 1e-9 * period:
        raise ValueError(f"timestep {timestep:g} s does not divide the control period {period:g} s")
    return n


def control_steps(duration: float, period: float, *, name: str = "duration") -> int:
    """Number of control periods in ``duration``; it must be a whole number of them."""
    n = round(duration / period)
    if n < 1 or abs(n * period - duration) > 1e-9 * duration:
        raise ValueError(f"{name} {duration:g} s is not a whole number of control periods {period:g} s")
    return n


@dataclasses.dataclass(frozen=True)
class Clock:
    """The timing of a sampled run: ``periods`` control periods of ``period`` [s], each
    ``substeps`` physics steps of ``timestep`` [s]."""

    timestep: float
    period: float
    periods: int
    substeps: int

    @classmethod
    def of(cls, timestep: float, period: float, duration: float, *, name: str = "duration") -> Clock:
        """The clock of a run; ``ValueError`` unless the timestep divides the period and the period the duration."""
        n_sub = substeps(timestep, period)
        return cls(timestep, period, control_steps(duration, period, name=name), n_sub)

    @property
    def times(self) -> np.ndarray:
        """``(periods + 1,)`` logging times ``i Ts`` [s]."""
        return np.arange(self.periods + 1) * self.period


def hold(n: int, substep: Callable[[], None]) -> None:
    """``n`` physics steps with the command held: ``substep()`` recomputes the loads and steps once."""
    for _ in range(n):
        substep()


def run_periods(
    clock: Clock,
    *,
    sample: Callable[[int, float], bool | None],
    substep: Callable[[], None] | None = None,
    end_period: Callable[[int, float], None],
    progress=None,
    advance: Callable[[int], None] | None = None,
    timer: bool | None = None,
) -> int:
    """The zero-order-hold loop; returns how many periods ran.

    For each period ``i``: ``sample(i, t_i)`` measures, calls the controller and sets the held
    command (returning ``False`` ends the run there); ``clock.substeps`` sub-steps run with it
    held -- ``advance(n)`` where given (:func:`vessel_advance`), else :func:`hold` of ``substep``;
    ``end_period(i, t_{i+1})`` checks the physics and sets the clock; ``progress(i + 1, periods)``
    if given.  The times are plain floats ``i Ts``.

    The periods run without MuJoCo's timer callback (:func:`mjship.core.timer.untimed`:
    ``data.timer`` durations stay zero) unless ``timer`` is true (or ``MJSHIP_TIMER=1``).
    """
    if advance is None:
        if substep is None:
            raise TypeError("run_periods needs substep or advance")
        step_once = substep

        def advance(n: int) -> None:
            hold(n, step_once)

    times = clock.times.tolist()
    n_sub = clock.substeps
    with untimed(timer):
        for i in range(clock.periods):
            if sample(i, times[i]) is False:
                return i
            advance(n_sub)
            end_period(i, times[i + 1])
            if progress is not None:
                progress(i + 1, clock.periods)
    return clock.periods


def vessel_substep(vessel, load, model, data) -> Callable[[], None]:
    """One physics sub-step of a MuJoCo hull: the load (and current) at this time and state, then ``mj_step``."""
    apply_environment = vessel.apply_environment
    if getattr(vessel, "_wrench_map", False) is None:  # the Python path's constant wrench map, made now:
        vessel.wrench_from_qfrc([0.0] * (vessel.index.dof_slice.stop - vessel.index.dof_slice.start))
        # (it makes an MjData, which on mujoco 3.x reinstalls the bindings' timer: not inside the loop)

    def substep() -> None:
        apply_environment(load)
        mujoco.mj_step(model, data)

    return substep


def vessel_advance(vessel, load, model, data) -> Callable[[int], None]:
    """``advance(n)``: ``n`` physics sub-steps of a MuJoCo hull with the command held.

    A hull whose hydrodynamics MuJoCo evaluates itself (``vessel.native``, :mod:`mjship.native`)
    in calm water (``load is None``) has nothing to write from Python between steps: its
    environment channels are cleared once here and ``advance(n)`` is one ``mj_step(model, data, n)``;
    under a load with ``constant_flow`` (a constant current alone) ``advance(n)`` writes the current
    (the vessel's ``constant_flow_writer``: the values every step's write would give) and then makes
    that one call.  Otherwise it is :func:`hold` of :func:`vessel_substep` (the load before every
    ``mj_step``).
    """
    if load is None and getattr(vessel, "native", False):
        vessel.apply_environment(None)
        return functools.partial(mujoco.mj_step, model, data)  # engine(n): mj_step(model, data, n)
    writer = getattr(vessel, "constant_flow_writer", None) if getattr(load, "constant_flow", False) else None
    if writer is not None and getattr(vessel, "native", False):
        write, step = writer(load), mujoco.mj_step  # a constant current alone: written once a period

        def engine(n: int) -> None:
            write()
            step(model, data, n)

        return engine
    substep = vessel_substep(vessel, load, model, data)

    def python(n: int) -> None:
        hold(n, substep)

    return python
