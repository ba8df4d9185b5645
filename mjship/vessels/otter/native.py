"""The Otter's hydrodynamics inside MuJoCo: the ``mjship.otter_hull`` plugin.

This module is the Otter's native hull (``VesselType.native`` in
:mod:`mjship.vessels.otter.vessel`): :func:`supports`, :func:`model` and
:data:`vessel_type` are what :mod:`mjship.native` asks of it; the plugin's C
source (``mjship/native/otter_hull.c``) and its build live in :mod:`mjship.native`.

The plugin evaluates :class:`~mjship.vessels.otter.dynamics.OtterDynamics` (the
same formulas as its ``qacc_from_state``) at every stage of MuJoCo's integrator,
configured from the dynamics' own numbers: the rows of ``M^-1``, the rigid mass and
centre of gravity, the added masses of the Coriolis term, the damping, the cross-flow
strips and the propellers' lever.

Channels between Python and the plugin (as for the CyberShip's ``mjship.planar_hull``)
---------------------------------------------------------------------------------------
* control: the two thrust actuators' ``ctrl``;
* environment load (wind, waves): a world-frame wrench at the hull's centre of mass in
  ``xfrc_applied`` of the hull body.  The Otter's COM is off its body origin CO (where
  the model's loads ``[X, Y, N]`` are taken), so :meth:`NativeOtterVessel.apply_loads`
  writes the load about CO as the equivalent wrench at the COM,
  ``F = R(psi) [X, Y]``, ``M_z = N - (g_x Y - g_y X)`` (``g`` the COM in the body frame),
  and the plugin reads it back the same way: a wrench a user writes there acts as that
  wrench physically does;
* ocean current: the world-frame ``[Vx, Vy]`` [m/s] in the plugin's two ``plugin_state`` slots.

:meth:`~mjship.vessels.cybership.native.NativePlanarVessel.wrench` gives the load the
model puts on the hull (hydrodynamics plus environment) as the world wrench the Python
reference path writes to ``xfrc_applied`` (``tests/native/test_otter_native.py``).
"""

from __future__ import annotations

import math
from pathlib import Path

import mujoco

from mjship.core.dynamics import VesselDynamics
from mjship.core.vessel import SimulationError
from mjship.native.mjcf import model_with_plugin
from mjship.vessels.cybership.native import NativePlanarVessel
from mjship.vessels.otter.dynamics import OtterDynamics

PLUGIN = "mjship.otter_hull"


def supports(dynamics: VesselDynamics) -> bool:
    """True for the model the plugin implements (the Otter's planar model)."""
    return type(dynamics) is OtterDynamics


def _numbers(values) -> str:
    return " ".join(repr(float(v)) for v in values)


def plugin_config(dynamics: OtterDynamics, *, prefix: str = "") -> dict[str, str]:
    """The plugin's MJCF config: the dynamics' numbers (exact decimal round trips) and actuator names."""
    p = dynamics.params
    return {
        "minv": _numbers(dynamics.m_inv.ravel()),
        "mass": repr(float(dynamics.mass)),
        "xg": repr(dynamics.xg),
        "yg": repr(dynamics.yg),
        "a11": repr(dynamics.a11),
        "a22": repr(dynamics.a22),
        "d11": repr(float(dynamics.d[0])),
        "d22": repr(float(dynamics.d[1])),
        "d33": repr(float(dynamics.d[2])),
        "d33q": repr(float(dynamics.d33q)),
        "cf": repr(float(dynamics._cf)),
        "arm": repr(float(p.propeller_y)),
        "strips": _numbers(dynamics.strip_x),
        "actuators": " ".join(prefix + name for name in dynamics.actuators),
    }


def otter_hull_model(
    scene: str | Path | mujoco.MjSpec, dynamics: OtterDynamics, *, body: str = "otter", prefix: str = ""
) -> mujoco.MjModel:
    """Compile ``scene`` (an MJCF file or an MjSpec) with the plugin on ``body``
    (the native library must be loaded: :func:`mjship.native.available`)."""
    return model_with_plugin(scene, body=prefix + body, plugin=PLUGIN, config=plugin_config(dynamics, prefix=prefix))


class NativeOtterVessel(NativePlanarVessel):
    """An Otter whose hydrodynamics the ``mjship.otter_hull`` plugin computes.

    As :class:`~mjship.vessels.cybership.native.NativePlanarVessel` (plain-float state,
    ``wrench``, the current channel); only the environment load's wrench accounts for the
    COM lying off CO.
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, dynamics: OtterDynamics, *, prefix: str = ""):
        super().__init__(model, data, dynamics, prefix=prefix)
        self._g = [float(a) for a in model.body_ipos[self.body, :2]]  # COM in the body frame [m]

    def apply_loads(self, tau_env=None, current=None) -> None:
        """Write the environment: ``tau_env`` (body frame ``[X, Y, N]`` about CO) as the
        equivalent world wrench at the COM in ``xfrc_applied``, and the world-frame current."""
        if tau_env is None:
            super().apply_loads(None, current)
            return
        x, y, n = (float(f) for f in tau_env)
        if not math.isfinite(x + y + n):
            raise SimulationError(f"non-finite environment load {list(tau_env)} at t = {self.data.time:.6g} s")
        psi = float(self.data.qpos[self.index.qpos_slice][2])
        c, s = math.cos(psi), math.sin(psi)
        gx, gy = self._g
        super().apply_loads(None, current)
        self.data.xfrc_applied[self.body] = [c * x - s * y, s * x + c * y, 0.0, 0.0, 0.0, n - (gx * y - gy * x)]


#: What :mod:`mjship.native` asks of a vessel's native hull.
model = otter_hull_model
vessel_type = NativeOtterVessel
