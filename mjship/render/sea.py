"""The visual sea surface: a MuJoCo height field that follows the run's wave elevation.

In a scenario with waves the renderer adds, to its own copy of the scene
(compiled again from the scene's MJCF through ``mujoco.MjSpec``; the physics
model is never touched), one height field ``sea_surface`` in a body of its own
and fills it every frame with ``zeta(x, y, t)`` of the very
:class:`~mjship.environment.Waves` the hull felt, then re-uploads it to the
GL context (``mujoco.mjr_uploadHField``).

The sea is long-crested (``zeta`` depends on ``x cos beta + y sin beta`` only),
so the field is laid with its columns along the wave direction ``beta`` and
each frame evaluates the surface once per column (``ncol`` points, not
``nrow * ncol``).  The patch is a square of half-side ``half`` around the
camera's point of interest, its centre snapped to whole tiles of the water
texture (the texture, and in the chase view the vertices, stay put in the
world while the camera moves: neither swims).  Over the outer ``TAPER`` of
each side the surface blends smoothly (``w = smoothstep``) down to the flat
sea plane, which is drawn after the field and lowered to
``-bound`` (``bound = sum_i a_i``, the largest trough the harmonics can
make), so the patch meets the far sea without a seam and no trough dips
below the plane::

    z(x, y) = -bound + w(x, y) (scale zeta(x, y, t) + bound)

``scale`` is a vertical exaggeration for pictures (default 1: true scale).
The hull stays at z = 0, as in the physics.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from mjship.environment import sea_surface

NAME = "sea_surface"
NCOL = 256  # vertices along the wave direction
NROW = 8  # vertices across the crests (constant there: only the edge rows taper)
TAPER = 0.15  # fraction of each half-side blended down to the sea plane
CHASE_HALF = 6.0  # half-side of the chase camera's patch [hull lengths]


def waves_of(load):
    """The :class:`~mjship.environment.Waves` of ``load`` (after the run's reset), or None in calm water."""
    if load is None:
        return None
    elevation = sea_surface(load)
    if elevation is None or getattr(elevation.__self__, "hs", 0.0) == 0.0:
        return None
    return elevation.__self__


def smoothstep(u: np.ndarray) -> np.ndarray:
    """``3u^2 - 2u^3`` on [0, 1], 0 below and 1 above."""
    u = np.clip(u, 0.0, 1.0)
    return u * u * (3.0 - 2.0 * u)


def edge_weight(n: int) -> np.ndarray:
    """Taper weights of ``n`` evenly spaced vertices across [-1, 1]: 1 inside, 0 at both ends. (n,)"""
    s = np.linspace(-1.0, 1.0, n)
    return smoothstep((1.0 - np.abs(s)) / TAPER)


def depth(waves, scale: float = 1.0) -> float:
    """``bound = scale sum_i a_i`` [m]: no trough of the (scaled) sea can reach deeper."""
    return float(scale) * float(np.sum(waves.components.amplitude))


def add_to_spec(spec: mujoco.MjSpec, *, depth: float) -> None:
    """Add the height field to ``spec`` and move the sea plane below it, to ``-depth`` [m].

    Two bodies are appended to the world body: first the one holding the
    field's geom, then one holding the sea plane (taken out of the world body),
    so the field is drawn before the plane and hides it cheaply (the depth test
    rejects the plane's pixels under the field).  Every body keeps its id;
    geoms after the plane shift down by one.  The field's geom has a copy of
    the plane's material, is in group 0 (hidden with the sea plane by the stern
    inset) and collides with nothing.
    """
    planes = [g for g in spec.worldbody.geoms if g.type == mujoco.mjtGeom.mjGEOM_PLANE]
    water = next((g for g in planes if g.name == "water"), planes[0]) if planes else None
    if water is not None and water.material:  # the sea's own copy of the water material
        source, material = spec.material(water.material), spec.add_material()
        material.name = NAME
        material.textures = list(source.textures)
        material.rgba, material.reflectance = source.rgba, source.reflectance
        material.specular, material.shininess = source.specular, source.shininess
    hfield = spec.add_hfield()
    hfield.name = NAME
    hfield.nrow, hfield.ncol = NROW, NCOL
    hfield.size = [1.0, 1.0, 1.0, 0.01]
    hfield.userdata = [0.0] * (NROW * NCOL)
    body = spec.worldbody.add_body()
    body.name = NAME
    geom = body.add_geom()
    geom.name = NAME
    geom.type = mujoco.mjtGeom.mjGEOM_HFIELD
    geom.hfieldname = NAME
    geom.contype = geom.conaffinity = 0
    geom.group = 0
    if water is not None and water.material:
        geom.material = NAME
    if water is not None:
        holder = spec.worldbody.add_body()
        holder.name = NAME + "_plane"
        holder.pos = [water.pos[0], water.pos[1], water.pos[2] - depth]
        holder.quat = water.quat
        plane = holder.add_geom()
        for field in ("type", "size", "material", "rgba", "contype", "conaffinity", "group"):
            setattr(plane, field, getattr(water, field))
        name = water.name
        spec.delete(water)
        plane.name = name


class SeaPatch:
    """The height field of one render model, refilled per frame.

    Parameters
    ----------
    model : render model holding the field (:func:`add_to_spec`).
    waves : the run's :class:`~mjship.environment.Waves` (reset).
    length : hull length [m] (sets the chase patch's size).
    tile : the water texture's repeat [m] (:func:`mjship.render.water.paint_water`).
    scale : vertical exaggeration (1: true scale).
    """

    def __init__(self, model: mujoco.MjModel, waves, *, length: float, tile: float, scale: float = 1.0):
        if not (math.isfinite(scale) and scale > 0):
            raise ValueError(f"wave scale must be a positive number, got {scale!r}")
        self.model, self.waves, self.scale = model, waves, float(scale)
        self.hfield = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_HFIELD, NAME)
        self.body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, NAME)
        self.geom = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, NAME)
        adr = model.hfield_adr[self.hfield]
        self.values = model.hfield_data[adr : adr + NROW * NCOL].reshape(NROW, NCOL)  # a view [row, col]
        beta = waves.direction
        self.axis = np.array([math.cos(beta), math.sin(beta)])  # the field's x: along the waves
        self.across = np.array([-math.sin(beta), math.cos(beta)])  # its y
        model.body_quat[self.body] = (math.cos(beta / 2), 0.0, 0.0, math.sin(beta / 2))
        self.bound = depth(waves, self.scale)  # deepest possible trough [m]
        model.hfield_size[self.hfield, 2] = 2.0 * self.bound
        model.hfield_size[self.hfield, 3] = 0.05 * self.bound
        self.tile = float(tile)
        # the chase view's sea [m], about CHASE_HALF hull lengths, with a whole number of grid steps per tile
        per_tile = max(1, round(self.tile * (NCOL - 1) / (2 * CHASE_HALF * length)))
        self.chase_half = self.tile * (NCOL - 1) / (2 * per_tile)
        material = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_MATERIAL, NAME)
        if material >= 0:  # world-uniform texture on a height field: one repeat per 2 / texrepeat metres
            model.mat_texuniform[material] = True
            model.mat_texrepeat[material] = 2.0 / self.tile
        self.weight = np.outer(edge_weight(NROW), edge_weight(NCOL))  # (NROW, NCOL)
        self.centre = np.zeros(2)
        self.half = 0.0

    def place(self, lookat: np.ndarray, half: float) -> None:
        """Centre the patch near ``lookat`` (x, y) [m], half-side ``half`` [m], snapped to texture tiles."""
        # Snapped to whole texture tiles: the texture (mapped from the patch's centre) stays put in the world,
        # and so do the vertices where a tile is a whole number of grid steps (the chase patch).
        step = self.tile
        s, c = float(lookat @ self.axis), float(lookat @ self.across)
        s, c = step * round(s / step), step * round(c / step)
        self.half, self.centre = half, s * self.axis + c * self.across
        size = self.model.hfield_size[self.hfield]
        size[0] = size[1] = half
        top, base = size[2], size[3]  # keep the geom's bounds (used by ray casts) in step with its size
        self.model.geom_aabb[self.geom] = (0.0, 0.0, (top - base) / 2, half, half, (top + base) / 2)
        self.model.geom_rbound[self.geom] = math.sqrt(2 * half * half + max(top, base) ** 2)
        self.model.body_pos[self.body] = (self.centre[0], self.centre[1], -self.bound)

    def grid(self) -> tuple[np.ndarray, np.ndarray]:
        """World x and y [m] of the vertices, each (NROW, NCOL)."""
        u = np.linspace(-self.half, self.half, NCOL)
        v = np.linspace(-self.half, self.half, NROW)
        x = self.centre[0] + u[None, :] * self.axis[0] + v[:, None] * self.across[0]
        y = self.centre[1] + u[None, :] * self.axis[1] + v[:, None] * self.across[1]
        return x, y

    def fill(self, t: float) -> None:
        """Write the surface at time ``t`` [s] into the model's height field (normalised to [0, 1])."""
        u = np.linspace(-self.half, self.half, NCOL)
        points = self.centre[:, None] + self.axis[:, None] * u  # the centre line, (2, NCOL)
        zeta = self.scale * self.waves.elevation(points[0], points[1], t)  # (NCOL,): constant across crests
        bound = self.bound
        self.values[:] = self.weight * ((zeta + bound) / (2.0 * bound))

    def heights(self) -> np.ndarray:
        """World z [m] of the vertices as the model holds them, (NROW, NCOL)."""
        return self.values * self.model.hfield_size[self.hfield, 2] + self.model.body_pos[self.body, 2]

    def upload(self, context: mujoco.MjrContext) -> None:
        mujoco.mjr_uploadHField(self.model, context, self.hfield)
