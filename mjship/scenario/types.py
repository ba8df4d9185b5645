"""What a scenario section type is: its fields and its builder (no registry here)."""

from __future__ import annotations

import dataclasses
from typing import Callable

from mjship.scenario.schema import Field


@dataclasses.dataclass(frozen=True)
class Registered:
    """A type of a scenario section: its fields and its builder."""

    fields: dict[str, Field]
    build: Callable
    doc: str = ""


@dataclasses.dataclass(frozen=True)
class VesselType:
    """How to build a plant and read its initial state from a scenario.

    ``build(section, timestep) -> (plant, nominal_params)``;
    ``initial(section, reference) -> (q0, nu0)`` reads the ``[initial]`` table.
    """

    fields: dict[str, Field]
    initial_fields: dict[str, Field]
    build: Callable
    initial: Callable
