"""The suite's trajectory-tracking task for any planar vessel: follow a time-parameterised path, pointing along it.

:class:`Track` is parameterised by what differs between vessels: the reference path and the period over
which an episode's start is drawn, the actuators the action drives, the reward's scales (position and
heading bounds and margins) and the start's spread.  The CyberShip's ``track_eight`` / ``track_circle`` /
``track_sine`` are this task with paper B's paths and scales (:mod:`mjship.vessels.cybership.suite`), the
Otter's ``track_eight`` is it with its scenario's path and the ``small_thrust`` term (:mod:`mjship.vessels.otter.suite`;
both unchanged bit for bit by the move); a vessel as data gets ``track_circle`` and ``track_eight`` with paths and scales from its own length, top
speed and thrust (:func:`vessel_paths`, :mod:`mjship.vessels.hull_suite`).

Observations: the body-frame position error [m], the heading error as (sine, cosine), the body-frame
velocities ``[u, v, r]`` and the reference's velocity in the body frame with its path's turn rate.
Reward ``position * (1 + heading) / 2 * (4 + small_control) / 5``, each term a tolerance in [0, 1], by
name in ``env.task.reward_terms(physics)``; :meth:`Track.fleet_reward_terms` gives them for N hulls at
once (the vector environment's, :mod:`mjship.gym.fleet`).
"""

from __future__ import annotations

import collections
import dataclasses
import math

import numpy as np
from dm_control.utils import rewards

from mjship.core import references
from mjship.suite import base, scalar, station_keeping


class Track(base.PathStart, base.VesselTask):
    """Follow a reference trajectory in position, pointing along it.

    Each episode starts ``t0 ~ U(0, period)`` into the path; the hull starts at the
    reference point displaced by up to ``position_noise`` [m] (uniform over the disc), its
    heading off the path tangent by up to ``heading_noise`` [rad], moving forward at a
    random fraction (0.5-1) of the reference speed.

    Reward ``position * (1 + heading) / 2 * (4 + small_control) / 5`` with
    ``position = tolerance(distance, (0, position_bound), position_margin)``,
    ``heading = tolerance(heading error, (0, heading_bound), heading_margin)`` and
    ``small_control = tolerance(action, margin 1, quadratic)`` (mean over the actuators).

    A subclass whose :attr:`CONTROL_TERM` is ``"small_thrust"`` has instead
    ``small_thrust = tolerance(f / f_max, margin 1, quadratic)``, on each actuator's command ``f`` over
    the larger magnitude of its limits (mean over the actuators): zero at zero thrust, where an
    actuator's limits are not symmetric and its normalised action's zero is some thrust.
    """

    #: The control-effort term: ``"small_control"`` (on the normalised action) or ``"small_thrust"``.
    CONTROL_TERM = "small_control"
    REWARD_FLOORS = {"position": 0.0, "heading": 1.0, "small_control": 4.0}

    def __init__(
        self,
        *,
        reference: references.Reference,
        period: float,
        actuators,
        position_bound: float,
        position_margin: float,
        heading_bound: float = 0.25,
        heading_margin: float = math.pi / 2,
        position_noise: float,
        heading_noise: float = 0.3,
        **kwargs,
    ):
        for name, value in (("position_noise", position_noise), ("heading_noise", heading_noise)):
            if not (math.isfinite(value) and value >= 0):
                raise ValueError(f"{name} must be non-negative and finite, got {value!r}")
        if not (math.isfinite(period) and period > 0):
            raise ValueError(f"period must be positive and finite, got {period!r}")
        self._base_reference, self.period = reference, float(period)
        self.position_noise, self.heading_noise = float(position_noise), float(heading_noise)
        self._scales = dict(
            position_bound=position_bound,
            position_margin=position_margin,
            heading_bound=heading_bound,
            heading_margin=heading_margin,
        )
        self.reference: references.Reference = self._base_reference
        self._ref_velocity = np.zeros(2)  # reference velocity [m/s] and path turn rate [rad/s] at
        self._ref_turn_rate = 0.0  # the last target update (one evaluation per step)
        if self.CONTROL_TERM not in ("small_control", "small_thrust"):
            raise ValueError(f"CONTROL_TERM must be 'small_control' or 'small_thrust', got {self.CONTROL_TERM!r}")
        self.REWARD_FLOORS = {"position": 0.0, "heading": 1.0, self.CONTROL_TERM: 4.0}
        super().__init__(actuators=actuators, **kwargs)

    def _update_target(self, physics):
        t, ref = physics.time(), self.reference
        (vx, vy), (ax, ay) = scalar.reference_point(ref, t, 1), scalar.reference_point(ref, t, 2)
        self._ref_velocity = np.array([vx, vy])
        self._ref_turn_rate = (vx * ay - vy * ax) / (vx * vx + vy * vy)  # d/dt atan2(vy, vx)
        physics.set_target(scalar.reference_point(ref, t, 0), math.atan2(vy, vx))

    def _observe(self, physics):
        obs = station_keeping.pose_observation(physics)
        obs["reference_velocity"] = np.append(
            base.body_frame(self._ref_velocity, physics.heading()), self._ref_turn_rate
        )
        return obs

    def _pose_terms(self, physics) -> collections.OrderedDict:
        """The ``position`` and ``heading`` terms (on floats: :func:`mjship.suite.station_keeping.pose_terms`)."""
        return station_keeping.pose_terms(physics, **self._scales)

    def _reward_terms(self, physics):
        terms = self._pose_terms(physics)
        if self.CONTROL_TERM == "small_control":
            terms["small_control"] = station_keeping.small_control(self.normalised_control(physics))
        else:
            ids, lo, hi = self._actuation(physics)
            f, f_max = np.clip(physics.data.ctrl[ids], lo, hi), np.maximum(np.abs(lo), np.abs(hi))
            # on the array, as the fleet does (a float's ``x**2`` is libm's pow, which may differ in the last bit)
            terms["small_thrust"] = float(
                np.mean(rewards.tolerance(f / f_max, margin=1.0, value_at_margin=0.0, sigmoid="quadratic"))
            )
        terms["reward"] = base.combined_reward(terms, self.REWARD_FLOORS)
        return terms

    def fleet_reward_terms(
        self, distance, heading_error, ctrl, lo, hi, *, xp=np, tolerance=rewards.tolerance
    ) -> collections.OrderedDict:
        """:meth:`_reward_terms` of N hulls at once (the vector environment's): ``distance`` and
        ``heading_error`` ``(n,)`` [m, rad], the commands ``ctrl`` ``(n, k)`` in action order within
        ``[lo, hi]``; each term ``(n,)``.  ``xp`` and ``tolerance``: the array namespace and dm_control's
        ``rewards.tolerance`` for it (jax.numpy and :func:`mjship.gym.mjx_vector.tolerance` on MJX)."""
        s = self._scales
        terms = collections.OrderedDict()
        terms["position"] = tolerance(distance, bounds=(0.0, s["position_bound"]), margin=s["position_margin"])
        terms["heading"] = tolerance(
            xp.abs(heading_error), bounds=(0.0, s["heading_bound"]), margin=s["heading_margin"]
        )
        if self.CONTROL_TERM == "small_control":
            x = xp.clip(2.0 * (ctrl - lo) / (hi - lo) - 1.0, -1.0, 1.0)
        else:
            x = xp.minimum(xp.maximum(ctrl, lo), hi) / xp.maximum(xp.abs(lo), xp.abs(hi))
        effort = xp.mean(tolerance(x, margin=1.0, value_at_margin=0.0, sigmoid="quadratic"), axis=1)
        terms[self.CONTROL_TERM] = effort
        terms["reward"] = terms["position"] * (1.0 + terms["heading"]) / 2.0 * (4.0 + effort) / 5.0
        return terms


# ------------------------------------------------------------ paths sized by the vessel
#: Task design (not physics): the reference speed is the lower of a Froude number's speed and a fraction of the
#: hull's top speed (so the thrust keeps a margin for correcting errors); the paths' sizes are in hull lengths.
FROUDE = 0.1
SPEED_FRACTION = 0.5
CIRCLE_RADIUS = 4.0  # [L]
EIGHT_SIZE = (4.0, 2.0)  # half-widths a, b of the figure-eight [L]
_G = 9.81  # [m/s^2]


@dataclasses.dataclass(frozen=True)
class Path:
    """A tracking task's reference, the period its start is drawn over (one lap) [s] and its speed [m/s]."""

    reference: references.Reference
    period: float
    speed: float


def reference_speed(length: float, top_speed: float) -> float:
    """``min(FROUDE sqrt(g L), SPEED_FRACTION top_speed)`` [m/s] of a hull of ``length`` [m] whose steady speed at
    full surge thrust is ``top_speed`` [m/s]."""
    if not (math.isfinite(length) and length > 0 and top_speed > 0):
        raise ValueError(f"length and top speed must be positive, got {length!r} m, {top_speed!r} m/s")
    return min(FROUDE * math.sqrt(_G * length), SPEED_FRACTION * top_speed)


def vessel_paths(length: float, top_speed: float) -> dict[str, Path]:
    """The generic task's paths for a hull of ``length`` [m] and ``top_speed`` [m/s] (:func:`reference_speed`):
    ``"circle"``, radius :data:`CIRCLE_RADIUS` L about the origin, counter-clockwise, at the reference speed; and
    ``"eight"``, the figure-eight of half-widths :data:`EIGHT_SIZE` L about the origin whose peak speed (at its
    crossing) is the reference speed."""
    speed = reference_speed(length, top_speed)
    radius = CIRCLE_RADIUS * length
    circle = references.Circle(start=(0.0, -radius), radius=radius, speed=speed)
    a, b = (k * length for k in EIGHT_SIZE)
    # x = a sin(w t), y = b sin(2 w t): speed w sqrt(a^2 cos^2 w t + 4 b^2 cos^2 2 w t), largest at t = 0
    period = 2.0 * math.pi * math.hypot(a, 2.0 * b) / speed
    eight = references.EightShape(a=a, b=b, period=period)
    return {
        "circle": Path(circle, 2.0 * math.pi * radius / speed, speed),
        "eight": Path(eight, period, speed),
    }
