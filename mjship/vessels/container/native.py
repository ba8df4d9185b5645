"""The container ship's hydrodynamics inside MuJoCo: the ``mjship.container_hull`` plugin.

This module is the container ship's native hull (named by ``native_hull`` of
:class:`~mjship.vessels.container.dynamics.ContainerShip`): :func:`supports`, :func:`model` and
:data:`vessel_type` are what :mod:`mjship.core.engine` asks of it; the plugin's C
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
from pathlib import Path

import mujoco

from mjship.core.dynamics import VesselDynamics
from mjship.native.mjcf import model_with_plugin
from mjship.native.vessel import NativeHullVessel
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
    """Compile ``scene`` (an MJCF file or an MjSpec) with the plugin on ``body``
    (the native library must be loaded: :func:`mjship.native.available`), by
    :func:`mjship.native.mjcf.model_with_plugin` as for the CyberShip."""
    config = plugin_config(dynamics, prefix=prefix)
    return model_with_plugin(scene, body=prefix + body, plugin=PLUGIN, config=config, exact_inertial=False)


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


class NativeRudderVessel(NativeHullVessel, RudderVessel):
    """A container ship whose hydrodynamics and machinery the ``mjship.container_hull`` plugin computes.

    Only the environment (load and current) is written from Python; in calm
    water a control period is one ``mj_step(..., nstep)``.  The channels and
    :meth:`wrench` are :class:`~mjship.native.vessel.NativeHullVessel`'s.
    """

    plugin = PLUGIN
    world_wrench = staticmethod(world_wrench)

    def set_state(self, q, nu) -> None:
        super().set_state(q, nu)
        if self.dynamics.steering.ideal:  # the plugin holds the rudder at the saturated command
            self.data.qvel[self.rudder_dof] = 0.0


#: What :mod:`mjship.core.engine` asks of a vessel's native hull.
model = container_hull_model
vessel_type = NativeRudderVessel
