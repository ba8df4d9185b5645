"""The one interface every controller follows.

A controller is constructed once from its parameters, then

``reset()``
    forgets its memory (integrators, extrapolation history);
``command = controller(t, state, reference)``
    maps the time ``t`` [s], the measured state and a reference trajectory to
    actuator commands.

States and commands may carry a leading batch dimension: ``state`` of shape
``(6,)`` or ``(n, 6)`` gives a command of shape ``(2,)`` or ``(n, 2)``.

One vessel's state may also come as a Python ``list`` of floats: a controller with a
plain-float path (C1/C2/C3, the Tytus chain, LOS/ILOS guidance + autopilot; numpy on
scalars costs microseconds a call) then answers with a ``list``, equal to its numpy
path's command to round-off.  ``float_state = True`` on a controller tells the
simulator to hand it such lists (:func:`mjship.core.simulate.simulate`).  A controller may
also offer its list path as ``float_call``, a function ``(t, state, reference) -> list`` (or
``None``: none), valid until its next ``reset()``: the simulator calls it directly (one Python
frame less than ``controller(...)``, which gives the same command), and so does a wrapper around it.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np


@runtime_checkable
class Trajectory(Protocol):
    """A time-parameterised planar reference with analytic derivatives."""

    def position(self, t: float) -> np.ndarray:
        """Reference position ``[x_ref, y_ref]`` [m] at time ``t`` [s]."""

    def velocity(self, t: float) -> np.ndarray:
        """``d/dt [x_ref, y_ref]`` [m/s]."""


@runtime_checkable
class Controller(Protocol):
    """What the simulator needs of a controller."""

    period: float  # control period Ts [s]

    def reset(self) -> None:
        """Clear all internal memory."""

    def __call__(self, t: float, state: np.ndarray, reference) -> np.ndarray:
        """Actuator commands for the measured ``state`` at time ``t``."""


class ModelParams(Protocol):
    """The nominal 3-DOF model a model-based controller inverts (paper B eq. 1).

    Any object with these float attributes will do (e.g. ``mjship.vessels.cybership.params.PlanarShipParams``).
    """

    m11: float
    m22: float
    m33: float
    d11: float
    d22: float
    d33: float


def check_positive(**values: float) -> None:
    """Raise ``ValueError`` naming the first of ``values`` that is not a positive finite number."""
    for key, value in values.items():
        if not (isinstance(value, (int, float)) and np.isfinite(value) and value > 0):
            raise ValueError(f"{key} must be positive and finite, got {value!r}")


#: The planar pose and body velocities a station keeper reads.
POSE_STATES = ("x", "y", "psi", "u", "v", "r")


def state_indices(state_names, what: str, needed=POSE_STATES) -> list[int]:
    """Where ``needed`` sit in ``state_names`` (``ValueError`` saying ``what`` needs them)."""
    names = tuple(state_names)
    try:
        return [names.index(s) for s in needed]
    except ValueError:
        raise ValueError(f"{what} needs states {', '.join(needed)}; got {names}") from None


def has_float_path(controller) -> bool:
    """Whether ``controller.float_call`` is exactly what calling ``controller`` on a list state does: the class
    whose ``__call__`` runs is the one that builds the float path (``_float_path``).  False for a subclass
    that wraps ``__call__`` and for a wrapper that delegates attributes to an inner controller (an observer
    in front of it): those must be called themselves."""
    owner = next((k for k in type(controller).__mro__ if "__call__" in vars(k)), None)
    return owner is not None and "_float_path" in vars(owner) and "float_call" in getattr(controller, "__dict__", {})
