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

from mjship.core.schema import ScenarioError, take
from mjship.scenario import scenario as scn
from mjship.scenario.registry import EXTRA_FIELDS


def _sections(sc: scn.Scenario):
    """``(name, fields or None, values)`` per section, in file order; disturbance is a list."""
    vtype, vessel = sc._vessel_type()
    out = [("scenario", scn.SCENARIO_FIELDS, sc.settings), ("vessel", vtype.fields, vessel)]
    ctype, controller = scn._typed(sc.data["controller"], scn.CONTROLLERS, "controller")
    out.append(("controller", ctype.fields, controller))
    if "reference" in sc.data:
        rtype, reference = scn._typed(sc.data["reference"], scn.REFERENCES, "reference")
        out.append(("reference", rtype.fields, reference))
    out.append(("initial", vtype.initial_fields, take(sc.data.get("initial", {}), vtype.initial_fields, "[initial]")))
    tables = []
    for table in sc._disturbance_tables():
        dtype, values = scn._typed(table, scn.DISTURBANCES, "disturbance")
        tables.append((dtype.fields, values))
    if tables:
        out.append(("disturbance", None, tables))
    extra = EXTRA_FIELDS
    for name in scn.EXTRA_SECTIONS:
        if name in sc.data:
            fields = extra.get(name)
            values = take(sc.data[name], fields, f"[{name}]") if fields else dict(sc.data[name])
            out.append((name, fields, values))
    return out


def resolved(sc: scn.Scenario) -> dict:
    """Every section of ``sc`` with its defaults filled in (``None``: unset)."""
    data = {}
    for name, _fields, values in _sections(sc):
        data[name] = [dict(v) for _, v in values] if name == "disturbance" else dict(values)
    return data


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


def to_toml(sc: scn.Scenario) -> str:
    """The scenario as TOML, every key written (unset ones as comments)."""
    lines = [f"# {sc.name}: every key, defaults filled in (mjship show).  Angles in the file are in degrees",
             "# where the key says _deg; other units are given beside each key."]
    for name, fields, values in _sections(sc):
        if name == "disturbance":
            for dfields, dvalues in values:
                lines += ["", "[[disturbance]]"] + _table(dvalues, dfields)
        else:
            lines += ["", f"[{name}]"] + _table(values, fields)
    return "\n".join(lines) + "\n"
