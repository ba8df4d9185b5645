"""The CyberShip as a vessel of the registry: its scenario fields, initial state, plant, fleet and native hull."""

from __future__ import annotations

import math

import numpy as np

from mjship.core.schema import Field, ScenarioError, positive
from mjship.core.simulate import Plant, model_path
from mjship.vessels.base import VesselType
from mjship.vessels.cybership.dynamics import PlanarShip
from mjship.vessels.cybership.hull import CYBERSHIP
from mjship.vessels.cybership.params import PARAMETER_SETS, parameter_set


def _planar_initial(values: dict, reference) -> tuple[np.ndarray, np.ndarray]:
    if values.pop("on_reference"):
        if reference is None:
            raise ScenarioError("[initial].on_reference needs a [reference]")
        q0, nu0 = on_reference_state(reference)
        return q0, nu0
    q0 = np.array([values["x"], values["y"], math.radians(values["psi_deg"])])
    return q0, np.array([values["u"], values["v"], values["r"]])


def on_reference_state(reference, t: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Planar state exactly on the reference: its position, tangent heading, speed, turn rate."""
    pos = reference.position(t)
    return (np.array([pos[0], pos[1], float(reference.path_heading(t))]),
            np.array([float(reference.path_speed(t)), 0.0, float(reference.path_heading_rate(t))]))


def _build_cybership(section: dict, timestep: float):
    params = parameter_set(section["params"], scale=section["scale"])
    return Plant(model_path("cybership/scene.xml"), PlanarShip(params), timestep=timestep), params


PLANAR_INITIAL = {
    "on_reference": Field("bool", False, doc="start exactly on the reference"),
    "x": Field("float", 0.0, doc="[m]"), "y": Field("float", 0.0, doc="[m]"),
    "psi_deg": Field("float", 0.0, doc="heading [deg]"),
    "u": Field("float", 0.0, doc="surge [m/s]"), "v": Field("float", 0.0, doc="sway [m/s]"),
    "r": Field("float", 0.0, doc="yaw rate [rad/s]"),
}

def _fleet(section: dict, scales, timestep: float):
    """The Monte Carlo batch: one hull per plant scale in ``scales``; returns ``(plant, params)``."""
    from mjship.vessels.cybership.fleet import BatchPlant
    params = [parameter_set(section["params"], scale=scale) for scale in scales]
    return BatchPlant(params, timestep=timestep), params


VESSEL = VesselType(
    fields={"model": Field("str"),
            "params": Field("str", "paper_b", choices=tuple(PARAMETER_SETS)),
            "scale": positive("multiply every hydrodynamic coefficient (paper B 4.3: 1.15)", 1.0)},
    initial_fields=PLANAR_INITIAL, build=_build_cybership, initial=_planar_initial,
    name="cybership", description="CyberShip II 1:70 supply-ship model, 3 DOF, surge force and yaw moment (paper B)",
    hull=CYBERSHIP, wind_coefficients="projected_area", suite="mjship.vessels.cybership.suite", fleet=_fleet,
    native="mjship.vessels.cybership.native")


