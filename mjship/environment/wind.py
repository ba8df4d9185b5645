"""Wind: mean speed and direction, gusts from a spectrum, loads from the relative wind.

The wind velocity over ground is ``V_w(t) = (U + g(t)) [cos beta, sin beta]``,
``beta`` the direction the air moves *towards* (world frame, from x towards y),
``g(t)`` a longitudinal gust drawn from the Harris or NORSOK spectrum
(:mod:`mjship.environment.spectra`).  Loads follow Fossen (Handbook 2021,
ch. 10, wind forces): with the vessel's velocity over ground ``(u, v)`` and
the wind's body-frame components ``(u_w, v_w)``,

    u_rw = u - u_w,  v_rw = v - v_w,  V_rw^2 = u_rw^2 + v_rw^2,
    gamma_rw = -atan2(v_rw, u_rw)             (0: wind from ahead)
    q = rho_air V_rw^2 / 2
    X = q A_FW C_X(gamma),  Y = q A_LW C_Y(gamma),  N = q A_LW L_oa C_N(gamma),
    K = heel_sign * h_K * Y                   (h_K the heeling lever)

``C_X``, ``C_Y``, ``C_N`` and ``h_K`` come from a coefficient set:
:class:`ProjectedAreaCoefficients` (Fossen's simple harmonic fit) or
:class:`BlendermannCoefficients` (Blendermann 1994).

The hull's calm-water damping was identified in still air, so by default
(``subtract_still_air``) the wind load is the load of the relative wind
minus the load of still air on the moving hull: no wind, no wind load.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from mjship.environment import spectra
from mjship.environment.hull import PLANAR, RHO_AIR, HullGeometry, VesselFrame
from mjship.environment.loads import EnvironmentLoad


@dataclasses.dataclass(frozen=True)
class ProjectedAreaCoefficients:
    """``C_X = -c_x cos gamma``, ``C_Y = c_y sin gamma``, ``C_N = c_n sin 2 gamma`` (Fossen 2021, ch. 10).

    Fossen gives the ranges c_x 0.50-0.90, c_y 0.70-0.95, c_n 0.05-0.20 for
    ships with a port-starboard symmetric superstructure; the defaults are mid-range.

    Attributes
    ----------
    hull : areas and lengths.
    cx, cy, cn : dimensionless coefficients.
    """

    hull: HullGeometry
    cx: float = 0.70
    cy: float = 0.80
    cn: float = 0.10

    def coefficients(self, gamma: float) -> tuple[float, float, float]:
        """``(C_X, C_Y, C_N)`` at the relative wind angle ``gamma`` [rad]."""
        return -self.cx * math.cos(gamma), self.cy * math.sin(gamma), self.cn * math.sin(2.0 * gamma)

    @property
    def heel_lever(self) -> float:
        """Height of the lateral force above the roll axis [m]: the area centroid s_H."""
        return self.hull.wind_centroid_height


@dataclasses.dataclass(frozen=True)
class BlendermannCoefficients:
    """Blendermann (1994) wind coefficients (Fossen 2021, ch. 10; MSS ``blendermann94``).

    With ``CD_l = CD_lAF A_FW / A_LW`` (``CD_lAF`` the bow value for ``|gamma| <= pi/2``,
    the stern value otherwise) and
    ``den = 1 - delta/2 (1 - CD_l / CD_t) sin^2 2 gamma``:
    ``C_X = -CD_lAF cos gamma / den``, ``C_Y = CD_t sin gamma / den``,
    ``C_N = (s_L / L_oa - 0.18 (|gamma| - pi/2)) C_Y`` (made odd in gamma),
    heeling lever ``kappa s_H``.

    Attributes
    ----------
    hull : areas, length, centroid (s_L, s_H).
    cd_t, cd_l_bow, cd_l_stern, delta, kappa : Blendermann's parameters; the defaults
        are his "container ship, loaded" row (0.90, 0.55, 0.55, 0.40, 1.4).
    """

    hull: HullGeometry
    cd_t: float = 0.90
    cd_l_bow: float = 0.55
    cd_l_stern: float = 0.55
    delta: float = 0.40
    kappa: float = 1.4

    def coefficients(self, gamma: float) -> tuple[float, float, float]:
        h = self.hull
        g = abs(gamma)
        cd_l_af = self.cd_l_bow if g <= math.pi / 2 else self.cd_l_stern
        cd_l = cd_l_af * h.frontal_area / h.lateral_area
        den = 1.0 - 0.5 * self.delta * (1.0 - cd_l / self.cd_t) * math.sin(2.0 * gamma) ** 2
        cx = -cd_l_af * math.cos(gamma) / den
        cy = self.cd_t * math.sin(gamma) / den
        cn = (h.wind_centroid_x / h.length - 0.18 * (g - math.pi / 2)) * cy
        return cx, cy, cn

    @property
    def heel_lever(self) -> float:
        return self.kappa * self.hull.wind_centroid_height


GUST_SPECTRA = {"harris": spectra.harris, "norsok": spectra.norsok}


class Wind(EnvironmentLoad):
    """Mean wind plus gusts; loads from the relative wind.

    Parameters
    ----------
    speed : mean wind speed U [m/s] (10 m height, 10-min or 1-h mean as the spectrum defines).
    direction : direction the air moves towards [rad], world frame.
    coefficients : a coefficient set (:class:`ProjectedAreaCoefficients`, :class:`BlendermannCoefficients`).
    gusts : ``None`` (steady), ``"harris"`` or ``"norsok"``.
    gust_band : frequency band [Hz] of the gust harmonics.
    n_gusts : number of gust harmonics.
    height : height z [m] the NORSOK spectrum is evaluated at.
    frame : the hull's frame (default: the planar vessel).
    subtract_still_air : remove the still-air load of the moving hull (see the module doc).
    air_density : [kg/m^3].
    """

    def __init__(
        self,
        *,
        speed: float,
        direction: float = 0.0,
        coefficients,
        gusts: str | None = None,
        gust_band: tuple[float, float] = (1e-3, 0.5),
        n_gusts: int = 200,
        height: float = 10.0,
        frame: VesselFrame = PLANAR,
        subtract_still_air: bool = True,
        air_density: float = RHO_AIR,
    ):
        if not (math.isfinite(speed) and speed >= 0):
            raise ValueError(f"wind speed must be a non-negative finite number, got {speed!r}")
        if not math.isfinite(direction):
            raise ValueError(f"wind direction must be finite, got {direction!r}")
        if gusts is not None and gusts not in GUST_SPECTRA:
            raise ValueError(f"unknown gust spectrum {gusts!r} (known: {', '.join(GUST_SPECTRA)})")
        lo, hi = gust_band
        if not (0 <= lo < hi and math.isfinite(hi)):
            raise ValueError(f"gust_band must satisfy 0 <= lo < hi, got {gust_band!r}")
        if n_gusts < 1:
            raise ValueError(f"n_gusts must be at least 1, got {n_gusts!r}")
        self.speed, self.direction = float(speed), float(direction)
        self.coefficients, self.gusts, self.frame = coefficients, gusts, frame
        self.gust_band, self.n_gusts, self.height = (float(lo), float(hi)), int(n_gusts), float(height)
        self.subtract_still_air, self.air_density = subtract_still_air, float(air_density)
        self._cos, self._sin = math.cos(self.direction), math.sin(self.direction)
        self._gust = None
        self.needs_state = True

    def gust_spectrum(self, f):
        """One-sided gust spectrum ``S(f)`` [m^2/s^2/Hz] of this wind (zeros without gusts)."""
        f = np.asarray(f, float)
        if self.gusts is None:
            return np.zeros_like(f)
        if self.gusts == "norsok":
            return spectra.norsok(f, mean_speed=self.speed, height=self.height)
        return spectra.harris(f, mean_speed=self.speed)

    def reset(self, rng, duration):
        if self.gusts is None or self.speed == 0.0:
            self._gust = None
            return
        band = (2 * math.pi * self.gust_band[0], 2 * math.pi * self.gust_band[1])
        # S_omega(w) = S_f(w / 2 pi) / (2 pi): the same variance per unit of band.
        self._gust = spectra.draw_harmonics(
            rng, lambda w: self.gust_spectrum(w / (2 * math.pi)) / (2 * math.pi), band=band, n=self.n_gusts
        )
        self._omega, self._amp, self._phase = self._gust.omega, self._gust.amplitude, self._gust.phase

    def wind_speed(self, t) -> np.ndarray | float:
        """Wind speed ``U + g(t)`` [m/s] at the times ``t`` (never below zero)."""
        if self._gust is None:
            return np.full(np.shape(t), self.speed) if np.ndim(t) else self.speed
        return np.maximum(self.speed + self._gust(t), 0.0)

    def _wrench(self, u_rw: float, v_rw: float) -> tuple[float, float, float, float]:
        q = 0.5 * self.air_density * (u_rw * u_rw + v_rw * v_rw)
        if q == 0.0:
            return 0.0, 0.0, 0.0, 0.0
        hull = self.coefficients.hull
        cx, cy, cn = self.coefficients.coefficients(-math.atan2(v_rw, u_rw))
        y = q * hull.lateral_area * cy
        k = self.frame.heel_sign() * self.coefficients.heel_lever * y
        return q * hull.frontal_area * cx, y, k, q * hull.lateral_area * hull.length * cn

    def wrench(self, t: float, psi: float, u: float, v: float) -> tuple[float, float, float, float]:
        """Body-frame ``(X, Y, K, N)`` [N, N, N m, N m] for heading ``psi`` and ground velocity ``(u, v)``."""
        if self.speed == 0.0:
            return 0.0, 0.0, 0.0, 0.0
        speed = (
            self.speed
            if self._gust is None
            else max(self.speed + float(np.cos(self._omega * t + self._phase) @ self._amp), 0.0)
        )
        c, s = math.cos(psi), math.sin(psi)
        vx, vy = speed * self._cos, speed * self._sin
        u_w, v_w = c * vx + s * vy, -s * vx + c * vy
        w = self._wrench(u - u_w, v - v_w)
        if self.subtract_still_air:
            still = self._wrench(u, v)
            w = tuple(a - b for a, b in zip(w, still))
        return w

    def __call__(self, t, q, nu):
        x, y, psi = self.frame.pose(q)
        comps = self.frame.components
        u, v = float(nu[comps.index(0)]), float(nu[comps.index(1)])
        return self.frame.select(*self.wrench(t, psi, u, v))
