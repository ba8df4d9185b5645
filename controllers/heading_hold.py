"""A PD heading autopilot for rudder ships (course keeping), pure numpy.

``delta_c = yaw_sign * (kp * e - kd * r)``, ``e = psi_ref - psi`` wrapped to
(-pi, pi], so that a heading error turns the ship towards the set heading
whatever the rudder's sign convention (``yaw_sign = d psi / d delta`` sign).
"""

from __future__ import annotations

import math

import numpy as np


class HeadingHold:
    """Hold ``heading`` [rad] with a PD rudder law; further commands held constant.

    Parameters
    ----------
    heading : set heading psi_ref [rad].
    kp : proportional gain [rad rudder / rad heading error].
    kd : derivative gain [rad rudder / (rad/s) yaw rate] = [s].
    heading_index, yaw_rate_index : indices of psi [rad] and r [rad/s] in the measured state.
    yaw_sign : sign of d psi / d delta of the plant (-1: a positive rudder turns clockwise).
    hold : further commands (e.g. ``[n_c]`` [rpm]), shape ``(k,)``.
    period : control period [s].
    """

    name = "heading_hold"

    def __init__(
        self,
        *,
        heading: float,
        kp: float,
        kd: float,
        heading_index: int,
        yaw_rate_index: int,
        yaw_sign: float,
        hold=(),
        period: float,
    ):
        for label, value in (("heading", heading), ("kp", kp), ("kd", kd), ("period", period)):
            if not math.isfinite(value):
                raise ValueError(f"heading hold: {label} must be finite, got {value!r}")
        if kp <= 0 or kd < 0 or period <= 0:
            raise ValueError(f"heading hold needs kp > 0, kd >= 0 and period > 0, got {kp!r}, {kd!r}, {period!r}")
        if yaw_sign not in (-1, 1, -1.0, 1.0):
            raise ValueError(f"yaw_sign must be +1 or -1, got {yaw_sign!r}")
        self.heading, self.kp, self.kd, self.period = float(heading), float(kp), float(kd), float(period)
        self.heading_index, self.yaw_rate_index, self.yaw_sign = (
            int(heading_index),
            int(yaw_rate_index),
            float(yaw_sign),
        )
        self.hold = [float(h) for h in hold]

    def reset(self) -> None:
        """A PD law has no memory."""

    def __call__(self, t, state, reference=None) -> np.ndarray:
        state = np.asarray(state, float)
        error = (self.heading - state[..., self.heading_index] + math.pi) % (2 * math.pi) - math.pi
        delta = self.yaw_sign * (self.kp * error - self.kd * state[..., self.yaw_rate_index])
        hold = np.broadcast_to(np.asarray(self.hold, float), delta.shape + (len(self.hold),))
        return np.concatenate([delta[..., None], hold], axis=-1)
