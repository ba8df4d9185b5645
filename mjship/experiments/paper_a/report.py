"""``mjship report paper-a --out DIR``: paper A reproduced, claim by claim.

Writes ``DIR/report.md``, ``DIR/summary.json`` and figures.  Everything is
computed on the spot: linear analysis (:mod:`mjship.experiments.paper_a.analysis`), design checks,
and closed-loop runs (:mod:`mjship.experiments.paper_a.runs`) on the MuJoCo plants where they
are registered, cross-checked by the exact zero-order-hold simulation.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from mjship.core.output import write_json  # noqa: E402
from mjship.experiments.paper_a import runs  # noqa: E402
from mjship.experiments.paper_a.analysis import (  # noqa: E402
    UnstableLoopWarning,
    controllability,
    design_check,
    eigenvalues,
    eq20_check,
    transfer_functions,
    zpk,
)
from mjship.vessels.linear.models import MODELS  # noqa: E402


def _c(z) -> str:
    z = complex(z)
    return f"{z.real:.6g}" if abs(z.imag) < 1e-12 else f"{z.real:.6g} {'+' if z.imag >= 0 else '-'} {abs(z.imag):.6g}j"


def _poly(p) -> str:
    n = len(p) - 1
    return " ".join(
        f"{c:+.6g}" + (f" s^{n - i}" if n - i > 1 else (" s" if n - i == 1 else "")) for i, c in enumerate(p)
    )


def _heading_figure(path: Path, runs_: list, title: str, *, rudder_deg: bool = True) -> None:
    fig, ax = plt.subplots(4, 1, figsize=(9, 9), sharex=True, constrained_layout=True)
    for run in runs_:
        ax[0].plot(run.t, run.psi, lw=1, label=f"psi {run.label}")
        ax[1].plot(run.t, run.p, lw=1, label=run.label)
        ax[2].plot(run.t, run.error, lw=1, label=run.label)
        (line,) = ax[3].plot(run.t, np.degrees(run.demand), lw=0.8, label=f"demand {run.label}")
        ax[3].plot(run.t, np.degrees(run.rudder), lw=1.2, ls="--", color=line.get_color(), label=f"rudder {run.label}")
    rudder = max(float(np.max(np.abs(run.rudder))) for run in runs_)
    demand = max(float(np.max(np.abs(run.demand))) for run in runs_)
    if demand > 3 * rudder:  # show the rudder; the demand runs off the axis
        ax[3].set_ylim(-2 * np.degrees(rudder), 2 * np.degrees(rudder))
        ax[3].set_title(f"rudder demand clipped (it reaches {np.degrees(demand):.3g} deg)", fontsize=9)
    ax[0].plot(runs_[0].t, runs_[0].psi_o, "k:", lw=1.5, label="psi_o")
    ax[0].set_ylabel("heading [rad]")
    ax[1].set_ylabel("p [rad/s]")
    ax[2].set_ylabel("psi_o - psi [rad]")
    ax[3].set_ylabel("rudder [deg]")
    ax[3].set_xlabel("t [s]")
    for a in ax:
        a.grid(alpha=0.3)
        a.legend(fontsize=7, loc="upper right")
    fig.suptitle(title)
    fig.savefig(path, dpi=75)
    plt.close(fig)


def _linear_section(out: Path, lines: list, summary: dict) -> None:
    lines += ["## 1. The linear models (eqs. 1, 2, 20, 21)", ""]
    for name, (A, b) in MODELS.items():
        ev = eigenvalues(A)
        rank, sv = controllability(A, b)
        tfs = transfer_functions(A, b, ("r", "p", "psi"))
        lines += [
            f"**{name}** eigenvalues: " + ", ".join(_c(z) for z in ev) + f"; controllability rank {rank} "
            f"(smallest singular value {sv[-1]:.3g}).",
            "",
        ]
        for out_name, tf in tfs.items():
            z, p, _ = zpk(tf)
            lines.append(
                f"- {out_name}/delta: num `{_poly(tf.num)}`, den `{_poly(tf.den)}`; zeros {', '.join(_c(x) for x in z)}"
            )
        lines.append("")
        summary[f"{name}_eigenvalues"] = [[z.real, z.imag] for z in ev]
    chk = eq20_check(*MODELS["A1"])
    summary["eq20"] = {
        "full_unstable_pole": chk["full_unstable_pole"],
        "printed_unstable_pole": chk["printed_unstable_pole"],
        "integrator_lost": chk["integrator_lost"],
    }
    lines += [
        "Eq. (20) as printed cancels its numerator's `s` against the denominator's: poles "
        + ", ".join(_c(z) for z in chk["printed_poles"])
        + f" (no integrator; unstable pole "
        f"{chk['printed_unstable_pole']:.4f}) against the full-precision "
        + ", ".join(_c(z) for z in chk["full_poles"])
        + f" (unstable pole {chk['full_unstable_pole']:.6f}).",
        "",
    ]


def _design_section(lines: list, summary: dict) -> dict:
    lines += ["## 2. Design check (closed-loop poles, Theorem 2 per stage), k = 1000", ""]
    cases = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UnstableLoopWarning)
        for model, (A, b) in MODELS.items():
            for label, ctrl in (
                ("chain delta->r->psi, lambda=1", runs.chain()),
                ("chain + roll rate (weight 1, HF sign)", runs.chain(roll_weight=1.0)),
                ("chain + roll rate (weight 0.1, HF sign)", runs.chain(roll_weight=0.1)),
                ("chain + roll rate (weight 0.1, opposite sign)", runs.chain(roll_weight=0.1, roll_sign=1.0)),
                ("paper five-state, canonical u..u''''", runs.five_state(model, physical=False)),
                ("paper five-state, physical [v r p phi psi]", runs.five_state(model, physical=True)),
            ):
                chk = design_check(A, b, ctrl)
                cases[(model, label)] = chk
                lines.append(
                    f"- **{model}, {label}**: {'stable' if chk.stable else '**UNSTABLE**'}, poles "
                    + ", ".join(_c(z) for z in chk.poles)
                    + "; Theorem 2: "
                    + ", ".join(f"{s.name} {s.infimum:.3g} ({s.verdict})" for s in chk.stages)
                )
                summary.setdefault("design", {})[f"{model}: {label}"] = {
                    "stable": chk.stable,
                    "max_real_pole": chk.max_real_pole,
                }
    lines.append("")
    return cases


def build_report(out: Path, *, quick: bool = False) -> dict:
    out = Path(out)
    lines = _SectionProgress(
        [
            "# Paper A reproduced: Tytus high-gain feedback and enclosure LOS",
            "",
            "Generated by `mjship report paper-a`. Heading errors are `psi_o - psi` [rad]; `late` = the "
            "second half of a run. The linear runs use paper A's models at full precision.",
            "",
        ]
    )
    if quick:
        lines += ["**Quick mode: shortened runs; the verdicts below need the full runs.**", ""]
    summary: dict = {"quick": quick, "claims": []}
    _linear_section(out, lines, summary)
    design = _design_section(lines, summary)
    from mjship.experiments.paper_a import report_runs as part2

    part2.closed_loop_sections(out, lines, summary, design, quick=quick, heading_figure=_heading_figure)
    lines.done()
    from mjship.core.runfolder import provenance

    summary["provenance"] = provenance()
    (out / "report.md").write_text("\n".join(lines) + "\n")
    write_json(summary, out / "summary.json")
    return summary


class _SectionProgress(list):
    """The report's lines; each ``## section`` heading added is reported on stderr as it starts
    (one line each, with the elapsed time and an ETA: :class:`mjship.core.progress.Steps`)."""

    #: The report's sections (10 numbered ones and the claims): the ETA's basis.
    SECTIONS = 11

    def __init__(self, lines):
        from mjship.core.progress import Steps

        super().__init__(lines)
        self._bar = Steps("paper A report", self.SECTIONS)

    def _seen(self, items) -> None:
        for item in items:
            if isinstance(item, str) and item.startswith("## "):
                self._bar.step(item[3:].strip()[:60])

    def __iadd__(self, items):
        items = list(items)
        self._seen(items)
        return super().__iadd__(items)

    def append(self, item) -> None:
        self._seen([item])
        super().append(item)

    def extend(self, items) -> None:
        self.__iadd__(items)

    def done(self) -> None:
        self._bar.close()
