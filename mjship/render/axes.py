"""Axes helpers shared by the run figures: units of log columns (radians plotted in degrees),
plain tick labels, the actuators on one or two y axes (one per unit)."""

from __future__ import annotations

import math

from mjship.core.runfolder import UNDOCUMENTED, column_info

_DEG = math.degrees(1.0)


def unit_and_scale(name: str, actuators=None) -> tuple[str, float]:
    """Plot unit of a log column and the factor from the log's unit (rad -> deg); an actuator's
    unit from ``actuators`` (the log's ``actuator_info``)."""
    unit = column_info(name, actuators)[0]
    if unit == UNDOCUMENTED[0]:
        unit = ""
    if unit == "rad":
        return "deg", _DEG
    if unit == "rad/s":
        return "deg/s", _DEG
    return unit, 1.0


def plain_axes(*axes) -> None:
    """No offset or scientific tick labels (e.g. ``1e-11+1.25e1``): the values as they are."""
    for ax in axes:
        ax.ticklabel_format(axis="y", useOffset=False)
        ax.grid(alpha=0.3)


def actuator_axes(ax, log, *, label_prefix: str = "", color=None, twin=None):
    """Applied commands on ``ax``; an actuator of a second unit (N m beside N, rpm beside deg) on a
    right-hand axis ``twin`` (made if None).  Returns the twin (or None); a legend of both is drawn."""
    groups: dict[str, list[int]] = {}
    for j, name in enumerate(log.actuator_names):
        groups.setdefault(unit_and_scale(name, log.actuator_info)[0], []).append(j)
    if len(groups) > 1 and twin is None:
        twin = ax.twinx()
    for k, (unit, idx) in enumerate(list(groups.items())[:2]):
        a = ax if k == 0 else twin
        for n, j in enumerate(idx):
            name = log.actuator_names[j]
            scale = unit_and_scale(name, log.actuator_info)[1]
            a.plot(
                log.t,
                scale * log.applied[:, j],
                lw=0.9,
                ls=("-", ":", "--")[(k + n) % 3],
                color=color,
                label=f"{label_prefix}{name} [{unit}]",
            )
        a.set_ylabel(" / ".join(f"{log.actuator_names[j]} [{unit}]" for j in idx))
        a.ticklabel_format(axis="y", useOffset=False)
    ax.grid(alpha=0.3)
    handles = ax.get_legend_handles_labels()
    if twin is not None:
        more = twin.get_legend_handles_labels()
        handles = (handles[0] + more[0], handles[1] + more[1])
    ax.legend(*handles, loc="upper left", bbox_to_anchor=(1.12 if twin is not None else 1.0, 1.0), fontsize=7)
    return twin
