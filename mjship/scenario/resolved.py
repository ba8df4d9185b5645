"""A scenario with every key, defaults filled in: what ``summary.json`` stores as ``resolved_scenario``.

:func:`resolved` is the scenario with every section's defaults filled in;
:func:`to_toml` writes it (``mjship show``) so that loading the text back gives
the same resolved scenario.  TOML has no null: a key whose default is "unset" is
written as a comment (``# k = unset``).
"""

from __future__ import annotations

import json
import math
import re
from typing import TYPE_CHECKING

from mjship.core.schema import ScenarioError

if TYPE_CHECKING:
    from mjship.scenario.scenario import Scenario


def resolved(sc: Scenario) -> dict:
    """Every section of ``sc`` with its defaults filled in (``None``: unset): :meth:`Scenario.resolved`."""
    return sc.resolved()


def _key(k: str) -> str:
    """A TOML key: bare where it can be, else quoted (``"controller.k"`` is one key, not a dotted path)."""
    return k if re.fullmatch(r"[A-Za-z0-9_-]+", k) else json.dumps(k)


def _value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            raise ScenarioError(f"cannot write the non-finite number {v!r} as TOML")
        text = repr(v)
        return text if any(c in text for c in ".en") else text + ".0"
    if isinstance(v, str):
        return json.dumps(v)  # a TOML basic string
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{_key(k)} = {_value(x)}" for k, x in v.items()) + "}"
    raise ScenarioError(f"cannot write {v!r} as TOML")


def _table(values: dict, fields: dict | None) -> list[str]:
    lines = []
    for key, v in values.items():
        doc = (fields or {}).get(key)
        comment = f"  # {doc.doc}" if doc is not None and doc.doc else ""
        if v is None:
            lines.append(f"# {key} = unset{comment}")
        elif isinstance(v, list) and not v:  # an empty default list: TOML "[]" would not validate
            lines.append(f"# {key} = []  (none){comment}")
        else:
            lines.append(f"{key} = {_value(v)}{comment}")
    return lines


def to_toml(sc: Scenario) -> str:
    """The scenario as TOML, every key written (unset ones as comments)."""
    lines = [
        f"# {sc.name}: every key, defaults filled in (mjship show).  Angles in the file are in degrees",
        "# where the key says _deg; other units are given beside each key.",
    ]
    for name, fields, values in sc.resolved_sections():
        if name == "disturbance":
            for dfields, dvalues in values:
                lines += ["", "[[disturbance]]"] + _table(dvalues, dfields)
        else:
            lines += ["", f"[{name}]"] + _table(values, fields)
    return "\n".join(lines) + "\n"
