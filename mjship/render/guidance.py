"""What a guidance law aimed at during a run: the line-of-sight point and the route.

Line-of-sight controllers (e.g. a ``GuidedAutopilot`` holding a ``guidance``
with a ``route``) do not log their target point.  It is recomputed here after
the run by calling the controller's guidance again on the logged states, in
order and from a reset -- the same inputs, so the same points.  Duck-typed:
any controller with a ``guidance`` that has ``reset()`` and returns an object
with a ``target`` (x, y) qualifies; anything else yields None.
"""

from __future__ import annotations

import numpy as np


def guidance_of(controller):
    guidance = getattr(controller, "guidance", None)
    return guidance if guidance is not None and callable(getattr(guidance, "reset", None)) else None


def los_points(controller, log, dynamics) -> np.ndarray | None:
    """LOS target [m] at each log time, (n, 2); None when the controller has no LOS guidance.

    ``dynamics`` gives the world velocity from the logged state (``qvel_from_nu``).
    The guidance is left reset-and-replayed (as at the end of the run).
    """
    guidance = guidance_of(controller)
    if guidance is None:
        return None
    nq, nv = len(dynamics.joints), len(dynamics.nu_names)
    q, nu = log.state[:, :nq], log.state[:, nq : nq + nv]
    velocity = np.asarray(dynamics.qvel_from_nu(q, nu))[:, :2]
    guidance.reset()
    points = np.full((len(log.t), 2), np.nan)
    for i in range(len(log.t)):
        target = getattr(guidance(tuple(log.state[i, :2]), tuple(velocity[i])), "target", None)
        if target is not None:
            points[i] = target[:2]
    return points


def route_of(controller) -> np.ndarray | None:
    """The guidance's waypoints (m, 2) [m], or None."""
    route = getattr(guidance_of(controller), "route", None)
    waypoints = getattr(route, "waypoints", None)
    return None if waypoints is None else np.asarray(waypoints, float)[:, :2]
