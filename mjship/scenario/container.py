"""Scenario types of the rudder ships: the manoeuvre controllers (the vessels are in :mod:`mjship.vessels`).

Controllers
    ``rudder_step`` (turning circle): ``rudder_deg``, ``at`` [s], ``n_rpm``.
    ``zigzag``: ``rudder_deg``, ``heading_deg``, ``first`` ("positive" or "negative"
    rudder first), ``at`` [s], ``n_rpm``.

A run whose controller is a manoeuvre gets its metrics (:mod:`mjship.metrics.manoeuvres`)
as ``summary.json``'s ``manoeuvre`` section and from ``mjship manoeuvre``.
"""

from __future__ import annotations

import math

from mjship.controllers.manoeuvre import RudderStep, ZigZag
from mjship.core.schema import Field, ScenarioError
from mjship.metrics import manoeuvres
from mjship.scenario.types import Registered


# ------------------------------------------------------------- controllers
def _hold(c: dict, ctx: dict) -> list[float]:
    """The commands after the rudder's: the shaft speed, where the plant has a shaft."""
    plant = ctx["plant"]
    if getattr(plant.dynamics, "steering", None) is None:  # declared by a rudder ship's dynamics
        raise ScenarioError("[controller]: a rudder manoeuvre needs a rudder ship (a vessel with a rudder servo)")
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
        return ZigZag(
            rudder=math.radians(c["rudder_deg"]),
            heading=math.radians(c["heading_deg"]),
            heading_index=plant.dynamics.state_names.index("psi"),
            yaw_sign=plant.dynamics.yaw_sign,
            first=1 if c["first"] == "positive" else -1,
            at=c["at"],
            hold=hold,
            period=ctx["period"],
        )
    except ValueError as err:
        raise ScenarioError(f"[controller]: {err}") from None


_N_FIELD = Field(
    "float", None, lambda v: v > 0, "must be positive", doc="shaft command [rpm] (default: [vessel].n_rpm)"
)
_AT_FIELD = Field("float", 0.0, lambda v: v >= 0, "must be >= 0", doc="execute time [s]")

CONTROLLERS = {
    "rudder_step": Registered(
        {
            "type": Field("str"),
            "rudder_deg": Field(
                "float",
                35.0,
                lambda v: 0 < abs(v) <= 90,
                "must be non-zero, at most 90 deg in size",
                doc="rudder after the execute [deg]; > 0 turns to starboard",
            ),
            "at": _AT_FIELD,
            "n_rpm": _N_FIELD,
        },
        _build_rudder_step,
        "rudder step (turning circle)",
    ),
    "zigzag": Registered(
        {
            "type": Field("str"),
            "rudder_deg": Field("float", 10.0, lambda v: 0 < v <= 90, "must lie in (0, 90]", doc="rudder angle [deg]"),
            "heading_deg": Field(
                "float", 10.0, lambda v: 0 < v < 180, "must lie in (0, 180)", doc="reversal heading change [deg]"
            ),
            "first": Field("str", "positive", choices=("positive", "negative"), doc="sign of the first rudder"),
            "at": _AT_FIELD,
            "n_rpm": _N_FIELD,
        },
        _build_zigzag,
        "zig-zag manoeuvre (10/10, 20/20, ...)",
    ),
}


# ------------------------------------------------------------------ metrics
def manoeuvre_metrics(setup, log) -> dict | None:
    """The manoeuvre metrics of a run whose controller is a :class:`RudderStep` or :class:`ZigZag`."""
    controller = setup.controller
    length = setup.plant.dynamics.length
    steering = setup.plant.dynamics.steering
    if steering is None:
        return None
    # The rudder the ship got: the command after the steering machine's angle limit.
    rudder = lambda c: math.degrees(steering.saturate(c.rudder))  # noqa: E731
    if isinstance(controller, RudderStep):
        return {
            "type": "turning_circle",
            "rudder_deg": rudder(controller),
            **manoeuvres.from_log(log, kind="turning_circle", execute=controller.at, length=length),
        }
    if isinstance(controller, ZigZag):
        return {
            "type": "zigzag",
            "rudder_deg": rudder(controller),
            **manoeuvres.from_log(log, kind="zigzag", execute=controller.at, heading=controller.heading),
        }
    return None
