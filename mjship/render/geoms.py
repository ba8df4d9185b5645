"""Decorative geoms added straight into an ``MjvScene`` after ``mjv_updateScene``.

Nothing here touches the model: lines (reference path, wake), spheres (the
line-of-sight point) and propeller blades turned by a spin angle are written
into the scene's geom buffer for one frame.  The functions that draw take the scene first and return nothing;
geoms beyond ``scene.maxgeom`` are dropped silently (the picture loses decoration, never a frame).

Lines are many (a route, a trail and a wake are hundreds of segments a frame), so they are
not made one ``mjv_initGeom`` + ``mjv_connector`` call at a time (~20 us of Python each):
:func:`line_geoms` computes a whole polyline in numpy -- the fields ``mjv_connector``
writes for an ``mjGEOM_LINE``, by its formulas (``mju_quatZ2Vec``, ``mju_quat2Mat``) in
float64, rounded to the scene's float32 -- as a block of raw ``mjvGeom`` records, and
:func:`add_block` copies a block into the scene's geom array in one go (a polyline that
does not change is made once and copied every frame).  The record's layout (its size,
where it starts, where ``size``, ``pos``, ``mat`` and ``rgba`` lie) is read from the
installed bindings, never assumed.
"""

from __future__ import annotations

import ctypes
import functools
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


class _Layout:
    """The installed MuJoCo's ``mjvGeom`` record, measured on a scratch scene of three geoms.

    ``stride``: the record's size [bytes] (the scene's geoms are one C array);
    ``start``: where a record begins relative to its ``pos`` [bytes] (``type`` is ``mjvGeom``'s first
    member: found by writing it); ``offset``: each float field's offset in the record [bytes];
    ``line``: the bytes :func:`add_geom` makes of a line before ``mjv_connector`` (the template of every line;
    the members ``mjv_initGeom`` leaves alone are zero, but ``objid`` and ``segid``: -1, no model object).
    """

    FIELDS = {"size": 3, "pos": 3, "mat": 9, "rgba": 4}

    def __init__(self):
        scn = mujoco.MjvScene(mujoco.MjModel.from_xml_string("<mujoco/>"), maxgeom=3)
        g0, g1 = scn.geoms[0], scn.geoms[1]
        pos1 = g1.pos.ctypes.data
        self.stride = pos1 - g0.pos.ctypes.data
        if self.stride <= 0 or self.stride % 4:
            raise RuntimeError(f"unexpected mjvGeom layout (stride {self.stride} bytes)")
        # the int32 words from geom 0's pos up to geom 1's pos hold geom 1's members before pos
        words = np.ctypeslib.as_array((ctypes.c_int32 * (self.stride // 4)).from_address(pos1 - self.stride))
        where = []
        for sentinel in (0x2468ACE, 0x1357BDF):  # two values: the word that follows both is the member
            g1.type = sentinel
            where.append(np.flatnonzero(words == sentinel).tolist())
        if where[0] != where[1] or len(where[0]) != 1:
            raise RuntimeError("unexpected mjvGeom layout (its type member not found)")
        self.start = 4 * where[0][0] - self.stride  # [bytes] relative to pos, <= 0
        self.offset = {}
        for name, k in self.FIELDS.items():
            field = getattr(g0, name)
            if field.dtype != np.float32 or field.size != k:
                raise RuntimeError(f"unexpected mjvGeom layout ({name}: {field.size} x {field.dtype})")
            self.offset[name] = field.ctypes.data - g0.pos.ctypes.data - self.start
        self.records(scn, 0, 1)[:] = 0  # every byte defined, also those mjv_initGeom leaves alone
        mujoco.mjv_initGeom(g0, mujoco.mjtGeom.mjGEOM_LINE, _ZERO, _ZERO, _EYE, np.ones(4))
        g0.category = mujoco.mjtCatBit.mjCAT_DECOR
        g0.objtype, g0.objid, g0.segid = mujoco.mjtObj.mjOBJ_UNKNOWN, -1, -1  # no model object
        self.line = self.records(scn, 0, 1)[0].copy()

    def records(self, scn: mujoco.MjvScene, first: int, n: int) -> np.ndarray:
        """Geoms ``first`` to ``first + n`` (``first + n <= scn.maxgeom``) of ``scn`` as a writable (n, stride) uint8 view.

        The view does not keep ``scn`` alive: use it at once (copy it to keep the bytes).
        """
        address = scn.geoms[first].pos.ctypes.data + self.start
        return np.ctypeslib.as_array((ctypes.c_uint8 * (n * self.stride)).from_address(address)).reshape(n, -1)

    def field(self, block: np.ndarray, name: str) -> np.ndarray:
        """The float32 field ``name`` of every record of ``block`` (n, stride): a writable (n, k) view."""
        off = self.offset[name]
        return block[:, off : off + 4 * self.FIELDS[name]].view(np.float32)


@functools.cache
def layout() -> _Layout:
    return _Layout()


def line_geoms(points: np.ndarray, *, z: float, rgba, width: float, alpha: np.ndarray | None = None) -> np.ndarray:
    """The geoms of :func:`polyline` as raw ``mjvGeom`` records, (n - 1, stride) uint8, for :func:`add_block`.

    Each record is what ``mjv_initGeom`` (a decor line, colour ``rgba``) then ``mjv_connector``
    (``mjGEOM_LINE``, ``width``, from point i to point i + 1) write, but computed for all segments
    at once: ``pos`` the segment's start, ``size`` (width, width, length), ``mat`` the smallest
    rotation taking z onto the segment (``mju_quatZ2Vec``: axis z x d, angle atan2(|z x d|, d_z);
    the identity for a segment shorter than ``mjMINVAL``), as float32.
    """
    points = np.asarray(points, float)
    n = len(points) - 1
    lay = layout()
    block = np.empty((max(n, 0), lay.stride), np.uint8)
    if n < 1:
        return block
    block[:] = lay.line
    a = np.column_stack([points[:-1], np.full(n, float(z))])
    d = np.column_stack([points[1:], np.full(n, float(z))]) - a
    length = np.sqrt(d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1] + d[:, 2] * d[:, 2])
    short = length < mujoco.mjMINVAL
    v = d * (1.0 / np.where(short, 1.0, length))[:, None]  # the segment's direction
    axis = np.column_stack([-v[:, 1], v[:, 0], np.zeros(n)])  # z x v
    sin_angle = np.sqrt(axis[:, 0] * axis[:, 0] + axis[:, 1] * axis[:, 1])
    parallel = sin_angle < mujoco.mjMINVAL
    axis *= (1.0 / np.where(parallel, 1.0, sin_angle))[:, None]
    half = 0.5 * np.arctan2(sin_angle, v[:, 2])
    quat = np.column_stack([np.cos(half), axis * np.sin(half)[:, None]])
    quat[parallel | short] = (1.0, 0.0, 0.0, 0.0)
    quat[parallel & ~short & (v[:, 2] < 0)] = (0.0, 1.0, 0.0, 0.0)  # pointing down: half a turn about x
    q0, q1, q2, q3 = quat.T
    q00, q01, q02, q03 = q0 * q0, q0 * q1, q0 * q2, q0 * q3
    q11, q12, q13, q22, q23, q33 = q1 * q1, q1 * q2, q1 * q3, q2 * q2, q2 * q3, q3 * q3
    mat = np.column_stack(
        [
            q00 + q11 - q22 - q33,
            2 * (q12 - q03),
            2 * (q13 + q02),
            2 * (q12 + q03),
            q00 - q11 + q22 - q33,
            2 * (q23 - q01),
            2 * (q13 - q02),
            2 * (q23 + q01),
            q00 - q11 - q22 + q33,
        ]
    )
    mat[parallel | short] = _EYE  # mju_quat2Mat of the unit quaternion
    colour = np.array(rgba, float)
    lay.field(block, "pos")[:] = a
    lay.field(block, "size")[:] = np.column_stack([np.full((n, 2), float(width)), length])
    lay.field(block, "mat")[:] = mat
    rgba_field = lay.field(block, "rgba")
    rgba_field[:] = colour
    if alpha is not None:
        rgba_field[:, 3] = colour[3] * np.asarray(alpha, float)[:n]
    return block


def add_block(scn: mujoco.MjvScene, block: np.ndarray) -> None:
    """Append the geom records ``block`` (n, stride) (e.g. :func:`line_geoms`) to ``scn``, as many as fit."""
    n = min(len(block), scn.maxgeom - scn.ngeom)
    if n < 1:
        return
    layout().records(scn, scn.ngeom, n)[:] = block[:n]
    scn.ngeom += n


def polyline(
    scn: mujoco.MjvScene, points: np.ndarray, *, z: float, rgba, width: float, alpha: np.ndarray | None = None
) -> None:
    """Line segments through ``points`` (n, 2) at height ``z`` [m]; ``width`` in pixels.

    ``alpha`` (n - 1,) scales the opacity of each segment (fading trails).
    """
    add_block(scn, line_geoms(points, z=z, rgba=rgba, width=width, alpha=alpha))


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
