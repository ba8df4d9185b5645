"""Control a point ahead of the body origin: ``x_p = x + l cos psi``, ``y_p = y + l sin psi``.

A tracking controller designed on a diagonal surge-sway-yaw model (paper B's) sees a
hull whose mass matrix has a sway-yaw coupling ``m23`` (a centre of gravity off the
origin, ``m23 = m x_g``) as a mismatch that a fast yaw loop can turn into a limit
cycle: yaw moment -> sway acceleration -> the sacrificed heading -> yaw moment.
Moving the reference point forward by ``l = m23 / m22`` makes the mass matrix
diagonal there (``M' = H^T M H``, ``v_o = v_p - l r``): the coupling term
``m23 - l m22`` vanishes (Fossen 2021, sec. 3.3, change of the body reference point).

The wrapped controller is called with the state of that point ``[x_p, y_p, psi, u,
v + l r, r]``; it tracks the reference with the point.  Pure numpy; a state given as a
``list`` of floats (the single-vessel loop's hot path, :mod:`controllers.base`) is moved on
floats and handed on as a list, the same operations in the same order as :meth:`point_state`.
"""

from __future__ import annotations

import math

import numpy as np

from .base import has_float_path


class ControlPointController:
    """``inner`` applied to the state of the point ``lever`` [m] ahead of the body origin.

    Parameters
    ----------
    inner : a controller ``(t, state, reference) -> command`` on ``state = [x, y, psi, u, v, r]``.
    lever : l, distance of the controlled point ahead of the origin along body x [m].
    """

    def __init__(self, inner, *, lever: float):
        if not math.isfinite(lever):
            raise ValueError(f"lever must be finite, got {lever!r}")
        self.inner, self.lever = inner, float(lever)
        self.period = getattr(inner, "period", None)
        self.float_state = getattr(inner, "float_state", False)  # the simulator hands lists when the inner asks
        self.float_call = self._float_path()

    @property
    def name(self) -> str:
        return getattr(self.inner, "name", type(self.inner).__name__)

    def reset(self) -> None:
        self.inner.reset()

    def point_state(self, state) -> np.ndarray:
        """``[x_p, y_p, psi, u, v_p, r]`` (shape of ``state``, ``(..., 6)``) of the controlled point."""
        state = np.asarray(state, float)
        x, y, psi, u, v, r = np.moveaxis(state, -1, 0)
        lever = self.lever
        return np.stack([x + lever * np.cos(psi), y + lever * np.sin(psi), psi, u, v + lever * r, r], axis=-1)

    def _float_path(self):
        """The list path of :meth:`__call__` as a closure: the point's state handed to the inner
        controller's own float path (``inner.float_call``, read at each call: the inner's reset
        rebuilds it) where it has one, else to the inner controller."""
        inner, lever, sin, cos = self.inner, self.lever, math.sin, math.cos
        if not has_float_path(inner):
            inner_call = inner

            def call(t, state, reference):
                x, y, psi, u, v, r = state
                return inner_call(t, [x + lever * cos(psi), y + lever * sin(psi), psi, u, v + lever * r, r], reference)

            return call

        def call_float(t, state, reference):
            x, y, psi, u, v, r = state
            return inner.float_call(
                t, [x + lever * cos(psi), y + lever * sin(psi), psi, u, v + lever * r, r], reference
            )

        return call_float

    def __call__(self, t: float, state, reference):
        if type(state) is list:  # one vessel on plain floats: no numpy (a numpy call on scalars costs ~1 us)
            return self.float_call(t, state, reference)
        return self.inner(t, self.point_state(state), reference)
