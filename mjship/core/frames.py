"""Planar frames and angles, written once for the whole package.

Two wraps, because the package has used both conventions and each call site keeps
its own bit for bit: :func:`wrap_angle` maps to ``[-pi, pi)`` (``pi`` becomes
``-pi``), :func:`wrap_angle_upper` to ``(-pi, pi]`` (``pi`` stays ``pi``).

:func:`world_to_body` and :func:`body_to_world` rotate a planar vector by the heading
``psi`` with the very expressions ``c x + s y``, ``-s x + c y`` (and the transpose),
element-wise, so they broadcast over ``(n,)`` arrays and give the same bits as the
hand-written forms they replace; :func:`rotation` is the matrix ``R(psi)`` (body to world).
"""

from __future__ import annotations

import math

import numpy as np


def wrap_angle(angle):
    """``angle`` [rad] wrapped to ``[-pi, pi)``; a float stays a float, arrays are wrapped element-wise."""
    if isinstance(angle, (float, int)):
        return (angle + math.pi) % (2.0 * math.pi) - math.pi
    return np.remainder(np.asarray(angle, float) + math.pi, 2 * math.pi) - math.pi


def wrap_angle_upper(angle):
    """``angle`` [rad] wrapped to ``(-pi, pi]`` (an array)."""
    return np.pi - np.remainder(np.pi - np.asarray(angle, float), 2 * np.pi)


def rotation(psi: float) -> np.ndarray:
    """``R(psi)``, the ``(2, 2)`` rotation from the body frame of heading ``psi`` to the world frame."""
    c, s = math.cos(psi), math.sin(psi)
    return np.array([[c, -s], [s, c]])


def world_to_body(x, y, c, s):
    """World-frame ``(x, y)`` in the body frame of heading ``psi``, with ``c, s = cos psi, sin psi``."""
    return c * x + s * y, -s * x + c * y


def body_to_world(x, y, c, s):
    """Body-frame ``(x, y)`` in the world frame, heading ``psi``, with ``c, s = cos psi, sin psi``."""
    return c * x - s * y, s * x + c * y
