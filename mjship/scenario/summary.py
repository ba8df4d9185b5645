"""What a run's ``summary.json`` holds: the same from the Python API (:meth:`Scenario.summary`) and ``mjship run``.

A section is a function ``section(setup, log) -> (key, dict)`` or ``None`` (the run
has nothing to say there); :data:`SECTIONS` lists them, explicitly, in the order
their keys appear.
"""

from __future__ import annotations

import numpy as np

from mjship.core.references import HeadingReference, RouteReference
from mjship.metrics.heading import heading_summary
from mjship.metrics.track import track_summary
from mjship.scenario.container import manoeuvre_metrics


def run_kind(setup) -> str:
    """What the run follows: ``"path"`` (a time-parameterised reference: position error),
    ``"heading"`` (paper A's ``psi_o``), ``"route"`` (LOS guidance along waypoints) or
    ``"none"`` (an open-loop command or a manoeuvre)."""
    ref = setup.reference
    if isinstance(ref, RouteReference):
        return "route"
    if isinstance(ref, HeadingReference):
        return "heading"
    if ref is not None and not np.isnan(ref.position(np.zeros(1))).all():
        return "path"
    return "none"


def figure_names(kind: str, summary: dict) -> list[str]:
    """The figures ``mjship run`` draws for a run of ``kind`` (:func:`mjship.render.explain.write_figures`)."""
    if kind == "heading":
        first = "heading.png"
    elif kind == "route":
        first = "route.png"
    elif kind == "none" and isinstance(summary.get("manoeuvre"), dict) and "type" in summary["manoeuvre"]:
        first = "manoeuvre.png"
    else:
        first = "tracking.png"
    return [first, "states.png"]


def manoeuvre_section(setup, log):
    """``("manoeuvre", metrics)`` of a run whose controller is a manoeuvre, else ``None``."""
    try:
        metrics = manoeuvre_metrics(setup, log)
    except ValueError as err:  # e.g. a turning circle too short for a steady turn
        return "manoeuvre", {"error": str(err)}
    return None if metrics is None else ("manoeuvre", metrics)


def engine_section(setup, log):
    """``("engine", ...)``: what ``integrator = "auto"`` resolved to, and whether the hydrodynamics ran inside MuJoCo."""
    return "engine", {
        "integrator": getattr(setup.plant, "integrator", "euler"),
        "native_hydrodynamics": bool(getattr(setup.plant, "native", False)),
    }


def design_section(setup, log):
    """``("tytus_design", ...)``: the limit-aware design of a ``k = "auto"`` run (also behind
    LOS guidance or a wave filter), else ``None``."""
    ctrl = setup.controller
    for obj in (ctrl, getattr(ctrl, "autopilot", None), getattr(getattr(ctrl, "controller", None), "autopilot", None)):
        design = getattr(obj, "design", None)
        if design is not None:
            return "tytus_design", design.as_dict()
    return None


def model_range_section(setup, log):
    """``("model_range", ...)`` of a linear plant (paper A's A1/A2): the largest roll and drift angle
    reached [deg] against its small-angle range, with a ``warning`` when the run left it; else ``None``."""
    import math

    dyn = setup.plant.dynamics
    limit = getattr(dyn, "SMALL_ANGLE_LIMIT_DEG", None)
    if limit is None:
        return None
    names = log.state_names
    roll = float(np.nanmax(np.abs(np.degrees(log.column("phi"))))) if "phi" in names else 0.0
    drift = float(np.nanmax(np.abs(np.degrees(np.arctan2(log.column("v"), dyn.speed))))) if "v" in names else 0.0
    out = {"max_roll_deg": roll, "max_drift_angle_deg": drift, "small_angle_limit_deg": limit}
    left = [
        f"{what} reached {value:.3g} deg" for what, value in (("roll", roll), ("drift angle", drift)) if value > limit
    ]
    if left or not (math.isfinite(roll) and math.isfinite(drift)):
        out["warning"] = (
            f"the linear model left its small-angle range ({', '.join(left) or 'a state not finite'}; "
            f"it holds within {limit:g} deg): these results mean little"
        )
    return "model_range", out


#: The sections added after the tracking figures of every run (one line per section).
SECTIONS = [engine_section, manoeuvre_section, track_summary, heading_summary, design_section, model_range_section]


def run_summary(scenario, log, setup, *, label: str) -> dict:
    """``summary.json`` of one run: scenario, controller ``label``, the run's kind, the tracking
    figures, settings, sections, the resolved scenario (every key), provenance (versions, machine)
    and the names of the figures ``mjship run`` draws for it."""
    from mjship.core.runfolder import provenance

    kind = run_kind(setup)
    summary = {
        "scenario": scenario.name,
        "controller": label,
        "kind": kind,
        **log.summary(setup.limits),
        "settings": scenario.settings,
    }
    for section in SECTIONS:
        found = section(setup, log)
        if found is not None:
            summary[found[0]] = found[1]
    summary["resolved_scenario"] = scenario.resolved()
    summary["provenance"] = provenance()
    summary["figures"] = figure_names(kind, summary)
    return summary
