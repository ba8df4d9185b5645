"""Every section type a scenario file may name, assembled here, explicitly, in one place.

The modules listed below only *declare* their types (module-level dicts); none
of them changes a registry when imported.  To add a type, declare it in its
module and add the module to the list of that section below.  The order is the
order of the ``known: ...`` lists in error messages.
"""

from __future__ import annotations

from typing import Any, Callable

from mjship import vessels
from mjship.scenario import builders, container, environment, mc_fields, observer, paper_a, sweep_fields
from mjship.scenario.types import Registered, VesselType


def _merged(*tables: dict) -> dict:
    out: dict = {}
    for table in tables:
        clash = set(out) & set(table)
        if clash:
            raise RuntimeError(f"scenario type {sorted(clash)[0]!r} declared twice")
        out.update(table)
    return out


#: ``[vessel] model = ...``: every vessel of the registry :mod:`mjship.vessels`
VESSELS: dict[str, VesselType] = {name: vessels.get(name) for name in vessels.names()}
#: ``[controller] type = ...``
CONTROLLERS: dict[str, Registered] = _merged(
    builders.CONTROLLERS, environment.CONTROLLERS, container.CONTROLLERS, paper_a.CONTROLLERS
)
#: ``[reference] type = ...``
REFERENCES: dict[str, Registered] = _merged(builders.REFERENCES, paper_a.REFERENCES)
#: ``[disturbance] type = ...`` (or ``[[disturbance]]`` tables)
DISTURBANCES: dict[str, Registered] = _merged(builders.DISTURBANCES, environment.DISTURBANCES)
#: Further top-level sections: name -> validator(table), raising ScenarioError.
EXTRA_SECTIONS: dict[str, Callable[[Any], None]] = {
    "montecarlo": mc_fields.check_montecarlo,
    "sweep": sweep_fields.check_sweep,
    "observer": observer.check,
}
#: Field tables of those sections (``mjship show`` and ``resolved_scenario`` fill in their defaults).
EXTRA_FIELDS: dict[str, dict] = {
    "montecarlo": mc_fields.MC_FIELDS,
    "sweep": sweep_fields.SWEEP_FIELDS,
    "observer": observer.FIELDS,
}
#: Top-level sections that wrap the built controller, in this order (``[observer]``: a wave
#: filter between the measured state and the controller): name -> wrap(table, controller, ctx, loads).
CONTROLLER_WRAPPERS: dict[str, Callable[..., Any]] = {"observer": observer.wrap}
