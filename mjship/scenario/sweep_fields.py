"""The ``[sweep]`` table of a scenario file (:mod:`mjship.experiments.sweep`): its fields only, for the scenario layer."""

from __future__ import annotations

import math

from mjship.core.schema import Field, ScenarioError, take


def _ranges(value) -> bool:
    return (
        isinstance(value, dict)
        and len(value) > 0
        and all(
            isinstance(k, str)
            and k.count(".") == 1
            and isinstance(v, list)
            and len(v) == 2
            and all(isinstance(x, (int, float)) and math.isfinite(x) for x in v)
            and v[0] < v[1]
            for k, v in value.items()
        )
    )


#: The ``[sweep]`` table.
SWEEP_FIELDS = {
    "samples": Field("int", 16, lambda v: v >= 1, "must be at least 1"),
    "score": Field("str", doc="dotted summary.json key scored, e.g. heading.rms_heading_error"),
    "chunk": Field(
        "int",
        None,
        lambda v: v >= 1,
        "must be at least 1",
        doc="samples per unit of work (default: at most 8, and at least 2 units per worker)",
    ),
    "ranges": Field(
        "any", None, _ranges, 'must map "section.key" to [lo, hi] with lo < hi', doc="parameters drawn uniformly"
    ),
}


def check_sweep(table) -> None:
    values = take(table, SWEEP_FIELDS, "[sweep]")
    if values["ranges"] is None:
        raise ScenarioError("[sweep].ranges: missing required key")
