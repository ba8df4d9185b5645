"""``mjship run``: one scenario -> log.csv, summary.json and figures (``--video``: also a film)."""

from __future__ import annotations

from pathlib import Path

from mjship.cli.common import _progress, add_overrides, scenario_from_args
from mjship.core.output import atomic_directory, write_json, write_log_csv
from mjship.render import plots
from mjship.scenario.scenario import Scenario


def write_run(folder: Path, scenario: Scenario, log, setup, *, label: str) -> dict:
    """log.csv, summary.json and figures of one run into ``folder``."""
    summary = scenario.summary(log, setup, label=label)
    write_log_csv(log, folder / "log.csv")
    write_json(summary, folder / "summary.json")
    plots.tracking_figure({label: log}, folder / "tracking.png", title=f"{scenario.name}: {label}")
    plots.states_figure(log, folder / "states.png", title=scenario.name)
    return summary


def _controller_label(setup) -> str:
    return getattr(setup.controller, "name", type(setup.controller).__name__)


def cmd_run(args) -> int:
    scenario = scenario_from_args(args)
    if args.video:
        from mjship.cli import render
        render.check_gl()
    with atomic_directory(args.out) as tmp:
        log, setup = scenario.run(progress=_progress(scenario.name))
        summary = write_run(tmp, scenario, log, setup, label=_controller_label(setup))
        if args.video:
            render.film(setup, log, tmp / "video.mp4", kind="video", options=render.default_options(),
                        title=scenario.name)
    print(f"{scenario.name}: cost {summary['cost_eq29']:.6g} m^2, RMS error {summary['rms_position_error']:.4g} m, "
          f"final {summary['final_position_error']:.4g} m -> {args.out}/")
    return 0


def register(sub) -> None:
    p = sub.add_parser("run", help="run a scenario: log.csv, summary.json, figures")
    p.add_argument("scenario", help="scenario file or shipped scenario name (see 'mjship list')")
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--video", action="store_true", help="also film the run: video.mp4 (see 'mjship render')")
    add_overrides(p)
    p.set_defaults(handler=cmd_run)
