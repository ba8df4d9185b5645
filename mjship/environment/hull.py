"""What the environment needs to know about a hull: its frame and its main dimensions.

A load model computes a body-frame wrench ``(X, Y, K, N)`` (surge force,
sway force, roll moment, yaw moment) and hands the vessel the components its
model has, in the order of its velocities ``nu``; :class:`VesselFrame` says
where they go and where ``x, y, psi`` sit in ``q``.
"""

from __future__ import annotations

import dataclasses
import math

#: Density of sea water [kg/m^3] (the usual round value; Son & Nomoto's data and Fossen use it too).
RHO_WATER = 1025.0
#: Density of air [kg/m^3] (ISO 2533 standard atmosphere at sea level, 15 deg C).
RHO_AIR = 1.225

_COMPONENT_OF = {"u": 0, "v": 1, "p": 2, "r": 3}  # nu name -> index in (X, Y, K, N)


@dataclasses.dataclass(frozen=True)
class VesselFrame:
    """Where a hull's pose sits in ``q`` and where the wrench ``(X, Y, K, N)`` goes in ``tau_env``.

    Attributes
    ----------
    position : (ix, iy, ipsi) indices of ``x, y, psi`` in ``q``.
    components : for each entry of ``nu``, the index in ``(X, Y, K, N)`` it takes, or -1 for none.
    z_up : True when the body z axis points up (MuJoCo's convention, body y to port);
        False for Fossen's NED-type body axes (y to starboard, z down).  It fixes the
        sign of heeling moments: a lateral force ``Y`` acting a height ``h`` above the
        roll axis gives ``K = -h Y`` with z up and ``K = +h Y`` with z down.
    """

    position: tuple[int, int, int] = (0, 1, 2)
    components: tuple[int, ...] = (0, 1, 3)
    z_up: bool = True

    @classmethod
    def of(cls, dynamics) -> "VesselFrame":
        """The frame of a :class:`~mjship.core.dynamics.VesselDynamics` (from its ``q_names``/``nu_names``)."""
        q_names = tuple(dynamics.q_names)
        try:
            position = tuple(q_names.index(n) for n in ("x", "y", "psi"))
        except ValueError:
            raise ValueError(f"{type(dynamics).__name__}: q_names {q_names} lack one of x, y, psi") from None
        components = tuple(_COMPONENT_OF.get(n, -1) for n in dynamics.nu_names)
        return cls(position, components, bool(dynamics.body_z_up))

    @property
    def has_roll(self) -> bool:
        return 2 in self.components

    def pose(self, q) -> tuple[float, float, float]:
        ix, iy, ip = self.position
        return float(q[ix]), float(q[iy]), float(q[ip])

    def heel_sign(self) -> float:
        """``K = heel_sign * h * Y`` for a lateral force ``Y`` acting ``h`` above the roll axis."""
        return -1.0 if self.z_up else 1.0

    def select(self, x: float, y: float, k: float, n: float) -> tuple:
        """The wrench in the hull's ``nu`` order."""
        wrench = (x, y, k, n)
        return tuple(wrench[i] if i >= 0 else 0.0 for i in self.components)


#: The planar surface vessel of :class:`mjship.vessels.cybership.dynamics.PlanarShip` (q = x, y, psi; nu = u, v, r).
PLANAR = VesselFrame()


@dataclasses.dataclass(frozen=True)
class HullGeometry:
    """Main dimensions for wave and wind loads.

    Attributes
    ----------
    name : short identifier.
    length : length overall L_oa [m].
    beam : beam B [m].
    volume : displaced volume nabla [m^3].
    frontal_area : frontal projected wind area A_FW above the waterline [m^2].
    lateral_area : lateral projected wind area A_LW above the waterline [m^2].
    wind_centroid_x : s_L, longitudinal position of the lateral area's centroid, + forward of midship [m].
    wind_centroid_height : s_H, height of the lateral area's centroid above the waterline [m].
    metacentric_height : transverse GM [m], for wave roll moments (0: no roll).
    scale : geometric scale ratio lambda to the full-size ship (1:70 model: 70); named
        sea states are Froude-scaled by it (lengths / lambda, times and speeds / sqrt(lambda)).
    source : where the numbers come from.
    """

    name: str
    length: float
    beam: float
    volume: float
    frontal_area: float
    lateral_area: float
    wind_centroid_x: float = 0.0
    wind_centroid_height: float = 0.0
    metacentric_height: float = 0.0
    scale: float = 1.0
    source: str = ""

    def __post_init__(self):
        for field in ("length", "beam", "volume", "frontal_area", "lateral_area", "scale"):
            value = getattr(self, field)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ValueError(f"{self.name}: {field} must be a positive finite number, got {value!r}")
        for field in ("wind_centroid_x", "wind_centroid_height", "metacentric_height"):
            if not math.isfinite(getattr(self, field)):
                raise ValueError(f"{self.name}: {field} must be finite")

    @property
    def box_draft(self) -> float:
        """Draft of the box with the hull's L, B and volume [m] (the wave-load hull)."""
        return self.volume / (self.length * self.beam)
