"""Scenario-file types ``current``, ``wind`` and ``waves`` for ``[[disturbance]]`` tables.

Angles are in degrees in the file (``direction_deg``: the direction the water,
air or waves move *towards*, world frame, from x towards y) and radians
inside.  The hull (areas, dimensions, model scale) defaults to the scenario's
vessel (``[vessel].model``) and can be named with ``hull``.  ``sea_state``
(a WMO name, see :mod:`mjship.environment.seastate`) sets the waves' Hs and
Tp, or the wind's speed, Froude-scaled to the hull's model scale; explicit
``hs``/``tp``/``speed`` keys override it.

Example::

    [[disturbance]]
    type = "current"
    speed = 0.02
    direction_deg = 90.0

    [[disturbance]]
    type = "wind"
    sea_state = "moderate"
    direction_deg = 45.0
    gusts = "harris"

    [[disturbance]]
    type = "waves"
    sea_state = "moderate"
    direction_deg = 45.0
"""

from __future__ import annotations

import math

from mjship import vessels
from mjship.controllers.heading_hold import HeadingHold
from mjship.core.schema import Field, ScenarioError, angle_deg
from mjship.environment.current import Current
from mjship.environment.hull import HullGeometry, VesselFrame
from mjship.environment.seastate import WMO_SEA_STATES, sea_state
from mjship.environment.waves import WAVE_SPECTRA, Waves
from mjship.environment.wind import BlendermannCoefficients, ProjectedAreaCoefficients, Wind
from mjship.scenario.types import Registered

#: The hull geometries a ``[disturbance].hull`` may name: those of the registered vessels.
HULLS: dict[str, HullGeometry] = {
    hull.name: hull for hull in (vessels.get(name).hull for name in vessels.names()) if hull is not None
}

COEFFICIENT_SETS = ("projected_area", "blendermann")


def _nonnegative(doc: str, default=0.0) -> Field:
    return Field("float", default, lambda v: v >= 0, "must be non-negative", doc=doc)


def _positive(doc: str, default) -> Field:
    return Field("float", default, lambda v: v > 0, "must be positive", doc=doc)


def _hull(values: dict, ctx: dict):
    name = values["hull"]
    if name is None:
        vessel = ctx.get("vessel_type")
        hull = None if vessel is None else vessel.hull
        if hull is None:
            raise ScenarioError(
                f"[disturbance].hull: no default hull for vessel {ctx.get('vessel_model')!r}; "
                f"name one of {', '.join(HULLS)}"
            )
        return hull
    return HULLS[name]


def _frame(ctx: dict) -> VesselFrame:
    try:
        return VesselFrame.of(ctx["plant"].dynamics)
    except ValueError as err:
        raise ScenarioError(f"[disturbance]: {err}") from None


def _sea(values: dict, hull):
    if values["sea_state"] is None:
        return None
    return sea_state(values["sea_state"], scale=hull.scale)


def _build_current(values: dict, ctx: dict):
    try:
        current = Current(
            speed=values["speed"],
            direction=math.radians(values["direction_deg"]),
            speed_std=values["speed_std"],
            direction_std=math.radians(values["direction_std_deg"]),
            time_constant=values["time_constant"],
            sample_period=values["sample_period"],
        )
    except ValueError as err:
        raise ScenarioError(f"[disturbance] current: {err}") from None
    if not ctx["plant"].dynamics.supports_current:
        raise ScenarioError(
            f"[disturbance] current: the vessel model {ctx.get('vessel_model')!r} does not support currents"
        )
    return current


def _build_wind(values: dict, ctx: dict):
    hull = _hull(values, ctx)
    sea = _sea(values, hull)
    speed = values["speed"] if values["speed"] is not None else (sea.wind_speed if sea else None)
    if speed is None:
        raise ScenarioError("[disturbance].speed: missing (give speed or sea_state)")
    vessel = ctx.get("vessel_type")
    kind = values["coefficients"] or ("projected_area" if vessel is None else vessel.wind_coefficients)
    if kind == "blendermann":
        coefficients = BlendermannCoefficients(hull)
    else:
        coefficients = ProjectedAreaCoefficients(hull, cx=values["cx"], cy=values["cy"], cn=values["cn"])
    if len(values["gust_band"]) != 2:
        raise ScenarioError("[disturbance].gust_band: expected [lo, hi] in Hz")
    gusts = None if values["gusts"] == "none" else values["gusts"]
    try:
        return Wind(
            speed=speed,
            direction=math.radians(values["direction_deg"]),
            coefficients=coefficients,
            gusts=gusts,
            gust_band=tuple(values["gust_band"]),
            n_gusts=values["n_gusts"],
            height=values["height"],
            frame=_frame(ctx),
            subtract_still_air=values["subtract_still_air"],
        )
    except ValueError as err:
        raise ScenarioError(f"[disturbance] wind: {err}") from None


def _build_waves(values: dict, ctx: dict):
    hull = _hull(values, ctx)
    sea = _sea(values, hull)
    hs = values["hs"] if values["hs"] is not None else (sea.hs if sea else None)
    tp = values["tp"] if values["tp"] is not None else (sea.tp if sea else None)
    if hs is None or tp is None:
        raise ScenarioError(f"[disturbance].{'hs' if hs is None else 'tp'}: missing (give hs and tp, or sea_state)")
    try:
        return Waves(
            hs=hs,
            tp=tp,
            direction=math.radians(values["direction_deg"]),
            hull=hull,
            spectrum=values["spectrum"],
            gamma=values["gamma"],
            n_components=values["n_components"],
            drift_coefficient=values["drift_coefficient"],
            frame=_frame(ctx),
        )
    except ValueError as err:
        raise ScenarioError(f"[disturbance] waves: {err}") from None


def _one_sea_source(*explicit: str):
    """``check`` of a table that takes ``sea_state`` or explicit values: not both (neither would say which wins)."""

    def check(values: dict, where: str) -> None:
        given = [key for key in explicit if values[key] is not None]
        if values["sea_state"] is not None and given:
            raise ScenarioError(
                f"{where}: give sea_state = {values['sea_state']!r} or {' and '.join(explicit)}, not both "
                f"(sea_state sets {', '.join(explicit)}; remove {' and '.join(given)} or sea_state)"
            )

    return check


_HULL = Field("str", None, choices=tuple(HULLS), doc="hull geometry (default: the vessel's)")
_SEA_STATE = Field("str", None, choices=tuple(WMO_SEA_STATES), doc="WMO sea state, Froude-scaled to the hull")

DISTURBANCES = {
    "current": Registered(
        {
            "type": Field("str"),
            "speed": _nonnegative("mean speed [m/s]"),
            "direction_deg": angle_deg("direction the water moves towards [deg]"),
            "speed_std": _nonnegative("Gauss-Markov standard deviation of the speed [m/s]"),
            "direction_std_deg": _nonnegative("Gauss-Markov standard deviation of the direction [deg]"),
            "time_constant": _positive("Gauss-Markov time constant [s]", 300.0),
            "sample_period": _positive("grid step of the sampled process [s]", 1.0),
        },
        _build_current,
        "ocean current (relative velocity), constant or Gauss-Markov",
    ),
    "wind": Registered(
        {
            "type": Field("str"),
            "speed": Field("float", None, lambda v: v >= 0, "must be non-negative", doc="mean wind speed [m/s]"),
            "sea_state": _SEA_STATE,
            "direction_deg": angle_deg("direction the air moves towards [deg]"),
            "gusts": Field("str", "none", choices=("none", "harris", "norsok")),
            "gust_band": Field("floats", [1e-3, 0.5], doc="[lo, hi] frequency band of the gusts [Hz]"),
            "n_gusts": Field("int", 200, lambda v: v >= 1, "must be at least 1"),
            "height": _positive("height of the NORSOK spectrum [m]", 10.0),
            "coefficients": Field("str", None, choices=COEFFICIENT_SETS, doc="default: the vessel's"),
            "cx": _nonnegative("projected-area c_x", 0.70),
            "cy": _nonnegative("projected-area c_y", 0.80),
            "cn": Field("float", 0.10, doc="projected-area c_n"),
            "hull": _HULL,
            "subtract_still_air": Field("bool", True, doc="no wind, no load (still-air drag is in the hull model)"),
        },
        _build_wind,
        "mean wind plus gusts, loads from the relative wind",
        check=_one_sea_source("speed"),
    ),
    "waves": Registered(
        {
            "type": Field("str"),
            "hs": Field("float", None, lambda v: v >= 0, "must be non-negative", doc="significant wave height [m]"),
            "tp": Field("float", None, lambda v: v > 0, "must be positive", doc="peak period [s]"),
            "sea_state": _SEA_STATE,
            "direction_deg": angle_deg("direction the waves travel towards [deg]"),
            "spectrum": Field("str", "jonswap", choices=WAVE_SPECTRA),
            "gamma": Field("float", 3.3, lambda v: v >= 1, "must be >= 1", doc="JONSWAP peak enhancement"),
            "n_components": Field("int", 100, lambda v: v >= 1, "must be at least 1"),
            "drift_coefficient": Field(
                "float",
                0.0,
                lambda v: 0 <= v <= 1,
                "must lie in [0, 1]",
                doc="mean drift force coefficient C_d (0: off)",
            ),
            "hull": _HULL,
        },
        _build_waves,
        "irregular long-crested waves: first-order Froude-Krylov loads, optional drift",
        check=_one_sea_source("hs", "tp"),
    ),
}


# ------------------------------------------------------------- course keeping
def _build_heading_hold(c: dict, ctx: dict):
    dyn = ctx["plant"].dynamics
    names = dyn.state_names
    if "psi" not in names or "r" not in names or dyn.yaw_sign is None:
        raise ScenarioError("[controller] heading_hold: needs a rudder ship (a vessel with a rudder and a yaw_sign)")
    hold = []
    if "shaft" in dyn.actuators:
        hold = [c["n_rpm"] if c["n_rpm"] is not None else ctx["plant"].shaft_rpm]
    try:
        return HeadingHold(
            heading=math.radians(c["heading_deg"]),
            kp=c["kp"],
            kd=c["kd"],
            heading_index=names.index("psi"),
            yaw_rate_index=names.index("r"),
            yaw_sign=dyn.yaw_sign,
            hold=hold,
            period=ctx["period"],
        )
    except ValueError as err:
        raise ScenarioError(f"[controller]: {err}") from None


CONTROLLERS = {
    "heading_hold": Registered(
        {
            "type": Field("str"),
            "heading_deg": angle_deg("set heading [deg]"),
            "kp": _positive("rudder per heading error [rad/rad]", 3.0),
            "kd": _nonnegative("rudder per yaw rate [s]", 60.0),
            "n_rpm": Field(
                "float", None, lambda v: v > 0, "must be positive", doc="shaft command [rpm] (default: [vessel].n_rpm)"
            ),
        },
        _build_heading_hold,
        "PD heading autopilot of a rudder ship (course keeping)",
    ),
}
