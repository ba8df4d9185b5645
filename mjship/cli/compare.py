"""``mjship compare``: paper B's C1, C2 and C3 on one scenario, plotted together."""

from __future__ import annotations

from mjship.cli.common import _progress, add_overrides, scenario_from_args
from mjship.cli.run import write_run
from mjship.controllers.gains import PAPER_B_TABLE1
from mjship.core.outdir import add_force_argument
from mjship.core.output import atomic_directory, write_json
from mjship.render import plots
from mjship.scenario.scenario import Scenario, ScenarioError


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
        print(
            f"{label}: cost {s['cost_eq29']:.6g} m^2, final error {s['final_position_error']:.4g} m, "
            f"actuators saturated {100 * s['saturated_fraction']:.0f} % of the time"
        )
    print(f"-> {args.out}/compare.png")
    return 0


def register(sub) -> None:
    p = sub.add_parser("compare", help="run C1, C2 and C3 on a scenario and plot them together")
    p.add_argument("scenario", help="scenario file or shipped scenario name with a linear_algebra controller")
    p.add_argument(
        "--out",
        required=True,
        help="output folder (new or empty; see --force): C1/, C2/, C3/, compare.png, summary.json",
    )
    p.add_argument(
        "--roots",
        type=float,
        default=None,
        help="one error-polynomial root in (0, 1) for all controllers (default: the scenario's, or Table 1)",
    )
    add_force_argument(p)
    add_overrides(p)
    p.set_defaults(handler=cmd_compare)
