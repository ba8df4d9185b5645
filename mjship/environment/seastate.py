"""Named sea states: WMO sea-state code heights with a fully developed sea's period and wind.

``Hs`` is the middle of the WMO code's height range (WMO No. 306, code table
3700).  The peak period and wind speed are those of a fully developed
Pierson-Moskowitz sea of that height (Pierson & Moskowitz 1964):
``Hs = 0.21 U^2 / g`` and ``w_p = 0.877 g / U`` with ``U`` the wind speed at
19.5 m, so ``Tp = 2 pi U / (0.877 g)`` (about ``5 sqrt(Hs)``).  For a scale
model (``scale`` = lambda) everything is Froude-scaled: ``Hs / lambda``,
``Tp / sqrt(lambda)``, ``U / sqrt(lambda)``.
"""

from __future__ import annotations

import dataclasses
import math

from mjship.environment.spectra import GRAVITY

#: WMO code table 3700: name -> (lower, upper) significant wave height [m].
WMO_SEA_STATES: dict[str, tuple[float, float]] = {
    "smooth": (0.1, 0.5),  # code 2
    "slight": (0.5, 1.25),  # code 3
    "moderate": (1.25, 2.5),  # code 4
    "rough": (2.5, 4.0),  # code 5
    "very_rough": (4.0, 6.0),  # code 6
    "high": (6.0, 9.0),  # code 7
    "very_high": (9.0, 14.0),  # code 8
}

#: Pierson-Moskowitz (1964) fully developed sea: Hs = 0.21 U^2/g, w_p = 0.877 g/U (U at 19.5 m).
PM_HEIGHT_FACTOR, PM_PEAK_FACTOR = 0.21, 0.877


@dataclasses.dataclass(frozen=True)
class SeaState:
    """A named sea state, at the scale it was asked for.

    Attributes
    ----------
    name : WMO name.
    hs : significant wave height [m].
    tp : peak period [s].
    wind_speed : wind speed that fully develops it [m/s] (at 19.5 m, full scale).
    """

    name: str
    hs: float
    tp: float
    wind_speed: float


def sea_state(name: str, *, scale: float = 1.0) -> SeaState:
    """The WMO sea state ``name``, Froude-scaled to a ``1:scale`` model."""
    try:
        lo, hi = WMO_SEA_STATES[name]
    except KeyError:
        raise ValueError(f"unknown sea state {name!r} (known: {', '.join(WMO_SEA_STATES)})") from None
    if not (math.isfinite(scale) and scale > 0):
        raise ValueError(f"scale must be positive, got {scale!r}")
    hs = 0.5 * (lo + hi)
    wind = math.sqrt(hs * GRAVITY / PM_HEIGHT_FACTOR)
    tp = 2.0 * math.pi * wind / (PM_PEAK_FACTOR * GRAVITY)
    root = math.sqrt(scale)
    return SeaState(name, hs / scale, tp / root, wind / root)
