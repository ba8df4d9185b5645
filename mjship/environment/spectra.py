"""Sea and wind spectra, and Gaussian random processes drawn from them.

Wave spectra are one-sided in angular frequency, ``S(omega)`` [m^2 s/rad],
with ``m0 = int_0^inf S d omega = Hs^2 / 16``.  Wind gust spectra are one-sided
in frequency, ``S(f)`` [m^2/s^2 / Hz], as they are published.

A realisation is a sum of harmonics (the "random phase" method,
e.g. Faltinsen, *Sea Loads on Ships and Offshore Structures*, 1990, ch. 2):
the band is cut into ``n`` equal bins, each holds one harmonic at a frequency
drawn uniformly inside the bin (so the record does not repeat), with amplitude
``sqrt(2 S(w_i) dw)`` and a uniform random phase.  Its variance is
``sum S(w_i) dw``, the spectrum's integral over the band to the quadrature
error of the midpoint-like rule.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from typing import Callable

import numpy as np

#: Standard gravity [m/s^2] (CGPM 1901, ISO 80000-3).
GRAVITY = 9.80665

#: JONSWAP peak widths sigma below / above the peak (Hasselmann et al. 1973; DNV-RP-C205, wave spectra).
JONSWAP_SIGMA = (0.07, 0.09)

#: Harris (1971) gust spectrum: length scale L [m] and sea-surface drag coefficient kappa [-]
#: (as used by Fossen, Handbook 2021, ch. 10, wind).
HARRIS_LENGTH, HARRIS_KAPPA = 1800.0, 0.0026

#: NORSOK N-003 (2007) / NPD wind spectrum constants: amplitude 320 [m^2/s^2/Hz at U0 = 10 m/s, z = 10 m],
#: frequency scale 172 [s], exponent n = 0.468.
NORSOK_AMPLITUDE, NORSOK_FREQ_SCALE, NORSOK_EXPONENT = 320.0, 172.0, 0.468


def pierson_moskowitz(omega, *, hs: float, tp: float, xp=np) -> np.ndarray:
    """Pierson-Moskowitz (modified, two-parameter ITTC/ISSC) spectrum [m^2 s/rad].

    ``S(w) = (5/16) Hs^2 wp^4 w^-5 exp(-5/4 (wp/w)^4)``, ``wp = 2 pi / Tp``
    (DNV-RP-C205, wave spectra).  ``m0 = Hs^2/16`` exactly.  ``xp``: numpy, or jax.numpy (a sea drawn on
    the device, :mod:`mjship.gym.mjx_vector`).
    """
    omega = xp.asarray(omega, float)
    wp = 2.0 * math.pi / tp
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
        s = 5.0 / 16.0 * hs**2 * wp**4 * omega**-5.0 * xp.exp(-1.25 * (wp / omega) ** 4)
    return xp.where(omega > 0, s, 0.0)


def _peak_enhancement(omega, wp, gamma, xp=np):
    sigma = xp.where(omega <= wp, *JONSWAP_SIGMA)
    return gamma ** xp.exp(-0.5 * ((omega - wp) / (sigma * wp)) ** 2)


@functools.lru_cache(maxsize=64)
def jonswap_normalisation(gamma: float) -> float:
    """``A_gamma`` such that ``A_gamma S_PM gamma^a`` has ``m0 = Hs^2/16`` exactly (by quadrature).

    DNV-RP-C205's closed-form approximation is ``1 - 0.287 ln(gamma)``.
    """
    if gamma == 1.0:
        return 1.0

    # Dimensionless: hs = 4 (m0 = 1), wp = 1.
    def f(w):
        return float(pierson_moskowitz(w, hs=4.0, tp=2 * math.pi) * _peak_enhancement(w, 1.0, gamma))

    from scipy import integrate  # here, not at import: calm-water runs never load scipy

    m0 = sum(integrate.quad(f, a, b, limit=200)[0] for a, b in ((0.0, 1.0), (1.0, 3.0), (3.0, np.inf)))
    return 1.0 / m0


def jonswap(omega, *, hs: float, tp: float, gamma: float = 3.3, xp=np) -> np.ndarray:
    """JONSWAP spectrum [m^2 s/rad]: ``A_gamma S_PM(w) gamma^exp(-(w - wp)^2 / (2 sigma^2 wp^2))``.

    ``gamma`` is the peak-enhancement factor (3.3: the JONSWAP mean; 1: Pierson-Moskowitz),
    ``A_gamma`` from :func:`jonswap_normalisation` so that ``m0 = Hs^2/16``.  ``xp``: numpy or jax.numpy.
    """
    omega = xp.asarray(omega, float)
    wp = 2.0 * math.pi / tp
    pm = pierson_moskowitz(omega, hs=hs, tp=tp, xp=xp)
    return jonswap_normalisation(gamma) * pm * _peak_enhancement(omega, wp, gamma, xp)


def harris(f, *, mean_speed: float) -> np.ndarray:
    """Harris (1971) longitudinal gust spectrum [m^2/s^2/Hz] at 10 m height.

    ``S(f) = 4 kappa L U10 / (2 + (L f / U10)^2)^(5/6)``, ``U10`` the 10-min mean
    speed at 10 m [m/s], ``L = 1800 m``, ``kappa = 0.0026``.
    """
    f = np.asarray(f, float)
    if mean_speed <= 0:
        return np.zeros_like(f)
    x = HARRIS_LENGTH * f / mean_speed
    return 4.0 * HARRIS_KAPPA * HARRIS_LENGTH * mean_speed / (2.0 + x**2) ** (5.0 / 6.0)


def norsok(f, *, mean_speed: float, height: float = 10.0) -> np.ndarray:
    """NORSOK N-003 (NPD) gust spectrum [m^2/s^2/Hz].

    ``S(f) = 320 (U0/10)^2 (z/10)^0.45 / (1 + fh^n)^(5/(3n))``,
    ``fh = 172 f (z/10)^(2/3) (U0/10)^(-3/4)``, ``n = 0.468``; ``U0`` the
    1-hour mean speed at 10 m [m/s], ``z`` the height [m].
    """
    f = np.asarray(f, float)
    if mean_speed <= 0:
        return np.zeros_like(f)
    n = NORSOK_EXPONENT
    fh = NORSOK_FREQ_SCALE * f * (height / 10.0) ** (2.0 / 3.0) * (mean_speed / 10.0) ** -0.75
    return NORSOK_AMPLITUDE * (mean_speed / 10.0) ** 2 * (height / 10.0) ** 0.45 / (1.0 + fh**n) ** (5.0 / (3.0 * n))


@dataclasses.dataclass(frozen=True)
class Harmonics:
    """A sum of harmonics ``x(t) = sum_i a_i cos(w_i t + phase_i)``.

    Attributes
    ----------
    omega : (n,) angular frequencies [rad/s].
    amplitude : (n,) amplitudes [unit of x].
    phase : (n,) phases [rad].
    """

    omega: np.ndarray
    amplitude: np.ndarray
    phase: np.ndarray

    @property
    def variance(self) -> float:
        """``sum a_i^2 / 2``: the process variance [unit^2]."""
        return float(0.5 * np.sum(self.amplitude**2))

    def __call__(self, t):
        """Value at the times ``t`` (scalar or array of shape ``(m,)``)."""
        t = np.asarray(t, float)
        return np.cos(np.multiply.outer(t, self.omega) + self.phase) @ self.amplitude


def draw_harmonics(rng: np.random.Generator, spectrum: Callable, *, band: tuple[float, float], n: int) -> Harmonics:
    """Random-phase realisation of a one-sided spectrum ``S(omega)`` on ``band`` [rad/s].

    ``n`` equal bins; one frequency uniform in each bin, amplitude
    ``sqrt(2 S(w_i) dw)``, phase uniform on ``[0, 2 pi)``.  Draws ``2 n``
    numbers from ``rng``.
    """
    lo, hi = band
    if not (0 <= lo < hi and math.isfinite(hi)) or n < 1:
        raise ValueError(f"need 0 <= band[0] < band[1] < inf and n >= 1, got band={band}, n={n}")
    dw = (hi - lo) / n
    omega = lo + dw * (np.arange(n) + rng.uniform(0.0, 1.0, n))
    phase = rng.uniform(0.0, 2.0 * math.pi, n)
    amplitude = np.sqrt(2.0 * np.asarray(spectrum(omega), float) * dw)
    return Harmonics(omega, amplitude, phase)


def spectrum_band(spectrum: Callable, *, peak: float, fraction: float = 0.999) -> tuple[float, float]:
    """A band ``[lo, hi]`` around ``peak`` [rad/s] holding ``fraction`` of the spectrum's m0.

    Widens the band geometrically until the energy outside it, by quadrature,
    is below ``1 - fraction``.
    """
    from scipy import integrate  # here, not at import: calm-water runs never load scipy

    total = integrate.quad(spectrum, 0.0, peak, limit=200)[0] + integrate.quad(spectrum, peak, np.inf, limit=200)[0]
    if total <= 0:
        return 0.5 * peak, 2.0 * peak
    lo, hi = 0.8 * peak, 1.25 * peak
    for _ in range(60):
        inside = integrate.quad(spectrum, lo, hi, limit=200, points=[peak])[0]
        if inside >= fraction * total:
            return lo, hi
        lo, hi = lo * 0.9, hi * 1.1
    return lo, hi
