"""Plain-float pieces of the single-vessel closed loop (numpy on scalars costs microseconds).

* :class:`SampledReference` answers a controller's ``position(t)`` at the control
  instants from a table computed once, vectorised, as a tuple of floats — the
  same values, bit for bit, as ``reference.position(t)``; other times and every
  other method go to the wrapped reference.  Its ``position_table`` (``{t: (x, y)}``)
  is what a controller's float path reads.
* :func:`planar_state` is the measured ``[x, y, psi, u, v, r]`` of a planar hull as
  a list of floats.
"""

from __future__ import annotations

import math

import numpy as np


class SampledReference:
    """``reference`` with ``position`` tabulated at ``times`` and ``times + period``."""

    def __init__(self, reference, times: np.ndarray, period: float):
        self.reference = reference
        self._period = float(period)
        self._times = np.asarray(times, float).tolist()
        self._next = (np.asarray(times, float) + period).tolist()  # as the controller forms t + Ts
        self._now_xy = [tuple(p) for p in np.asarray(reference.position(np.asarray(self._times)), float).tolist()]
        self._next_xy = [tuple(p) for p in np.asarray(reference.position(np.asarray(self._next)), float).tolist()]
        #: ``{t: (x, y)}`` at every tabulated time (a controller's float path reads it directly)
        self.position_table = {**dict(zip(self._next, self._next_xy)), **dict(zip(self._times, self._now_xy))}

    def position(self, t):
        if isinstance(t, float):
            i = int(t / self._period + 0.5)
            if 0 <= i < len(self._times) and t == self._times[i]:
                return self._now_xy[i]
            if 0 < i <= len(self._next) and t == self._next[i - 1]:
                return self._next_xy[i - 1]
        return self.reference.position(t)

    def __getattr__(self, name):  # velocity, path_heading, ...: the reference's own
        return getattr(self.reference, name)


def planar_state(qpos: list, qvel: list) -> list[float]:
    """``[x, y, psi, u, v, r]`` from the joints ``(x, y, yaw)`` (``nu = R(psi)' eta_dot``)."""
    x, y, psi = qpos
    xd, yd, r = qvel
    c, s = math.cos(psi), math.sin(psi)
    return [x, y, psi, c * xd + s * yd, -s * xd + c * yd, r]
