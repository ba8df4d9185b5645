"""Figures in the manner of paper B's Fig. 4/5: path, x/y tracking errors, commands."""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from mjship.core.simulate import Log  # noqa: E402


def tracking_figure(logs: dict[str, Log], path: Path, *, title: str = "", limits=None) -> None:
    """Path in the plane, x/y errors and commands of one or several runs (``{label: log}``)."""
    fig = plt.figure(figsize=(11, 8), constrained_layout=True)
    grid = fig.add_gridspec(3, 2)
    ax_path = fig.add_subplot(grid[:, 0])
    ax_ex, ax_ey = fig.add_subplot(grid[0, 1]), fig.add_subplot(grid[1, 1])
    ax_cmd = fig.add_subplot(grid[2, 1])
    first = next(iter(logs.values()))
    colors = {}
    if not np.isnan(first.reference).all():
        ax_path.plot(first.reference[:, 0], first.reference[:, 1], "k--", lw=1.2, label="reference")
    for label, log in logs.items():
        (line,) = ax_path.plot(log.column("x"), log.column("y"), lw=1.4, label=label)
        c = colors[label] = line.get_color()
        ax_path.plot(log.column("x")[0], log.column("y")[0], "o", color=c, ms=4)
        ax_ex.plot(log.t, log.reference[:, 0] - log.column("x"), color=c, lw=1, label=label)
        ax_ey.plot(log.t, log.reference[:, 1] - log.column("y"), color=c, lw=1, label=label)
    ax_path.set(xlabel="x [m]", ylabel="y [m]", title="path")
    ax_path.set_aspect("equal", adjustable="box")  # the box fits the data, not the data the box
    ax_path.legend(loc="upper left", bbox_to_anchor=(0.0, -0.1), ncol=4, fontsize=8)
    ax_ex.set(xlabel="time [s]", ylabel="x_ref - x [m]", title="tracking error in x")
    ax_ey.set(xlabel="time [s]", ylabel="y_ref - y [m]", title="tracking error in y")
    from mjship.render.axes import actuator_axes, plain_axes

    if len(logs) == 1:
        actuator_axes(ax_cmd, first)
    else:
        twin = None
        for label, log in logs.items():
            twin = actuator_axes(ax_cmd, log, label_prefix=f"{label} ", color=colors[label], twin=twin)
    ax_cmd.set(xlabel="time [s]", title="actuators (after limits)")
    plain_axes(ax_ex, ax_ey)
    if len(logs) > 1:
        ax_ex.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    if title:
        fig.suptitle(title)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def states_figure(log: Log, path: Path, *, title: str = "") -> None:
    """Every logged state against time."""
    n = len(log.state_names)
    fig, axes = plt.subplots(n, 1, figsize=(8, 1.6 * n), sharex=True, constrained_layout=True)
    from mjship.render.axes import plain_axes, unit_and_scale

    for ax, name in zip(np.atleast_1d(axes), log.state_names):
        unit, scale = unit_and_scale(name)
        ax.plot(log.t, scale * log.column(name), lw=1)
        ax.set_ylabel(f"{name} [{unit}]" if unit else name)
        plain_axes(ax)
    axes = np.atleast_1d(axes)
    axes[-1].set_xlabel("time [s]")
    if title:
        fig.suptitle(title)
    fig.savefig(path, dpi=100)
    plt.close(fig)


def manoeuvre_figure(log, metrics: dict, path, *, title: str = "") -> None:
    """Track, heading, rudder and roll of a manoeuvre."""
    fig, axes = plt.subplots(2, 2, figsize=(11, 7), constrained_layout=True)
    ax = axes[0, 0]
    ax.plot(log.column("x"), log.column("y"), lw=1.3)
    ax.set(xlabel="x [m]", ylabel="y [m]", title="track")
    ax.axis("equal")
    axes[0, 1].plot(log.t, [math.degrees(p) for p in log.column("psi")], lw=1.1, label="psi")
    axes[0, 1].set(xlabel="time [s]", ylabel="heading [deg]", title="heading")
    axes[1, 0].plot(log.t, [math.degrees(d) for d in log.column("delta")], lw=1.1, label="delta")
    axes[1, 0].plot(log.t, [math.degrees(d) for d in log.command[:, 0]], lw=0.8, ls=":", label="command")
    axes[1, 0].set(xlabel="time [s]", ylabel="rudder [deg]", title="rudder")
    axes[1, 0].legend(fontsize=8)
    axes[1, 1].plot(log.t, [math.degrees(p) for p in log.column("phi")], lw=1.1)
    axes[1, 1].set(xlabel="time [s]", ylabel="roll phi [deg] (> 0 starboard down)", title="roll")
    for a in axes.flat:
        a.grid(alpha=0.3)
    fig.suptitle(title)
    fig.savefig(path, dpi=110)
    plt.close(fig)
