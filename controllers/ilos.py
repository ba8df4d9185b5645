"""Integral line-of-sight guidance (Børhaug, Pavlov & Pettersen 2008; Fossen 2011, ch. 10).

On leg ``k`` with angle ``gamma_k`` and cross-track error ``e`` (left positive,
as in :mod:`mjship.controllers.los`)::

    psi_o = gamma_k - atan((e + sigma y_i) / Delta)
    y_i'  = Delta e / ((e + sigma y_i)^2 + Delta^2)

``Delta`` [m] is the lookahead distance, ``sigma`` [-] the integral gain
(``sigma = 0``: plain lookahead LOS, :class:`mjship.controllers.los.LookaheadLOS`).
The integral state absorbs whatever keeps the ship off the line: in a steady
cross current ``V_c`` (to the left of the leg) the equilibrium is ``e = 0`` with
the ship crabbing at ``psi - gamma = -asin(V_c / U)`` (``U`` the speed through the
water, no hull drift), i.e. ``sigma y_i = Delta tan(asin(V_c / U))``
(:func:`equilibrium_integral`).  Plain LOS leaves the offset
``e = Delta tan(asin(V_c / U))`` instead (:func:`plain_los_offset`).

The integral is advanced once a call by the control ``period`` (forward Euler),
clamped to ``|sigma y_i| <= windup Delta``, frozen while ``|e| > band``
(anti-windup: the approach and the turns do not charge it) and set to zero when
the leg changes.  Legs switch at per-waypoint ``switch_distances`` before the
waypoint (a wheel-over point, :mod:`mjship.controllers.wheel_over`) or a scalar
``switch_distance``.

Pure numpy: nothing here imports mujoco or mjship.
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from .los import GuidanceOutput, LookaheadLOS, Route


def equilibrium_integral(current_cross: float, speed: float, *, lookahead: float, sigma: float) -> float:
    """``y_i`` at the ILOS equilibrium ``e = 0`` in a cross current ``current_cross`` [m/s] (left +)."""
    return lookahead / sigma * math.tan(math.asin(current_cross / speed))


def plain_los_offset(current_cross: float, speed: float, *, lookahead: float) -> float:
    """Steady cross-track error [m] of plain lookahead LOS in that current (the same crab angle)."""
    return lookahead * math.tan(math.asin(current_cross / speed))


class IntegralLOS(LookaheadLOS):
    """ILOS on a waypoint :class:`Route` (module doc).

    Parameters
    ----------
    route : the waypoints.
    lookahead : ``Delta`` [m] > 0.
    sigma : integral gain ``sigma`` >= 0 [-].
    period : the time between calls [s] (the control period).
    switch_distance : one switching distance [m] for every waypoint, or
    switch_distances : one per inner waypoint (``route.legs - 1`` values) [m].
    windup : bound of ``|sigma y_i| / Delta`` (default 1: up to a 45 deg crab).
    band : the integral runs only while ``|e| <= band`` [m] (default ``Delta / 4``):
        no wind-up while the ship approaches the path or turns onto a new leg.
    """

    def __init__(
        self,
        route: Route,
        *,
        lookahead: float,
        sigma: float,
        period: float,
        switch_distance: float = 0.0,
        switch_distances: Sequence[float] | None = None,
        windup: float = 1.0,
        band: float | None = None,
    ):
        super().__init__(route, lookahead=lookahead, switch_distance=switch_distance)
        if not (math.isfinite(sigma) and sigma >= 0):
            raise ValueError(f"sigma must be non-negative, got {sigma}")
        if not (math.isfinite(period) and period > 0):
            raise ValueError(f"period must be positive, got {period}")
        if not windup > 0:
            raise ValueError(f"windup must be positive, got {windup}")
        if switch_distances is not None:
            sd = np.asarray(switch_distances, float)
            if sd.shape != (max(route.legs - 1, 0),) or np.any(sd < 0) or not np.all(np.isfinite(sd)):
                raise ValueError(f"switch_distances needs {route.legs - 1} non-negative values [m], got {sd}")
            self.switch_distances = sd
        else:
            self.switch_distances = np.full(max(route.legs - 1, 0), float(switch_distance))
        self.sigma, self.period, self.windup = float(sigma), float(period), float(windup)
        self.band = lookahead / 4.0 if band is None else float(band)
        if not self.band > 0:
            raise ValueError(f"band must be positive, got {band}")
        self.integral = 0.0
        self._switch_floats = self.switch_distances.tolist()

    def reset(self) -> None:
        super().reset()
        self.integral = 0.0

    def _advance(self, position) -> tuple[float, float]:
        r = self.route
        s, e = r.leg_frame(self.leg, position)
        while self.leg < r.legs - 1 and s >= r.length[self.leg] - self.switch_distances[self.leg]:
            self.leg += 1
            self.integral = 0.0
            s, e = r.leg_frame(self.leg, position)
        return s, e

    def __call__(self, position, velocity) -> GuidanceOutput:
        s, e = self._advance(position)
        _, e_dot = self._cross_rate(self.leg, velocity)
        delta, sigma = self.lookahead, self.sigma
        z = e + sigma * self.integral
        den = z * z + delta * delta
        yi_dot = delta * e / den if sigma > 0 and abs(e) <= self.band else 0.0
        psi_o = self.route.gamma[self.leg] - math.atan(z / delta)
        rate = -delta / den * (e_dot + sigma * yi_dot)
        if sigma > 0:
            bound = self.windup * delta / sigma
            self.integral = min(max(self.integral + self.period * yi_dot, -bound), bound)
        target = self.route.waypoints[self.leg] + (s + delta) * self.route.tangent[self.leg]
        return GuidanceOutput(psi_o, rate, e, self.leg, tuple(target))

    def guide_floats(self, x: float, y: float, vx: float, vy: float) -> tuple:
        """:meth:`LookaheadLOS.guide_floats` for ILOS (the integral advances as in :meth:`__call__`)."""
        leg = self.leg
        _, e, (_, _, tx, ty, _, gamma) = self._advance_floats(x, y)
        if self.leg != leg:
            self.integral = 0.0
        e_dot = -vx * ty + vy * tx
        delta, sigma = self.lookahead, self.sigma
        z = e + sigma * self.integral
        den = z * z + delta * delta
        yi_dot = delta * e / den if sigma > 0 and abs(e) <= self.band else 0.0
        psi_o = gamma - math.atan(z / delta)
        rate = -delta / den * (e_dot + sigma * yi_dot)
        if sigma > 0:
            bound = self.windup * delta / sigma
            self.integral = min(max(self.integral + self.period * yi_dot, -bound), bound)
        return psi_o, rate, e, self.leg, False
