"""``mjship list``: the shipped scenarios and their descriptions."""

from __future__ import annotations

import tomllib

from mjship.scenario.scenario import shipped_scenarios


def cmd_list(args) -> int:
    for name, path in shipped_scenarios().items():
        with open(path, "rb") as fh:
            description = tomllib.load(fh)["scenario"].get("description", "")
        print(f"{name:32s} {description}")
    return 0


def register(sub) -> None:
    p = sub.add_parser("list", help="list the shipped scenarios (print one with 'mjship show NAME')")
    p.set_defaults(handler=cmd_list)
