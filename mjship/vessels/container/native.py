"""The container ship's hydrodynamics inside MuJoCo: the ``mjship.container_hull`` plugin.

This module is the container ship's native hull (``VesselType.native`` in
:mod:`mjship.vessels.container.vessel`): :func:`supports`, :func:`model` and
:data:`vessel_type` are what :mod:`mjship.native` asks of it; the plugin's C
source (``mjship/native/container_hull.c``) and its build live in :mod:`mjship.native`.

:func:`container_hull_model` compiles a scene with the plugin attached to the
hull body, configured from the ship's
:class:`~mjship.vessels.container.params.ContainerParams`, its steering machine
and its shaft; :class:`NativeRudderVessel` is the vessel of such a model.
MuJoCo then evaluates Son & Nomoto's model at every stage of its integrator
(``RK4`` included).

The machinery: rudder servo and shaft
-------------------------------------
The rudder angle ``delta`` and the shaft speed ``n`` are states of the
steering machine and the shaft, driven by the commands held over a step.  The
rudder hinge angle and the propeller hinge rate hold their values at the start
of the step while MuJoCo integrates it (the plugin gives those dofs no
acceleration), and the plugin's ``advance`` writes the end-of-step values:

* **Euler** -- held over the step, then one forward-Euler step of the servo and
  shaft models: the Python reference path's sequence
  (:class:`~mjship.vessels.container.plant.RudderVessel`), so the two paths are
  the same computation, equal to round-off;
* **RK4** -- each stage sees the exact solution of the servo ODE (ramp at the
  rate limit, then exponential approach) and of the shaft ODE (logistic above the
  switch speed, exponential below) at the stage's time, so hull, servo and shaft
  together are integrated to fourth order: against ``solve_ivp`` of
  :meth:`~mjship.vessels.container.dynamics.RudderShip.rhs` (commands held) the
  error over a 600 s turn at 0.05 s is ~3e-8 m, against Euler's 0.39 m
  (``tests/vessels/test_container_native.py``, benchmarks/README.md).  The stage
  time is ``data.time`` less the step's start, which ``advance`` keeps in
  ``plugin_state[2]``: reset the data (``mj_resetData``) rather than moving
  ``data.time`` by more than round-off between steps.

Channels between Python and the plugin
--------------------------------------
* commands: the ``rudder`` and ``shaft`` actuators' ``ctrl`` (clamped to their
  ``ctrlrange`` as on the Python path);
* environment load (wind, waves): the body-frame ``[X, Y, (K,) N]`` written as a
  world-frame wrench at the hull's centre of mass to ``xfrc_applied`` of the
  hull body, ``F = R [X, Y, 0]``, ``M = R [K, 0, N]`` with ``R = Rz(psi) Rx(phi)``
  (:func:`world_wrench`); the plugin reads it back as ``[X, Y, K, N]``;
* ocean current: the world-frame ``[Vx, Vy]`` [m/s] in ``plugin_state`` slots 0 and 1.
"""

from __future__ import annotations

import dataclasses
import math
import xml.etree.ElementTree as ET
from pathlib import Path

import mujoco
import numpy as np

from mjship.core.dynamics import VesselDynamics
from mjship.core.vessel import SimulationError
from mjship.vessels.container.dynamics import ContainerShip
from mjship.vessels.container.params import ContainerParams
from mjship.vessels.container.plant import RudderVessel

PLUGIN = "mjship.container_hull"
#: ContainerParams fields the model uses (the plugin's config keys of the same names).
HULL_PARAMS = tuple(
    f.name
    for f in dataclasses.fields(ContainerParams)
    if f.name not in ("B", "dF", "dA", "d", "KM", "KB", "xG", "source")  # hull documentation, not used
)
STEERING_PARAMS = ("delta_max", "rate_max", "time_constant")
SHAFT_PARAMS = ("n_max", "tm_high", "tm_low", "n_switch")


def supports(dynamics: VesselDynamics) -> bool:
    """True for the model the plugin implements (Son & Nomoto's container ship)."""
    return type(dynamics) is ContainerShip


def plugin_config(dynamics: ContainerShip, *, prefix: str = "") -> dict[str, str]:
    """The plugin's MJCF config: the model's coefficients, machinery joints and actuator names."""
    config = {key: repr(float(getattr(dynamics.params, key))) for key in HULL_PARAMS}
    config.update({key: repr(float(getattr(dynamics.steering, key))) for key in STEERING_PARAMS})
    config.update({key: repr(float(getattr(dynamics.shaft, key))) for key in SHAFT_PARAMS})
    config["machinery"] = f"{prefix}rudder {prefix}propeller"
    config["actuators"] = " ".join(prefix + name for name in dynamics.actuators)
    return config


def container_hull_model(
    scene: str | Path | mujoco.MjSpec, dynamics: ContainerShip, *, body: str = "container", prefix: str = ""
) -> mujoco.MjModel:
    """Compile ``scene`` (an MJCF file or an MjSpec) with the plugin on ``body``.

    The native library must be loaded (:func:`mjship.native.available`).  As for
    the CyberShip (:func:`mjship.vessels.cybership.native.planar_hull_model`) the
    flattened MJCF is edited, since MjSpec's plugin config is not usable from
    Python in MuJoCo 4.0.1.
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
    """Body-frame ``[X, Y, N]`` or ``[X, Y, K, N]`` as the world wrench ``[R [X, Y, 0], R [K, 0, N]]``."""
    env = [float(f) for f in tau_env]
    if len(env) == 3:
        x, y, k, n = env[0], env[1], 0.0, env[2]
    elif len(env) == 4:
        x, y, k, n = env
    else:
        raise ValueError(f"environmental load must be [X, Y, N] or [X, Y, K, N], got {len(env)} components")
    c, s = math.cos(q[2]), math.sin(q[2])
    cp, sp = math.cos(q[3]), math.sin(q[3])
    return [c * x - s * cp * y, s * x + c * cp * y, sp * y, c * k + s * sp * n, s * k - c * sp * n, cp * n]


class NativeRudderVessel(RudderVessel):
    """A container ship whose hydrodynamics and machinery the ``mjship.container_hull`` plugin computes.

    Only the environment (load and current) is written from Python; in calm
    water a control period is one ``mj_step(..., nstep)``.
    """

    native = True

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, dynamics: ContainerShip, *, prefix: str = ""):
        super().__init__(model, data, dynamics, prefix=prefix)
        instance = int(model.body_plugin[self.body])
        if instance < 0:
            raise ValueError(f"the hull body (id {self.body}) carries no {PLUGIN} plugin")
        adr = int(model.plugin_stateadr[instance])
        self._current = data.plugin_state[adr : adr + 2]

    def set_state(self, q, nu) -> None:
        super().set_state(q, nu)
        if self.dynamics.steering.ideal:  # the plugin holds the rudder at the saturated command
            self.data.qvel[self.rudder_dof] = 0.0

    def apply_loads(self, tau_env=None, current=None) -> None:
        """Write the environment: ``tau_env`` (body frame) as a world wrench at the COM in
        ``xfrc_applied``, and the world-frame current."""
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
        """The load the model puts on the hull (hydrodynamics and environment), (6,): the plugin's
        passive force on the hull dofs plus ``J' xfrc_applied``, as a world wrench at the COM
        (:meth:`~mjship.core.vessel.Vessel.wrench_from_qfrc`).  Runs ``mj_forward`` first."""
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
model = container_hull_model
vessel_type = NativeRudderVessel
