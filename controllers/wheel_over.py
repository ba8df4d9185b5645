"""Wheel-over points from a ship's turning data: start the turn before the waypoint.

A ship that puts its rudder over at the wheel-over point, a distance ``d``
before the waypoint along the old leg, has after a heading change ``alpha``
moved ``A(alpha)`` ahead (advance) and ``T(alpha)`` sideways (transfer).  It is
on the new leg, which leaves the waypoint at ``alpha`` to the old one, when
``T = (A - d) tan(alpha)``::

    d(alpha) = A(alpha) - T(alpha) / tan(alpha)

(:func:`wheel_over_distance`).  For a ship that turns on a circle of radius
``R`` at once, ``A = R sin(alpha)``, ``T = R (1 - cos(alpha))`` and ``d = R tan(alpha / 2)``;
for ``alpha = 90 deg``, ``d`` is the advance.  The turning data come from a
turning-circle trajectory (:func:`turn_data`), e.g. the manoeuvre module's run
at the rudder the autopilot will use.

Pure numpy: nothing here imports mujoco or mjship.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .los import Route


@dataclasses.dataclass(frozen=True)
class TurnData:
    """Advance and transfer [m] against the heading change [rad] of one turn (increasing)."""

    heading_change: np.ndarray
    advance: np.ndarray
    transfer: np.ndarray

    def at(self, alpha: float) -> tuple[float, float]:
        a = abs(float(alpha))
        if a > self.heading_change[-1]:
            raise ValueError(
                f"the turning data reach {math.degrees(self.heading_change[-1]):.4g} deg of "
                f"heading change, {math.degrees(a):.4g} deg were asked for"
            )
        return (
            float(np.interp(a, self.heading_change, self.advance)),
            float(np.interp(a, self.heading_change, self.transfer)),
        )


def turn_data(t, x, y, psi, *, execute: float = 0.0) -> TurnData:
    """Advance/transfer of a turning trajectory from the execute (position and heading there)."""
    t, x, y, psi = (np.asarray(a, float) for a in (t, x, y, psi))
    i0 = int(np.searchsorted(t, execute))
    psi_u = np.unwrap(psi[i0:])
    change = np.abs(psi_u - psi_u[0])
    c, s = math.cos(psi_u[0]), math.sin(psi_u[0])
    dx, dy = x[i0:] - x[i0], y[i0:] - y[i0]
    adv, tra = c * dx + s * dy, np.abs(-s * dx + c * dy)
    keep = np.concatenate([[True], np.diff(np.maximum.accumulate(change)) > 0])  # strictly increasing part
    last = int(np.argmax(change >= change.max())) + 1
    keep[last:] = False
    return TurnData(change[keep], adv[keep], tra[keep])


def wheel_over_distance(data: TurnData, alpha: float) -> float:
    """``d = A - T / tan(alpha)`` [m] for a heading change ``alpha`` [rad], ``0 < |alpha| < pi``."""
    a = abs(float(alpha))
    if a < 1e-9:
        return 0.0
    if a >= math.pi - 1e-9:
        raise ValueError("a wheel-over point needs a heading change below 180 deg")
    adv, tra = data.at(a)
    return adv - tra / math.tan(a)


def route_course_changes(route: Route) -> np.ndarray:
    """Course change at each inner waypoint [rad] (left positive), ``(legs - 1,)``."""
    g = route.gamma
    return np.remainder(np.diff(g) + math.pi, 2 * math.pi) - math.pi


def route_wheel_over(route: Route, data: TurnData, *, extra: float = 0.0) -> np.ndarray:
    """Wheel-over distances of every inner waypoint [m], each at most the shorter adjacent leg's length."""
    out = []
    for j, alpha in enumerate(route_course_changes(route)):
        d = max(0.0, wheel_over_distance(data, alpha) + extra)
        out.append(min(d, 0.9 * route.length[j], 0.9 * route.length[j + 1]))
    return np.asarray(out, float)
