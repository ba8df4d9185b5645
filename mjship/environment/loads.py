"""Environmental loads on the hull, as body-frame generalised forces.

A load model is built once, ``reset(rng, duration)`` at the start of a run (it
draws all its randomness there, from the run's seeded generator, so a run is
reproducible bit for bit), and called as ``load(t, q, nu) -> tau_env`` with the
body-frame load ``[X, Y, N]`` [N, N, N m] every physics step.

A load with ``has_current = True`` also describes an ocean current:
``load.current(t, q) -> [Vx, Vy]`` [m/s] in the world frame, which the vessel
model uses through the relative velocity ``nu - nu_c`` (not as a force).  The
wind, wave and current models of :mod:`mjship.environment` follow this interface.
"""

from __future__ import annotations

import abc
import math

import numpy as np

from mjship.vessels.cybership.params import PlanarShipParams


class EnvironmentLoad(abc.ABC):
    """Base of every environmental load model.

    ``needs_state`` is False for loads that ignore ``(q, nu)``; the simulator
    then passes ``None`` and skips forming them.
    """

    needs_state = True
    has_current = False

    def reset(self, rng: np.random.Generator, duration: float) -> None:
        """Draw what the run needs from ``rng``; default: nothing."""

    def current(self, t: float, q):
        """World-frame current velocity ``[Vx, Vy]`` [m/s], or ``None`` (no current)."""
        return None

    @abc.abstractmethod
    def __call__(self, t: float, q, nu):
        """Body-frame load ``[X, Y, N]`` at time ``t`` for the hull state ``(q, nu)``."""


class Calm(EnvironmentLoad):
    """No environmental load."""

    needs_state = False

    def __call__(self, t, q, nu):
        return None


class ConstantLoad(EnvironmentLoad):
    """A steady load ``[X, Y, N]``, fixed in the body frame or in the world frame.

    In the world frame ``(X, Y)`` are North/East-type axes ``(x, y)``: the hull
    feels them rotated by ``-psi``; ``N`` is a moment about the vertical.
    """

    def __init__(self, force, *, frame: str = "body"):
        force = np.asarray(force, float)
        if force.shape != (3,) or not np.all(np.isfinite(force)):
            raise ValueError(f"constant load needs three finite components [X, Y, N], got {force!r}")
        if frame not in ("body", "world"):
            raise ValueError(f"frame must be 'body' or 'world', got {frame!r}")
        self.force, self.frame = tuple(force.tolist()), frame

    def __call__(self, t, q, nu):
        fx, fy, n = self.force
        if self.frame == "body":
            return self.force
        c, s = math.cos(q[2]), math.sin(q[2])
        return (c * fx + s * fy, -s * fx + c * fy, n)


class PaperBDisturbance(EnvironmentLoad):
    """Paper B 4.4 (eq. 32): ``Twu = 0.005 m11 rand``, ``Twv = 0.0025 m22 rand``, ``Twr = 0.02 m33 rand``.

    ``rand`` is uniform on [0, 1] (non-zero mean), drawn anew every ``hold``
    seconds (the control period, as in the paper's sampled simulation) and held
    in between.  ``m11, m22, m33`` are the plant's.
    """

    needs_state = False

    def __init__(self, params: PlanarShipParams, *, hold: float, scale=(0.005, 0.0025, 0.02)):
        if not hold > 0:
            raise ValueError(f"disturbance hold time must be positive, got {hold!r}")
        self.amplitude = np.array(scale, float) * [params.m11, params.m22, params.m33]
        self.hold = float(hold)
        self._table = None

    def reset(self, rng, duration):
        n = int(math.ceil(duration / self.hold)) + 2
        self._table = rng.uniform(0.0, 1.0, size=(n, 3)) * self.amplitude
        self._rows = self._table.tolist()

    def __call__(self, t, q, nu):
        # The small offset keeps t = k * hold (up to round-off) in sample k.
        return self._rows[int(t / self.hold + 1e-9)]


def add_up(values):
    """Sum of the loads that are not ``None`` (``None`` when all are)."""
    total = None
    for value in values:
        if value is not None:
            total = np.asarray(value, float) if total is None else total + value
    return total


class SumOfLoads(EnvironmentLoad):
    """Several load models acting together; their loads add."""

    def __init__(self, loads):
        self.loads = list(loads)
        self.needs_state = any(getattr(load, "needs_state", True) for load in self.loads)
        self._currents = [load for load in self.loads if getattr(load, "has_current", False)]
        self.has_current = bool(self._currents)

    def reset(self, rng, duration):
        for load in self.loads:
            load.reset(rng, duration)

    def current(self, t, q):
        return add_up(load.current(t, q) for load in self._currents)

    def __call__(self, t, q, nu):
        return add_up(load(t, q, nu) for load in self.loads)
