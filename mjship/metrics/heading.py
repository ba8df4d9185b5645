"""Paper A's heading and route metrics of a logged run (``summary.json``'s ``heading`` or ``route`` section)."""

from __future__ import annotations

import numpy as np

from mjship.core.frames import wrap_angle
from mjship.core.references import HeadingReference, RouteReference


def heading_summary(setup, log):
    """``summary.json`` section of a heading or route run (paper A's metrics)."""
    ref = setup.reference
    names = log.state_names
    if isinstance(ref, HeadingReference) and "psi" in names:
        err = wrap_angle(ref(log.t) - log.column("psi"))
        late = log.t >= log.t[-1] / 2
        out = {
            "max_heading_error": float(np.max(np.abs(err))),
            "late_max_heading_error": float(np.max(np.abs(err[late]))),
            "rms_heading_error": float(np.sqrt(np.mean(err**2))),
            "max_rudder_demand": float(np.max(np.abs(log.command[:, 0]))),
        }
        if "delta" in names:
            out["max_rudder"] = float(np.max(np.abs(log.column("delta"))))
        return "heading", out
    if isinstance(ref, RouteReference):
        dist = ref.distance(np.column_stack([log.column("x"), log.column("y")]))
        return "route", {
            "max_distance": float(dist.max()),
            "rms_distance": float(np.sqrt(np.mean(dist**2))),
            "final_distance": float(dist[-1]),
        }
    return None
