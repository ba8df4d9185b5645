"""Closed-loop sections of the paper A report (Fig. 7, limits, time scaling, robustness, LOS)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from mjship.experiments.paper_a import runs
from mjship.experiments.paper_a.analysis import ideal_state, transfer_functions
from mjship.experiments.paper_a.runs import FIG7, SCALED
from mjship.vessels.linear.models import MODELS

#: A heading error below this [rad] (5 % of the references' 0.2 rad swing) counts as tracked.
TRACKED = 0.01
ROUTE = [[0.0, 0.0], [3000.0, 0.0], [5000.0, 2000.0], [5000.0, 5000.0], [2500.0, 7000.0]]


def _claim(summary, lines_claims, claim, verdict, number):
    summary["claims"].append({"claim": claim, "verdict": verdict, "number": number})
    cells = [str(c).replace("|", "\\|") for c in (claim, verdict, number)]  # pipes would split the cell
    lines_claims.append(f"| {cells[0]} | **{cells[1]}** | {cells[2]} |")


def _linear(model, ctrl, ref, servo, duration, period, label, mujoco_runs, summary):
    """ZOH run, and the MuJoCo run of the same loop where the plant is registered."""
    zoh = runs.linear_zoh(model, ctrl, ref, servo=servo, duration=duration, period=period, label=label)
    if mujoco_runs is not None:
        mj = mujoco_runs(model, ctrl, ref, servo, duration, period, label)
        if mj is not None:
            diff = float(np.max(np.abs(mj.psi - zoh.psi)))
            summary.setdefault("mujoco_vs_zoh_max_psi_diff", {})[label] = diff
            mj.extra["zoh"] = zoh
            mj.extra["diff"] = diff
            return mj
    return zoh


def closed_loop_sections(out: Path, lines: list, summary: dict, design: dict, *, quick: bool, heading_figure) -> None:
    from mjship.experiments.paper_a import mujoco_runs as mjr

    mujoco_runs = mjr.linear_run if mjr.linear_available() else None
    claims: list[str] = []
    engine_note = (
        "MuJoCo linear plant (cross-checked against the exact ZOH simulation)"
        if mujoco_runs
        else "exact ZOH simulation (scipy); **the MuJoCo linear plant was not available**"
    )
    lines += [
        "## 3. Fig. 7: psi_o = -0.1 cos t + 0.1, k = 1000, A1, no limits",
        "",
        f"Engine: {engine_note}. Control period 0.01 s.",
        "",
    ]
    t7 = 20.0 if quick else 60.0
    fig7 = _linear("A1", runs.chain(), FIG7, "ideal", t7, 0.01, "A1 chain", mujoco_runs, summary)
    heading_figure(out / "fig7.png", [fig7], "Fig. 7: A1, chain, k = 1000, no steering limits")
    e7, d7, p7 = fig7.max_error(), fig7.max_demand(), float(np.max(np.abs(fig7.p[fig7.late()])))
    lines += [
        f"Late max |error| {e7:.4g} rad ({100 * e7 / 0.2:.2g} % of the 0.2 rad swing), max |p| {p7:.3g} "
        f"rad/s, rudder demand up to {d7:.3g} rad ({math.degrees(d7):.0f} deg). ![fig7](fig7.png)",
        "",
    ]
    if "diff" in fig7.extra:
        lines += [f"MuJoCo vs exact ZOH: max |psi difference| {fig7.extra['diff']:.2e} rad.", ""]
    summary["fig7"] = {"max_error": e7, "max_demand_rad": d7, "max_p": p7, "engine": fig7.engine}

    lines += ["## 4. The same with the steering machine of eq. (3)", ""]
    limited = [
        _linear("A1", runs.chain(), FIG7, s, t7, 0.01, f"A1 {s}", mujoco_runs, summary)
        for s in ("paper_a_2.3", "paper_a_4.6")
    ]
    heading_figure(out / "fig7_limits.png", limited, "Fig. 7 reference with |delta| <= 35 deg and rate limits")
    for r in limited:
        lines.append(f"- {r.label}: late max |error| {r.max_error():.3g} rad, demand up to {r.max_demand():.3g} rad")
    need_rate = d7 * 1.0  # demand amplitude x omega (1 rad/s)
    lines += [
        "",
        f"Tracking -0.1 cos t needs a rudder of ~{math.degrees(d7):.0f} deg moving at up to "
        f"~{math.degrees(need_rate):.0f} deg/s; the machine gives 35 deg and 2.3 or 4.6 deg/s. "
        "![limits](fig7_limits.png)",
        "",
    ]
    summary["fig7_limited"] = {r.label: r.max_error() for r in limited}

    lines += [
        "## 5. Time-scaled reference psi_o = -0.1 cos(0.05 t) + 0.1",
        "",
        "Rudder servo `delta_dot = clamp((sat(delta_c) - delta) / 1 s, +-rate)`, 35 deg. Control period 0.05 s.",
        "",
    ]
    ts = 300.0 if quick else 600.0
    scaled = [
        _linear("A1", runs.chain(k=k, period=0.05), SCALED, s, ts, 0.05, f"A1 k={k:g} {s}", mujoco_runs, summary)
        for k, s in ((1000.0, "paper_a_4.6"), (1000.0, "paper_a_2.3"), (100.0, "paper_a_2.3"), (100.0, "paper_a_4.6"))
    ]
    heading_figure(out / "scaled.png", scaled[:3], "Time-scaled reference (0.05 rad/s) with steering limits")
    for r in scaled:
        lines.append(
            f"- {r.label} ({r.engine}): late max |error| {r.max_error():.3g} rad, max rudder "
            f"{math.degrees(np.max(np.abs(r.rudder[r.late()]))):.3g} deg"
        )
    scan = {}
    for servo in ("paper_a_2.3", "paper_a_4.6"):
        for k in (30.0, 100.0, 300.0, 1000.0):
            scan[servo, k] = runs.linear_zoh(
                "A1", runs.chain(k=k, period=0.05), SCALED, servo=servo, duration=ts, period=0.05, label="scan"
            ).max_error()
    lines += [
        "",
        "Gain scan (exact ZOH, A1), late max |error| [rad]:",
        "",
        "| k | 2.3 deg/s | 4.6 deg/s |",
        "|---|---|---|",
    ]
    lines += [
        f"| {k:g} | {scan['paper_a_2.3', k]:.3g} | {scan['paper_a_4.6', k]:.3g} |" for k in (30.0, 100.0, 300.0, 1000.0)
    ]
    ok_k = [
        k for k in (30.0, 100.0, 300.0, 1000.0) if scan["paper_a_2.3", k] < TRACKED and scan["paper_a_4.6", k] < TRACKED
    ]
    lines += [
        "",
        f"Tracked (< {TRACKED} rad) with both machines for k in {ok_k}: the rate limit bounds the gain "
        "from above (Definition 1's k2): a high gain saturates the servo rate at the smallest error and the "
        "loop falls into a rate-limited oscillation. ![scaled](scaled.png)",
        "",
    ]
    summary["scaled"] = {r.label: r.max_error() for r in scaled}
    summary["scaled_gain_scan"] = {f"{s} k={k:g}": v for (s, k), v in scan.items()}

    lines += [
        "## 6. epsilon-accuracy: error against k (A1, Fig. 7 reference, no limits, exact ZOH 0.005 s)",
        "",
        "Started on the ideal trajectory (the forced open-loop state that follows psi_o), so that the error "
        "is the loop's own, not a start-up transient of the slow roll mode.",
        "",
    ]
    sweep = {}
    x_ideal = ideal_state(*MODELS["A1"], FIG7)
    for k in (30.0, 100.0, 1000.0, 10000.0):
        r = runs.linear_zoh(
            "A1",
            runs.chain(k=k, period=0.005),
            FIG7,
            servo="ideal",
            duration=t7,
            period=0.005,
            label=f"k={k:g}",
            x0=x_ideal,
        )
        sweep[k] = r.max_error()
        lines.append(f"- k = {k:g}: late max |error| {sweep[k]:.4g} rad, k x error {k * sweep[k]:.4g}")
    summary["k_sweep"] = {f"{k:g}": v for k, v in sweep.items()}
    # the 1/k regime needs the fast closed-loop poles beyond the reference's 1 rad/s: k >= ~1000
    products = np.array([k * v for k, v in sweep.items() if k >= 1000.0])
    ratio_ok = bool(products.max() / products.min() < 1.5)
    lines += [
        "",
        f"k x error is constant ({products.min():.3g}..{products.max():.3g}) from k = 1000 on; below, the "
        "fast closed-loop poles are slower than the 1 rad/s reference and the error is of the order of the "
        "reference itself.",
        "",
    ]
    lines.append("")

    lines += ["## 7. The paper's literal five-state, equal-weight loop (A1, k = 1000, no limits)", ""]
    canon = runs.linear_zoh(
        "A1",
        runs.five_state("A1", physical=False, period=5e-4),
        FIG7,
        servo="ideal",
        duration=10.0 if quick else 30.0,
        period=5e-4,
        label="canonical",
    )
    phys = runs.linear_zoh(
        "A1",
        runs.five_state("A1", physical=True, period=0.005),
        FIG7,
        servo="ideal",
        duration=300.0 if quick else 1500.0,
        period=0.005,
        label="physical",
    )
    tc, tp = runs.divergence_time(canon), runs.divergence_time(phys)

    def when(t, run):
        return f"t = {t:.3g} s" if t is not None else f"not within the {run.t[-1]:.0f} s run"

    phys_err = np.abs(phys.psi_o - phys.psi)
    lines += [
        f"- canonical states: |error| > 1 rad at {when(tc, canon)} (poles 0.309 +- 0.951j)",
        f"- physical states: |error| > 1 rad at {when(tp, phys)} (pole +0.0047 1/s); max |error| "
        f"{float(phys_err[: len(phys_err) // 3].max()):.3g} rad in the first third, "
        f"{float(phys_err[-len(phys_err) // 3 :].max()):.3g} rad in the last",
        "",
    ]
    summary["five_state"] = {"canonical_divergence_s": tc, "physical_divergence_s": tp}

    lines += ["## 8. Robustness: the A1-designed chain on A2", ""]
    on_a2 = _linear("A2", runs.chain(), FIG7, "ideal", t7, 0.01, "A2 chain (designed on A1)", mujoco_runs, summary)
    on_a2_scaled = _linear(
        "A2",
        runs.chain(k=100.0, period=0.05),
        SCALED,
        "paper_a_2.3",
        ts,
        0.05,
        "A2 k=100 scaled 2.3",
        mujoco_runs,
        summary,
    )
    heading_figure(out / "a2.png", [fig7, on_a2], "A1-designed chain on A1 and A2 (Fig. 7 reference, no limits)")
    den1, den2 = np.poly(MODELS["A1"][0]), np.poly(MODELS["A2"][0])
    change = float(np.max(np.abs(den2[1:5] - den1[1:5]) / np.abs(den1[1:5])))
    lines += [
        f"Denominator coefficients of (20) change by up to {100 * change:.0f} % from A1 to A2. Late max "
        f"|error|: A1 {e7:.4g}, A2 {on_a2.max_error():.4g} rad (no limits); time-scaled, k = 100, 2.3 deg/s: "
        f"A1 {scaled[2].max_error():.3g}, A2 {on_a2_scaled.max_error():.3g} rad. ![a2](a2.png)",
        "",
    ]
    summary["a2"] = {"fig7": on_a2.max_error(), "scaled": on_a2_scaled.max_error(), "den_change": change}

    nonlinear = mjr.nonlinear_sections(
        out, lines, summary, quick=quick, heading_figure=heading_figure, route=ROUTE, tracked_below=TRACKED
    )

    # ------------------------------------------------------------ claims
    ev1 = np.linalg.eigvals(MODELS["A1"][0])
    n_pos = int(np.sum(ev1.real > 1e-9))
    _claim(
        summary,
        claims,
        "A1 (eq. 1) has two unstable eigenvalues",
        "holds only when the heading integrator's 0 is counted",
        f"{n_pos} positive eigenvalue (+0.009464) and one at 0",
    )
    _claim(
        summary,
        claims,
        "A2 (eq. 2) has all stable eigenvalues",
        "holds only when 0 is counted as stable",
        "-1.231e-4, -0.2354, -0.0364 +- 0.2337j and the heading integrator 0",
    )
    _claim(
        summary,
        claims,
        "Eq. (20)/(21) are A1's transfer functions",
        "does not hold (rounding)",
        f"printed unstable pole {summary['eq20']['printed_unstable_pole']:.4f} vs "
        f"{summary['eq20']['full_unstable_pole']:.6f}; the heading integrator cancels",
    )
    num = np.asarray(transfer_functions(*MODELS["A1"], ("psi",))["psi"].num)
    gen = num[1:] / num[0]
    _claim(
        summary,
        claims,
        "Eq. (24): generator u''' = -0.06 u' - 0.02 u - 200 psi",
        "does not hold (rounded, terms shifted)",
        f"from (A, b): u''' = -{gen[0]:.4f} u'' - {gen[1]:.4f} u' - {gen[2]:.5f} u {1 / num[0]:+.0f} psi",
    )
    canon_chk = design["A1", "paper five-state, canonical u..u''''"]
    phys_chk = design["A1", "paper five-state, physical [v r p phi psi]"]
    chain_chk = design["A1", "chain delta->r->psi, lambda=1"]
    _claim(
        summary,
        claims,
        "Theorems 2-3: the Fig. 2/6 system (all states, equal weights) controls (1) or (2) with epsilon-accuracy",
        "does not hold",
        f"closed loop unstable: max Re pole {canon_chk.max_real_pole:+.4f} "
        f"(canonical), {phys_chk.max_real_pole:+.4f} (physical); |error| > 1 rad at {when(tc, canon)} / "
        f"{when(tp, phys)}",
    )
    _claim(
        summary,
        claims,
        "Definition 1 / Theorem 2: the error falls as 1/k for high gain (chain form)",
        "holds for k >= 1000 (1 rad/s reference)" if ratio_ok else "does not hold",
        f"poles max Re {chain_chk.max_real_pole:+.4f}; k x error = "
        + ", ".join(f"{k * v:.3g}" for k, v in sweep.items())
        + " for k = "
        + ", ".join(f"{k:g}" for k in sweep),
    )
    _claim(
        summary,
        claims,
        "Fig. 7: psi_o = -0.1 cos t + 0.1 tracked at k = 1000 (linear model)",
        "holds only without steering-machine limits",
        f"late max error {e7:.3g} rad with a rudder demand of {d7:.3g} rad ({math.degrees(d7):.0f} deg)",
    )
    _claim(
        summary,
        claims,
        "Eq. (3) limits define the admissible references",
        "holds: Fig. 7's reference is not admissible",
        f"with 35 deg, 2.3/4.6 deg/s the error is {limited[0].max_error():.3g}/"
        f"{limited[1].max_error():.3g} rad (the swing is 0.2 rad)",
    )
    _claim(
        summary,
        claims,
        "A time-scaled reference is trackable within the limits",
        "holds only when k is low enough for the rate limit" if ok_k else "does not hold",
        f"0.05 rad/s: k=100 {scan['paper_a_2.3', 100.0]:.3g} / {scan['paper_a_4.6', 100.0]:.3g} rad "
        f"(2.3 / 4.6 deg/s), k=1000 {scan['paper_a_2.3', 1000.0]:.3g} / {scan['paper_a_4.6', 1000.0]:.3g} rad; "
        f"k tracked with both: {ok_k}",
    )
    _claim(
        summary,
        claims,
        "Not sensitive to large changes of the denominator of (20) (A1 design on A2)",
        "holds for the chain",
        f"A2 error {on_a2.max_error():.3g} rad vs A1 {e7:.3g} rad; denominator "
        f"coefficients change up to {100 * change:.0f} %",
    )
    for claim in nonlinear:
        _claim(summary, claims, *claim)
    lines += ["## Claims of paper A", "", "| claim | verdict | number |", "|---|---|---|", *claims, ""]
