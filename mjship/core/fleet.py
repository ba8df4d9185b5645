"""What every fleet of planar hulls shares: the one-MjModel fleet and the fleet's state.

:func:`fleet_model` builds one MjModel holding N copies of a vessel's hull MJCF (only the
inertial, the joints and the sites kept; names prefixed ``v{i}/``), and :class:`PlanarFleet`
gives a batched plant over such a model (``qpos``/``qvel`` as ``(n, 3)`` views,
``dynamics`` a :class:`~mjship.core.planar.PlanarHull`) its reset, measured state and the
state copy of ``take``.  The vessels' batched plants (their loads and their coupling) live
with them (``mjship/vessels/<name>/``).
"""

from __future__ import annotations

import copy
import functools
import xml.etree.ElementTree as ET

import mujoco
import numpy as np

from mjship.core.planar import PlanarHull
from mjship.core.simulate import model_path


def hull_spec(source: str) -> mujoco.MjSpec:
    """The hull of ``source`` with only its inertial, joints and sites."""
    spec = mujoco.MjSpec.from_file(str(model_path(source)))
    for group in (spec.geoms, spec.meshes, spec.keys, spec.actuators, spec.materials):
        for element in list(group):
            spec.delete(element)
    return spec


@functools.lru_cache(maxsize=8)
def fleet_xml(n: int, source: str) -> str:
    """MJCF text of ``n`` copies of the stripped hull, names prefixed ``v{i}/``.

    Built from the hull's own MJCF (``MjSpec.to_xml``) by replicating its body:
    compiling N attached specs is O(N^2) in MjSpec (11 s for 1000), this is 0.1 s.
    """
    if n < 1:
        raise ValueError(f"a fleet needs at least one hull, got {n}")
    root = ET.fromstring(hull_spec(source).to_xml())
    world = root.find("worldbody")
    if world is None:
        raise ValueError(f"{source}: no worldbody")
    bodies = list(world.findall("body"))
    if len(bodies) != 1:
        raise ValueError(f"{source}: expected one hull body, found {len(bodies)}")
    world.remove(bodies[0])
    for i in range(n):
        body = copy.deepcopy(bodies[0])
        for element in body.iter():
            if "name" in element.attrib:
                element.attrib["name"] = f"v{i}/{element.attrib['name']}"
        world.append(body)
    return ET.tostring(root, encoding="unicode")


def fleet_model(n: int, *, timestep: float, source: str) -> mujoco.MjModel:
    """One MjModel with ``n`` independent hulls (no contacts, no constraints)."""
    model = mujoco.MjModel.from_xml_string(fleet_xml(n, source))
    model.opt.timestep = timestep
    model.opt.integrator = mujoco.mjtIntegrator.mjINT_EULER  # as the single-hull scene
    model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONTACT | mujoco.mjtDisableBit.mjDSBL_CONSTRAINT)
    return model


class PlanarFleet:
    """The state of a fleet of planar hulls: ``n``, ``model``, ``data``, ``qpos``/``qvel`` ``(n, 3)``
    views and a planar ``dynamics`` are set by the subclass."""

    n: int
    model: mujoco.MjModel
    data: mujoco.MjData
    qpos: np.ndarray
    qvel: np.ndarray
    dynamics: PlanarHull

    def reset(self, q0, nu0) -> None:
        """Every hull at ``q0`` with body velocity ``nu0`` (each ``(3,)`` or ``(n, 3)``)."""
        mujoco.mj_resetData(self.model, self.data)
        q0 = np.broadcast_to(np.asarray(q0, float), (self.n, 3))
        self.qpos[:] = q0
        self.qvel[:] = self.dynamics.qvel_from_nu(q0, np.broadcast_to(np.asarray(nu0, float), (self.n, 3)))
        mujoco.mj_forward(self.model, self.data)

    def measured_state(self) -> np.ndarray:
        """``[x, y, psi, u, v, r]`` of every hull, shape ``(n, 6)``."""
        q = self.qpos
        return np.concatenate([q, self.dynamics.nu_from_qvel(q, self.qvel)], axis=1)

    def _continue_in(self, plant, indices):
        """``plant`` (a new, smaller fleet) continues hulls ``indices`` of this one: their
        ``qpos``, ``qvel`` and the time, which is the whole state of such a hull."""
        plant.qpos[:] = self.qpos[indices]
        plant.qvel[:] = self.qvel[indices]
        plant.data.time = self.data.time
        mujoco.mj_forward(plant.model, plant.data)
        return plant
