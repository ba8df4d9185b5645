"""Line-of-sight guidance over waypoint routes, and guidance -> heading autopilot.

Two laws give the heading reference ``psi_o`` (and its rate) from the ship's
position on a route of straight legs:

* :class:`EnclosureLOS` — paper A section 5: ``psi_o`` is the bearing to the
  point of the path at a *constant distance* ``d`` from the ship (the forward
  intersection of the path with the circle of radius ``d`` around the ship).
  On a straight leg ``psi_o = gamma - asin(e / d)``, ``e`` the cross-track error.
  It exists only while the ship is within ``d`` of the path: farther away the
  law raises :class:`GuidanceError` (``outside="error"``) or, documented
  fallback ``outside="perpendicular"``, heads straight for the path,
  ``psi_o = gamma - sign(e) pi/2`` (the limit of the enclosure law as
  ``|e| -> d``, so ``psi_o`` stays continuous).
* :class:`LookaheadLOS` — ``psi_o = gamma - atan(e / Delta)`` with a constant
  lookahead distance ``Delta``; defined everywhere.

Angles: ``psi`` and the leg angles ``gamma`` are measured from the x axis towards
the y axis; ``e`` is positive to the left of the leg (towards +90 deg from it).
Legs switch when the ship's along-track position passes the end of the current
leg less ``switch_distance``; the last leg continues as a ray past its end.

Pure numpy: nothing here imports mujoco or mjship.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Mapping, Sequence

import numpy as np

from .tytus import HeadingJet


class GuidanceError(ValueError):
    """The guidance law has no solution (the ship is farther than ``d`` from the path)."""


class Route:
    """A polyline of waypoints ``(n, 2)`` [m], ``n >= 2``, without zero-length legs."""

    def __init__(self, waypoints):
        w = np.asarray(waypoints, float)
        if w.ndim != 2 or w.shape[1] != 2 or len(w) < 2:
            raise ValueError(f"a route needs at least two [x, y] waypoints, got shape {w.shape}")
        if not np.all(np.isfinite(w)):
            raise ValueError("waypoints must be finite")
        seg = np.diff(w, axis=0)
        length = np.hypot(seg[:, 0], seg[:, 1])
        if np.any(length <= 0):
            raise ValueError(f"leg {int(np.argmin(length))} has zero length")
        self.waypoints, self.length = w, length
        self.tangent = seg / length[:, None]
        self.gamma = np.arctan2(seg[:, 1], seg[:, 0])
        # plain floats per leg for the single-vessel hot path: (x0, y0, tx, ty, length, gamma)
        self.leg_floats = list(zip(*(a.tolist() for a in (w[:-1, 0], w[:-1, 1], *self.tangent.T, length, self.gamma))))

    @property
    def legs(self) -> int:
        return len(self.length)

    def leg_frame(self, leg: int, position) -> tuple[float, float]:
        """Along-track ``s`` [m] from the leg's start and cross-track ``e`` [m] (left positive)."""
        d = np.asarray(position, float) - self.waypoints[leg]
        t = self.tangent[leg]
        return float(d[0] * t[0] + d[1] * t[1]), float(-d[0] * t[1] + d[1] * t[0])

    def distance(self, positions) -> np.ndarray:
        """Distance to the nearest point of the route (no leg bookkeeping), shape ``(n,)``."""
        p = np.atleast_2d(np.asarray(positions, float))
        best = np.full(len(p), np.inf)
        for j in range(self.legs):
            d = p - self.waypoints[j]
            s = d @ self.tangent[j]
            s = np.clip(s, 0.0, self.length[j] if j < self.legs - 1 else np.inf)
            foot = self.waypoints[j] + s[:, None] * self.tangent[j]
            best = np.minimum(best, np.hypot(*(p - foot).T))
        return best


@dataclasses.dataclass(frozen=True)
class GuidanceOutput:
    """One guidance evaluation: ``psi_o`` [rad], its rate [rad/s], the cross-track error [m]."""

    psi_o: float
    psi_o_rate: float
    cross_track: float
    leg: int
    target: tuple
    fallback: bool = False


class _LegGuidance:
    def __init__(self, route: Route, *, switch_distance: float = 0.0):
        if switch_distance < 0:
            raise ValueError("switch_distance must be non-negative")
        self.route, self.switch_distance = route, float(switch_distance)
        self.leg = 0
        self._switch_floats: list | None = None  # per-leg switching distances, where a law has them

    def reset(self) -> None:
        self.leg = 0

    def _advance(self, position) -> tuple[float, float]:
        r = self.route
        s, e = r.leg_frame(self.leg, position)
        while self.leg < r.legs - 1 and s >= r.length[self.leg] - self.switch_distance:
            self.leg += 1
            s, e = r.leg_frame(self.leg, position)
        return s, e

    def _advance_floats(self, x: float, y: float) -> tuple[float, float, tuple]:
        """:meth:`_advance` on floats: ``(s, e, leg_floats[leg])``."""
        legs = self.route.leg_floats
        last, leg = len(legs) - 1, self.leg
        x0, y0, tx, ty, length, _ = frame = legs[leg]
        dx, dy = x - x0, y - y0
        s, e = dx * tx + dy * ty, -dx * ty + dy * tx
        per_leg = self._switch_floats
        while leg < last and s >= length - (self.switch_distance if per_leg is None else per_leg[leg]):
            leg = self.leg = leg + 1
            x0, y0, tx, ty, length, _ = frame = legs[leg]
            dx, dy = x - x0, y - y0
            s, e = dx * tx + dy * ty, -dx * ty + dy * tx
        return s, e, frame

    def _cross_rate(self, leg: int, velocity) -> tuple[float, float]:
        """``(ds/dt, de/dt)`` on ``leg`` for the world velocity ``[x_dot, y_dot]``."""
        t = self.route.tangent[leg]
        return float(velocity[0] * t[0] + velocity[1] * t[1]), float(-velocity[0] * t[1] + velocity[1] * t[0])


class LookaheadLOS(_LegGuidance):
    """``psi_o = gamma_k - atan(e / Delta)``, ``Delta`` [m] the lookahead distance."""

    def __init__(self, route: Route, *, lookahead: float, switch_distance: float = 0.0):
        super().__init__(route, switch_distance=switch_distance)
        if not lookahead > 0:
            raise ValueError(f"lookahead must be positive, got {lookahead}")
        self.lookahead = float(lookahead)

    def __call__(self, position, velocity) -> GuidanceOutput:
        s, e = self._advance(position)
        _, e_dot = self._cross_rate(self.leg, velocity)
        delta = self.lookahead
        psi_o = self.route.gamma[self.leg] - math.atan(e / delta)
        rate = -delta / (delta**2 + e**2) * e_dot
        target = self.route.waypoints[self.leg] + (s + delta) * self.route.tangent[self.leg]
        return GuidanceOutput(psi_o, rate, e, self.leg, tuple(target))

    def guide_floats(self, x: float, y: float, vx: float, vy: float) -> tuple:
        """``(psi_o, psi_o_rate, cross_track, leg, fallback)`` for position and world velocity
        on Python floats: :meth:`__call__` less the target point (the hot path)."""
        _, e, (_, _, tx, ty, _, gamma) = self._advance_floats(x, y)
        e_dot = -vx * ty + vy * tx
        delta = self.lookahead
        return gamma - math.atan(e / delta), -delta / (delta**2 + e**2) * e_dot, e, self.leg, False


class EnclosureLOS(_LegGuidance):
    """Paper A section 5: bearing to the path point at constant distance ``radius`` [m].

    The target is the forward-most intersection of the circle with the route from
    the current leg on (following the route into later legs while their start lies
    inside the circle).  ``outside`` is ``"error"`` or ``"perpendicular"``.
    """

    def __init__(self, route: Route, *, radius: float, outside: str = "error", switch_distance: float = 0.0):
        super().__init__(route, switch_distance=switch_distance)
        if not radius > 0:
            raise ValueError(f"radius must be positive, got {radius}")
        if outside not in ("error", "perpendicular"):
            raise ValueError(f"outside must be 'error' or 'perpendicular', got {outside!r}")
        self.radius, self.outside = float(radius), outside

    def intersection(self, position, leg: int | None = None) -> tuple[int, float] | None:
        """``(leg, lambda)``: the forward intersection at along-leg distance ``lambda``, or None."""
        r, d = self.route, self.radius
        p = np.asarray(position, float)
        found = None
        for j in range(self.leg if leg is None else leg, r.legs):
            s, e = r.leg_frame(j, p)
            end = r.length[j] if j < r.legs - 1 else math.inf
            if abs(e) <= d:
                half = math.sqrt(d * d - e * e)
                roots = [lam for lam in (s + half, s - half) if 0.0 <= lam <= end]
                if roots:
                    found = (j, max(roots))
            if j == r.legs - 1 or np.hypot(*(r.waypoints[j + 1] - p)) >= d:
                break  # the route leaves the circle on this leg
        return found

    def __call__(self, position, velocity) -> GuidanceOutput:
        s, e = self._advance(position)
        hit = self.intersection(position)
        leg = self.leg
        if hit is None:
            if self.outside == "error":
                raise GuidanceError(
                    f"the ship is {abs(e):.4g} m from leg {leg}, farther than the enclosure "
                    f"radius d = {self.radius:g} m: no intersection with the path"
                )
            psi_o = self.route.gamma[leg] - math.copysign(math.pi / 2, e)
            foot = self.route.waypoints[leg] + s * self.route.tangent[leg]
            return GuidanceOutput(psi_o, 0.0, e, leg, tuple(foot), fallback=True)
        j, lam = hit
        target = self.route.waypoints[j] + lam * self.route.tangent[j]
        rel = target - np.asarray(position, float)
        psi_o = math.atan2(rel[1], rel[0])
        # the target slides along leg j keeping (lam - s_j)^2 + e_j^2 = d^2
        s_j, e_j = self.route.leg_frame(j, position)
        s_dot, e_dot = self._cross_rate(j, velocity)
        ahead = lam - s_j
        lam_dot = s_dot - e_j * e_dot / ahead if abs(ahead) > 1e-9 * self.radius else 0.0
        rel_dot = lam_dot * self.route.tangent[j] - np.asarray(velocity, float)
        rate = float(rel[0] * rel_dot[1] - rel[1] * rel_dot[0]) / float(rel @ rel)
        return GuidanceOutput(psi_o, rate, e, leg, tuple(target))

    def guide_floats(self, x: float, y: float, vx: float, vy: float) -> tuple:
        """:meth:`LookaheadLOS.guide_floats` for this law (numpy's ``rel @ rel`` may fuse: equal to round-off)."""
        s, e, (_, _, tx, ty, length, gamma) = self._advance_floats(x, y)
        legs, d, leg = self.route.leg_floats, self.radius, self.leg
        last, found = len(legs) - 1, None
        j, s_j, e_j = leg, s, e
        while True:  # intersection(), on floats: from the current leg while the route stays inside the circle
            if abs(e_j) <= d:
                half = math.sqrt(d * d - e_j * e_j)
                end = length if j < last else math.inf
                lam = s_j + half  # the larger root first: max() of those on the leg
                if not 0.0 <= lam <= end:
                    lam = s_j - half
                if 0.0 <= lam <= end:
                    found = (j, lam, s_j, e_j, tx, ty)
            if j == last:
                break
            x0, y0 = legs[j + 1][0], legs[j + 1][1]
            if math.hypot(x0 - x, y0 - y) >= d:
                break  # the route leaves the circle on this leg
            j += 1
            x0, y0, tx, ty, length, _ = legs[j]
            dx, dy = x - x0, y - y0
            s_j, e_j = dx * tx + dy * ty, -dx * ty + dy * tx
        if found is None:
            if self.outside == "error":
                raise GuidanceError(
                    f"the ship is {abs(e):.4g} m from leg {leg}, farther than the enclosure "
                    f"radius d = {self.radius:g} m: no intersection with the path"
                )
            return gamma - math.copysign(math.pi / 2, e), 0.0, e, leg, True
        j, lam, s_j, e_j, tx, ty = found
        x0, y0 = legs[j][0], legs[j][1]
        rel_x, rel_y = (x0 + lam * tx) - x, (y0 + lam * ty) - y
        s_dot, e_dot = vx * tx + vy * ty, -vx * ty + vy * tx
        ahead = lam - s_j
        lam_dot = s_dot - e_j * e_dot / ahead if abs(ahead) > 1e-9 * d else 0.0
        rd_x, rd_y = lam_dot * tx - vx, lam_dot * ty - vy
        rate = (rel_x * rd_y - rel_y * rd_x) / (rel_x * rel_x + rel_y * rel_y)
        return math.atan2(rel_y, rel_x), rate, e, leg, False


class GuidedAutopilot:
    """Guidance -> ``psi_o`` -> heading autopilot, as one controller.

    Parameters
    ----------
    guidance : :class:`EnclosureLOS` or :class:`LookaheadLOS`.
    autopilot : a controller taking a reference with ``jet(t, order)`` (e.g. the
        Tytus chain, :func:`mjship.controllers.tytus.ship_chain`).
    state_names : names of the measured state entries; it must hold ``x, y, psi, u, v``
        (``phi`` too if the ship rolls: ``y_dot = u sin psi + v cos psi cos phi``).
    aliases : ``{symbol: state name}`` for differently named entries.

    ``history`` keeps ``(t, cross_track, leg, fallback)`` of every call since ``reset``.
    """

    def __init__(
        self,
        guidance,
        autopilot,
        *,
        state_names: Sequence[str],
        aliases: Mapping[str, str] | None = None,
        name: str | None = None,
    ):
        names, aliases = tuple(state_names), dict(aliases or {})

        def index(symbol, required=True):
            key = aliases.get(symbol, symbol)
            if key in names:
                return names.index(key)
            if required:
                raise ValueError(f"guidance needs state {key!r}, not among {names}")
            return None

        self._i = [index(s) for s in ("x", "y", "psi", "u", "v")]
        self._phi = index("phi", required=False)
        self.guidance, self.autopilot = guidance, autopilot
        # the plain-float path: the guidance's float law, the autopilot's jet call where it has one
        self._guide = getattr(guidance, "guide_floats", None) or self._guide_numpy
        self._jet_call = getattr(autopilot, "call_floats", None) if getattr(autopilot, "jet_mode", False) else None
        self.period = autopilot.period
        self.name = name or f"{type(guidance).__name__}+{getattr(autopilot, 'name', 'autopilot')}"
        self.history: list[tuple] = []
        self.float_call = self._float_path()

    def reset(self) -> None:
        self.guidance.reset()
        self.autopilot.reset()
        self.history = []

    #: simulate may hand this controller its measured state as a list of floats
    float_state = True

    def __call__(self, t: float, state, reference=None) -> np.ndarray:
        if type(state) is list:  # the single-vessel hot path: floats through, the command a list
            return self.float_call(t, state, reference)
        state = np.asarray(state, float)
        x, y, psi, u, v = (float(state[i]) for i in self._i)
        cos_phi = math.cos(state[self._phi]) if self._phi is not None else 1.0
        c, s = math.cos(psi), math.sin(psi)
        velocity = (u * c - v * s * cos_phi, u * s + v * c * cos_phi)
        out = self.guidance((x, y), velocity)
        self.history.append((t, out.cross_track, out.leg, out.fallback))
        return self.autopilot(t, state, HeadingJet((out.psi_o, out.psi_o_rate)))

    def _float_path(self):
        """The list path of :meth:`__call__` as a closure (``float_call``, what simulate calls):
        the guidance's float law, then the autopilot's jet call where it has one."""
        (ix, iy, ipsi, iu, iv), iphi = self._i, self._phi
        guide, jet_call, autopilot, this, cos, sin = (
            self._guide,
            self._jet_call,
            self.autopilot,
            self,
            math.cos,
            math.sin,
        )

        def call(t: float, state: list, reference=None) -> list:
            x, y, psi, u, v = state[ix], state[iy], state[ipsi], state[iu], state[iv]
            cos_phi = cos(state[iphi]) if iphi is not None else 1.0
            c, s = cos(psi), sin(psi)
            psi_o, rate, e, leg, fallback = guide(x, y, u * c - v * s * cos_phi, u * s + v * c * cos_phi)
            this.history.append((t, e, leg, fallback))
            if jet_call is not None:
                return jet_call(t, state, None, (psi_o, rate))
            return autopilot(t, state, HeadingJet((psi_o, rate)))

        return call

    def _guide_numpy(self, x: float, y: float, vx: float, vy: float) -> tuple:
        out = self.guidance((x, y), (vx, vy))
        return out.psi_o, out.psi_o_rate, out.cross_track, out.leg, out.fallback
