"""The CyberShip's hydrodynamics inside MuJoCo: the ``mjship.planar_hull`` plugin.

This module is the CyberShip's native hull (``VesselType.native`` in
:mod:`mjship.vessels.cybership.vessel`): :func:`supports`, :func:`model` and
:data:`vessel_type` are what :mod:`mjship.native` asks of it; the plugin's C
source and its build live in :mod:`mjship.native`.

:func:`planar_hull_model` compiles a scene with the plugin attached to the hull
body, configured from a :class:`~mjship.vessels.cybership.params.PlanarShipParams`;
:class:`NativePlanarVessel` is the :class:`~mjship.core.vessel.Vessel` of such a
model.  MuJoCo then evaluates paper B's model at every stage of its integrator
(``RK4`` included), with nothing to do in Python between steps.

Channels between Python and the plugin
--------------------------------------
* control: the actuators' ``ctrl``, as for every MuJoCo model;
* environment load (wind, waves, paper B's disturbance): a world-frame wrench at
  the hull's centre of mass written to ``xfrc_applied`` of the hull body
  (:meth:`NativePlanarVessel.apply_loads`), read by the plugin as the body-frame
  load ``[X, Y, N]`` of :meth:`~mjship.core.dynamics.VesselDynamics.nu_dot`;
* ocean current: the world-frame ``[Vx, Vy]`` [m/s] in the plugin's two
  ``plugin_state`` slots.

The load the model puts on the hull (hydrodynamics plus environment) is what
the Python reference path writes to ``xfrc_applied``; here it is split between
the plugin's passive force and the environment's ``xfrc_applied``.
:meth:`~mjship.core.vessel.Vessel.wrench` gives it, on either path, as the same
world-frame wrench (``tests/native/test_native.py`` checks they agree).
"""

from __future__ import annotations

import math
from pathlib import Path

import mujoco

from mjship.core.dynamics import VesselDynamics
from mjship.core.hotpath import planar_state
from mjship.native.mjcf import model_with_plugin
from mjship.native.vessel import NativeHullVessel
from mjship.vessels.cybership.dynamics import PlanarShip

PLUGIN = "mjship.planar_hull"
_PARAMS = ("m11", "m22", "m33", "d11", "d22", "d33", "d11q", "d22q", "d33q")


def supports(dynamics: VesselDynamics) -> bool:
    """True for the model the plugin implements (paper B's planar ship)."""
    return type(dynamics) is PlanarShip


def plugin_config(dynamics: PlanarShip, *, prefix: str = "") -> dict[str, str]:
    """The plugin's MJCF config: the model's coefficients and its actuator names."""
    config = {key: repr(float(getattr(dynamics.params, key))) for key in _PARAMS}
    config["actuators"] = " ".join(prefix + name for name in dynamics.actuators)
    return config


def planar_hull_model(
    scene: str | Path | mujoco.MjSpec, dynamics: PlanarShip, *, body: str = "cybership", prefix: str = ""
) -> mujoco.MjModel:
    """Compile ``scene`` (an MJCF file or an MjSpec) with the plugin on ``body``
    (the native library must be loaded: :func:`mjship.native.available`), by
    :func:`mjship.native.mjcf.model_with_plugin`."""
    config = plugin_config(dynamics, prefix=prefix)
    return model_with_plugin(scene, body=prefix + body, plugin=PLUGIN, config=config, exact_inertial=False)


def world_wrench(q, tau_env) -> list[float]:
    """Body-frame load ``[X, Y, N]`` at the COM as a world wrench ``[Fx, Fy, 0, 0, 0, N]``."""
    c, s = math.cos(q[2]), math.sin(q[2])
    x, y, n = (float(f) for f in tau_env)
    return [c * x - s * y, s * x + c * y, 0.0, 0.0, 0.0, n]


class NativePlanarVessel(NativeHullVessel):
    """A hull whose hydrodynamics the ``mjship.planar_hull`` plugin computes.

    Only the environment (load and current) is written from Python, and only
    when there is one: in calm water a control period is one
    ``mj_step(..., nstep)``.  The channels and :meth:`wrench` are
    :class:`~mjship.native.vessel.NativeHullVessel`'s.
    """

    plugin = PLUGIN
    world_wrench = staticmethod(world_wrench)

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, dynamics: PlanarShip, *, prefix: str = ""):
        super().__init__(model, data, dynamics, prefix=prefix)
        self._qpos, self._qvel = data.qpos[self.index.qpos_slice], data.qvel[self.index.dof_slice]

    def state_floats(self) -> list[float]:
        """The measured ``[x, y, psi, u, v, r]`` as plain floats (the closed loop's fast path)."""
        return planar_state(self._qpos.tolist(), self._qvel.tolist())


#: What :mod:`mjship.native` asks of a vessel's native hull.
model = planar_hull_model
vessel_type = NativePlanarVessel
