"""``mjship sea-compare``: a scenario in its sea state against the same run in calm water.

For each controller variant (paper B's C1, C2, C3 when the scenario's
controller is ``linear_algebra``; otherwise the scenario's own controller) the
scenario runs twice — with its ``[[disturbance]]`` tables and without them —
and the outputs are::

    OUT/sea-vs-calm.png      paths and position errors (or heading and roll), sea vs calm
    OUT/loads.png            the environment along the first sea run: loads, wave elevation, wind
    OUT/summary.json         every run's summary, each with its ``track`` metrics
                             (:mod:`mjship.metrics.track`, after ``--settle`` s)
    OUT/<variant>/{sea,calm}/log.csv, summary.json, tracking.png, states.png
"""

from __future__ import annotations

import copy
import math
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from mjship.cli import common, compare  # noqa: E402
from mjship.cli import run as commands  # noqa: E402
from mjship.core.output import atomic_directory, write_json  # noqa: E402
from mjship.environment.loads import SumOfLoads  # noqa: E402
from mjship.metrics.track import track_metrics  # noqa: E402
from mjship.scenario.scenario import Scenario, ScenarioError  # noqa: E402


def calm_variant(scenario: Scenario) -> Scenario:
    """The scenario without its disturbances."""
    data = copy.deepcopy(scenario.data)
    data.pop("disturbance", None)
    data["scenario"]["name"] = f"{scenario.name} (calm)"
    return Scenario(data, scenario.source)


def variants(scenario: Scenario) -> dict[str, Scenario]:
    """Controller variants to compare: C1/C2/C3 for paper B's controller, else the scenario's own."""
    if scenario.data["controller"].get("type") == "linear_algebra":
        return compare.compare_variants(scenario)
    return {scenario.data["controller"]["type"]: scenario}


def environment_history(setup, log) -> dict[str, np.ndarray]:
    """The load of the run re-evaluated at the logged samples (the load keeps its realisation).

    Returns ``{"t", "<nu name>" load components, "elevation" (if waves), "wind_speed" (if wind),
    "current_x", "current_y" (if a current)}``.
    """
    load, dyn = setup.load, setup.plant.dynamics
    n_q = len(dyn.q_names)
    q, nu = log.state[:, :n_q], log.state[:, n_q : n_q + len(dyn.nu_names)]
    out = {"t": log.t}
    if load is None:
        return out
    tau = np.array(
        [
            np.zeros(len(dyn.nu_names)) if (v := load(t, qi, ni)) is None else np.asarray(v, float)
            for t, qi, ni in zip(log.t, q, nu)
        ]
    )
    for j, name in enumerate(dyn.nu_names):
        out[f"load_{name}"] = tau[:, j]
    members = load.loads if isinstance(load, SumOfLoads) else [load]
    ix, iy = dyn.q_names.index("x"), dyn.q_names.index("y")
    for member in members:
        if hasattr(member, "elevation"):
            out["elevation"] = np.array(
                [float(member.elevation(x, y, t)) for x, y, t in zip(q[:, ix], q[:, iy], log.t)]
            )
        if hasattr(member, "wind_speed"):
            out["wind_speed"] = np.asarray(member.wind_speed(log.t), float)
    if getattr(load, "has_current", False):
        cur = np.array([load.current(t, qi) for t, qi in zip(log.t, q)], float)
        out["current_x"], out["current_y"] = cur[:, 0], cur[:, 1]
    return out


def comparison_figure(runs: dict, path: Path, *, title: str, route=None) -> None:
    """Paths (x, y) and position error (or heading/roll without a reference), sea (solid) vs calm (dashed).

    With ``route`` (a :class:`mjship.controllers.los.Route`) the waypoints are drawn and the error panel
    shows the distance to the route.
    """
    fig, (ax_path, ax_err) = plt.subplots(1, 2, figsize=(12, 5), constrained_layout=True)
    first = next(iter(runs.values()))["sea"]
    has_ref = not np.isnan(first.reference).all()
    if route is not None:
        ax_path.plot(route.waypoints[:, 0], route.waypoints[:, 1], "k:o", lw=1, ms=3, label="route")
        for label, pair in runs.items():
            color = None
            for kind, style in (("sea", "-"), ("calm", "--")):
                log = pair[kind]
                (line,) = ax_err.plot(
                    log.t,
                    route.distance(np.column_stack([log.column("x"), log.column("y")])),
                    style,
                    color=color,
                    lw=1,
                    label=f"{label} {kind}",
                )
                color = line.get_color()
        ax_err.set(xlabel="time [s]", ylabel="distance to the route [m]", title="cross-track error")
    if has_ref:
        ax_path.plot(first.reference[:, 0], first.reference[:, 1], "k:", lw=1, label="reference")
    for label, pair in runs.items():
        sea, calm = pair["sea"], pair["calm"]
        (line,) = ax_path.plot(sea.column("x"), sea.column("y"), lw=1.3, label=f"{label} sea")
        ax_path.plot(calm.column("x"), calm.column("y"), "--", color=line.get_color(), lw=1, label=f"{label} calm")
        if route is not None:
            continue
        if has_ref:
            ax_err.plot(sea.t, sea.position_error, color=line.get_color(), lw=1, label=f"{label} sea")
            ax_err.plot(calm.t, calm.position_error, "--", color=line.get_color(), lw=1, label=f"{label} calm")
        else:
            name = "phi" if "phi" in sea.state_names else "psi"
            ax_err.plot(sea.t, np.degrees(sea.column(name)), color=line.get_color(), lw=1, label=f"{label} sea {name}")
            ax_err.plot(
                calm.t, np.degrees(calm.column(name)), "--", color=line.get_color(), lw=1, label=f"{label} calm {name}"
            )
    ax_path.set(xlabel="x [m]", ylabel="y [m]", title="path")
    ax_path.axis("equal")
    ax_path.legend(fontsize=7)
    if route is not None:
        pass
    elif has_ref:
        ax_err.set(xlabel="time [s]", ylabel="position error [m]", title="distance to the reference")
    else:
        ax_err.set(xlabel="time [s]", ylabel="angle [deg]", title="roll (or heading)")
    ax_err.grid(alpha=0.3)
    ax_err.legend(fontsize=7)
    fig.suptitle(title)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def loads_figure(history: dict, path: Path, *, title: str) -> None:
    """Environmental load components, wave elevation at the hull, wind speed, current against time."""
    t = history["t"]
    load_keys = [k for k in history if k.startswith("load_")]
    extra = [k for k in ("elevation", "wind_speed", "current_x") if k in history]
    rows = len(load_keys) + len(extra)
    fig, axes = plt.subplots(max(rows, 1), 1, figsize=(9, 1.7 * max(rows, 1)), sharex=True, constrained_layout=True)
    axes = np.atleast_1d(axes)
    units = {"u": "X [N]", "v": "Y [N]", "p": "K [N m]", "r": "N [N m]"}
    for ax, key in zip(axes, load_keys + extra):
        if key == "current_x":
            ax.plot(t, history["current_x"], lw=1, label="Vx")
            ax.plot(t, history["current_y"], lw=1, label="Vy")
            ax.set_ylabel("current [m/s]")
            ax.legend(fontsize=7)
        else:
            ax.plot(t, history[key], lw=0.8)
            ax.set_ylabel(
                {"elevation": "zeta at hull [m]", "wind_speed": "wind [m/s]"}.get(key) or units.get(key[5:], key)
            )
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("time [s]")
    fig.suptitle(title)
    fig.savefig(path, dpi=100)
    plt.close(fig)


#: (key, heading, scale to the printed unit, format) of the printed comparison.
TABLE_ROWS = (
    ("rms_cross_track", "cross-track RMS [m]", 1.0, ".4g"),
    ("max_cross_track", "cross-track max [m]", 1.0, ".4g"),
    ("rms_heading_error", "heading error RMS [deg]", math.degrees(1.0), ".3g"),
    ("max_heading_error", "heading error max [deg]", math.degrees(1.0), ".3g"),
    ("rms_rate_rudder", "rudder rate RMS [deg/s]", math.degrees(1.0), ".3g"),
    ("rate_limited_rudder", "rudder at rate limit [%]", 100.0, ".3g"),
    ("saturated_rudder", "rudder at angle limit [%]", 100.0, ".3g"),
    ("rms_rate_surge", "Tu rate RMS [N/s]", 1.0, ".3g"),
    ("saturated_surge", "Tu saturated [%]", 100.0, ".3g"),
    ("rms_rate_yaw_moment", "Tr rate RMS [N m/s]", 1.0, ".3g"),
    ("saturated_yaw_moment", "Tr saturated [%]", 100.0, ".3g"),
    ("mean_heel", "heel mean [deg]", math.degrees(1.0), ".3g"),
    ("rms_heel", "heel RMS [deg]", math.degrees(1.0), ".3g"),
    ("max_heel", "heel max [deg]", math.degrees(1.0), ".3g"),
)


def track_table(label: str, sea: dict | None, calm: dict | None) -> str:
    """The sea-vs-calm track metrics of one controller as a plain-text table."""
    if not sea or not calm:
        return f"{label}: no path reference, no track metrics"
    lines = [f"{label} (after t = {sea['settle']:g} s)   sea        calm"]
    for key, heading, scale, fmt in TABLE_ROWS:
        if key in sea and key in calm:
            lines.append(f"  {heading:28s} {format(scale * sea[key], fmt):>9s}  {format(scale * calm[key], fmt):>9s}")
    return "\n".join(lines)


def cmd_sea_compare(args) -> int:
    scenario = common.scenario_from_args(args)
    if not scenario.data.get("disturbance"):
        raise ScenarioError("sea-compare needs a scenario with [[disturbance]] tables (its sea state)")
    from mjship.scenario.checks import settle_time

    settle_time(args.settle, scenario.settings["duration"])
    runs, summaries = {}, {}
    with atomic_directory(args.out, force=args.force) as tmp:
        history, route = None, None
        for label, variant in variants(scenario).items():
            runs[label], summaries[label] = {}, {}
            for kind, sc in (("sea", variant), ("calm", calm_variant(variant))):
                log, setup = sc.run(progress=common._progress(f"{scenario.name} {label} {kind}"))
                folder = tmp / label / kind
                folder.mkdir(parents=True)
                summary = commands.write_run(folder, sc, log, setup, label=f"{label} {kind}")
                track = track_metrics(setup, log, settle=args.settle)
                if track is not None:
                    summary["track"] = track
                    write_json(summary, folder / "summary.json")
                summaries[label][kind] = summary
                runs[label][kind] = log
                if kind == "sea" and history is None:
                    history = environment_history(setup, log)
                    route = setup.reference if hasattr(setup.reference, "waypoints") else None
        comparison_figure(
            runs, tmp / "sea-vs-calm.png", title=f"{scenario.name}: in its sea state vs calm water", route=route
        )
        loads_figure(history, tmp / "loads.png", title=f"{scenario.name}: environment along the first run")
        write_json({"scenario": scenario.name, "runs": summaries}, tmp / "summary.json")
    for label, pair in summaries.items():
        print(track_table(label, pair["sea"].get("track"), pair["calm"].get("track")))
    print(f"-> {args.out}/sea-vs-calm.png, {args.out}/loads.png")
    return 0


def register(sub) -> None:
    p = sub.add_parser("sea-compare", help="run a scenario in its sea state and in calm water; plot both")
    p.add_argument("scenario", help="scenario file or shipped scenario name with [[disturbance]] tables")
    p.add_argument("--out", required=True, help="output folder (new or empty; see --force)")
    from mjship.core.outdir import add_force_argument

    add_force_argument(p)
    p.add_argument(
        "--settle", type=float, default=0.0, help="track metrics from this time on [s] (default 0: the whole run)"
    )
    common.add_overrides(p)
    p.set_defaults(handler=cmd_sea_compare)
