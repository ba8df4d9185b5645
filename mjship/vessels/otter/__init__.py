"""Fossen's Otter USV: a 2 m catamaran with two fixed propellers, steered by differential thrust.

Everything the Otter needs is in this package: its data (:mod:`.params`), its planar
equations of motion (:mod:`.dynamics`), its plant and command path for scenarios
(:mod:`.vessel`) and its hull geometry for wind and wave loads (:mod:`.hull`).  Its
MJCF is ``models_xml/otter/``.
"""

from mjship.vessels.otter.dynamics import OtterDynamics
from mjship.vessels.otter.params import MJCF, SCENE, OtterParams, otter_params
from mjship.vessels.otter.vessel import (
    FIELDS,
    build_plant,
    command_limits,
    control_point,
    controller_model,
    make_plant,
    wrap_controller,
)

__all__ = [
    "FIELDS",
    "control_point",
    "OtterDynamics",
    "OtterParams",
    "otter_params",
    "MJCF",
    "SCENE",
    "build_plant",
    "command_limits",
    "controller_model",
    "make_plant",
    "wrap_controller",
]
