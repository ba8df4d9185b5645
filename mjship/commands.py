"""Core sub-commands: ``run``, ``compare``, ``list`` and ``demo``."""

from __future__ import annotations

import sys
import tomllib
from pathlib import Path

from tqdm import tqdm

from controllers.gains import PAPER_B_TABLE1
from mjship import plots
from mjship.checks import DEFAULT_MAX_STEPS, SECONDS_PER_STEP, step_budget
from mjship.outdir import add_force_argument
from mjship.output import atomic_directory, log_columns, write_json, write_log_csv
from mjship.scenario import Scenario, ScenarioError, load_scenario, shipped_scenarios


def add_overrides(parser) -> None:
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="SECTION.KEY=VALUE",
                        help="override a scenario value, e.g. --set vessel.params=\"lefeber\" "
                             "(VALUE is a TOML value; repeatable)")
    parser.add_argument("--max-steps", type=int, default=None, metavar="N",
                        help=f"refuse a run of more than N physics steps (duration / timestep; default "
                             f"{DEFAULT_MAX_STEPS:.0e}, about {DEFAULT_MAX_STEPS * SECONDS_PER_STEP / 60:.0f} min)")


def scenario_from_args(args) -> Scenario:
    """The scenario named on the command line, with its ``--set`` overrides applied."""
    scenario = load_scenario(args.scenario)
    for item in args.overrides:
        key, sep, value = item.partition("=")
        section, dot, name = key.partition(".")
        if not sep or not dot or not name:
            raise ScenarioError(f"--set {item!r}: expected SECTION.KEY=VALUE")
        try:
            parsed = tomllib.loads(f"v = {value}")["v"]
        except tomllib.TOMLDecodeError:
            parsed = value  # a bare word is a string
        try:
            scenario = scenario.with_changes(section, **{name: parsed})
        except ScenarioError as err:
            raise ScenarioError(f"--set {item}: {err}") from None
    max_steps = getattr(args, "max_steps", None)
    if max_steps is not None and max_steps < 1:
        raise ScenarioError(f"--max-steps {max_steps}: must be at least 1")
    step_budget(scenario.settings, max_steps=max_steps)
    return scenario


def _progress(description: str):
    """A progress line on stderr for runs that last: in a terminal from the start, in a log
    file (not a terminal) only once the run has taken 5 s, then every ~10 s and at the end."""
    tty = sys.stderr.isatty()
    bar = tqdm(total=None, desc=description, unit="step", leave=not tty, disable=False, file=sys.stderr,
               mininterval=0.1 if tty else 10.0, delay=0.0 if tty else 5.0)

    def update(done, total):
        if bar.total is None:
            bar.total = total
        bar.update(done - bar.n)
        if done == total:
            bar.close()
    return update


#: Functions ``hook(setup, log) -> (key, dict) or None`` whose sections are added to every
#: run's summary.json (plugins append to it).
SUMMARY_HOOKS: list = []


def write_run(folder: Path, scenario: Scenario, log, setup, *, label: str) -> dict:
    """log.csv, columns.json, summary.json and figures of one run into ``folder``.

    The figures follow the run's kind (:mod:`mjship.explain`): ``tracking.png`` for a
    path, ``heading.png`` for a heading, ``route.png`` for a route, ``manoeuvre.png``
    for a manoeuvre; always ``states.png``.  ``summary["figures"]`` names them.
    """
    from mjship import explain, runfolder, show
    summary = {"scenario": scenario.name, "controller": label, "kind": explain.run_kind(setup),
               **log.summary(setup.limits), "settings": scenario.settings}
    for hook in SUMMARY_HOOKS:
        section = hook(setup, log)
        if section is not None:
            summary[section[0]] = section[1]
    summary["resolved_scenario"] = show.resolved(scenario)
    summary["provenance"] = runfolder.provenance()
    write_log_csv(log, folder / "log.csv")
    runfolder.write_columns(log_columns(log)[0], folder / "columns.json")
    summary["figures"] = explain.write_figures(folder, setup, log, title=scenario.name, label=label, summary=summary)
    write_json(summary, folder / "summary.json")
    return summary


def _controller_label(setup) -> str:
    return getattr(setup.controller, "name", type(setup.controller).__name__)


def cmd_run(args) -> int:
    scenario = scenario_from_args(args)
    if args.video:
        from mjship.render import commands as render
        render.check_gl()
    from mjship.explain import headline
    with atomic_directory(args.out, force=args.force) as tmp:
        log, setup = scenario.run(progress=_progress(scenario.name))
        summary = write_run(tmp, scenario, log, setup, label=_controller_label(setup))
        if args.video:
            render.film(setup, log, tmp / "video.mp4", kind="video", options=render.default_options(),
                        title=scenario.name)
    files = ["log.csv", "columns.json", "summary.json", *summary["figures"]] + (["video.mp4"] if args.video else [])
    print(f"{scenario.name}: {headline(summary)} -> {args.out}/ ({', '.join(files)})")
    if args.video:
        print(f"video: {Path(args.out) / 'video.mp4'}")
    return 0


def compare_variants(scenario: Scenario, roots: float | None = None) -> dict[str, Scenario]:
    """C1, C2 and C3 on ``scenario``: with ``roots`` (all equal), the scenario's single
    root, or paper B's Table 1 gains."""
    controller = scenario.data["controller"]
    if controller.get("type") != "linear_algebra":
        raise ScenarioError("compare needs a [controller] of type 'linear_algebra'")
    if roots is None and isinstance(controller.get("roots"), list) and len(controller["roots"]) == 1:
        roots = controller["roots"][0]
    variants = {}
    for p in (0, 1, 2):
        if roots is not None:
            gains = {"roots": [roots] * (p + 1), "k": None, "gains": None}
        else:
            k, ks = PAPER_B_TABLE1[p]
            gains = {"roots": None, "k": k, "gains": list(ks) or None}
        variants[f"C{p + 1}"] = scenario.with_changes("controller", integrators=p, **gains)
    return variants


def cmd_compare(args) -> int:
    scenario = scenario_from_args(args)
    if args.roots is not None and not 0 < args.roots < 1:
        raise ScenarioError(f"--roots {args.roots:g}: must lie in (0, 1)")
    variants = compare_variants(scenario, args.roots)
    for variant in variants.values():
        variant.build()  # every controller's settings checked before the first run starts
    with atomic_directory(args.out, force=args.force) as tmp:
        logs, summaries = {}, {}
        for label, variant in variants.items():
            log, setup = variant.run(progress=_progress(f"{scenario.name} {label}"))
            (tmp / label).mkdir()
            summaries[label] = write_run(tmp / label, variant, log, setup, label=label)
            logs[label] = log
        plots.tracking_figure(logs, tmp / "compare.png", title=f"{scenario.name}: C1, C2, C3")
        write_json({"scenario": scenario.name, "controllers": summaries}, tmp / "summary.json")
    for label, s in summaries.items():
        print(f"{label}: cost {s['cost_eq29']:.6g} m^2, final error {s['final_position_error']:.4g} m, "
              f"actuators saturated {100 * s['saturated_fraction']:.0f} % of the time")
    print(f"-> {args.out}/compare.png")
    return 0


def cmd_list(args) -> int:
    for name, path in shipped_scenarios().items():
        with open(path, "rb") as fh:
            description = tomllib.load(fh)["scenario"].get("description", "")
        print(f"{name:32s} {description}")
    return 0


def cmd_demo(args) -> int:
    out = Path(args.out)
    with atomic_directory(out, force=args.force) as tmp:
        eight = load_scenario("eight")
        log, setup = eight.run(progress=_progress("eight"))
        (tmp / "eight").mkdir()
        s = write_run(tmp / "eight", eight, log, setup, label=_controller_label(setup))
        print(f"eight (nominal plant, C2): max position error {s['max_position_error']:.2e} m")
        mismatch = load_scenario("paper-b-4.3-sinusoid").with_changes("vessel", params="lefeber") \
            .with_changes("controller", nominal="lefeber", anti_windup=True)
        logs = {}
        for label, variant in compare_variants(mismatch, roots=0.95).items():
            logs[label], setup = variant.run(progress=_progress(f"4.3 {label}"))
            final = logs[label].position_error[-1]
            print(f"paper B 4.3 (+15 % mismatch, Lefeber damping, anti-windup) {label}: final error {final:.2e} m")
        from mjship.explain import error_figure
        error_figure(logs, tmp / "paper-b-4.3-compare.png",
                     title="paper B 4.3 with +15 % mismatch: C1 keeps an offset, C2/C3 remove it")
        written = sorted(p.relative_to(tmp).as_posix() for p in tmp.rglob("*") if p.is_file())
    print(f"outputs in {out}/ ({', '.join(written)})")
    return 0


def register(sub) -> None:
    p = sub.add_parser("run", help="run a scenario: log.csv, summary.json, figures")
    p.add_argument("scenario", help="scenario file or shipped scenario name (see 'mjship list')")
    p.add_argument("--out", required=True, help="output folder (new or empty; see --force)")
    p.add_argument("--video", action="store_true", help="also film the run: video.mp4 (see 'mjship render')")
    add_force_argument(p)
    add_overrides(p)
    p.set_defaults(handler=cmd_run)

    p = sub.add_parser("compare", help="run C1, C2 and C3 on a scenario and plot them together")
    p.add_argument("scenario", help="scenario file or shipped scenario name with a linear_algebra controller")
    p.add_argument("--out", required=True,
                   help="output folder (new or empty; see --force): C1/, C2/, C3/, compare.png, summary.json")
    p.add_argument("--roots", type=float, default=None,
                   help="one error-polynomial root in (0, 1) for all controllers (default: the scenario's, or Table 1)")
    add_force_argument(p)
    add_overrides(p)
    p.set_defaults(handler=cmd_compare)

    p = sub.add_parser("list", help="list the shipped scenarios (print one with 'mjship show NAME')")
    p.set_defaults(handler=cmd_list)

    p = sub.add_parser("demo", help="run the showcase and say where its outputs are")
    p.add_argument("--out", default="mjship-demo", help="output folder (new or empty; default: ./mjship-demo)")
    add_force_argument(p)
    p.set_defaults(handler=cmd_demo)
