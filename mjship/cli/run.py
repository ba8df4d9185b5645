"""``mjship run``: one scenario -> log.csv, summary.json and figures (``--video``: also a film)."""

from __future__ import annotations

from pathlib import Path

from mjship.cli.common import _progress, add_overrides, scenario_from_args
from mjship.core.outdir import add_force_argument
from mjship.core.output import atomic_directory, log_columns, write_json, write_log_csv
from mjship.scenario.scenario import Scenario


def write_run(folder: Path, scenario: Scenario, log, setup, *, label: str) -> dict:
    """log.csv, columns.json, summary.json and figures of one run into ``folder``.

    The figures follow the run's kind (:mod:`mjship.render.explain`): ``tracking.png`` for a
    path, ``heading.png`` for a heading, ``route.png`` for a route, ``manoeuvre.png``
    for a manoeuvre; always ``states.png``.  ``summary["figures"]`` names them.
    """
    from mjship.core import runfolder
    from mjship.render import explain

    summary = scenario.summary(log, setup, label=label)  # the same as the Python API's
    write_log_csv(log, folder / "log.csv")
    runfolder.write_columns(log_columns(log)[0], folder / "columns.json", log.actuator_info)
    explain.write_figures(folder, setup, log, title=scenario.name, label=label, summary=summary)
    write_json(summary, folder / "summary.json")
    return summary


def _controller_label(setup) -> str:
    return getattr(setup.controller, "name", type(setup.controller).__name__)


def _expected_files(scenario: Scenario, args) -> list[str]:
    """The names ``mjship run`` may write (for ``--force``: a file of yours there is refused before the run)."""
    if not args.force:
        return []
    from mjship.scenario.summary import figure_names, run_kind

    kind = run_kind(scenario.build())
    figures = {*figure_names(kind, {}), *figure_names(kind, {"manoeuvre": {"type": ""}})}
    return ["log.csv", "columns.json", "summary.json", *sorted(figures)] + (["video.mp4"] if args.video else [])


def cmd_run(args) -> int:
    scenario = scenario_from_args(args)
    if args.video:
        from mjship.cli import render

        render.check_gl()
    from mjship.render.explain import headline

    with atomic_directory(args.out, force=args.force, expected=_expected_files(scenario, args)) as tmp:
        log, setup = scenario.run(progress=_progress(scenario.name))
        summary = write_run(tmp, scenario, log, setup, label=_controller_label(setup))
        if args.video:
            render.film(
                setup, log, tmp / "video.mp4", kind="video", options=render.default_options(), title=scenario.name
            )
    files = ["log.csv", "columns.json", "summary.json", *summary["figures"]] + (["video.mp4"] if args.video else [])
    print(f"{scenario.name}: {headline(summary)} -> {args.out}/ ({', '.join(files)})")
    if args.video:
        print(f"video: {Path(args.out) / 'video.mp4'}")
    return 0


def register(sub) -> None:
    p = sub.add_parser("run", help="run a scenario: log.csv, summary.json, figures")
    p.add_argument("scenario", help="scenario file or shipped scenario name (see 'mjship list')")
    p.add_argument("--out", required=True, help="output folder (new or empty; see --force)")
    p.add_argument("--video", action="store_true", help="also film the run: video.mp4 (see 'mjship render')")
    add_force_argument(p)
    add_overrides(p)
    p.set_defaults(handler=cmd_run)
