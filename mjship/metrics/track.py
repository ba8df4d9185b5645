"""Track-keeping metrics of a run, the same for both vessels: the ``track`` section of summary.json.

* ``rms_cross_track``, ``max_cross_track`` [m] — distance from the logged
  position to the *path*: the route polyline (LOS runs; the last leg continues
  as a ray, as the guidance treats it) or the reference curve, sampled finely
  (time-parameterised references; not the distance to the moving point).
* ``rms_heading_error``, ``max_heading_error`` [rad] — ``psi_ref - psi``
  wrapped to ``(-pi, pi]``: ``psi_ref`` is the LOS heading ``psi_o`` the
  guidance gave (replayed on the logged states) or the reference's path heading.
* per actuator ``a``: ``rms_rate_<a>`` — RMS rate of the actuator's *actual*
  output over each control period (the rudder angle ``delta`` [rad/s] where
  it is a state, else the actuator's output after its limits, ``Log.applied``
  [unit/s]); ``rate_limited_<a>`` — the
  fraction of control periods in which the rudder moved at (>= 99 % of) the
  steering machine's rate limit; ``saturated_<a>`` — fraction of control
  periods whose command is at or beyond the actuator's magnitude limit.
* ``mean_heel``, ``rms_heel``, ``max_heel`` [rad] — roll angle ``phi`` (rolling hulls).
* ``legs`` — guided route runs: per leg the steady straight-leg cross-track mean
  and RMS, the overshoot after the turn and the settling time
  (:mod:`mjship.metrics.legs`; over the whole run, not from ``settle``).

Statistics run over the samples with ``t >= settle`` (default 0: the whole run).
"""

from __future__ import annotations

import copy
import math

import numpy as np

from mjship.core.frames import wrap_angle_upper
from mjship.core.references import RouteReference

#: Fraction of the rate limit counted as "at the limit" (the servo's Euler steps make it exact).
RATE_LIMIT_FRACTION = 0.99
#: Samples per reference period (or per reference duration) used for the path polyline.
PATH_SAMPLES = 4000


#: Angles wrapped to ``(-pi, pi]`` [rad].
wrap = wrap_angle_upper


def _los_heading(controller, log) -> np.ndarray:
    """``psi_o`` at every logged sample, from a fresh copy of the run's guidance (same leg switching)."""
    guidance = copy.deepcopy(controller.guidance)
    guidance.reset()
    names = log.state_names
    x, y, psi, u, v = (log.column(n) for n in ("x", "y", "psi", "u", "v"))
    cos_phi = np.cos(log.column("phi")) if "phi" in names else np.ones_like(x)
    xd = u * np.cos(psi) - v * np.sin(psi) * cos_phi
    yd = u * np.sin(psi) + v * np.cos(psi) * cos_phi
    return np.array([guidance((x[i], y[i]), (xd[i], yd[i])).psi_o for i in range(len(x))])


def _path_distance(reference, log) -> np.ndarray:
    """Distance of the logged positions to the reference's path (a finely sampled polyline)."""
    period = getattr(reference, "period", None)
    span = float(period) if period else float(log.t[-1])
    s = np.linspace(0.0, span, PATH_SAMPLES + 1)
    path = np.asarray(reference.position(s), float)
    p = np.column_stack([log.column("x"), log.column("y")])
    a, b = path[:-1], path[1:]
    ab = b - a
    length2 = np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-300)
    best = np.full(len(p), np.inf)
    for chunk in np.array_split(np.arange(len(p)), max(1, len(p) // 100)):
        d = p[chunk, None, :] - a[None]
        lam = np.clip(np.einsum("kij,ij->ki", d, ab) / length2, 0.0, 1.0)
        foot = a[None] + lam[..., None] * ab[None]
        best[chunk] = np.min(np.hypot(*(p[chunk, None, :] - foot).transpose(2, 0, 1)), axis=1)
    return best


def track_metrics(setup, log, *, settle: float = 0.0) -> dict | None:
    """The ``track`` metrics of a run (see the module doc); ``None`` without a path reference."""
    ref, names = setup.reference, log.state_names
    keep = log.t >= settle
    if isinstance(ref, RouteReference):
        xte = ref.distance(np.column_stack([log.column("x"), log.column("y")]))
        psi_ref = _los_heading(setup.controller, log) if hasattr(setup.controller, "guidance") else None
    elif ref is not None and not np.isnan(ref.position(np.zeros(1))).all():
        xte = _path_distance(ref, log)
        psi_ref = np.asarray(ref.path_heading(log.t), float)
    else:
        return None
    out = {
        "settle": float(settle),
        "rms_cross_track": float(np.sqrt(np.mean(xte[keep] ** 2))),
        "max_cross_track": float(np.max(xte[keep])),
    }
    if psi_ref is not None:
        err = wrap(psi_ref - log.column("psi"))[keep]
        out["rms_heading_error"] = float(np.sqrt(np.mean(err**2)))
        out["max_heading_error"] = float(np.max(np.abs(err)))
    dyn = setup.plant.dynamics
    steps = keep[1:] & keep[:-1]
    dt = np.diff(log.t)
    for j, name in enumerate(dyn.actuators):
        if name == "rudder" and "delta" in names:
            rate = (np.diff(log.column("delta")) / dt)[steps]
        else:  # the last sample has no command: rates between the commanded periods only
            rate = (np.diff(log.applied[:-1, j]) / dt[:-1])[steps[:-1]]
        out[f"rms_rate_{name}"] = float(np.sqrt(np.mean(rate**2))) if len(rate) else 0.0
        steering = dyn.steering
        if name == "rudder" and steering is not None and math.isfinite(steering.rate_max) and len(rate):
            out[f"rate_limited_{name}"] = float(np.mean(np.abs(rate) >= RATE_LIMIT_FRACTION * steering.rate_max))
        command = log.command[:-1, j][keep[:-1]]
        out[f"saturated_{name}"] = float(np.mean(np.abs(command) >= setup.limits[j])) if len(command) else 0.0
    if isinstance(ref, RouteReference):  # per-leg straight-leg error, overshoot, settling (mjship.metrics.legs)
        from mjship.metrics.legs import route_leg_metrics

        legs = route_leg_metrics(setup, log)
        if legs is not None:
            out["legs"] = legs
    if "phi" in names:
        phi = log.column("phi")[keep]
        out.update(
            mean_heel=float(np.mean(phi)), rms_heel=float(np.sqrt(np.mean(phi**2))), max_heel=float(np.max(np.abs(phi)))
        )
    return out


def track_summary(setup, log):
    """A :data:`mjship.scenario.summary.SECTIONS` entry: ``("track", metrics)`` or ``None``."""
    metrics = track_metrics(setup, log)
    return None if metrics is None else ("track", metrics)
