"""``mjship demo``: the showcase runs, and where their outputs are."""

from __future__ import annotations

from pathlib import Path

from mjship.cli.common import _progress
from mjship.cli.compare import compare_variants
from mjship.cli.run import _controller_label, write_run
from mjship.core.outdir import add_force_argument
from mjship.core.output import atomic_directory
from mjship.scenario.scenario import load_scenario


def cmd_demo(args) -> int:
    out = Path(args.out)
    with atomic_directory(out, force=args.force) as tmp:
        eight = load_scenario("eight")
        log, setup = eight.run(progress=_progress("eight"))
        (tmp / "eight").mkdir()
        s = write_run(tmp / "eight", eight, log, setup, label=_controller_label(setup))
        print(f"eight (nominal plant, C2): max position error {s['max_position_error']:.2e} m")
        mismatch = (
            load_scenario("paper-b-4.3-sinusoid")
            .with_changes("vessel", params="lefeber")
            .with_changes("controller", nominal="lefeber", anti_windup=True)
        )
        logs = {}
        for label, variant in compare_variants(mismatch, roots=0.95).items():
            logs[label], setup = variant.run(progress=_progress(f"4.3 {label}"))
            final = logs[label].position_error[-1]
            print(f"paper B 4.3 (+15 % mismatch, Lefeber damping, anti-windup) {label}: final error {final:.2e} m")
        from mjship.render.explain import error_figure

        error_figure(
            logs,
            tmp / "paper-b-4.3-compare.png",
            title="paper B 4.3 with +15 % mismatch: C1 keeps an offset, C2/C3 remove it",
        )
        written = sorted(p.relative_to(tmp).as_posix() for p in tmp.rglob("*") if p.is_file())
    print(f"outputs in {out}/ ({', '.join(written)})")
    return 0


def register(sub) -> None:
    p = sub.add_parser("demo", help="run the showcase and say where its outputs are")
    p.add_argument("--out", default="mjship-demo", help="output folder (new or empty; default: ./mjship-demo)")
    add_force_argument(p)
    p.set_defaults(handler=cmd_demo)
