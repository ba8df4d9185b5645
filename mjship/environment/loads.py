"""Environmental loads on the hull, as body-frame generalised forces: paper B's disturbance, constant
loads and their sums, on the interface of :mod:`mjship.core.loads` (:class:`EnvironmentLoad`: what a
load is, how it draws its randomness, and the current it may describe).  The wind, wave and
current models of :mod:`mjship.environment` follow that interface.
"""

from __future__ import annotations

import math
from typing import Protocol

import numpy as np

from mjship.core.frames import world_to_body
from mjship.core.loads import EnvironmentLoad


class DiagonalMasses(Protocol):
    """What :class:`PaperBDisturbance` reads of a plant's parameters: the diagonal of its mass matrix
    (e.g. the CyberShip's ``PlanarShipParams``, or any vessel's parameters that have one)."""

    m11: float
    m22: float
    m33: float


class Calm(EnvironmentLoad):
    """No environmental load."""

    needs_state = False

    @property
    def constant_flow(self) -> bool:  # no force, no current (EnvironmentLoad); a subclass that adds one is not
        return type(self).__call__ is Calm.__call__ and type(self).current is EnvironmentLoad.current

    def __call__(self, t, q, nu):
        return None


class ConstantLoad(EnvironmentLoad):
    """A steady load ``[X, Y, N]``, fixed in the body frame or in the world frame.

    In the world frame ``(X, Y)`` are North/East-type axes ``(x, y)``: the hull
    feels them rotated by ``-psi``; ``N`` is a moment about the vertical.

    ``force`` of shape ``(n, 3)`` makes the load batched: one row per hull of a
    fleet, evaluated on ``(n, 3)`` states (:func:`mjship.core.batch_sim.simulate_batch`).
    """

    def __init__(self, force, *, frame: str = "body"):
        force = np.asarray(force, float)
        if force.shape[-1:] != (3,) or force.ndim > 2 or not np.all(np.isfinite(force)):
            raise ValueError(f"constant load needs three finite components [X, Y, N], got {force!r}")
        if frame not in ("body", "world"):
            raise ValueError(f"frame must be 'body' or 'world', got {frame!r}")
        self.frame = frame
        self.batched = force.ndim == 2
        if self.batched:
            self.force = force.copy()
            self.needs_state = frame == "world"
        else:
            self.force = tuple(force.tolist())

    def __call__(self, t, q, nu):
        if self.batched:
            if self.frame == "body":
                return self.force
            fx, fy, n = self.force.T
            x, y = world_to_body(fx, fy, np.cos(q[:, 2]), np.sin(q[:, 2]))
            return np.stack([x, y, n], axis=1)
        fx, fy, n = self.force
        if self.frame == "body":
            return self.force
        c, s = math.cos(q[2]), math.sin(q[2])
        return (c * fx + s * fy, -s * fx + c * fy, n)

    def take(self, indices) -> ConstantLoad:
        """The batched load of hulls ``indices`` only."""
        return ConstantLoad(self.force[indices], frame=self.frame)


class PaperBDisturbance(EnvironmentLoad):
    """Paper B 4.4 (eq. 32): ``Twu = 0.005 m11 rand``, ``Twv = 0.0025 m22 rand``, ``Twr = 0.02 m33 rand``.

    ``rand`` is uniform on [0, 1] (non-zero mean), drawn anew every ``hold``
    seconds (the control period, as in the paper's sampled simulation) and held
    in between.  ``m11, m22, m33`` are the plant's.

    :meth:`batched` makes the load of a fleet: hull ``i`` with its own amplitudes and
    its own generator ``default_rng(seeds[i])``, drawn exactly as the single-hull load
    draws from the run's generator, so each hull sees the same loads bit for bit.
    """

    needs_state = False

    def __init__(self, params: DiagonalMasses, *, hold: float, scale=(0.005, 0.0025, 0.02)):
        if not hold > 0:
            raise ValueError(f"disturbance hold time must be positive, got {hold!r}")
        self.amplitude = np.array(scale, float) * [params.m11, params.m22, params.m33]
        self.hold = float(hold)
        self.seeds: list[int] | None = None
        self._table = None

    @classmethod
    def batched(cls, amplitude, *, hold: float, seeds) -> PaperBDisturbance:
        """The load of ``n`` hulls: ``amplitude`` ``(n, 3)`` = ``scale * [m11, m22, m33]`` of each
        hull [N, N, N m], hull ``i`` seeded by ``seeds[i]``."""
        if not hold > 0:
            raise ValueError(f"disturbance hold time must be positive, got {hold!r}")
        load = cls.__new__(cls)
        load.amplitude = np.asarray(amplitude, float)
        load.hold = float(hold)
        load.seeds = [int(s) for s in seeds]
        if load.amplitude.shape != (len(load.seeds), 3):
            raise ValueError(f"amplitude must be ({len(load.seeds)}, 3), got {load.amplitude.shape}")
        load._table = None
        return load

    def reset(self, rng, duration):
        """Draw the run's table from ``rng`` (a batched load draws from its seeds and ignores ``rng``)."""
        n = int(math.ceil(duration / self.hold)) + 2
        if self.seeds is not None:
            per_sample = [
                np.random.default_rng(seed).uniform(0.0, 1.0, size=(n, 3)) * amp
                for seed, amp in zip(self.seeds, self.amplitude)
            ]
            self._table = np.stack(per_sample, axis=1)  # (rows, n, 3)
            return
        self._table = rng.uniform(0.0, 1.0, size=(n, 3)) * self.amplitude
        self._rows = self._table.tolist()

    def __call__(self, t, q, nu):
        # The small offset keeps t = k * hold (up to round-off) in sample k.
        if self.seeds is not None:
            return self._table[int(t / self.hold + 1e-9)]
        return self._rows[int(t / self.hold + 1e-9)]

    def take(self, indices) -> PaperBDisturbance:
        """The batched load of hulls ``indices`` only, with what it has drawn."""
        out = PaperBDisturbance.batched(self.amplitude[indices], hold=self.hold, seeds=np.asarray(self.seeds)[indices])
        out._table = None if self._table is None else self._table[:, indices]
        return out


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
        self.constant_flow = all(getattr(load, "constant_flow", False) for load in self.loads)

    def reset(self, rng, duration):
        for load in self.loads:
            load.reset(rng, duration)

    def current(self, t, q):
        return add_up(load.current(t, q) for load in self._currents)

    def __call__(self, t, q, nu):
        return add_up(load(t, q, nu) for load in self.loads)

    def low_frequency(self) -> SumOfLoads:
        return SumOfLoads([load.low_frequency() for load in self.loads])

    def take(self, indices) -> SumOfLoads:
        """The batched loads of hulls ``indices`` only."""
        return SumOfLoads([load.take(indices) for load in self.loads])
