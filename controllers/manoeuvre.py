"""Open-loop rudder manoeuvres: a rudder step (turning circle) and the zig-zag test.

Commands are ``[delta_c]`` or ``[delta_c, *hold]`` (e.g. ``hold = [n_c]`` keeps a
propeller command constant) with ``delta_c`` the rudder command [rad].  States
are read by index, so the same controller drives any rudder ship whose measured
state has a heading entry.
"""

from __future__ import annotations

import math

import numpy as np


class RudderStep:
    """Rudder amidships until ``at``, then ``rudder`` [rad] (turning-circle test).

    Parameters
    ----------
    rudder : rudder command after the execute [rad].
    at : execute time [s].
    hold : further commands held constant (e.g. ``[n_c]`` [rpm]), shape ``(k,)``.
    period : control period [s].
    """

    def __init__(self, *, rudder: float, at: float = 0.0, hold=(), period: float):
        if not (math.isfinite(rudder) and math.isfinite(at) and at >= 0):
            raise ValueError(
                f"rudder step needs a finite rudder angle and an execute time >= 0, got {rudder!r}, {at!r}"
            )
        self.rudder, self.at, self.period = float(rudder), float(at), float(period)
        self.hold = [float(h) for h in hold]

    def reset(self) -> None:
        """A step has no memory."""

    def __call__(self, t, state=None, reference=None) -> np.ndarray:
        delta = self.rudder if t >= self.at - 1e-9 * self.period else 0.0
        return np.array([delta, *self.hold])


class ZigZag:
    """The zig-zag manoeuvre ``rudder / heading`` (e.g. 10/10, 20/20), ITTC 7.5-04-02-01.

    At ``at`` the rudder goes to ``first * rudder``; whenever the heading has
    changed by ``heading`` from the initial heading in the direction the rudder
    turns the ship, the rudder is reversed.  The command is decided once per
    control period from the measured heading.

    Parameters
    ----------
    rudder : rudder angle [rad], > 0.
    heading : heading change that triggers each reversal [rad], > 0.
    heading_index : index of the heading ``psi`` [rad] in the measured state.
    yaw_sign : sign of ``d psi / d delta`` of the plant (-1: a positive rudder turns clockwise).
    first : +1 to start with a positive rudder, -1 for a negative one.
    at : execute time [s].
    hold : further commands held constant, shape ``(k,)``.
    period : control period [s].
    """

    def __init__(
        self,
        *,
        rudder: float,
        heading: float,
        heading_index: int,
        yaw_sign: float,
        first: int = 1,
        at: float = 0.0,
        hold=(),
        period: float,
    ):
        if not (rudder > 0 and heading > 0 and math.isfinite(rudder) and math.isfinite(heading)):
            raise ValueError(f"zig-zag needs positive finite rudder and heading angles, got {rudder!r}, {heading!r}")
        if first not in (1, -1) or yaw_sign not in (1, -1, 1.0, -1.0):
            raise ValueError(f"zig-zag: first and yaw_sign must be +1 or -1, got {first!r}, {yaw_sign!r}")
        if not (math.isfinite(at) and at >= 0):
            raise ValueError(f"zig-zag: execute time must be >= 0, got {at!r}")
        self.rudder, self.heading, self.index = float(rudder), float(heading), int(heading_index)
        self.yaw_sign, self.first, self.at, self.period = float(yaw_sign), int(first), float(at), float(period)
        self.hold = [float(h) for h in hold]
        self.reset()

    def reset(self) -> None:
        self._side = self.first  # sign of the present rudder
        self._psi0 = None
        self.switch_times: list[float] = []

    def __call__(self, t, state, reference=None) -> np.ndarray:
        psi = float(np.asarray(state)[self.index])
        if t < self.at - 1e-9 * self.period:
            return np.array([0.0, *self.hold])
        if self._psi0 is None:
            self._psi0 = psi
        # Heading change in the direction the present rudder turns the ship.
        turned = (psi - self._psi0) * self._side * self.yaw_sign
        if turned >= self.heading:
            self._side = -self._side
            self.switch_times.append(float(t))
        return np.array([self._side * self.rudder, *self.hold])
