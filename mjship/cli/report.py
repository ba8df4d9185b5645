"""``mjship report paper-a|sea-keeping --out DIR``: paper A reproduced claim by claim
(:mod:`mjship.experiments.paper_a.report`); issue 14's control targets measured
(:mod:`mjship.experiments.sea_keeping.report`)."""

from __future__ import annotations

from mjship.core.outdir import add_force_argument
from mjship.core.output import atomic_directory
from mjship.experiments.paper_a import report as paper_a_report


def register(sub) -> None:
    parser = sub.add_parser("report", help="generate a reproduction report")
    reports = parser.add_subparsers(dest="report", required=True, metavar="REPORT")
    a = reports.add_parser("paper-a", help="paper A (Tytus high-gain control, LOS) reproduced claim by claim")
    a.add_argument("--out", required=True, help="output folder (new or empty; see --force)")
    add_force_argument(a)
    a.add_argument("--quick", action="store_true", help="shorter runs (for tests); the verdicts need the full runs")
    a.set_defaults(handler=cmd_report_paper_a)
    s = reports.add_parser("sea-keeping", help="issue 14's control targets measured, with verdicts")
    s.add_argument("--out", required=True, help="output folder (new or empty; see --force)")
    add_force_argument(s)
    s.add_argument("--quick", action="store_true", help="shorter runs (for tests); the verdicts need the full runs")
    s.set_defaults(handler=cmd_report_sea_keeping)


def cmd_report_paper_a(args) -> int:
    with atomic_directory(args.out, force=args.force) as tmp:
        summary = paper_a_report.build_report(tmp, quick=args.quick)
    print(f"paper A report: {len(summary['claims'])} claims -> {args.out}/report.md")
    return 0


def cmd_report_sea_keeping(args) -> int:
    from mjship.experiments.sea_keeping import report as sea_keeping_report

    with atomic_directory(args.out, force=args.force) as tmp:
        summary = sea_keeping_report.build_report(tmp, quick=args.quick)
    missed = sum(1 for t in summary["targets"] if t["verdict"].startswith("MISSED"))
    print(f"sea-keeping report: {len(summary['targets'])} rows, {missed} targets missed -> {args.out}/report.md")
    return 0
