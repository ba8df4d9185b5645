"""Parameter sets of the 3-DOF underactuated surface vessel (paper B, eq. 1).

Every number has its unit and source here, once. The rest of the package reads
them from these frozen dataclasses.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass


@dataclass(frozen=True)
class PlanarShipParams:
    """Surge-sway-yaw model ``M nu_dot + C(nu) nu + D(nu) nu = tau``.

    ``M = diag(m11, m22, m33)`` holds rigid-body plus added mass; ``C(nu) nu =
    [-m22 v r, m11 u r, (m22 - m11) u v]`` is the Coriolis-centripetal term of
    that total mass (paper B eq. 1); ``D(nu) nu = [d11 u, d22 v, d33 r] +
    [d11q |u| u, d22q |v| v, d33q |r| r]`` is linear plus optional quadratic
    damping.

    Attributes
    ----------
    name : str
        Short identifier of the set.
    m11, m22 : float
        Total (rigid + added) mass in surge and sway [kg].
    m33 : float
        Total yaw inertia about the centre of gravity [kg m^2].
    d11, d22 : float
        Linear damping in surge and sway [kg/s].
    d33 : float
        Linear yaw damping [kg m^2/s].
    d11q, d22q : float
        Quadratic damping in surge and sway [kg/m]; zero in both papers.
    d33q : float
        Quadratic yaw damping [kg m^2]; zero in both papers.
    source : str
        Where the numbers come from.
    """

    name: str
    m11: float
    m22: float
    m33: float
    d11: float
    d22: float
    d33: float
    d11q: float = 0.0
    d22q: float = 0.0
    d33q: float = 0.0
    source: str = ""

    _POSITIVE = ("m11", "m22", "m33")
    _NONNEGATIVE = ("d11", "d22", "d33", "d11q", "d22q", "d33q")

    def __post_init__(self) -> None:
        for field in self._POSITIVE + self._NONNEGATIVE:
            value = getattr(self, field)
            if not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ValueError(f"{self.name}: parameter {field} must be a finite number, got {value!r}")
            if field in self._POSITIVE and value <= 0:
                raise ValueError(f"{self.name}: parameter {field} must be positive, got {value!r}")
            if field in self._NONNEGATIVE and value < 0:
                raise ValueError(f"{self.name}: parameter {field} must be non-negative, got {value!r}")

    @property
    def hydro_fields(self) -> tuple[str, ...]:
        """Names of the hydrodynamic coefficients (what a mismatch perturbs)."""
        return ("m11", "m22", "m33", "d11", "d22", "d33", "d11q", "d22q", "d33q")

    def scaled(self, factor: float) -> "PlanarShipParams":
        """Every hydrodynamic coefficient multiplied by ``factor`` (paper B 4.3 uses 1.15).

        The rigid body, its size and actuator limits live in the MJCF and stay as they are.
        """
        if not math.isfinite(factor) or factor <= 0:
            raise ValueError(f"scale factor must be a positive finite number, got {factor!r}")
        changes = {f: getattr(self, f) * factor for f in self.hydro_fields}
        return dataclasses.replace(
            self, name=f"{self.name}*{factor:g}", **changes, source=f"{self.source}; all hydrodynamic terms x{factor:g}"
        )

    def as_dict(self) -> dict:
        return dataclasses.asdict(self)


#: Paper B section 4 (as printed): m11=19 kg, m22=35.2 kg, m33=4.2 kg m^2,
#: d11=4 kg/s, d22=1 kg/s, d33=10 kg m^2/s.  The rigid body (L = 1.19 m,
#: 17.6 kg) and the limits |Tu| <= 1 N, |Tr| <= 1 N m are in
#: models_xml/cybership/cybership.xml.
PAPER_B = PlanarShipParams(
    name="paper_b",
    m11=19.0,
    m22=35.2,
    m33=4.2,
    d11=4.0,
    d22=1.0,
    d33=10.0,
    source="paper B, section 4 (CyberShip-type model ship, Lefeber et al. 2003 as printed)",
)

#: Lefeber, Pettersen & Nijmeijer (2003): same masses, d22 = 10 kg/s, d33 = 1 kg m^2/s.
LEFEBER = dataclasses.replace(
    PAPER_B, name="lefeber", d22=10.0, d33=1.0, source="Lefeber, Pettersen, Nijmeijer, IEEE TCST 11(1), 2003"
)

PARAMETER_SETS: dict[str, PlanarShipParams] = {p.name: p for p in (PAPER_B, LEFEBER)}
#: The set a scenario's ``[vessel].params`` defaults to, and the shipped MJCF's plugin config declares.
DEFAULT_SET = PAPER_B.name
#: Default RK4 physics step [s] of its scenarios (issue 20's rule, :mod:`mjship.scenario.steps`): the
#: calm-water eight and the open-loop turn are within 2.4e-10 and 7.2e-9 m of the converged run at the
#: whole control period (0.1 s); benchmarks/README.md, "Default steps".
RK4_TIMESTEP = 0.1


def parameter_set(name: str, *, scale: float = 1.0) -> PlanarShipParams:
    """Look up a named parameter set, optionally with every coefficient scaled."""
    try:
        params = PARAMETER_SETS[name]
    except KeyError:
        raise ValueError(f"unknown parameter set {name!r} (known: {', '.join(PARAMETER_SETS)})") from None
    return params if scale == 1.0 else params.scaled(scale)
