"""Compiled hydrodynamics: vessel models evaluated by MuJoCo at every integrator stage.

:func:`available` builds (once, cached) and registers the plugins;
:func:`native_model` returns a scene compiled with a vessel's plugin, or
``None`` where the vessel has no native model or the library cannot be built
(the caller then keeps the Python reference path, :mod:`mjship.vessel`).
"""

from __future__ import annotations

from mjship.hydro import PlanarShip, VesselDynamics
from mjship.native.build import load as available
from mjship.native.build import why_unavailable

__all__ = ["available", "why_unavailable", "has_native_model", "native_model", "native_vessel"]


def has_native_model(dynamics: VesselDynamics) -> bool:
    """True for the vessel models that have a plugin (paper B's planar ship)."""
    return type(dynamics) is PlanarShip


def native_model(scene, dynamics: VesselDynamics):
    """``scene`` (MJCF path or MjSpec) compiled with ``dynamics`` as a plugin, or None
    (no native model for it, or the library cannot be built)."""
    if not has_native_model(dynamics) or not available():
        return None
    from mjship.native.planar import planar_hull_model
    return planar_hull_model(scene, dynamics)


def native_vessel(model, data, dynamics):
    """The :class:`~mjship.vessel.Vessel` of a model from :func:`native_model`."""
    return native_vessel_type(dynamics)(model, data, dynamics)


def native_vessel_type(dynamics: VesselDynamics):
    """The :class:`~mjship.vessel.Vessel` class for ``dynamics``'s native model."""
    from mjship.native.planar import NativePlanarVessel
    return NativePlanarVessel
