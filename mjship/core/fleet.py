"""What every fleet of planar hulls shares: the one-MjModel fleet and the fleet's state.

:func:`fleet_model` builds one MjModel holding N copies of a vessel's hull MJCF (only the
inertial, the joints and, unless ``lean``, the sites kept; names prefixed ``v{i}/``), and :class:`PlanarFleet`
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
from mjship.core.simulate import load_spec, model_path


def hull_spec(source: str, *, sites: bool = True) -> mujoco.MjSpec:
    """The hull of ``source`` with only its inertial, joints and (if ``sites``) sites (and no plugin:
    the fleets apply the hydrodynamics themselves)."""
    spec = load_spec(model_path(source), plugin=False)
    groups = [spec.geoms, spec.meshes, spec.keys, spec.actuators, spec.materials]
    if not sites:
        groups.append(spec.sites)
    for group in groups:
        for element in list(group):
            spec.delete(element)
    return spec


@functools.lru_cache(maxsize=8)
def fleet_xml(n: int, source: str, sites: bool = True) -> str:
    """MJCF text of ``n`` copies of the stripped hull, names prefixed ``v{i}/``.

    Built from the hull's own MJCF (``MjSpec.to_xml``) by replicating its body:
    compiling N attached specs is O(N^2) in MjSpec (11 s for 1000), this is 0.1 s.
    """
    if n < 1:
        raise ValueError(f"a fleet needs at least one hull, got {n}")
    root = ET.fromstring(hull_spec(source, sites=sites).to_xml())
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


#: Engine stages a fleet of bare planar hulls has nothing for (no geoms, actuators, sensors,
#: equalities, limits, friction loss, springs or dampers; gravity is along z, normal to
#: every joint, so its generalised force is exactly zero): :func:`fleet_model` with
#: ``lean=True`` disables them (and leaves out the hulls' sites, which nothing in a fleet reads).
#: Skipping what contributes nothing leaves every step bit for bit the same
#: (tests/core/test_batch.py); it saves ~15-20% of ``mj_step`` (benchmarks/bench_vector.py).
#: A name this MuJoCo does not know is skipped (all are known to 3.3.6 and 4.0).
LEAN_DISABLED = (
    "mjDSBL_CONTACT",
    "mjDSBL_CONSTRAINT",
    "mjDSBL_EQUALITY",
    "mjDSBL_FRICTIONLOSS",
    "mjDSBL_LIMIT",
    "mjDSBL_SPRING",
    "mjDSBL_DAMPER",
    "mjDSBL_GRAVITY",
    "mjDSBL_ACTUATION",
    "mjDSBL_CLAMPCTRL",
    "mjDSBL_SENSOR",
    "mjDSBL_MIDPHASE",
    "mjDSBL_WARMSTART",
    "mjDSBL_FILTERPARENT",
    "mjDSBL_REFSAFE",
    "mjDSBL_EULERDAMP",
    "mjDSBL_ISLAND",
)


def lean_disableflags() -> int:
    """The ``opt.disableflags`` bits of :data:`LEAN_DISABLED` this MuJoCo knows."""
    bits = 0
    for name in LEAN_DISABLED:
        bits |= int(getattr(mujoco.mjtDisableBit, name, 0))
    return bits


def fleet_model(n: int, *, timestep: float, source: str, lean: bool = False) -> mujoco.MjModel:
    """One MjModel with ``n`` independent hulls (no contacts, no constraints).

    ``lean``: also disable the engine stages of :data:`LEAN_DISABLED` and leave out the sites.
    Only for hulls whose joints have no limits, springs, dampers, friction loss or armature
    (checked: ``ValueError``).
    """
    model = mujoco.MjModel.from_xml_string(fleet_xml(n, source, sites=not lean))
    model.opt.timestep = timestep
    model.opt.integrator = mujoco.mjtIntegrator.mjINT_EULER  # as the single-hull scene
    model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONTACT | mujoco.mjtDisableBit.mjDSBL_CONSTRAINT)
    if lean:
        used = {
            "jnt_limited": model.jnt_limited,
            "jnt_stiffness": model.jnt_stiffness,
            "dof_damping": model.dof_damping,
            "dof_frictionloss": model.dof_frictionloss,
            "dof_armature": model.dof_armature,
            "body_gravcomp": model.body_gravcomp,
        }
        for field, values in used.items():
            if np.any(values):
                raise ValueError(f"{source}: a lean fleet needs hulls without {field}")
        if model.opt.density or model.opt.viscosity or model.neq or model.nu or model.nsensor or model.ngeom:
            raise ValueError(
                f"{source}: a lean fleet needs a bare hull (no fluid, equalities, actuators, sensors, geoms)"
            )
        model.opt.disableflags |= lean_disableflags()
    return model


def shard_slices(n: int, shards: int) -> list[slice]:
    """``shards`` contiguous slices covering ``range(n)``, their sizes differing by at most one."""
    if not 1 <= shards <= n:
        raise ValueError(f"cannot split {n} hulls into {shards} shards")
    bounds = [n * k // shards for k in range(shards + 1)]
    return [slice(a, b) for a, b in zip(bounds[:-1], bounds[1:])]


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
