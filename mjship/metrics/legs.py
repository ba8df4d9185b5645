"""Per-leg track metrics of a route run: the ``track.legs`` list of summary.json.

The route's distance (``track.rms_cross_track``) mixes corner cutting with the
error on the straight legs.  Here every leg is judged on its own, from the
moment the guidance switched to it until it switched to the next (the leg
index replayed from a fresh copy of the run's guidance on the logged states):

* ``e`` — the signed cross-track error to *this* leg [m] (left of the leg
  positive, :meth:`mjship.controllers.los.Route.leg_frame`); ``entry_cross_track`` its
  value at the switch.
* ``overshoot`` [m] — the largest excursion to the far side of the leg from
  the side the ship came from (``max(-sign(e_entry) e, 0)``); for an entry within
  the settling band, the largest ``|e|``.
* ``settle_time`` [s] — from the switch until ``|e|`` stays within
  ``band`` [m] (default :data:`SETTLE_BAND`) for the rest of the leg; ``None``
  (and ``settled = false``) if it never does.
* ``complete`` — the guidance went on to the next leg (or this is the route's
  last leg, a ray): a leg cut off by the end of the run is not judged as one.
* ``steady_mean``, ``steady_rms`` [m] — mean and RMS of ``e`` after the ship
  settled (if it never settled: over the last third of the leg); ``late_mean``,
  ``late_rms`` [m] the same over the second half of that window (the steady
  offset, once the slow tail of the convergence is over).
"""

from __future__ import annotations

import copy
import math

import numpy as np

#: Cross-track band [m] within which a leg counts as settled.
SETTLE_BAND = 10.0


def replay_legs(guidance, log) -> np.ndarray:
    """The guidance's leg index at every logged sample (a fresh copy of it, replayed)."""
    g = copy.deepcopy(guidance)
    g.reset()
    names = log.state_names
    x, y, psi, u, v = (log.column(n) for n in ("x", "y", "psi", "u", "v"))
    cos_phi = np.cos(log.column("phi")) if "phi" in names else np.ones_like(x)
    xd = u * np.cos(psi) - v * np.sin(psi) * cos_phi
    yd = u * np.sin(psi) + v * np.cos(psi) * cos_phi
    return np.array([g((x[i], y[i]), (xd[i], yd[i])).leg for i in range(len(x))], int)


def leg_metrics(route, t, x, y, legs, *, band: float = SETTLE_BAND) -> list[dict]:
    """Metrics of every leg the run reached (module doc); ``t, x, y, legs`` shape ``(n,)``."""
    t, x, y, legs = (np.asarray(a) for a in (t, x, y, legs))
    out = []
    for j in range(route.legs):
        idx = np.nonzero(legs == j)[0]
        if len(idx) < 2:
            continue
        tt = t[idx].astype(float)
        d = np.column_stack([x[idx], y[idx]]) - route.waypoints[j]
        tan = route.tangent[j]
        e = -d[:, 0] * tan[1] + d[:, 1] * tan[0]
        e0 = float(e[0])
        if abs(e0) <= band:
            overshoot = float(np.max(np.abs(e)))
        else:
            overshoot = float(max(0.0, np.max(-math.copysign(1.0, e0) * e)))
        outside = np.nonzero(np.abs(e) > band)[0]
        if len(outside) == 0:
            first = 0
        elif outside[-1] < len(e) - 1:
            first = int(outside[-1]) + 1
        else:
            first = None
        settled = first is not None and tt[-1] - tt[first] > 0.0
        steady = e[first:] if settled else e[int(2 * len(e) / 3) :]
        late = steady[len(steady) // 2 :]
        complete = j == route.legs - 1 or bool(np.any(legs > j))
        out.append(
            {
                "leg": j,
                "start_time": float(tt[0]),
                "end_time": float(tt[-1]),
                "complete": complete,
                "entry_cross_track": e0,
                "max_abs_cross_track": float(np.max(np.abs(e))),
                "overshoot": overshoot,
                "settled": bool(settled),
                "settle_time": float(tt[first] - tt[0]) if settled else None,
                "steady_mean": float(np.mean(steady)),
                "steady_rms": float(np.sqrt(np.mean(steady**2))),
                "late_mean": float(np.mean(late)),
                "late_rms": float(np.sqrt(np.mean(late**2))),
                "steady_duration": float(tt[-1] - tt[first]) if settled else float(tt[-1] - tt[int(2 * len(e) / 3)]),
                "band": float(band),
            }
        )
    return out


def route_leg_metrics(setup, log, *, band: float = SETTLE_BAND) -> list[dict] | None:
    """:func:`leg_metrics` of a guided route run, or ``None`` for any other run."""
    controller = setup.controller
    guidance = getattr(controller, "guidance", None)
    if guidance is None or not hasattr(guidance, "route"):
        return None
    legs = replay_legs(guidance, log)
    return leg_metrics(guidance.route, log.t, log.column("x"), log.column("y"), legs, band=band)
