"""Paper A's linear plants A1/A2 as a vessel of the registry (the container ship's rudder servo and initial state).

``[vessel]``: ``model = "linear"``, ``system = "A1"`` or ``"A2"``, ``speed = 12.5`` [m/s],
and the container ship's steering keys.
"""

from __future__ import annotations

from mjship.core.schema import Field, positive
from mjship.vessels.base import VesselType
from mjship.vessels.container.dynamics import LinearShip
from mjship.vessels.container.plant import RudderPlant
from mjship.vessels.container.vessel import (
    COMMON_INITIAL,
    STEERING_FIELDS,
    rudder_limits,
    rudder_ship_initial,
    steering_from,
)


def _build_linear(section: dict, timestep: float):
    dynamics = LinearShip(section["system"], steering=steering_from(section), speed=section["speed"])
    return RudderPlant(dynamics, timestep=timestep), dynamics


VESSEL = VesselType(
    fields={
        "model": Field("str"),
        **STEERING_FIELDS,
        "system": Field("str", "A1", choices=("A1", "A2"), doc="paper A eq. (1) or (2)"),
        "speed": positive("forward speed [m/s] (paper A: 12.5)", LinearShip.PAPER_A_SPEED),
    },
    initial_fields=dict(COMMON_INITIAL),
    build=_build_linear,
    initial=rudder_ship_initial,
    name="linear",
    description="paper A's linear steering models A1/A2 at constant speed, with the rudder servo",
    actuator_limits=rudder_limits,
)
