"""Scenario types for paper A: heading references, routes, the Tytus controller and LOS guidance.

Registered when :mod:`mjship.scenario.scenario` loads its plugins:

``[reference] type = "heading_cosine"``
    ``psi_o(t) = offset - amplitude cos(omega t)`` (paper A Fig. 7: 0.1 rad, 1 rad/s;
    degrees in the file).
``[reference] type = "route"``
    ``waypoints = [[x, y], ...]`` [m] for the guidance laws.
``[controller] type = "tytus"``
    ``form = "chain"`` (the ship default ``delta -> r -> psi``), ``"paper_canonical"``
    or ``"paper_physical"`` (the paper's equal-weight five-state loops, designed on
    the linear model ``design``).
``[controller] type = "los_tytus"``
    enclosure (paper A section 5), lookahead or integral LOS (``guidance = "ilos"``,
    :mod:`mjship.controllers.ilos`, optional wheel-over points) feeding the Tytus chain; ``k = "auto"``
    designs the chain gains from the steering machine (:mod:`mjship.controllers.tytus_design`).

Neither reference has a planar position: ``position(t)`` is NaN, so a run's
position-error summary is NaN; paper A's metrics are heading errors and
cross-track errors (:mod:`mjship.experiments.paper_a.report`).
"""

from __future__ import annotations

import math

import numpy as np

from mjship.controllers.los import EnclosureLOS, GuidanceError, GuidedAutopilot, LookaheadLOS, Route
from mjship.controllers.tytus import HarmonicSignal, paper_five_state, ship_chain
from mjship.core.references import HeadingReference, RouteReference
from mjship.core.schema import Field, ScenarioError, positive
from mjship.core.vessel import SimulationError
from mjship.scenario.types import Registered
from mjship.vessels.container.params import APPROACH_RPM
from mjship.vessels.linear import models as linear_models

#: Rudder sign when a vessel declares no ``yaw_sign``: paper A's b_r < 0 (positive
#: delta turns clockwise, r < 0), as on mjship's rudder ships.
DEFAULT_RUDDER_SIGN = -1.0
#: Son & Nomoto's operating point shaft speed [rpm] (spec "Actuators": u = 7 m/s, n = 70 rpm).
DEFAULT_SHAFT_RPM = APPROACH_RPM


def _build_heading_cosine(v: dict):
    return HeadingReference(
        offset=math.radians(v["offset_deg"]), amplitudes=[-math.radians(v["amplitude_deg"])], omegas=[v["omega"]]
    )


def _build_route(v: dict):
    w = v["waypoints"]
    if not isinstance(w, list) or any(not isinstance(p, list) or len(p) != 2 for p in w):
        raise ScenarioError("[reference].waypoints: expected a list of [x, y] pairs [m]")
    try:
        return RouteReference(w)
    except ValueError as err:
        raise ScenarioError(f"[reference].waypoints: {err}") from None


REFERENCES = {
    "heading_cosine": Registered(
        {
            "type": Field("str"),
            "amplitude_deg": Field("float", math.degrees(0.1), doc="[deg] (paper A Fig. 7: 0.1 rad)"),
            "offset_deg": Field("float", math.degrees(0.1), doc="[deg]"),
            "omega": positive("[rad/s] (paper A Fig. 7: 1; time-scaled: e.g. 0.05)", 1.0),
        },
        _build_heading_cosine,
        "paper A Fig. 7 heading psi_o = offset - amplitude cos(omega t)",
    ),
    "route": Registered(
        {
            "type": Field("str"),
            "waypoints": Field("any", doc="[[x, y], ...] [m]"),
        },
        _build_route,
        "waypoint route for LOS guidance",
    ),
}


def _plant_frame_model(design: str, plant):
    """``(A, b)`` of the design model in the plant's frame (the plant's own if it is linear)."""
    A, b = linear_models.MODELS[design]
    dyn = plant.dynamics
    if getattr(dyn, "A", None) is not None and getattr(dyn, "model", None) == design:
        return dyn.A, dyn.b
    try:
        from mjship.vessels.container.dynamics import linear_model_in_mjship_frame
    except ImportError:  # pragma: no cover - no rudder ships installed
        return A, b
    return linear_model_in_mjship_frame(A, b)


def _extra_command(c: dict, dyn) -> list[float]:
    extra = []
    for name in dyn.actuators[1:]:
        if name != "shaft":
            raise ScenarioError(f"[controller]: the Tytus autopilot commands the rudder; cannot drive {name!r}")
        extra.append(c["shaft_rpm"])
    return extra


def _tytus(c: dict, ctx: dict):
    plant = ctx["plant"]
    dyn = plant.dynamics
    if not dyn.actuators or dyn.actuators[0] != "rudder":
        raise ScenarioError(f"[controller].type: tytus steers a rudder; this vessel's actuators are {dyn.actuators}")
    design = None
    k, lam = c["k"], c["lam"]
    sign = (
        c["rudder_sign"]
        if c["rudder_sign"] is not None
        else (DEFAULT_RUDDER_SIGN if dyn.yaw_sign is None else dyn.yaw_sign)
    )
    if k == "auto":
        if c["form"] != "chain":
            raise ScenarioError('[controller].k: "auto" designs the chain form only')
        design = _auto_design(c, ctx, sign)
        k, lam = design.k, (design.lam if lam is None else lam)
    lam = 1.0 if lam is None else lam
    common = {"k": float(k), "period": ctx["period"], "state_names": dyn.state_names}
    try:
        if c["form"] == "chain":
            ctrl = ship_chain(
                lam=lam, rudder_sign=sign, roll_weight=c["roll_weight"], extra_command=_extra_command(c, dyn), **common
            )
            ctrl.design = design
            return ctrl
        A, b = _plant_frame_model(c["design"], plant)
        if len(dyn.actuators) > 1:
            raise ScenarioError("[controller].form: the five-state forms are for the linear plants")
        return paper_five_state(A, b, physical=c["form"] == "paper_physical", **common)
    except ValueError as err:
        raise ScenarioError(f"[controller]: {err}") from None


def _auto_design(c: dict, ctx: dict, sign: float):
    """``k = "auto"``: the limit-aware design (:mod:`mjship.controllers.tytus_design`) for this plant and reference."""
    from mjship.vessels.container.control_design import auto_chain_design

    plant, ref = ctx["plant"], ctx["reference"]
    dyn = plant.dynamics
    steering = dyn.steering
    if steering is None or not math.isfinite(steering.rate_max):
        raise ScenarioError('[controller].k: "auto" needs a steering machine with a finite rudder rate limit')
    kw = {}
    if isinstance(ref, HarmonicSignal) and len(ref.omegas):
        kw.update(bandwidth=float(np.max(ref.omegas)), amplitude=float(np.max(np.abs(ref.phasors))))
    elif c.get("distance") is not None:
        kw.update(distance=c["distance"])
    else:
        raise ScenarioError('[controller].k: "auto" needs a harmonic heading reference or LOS guidance')
    try:
        return auto_chain_design(
            dyn, period=ctx["period"], n_rpm=getattr(plant, "shaft_rpm", None) or c["shaft_rpm"], rudder_sign=sign, **kw
        )
    except ValueError as err:
        raise ScenarioError(f"[controller].k: {err}") from None


def _gain_ok(v) -> bool:
    return v == "auto" or (isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) and v > 0)


TYTUS_FIELDS = {
    "type": Field("str"),
    "form": Field("str", "chain", choices=("chain", "paper_canonical", "paper_physical")),
    "k": Field(
        "any",
        1000.0,
        _gain_ok,
        'must be a positive number or "auto"',
        doc='high gain k (paper A: 1000); "auto": limit-aware design from the steering machine',
    ),
    "lam": Field(
        "float",
        None,
        lambda v: v > 0,
        "must be positive",
        doc='weight of the heading error in the chain (default 1; with k = "auto" the design\'s)',
    ),
    "rudder_sign": Field(
        "float",
        None,
        lambda v: v in (-1.0, 1.0),
        "must be +1 or -1",
        doc="sign of the rudder's high-frequency yaw-rate gain (default: the vessel's yaw_sign)",
    ),
    "roll_weight": Field("float", 0.0, doc="weight of the p_o = 0 roll-rate term (0: none)"),
    "design": Field("str", "A1", choices=tuple(linear_models.MODELS), doc="model of the five-state forms"),
    "shaft_rpm": positive("constant shaft-speed command [rpm] for ships with a propeller", DEFAULT_SHAFT_RPM),
}


class ScenarioGuidedAutopilot(GuidedAutopilot):
    """:class:`GuidedAutopilot` whose guidance failure ends a run as a :class:`SimulationError`."""

    def __call__(self, t, state, reference=None):
        try:
            return super().__call__(t, state, reference)
        except GuidanceError as err:
            raise SimulationError(f"guidance failed at t = {t:.6g} s: {err}") from None


def _los_tytus(c: dict, ctx: dict):
    route = ctx["reference"]
    if not isinstance(route, Route):
        raise ScenarioError('[reference].type: los_tytus needs a [reference] of type "route"')
    if c["guidance"] != "ilos" and (c["wheel_over"] != "none" or c["sigma"] is not None):
        key = "wheel_over" if c["wheel_over"] != "none" else "sigma"
        raise ScenarioError(f'[controller].{key}: only for guidance = "ilos" (this one is {c["guidance"]!r})')
    values = {**{key: c[key] for key in TYTUS_FIELDS if key in c}, "form": "chain", "distance": c["distance"]}
    autopilot = _tytus(values, ctx)
    try:
        if c["guidance"] == "enclosure":
            guidance = EnclosureLOS(
                route, radius=c["distance"], outside=c["outside"], switch_distance=c["switch_distance"]
            )
        elif c["guidance"] == "ilos":
            guidance = _ilos(c, ctx, route)
        else:
            guidance = LookaheadLOS(route, lookahead=c["distance"], switch_distance=c["switch_distance"])
        return ScenarioGuidedAutopilot(
            guidance, autopilot, state_names=ctx["plant"].dynamics.state_names, name=f"{c['guidance']}-LOS + tytus"
        )
    except ValueError as err:
        raise ScenarioError(f"[controller]: {err}") from None


def _ilos(c: dict, ctx: dict, route):
    """Integral LOS (:mod:`mjship.controllers.ilos`) with optional wheel-over points from the ship's turning data."""
    from mjship.controllers.ilos import IntegralLOS
    from mjship.vessels.container.control_design import wheel_over_distances

    plant = ctx["plant"]
    dyn = plant.dynamics
    n_rpm = getattr(plant, "shaft_rpm", None) or (c["shaft_rpm"] if "shaft" in dyn.actuators else None)
    speed = dyn.steady_speed(n_rpm) if n_rpm is not None else getattr(dyn, "speed", None)
    sigma = c["sigma"] if c["sigma"] is not None else (speed / 4.0 if speed else 1.0)
    distances = None
    if c["wheel_over"] == "auto":
        steering = dyn.steering
        if steering is None or not hasattr(dyn, "rhs"):
            raise ScenarioError('[controller].wheel_over: "auto" needs a rudder ship\'s turning data')
        rudder = math.radians(min(c["turn_rudder_deg"], math.degrees(steering.delta_max)))
        try:
            distances = wheel_over_distances(dyn, route, rudder=rudder, n_rpm=n_rpm)
        except ValueError as err:
            raise ScenarioError(f"[controller].wheel_over: {err}") from None
    return IntegralLOS(
        route,
        lookahead=c["distance"],
        sigma=sigma if c["guidance"] == "ilos" else 0.0,
        period=ctx["period"],
        switch_distance=c["switch_distance"],
        switch_distances=distances,
    )


CONTROLLERS = {
    "tytus": Registered(TYTUS_FIELDS, _tytus, "paper A's Tytus high-gain heading autopilot", needs_reference=True),
    "los_tytus": Registered(
        {
            **{key: f for key, f in TYTUS_FIELDS.items() if key not in ("form", "design")},
            "guidance": Field("str", "enclosure", choices=("enclosure", "lookahead", "ilos")),
            "sigma": Field(
                "float",
                None,
                lambda v: v >= 0,
                "must be non-negative",
                doc="ILOS integral gain sigma [m/s] (default U/4: the linearised loop critically damped)",
            ),
            "wheel_over": Field(
                "str",
                "none",
                choices=("none", "auto"),
                doc="ilos: switch legs at the wheel-over point from the ship's turning circle",
            ),
            "turn_rudder_deg": positive("rudder of the turning data for the wheel-over points [deg]", 35.0),
            "distance": positive("enclosure radius d or lookahead Delta [m]", 1000.0),
            "outside": Field(
                "str",
                "perpendicular",
                choices=("error", "perpendicular"),
                doc="farther than d from the path: raise, or head straight for it",
            ),
            "switch_distance": Field(
                "float",
                0.0,
                lambda v: v >= 0,
                "must be non-negative",
                doc="switch legs this far before the waypoint [m]",
            ),
        },
        _los_tytus,
        "LOS guidance -> psi_o -> Tytus chain",
    ),
}
