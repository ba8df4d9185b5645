"""Station keeping for an underactuated hull: weathervaning with surge thrust and yaw moment.

A hull with a surge thruster and a yaw moment but no sway actuator (paper B's
CyberShip, the Otter with its two fixed propellers) cannot push sideways.  It
can still hold a *position*: its thrust is a force vector whose direction is
the heading.  The controller

1. asks for a world-frame force ``f = f_hat + kp e - kd V`` (PID on the position
   error ``e`` [m] and the velocity over ground ``V`` [m/s]; ``f_hat`` is the
   integral, the estimate of the mean environmental load to be balanced);
2. turns the hull so its axis lies along ``f`` — bow towards ``f`` when ``f``
   points within 90 deg of the *weathervane axis* (the estimated mean load's
   direction, or a given ``heading``), else stern towards it with astern thrust,
   and never more than ``max_deviation`` off that axis — so that at rest the bow
   points into the mean load (weathervaning: the load then has no moment arm and
   no sway component to fight);
3. gives the thrust ``Tu = f . (cos psi, sin psi) + d11 u`` (the part of ``f``
   the hull can produce now) and a yaw moment ``Tr`` from a PD law on the
   heading error (the hull's own yaw damping counted in).

The position loop is designed on the surge mass as a triple pole at
``bandwidth`` [rad/s] (``kd = 3 w m``, ``kp = 3 w^2 m``, ``ki = w^3 m``); the
heading loop as a double pole at ``heading_bandwidth``.  The integral is frozen
while the demand exceeds the thrust limit or the hull is farther than
``integral_band`` from the target (anti-windup).

A DP vessel with a lateral (tunnel) thruster needs none of this; neither the
CyberShip nor the Otter has one.

Pure numpy: nothing here imports mujoco or mjship.
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from .base import POSE_STATES, check_positive, state_indices


def _wrap(a: float) -> float:
    return math.remainder(a, 2 * math.pi)


class WeathervaningStationKeeper:
    """Commands ``[Tu, Tr]`` [N, N m] holding ``target`` (module doc).

    Parameters
    ----------
    target : ``(x, y)`` [m] to hold.
    heading : the weathervane axis [rad] when the mean load's direction is known (a task's target
        heading); None: the load estimate's direction (the current heading while it is small).
    period : control period [s].
    m11, m33 : surge mass [kg] and yaw inertia [kg m^2] (added mass included).
    d11, d33 : linear surge [kg/s] and yaw [kg m^2/s] damping.
    thrust_limit, moment_limit : actuator limits [N], [N m].
    bandwidth, heading_bandwidth : position and heading loop bandwidths [rad/s].
    max_deviation : the heading stays within this of the weathervane axis [rad].
    integral_band : the load estimate integrates only within this distance of the target [m]
        (no wind-up on the way in).
    state_names : the measured state's names (``x, y, psi, u, v, r`` needed).
    """

    def __init__(
        self,
        *,
        target=(0.0, 0.0),
        heading: float | None = None,
        period: float,
        m11: float,
        m33: float,
        d11: float = 0.0,
        d33: float = 0.0,
        thrust_limit: float,
        moment_limit: float,
        bandwidth: float = 0.15,
        heading_bandwidth: float = 1.0,
        max_deviation: float = math.radians(60.0),
        integral_band: float = 0.3,
        state_names: Sequence[str] = POSE_STATES,
        name: str = "weathervane",
    ):
        check_positive(
            period=period,
            m11=m11,
            m33=m33,
            thrust_limit=thrust_limit,
            moment_limit=moment_limit,
            bandwidth=bandwidth,
            heading_bandwidth=heading_bandwidth,
        )
        self._i = state_indices(state_names, "station keeping")
        self.target = np.asarray(target, float)
        self.heading = None if heading is None else float(heading)
        self.period, self.name = float(period), name
        self.m11, self.m33, self.d11, self.d33 = float(m11), float(m33), float(d11), float(d33)
        self.thrust_limit, self.moment_limit = float(thrust_limit), float(moment_limit)
        w, wh = float(bandwidth), float(heading_bandwidth)
        self.kp, self.kd, self.ki = 3 * w * w * m11, 3 * w * m11, w**3 * m11
        # heading loop m33 s^2 + (d33 + kr) s + kh: a double pole at wh (kr >= 0: the hull's own damping
        # is kept when it already damps more)
        self.kh, self.kr = wh * wh * m33, max(0.0, 2 * wh * m33 - d33)
        self.floor = 0.2
        if not 0 < max_deviation <= math.pi / 2:
            raise ValueError(f"max_deviation must lie in (0, pi/2], got {max_deviation!r}")
        if not integral_band > 0:
            raise ValueError(f"integral_band must be positive, got {integral_band!r}")
        self.max_deviation, self.integral_band = float(max_deviation), float(integral_band)
        self.reset()

    def reset(self) -> None:
        self.load = np.zeros(2)  # f_hat [N], world frame
        self.psi_d: float | None = None

    def _axis(self, psi: float) -> float:
        """The weathervane axis: the preferred heading, else the load estimate's direction once it is known."""
        if self.heading is not None:
            return self.heading
        small = 0.05 * self.thrust_limit
        n = float(np.hypot(*self.load))
        if n > small:
            return math.atan2(self.load[1], self.load[0])
        return psi

    def __call__(self, t: float, state, reference=None) -> np.ndarray:
        x, y, psi, u, v, r = (float(state[i]) for i in self._i)
        c, s = math.cos(psi), math.sin(psi)
        e = self.target - np.array([x, y])
        vel = np.array([u * c - v * s, u * s + v * c])
        f = self.load + self.kp * e - self.kd * vel
        saturated = float(np.hypot(*f)) > self.thrust_limit
        if not saturated and float(np.hypot(*e)) <= self.integral_band:
            self.load = self.load + self.period * self.ki * e
        axis = self._axis(psi)
        ca, sa = math.cos(axis), math.sin(axis)
        f_ax, f_lat = float(f[0] * ca + f[1] * sa), float(-f[0] * sa + f[1] * ca)
        # bow (f_ax >= 0) or stern (f_ax < 0) towards f, at most max_deviation off the axis; the
        # floor keeps the direction of a small demand from swinging the hull about
        floor = self.floor * self.thrust_limit
        psi_d = axis + math.copysign(1.0, f_ax) * math.atan(f_lat / max(abs(f_ax), floor)) if f_ax else axis
        psi_d = axis + min(max(_wrap(psi_d - axis), -self.max_deviation), self.max_deviation)
        self.psi_d = psi_d
        tu = float(f[0] * c + f[1] * s) + self.d11 * u
        tr = self.kh * _wrap(psi_d - psi) - self.kr * r
        return np.array(
            [min(max(tu, -self.thrust_limit), self.thrust_limit), min(max(tr, -self.moment_limit), self.moment_limit)]
        )
