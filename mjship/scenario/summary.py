"""What a run's ``summary.json`` holds: the same from the Python API (:meth:`Scenario.summary`) and ``mjship run``.

A section is a function ``section(setup, log) -> (key, dict)`` or ``None`` (the run
has nothing to say there); :data:`SECTIONS` lists them, explicitly, in the order
their keys appear.
"""

from __future__ import annotations

from mjship.metrics.heading import heading_summary
from mjship.metrics.track import track_summary
from mjship.scenario.container import manoeuvre_metrics


def manoeuvre_section(setup, log):
    """``("manoeuvre", metrics)`` of a run whose controller is a manoeuvre, else ``None``."""
    try:
        metrics = manoeuvre_metrics(setup, log)
    except ValueError as err:  # e.g. a turning circle too short for a steady turn
        return "manoeuvre", {"error": str(err)}
    return None if metrics is None else ("manoeuvre", metrics)


def engine_section(setup, log):
    """``("engine", ...)``: what ``integrator = "auto"`` resolved to, and whether the hydrodynamics ran inside MuJoCo."""
    return "engine", {"integrator": getattr(setup.plant, "integrator", "euler"),
                      "native_hydrodynamics": bool(getattr(setup.plant, "native", False))}


#: The sections added after the tracking figures of every run (one line per section).
SECTIONS = [engine_section, manoeuvre_section, track_summary, heading_summary]


def run_summary(scenario, log, setup, *, label: str) -> dict:
    """``summary.json`` of one run: scenario, controller ``label``, the tracking figures, settings, sections."""
    summary = {"scenario": scenario.name, "controller": label, **log.summary(setup.limits),
               "settings": scenario.settings}
    for section in SECTIONS:
        found = section(setup, log)
        if found is not None:
            summary[found[0]] = found[1]
    return summary
