"""Environmental loads: ocean current, wind and waves (and paper B's disturbance).

Every model is an :class:`~mjship.environment.loads.EnvironmentLoad`: built once,
``reset(rng, duration)`` at the start of a run (all randomness drawn there, from
the run's seeded generator), evaluated every physics step as
``load(t, q, nu) -> tau_env`` in the hull's ``nu`` order.  They are plain
Python objects: pass one (or a :class:`~mjship.environment.loads.SumOfLoads`) to
:func:`mjship.core.simulate.simulate` or to a dm-control task; scenario files build
them from ``[[disturbance]]`` tables (:mod:`mjship.scenario.environment`).

Conventions: SI units, radians; every direction is the direction the water or
air moves *towards*, in the world frame, from the x axis towards y.

* :class:`Current` — constant or Gauss-Markov current, acting through the
  relative velocity ``nu - nu_c`` (``current(t, q)``), not as a force.
* :class:`Wind` — mean wind plus Harris/NORSOK gusts; Blendermann or
  projected-area coefficients in surge, sway, roll and yaw.
* :class:`Waves` — JONSWAP/Pierson-Moskowitz sea, Froude-Krylov first-order
  loads at the encounter frequency, roll moment, optional mean drift;
  ``elevation(x, y, t)`` for renderers.
* :class:`~mjship.environment.loads.PaperBDisturbance` — paper B's eq. 32 loads.

A vessel's hull geometry lives with the vessel (``mjship.vessels.get(name).hull``).
"""

from mjship.environment.current import Current
from mjship.environment.hull import PLANAR, HullGeometry, VesselFrame
from mjship.environment.loads import ConstantLoad, PaperBDisturbance, SumOfLoads
from mjship.environment.waves import Waves
from mjship.environment.wind import BlendermannCoefficients, ProjectedAreaCoefficients, Wind


def sea_surface(load):
    """The ``elevation(x, y, t)`` [m] of the first :class:`Waves` in ``load`` (a load or a
    :class:`~mjship.environment.loads.SumOfLoads`), or ``None`` in calm water.

    For renderers: after the run's ``reset`` (done by :func:`mjship.core.simulate.simulate`) it
    is the very sea the hull felt, e.g. ``sea_surface(setup.load)(X, Y, t)`` on a grid.
    """
    members = load.loads if isinstance(load, SumOfLoads) else [load]
    for member in members:
        if isinstance(member, Waves):
            return member.elevation
    return None


__all__ = [
    "BlendermannCoefficients",
    "ConstantLoad",
    "Current",
    "HullGeometry",
    "PLANAR",
    "PaperBDisturbance",
    "ProjectedAreaCoefficients",
    "SumOfLoads",
    "VesselFrame",
    "Waves",
    "Wind",
    "sea_surface",
]
