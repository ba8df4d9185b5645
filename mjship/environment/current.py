"""Ocean current: constant, or slowly varying speed and direction (first-order Gauss-Markov).

The current is uniform in space (irrotational) and acts on the hull through
the relative velocity ``nu_r = nu - nu_c`` (see :mod:`mjship.core.dynamics`), not as a
force: :class:`Current` returns no load and offers ``current(t, q)``, the
water's velocity over ground ``[Vx, Vy]`` [m/s] in the world frame.

Slow variations follow Fossen (Handbook 2021, ch. 10, ocean currents): each of
speed and direction is its mean plus a first-order Gauss-Markov (Ornstein-
Uhlenbeck) process ``dx = -x / T dt + sigma sqrt(2 / T) dW`` with stationary
standard deviation ``sigma`` and time constant ``T``.  It is sampled exactly
(``x_{k+1} = x_k e^{-h/T} + sigma sqrt(1 - e^{-2h/T}) xi_k``) on a grid of step
``h`` in :meth:`Current.reset` and interpolated linearly in between; the speed
is kept non-negative.
"""

from __future__ import annotations

import math

import numpy as np

from mjship.environment.loads import EnvironmentLoad


def gauss_markov(rng: np.random.Generator, *, n: int, step: float, std: float, time_constant: float) -> np.ndarray:
    """``n`` exact samples, ``step`` [s] apart, of a stationary zero-mean Gauss-Markov process.

    The first sample is drawn from the stationary law ``N(0, std^2)``.
    """
    if std == 0.0:
        return np.zeros(n)
    a = math.exp(-step / time_constant)
    xi = rng.standard_normal(n)
    out = np.empty(n)
    out[0] = std * xi[0]
    b = std * math.sqrt(1.0 - a * a)
    for k in range(1, n):
        out[k] = a * out[k - 1] + b * xi[k]
    return out


class Current(EnvironmentLoad):
    """A uniform current of mean ``speed`` [m/s] flowing *towards* ``direction`` [rad].

    ``direction`` is measured in the world frame from the x axis towards y
    (0: the water moves along +x).

    Parameters
    ----------
    speed : mean speed over ground [m/s], >= 0.
    direction : mean direction the water moves towards [rad].
    speed_std : stationary standard deviation of the speed [m/s] (0: constant).
    direction_std : stationary standard deviation of the direction [rad] (0: constant).
    time_constant : Gauss-Markov time constant T [s] of both processes.
    sample_period : grid step h [s] of the sampled processes.
    """

    needs_state = False
    has_current = True

    def __init__(
        self,
        *,
        speed: float,
        direction: float = 0.0,
        speed_std: float = 0.0,
        direction_std: float = 0.0,
        time_constant: float = 300.0,
        sample_period: float = 1.0,
    ):
        for name, value in (("speed", speed), ("speed_std", speed_std), ("direction_std", direction_std)):
            if not (math.isfinite(value) and value >= 0):
                raise ValueError(f"current {name} must be a non-negative finite number, got {value!r}")
        for name, value in (("time_constant", time_constant), ("sample_period", sample_period)):
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"current {name} must be positive, got {value!r}")
        if not math.isfinite(direction):
            raise ValueError(f"current direction must be finite, got {direction!r}")
        self.speed, self.direction = float(speed), float(direction)
        self.speed_std, self.direction_std = float(speed_std), float(direction_std)
        self.time_constant, self.sample_period = float(time_constant), float(sample_period)
        self._constant = (self.speed * math.cos(self.direction), self.speed * math.sin(self.direction))
        self._vx = self._vy = None

    @property
    def varies(self) -> bool:
        return self.speed_std > 0 or self.direction_std > 0

    @property
    def constant_flow(self) -> bool:  # no force; the same current at every time (EnvironmentLoad)
        own = type(self).current is Current.current and type(self).__call__ is Current.__call__
        return own and not self.varies  # (a subclass with its own current or force is not known to be constant)

    def reset(self, rng, duration):
        if not self.varies:
            return
        n = int(math.ceil(duration / self.sample_period)) + 2
        speed = np.maximum(
            self.speed
            + gauss_markov(rng, n=n, step=self.sample_period, std=self.speed_std, time_constant=self.time_constant),
            0.0,
        )
        angle = self.direction + gauss_markov(
            rng, n=n, step=self.sample_period, std=self.direction_std, time_constant=self.time_constant
        )
        self._vx = (speed * np.cos(angle)).tolist()
        self._vy = (speed * np.sin(angle)).tolist()

    def __call__(self, t, q, nu):
        return None  # a current is no force: it enters through the relative velocity

    def current(self, t, q):
        """World-frame current ``[Vx, Vy]`` [m/s] at time ``t`` [s]."""
        if not self.varies:
            return self._constant
        if self._vx is None:
            raise RuntimeError("Current.reset(rng, duration) must be called before a varying current is used")
        s = t / self.sample_period
        k = min(int(s), len(self._vx) - 2)
        w = s - k
        return ((1.0 - w) * self._vx[k] + w * self._vx[k + 1], (1.0 - w) * self._vy[k] + w * self._vy[k + 1])
