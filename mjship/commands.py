"""Core sub-commands: ``run``, ``compare``, ``list`` and ``demo``."""

from __future__ import annotations

import sys
import tomllib
from pathlib import Path

from tqdm import tqdm

from controllers.gains import PAPER_B_TABLE1
from mjship import plots
from mjship.output import atomic_directory, write_json, write_log_csv
from mjship.scenario import Scenario, ScenarioError, load_scenario, shipped_scenarios


def add_overrides(parser) -> None:
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="SECTION.KEY=VALUE",
                        help="override a scenario value, e.g. --set vessel.params=\"lefeber\" "
                             "(VALUE is a TOML value; repeatable)")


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
        scenario = scenario.with_changes(section, **{name: parsed})
    return scenario


def _progress(description: str):
    bar = tqdm(total=None, desc=description, unit="step", leave=False, disable=None, file=sys.stderr)

    def update(done, total):
        if bar.total is None:
            bar.total = total
        bar.n = done
        if done == total or done % 50 == 0:
            bar.refresh()
        if done == total:
            bar.close()
    return update


#: Functions ``hook(setup, log) -> (key, dict) or None`` whose sections are added to every
#: run's summary.json (plugins append to it).
SUMMARY_HOOKS: list = [
    # what "integrator = auto" resolved to, and whether the hydrodynamics ran inside MuJoCo
    lambda setup, log: ("engine", {"integrator": getattr(setup.plant, "integrator", "euler"),
                                   "native_hydrodynamics": bool(getattr(setup.plant, "native", False))}),
]


def write_run(folder: Path, scenario: Scenario, log, setup, *, label: str) -> dict:
    """log.csv, summary.json and figures of one run into ``folder``."""
    summary = {"scenario": scenario.name, "controller": label, **log.summary(setup.limits),
               "settings": scenario.settings}
    for hook in SUMMARY_HOOKS:
        section = hook(setup, log)
        if section is not None:
            summary[section[0]] = section[1]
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
        from mjship.render import commands as render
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
    variants = compare_variants(scenario, args.roots)
    with atomic_directory(args.out) as tmp:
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
              f"saturated {100 * s['saturated_fraction']:.0f} %")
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
    with atomic_directory(out) as tmp:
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
        plots.tracking_figure(logs, tmp / "paper-b-4.3-compare.png",
                              title="paper B 4.3 with +15 % mismatch: C1 keeps an offset, C2/C3 remove it")
    print(f"outputs in {out}/ (eight/log.csv, eight/summary.json, eight/tracking.png, paper-b-4.3-compare.png)")
    return 0


def register(sub) -> None:
    p = sub.add_parser("run", help="run a scenario: log.csv, summary.json, figures")
    p.add_argument("scenario", help="scenario file or shipped scenario name (see 'mjship list')")
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--video", action="store_true", help="also film the run: video.mp4 (see 'mjship render')")
    add_overrides(p)
    p.set_defaults(handler=cmd_run)

    p = sub.add_parser("compare", help="run C1, C2 and C3 on a scenario and plot them together")
    p.add_argument("scenario")
    p.add_argument("--out", required=True)
    p.add_argument("--roots", type=float, default=None,
                   help="one error-polynomial root for all controllers (default: the scenario's, or Table 1)")
    add_overrides(p)
    p.set_defaults(handler=cmd_compare)

    p = sub.add_parser("list", help="list the shipped scenarios")
    p.set_defaults(handler=cmd_list)

    p = sub.add_parser("demo", help="run the showcase and say where its outputs are")
    p.add_argument("--out", default="mjship-demo", help="output folder (default: ./mjship-demo)")
    p.set_defaults(handler=cmd_demo)
