"""Standard manoeuvre metrics from a logged track, as naval architects report them.

Definitions follow ITTC Recommended Procedure 7.5-04-02-01 (Full scale
manoeuvring trials) and IMO MSC.137(76):

* **Turning circle** (rudder executed at ``t0`` from a straight approach).
  Origin at the position and heading at ``t0``.  *Advance*: distance along the
  approach heading at 90 deg heading change; *transfer*: distance to the side
  of the turn at 90 deg; *tactical diameter*: distance to the side at 180 deg;
  *steady turning diameter*: diameter of the circle fitted to the track once
  the turn is steady (heading change >= 360 deg); steady speed, yaw rate, drift
  angle and *heel* are the means over that part.  Heel is positive when the ship
  heels to the outside of the turn.
* **Zig-zag** ``delta / psi_z``.  The rudder is reversed each time the heading
  change from the approach heading reaches ``+-psi_z``; the *k-th overshoot
  angle* is how far the heading change goes past ``psi_z`` after the k-th
  reversal.  Also the *initial turning time* (execute to the first reversal)
  and the *period* (first to third reversal).

Everything here works on plain arrays, so the same functions serve a
:class:`~mjship.core.simulate.Log` and an independent ``solve_ivp`` solution.
"""

from __future__ import annotations

import math

import numpy as np


def _crossing(t: np.ndarray, f: np.ndarray, level: float, start: int = 0) -> tuple[float, int] | None:
    """First time ``f`` reaches ``level`` (from below) at or after index ``start``, linearly interpolated."""
    above = np.nonzero(f[start:] >= level)[0]
    if len(above) == 0:
        return None
    i = start + int(above[0])
    if i == 0:
        return float(t[0]), 0
    w = (level - f[i - 1]) / (f[i] - f[i - 1])
    return float(t[i - 1] + w * (t[i] - t[i - 1])), i


def _interp_at(t, values, when):
    return [float(np.interp(when, t, v)) for v in values]


def _peak(t: np.ndarray, f: np.ndarray) -> float:
    """Maximum of a sampled smooth signal, refined by a parabola through the largest sample."""
    i = int(np.argmax(f))
    if 0 < i < len(f) - 1:
        a, b, c = f[i - 1], f[i], f[i + 1]
        denom = a - 2 * b + c
        if denom < 0:
            return float(b - (a - c) ** 2 / (8 * denom))
    return float(f[i])


def fit_circle(x: np.ndarray, y: np.ndarray) -> tuple[float, float, float]:
    """Least-squares circle ``(xc, yc, R)`` through points (Kasa's algebraic fit)."""
    A = np.column_stack([x, y, np.ones_like(x)])
    sol, *_ = np.linalg.lstsq(A, x * x + y * y, rcond=None)
    xc, yc = sol[0] / 2, sol[1] / 2
    return float(xc), float(yc), float(math.sqrt(sol[2] + xc * xc + yc * yc))


def turning_circle(
    t, x, y, psi, *, execute: float, u=None, v=None, r=None, phi=None, length: float | None = None
) -> dict:
    """Turning-circle metrics (module docstring) from a track sampled at times ``t`` (shape ``(n,)``).

    ``x, y`` [m], ``psi`` [rad] (continuous, not wrapped), ``execute`` the rudder
    execute time [s]; ``u, v, r, phi`` (SI) optional, for the steady values;
    ``length`` [m] adds the distances in ship lengths.  Raises ``ValueError``
    when the run does not reach a 540 deg heading change (360 deg of approach to
    the steady turn plus half a circle to fit).
    """
    t, x, y, psi = (np.asarray(a, float) for a in (t, x, y, psi))
    i0 = int(np.searchsorted(t, execute - 1e-9))
    x0, y0, psi0 = _interp_at(t, (x, y, psi), execute)
    turned = psi - psi0
    side = math.copysign(1.0, turned[-1])  # +1: counter-clockwise (to port in mjship's frame)
    change = side * turned
    along = (x - x0) * math.cos(psi0) + (y - y0) * math.sin(psi0)
    lateral = side * (-(x - x0) * math.sin(psi0) + (y - y0) * math.cos(psi0))
    out: dict = {"execute_s": float(execute), "direction": "port" if side > 0 else "starboard"}
    for deg, key in ((90.0, "90"), (180.0, "180")):
        hit = _crossing(t, change, math.radians(deg), i0)
        if hit is None:
            raise ValueError(f"turning circle: the heading never changed by {deg:g} deg")
        when = hit[0]
        out[f"time_to_{key}_deg_s"] = when - execute
        a, lat = _interp_at(t, (along, lateral), when)
        if deg == 90.0:
            out["advance_m"], out["transfer_m"] = a, lat
        else:
            out["tactical_diameter_m"] = lat
    if change[-1] < math.radians(540.0):
        raise ValueError(
            f"turning circle: the run ends at {math.degrees(change[-1]):.0f} deg of heading change; "
            f"the steady turn needs 540 deg (lengthen the scenario)"
        )
    steady = change >= math.radians(360.0)
    xc, yc, radius = fit_circle(x[steady], y[steady])
    out["steady_turning_diameter_m"] = 2 * radius
    out["steady_turning_radius_m"] = radius
    if u is not None and v is not None:
        u_s, v_s = np.asarray(u)[steady], np.asarray(v)[steady]
        out["steady_speed_m_s"] = float(np.mean(np.hypot(u_s, v_s)))
        out["steady_drift_angle_deg"] = float(np.degrees(np.mean(np.arctan2(side * -v_s, u_s))))
    if r is not None:
        out["steady_yaw_rate_deg_s"] = float(np.degrees(np.mean(np.asarray(r)[steady])))
    if phi is not None:
        heel = float(np.mean(np.asarray(phi)[steady]))
        # phi > 0 is starboard down; the outside of a port (counter-clockwise) turn is starboard.
        out["steady_heel_deg"] = math.degrees(heel)
        out["steady_heel_outward_deg"] = math.degrees(side * heel)
    if length is not None:
        for key in ("advance_m", "transfer_m", "tactical_diameter_m", "steady_turning_diameter_m"):
            out[key.replace("_m", "_L")] = out[key] / length
    return out


def zigzag(t, psi, *, execute: float, heading: float) -> dict:
    """Zig-zag metrics (module docstring) from the heading ``psi`` [rad] sampled at ``t`` [s].

    ``heading`` is the reversal heading change ``psi_z`` [rad].  The reversal
    instants are found from the heading itself (where the heading change
    reaches ``+-psi_z``), not from the commands.  Returns the overshoot angles
    [deg] of every completed half cycle, the reversal times and the initial
    turning time and period [s].
    """
    t, psi = np.asarray(t, float), np.asarray(psi, float)
    i0 = int(np.searchsorted(t, execute - 1e-9))
    psi0 = float(np.interp(execute, t, psi))
    change = psi - psi0
    first = _crossing(t, np.abs(change), heading, i0)
    if first is None:
        raise ValueError(f"zig-zag: the heading never changed by {math.degrees(heading):g} deg")
    side = first_side = math.copysign(1.0, change[first[1]])
    reversals, overshoots = [first[0]], []
    start = first[1]
    while True:
        h = side * change
        nxt = _crossing(t, -h, heading, start)  # the heading swings back past -psi_z
        stop = nxt[1] if nxt is not None else len(t)
        segment = slice(start, stop)
        if nxt is None:
            # The last half cycle counts only if its heading change turned back before the end.
            if np.argmax(h[segment]) < stop - start - 1 and h[-1] < h[segment].max():
                overshoots.append(math.degrees(_peak(t[segment], h[segment]) - heading))
            break
        overshoots.append(math.degrees(_peak(t[segment], h[segment]) - heading))
        reversals.append(nxt[0])
        start, side = nxt[1], -side
    out = {
        "execute_s": float(execute),
        "heading_deg": math.degrees(heading),
        "first_direction": "port" if first_side > 0 else "starboard",
        "reversal_times_s": reversals,
        "overshoot_deg": overshoots,
        "initial_turning_time_s": reversals[0] - execute,
    }
    if overshoots:
        out["first_overshoot_deg"] = overshoots[0]
    if len(overshoots) > 1:
        out["second_overshoot_deg"] = overshoots[1]
    if len(reversals) >= 3:
        out["period_s"] = reversals[2] - reversals[0]
    return out


def from_log(log, *, kind: str, execute: float, heading: float | None = None, length: float | None = None) -> dict:
    """Turning-circle (``kind = "turning_circle"``) or zig-zag metrics of a :class:`~mjship.core.simulate.Log`."""
    if kind == "turning_circle":
        names = set(log.state_names)
        extra = {k: log.column(k) for k in ("u", "v", "r", "phi") if k in names}
        return turning_circle(
            log.t, log.column("x"), log.column("y"), log.column("psi"), execute=execute, length=length, **extra
        )
    if kind == "zigzag":
        return zigzag(log.t, log.column("psi"), execute=execute, heading=heading)
    raise ValueError(f"unknown manoeuvre kind {kind!r} (turning_circle, zigzag)")


def headline(m: dict) -> str:
    """One line of a manoeuvre's metrics (summary.json's ``manoeuvre``: :func:`mjship.scenario.container.manoeuvre_metrics`)."""
    if m["type"] == "turning_circle":
        return (
            f"advance {m['advance_m']:.0f} m, transfer {m['transfer_m']:.0f} m, tactical diameter "
            f"{m['tactical_diameter_m']:.0f} m, steady diameter {m['steady_turning_diameter_m']:.0f} m, "
            f"steady heel {m['steady_heel_outward_deg']:.2f} deg outward"
        )
    shots = ", ".join(f"{o:.2f}" for o in m["overshoot_deg"][:2])
    return f"overshoot angles {shots} deg, initial turning time {m['initial_turning_time_s']:.1f} s"
