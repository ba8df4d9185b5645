"""The CyberShip's geometry for the environment loads (wind areas, wave-load box)."""

from __future__ import annotations

import xml.etree.ElementTree as ET

from mjship.core.simulate import model_path
from mjship.environment.hull import RHO_WATER, HullGeometry


def _mjcf_mass() -> float:
    """The hull body's mass in models_xml/cybership/cybership.xml [kg] (17.6, paper B sec. 4): written once, there."""
    inertial = ET.parse(model_path("cybership/cybership.xml")).getroot().find(".//body/inertial")
    if inertial is None or "mass" not in inertial.attrib:
        raise ValueError("models_xml/cybership/cybership.xml: the hull body has no <inertial mass=...>")
    return float(inertial.attrib["mass"])


#: CyberShip-type 1:70 supply-ship model (scale 1:70: models_xml/cybership/cybership.xml).  L = 1.19 m and 17.6 kg (paper B sec. 4) give
#: nabla = 17.6 / 1025 m^3; B = 0.28 m is the MJCF hull mesh's; the wind areas are the
#: MJCF geometry's above the waterline (hull side 1.19 m x ~0.07 m, deckhouse, bridge):
#: estimates, not measurements.
CYBERSHIP = HullGeometry(
    name="cybership",
    length=1.19,
    beam=0.28,
    volume=_mjcf_mass() / RHO_WATER,
    frontal_area=0.045,
    lateral_area=0.10,
    wind_centroid_x=0.05,
    wind_centroid_height=0.05,
    scale=70.0,
    source="paper B sec. 4 (L, mass); models_xml/cybership (beam, wind areas: estimates)",
)
