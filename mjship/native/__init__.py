"""Compiled hydrodynamics: vessel models evaluated by MuJoCo at every integrator stage.

:func:`available` builds (once, cached) and registers the plugins;
:func:`native_model` returns a scene compiled with a vessel's plugin, or
``None`` where the vessel has no native model or the library cannot be built
(the caller then keeps the Python reference path, :mod:`mjship.core.vessel`).

Which vessel has a native model is the vessel's to say: its
:class:`~mjship.vessels.base.VesselType` names the module of its native hull
(``VesselType.native``), which offers ``supports(dynamics)``,
``model(scene, dynamics)`` and ``vessel_type``; nothing here names a vessel.
"""

from __future__ import annotations

from mjship.core.dynamics import VesselDynamics
from mjship.native.build import load as available
from mjship.native.build import why_unavailable

__all__ = [
    "available",
    "why_unavailable",
    "native_hull",
    "has_native_model",
    "native_model",
    "native_vessel",
    "native_vessel_type",
]


def native_hull(dynamics: VesselDynamics):
    """The native hull module of the registered vessel whose model ``dynamics`` is, or None."""
    from mjship import vessels

    for name in vessels.names():
        hull = vessels.get(name).native_hull()
        if hull is not None and hull.supports(dynamics):
            return hull
    return None


def has_native_model(dynamics: VesselDynamics) -> bool:
    """True for the vessel models that have a plugin (the registry's ``VesselType.native``)."""
    return native_hull(dynamics) is not None


def native_model(scene, dynamics: VesselDynamics):
    """``scene`` (MJCF path or MjSpec) compiled with ``dynamics`` as a plugin, or None
    (no native model for it, or the library cannot be built)."""
    hull = native_hull(dynamics)
    if hull is None or not available():
        return None
    return hull.model(scene, dynamics)


def native_vessel(model, data, dynamics):
    """The :class:`~mjship.core.vessel.Vessel` of a model from :func:`native_model`."""
    return native_vessel_type(dynamics)(model, data, dynamics)


def native_vessel_type(dynamics: VesselDynamics):
    """The :class:`~mjship.core.vessel.Vessel` class for ``dynamics``'s native model."""
    hull = native_hull(dynamics)
    if hull is None:
        raise ValueError(f"{type(dynamics).__name__} has no native model")
    return hull.vessel_type
