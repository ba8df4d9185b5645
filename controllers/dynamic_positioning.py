"""Dynamic positioning of a planar hull with a bow tunnel thruster: surge thrust, yaw moment, sway force.

A hull with a tunnel thruster ``lever`` [m] forward of its centre of gravity is fully actuated
(``tau = [Tu, F, Tr + lever F]``): it can hold any heading at a position, the mean load from any
side.  The controller

1. forms the pose error in the body frame, ``e_b = R(psi)' (target - p)`` and
   ``e_psi = wrap(heading - psi)``;
2. asks for the generalised load ``tau* = R(psi)' f_hat + kp e_b - kd' nu`` in surge and sway and
   ``N* = n_hat + kh e_psi - kr r`` in yaw, each loop a triple pole on its own mass (surge ``m11``,
   sway ``m22``, yaw ``m33``) with the hull's own linear damping counted in, ``f_hat`` (world
   frame) and ``n_hat`` the integrals, the estimates of the mean environmental load;
3. allocates it: ``F = clip(Y*)``, ``Tu = clip(X*)``, ``Tr = clip(N* - lever F)``.

The integrals are frozen while an actuator saturates or the hull is farther than
``integral_band`` [m] from the target (anti-windup).  Compared with the weathervaning keeper of
:mod:`mjship.controllers.station_keeping` (for hulls without a sway actuator) it holds the heading
asked for, not the one the load dictates, at the cost of the thruster's effort.

Pure numpy: nothing here imports mujoco or mjship.
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from .base import POSE_STATES, check_positive, state_indices


def _wrap(a: float) -> float:
    return math.remainder(a, 2 * math.pi)


def _clip(value: float, limit: float) -> float:
    return min(max(value, -limit), limit)


class DynamicPositioning:
    """Commands ``[Tu, Tr, F]`` [N, N m, N] holding ``target`` at ``heading`` (module doc).

    Parameters
    ----------
    target : ``(x, y)`` [m] to hold.
    heading : heading to hold [rad].
    period : control period [s].
    m11, m22, m33 : surge and sway mass [kg], yaw inertia [kg m^2] (added mass included).
    d11, d22, d33 : linear damping [kg/s, kg/s, kg m^2/s].
    lever : the tunnel thruster's distance forward of the centre of gravity [m].
    thrust_limit, moment_limit, bow_limit : actuator limits [N], [N m], [N].
    bandwidth, heading_bandwidth : the position and heading loops' triple-pole frequencies [rad/s].
    integral_band : the load estimates integrate only within this distance of the target [m].
    state_names : the measured state's names (``x, y, psi, u, v, r`` needed).
    """

    def __init__(
        self,
        *,
        target=(0.0, 0.0),
        heading: float = 0.0,
        period: float,
        m11: float,
        m22: float,
        m33: float,
        d11: float = 0.0,
        d22: float = 0.0,
        d33: float = 0.0,
        lever: float,
        thrust_limit: float,
        moment_limit: float,
        bow_limit: float,
        bandwidth: float = 0.2,
        heading_bandwidth: float = 0.6,
        integral_band: float = 0.3,
        state_names: Sequence[str] = POSE_STATES,
        name: str = "dp",
    ):
        check_positive(
            period=period,
            m11=m11,
            m22=m22,
            m33=m33,
            thrust_limit=thrust_limit,
            moment_limit=moment_limit,
            bow_limit=bow_limit,
            bandwidth=bandwidth,
            heading_bandwidth=heading_bandwidth,
            integral_band=integral_band,
        )
        for key, value in (("d11", d11), ("d22", d22), ("d33", d33), ("lever", lever), ("heading", heading)):
            if not (isinstance(value, (int, float)) and math.isfinite(value)):
                raise ValueError(f"{key} must be finite, got {value!r}")
        self._i = state_indices(state_names, "dynamic positioning")
        self.target = (float(target[0]), float(target[1]))
        self.heading, self.period, self.name = float(heading), float(period), name
        self.lever = float(lever)
        self.limits = (float(thrust_limit), float(moment_limit), float(bow_limit))
        w, wh = float(bandwidth), float(heading_bandwidth)
        # m s^3 + (d + kd) s^2 + kp s + ki with a triple pole at w: kd = 3 w m - d, kp = 3 w^2 m, ki = w^3 m
        self.gains = [(3 * w * w * m, max(0.0, 3 * w * m - d), w**3 * m) for m, d in ((m11, d11), (m22, d22))] + [
            (3 * wh * wh * m33, max(0.0, 3 * wh * m33 - d33), wh**3 * m33)
        ]
        self.integral_band = float(integral_band)
        self.reset()

    def reset(self) -> None:
        self.load = [0.0, 0.0]  # f_hat [N], world frame
        self.moment = 0.0  # n_hat [N m]

    def __call__(self, t: float, state, reference=None) -> np.ndarray:
        x, y, psi, u, v, r = (float(state[i]) for i in self._i)
        c, s = math.cos(psi), math.sin(psi)
        ex, ey = self.target[0] - x, self.target[1] - y
        eb = (c * ex + s * ey, -s * ex + c * ey)
        eh = _wrap(self.heading - psi)
        fx, fy = self.load
        hat = (c * fx + s * fy, -s * fx + c * fy)
        (kpu, kdu, kiu), (kpv, kdv, kiv), (kph, kdh, kih) = self.gains
        xs = hat[0] + kpu * eb[0] - kdu * u
        ys = hat[1] + kpv * eb[1] - kdv * v
        ns = self.moment + kph * eh - kdh * r
        thrust_limit, moment_limit, bow_limit = self.limits
        f = _clip(ys, bow_limit)
        tu = _clip(xs, thrust_limit)
        tr = _clip(ns - self.lever * f, moment_limit)
        saturated = f != ys or tu != xs or tr != ns - self.lever * f
        if not saturated and math.hypot(ex, ey) <= self.integral_band:
            # integrate the body-frame errors, the position part kept in the world frame
            gx, gy = kiu * eb[0], kiv * eb[1]
            self.load = [fx + self.period * (c * gx - s * gy), fy + self.period * (s * gx + c * gy)]
            self.moment += self.period * kih * eh
        return np.array([tu, tr, f])
