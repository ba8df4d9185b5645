"""Paper A's runs on the MuJoCo rudder plants (the container helper's ``linear`` and ``container``).

The linear plant is paper A's model in mjship's frame (z up, ``psi``
counter-clockwise): ``psi`` obeys the same loop as in the paper's frame, while
``p`` and ``delta`` change sign (:mod:`mjship.vessels.container.dynamics`).  Positive rudder turns
both plants clockwise, so the chain's rudder sign is -1 on each.
"""

from __future__ import annotations

import math

import numpy as np

from mjship import vessels
from mjship.controllers.los import Route
from mjship.experiments.paper_a import runs

#: Physics timesteps of the report's MuJoCo runs [s]; they divide every control period used.
TIMESTEP = 0.005
SHIP_TIMESTEP = 0.01
#: The plants paper A's report studies (registry names, :mod:`mjship.vessels`): its linear
#: models A1/A2 and the nonlinear container ship.  Data of the experiment, like a scenario file's model.
LINEAR_PLANT = "linear"
SHIP = "container"


def linear_available() -> bool:
    return LINEAR_PLANT in vessels.names()


def container_available() -> bool:
    return SHIP in vessels.names()


def _steering(servo: str) -> dict:
    return {"steering": servo}


def linear_run(model, ctrl, ref, servo, duration, period, label):
    """The chain ``ctrl`` (its ``k`` and ``lambda``) on the MuJoCo linear plant ``model``."""
    if not ctrl.name.startswith("tytus-chain"):
        return None
    lam = float(ctrl.loops[1].weight)
    log, _ = runs.scenario_run(
        {"model": LINEAR_PLANT, "system": model, **_steering(servo)},
        {"type": "tytus", "k": ctrl.k, "lam": lam},
        _heading_ref(ref),
        duration=duration,
        period=period,
        timestep=min(TIMESTEP, period),
        label=label,
    )
    return runs.heading_from_log(log, ref, label=label)


def _heading_ref(ref) -> dict:
    # psi_o = offset - a cos(w t): the HarmonicSignal made by cosine_heading()
    return {
        "type": "heading_cosine",
        "amplitude_deg": math.degrees(-float(ref.phasors[0].real)),
        "offset_deg": math.degrees(ref.offset),
        "omega": float(ref.omegas[0]),
    }


def nonlinear_sections(out, lines, summary, *, quick, heading_figure, route, tracked_below):
    """Sections 9-10 (nonlinear ship); returns the claims ``(claim, verdict, number)``."""
    if not container_available():
        lines += ["## 9-10. Nonlinear ship", "", "**Pending**: the container ship plant is not registered.", ""]
        return [("Nonlinear ship controlled with high precision", "pending", "container plant not available")]
    claims = []
    lines += [
        "## 9. The A1-designed chain on the nonlinear container ship (Son & Nomoto, 70 rpm)",
        "",
        "Paper A's nonlinear Blanke & Jensen model is not public; this is the Son & Nomoto container ship "
        "at ~7.3 m/s (paper A's A1 is at 12.5 m/s). The chain as designed on A1 (lambda = 1, rudder sign -1), "
        "k = 1000 and 100, the time-scaled reference, three steering machines.",
        "",
    ]
    ts = 300.0 if quick else 600.0
    results = {}
    for servo in ("paper_a_4.6", "paper_a_2.3", "mss"):
        for k in (1000.0, 100.0):
            label = f"k={k:g} {servo}"
            log, _ = runs.scenario_run(
                {"model": SHIP, "steering": servo},
                {"type": "tytus", "k": k},
                _heading_ref(runs_scaled()),
                duration=ts,
                period=0.05,
                timestep=SHIP_TIMESTEP,
                label=label,
            )
            results[label] = runs.heading_from_log(log, runs_scaled(), label=label)
    chosen = [results["k=1000 paper_a_2.3"], results["k=100 paper_a_2.3"], results["k=100 mss"]]
    heading_figure(out / "nonlinear.png", chosen, "Container ship, time-scaled reference (0.05 rad/s)")
    for label, r in results.items():
        heel = math.degrees(float(np.max(np.abs(r.phi[r.late()]))))
        lines.append(
            f"- {label}: late max |error| {r.max_error():.3g} rad, max rudder "
            f"{math.degrees(float(np.max(np.abs(r.rudder[r.late()])))):.3g} deg, max heel {heel:.2g} deg"
        )
    lines += ["", "![nonlinear](nonlinear.png)", ""]
    summary["nonlinear"] = {label: r.max_error() for label, r in results.items()}
    tracked = [label for label, r in results.items() if r.max_error() < tracked_below]
    failed = [label for label in results if label not in tracked]
    verdict = "holds" if not failed else f"holds only for {', '.join(tracked)}" if tracked else "does not hold"
    claims.append(
        (
            "Conclusions: the (A1-designed) system controls the nonlinear ship with high precision",
            verdict,
            ", ".join(f"{label}: {r.max_error():.3g} rad" for label, r in results.items()),
        )
    )

    lines += ["## 10. LOS track-keeping of the nonlinear ship", ""]
    d = 800.0
    tl = 900.0 if quick else 1800.0
    guided, rate_limited = {}, {}
    for law, start, k in (
        ("enclosure", -300.0, 100.0),
        ("lookahead", -300.0, 100.0),
        ("enclosure", -1500.0, 100.0),
        ("enclosure", -300.0, 3.0),
    ):
        log, setup = runs.scenario_run(
            {"model": SHIP, "steering": "paper_a_2.3"},
            {"type": "los_tytus", "k": k, "guidance": law, "distance": d, "outside": "perpendicular"},
            {"type": "route", "waypoints": route},
            duration=tl,
            period=0.1,
            timestep=SHIP_TIMESTEP,
            initial={"y": start, "psi_deg": 20.0},
            label=f"los {law}",
        )
        # fraction of the settled run the rudder moves at the machine's 2.3 deg/s limit
        settled = log.t[1:] >= 300.0
        rate = np.abs(np.diff(log.column("delta"))) / np.diff(log.t)
        rate_limited[law, start, k] = float(np.mean(rate[settled] > 0.95 * math.radians(2.3)))
        if k != 100.0:
            continue
        hist = np.array([h[:4] for h in setup.controller.history], float)
        xy = np.column_stack([log.column("x"), log.column("y")])
        guided[law, start] = (log.t, xy, hist, Route(route).distance(xy))
    lines += [
        f"Route {route} [m], d = Delta = {d:g} m, 35 deg / 2.3 deg/s machine, Tytus chain k = 100, "
        "start heading 20 deg. Distances to the route after 300 s:",
        "",
    ]
    stats = {}
    for (law, start), (t, xy, hist, dist) in guided.items():
        settled = t >= 300.0
        fallback = hist[:, 3] > 0
        inside = float(hist[np.argmax(~fallback), 0]) if fallback.any() and (~fallback).any() else None
        stats[law, start] = {
            "max": float(dist[settled].max()),
            "rms": float(np.sqrt(np.mean(dist[settled] ** 2))),
            "legs": int(hist[:, 2].max()) + 1,
            "fallback_steps": int(fallback.sum()),
            "inside_d_at": inside,
        }
        st = stats[law, start]
        lines.append(
            f"- {law}, start {-start:g} m off: max {st['max']:.3g} m, RMS {st['rms']:.3g} m, legs "
            f"reached {st['legs']} of {len(route) - 1}, fallback steps {st['fallback_steps']}"
            + (f" (within d from t = {inside:.0f} s)" if inside is not None else "")
        )
    lines += [
        "",
        f"Rudder at the 2.3 deg/s rate limit after 300 s (enclosure, 300 m off): k = 100 "
        f"{100 * rate_limited['enclosure', -300.0, 100.0]:.0f} % of the time (a rate-limited bang-bang "
        f"heading oscillation), k = 3 {100 * rate_limited['enclosure', -300.0, 3.0]:.0f} %.",
        "",
        "![los](los.png)",
        "",
    ]
    _route_figure(out / "los.png", route, guided)
    summary["los"] = {f"{law} start {-start:g} m": st for (law, start), st in stats.items()}
    enc, far = stats["enclosure", -300.0], stats["enclosure", -1500.0]
    saturated = rate_limited["enclosure", -300.0, 100.0]
    verdict = "holds; beyond d it needs a fallback" if far["fallback_steps"] else "holds"
    if saturated > 0.1:
        verdict += f"; only loosely at k = 100: the rudder is at its rate limit {100 * saturated:.0f} % of the time"
    claims.append(
        (
            "Section 5: enclosure LOS (constant d) gives psi_o for track-keeping",
            verdict,
            f"max / RMS distance after 300 s {enc['max']:.3g} / {enc['rms']:.3g} m (d = {d:g} m; corners cut); "
            f"rate-limited {100 * saturated:.0f} % (k = 100) vs "
            f"{100 * rate_limited['enclosure', -300.0, 3.0]:.0f} % (k = 3); "
            f"lookahead {stats['lookahead', -300.0]['max']:.3g} / {stats['lookahead', -300.0]['rms']:.3g} m; "
            f"from 1500 m off no intersection for {far['fallback_steps']} steps (perpendicular fallback)",
        )
    )
    return claims


def runs_scaled():
    return runs.SCALED


def _route_figure(path, waypoints, guided):
    import matplotlib.pyplot as plt

    w = np.asarray(waypoints)
    fig, ax = plt.subplots(1, 2, figsize=(11, 5), constrained_layout=True)
    ax[0].plot(w[:, 0], w[:, 1], "k--o", label="route")
    for (law, start), (t, xy, hist, dist) in guided.items():
        label = f"{law}, {-start:g} m off"
        ax[0].plot(xy[:, 0], xy[:, 1], lw=1.2, label=label)
        ax[1].plot(t, dist, lw=1, label=label)
    ax[0].set(xlabel="x [m]", ylabel="y [m]", title="track")
    ax[0].axis("equal")
    ax[0].legend(fontsize=8)
    ax[1].set(xlabel="t [s]", ylabel="distance to route [m]", title="track error")
    ax[1].grid(alpha=0.3)
    ax[1].legend(fontsize=8)
    fig.savefig(path, dpi=75)
    plt.close(fig)
