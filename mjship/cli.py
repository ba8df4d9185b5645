"""The ``mjship`` command line.

Sub-commands live in modules that each offer ``register(subparsers)``; a
handler returns the exit status.  Bad input (a malformed scenario, an unknown
key, an impossible value) prints one line ``mjship: error: ...`` and exits
with status 2; a simulation blow-up exits with status 3.  Neither leaves a
partial output folder.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from mjship.schema import ScenarioError
from mjship.vessel import SimulationError

#: Modules that add sub-commands (each has ``register(subparsers)``).
COMMAND_MODULES = ["mjship.commands", "mjship.manoeuvre_command", "mjship.environment.commands",
                   "mjship.report_paper_a", "mjship.mc_command",
                   "mjship.render.commands", "mjship.report_sea_keeping"]


class UsageError(ValueError):
    """A command-line argument is wrong."""


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="mjship", description="Marine-vessel simulation on MuJoCo.")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name in COMMAND_MODULES:
        importlib.import_module(name).register(sub)
    return parser


def _quiet_mujoco_warnings() -> list[str]:
    """Collect MuJoCo's printed warnings; the CLI reports them in its own one-line error."""
    import mujoco

    seen: list[str] = []
    mujoco.set_mju_user_warning(lambda message: seen.append(str(message).strip()))
    return seen


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    mujoco_warnings = _quiet_mujoco_warnings()
    try:
        return int(args.handler(args) or 0)
    except (ScenarioError, UsageError) as err:
        print(f"mjship: error: {err}", file=sys.stderr)
        return 2
    except SimulationError as err:
        detail = f" ({mujoco_warnings[0]})" if mujoco_warnings else ""
        print(f"mjship: simulation failed: {err}{detail}", file=sys.stderr)
        return 3
    except KeyboardInterrupt:
        print("mjship: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
