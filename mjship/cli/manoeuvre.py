"""``mjship manoeuvre``: run a manoeuvre scenario and report its metrics.

It also adds a ``manoeuvre`` section to ``summary.json`` of ``mjship run`` and
``mjship compare`` for scenarios whose controller is a manoeuvre
(:func:`mjship.scenario.container.manoeuvre_metrics`).
"""

from __future__ import annotations

import math

from mjship.cli import common
from mjship.core.outdir import add_force_argument
from mjship.core.output import atomic_directory, write_json, write_log_csv
from mjship.core.schema import ScenarioError
from mjship.metrics.manoeuvres import headline
from mjship.scenario.container import manoeuvre_metrics


def _too_short(scenario, log, err) -> str:
    """The manoeuvre did not complete: say the run's length and the approach speed that set it."""
    u0 = float(log.column("u")[0]) if "u" in log.state_names else math.nan
    vessel = scenario.data.get("vessel", {})
    rpm = f" at [vessel].n_rpm = {vessel['n_rpm']:g} rpm" if "n_rpm" in vessel else ""
    return (
        f"{err} within [scenario].duration = {scenario.settings['duration']:g} s; the approach speed is "
        f"{u0:.3g} m/s{rpm}: lengthen the run or raise the speed"
    )


def cmd_manoeuvre(args) -> int:
    scenario = common.scenario_from_args(args)
    with atomic_directory(args.out, force=args.force) as tmp:
        log, setup = scenario.run(progress=common._progress(scenario.name))
        try:
            metrics = manoeuvre_metrics(setup, log)
        except ValueError as err:
            raise ScenarioError(_too_short(scenario, log, err)) from None
        if metrics is None:
            raise ScenarioError(
                "[controller].type: mjship manoeuvre needs a manoeuvre controller (rudder_step or zigzag)"
            )
        from mjship.core import runfolder
        from mjship.core.output import log_columns
        from mjship.scenario.resolved import resolved

        write_log_csv(log, tmp / "log.csv")
        runfolder.write_columns(log_columns(log)[0], tmp / "columns.json", log.actuator_info)
        write_json(
            {
                "scenario": scenario.name,
                "manoeuvre": metrics,
                "settings": scenario.settings,
                "wall_time_s": log.wall_time,
                "resolved_scenario": resolved(scenario),
                "provenance": runfolder.provenance(),
            },
            tmp / "summary.json",
        )
        from mjship.render.plots import manoeuvre_figure

        manoeuvre_figure(log, metrics, tmp / "manoeuvre.png", title=scenario.name)
    print(f"{scenario.name}: {headline(metrics)} -> {args.out}/")
    return 0


def register(sub) -> None:
    p = sub.add_parser("manoeuvre", help="run a manoeuvre scenario (turning circle, zig-zag) and report its metrics")
    p.add_argument("scenario", help="scenario file or shipped scenario name")
    p.add_argument("--out", required=True, help="output folder (new or empty; see --force)")
    add_force_argument(p)
    common.add_overrides(p)
    p.set_defaults(handler=cmd_manoeuvre)
