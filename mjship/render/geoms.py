"""Decorative geoms added straight into an ``MjvScene`` after ``mjv_updateScene``.

Nothing here touches the model: lines (reference path, wake), spheres (the
line-of-sight point) and propeller blades turned by a spin angle are written
into the scene's geom buffer for one frame.  All functions take the scene first and return nothing; geoms beyond
``scene.maxgeom`` are dropped silently (the picture loses decoration, never a
frame).
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

_EYE = np.eye(3).ravel()
_ZERO = np.zeros(3)
KELVIN_HALF_ANGLE = math.asin(1.0 / 3.0)  # [rad] 19.47 deg, deep-water ship wake (Kelvin 1887)


def add_geom(scn: mujoco.MjvScene, kind, size, pos, mat, rgba) -> mujoco.MjvGeom | None:
    """Append one decor geom; None when the scene is full."""
    if scn.ngeom >= scn.maxgeom:
        return None
    g = scn.geoms[scn.ngeom]
    mujoco.mjv_initGeom(g, kind, size, pos, mat, rgba)
    g.category = mujoco.mjtCatBit.mjCAT_DECOR
    scn.ngeom += 1
    return g


def polyline(
    scn: mujoco.MjvScene, points: np.ndarray, *, z: float, rgba, width: float, alpha: np.ndarray | None = None
) -> None:
    """Line segments through ``points`` (n, 2) at height ``z`` [m]; ``width`` in pixels.

    ``alpha`` (n - 1,) scales the opacity of each segment (fading trails).
    """
    n = len(points) - 1
    if n < 1:
        return
    a = np.column_stack([points[:-1], np.full(n, z)])
    b = np.column_stack([points[1:], np.full(n, z)])
    colour = np.array(rgba, float)
    line = mujoco.mjtGeom.mjGEOM_LINE
    for i in range(n):
        c = colour if alpha is None else np.array([*colour[:3], colour[3] * alpha[i]])
        g = add_geom(scn, line, _ZERO, _ZERO, _EYE, c)
        if g is None:
            return
        mujoco.mjv_connector(g, line, width, a[i], b[i])


def kelvin_arms(trail: np.ndarray, heading: np.ndarray, travelled: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The two arms of a ship's Kelvin wake behind the stern.

    ``trail`` (n, 2) are past stern positions [m], ``heading`` (n,) the headings
    there [rad], ``travelled`` (n,) the distance sailed since [m].  Each arm lies
    ``travelled * tan(19.47 deg)`` to the side of the track.  Returns the port
    and starboard arms, each (n, 2).
    """
    side = np.column_stack([-np.sin(heading), np.cos(heading)]) * (travelled * math.tan(KELVIN_HALF_ANGLE))[:, None]
    return trail + side, trail - side


def _rot_z(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def propeller_blades(
    scn: mujoco.MjvScene, model: mujoco.MjModel, data: mujoco.MjData, geoms, angle: float, rgba
) -> None:
    """Three blades on each propeller geom (a disc whose z axis is the shaft), turned by ``angle`` [rad]."""
    box = mujoco.mjtGeom.mjGEOM_BOX
    colour = np.asarray(rgba, float)
    for g in geoms:
        rot = data.geom_xmat[g].reshape(3, 3)
        radius, half_thickness = float(model.geom_size[g, 0]), float(model.geom_size[g, 1])
        for j in range(3):
            spin = rot @ _rot_z(angle + j * 2 * math.pi / 3)
            centre = data.geom_xpos[g] + spin[:, 0] * 0.5 * radius
            # a little proud of the disc on both faces, so the blades show on it
            size = np.array([0.5 * radius, 0.18 * radius, 1.4 * half_thickness])
            add_geom(scn, box, size, centre, spin.ravel(), colour)
