"""Overlay lines written in bulk are the geoms the per-geom MuJoCo path writes (issue 20's render speed).

The oracle is the old path, kept here: one ``mjv_initGeom`` + ``mjv_connector`` per
segment.  Compared are the members that path defines -- found by running it over a
scene filled with two different byte patterns: what comes out equal both times is
written by MuJoCo, the rest (``objtype``, ``objid``, ``segid``, and ``camdist`` /
``transparent``, which ``mjr_render`` itself writes) is left over from before.

Tolerance: everything is bit-equal but ``mat``.  Both sides evaluate the same formulas
(``mju_quatZ2Vec``, ``mju_quat2Mat``) in float64; MuJoCo's C build may contract
multiply-adds into FMAs where numpy rounds each product, so the two differ by a few float64
ulps (< 1e-15 for the entries of a rotation), and rounding to the scene's float32 may then
put them on adjacent float32 values: at most one float32 ulp of the entry, plus 1e-15 for
entries that are cancellation residues near zero.  (Measured: bit-equal on mujoco 3.3.6;
on 4.2.0 within 1 ulp + 3e-17.)
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from mjship.render import geoms
from mjship.scenario.scenario import Scenario

_EYE, _ZERO = np.eye(3).ravel(), np.zeros(3)
MEMBERS = [m for m in dir(mujoco.MjvGeom()) if not m.startswith("_")]


def oracle_polyline(scn, points, *, z, rgba, width, alpha=None):
    """The per-geom polyline as it was before the bulk path."""
    n = len(points) - 1
    if n < 1:
        return
    a = np.column_stack([points[:-1], np.full(n, z)])
    b = np.column_stack([points[1:], np.full(n, z)])
    colour = np.array(rgba, float)
    line = mujoco.mjtGeom.mjGEOM_LINE
    for i in range(n):
        c = colour if alpha is None else np.array([*colour[:3], colour[3] * alpha[i]])
        g = geoms.add_geom(scn, line, _ZERO, _ZERO, _EYE, c)
        if g is None:
            return
        mujoco.mjv_connector(g, line, width, a[i], b[i])


def snapshot(scn, first=0):
    """Every member of geoms ``first`` to ``ngeom`` of ``scn``: member -> (n, ...) array."""
    rows = [scn.geoms[i] for i in range(first, scn.ngeom)]
    return {m: np.array([np.asarray(getattr(g, m)) for g in rows]) for m in MEMBERS}


def fill(scn, byte):
    geoms.layout().records(scn, 0, scn.maxgeom)[:] = byte


@pytest.fixture(scope="module")
def defined():
    """The members the per-geom path writes: equal after running it over two different fillings."""
    model = mujoco.MjModel.from_xml_string("<mujoco/>")
    points = np.array([[0.0, 0.0], [1.0, 2.0], [1.0, 2.0], [-3.0, 0.5]])
    shots = []
    for byte in (0xA5, 0x3C):
        scn = mujoco.MjvScene(model, maxgeom=8)
        fill(scn, byte)
        oracle_polyline(scn, points, z=0.2, rgba=(0.1, 0.2, 0.3, 0.9), width=2.0, alpha=np.array([1.0, 0.5, 0.2]))
        shots.append(snapshot(scn))
    same = {m for m in MEMBERS if np.array_equal(shots[0][m], shots[1][m])}
    assert {"type", "category", "size", "pos", "mat", "rgba", "dataid"} <= same  # the members drawing uses
    return same


def assert_same_geoms(new, old, members):
    assert len(new["type"]) == len(old["type"])
    for m in sorted(members):
        if m == "mat":
            ulp = np.spacing(np.abs(old[m]).astype(np.float32)).astype(float)
            np.testing.assert_array_less(np.abs(new[m].astype(float) - old[m]), ulp + 1e-15, err_msg=m)
        else:
            np.testing.assert_array_equal(new[m], old[m], err_msg=m)


def test_bulk_lines_are_the_per_geom_lines(defined):
    model = mujoco.MjModel.from_xml_string("<mujoco/>")
    rng = np.random.default_rng(20)
    points = np.cumsum(rng.normal(scale=3.0, size=(301, 2)), axis=0)
    points[40] = points[39]  # a segment of zero length: identity rotation
    points[80:83, 0] = points[79, 0]  # along y and then
    points[120:123, 1] = points[119, 1]  # along x: the axis of the rotation degenerates in one component
    alpha = rng.uniform(size=300)
    for fade in (None, alpha):
        old, new = mujoco.MjvScene(model, maxgeom=400), mujoco.MjvScene(model, maxgeom=400)
        fill(new, 0x5A)  # no help from leftovers
        for scn, draw in ((old, oracle_polyline), (new, geoms.polyline)):
            scn.ngeom = 3  # after a few (here unset) model geoms
            draw(scn, points, z=0.07, rgba=(0.55, 0.9, 1.0, 0.9), width=2.25, alpha=fade)
        assert new.ngeom == old.ngeom == 303
        assert_same_geoms(snapshot(new, 3), snapshot(old, 3), defined)


def test_a_full_scene_keeps_the_first_segments_that_fit(defined):
    model = mujoco.MjModel.from_xml_string("<mujoco/>")
    points = np.column_stack([np.arange(60.0), np.sin(np.arange(60.0))])
    old, new = mujoco.MjvScene(model, maxgeom=25), mujoco.MjvScene(model, maxgeom=25)
    for scn, draw in ((old, oracle_polyline), (new, geoms.polyline)):
        draw(scn, points, z=0.0, rgba=(1, 1, 1, 1), width=1.5)
        draw(scn, points, z=0.0, rgba=(1, 1, 1, 1), width=1.5)  # nothing left: nothing written
    assert new.ngeom == old.ngeom == 25
    assert_same_geoms(snapshot(new), snapshot(old), defined)


def test_a_cached_block_is_the_polyline(defined):
    model = mujoco.MjModel.from_xml_string("<mujoco/>")
    points = np.array([[0.0, 0.0], [5.0, 0.0], [5.0, 5.0], [0.0, 7.5]])
    block = geoms.line_geoms(points, z=0.1, rgba=(1.0, 0.85, 0.2, 0.9), width=3.0)
    assert block.shape == (3, geoms.layout().stride)
    old, new = mujoco.MjvScene(model, maxgeom=10), mujoco.MjvScene(model, maxgeom=10)
    oracle_polyline(old, points, z=0.1, rgba=(1.0, 0.85, 0.2, 0.9), width=3.0)
    geoms.add_block(new, block)
    assert_same_geoms(snapshot(new), snapshot(old), defined)
    # the closed form of a horizontal segment along +x: z turned onto x by a quarter turn about y
    g = new.geoms[0]
    np.testing.assert_array_equal(g.size, np.float32([3.0, 3.0, 5.0]))
    np.testing.assert_allclose(g.mat, [[0, 0, 1], [0, 1, 0], [-1, 0, 0]], atol=1e-7)


# ------------------------------------------------- a whole frame's scene, against the old per-geom overlays
def oracle_overlays(r, scn, t, state, camera):
    """ShipRenderer._overlays and _kelvin_wake as they were, on the per-geom polyline."""
    from mjship.render import scene as S

    z, px, log = r.z_line, r.line_px, r.replay.log
    metres_per_px = 0.0
    if camera == "top":
        fovy = math.radians(r.model.vis.global_.fovy)
        metres_per_px = r.camera.distance * math.tan(fovy / 2) / (r.height / 2)
        if r.length < S.MARKER_PX * metres_per_px:
            ring = np.linspace(0, 2 * np.pi, 33)
            circle = state[:2] + S.MARKER_PX / 2 * metres_per_px * np.column_stack([np.cos(ring), np.sin(ring)])
            oracle_polyline(scn, circle, z=2 * z, rgba=S.MARKER_RGBA, width=px)
    if r.path is not None:
        oracle_polyline(scn, r.path, z=z, rgba=S.PATH_RGBA, width=px)
    k = int(np.searchsorted(log.t, t, side="right"))
    past = log.state[:k, :2]
    if len(past):
        step = max(1, len(past) // S.MAX_SEGMENTS)
        trail = np.vstack([past[::step], state[None, :2]])
        fade = 0.15 + 0.85 * np.arange(1, len(trail)) / max(1, len(trail) - 1)
        oracle_polyline(scn, trail, z=1.5 * z, rgba=S.TRAIL_RGBA, width=px, alpha=fade)
        L, psi_col = r.length, log.state_names.index("psi")
        first = int(np.searchsorted(r._sailed, r._sailed[k - 1] - S.WAKE_LENGTHS * L)) if k else 0
        rows = np.arange(first, k)[::-1]
        if len(rows) >= 2:
            rows = rows[:: max(1, len(rows) // 40)]
            psi = log.state[rows, psi_col]
            stern = log.state[rows, :2] - 0.5 * L * np.column_stack([np.cos(psi), np.sin(psi)])
            travelled = r._sailed[k - 1] - r._sailed[rows]
            wake_fade = np.clip(1 - travelled / (S.WAKE_LENGTHS * L), 0, 1)[:-1]
            for arm in geoms.kelvin_arms(stern, psi, travelled):
                oracle_polyline(scn, arm, z=2 * z, rgba=S.WAKE_RGBA, width=px, alpha=wake_fade)
    if r.los is not None:
        p = np.array([np.interp(t, log.t, r.los[:, j]) for j in range(2)])
        if np.all(np.isfinite(p)):
            radius = max(0.12 * r.length, 4 * px * metres_per_px)
            geoms.add_geom(
                scn,
                mujoco.mjtGeom.mjGEOM_SPHERE,
                np.full(3, radius),
                np.array([p[0], p[1], z]),
                _EYE,
                np.array(S.LOS_RGBA),
            )
            oracle_polyline(scn, np.array([state[:2], p]), z=z, rgba=S.LOS_RGBA, width=px)


@pytest.fixture(scope="module")
def turning():
    """CyberShip turning under constant surge thrust and yaw moment, a route and LOS points to draw."""
    from mjship.render.scene import ShipRenderer

    scenario = Scenario(
        {
            "scenario": {"name": "turn", "duration": 30.0, "timestep": 0.01, "control_period": 0.1},
            "vessel": {"model": "cybership"},
            "controller": {"type": "schedule", "times": [0.0], "commands": [[2.0, 0.3]]},
        }
    )
    log, setup = scenario.run()
    s = np.linspace(0.0, 1.0, 120)
    path = np.column_stack([40.0 * s, 3.0 * np.sin(6 * s)])  # 119 segments
    los = log.state[:, :2] + np.array([1.5, 0.5])
    with ShipRenderer(setup.plant, log, width=160, height=120, path=path, los=los, stern_view=False) as r:
        yield log, r


@pytest.mark.parametrize("camera", ["chase", "top"])
def test_a_frames_scene_is_the_per_geom_scene(turning, defined, camera):
    log, r = turning
    scn = r.renderer.scene
    for t in (0.0, 0.05, 12.34, float(log.t[-1])):  # no trail yet, one segment, mid-run, the end
        shots = []
        for overlays in (oracle_overlays, type(r)._overlays):
            state = r._set_state(t)
            r._set_camera(camera, t, state)
            r.renderer.update_scene(r.data, r.camera)
            r._moving_parts(scn, t)
            overlays(r, scn, t, state, camera)
            shots.append(snapshot(scn))
        new, old = shots[1], shots[0]
        assert len(old["type"]) > r.model.ngeom + 119  # the route at least was drawn
        assert_same_geoms(new, old, defined)
