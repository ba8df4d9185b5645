"""The Otter's main dimensions for wind and wave loads (:class:`mjship.environment.hull.HullGeometry`).

L, B and the displacement are Fossen's (otter.py: L = 2.0 m, B = 1.08 m, 55 kg hull
+ 25 kg payload).  The wind areas are the MJCF's geometry above the waterline
(``models_xml/otter/otter.xml``): estimates, not measurements.

Known limit: the wave loads of :mod:`mjship.environment.waves` act on a box of
``L x B x nabla / (L B)``; for a catamaran with B over both pontoons that box is
0.036 m deep where each pontoon draws 0.195 m, so the wave excitation is a rough
stand-in (two pontoon boxes would be the next step).
"""

from __future__ import annotations

from mjship.environment.hull import HullGeometry
from mjship.vessels.otter.params import RHO, otter_params

_P = otter_params()

#: Frontal area: two pontoon ends 0.25 m x 0.145 m freeboard, the deck edge 1.08 m x
#: 0.04 m, the payload box 0.40 m x 0.16 m and the mast 0.03 m x 0.5 m -> ~0.24 m^2.
#: Lateral area: pontoon side 2.0 m x 0.145 m, deck 1.4 m x 0.04 m, payload 0.5 m x
#: 0.16 m, mast -> ~0.44 m^2, centroid ~0.15 m above the waterline, ~0.05 m forward.
OTTER_HULL = HullGeometry(
    name="otter",
    length=_P.length,
    beam=_P.beam,
    volume=_P.mass / RHO,
    frontal_area=0.24,
    lateral_area=0.44,
    wind_centroid_x=0.05,
    wind_centroid_height=0.15,
    scale=1.0,
    source="Fossen otter.py (L, B, mass); models_xml/otter (wind areas, centroid: estimates)",
)
