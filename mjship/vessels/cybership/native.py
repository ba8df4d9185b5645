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
import xml.etree.ElementTree as ET
from pathlib import Path

import mujoco
import numpy as np

from mjship.core.dynamics import VesselDynamics
from mjship.core.vessel import SimulationError, Vessel
from mjship.native.hotpath import planar_state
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
    """Compile ``scene`` (an MJCF file or an MjSpec) with the plugin on ``body``.

    The native library must be loaded (:func:`mjship.native.available`).  The
    MJCF is flattened by MuJoCo (includes resolved) and the plugin elements are
    added to it: MjSpec's plugin attributes are not usable from Python in MuJoCo
    4.0.1 (setting a body's plugin config crashes), so the XML is edited.
    """
    spec = scene if isinstance(scene, mujoco.MjSpec) else mujoco.MjSpec.from_file(str(scene))
    root = ET.fromstring(spec.to_xml())
    hull = next((b for b in root.iter("body") if b.get("name") == prefix + body), None)
    if hull is None:
        raise ValueError(f"scene {scene} has no body {prefix + body!r}")
    extension = root.find("extension")
    if extension is None:
        extension = ET.Element("extension")
        root.insert(0, extension)
    if not any(p.get("plugin") == PLUGIN for p in extension.iter("plugin")):
        ET.SubElement(extension, "plugin", plugin=PLUGIN)
    element = ET.Element("plugin", plugin=PLUGIN)
    for key, value in plugin_config(dynamics, prefix=prefix).items():
        ET.SubElement(element, "config", key=key, value=value)
    hull.insert(0, element)
    return mujoco.MjModel.from_xml_string(ET.tostring(root, encoding="unicode"))


def world_wrench(q, tau_env) -> list[float]:
    """Body-frame load ``[X, Y, N]`` at the COM as a world wrench ``[Fx, Fy, 0, 0, 0, N]``."""
    c, s = math.cos(q[2]), math.sin(q[2])
    x, y, n = (float(f) for f in tau_env)
    return [c * x - s * y, s * x + c * y, 0.0, 0.0, 0.0, n]


class NativePlanarVessel(Vessel):
    """A hull whose hydrodynamics the ``mjship.planar_hull`` plugin computes.

    Only the environment (load and current) is written from Python, and only
    when there is one: in calm water a control period is one
    ``mj_step(..., nstep)``.
    """

    native = True

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, dynamics: PlanarShip, *, prefix: str = ""):
        super().__init__(model, data, dynamics, prefix=prefix)
        instance = int(model.body_plugin[self.body])
        if instance < 0:
            raise ValueError(f"the hull body (id {self.body}) carries no {PLUGIN} plugin")
        adr = int(model.plugin_stateadr[instance])
        self._current = data.plugin_state[adr : adr + 2]
        self._qpos, self._qvel = data.qpos[self.index.qpos_slice], data.qvel[self.index.dof_slice]

    def state_floats(self) -> list[float]:
        """The measured ``[x, y, psi, u, v, r]`` as plain floats (the closed loop's fast path)."""
        return planar_state(self._qpos.tolist(), self._qvel.tolist())

    def apply_loads(self, tau_env=None, current=None) -> None:
        """Write the environment: ``tau_env`` (body frame ``[X, Y, N]``) as a world
        wrench at the COM in ``xfrc_applied``, and the world-frame current."""
        d = self.data
        w = d.xfrc_applied[self.body]
        if tau_env is None:
            w[:] = 0.0
        else:
            wrench = world_wrench(d.qpos[self.index.qpos_slice], tau_env)
            if not math.isfinite(sum(wrench)):
                raise SimulationError(f"non-finite environment load {list(tau_env)} at t = {d.time:.6g} s")
            w[:] = wrench
        if current is None:
            self._current[:] = 0.0
        else:
            if not math.isfinite(sum(current)):
                raise SimulationError(f"non-finite current {list(current)} at t = {d.time:.6g} s")
            self._current[:] = current

    def wrench(self, data: mujoco.MjData | None = None) -> np.ndarray:
        """The load the model puts on the hull (hydrodynamics and environment), (6,).

        The world-frame wrench at the COM that the Python reference path writes
        to ``xfrc_applied``: the plugin's passive force on the hull dofs plus
        ``J' xfrc_applied`` (the environment), turned into a wrench by
        :meth:`~mjship.core.vessel.Vessel.wrench_from_qfrc`.  Runs ``mj_forward``
        first (it changes no state), so it is the load at the current state.
        """
        d, dof = self.data if data is None else data, self.index.dof_slice
        mujoco.mj_forward(self.model, d)
        env = np.zeros(self.model.nv)
        mujoco.mj_applyFT(
            self.model,
            d,
            d.xfrc_applied[self.body, :3].copy(),
            d.xfrc_applied[self.body, 3:].copy(),
            d.xipos[self.body].copy(),
            self.body,
            env,
        )
        return self.wrench_from_qfrc(d.qfrc_passive[dof] + env[dof])


#: What :mod:`mjship.native` asks of a vessel's native hull.
model = planar_hull_model
vessel_type = NativePlanarVessel
