"""The CyberShip's hydrodynamics inside MuJoCo: the generic ``mjship.hull`` plugin, configured as paper B's model.

This module is the CyberShip's native hull (named by ``native_hull`` of
:class:`~mjship.vessels.cybership.dynamics.PlanarShip`): :func:`supports`, :func:`model` and
:data:`vessel_type` are what :mod:`mjship.core.engine` asks of it; the plugin's C
source and its build live in :mod:`mjship.native`.

:func:`planar_hull_model` compiles a scene with the plugin attached to the hull
body, configured from a :class:`~mjship.vessels.cybership.params.PlanarShipParams`: paper B's
totals ``m11, m22, m33`` less the MJCF body's rigid mass and yaw inertia are the added mass (its
Kirchhoff Coriolis term plus the rigid body's give paper B's ``C(nu) nu``, the Munk moment
``(m22 - m11) u v`` included), the ``dii`` the linear and the ``diiq`` the quadratic damping;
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
import numpy as np

from mjship.core.dynamics import VesselDynamics
from mjship.core.hotpath import planar_state
from mjship.core.hull import FIXED_WIDTH, HullModel, hull_config, write_plugin_config
from mjship.core.hull import PLUGIN as HULL_PLUGIN
from mjship.core.simulate import model_path
from mjship.native.mjcf import load_model, model_with_plugin
from mjship.native.vessel import NativeHullVessel
from mjship.vessels.cybership.dynamics import PlanarShip
from mjship.vessels.cybership.params import DEFAULT_SET, parameter_set

PLUGIN = HULL_PLUGIN
_PLANAR = [0, 1, 5]  # surge, sway, yaw in the plugin's 6-DOF indices


def supports(dynamics: VesselDynamics) -> bool:
    """True for the model the plugin implements (paper B's planar ship)."""
    return type(dynamics) is PlanarShip


def plugin_config(dynamics: PlanarShip, rigid: HullModel, *, width: int | None = None) -> dict[str, str]:
    """The ``mjship.hull`` config of paper B's model on the rigid body ``rigid`` (the MJCF body's).

    Added mass = ``diag(m11, m22, m33)`` less the rigid body's planar mass matrix about CO.
    ``width``: every number padded to it (:func:`mjship.core.hull.hull_config`).
    """
    p = dynamics.params
    total = np.diag([p.m11, p.m22, p.m33])
    added = np.zeros((6, 6))
    added[np.ix_(_PLANAR, _PLANAR)] = total - rigid.rigid_mass[np.ix_(_PLANAR, _PLANAR)]
    return hull_config(
        added_mass=np.diag(added) if not np.any(added - np.diag(np.diag(added))) else added,
        damping=[p.d11, p.d22, 0.0, 0.0, 0.0, p.d33],
        damping_quadratic=[p.d11q, p.d22q, 0.0, 0.0, 0.0, p.d33q],
        width=width,
    )


#: The shipped MJCF that declares the plugin (its block written by :mod:`mjship.vessels.generate_mjcf`) and its hull body.
MJCF, BODY = "cybership/cybership.xml", "cybership"


def shipped_config() -> tuple[str, dict[str, str]]:
    """The default parameter set's name and its config on the MJCF's own rigid body: what
    :data:`MJCF` declares (a run attaches its scenario's set in its place, :func:`planar_hull_model`)."""
    model = load_model(model_path(MJCF), plugin=False)
    rigid = HullModel.from_config(model, mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, BODY), {})
    return DEFAULT_SET, plugin_config(PlanarShip(parameter_set(DEFAULT_SET)), rigid)


def planar_hull_model(
    scene: str | Path | mujoco.MjSpec,
    dynamics: PlanarShip,
    *,
    body: str = "cybership",
    prefix: str = "",
    width: int | None = None,
) -> mujoco.MjModel:
    """Compile ``scene`` (an MJCF file or an MjSpec) with the plugin on ``body`` configured as ``dynamics``
    (in place of the one the shipped file declares; the native library must be loaded:
    :func:`mjship.native.available`), by :func:`mjship.native.mjcf.model_with_plugin`.

    A file is compiled once: with room for any config (a 6x6 added mass, every number
    :data:`~mjship.core.hull.FIXED_WIDTH` wide), then the config formed from that model's own
    rigid body written in (:func:`~mjship.core.hull.write_plugin_config`, padded with blanks the
    plugin skips: the numbers it reads are the config's)."""
    name = prefix + body
    if not isinstance(scene, mujoco.MjSpec):
        room = hull_config(
            added_mass=np.zeros((6, 6)), damping=np.zeros(6), damping_quadratic=np.zeros(6), width=FIXED_WIDTH
        )
        model = model_with_plugin(scene, body=name, plugin=PLUGIN, config=room)
        b = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)
        config = plugin_config(dynamics, HullModel.from_config(model, b, {}), width=width)
        write_plugin_config(model, int(model.body_plugin[b]), config, pad=True)
        return model

    def config(compiled: mujoco.MjModel, b: int) -> dict[str, str]:
        return plugin_config(dynamics, HullModel.from_config(compiled, b, {}), width=width)

    return model_with_plugin(scene, body=name, plugin=PLUGIN, config=config)


def world_wrench(q, tau_env) -> list[float]:
    """Body-frame load ``[X, Y, N]`` at the COM as a world wrench ``[Fx, Fy, 0, 0, 0, N]``."""
    c, s = math.cos(q[2]), math.sin(q[2])
    x, y, n = (float(f) for f in tau_env)
    return [c * x - s * y, s * x + c * y, 0.0, 0.0, 0.0, n]


class NativePlanarVessel(NativeHullVessel):
    """A hull whose hydrodynamics the ``mjship.hull`` plugin computes.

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


#: What :mod:`mjship.core.engine` asks of a vessel's native hull.
model = planar_hull_model
vessel_type = NativePlanarVessel
