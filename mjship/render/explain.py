"""What a run is about, said in its printed line and drawn in its figures.

A run follows a *path* (a time-parameterised reference: position error), a
*heading* (paper A's ``psi_o``: heading error), a *route* (LOS guidance along
waypoints: cross-track distance), or nothing (an open-loop command or a
manoeuvre).  :func:`run_kind` (:mod:`mjship.scenario.summary`) tells them apart once; :func:`headline` and
:func:`write_figures` then print and plot the quantities that kind is judged by.
Figures are in degrees for angles (the log keeps radians) and every axis has a unit.
"""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from mjship.render.axes import actuator_axes, plain_axes, unit_and_scale  # noqa: E402,F401  (re-exported)
from mjship.scenario.summary import figure_names, run_kind  # noqa: E402,F401  (run_kind re-exported)

_DEG = math.degrees(1.0)


def _f(value, fmt: str, scale: float = 1.0) -> str:
    return "n/a" if value is None or not math.isfinite(value) else format(scale * value, fmt)


def headline(summary: dict) -> str:
    """One line of the metrics that matter for this run's kind (angles in deg), with the model's
    validity warning (``summary["model_range"]``) when the run left the range its model holds in."""
    line = _metrics_line(summary)
    warning = (summary.get("model_range") or {}).get("warning")
    return f"{line} (WARNING: {warning})" if warning else line


def _metrics_line(summary: dict) -> str:
    if "heading" in summary:
        h = summary["heading"]
        line = (
            f"heading error RMS {_f(h['rms_heading_error'], '.3g', _DEG)} deg, max "
            f"{_f(h['max_heading_error'], '.3g', _DEG)} deg (second half {_f(h['late_max_heading_error'], '.3g', _DEG)} deg)"
        )
        if "max_rudder" in h:
            line += f", rudder max {_f(h['max_rudder'], '.3g', _DEG)} deg"
        return line
    if "route" in summary:
        r = summary["route"]
        line = (
            f"cross-track RMS {_f(r['rms_distance'], '.4g')} m, max {_f(r['max_distance'], '.4g')} m, "
            f"final {_f(r['final_distance'], '.4g')} m"
        )
        track = summary.get("track") or {}
        if "rms_heading_error" in track:
            line += f", heading error to LOS RMS {_f(track['rms_heading_error'], '.3g', _DEG)} deg"
        return line
    m = summary.get("manoeuvre")
    if isinstance(m, dict) and "type" in m:
        from mjship.metrics.manoeuvres import headline as manoeuvre_headline

        return manoeuvre_headline(m)
    if isinstance(m, dict) and "error" in m:
        return f"manoeuvre metrics unavailable: {m['error']}"
    if summary.get("rms_position_error") is not None:
        return (
            f"cost {_f(summary['cost_eq29'], '.6g')} m^2, RMS error {_f(summary['rms_position_error'], '.4g')} m, "
            f"final {_f(summary['final_position_error'], '.4g')} m"
        )
    return f"no reference to score against; {summary.get('samples', 0)} samples logged"


# ----------------------------------------------------------------- figures
def heading_figure(setup, log, path: Path, *, title: str = "") -> None:
    """A heading run: psi against psi_o, the heading error, and the actuators."""
    psi_o = np.asarray(setup.reference(log.t), float)
    psi = log.column("psi")
    err = np.remainder(psi_o - psi + math.pi, 2 * math.pi) - math.pi
    fig, axes = plt.subplots(3, 1, figsize=(9, 8), sharex=True, constrained_layout=True)
    axes[0].plot(log.t, _DEG * psi_o, "k--", lw=1.2, label="psi_o (reference)")
    axes[0].plot(log.t, _DEG * psi, lw=1.2, label="psi")
    axes[0].set(ylabel="heading [deg]", title="heading against its reference")
    axes[0].legend(loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize=8)
    axes[1].plot(log.t, _DEG * err, lw=1.0)
    axes[1].set(ylabel="psi_o - psi [deg]", title="heading error")
    actuator_axes(axes[2], log)
    axes[2].set(xlabel="time [s]", title="actuators (after limits)")
    plain_axes(axes[0], axes[1])
    if title:
        fig.suptitle(title)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def route_figure(setup, log, path: Path, *, title: str = "") -> None:
    """A route run: the route and the track, cross-track distance, heading against LOS psi_o, actuators."""
    ref = setup.reference
    xy = np.column_stack([log.column("x"), log.column("y")])
    fig = plt.figure(figsize=(12, 8), constrained_layout=True)
    grid = fig.add_gridspec(3, 2)
    ax_path = fig.add_subplot(grid[:, 0])
    ax_xte, ax_psi, ax_act = (fig.add_subplot(grid[i, 1]) for i in range(3))
    w = np.asarray(ref.waypoints, float)
    ax_path.plot(w[:, 0], w[:, 1], "k--o", lw=1.0, ms=4, label="route (waypoints)")
    ax_path.plot(xy[:, 0], xy[:, 1], lw=1.4, label="track")
    ax_path.plot(xy[0, 0], xy[0, 1], "go", ms=5, label="start")
    ax_path.set(xlabel="x [m]", ylabel="y [m]", title="route and track")
    ax_path.set_aspect("equal", adjustable="box")
    ax_path.legend(loc="upper left", bbox_to_anchor=(0.0, -0.08), ncol=3, fontsize=8)
    ax_xte.plot(log.t, ref.distance(xy), lw=1.0)
    ax_xte.set(ylabel="distance [m]", title="cross-track distance to the route")
    if hasattr(setup.controller, "guidance"):
        from mjship.metrics.track import _los_heading

        ax_psi.plot(log.t, _DEG * np.unwrap(_los_heading(setup.controller, log)), "k--", lw=1.0, label="psi_o (LOS)")
    ax_psi.plot(log.t, _DEG * log.column("psi"), lw=1.0, label="psi")
    ax_psi.set(ylabel="heading [deg]", title="heading against the LOS heading")
    ax_psi.legend(loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize=8)
    actuator_axes(ax_act, log)
    ax_act.set(xlabel="time [s]", title="actuators (after limits)")
    plain_axes(ax_xte, ax_psi)
    if title:
        fig.suptitle(title)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def error_figure(logs: dict, path: Path, *, title: str = "") -> None:
    """Runs on one path: the paths (data-sized panel) and the position error on a log scale."""
    fig, (ax_path, ax_err) = plt.subplots(
        2, 1, figsize=(10, 8), constrained_layout=True, gridspec_kw={"height_ratios": [1, 1.4]}
    )
    first = next(iter(logs.values()))
    ax_path.plot(first.reference[:, 0], first.reference[:, 1], "k--", lw=1.2, label="reference")
    for label, log in logs.items():
        ax_path.plot(log.column("x"), log.column("y"), lw=1.1, label=label)
        ax_err.semilogy(log.t, np.maximum(log.position_error, 1e-12), lw=1.1, label=label)
    ax_path.set(xlabel="x [m]", ylabel="y [m]", title="path (x and y not to the same scale)")
    ax_path.grid(alpha=0.3)
    ax_path.legend(loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize=8)
    ax_err.set(xlabel="time [s]", ylabel="position error [m] (log scale)", title="distance to the reference")
    ax_err.grid(alpha=0.3, which="both")
    ax_err.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    if title:
        fig.suptitle(title)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write_figures(folder: Path, setup, log, *, title: str, label: str, summary: dict) -> list[str]:
    """The figures of one run for its kind (:func:`mjship.scenario.summary.figure_names`);
    returns the file names written."""
    from mjship.render import plots

    names = figure_names(run_kind(setup), summary)
    first = names[0]
    if first == "heading.png":
        heading_figure(setup, log, folder / first, title=f"{title}: {label}")
    elif first == "route.png":
        route_figure(setup, log, folder / first, title=f"{title}: {label}")
    elif first == "manoeuvre.png":
        plots.manoeuvre_figure(log, summary["manoeuvre"], folder / first, title=title)
    else:
        plots.tracking_figure({label: log}, folder / first, title=f"{title}: {label}")
    plots.states_figure(log, folder / "states.png", title=title)
    return names
