"""The container ship's geometry for the environment loads (L, B, displacement and GM from its parameters)."""

from __future__ import annotations

from mjship.environment.hull import HullGeometry
from mjship.vessels.container.params import ContainerParams

_P = ContainerParams()

#: Son & Nomoto (1982) container ship: L = 175 m, B = 25.4 m, nabla = 21222 m^3, GM = 0.3 m
#: (shared/spec/container_ship.md).  Its wind areas are not published: A_FW = 580 m^2 and
#: A_LW = 2600 m^2 (freeboard ~7 m plus three tiers of containers over ~150 m and the
#: deckhouse), centroid 8 m above the waterline, 5 m aft of midship, are estimates.
CONTAINER = HullGeometry(
    name="container",
    length=_P.L,
    beam=_P.B,
    volume=_P.nabla,
    frontal_area=580.0,
    lateral_area=2600.0,
    wind_centroid_x=-5.0,
    wind_centroid_height=8.0,
    metacentric_height=_P.GM,
    source="Son & Nomoto 1982 (L, B, nabla, GM); wind areas and centroid: estimates",
)
