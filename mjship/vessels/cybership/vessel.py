"""The CyberShip as a vessel of the registry: its scenario fields, initial state, plant and fleet (its native hull is its dynamics' ``native_hull``)."""

from __future__ import annotations

from mjship.core.planar import PLANAR_INITIAL, planar_initial
from mjship.core.schema import Field, positive
from mjship.core.simulate import Plant, model_path
from mjship.vessels.base import VesselType
from mjship.vessels.cybership.dynamics import PlanarShip
from mjship.vessels.cybership.hull import CYBERSHIP
from mjship.vessels.cybership.params import DEFAULT_SET, PARAMETER_SETS, parameter_set


def _build_cybership(section: dict, timestep: float):
    params = parameter_set(section["params"], scale=section["scale"])
    return Plant(model_path("cybership/scene.xml"), PlanarShip(params), timestep=timestep), params


def _fleet(section: dict, scales, timestep: float, integrator: str = "auto"):
    """The Monte Carlo batch: one hull per plant scale in ``scales``, each the single run's plant on
    the engine (:class:`~mjship.core.engine_fleet.EngineFleet`, ``integrator``); returns ``(fleet, params)``."""
    from mjship.core.engine_fleet import fleet_of_plants

    params = [parameter_set(section["params"], scale=scale) for scale in scales]
    fleet = fleet_of_plants(
        lambda scale: _build_cybership({**section, "scale": scale}, timestep)[0], scales, integrator=integrator
    )
    return fleet, params


VESSEL = VesselType(
    fields={
        "model": Field("str"),
        "params": Field("str", DEFAULT_SET, choices=tuple(PARAMETER_SETS)),
        "scale": positive("multiply every hydrodynamic coefficient (paper B 4.3: 1.15)", 1.0),
    },
    initial_fields=PLANAR_INITIAL,
    build=_build_cybership,
    initial=planar_initial,
    name="cybership",
    description="CyberShip II 1:70 supply-ship model, 3 DOF, surge force and yaw moment (paper B)",
    hull=CYBERSHIP,
    wind_coefficients="projected_area",
    suite="mjship.vessels.cybership.suite",
    fleet=_fleet,
)
