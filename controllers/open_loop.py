"""Open-loop command schedules (manoeuvres)."""

from __future__ import annotations

import numpy as np


class CommandSchedule:
    """Piecewise-constant commands: ``command(t) = values[i]`` for ``times[i] <= t < times[i+1]``.

    Parameters
    ----------
    times : (n,) increasing switch times [s]; the first must be 0.
    values : (n, nu) commands held from each switch time on.
    period : control period [s].
    """

    def __init__(self, times, values, *, period: float):
        self.times = np.asarray(times, float)
        self.values = np.asarray(values, float)
        if self.times.ndim != 1 or self.values.ndim != 2 or len(self.times) != len(self.values):
            raise ValueError("schedule needs n switch times and an (n, nu) array of commands")
        if len(self.times) == 0 or self.times[0] != 0.0 or np.any(np.diff(self.times) <= 0):
            raise ValueError("schedule times must start at 0 and strictly increase")
        if not np.all(np.isfinite(self.values)):
            raise ValueError("schedule commands must be finite")
        self.period = float(period)

    def reset(self) -> None:
        """A schedule has no memory."""

    def __call__(self, t, state=None, reference=None) -> np.ndarray:
        # A small tolerance so that a switch at t = k Ts is taken at that step, not the next.
        i = np.searchsorted(self.times, t + 1e-9 * self.period, side="right") - 1
        return self.values[i].copy()
