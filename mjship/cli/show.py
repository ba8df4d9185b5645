"""``mjship show SCENARIO``: a scenario as TOML with every key, defaults filled in.

The text is :func:`mjship.scenario.resolved.to_toml`: loading it back gives the same
resolved scenario (:func:`~mjship.scenario.resolved.resolved`, what ``summary.json``
stores as ``resolved_scenario``).
"""

from __future__ import annotations

from mjship.scenario.resolved import resolved, to_toml
from mjship.scenario.scenario import load_scenario

__all__ = ["cmd_show", "register", "resolved", "to_toml"]


def cmd_show(args) -> int:
    sc = load_scenario(args.scenario)
    print(to_toml(sc), end="")
    return 0


def register(sub) -> None:
    p = sub.add_parser("show", help="print a scenario as TOML with every key (defaults filled in), to copy and edit")
    p.add_argument("scenario", help="scenario file or shipped scenario name (see 'mjship list')")
    p.set_defaults(handler=cmd_show)
