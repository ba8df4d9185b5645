"""Scenario types of the rudder ships (a plugin of :mod:`mjship.scenario`).

Vessels
    ``container``  Son & Nomoto container ship::

        [vessel]
        model = "container"
        steering = "imo_35"        # mss | paper_a_2.3 | paper_a_4.6 | imo_35 | ideal
        rudder_max_deg = 35.0      # optional overrides of the steering machine
        rudder_rate_deg_s = 2.3
        rudder_time_constant = 1.0 # s; 0 = ideal servo
        n_rpm = 70.0               # approach shaft speed [rpm]
        scale = 1.0                # all hull derivatives x scale (model mismatch)

    ``linear``  paper A's A1/A2 at constant speed: ``system = "A1"``, ``speed = 12.5``,
    and the same steering keys.

    ``[initial]``: ``x, y`` [m], ``psi_deg, phi_deg`` [deg], ``u, v`` [m/s],
    ``p_deg_s, r_deg_s`` [deg/s], ``delta_deg`` [deg], ``n_rpm`` [rpm].  A missing
    ``u`` is the steady ahead speed at the shaft speed (container) or the model's
    speed (linear); a missing ``n_rpm`` is ``[vessel].n_rpm``.

Controllers
    ``rudder_step`` (turning circle): ``rudder_deg``, ``at`` [s], ``n_rpm``.
    ``zigzag``: ``rudder_deg``, ``heading_deg``, ``first`` ("positive" or "negative"
    rudder first), ``at`` [s], ``n_rpm``.

A run whose controller is a manoeuvre gets its metrics (:mod:`mjship.manoeuvres`)
as ``summary.json``'s ``manoeuvre`` section and from ``mjship manoeuvre``.
"""

from __future__ import annotations

import math

import numpy as np

from controllers.manoeuvre import RudderStep, ZigZag
from mjship import manoeuvres, scenario
from mjship.container import ContainerShip, LinearShip
from mjship.container_params import STEERING_MACHINES, ContainerParams, steering_machine
from mjship.container_plant import RudderPlant
from mjship.schema import Field, ScenarioError, positive

#: Spec "Actuators": a typical operating point is u = 7 m/s at n = 70 rpm.
APPROACH_RPM = 70.0
#: The shaft's speed limit [rpm] (:class:`mjship.container_params.Shaft`, spec "Actuators").
SHAFT_MAX_RPM = 160.0

_STEERING_FIELDS = {
    "steering": Field("str", "mss", choices=tuple(STEERING_MACHINES), doc="steering machine preset"),
    "rudder_max_deg": Field("float", None, lambda v: 0 < v <= 90, "must be in (0, 90] deg",
                            doc="rudder angle limit [deg] (overrides the preset)"),
    "rudder_rate_deg_s": Field("float", None, lambda v: v > 0, "must be positive [deg/s]",
                               doc="rudder rate limit [deg/s] (overrides the preset)"),
    "rudder_time_constant": Field("float", None, lambda v: v >= 0, "must not be negative [s]",
                                  doc="servo time constant [s], 0 = ideal"),
}


def _steering(section: dict):
    changes = {}
    if section["rudder_max_deg"] is not None:
        changes["delta_max"] = math.radians(section["rudder_max_deg"])
    if section["rudder_rate_deg_s"] is not None:
        changes["rate_max"] = math.radians(section["rudder_rate_deg_s"])
    if section["rudder_time_constant"] is not None:
        changes["time_constant"] = section["rudder_time_constant"]
    try:
        return steering_machine(section["steering"], **changes)
    except ValueError as err:
        raise ScenarioError(f"[vessel]: {err}") from None


def _build_container(section: dict, timestep: float):
    params = ContainerParams()
    if section["scale"] != 1.0:
        params = params.scaled(section["scale"])
    dynamics = ContainerShip(params, steering=_steering(section))
    return RudderPlant(dynamics, timestep=timestep, shaft_rpm=section["n_rpm"]), params


def _build_linear(section: dict, timestep: float):
    dynamics = LinearShip(section["system"], steering=_steering(section), speed=section["speed"])
    return RudderPlant(dynamics, timestep=timestep), dynamics


def _initial(values: dict, reference) -> tuple[np.ndarray, np.ndarray]:
    q0 = np.array([values["x"], values["y"], math.radians(values["psi_deg"]), math.radians(values["phi_deg"])])
    nan = math.nan
    u = values.get("u")
    nu0 = [nan if u is None else u, values.get("v", 0.0), math.radians(values["p_deg_s"]),
           math.radians(values["r_deg_s"]), math.radians(values["delta_deg"])]
    if "n_rpm" in values:
        nu0.append(nan if values["n_rpm"] is None else values["n_rpm"])
    return q0, np.array(nu0)


_COMMON_INITIAL = {
    "x": Field("float", 0.0, doc="[m]"), "y": Field("float", 0.0, doc="[m]"),
    "psi_deg": Field("float", 0.0, doc="heading [deg]"), "phi_deg": Field("float", 0.0, doc="roll [deg]"),
    "v": Field("float", 0.0, doc="sway [m/s]"),
    "p_deg_s": Field("float", 0.0, doc="roll rate [deg/s]"), "r_deg_s": Field("float", 0.0, doc="yaw rate [deg/s]"),
    "delta_deg": Field("float", 0.0, doc="rudder angle [deg]"),
}

scenario.VESSELS["container"] = scenario.VesselType(
    fields={"model": Field("str"), **_STEERING_FIELDS,
            "n_rpm": Field("float", APPROACH_RPM, lambda v: 0 < v <= SHAFT_MAX_RPM,
                           f"must be in (0, {SHAFT_MAX_RPM:g}] rpm (the shaft limit)", doc="approach shaft speed [rpm]"),
            "scale": positive("multiply every hull derivative (model mismatch)", 1.0)},
    initial_fields={**_COMMON_INITIAL,
                    "u": Field("float", None, lambda v: v > 0, "must be positive", doc="surge [m/s]; default steady"),
                    "n_rpm": Field("float", None, lambda v: v > 0, "must be positive", doc="shaft speed [rpm]")},
    build=_build_container, initial=_initial)

scenario.VESSELS["linear"] = scenario.VesselType(
    fields={"model": Field("str"), **_STEERING_FIELDS,
            "system": Field("str", "A1", choices=("A1", "A2"), doc="paper A eq. (1) or (2)"),
            "speed": positive("forward speed [m/s] (paper A: 12.5)", LinearShip.PAPER_A_SPEED)},
    initial_fields=dict(_COMMON_INITIAL), build=_build_linear, initial=_initial)


# ------------------------------------------------------------- controllers
def _hold(c: dict, ctx: dict) -> list[float]:
    """The commands after the rudder's: the shaft speed, where the plant has a shaft."""
    plant = ctx["plant"]
    if not isinstance(plant, RudderPlant):
        raise ScenarioError("[controller]: a rudder manoeuvre needs a rudder ship ([vessel].model container or linear)")
    if "shaft" not in plant.dynamics.actuators:
        return []
    return [c["n_rpm"] if c["n_rpm"] is not None else plant.shaft_rpm]


def _build_rudder_step(c: dict, ctx: dict):
    try:
        return RudderStep(rudder=math.radians(c["rudder_deg"]), at=c["at"], hold=_hold(c, ctx), period=ctx["period"])
    except ValueError as err:
        raise ScenarioError(f"[controller]: {err}") from None


def _build_zigzag(c: dict, ctx: dict):
    plant = ctx["plant"]
    hold = _hold(c, ctx)
    try:
        return ZigZag(rudder=math.radians(c["rudder_deg"]), heading=math.radians(c["heading_deg"]),
                      heading_index=plant.dynamics.state_names.index("psi"), yaw_sign=plant.dynamics.yaw_sign,
                      first=1 if c["first"] == "positive" else -1, at=c["at"], hold=hold, period=ctx["period"])
    except ValueError as err:
        raise ScenarioError(f"[controller]: {err}") from None


_N_FIELD = Field("float", None, lambda v: v > 0, "must be positive", doc="shaft command [rpm] (default: [vessel].n_rpm)")
_AT_FIELD = Field("float", 0.0, lambda v: v >= 0, "must be >= 0", doc="execute time [s]")

scenario.CONTROLLERS["rudder_step"] = scenario.Registered({
    "type": Field("str"),
    "rudder_deg": Field("float", 35.0, lambda v: 0 < abs(v) <= 90, "must be non-zero, at most 90 deg in size",
                        doc="rudder after the execute [deg]; > 0 turns to starboard"),
    "at": _AT_FIELD, "n_rpm": _N_FIELD,
}, _build_rudder_step, "rudder step (turning circle)")

scenario.CONTROLLERS["zigzag"] = scenario.Registered({
    "type": Field("str"),
    "rudder_deg": Field("float", 10.0, lambda v: 0 < v <= 90, "must lie in (0, 90]", doc="rudder angle [deg]"),
    "heading_deg": Field("float", 10.0, lambda v: 0 < v < 180, "must lie in (0, 180)", doc="reversal heading change [deg]"),
    "first": Field("str", "positive", choices=("positive", "negative"), doc="sign of the first rudder"),
    "at": _AT_FIELD, "n_rpm": _N_FIELD,
}, _build_zigzag, "zig-zag manoeuvre (10/10, 20/20, ...)")


# ------------------------------------------------------------------ metrics
def manoeuvre_metrics(setup, log) -> dict | None:
    """The manoeuvre metrics of a run whose controller is a :class:`RudderStep` or :class:`ZigZag`."""
    controller = setup.controller
    length = getattr(getattr(setup.plant.dynamics, "params", None), "L", None)
    steering = getattr(setup.plant.dynamics, "steering", None)
    if steering is None:
        return None
    # The rudder the ship got: the command after the steering machine's angle limit.
    rudder = lambda c: math.degrees(steering.saturate(c.rudder))  # noqa: E731
    if isinstance(controller, RudderStep):
        return {"type": "turning_circle", "rudder_deg": rudder(controller),
                **manoeuvres.from_log(log, kind="turning_circle", execute=controller.at, length=length)}
    if isinstance(controller, ZigZag):
        return {"type": "zigzag", "rudder_deg": rudder(controller),
                **manoeuvres.from_log(log, kind="zigzag", execute=controller.at, heading=controller.heading)}
    return None
