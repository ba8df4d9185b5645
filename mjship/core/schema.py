"""A small validator for scenario tables: every key known, typed and in range.

A :class:`Field` describes one key; :func:`take` checks a table against a dict
of fields and returns the values with defaults filled in.  Errors are
:class:`ScenarioError` naming the section and the key.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any, Callable

REQUIRED = object()


class ScenarioError(ValueError):
    """A scenario file is malformed: the message names the key and the problem."""


@dataclasses.dataclass(frozen=True)
class Field:
    """One key of a scenario table.

    Attributes
    ----------
    kind : "float", "int", "bool", "str", "floats" (list of numbers), "table" or "any".
    default : the value when absent, or ``REQUIRED``.
    check : optional predicate on the value, with ``why`` the message when it fails.
    choices : allowed values of a "str" field.
    """

    kind: str
    default: Any = REQUIRED
    check: Callable[[Any], bool] | None = None
    why: str = ""
    choices: tuple = ()
    doc: str = ""


def positive(doc="", default=REQUIRED) -> Field:
    return Field("float", default, lambda v: v > 0, "must be positive", doc=doc)


def angle_deg(doc="", default=0.0) -> Field:
    """A direction or heading in degrees, within one turn either way ([-360, 360] deg)."""
    return Field("float", default, lambda v: -360.0 <= v <= 360.0, "must lie in [-360, 360] deg", doc=doc)


def _convert(kind: str, value, where: str):
    def bad(expected):
        return ScenarioError(f"{where}: expected {expected}, got {value!r}")

    if kind == "float":
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise bad("a number")
        try:
            value = float(value)
        except OverflowError:  # an integer of more than ~309 digits
            raise ScenarioError(f"{where}: must be finite, got a {len(str(abs(value)))}-digit integer") from None
        if not math.isfinite(value):
            raise ScenarioError(f"{where}: must be finite, got {value!r}")
        return value
    if kind == "int":
        if isinstance(value, bool) or not isinstance(value, int):
            raise bad("an integer")
        return value
    if kind == "bool":
        if not isinstance(value, bool):
            raise bad("true or false")
        return value
    if kind == "str":
        if not isinstance(value, str):
            raise bad("a string")
        return value
    if kind == "floats":
        if not isinstance(value, list) or not value:
            raise bad("a non-empty list of numbers")
        return [_convert("float", v, f"{where}[{i}]") for i, v in enumerate(value)]
    if kind == "table":
        if not isinstance(value, dict):
            raise bad("a table")
        return value
    return value


def take(table: Any, fields: dict[str, Field], where: str) -> dict:
    """Validate ``table`` against ``fields``; return the values with defaults."""
    if not isinstance(table, dict):
        raise ScenarioError(f"{where}: expected a table, got {table!r}")
    unknown = sorted(set(table) - set(fields))
    if unknown:
        raise ScenarioError(f"{where}: unknown key {unknown[0]!r} (known keys: {', '.join(sorted(fields))})")
    out = {}
    for key, field in fields.items():
        here = f"{where}.{key}"
        if key not in table:
            if field.default is REQUIRED:
                raise ScenarioError(f"{here}: missing required key")
            out[key] = field.default
            continue
        value = _convert(field.kind, table[key], here)
        if field.choices and value not in field.choices:
            raise ScenarioError(f"{here}: must be one of {', '.join(map(repr, field.choices))}, got {value!r}")
        if field.check is not None and not field.check(value):
            raise ScenarioError(f"{here}: {field.why}, got {value!r}")
        out[key] = value
    return out
