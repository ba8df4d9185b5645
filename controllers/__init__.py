"""Ship controllers in pure numpy.

Nothing here imports mujoco or mjship: a controller is a plain object built once
from its parameters, with ``reset()`` and a call
``controller(t, state, reference) -> command`` (see :mod:`mjship.controllers.base`).
"""

from .base import Controller, ModelParams, Trajectory
from .gains import error_polynomial, gains_from_roots, roots_from_gains
from .linear_algebra import LinearAlgebraController
from .open_loop import CommandSchedule

__all__ = [
    "Controller",
    "ModelParams",
    "Trajectory",
    "error_polynomial",
    "gains_from_roots",
    "roots_from_gains",
    "LinearAlgebraController",
    "CommandSchedule",
]
