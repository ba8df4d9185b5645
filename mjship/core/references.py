"""Time-parameterised reference trajectories with analytic derivatives.

Each reference gives ``position(t)``, ``velocity(t)`` and ``acceleration(t)``
(shape ``(2,)`` for a scalar ``t``, ``(n, 2)`` for an array of times), the
path heading ``heading(t) = atan2(y_dot, x_dot)`` and its rate.  They satisfy
:class:`mjship.controllers.base.Trajectory`.

Speeds: with ``|Tu| <= 1 N`` the CyberShip's top speed is ``1/d11 = 0.25 m/s``;
the defaults stay at or below ~0.15 m/s so that the thrust limit leaves room
for error correction.
"""

from __future__ import annotations

import abc
import math
from dataclasses import dataclass

import numpy as np

from mjship.controllers.los import Route
from mjship.controllers.tytus import HarmonicSignal


class Reference(abc.ABC):
    """A planar trajectory ``p(t) = [x(t), y(t)]``."""

    @abc.abstractmethod
    def _derivatives(self, t: np.ndarray, order: int, xp=np) -> tuple[np.ndarray, np.ndarray]:
        """``(d^order x/dt^order, d^order y/dt^order)`` at the times ``t``; ``xp``: the array namespace
        its functions come from (``numpy``; ``jax.numpy`` for the MJX vector environment, traced)."""

    def _eval(self, t, order):
        t_arr = np.asarray(t, float)
        x, y = self._derivatives(t_arr, order)
        out = np.stack(np.broadcast_arrays(x, y), axis=-1)
        return out

    def position(self, t):
        """Reference position ``[x, y]`` [m]."""
        return self._eval(t, 0)

    def velocity(self, t):
        """Reference velocity ``[x_dot, y_dot]`` [m/s]."""
        return self._eval(t, 1)

    def acceleration(self, t):
        """Reference acceleration [m/s^2]."""
        return self._eval(t, 2)

    def path_heading(self, t):
        """Path tangent angle ``atan2(y_dot, x_dot)`` [rad] (wrapped to (-pi, pi])."""
        vel = self.velocity(t)
        return np.arctan2(vel[..., 1], vel[..., 0])

    def path_heading_rate(self, t):
        """``d/dt path_heading = (x_dot y_ddot - y_dot x_ddot) / |v|^2`` [rad/s]."""
        vel, acc = self.velocity(t), self.acceleration(t)
        return (vel[..., 0] * acc[..., 1] - vel[..., 1] * acc[..., 0]) / np.sum(vel**2, axis=-1)

    def path_speed(self, t):
        """``|p_dot(t)|`` [m/s]."""
        return np.linalg.norm(self.velocity(t), axis=-1)


def _check(reference, *rules) -> None:
    """Raise ``ValueError("name: why, got value unit")`` for the first rule ``(name, unit, ok, why)`` broken."""
    for name, unit, ok, why in rules:
        value = getattr(reference, name)
        if not (isinstance(value, (int, float)) and math.isfinite(value) and ok(value)):
            raise ValueError(f"{name}: {why}, got {value!r}{' ' + unit if unit else ''}")


def _sin_derivative(amplitude, omega, phase, t, order, xp=np):
    """``d^order/dt^order  amplitude sin(omega t + phase)`` (``xp``: numpy or jax.numpy)."""
    return amplitude * omega**order * xp.sin(omega * t + phase + order * math.pi / 2)


@dataclass(frozen=True)
class StraightLine(Reference):
    """``p(t) = start + speed t [cos heading, sin heading]``.

    Attributes: start [m], heading [rad], speed [m/s].
    """

    start: tuple[float, float] = (0.0, 0.0)
    heading: float = 0.0
    speed: float = 0.1

    def __post_init__(self):
        _check(self, ("speed", "m/s", lambda v: v >= 0, "must not be negative"))

    def _derivatives(self, t, order, xp=np):
        c, s = math.cos(self.heading), math.sin(self.heading)
        if order == 0:
            return self.start[0] + self.speed * c * t, self.start[1] + self.speed * s * t
        if order == 1:
            return self.speed * c + 0 * t, self.speed * s + 0 * t
        return 0 * t, 0 * t


@dataclass(frozen=True)
class Sinusoid(Reference):
    """Paper B 4.3: forward at constant speed along x, sinusoidal in y.

    ``x = x0 + speed t``, ``y = y0 + amplitude sin(2 pi speed t / wavelength)``.

    Attributes: start (x0, y0) [m], speed [m/s], amplitude [m], wavelength [m].
    """

    start: tuple[float, float] = (3.0, 1.0)
    speed: float = 0.1
    amplitude: float = 1.0
    wavelength: float = 20.0

    def __post_init__(self):
        _check(
            self,
            ("speed", "m/s", lambda v: v > 0, "must be positive"),
            ("wavelength", "m", lambda v: v > 0, "must be positive"),
        )

    def _derivatives(self, t, order, xp=np):
        omega = 2 * math.pi * self.speed / self.wavelength
        y = _sin_derivative(self.amplitude, omega, 0.0, t, order, xp)
        if order == 0:
            return self.start[0] + self.speed * t, self.start[1] + y
        if order == 1:
            return self.speed + 0 * t, y
        return 0 * t, y


@dataclass(frozen=True)
class Circle(Reference):
    """A circle of ``radius`` travelled at ``speed``, beginning at ``start``.

    The centre lies to the left of the initial direction ``start_heading``
    (``direction = +1``, counter-clockwise) or to its right (``-1``).

    Attributes: start [m], radius [m], speed [m/s], start_heading [rad], direction (+1/-1).
    """

    start: tuple[float, float] = (-1.0, -3.0)
    radius: float = 5.5
    speed: float = 0.1
    start_heading: float = 0.0
    direction: int = 1

    def __post_init__(self):
        _check(
            self,
            ("radius", "m", lambda v: v > 0, "must be positive"),
            ("speed", "m/s", lambda v: v > 0, "must be positive"),
            ("direction", "", lambda v: v in (1, -1), "must be 1 (counter-clockwise) or -1 (clockwise)"),
        )

    def _derivatives(self, t, order, xp=np):
        omega = self.direction * self.speed / self.radius
        # angle of the start point seen from the centre
        theta0 = self.start_heading - self.direction * math.pi / 2
        cx = self.start[0] - self.radius * math.cos(theta0)
        cy = self.start[1] - self.radius * math.sin(theta0)
        x = _sin_derivative(self.radius, omega, theta0 + math.pi / 2, t, order, xp)
        y = _sin_derivative(self.radius, omega, theta0, t, order, xp)
        if order == 0:
            return cx + x, cy + y
        return x, y


@dataclass(frozen=True)
class EightShape(Reference):
    """Lissajous figure-eight ``x = xc + a sin(w t)``, ``y = yc + b sin(2 w t)``, ``w = 2 pi / period``.

    Paper B's Monte Carlo path is "eight-shaped" without dimensions; the defaults
    (8 m x 4 m, 400 s per lap, peak speed 0.089 m/s) are mjship's choice: with paper B's d22 = 1 kg/s the sway drift in the turns makes a 240 s lap need |Tr| up to 1.5 N m, over the 1 N m limit.

    Attributes: centre [m], a, b [m], period [s].
    """

    centre: tuple[float, float] = (0.0, 0.0)
    a: float = 4.0
    b: float = 2.0
    period: float = 400.0

    def __post_init__(self):
        _check(self, ("period", "s", lambda v: v > 0, "must be positive"))

    def _derivatives(self, t, order, xp=np):
        w = 2 * math.pi / self.period
        x = _sin_derivative(self.a, w, 0.0, t, order, xp)
        y = _sin_derivative(self.b, 2 * w, 0.0, t, order, xp)
        if order == 0:
            return self.centre[0] + x, self.centre[1] + y
        return x, y


REFERENCES: dict[str, type[Reference]] = {
    "eight": EightShape,
    "sinusoid": Sinusoid,
    "circle": Circle,
    "line": StraightLine,
}


# ---------------------------------------------------------------- references without a planar position
# Paper A's scenarios follow a heading or a route, not a time-parameterised path: their position is
# NaN, and the metrics (mjship.metrics.heading, .track) tell them apart by type.
class HeadingReference(HarmonicSignal):
    """A heading-only reference (a :class:`~mjship.controllers.tytus.HarmonicSignal`): no planar position."""

    def position(self, t):
        return np.full(np.shape(t) + (2,), np.nan)


class RouteReference(Route):
    """A waypoint route (a :class:`~mjship.controllers.los.Route`) used as a scenario reference: no time
    parameterisation."""

    def position(self, t):
        return np.full(np.shape(t) + (2,), np.nan)
