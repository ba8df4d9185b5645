"""Parameters of the Son & Nomoto (1982) container ship, its steering machine and shaft.

Every number has its unit and source here, once.  Source of the ship data:
K. Son and K. Nomoto, "On the coupled motion of steering and rolling of a high
speed container ship", Naval Architect of Ocean Engineering 20:73-83 (1982),
as restated in ../shared/spec/container_ship.md (and in Fossen's MSS toolbox,
container.m, with its 2022 correction of the ``uP`` equation).

The hydrodynamic data are non-dimensional ("prime"): forces are divided by
``rho L^2 U^2 / 2``, moments by ``rho L^3 U^2 / 2``, masses by ``rho L^3 / 2``,
inertias by ``rho L^5 / 2``; velocities by ``U`` and rates by ``U / L``.  They
are written in the ship's own frame (x forward, y starboard, z down, NED); the
mapping onto MuJoCo's z-up frame is in :mod:`mjship.vessels.container.dynamics`.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass


def _check_finite(owner: str, obj, names) -> None:
    for name in names:
        value = getattr(obj, name)
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise ValueError(f"{owner}: parameter {name} must be a finite number, got {value!r}")


#: Spec "Actuators": a typical operating point is u = 7 m/s at n = 70 rpm (the approach shaft speed).
APPROACH_RPM = 70.0
#: The shaft's speed limit [rpm] (:class:`Shaft`, spec "Actuators").
SHAFT_MAX_RPM = 160.0
#: Default RK4 physics step [s] of its scenarios (issue 20's rule, :mod:`mjship.scenario.steps`): the
#: calm-water manoeuvres are within 8.5e-7 m of the converged run at 0.1 s, 3.3e-5 m off at 0.25 s;
#: benchmarks/README.md, "Default steps".
RK4_TIMESTEP = 0.1


@dataclass(frozen=True)
class ContainerParams:
    """Son & Nomoto (1982) high-speed container ship, prime (non-dimensional) data.

    Attributes
    ----------
    L : float
        Length between perpendiculars [m] (175 m).
    rho : float
        Water density [kg/m^3] (1025).
    g : float
        Gravity [m/s^2] (9.81).
    nabla : float
        Displacement volume [m^3] (21222).
    GM : float
        Metacentric height [m] (0.3).
    B, dF, dA, d, KM, KB : float
        Beam, draught fore/aft/mean, KM, KB [m] (25.40, 8.00, 9.00, 8.50, 10.39,
        4.6154): documentation of the hull; the model uses only GM and nabla.
    m, mx, my : float
        Prime mass and added masses in surge and sway [-].
    Ix, Iz, Jx, Jz : float
        Prime roll and yaw inertia and added inertia [-].
    alpha_y, lx, ly, xG : float
        Prime coupling lever arms of the added sway mass [-] (``m32 = -my ly``,
        ``m42 = my alpha_y``, ``K`` gets ``mx lx u r``); centre of gravity xG [-].
    Xuu ... Nrphiphi : float
        Prime hydrodynamic derivatives of the hull [-], named after their
        variables (e.g. ``Yvvr`` multiplies ``v^2 r``).
    AR : float
        Rudder area [m^2] (33.0376).
    Delta : float
        Rudder aspect ratio [-] (1.8219).
    D : float
        Propeller diameter [m] (6.533).
    t : float
        Thrust deduction factor [-] (0.175).
    kk, epsilon, xR, wp, tau, xp, cpv, cpr, gamma, cRr, cRrrr, cRrrv, cRX, aH, zR, xH : float
        Rudder-propeller interaction coefficients [-] (prime lengths ``xR``,
        ``xp``, ``zR``, ``xH``).
    fujii_a, fujii_b : float
        Fujii's rudder normal-force slope ``fujii_a Delta / (Delta + fujii_b)``
        [-] (6.13, 2.25; Son & Nomoto).
    kt0, kt1 : float
        Open-water thrust coefficient ``KT = kt0 + kt1 J`` [-] (0.527, -0.455).
    source : str
        Where the numbers come from.
    """

    L: float = 175.0
    rho: float = 1025.0
    g: float = 9.81
    nabla: float = 21222.0
    GM: float = 0.3
    B: float = 25.40
    dF: float = 8.00
    dA: float = 9.00
    d: float = 8.50
    KM: float = 10.39
    KB: float = 4.6154
    # masses and inertias (prime)
    m: float = 0.00792
    mx: float = 0.000238
    my: float = 0.007049
    Ix: float = 0.0000176
    Iz: float = 0.000456
    Jx: float = 0.0000034
    Jz: float = 0.000419
    alpha_y: float = 0.05
    lx: float = 0.0313
    ly: float = 0.0313
    xG: float = 0.0
    # surge
    Xuu: float = -0.0004226
    Xvr: float = -0.00311
    Xrr: float = 0.00020
    Xphiphi: float = -0.00020
    Xvv: float = -0.00386
    # roll
    Kv: float = 0.0003026
    Kr: float = -0.000063
    Kp: float = -0.0000075
    Kphi: float = -0.000021
    Kvvv: float = 0.002843
    Krrr: float = -0.0000462
    Kvvr: float = -0.000588
    Kvrr: float = 0.0010565
    Kvvphi: float = -0.0012012
    Kvphiphi: float = -0.0000793
    Krrphi: float = -0.000243
    Krphiphi: float = 0.00003569
    # sway
    Yv: float = -0.0116
    Yr: float = 0.00242
    Yp: float = 0.0
    Yphi: float = -0.000063
    Yvvv: float = -0.109
    Yrrr: float = 0.00177
    Yvvr: float = 0.0214
    Yvrr: float = -0.0405
    Yvvphi: float = 0.04605
    Yvphiphi: float = 0.00304
    Yrrphi: float = 0.009325
    Yrphiphi: float = -0.001368
    # yaw
    Nv: float = -0.0038545
    Nr: float = -0.00222
    Np: float = 0.000213
    Nphi: float = -0.0001424
    Nvvv: float = 0.001492
    Nrrr: float = -0.00229
    Nvvr: float = -0.0424
    Nvrr: float = 0.00156
    Nvvphi: float = -0.019058
    Nvphiphi: float = -0.0053766
    Nrrphi: float = -0.0038592
    Nrphiphi: float = 0.0024195
    # rudder and propeller
    AR: float = 33.0376
    Delta: float = 1.8219
    D: float = 6.533
    t: float = 0.175
    kk: float = 0.631
    epsilon: float = 0.921
    xR: float = -0.5
    wp: float = 0.184
    tau: float = 1.09
    xp: float = -0.526
    cpv: float = 0.0
    cpr: float = 0.0
    gamma: float = 0.088
    cRr: float = -0.156
    cRrrr: float = -0.275
    cRrrv: float = 1.96
    cRX: float = 0.71
    aH: float = 0.237
    zR: float = 0.033
    xH: float = -0.48
    fujii_a: float = 6.13
    fujii_b: float = 2.25
    kt0: float = 0.527
    kt1: float = -0.455
    source: str = "Son & Nomoto (1982) via ../shared/spec/container_ship.md (MSS container.m, 2022)"

    _POSITIVE = ("L", "rho", "g", "nabla", "m", "Ix", "Iz", "AR", "Delta", "D", "epsilon", "kk")

    def __post_init__(self) -> None:
        names = [f.name for f in dataclasses.fields(self) if f.name != "source"]
        _check_finite("container ship", self, names)
        for name in self._POSITIVE:
            if getattr(self, name) <= 0:
                raise ValueError(f"container ship: parameter {name} must be positive, got {getattr(self, name)!r}")
        if not 0 <= self.t < 1 or not 0 <= self.wp < 1:
            raise ValueError(
                f"container ship: thrust deduction t and wake wp must lie in [0, 1), "
                f"got t = {self.t!r}, wp = {self.wp!r}"
            )
        if self.GM <= 0:
            raise ValueError(f"container ship: parameter GM must be positive (a stable hull), got {self.GM!r}")

    # -- derived quantities ---------------------------------------------------
    @property
    def mass_matrix(self) -> tuple[float, float, float, float, float, float]:
        """``(m11, m22, m32, m42, m33, m44)`` of the prime mass matrix (spec "Data")."""
        return (
            self.m + self.mx,
            self.m + self.my,
            -self.my * self.ly,
            self.my * self.alpha_y,
            self.Ix + self.Jx,
            self.Iz + self.Jz,
        )

    @property
    def mass(self) -> float:
        """Rigid-body mass ``m rho L^3 / 2`` [kg] (= rho nabla to 0.5 %)."""
        return self.m * self.rho * self.L**3 / 2

    def scaled(self, factor: float) -> "ContainerParams":
        """Every hull and rudder derivative multiplied by ``factor`` (a model mismatch).

        Masses, geometry and the propeller are kept.
        """
        if not math.isfinite(factor) or factor <= 0:
            raise ValueError(f"scale factor must be a positive finite number, got {factor!r}")
        hydro = [f.name for f in dataclasses.fields(self) if f.name[0] in "XYKN" and f.name != "KM" and f.name != "KB"]
        return dataclasses.replace(
            self, **{n: getattr(self, n) * factor for n in hydro}, source=f"{self.source}; hull derivatives x{factor:g}"
        )


@dataclass(frozen=True)
class SteeringMachine:
    """Rudder servo: ``delta_dot = clamp((sat(delta_c) - delta) / T, -rate_max, rate_max)``.

    ``sat`` clamps the command to ``+-delta_max``.  With ``time_constant = 0``
    the servo is ideal: the rudder follows the (saturated) command at once; the
    rate must then be unlimited.

    Attributes
    ----------
    name : str
        Short identifier.
    delta_max : float
        Rudder angle limit [rad] (``inf``: none).
    rate_max : float
        Rudder rate limit [rad/s] (``inf``: none).
    time_constant : float
        Servo time constant T [s] (spec: 1 s); 0 for an ideal servo.
    source : str
        Where the numbers come from.
    """

    name: str
    delta_max: float
    rate_max: float
    time_constant: float = 1.0
    source: str = ""

    def __post_init__(self) -> None:
        for field in ("delta_max", "rate_max", "time_constant"):
            value = getattr(self, field)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or math.isnan(value):
                raise ValueError(f"steering machine {self.name}: {field} must be a number, got {value!r}")
        if not self.delta_max > 0 or not self.rate_max > 0:
            raise ValueError(
                f"steering machine {self.name}: delta_max and rate_max must be positive, "
                f"got {self.delta_max!r}, {self.rate_max!r}"
            )
        if not 0 <= self.time_constant < math.inf:
            raise ValueError(
                f"steering machine {self.name}: time_constant must be finite and >= 0, got {self.time_constant!r}"
            )
        if self.time_constant == 0 and math.isfinite(self.rate_max):
            raise ValueError(
                f"steering machine {self.name}: an ideal servo (time_constant = 0) "
                f"cannot have a finite rate limit ({self.rate_max!r} rad/s)"
            )

    @property
    def ideal(self) -> bool:
        return self.time_constant == 0

    def saturate(self, delta_c: float) -> float:
        """The command after the angle limit [rad]."""
        return min(max(delta_c, -self.delta_max), self.delta_max)

    def rate(self, delta: float, delta_c: float) -> float:
        """``delta_dot`` [rad/s] for rudder angle ``delta`` and command ``delta_c`` [rad]."""
        rate = (self.saturate(delta_c) - delta) / self.time_constant
        return min(max(rate, -self.rate_max), self.rate_max)


@dataclass(frozen=True)
class Shaft:
    """Propeller shaft: ``n_dot = 60 (sat(n_c) - n) / Tm`` [rpm/s] (spec "Actuators").

    ``Tm = tm_high / n`` [s] if ``n > n_switch`` else ``tm_low``, with ``n`` in rev/s
    inside ``Tm``; ``sat`` clamps the command to ``+-n_max``.

    Attributes
    ----------
    n_max : float
        Shaft speed limit [rpm] (160).
    tm_high : float
        ``Tm n`` above the switch [s rev/s] (5.65).
    tm_low : float
        ``Tm`` below the switch [s] (18.83).
    n_switch : float
        Switch speed [rev/s] (0.3).
    source : str
        Where the numbers come from.
    """

    n_max: float = SHAFT_MAX_RPM
    tm_high: float = 5.65
    tm_low: float = 18.83
    n_switch: float = 0.3
    source: str = "Son & Nomoto (1982) / MSS container.m, via the spec"

    def __post_init__(self) -> None:
        _check_finite("shaft", self, ("n_max", "tm_high", "tm_low", "n_switch"))
        for name in ("n_max", "tm_high", "tm_low", "n_switch"):
            if getattr(self, name) <= 0:
                raise ValueError(f"shaft: {name} must be positive, got {getattr(self, name)!r}")

    def saturate(self, n_c: float) -> float:
        """The command after the speed limit [rpm]."""
        return min(max(n_c, -self.n_max), self.n_max)

    def rate(self, n: float, n_c: float) -> float:
        """``n_dot`` [rpm/s] for shaft speed ``n`` and command ``n_c`` [rpm]."""
        n_rps = n / 60.0
        tm = self.tm_high / n_rps if n_rps > self.n_switch else self.tm_low
        # 60 (n_c - n) / Tm with n in rev/s is (n_c - n) / Tm with n in rpm.
        return (self.saturate(n_c) - n) / tm


def _deg(x: float) -> float:
    return math.radians(x)


#: Steering machines: MSS container.m (10 deg, 5 deg/s) and paper A eq. (3)
#: (35 deg and 2.3 or 4.6 deg/s; the 1 s time constant is the spec's).
STEERING_MACHINES: dict[str, SteeringMachine] = {
    s.name: s
    for s in (
        SteeringMachine("mss", _deg(10.0), _deg(5.0), 1.0, "MSS container.m"),
        SteeringMachine("paper_a_2.3", _deg(35.0), _deg(2.3), 1.0, "paper A eq. (3), slow"),
        SteeringMachine("paper_a_4.6", _deg(35.0), _deg(4.6), 1.0, "paper A eq. (3), fast"),
        SteeringMachine("imo_35", _deg(35.0), _deg(5.0), 1.0, "35 deg, 5 deg/s: a typical IMO-trial servo"),
        SteeringMachine("ideal", math.inf, math.inf, 0.0, "no limits (paper A Fig. 7)"),
    )
}


def steering_machine(name: str, **changes) -> SteeringMachine:
    """A named steering machine, with fields replaced by ``changes``."""
    try:
        base = STEERING_MACHINES[name]
    except KeyError:
        raise ValueError(f"unknown steering machine {name!r} (known: {', '.join(STEERING_MACHINES)})") from None
    return dataclasses.replace(base, **changes) if changes else base
