"""The rendered sea surface follows the run's wave elevation; calm water renders as before."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest
from scipy import ndimage

from mjship.environment.spectra import GRAVITY
from mjship.render import sea
from mjship.render.video import VideoOptions, make_renderer
from mjship.scenario.scenario import Scenario


def still_hull(waves: bool, duration: float = 10.0):
    """CyberShip with no thrust, in calm water or a Froude-scaled WMO moderate sea (no drift force)."""
    table = {
        "scenario": {"name": "sea-still", "duration": duration, "timestep": 0.01, "control_period": 0.1, "seed": 7},
        "vessel": {"model": "cybership"},
        "controller": {"type": "schedule", "times": [0.0], "commands": [[0.0, 0.0]]},
    }
    if waves:
        table["disturbance"] = [{"type": "waves", "sea_state": "moderate", "direction_deg": 30.0}]
    return Scenario(table).run()


@pytest.fixture(scope="module")
def wavy():
    log, setup = still_hull(True)
    with make_renderer(setup, log, VideoOptions(width=320, height=240), title="", stern_view=False) as r:
        yield log, setup, r


@pytest.fixture(scope="module")
def calm():
    log, setup = still_hull(False)
    with make_renderer(setup, log, VideoOptions(width=320, height=240), title="", stern_view=False) as r:
        yield log, setup, r


def vertices(model: mujoco.MjModel, data: mujoco.MjData, geom: int):
    """World x, y, z of a height field geom's vertices, from the model's own data, (nrow, ncol) each."""
    h = model.geom_dataid[geom]
    nrow, ncol = model.hfield_nrow[h], model.hfield_ncol[h]
    rx, ry, top, _ = model.hfield_size[h]
    values = model.hfield_data[model.hfield_adr[h] : model.hfield_adr[h] + nrow * ncol].reshape(nrow, ncol)
    xl = np.linspace(-rx, rx, ncol)[None, :] + 0 * values
    yl = np.linspace(-ry, ry, nrow)[:, None] + 0 * values
    rot, pos = data.geom_xmat[geom].reshape(3, 3), data.geom_xpos[geom]
    x = pos[0] + rot[0, 0] * xl + rot[0, 1] * yl
    y = pos[1] + rot[1, 0] * xl + rot[1, 1] * yl
    return x, y, pos[2] + top * values


@pytest.mark.parametrize("camera", ["chase", "top"])
def test_surface_heights_are_the_wave_elevation(wavy, camera):
    log, setup, r = wavy
    waves = sea.waves_of(setup.load)
    t = 7.3
    r.render(t, camera=camera)
    x, y, z = vertices(r.model, r.data, r.sea.geom)
    zeta = waves.elevation(x, y, t)  # the hull's sea, evaluated at every vertex independently
    bound = float(np.sum(waves.components.amplitude))
    assert np.std(zeta) > 0.1 * waves.hs / 4  # a real sea on the patch
    inner = np.outer(sea.edge_weight(x.shape[0]), sea.edge_weight(x.shape[1])) == 1.0
    assert inner.mean() > 0.5
    np.testing.assert_allclose(z[inner], zeta[inner], atol=1e-6 * bound)
    # the taper: smoothly down to the lowered sea plane, which lies below every possible trough
    w = np.outer(sea.edge_weight(x.shape[0]), sea.edge_weight(x.shape[1]))
    np.testing.assert_allclose(z, -bound + w * (zeta + bound), atol=1e-6 * bound)
    plane = [g for g in range(r.model.ngeom) if r.model.geom_type[g] == mujoco.mjtGeom.mjGEOM_PLANE]
    assert r.data.geom_xpos[plane[0], 2] == pytest.approx(-bound)
    # the hull floats at z = 0 as in the physics
    assert r.data.xpos[r.hull_body, 2] == pytest.approx(setup.plant.data.xpos[r.hull_body, 2], abs=1e-12)


def test_rays_hit_the_surface_at_the_elevation(wavy):
    """MuJoCo's own ray cast against the uploaded field lands on the field's surface, and that
    surface is zeta(x, y, t) to within the field's own (linear) interpolation error.

    Each ray goes down inside a triangle: a fraction ``a`` of a grid step along the waves and a
    quarter step across the crests from vertex (i, j).  Not through a vertex line: those are the
    triangles' shared edges, where MuJoCo's ray-triangle test decides by rounding which triangle
    is hit, and on some rays neither is (the ray falls through to the field's base box, at
    -bound: MuJoCo 3.3.6-3.4.0 at one of the vertex points this test used to cast through,
    4.0 at other edge points).  Rows i and i + 1 (untapered) hold the same heights, so between
    them the surface is linear along the waves whichever diagonal splits a cell:
    ``z = (1 - a) z[i, j] + a z[i, j + 1]`` (heights as MuJoCo stores them, float32).  Linear
    interpolation between exact nodes (test above) errs by at most ``a (1 - a) ds^2 / 2`` times
    ``max |zeta''|`` over the cell, ``zeta'' = -sum a_n k_n^2 cos(theta_n)`` along the waves (deep
    water: ``k = omega^2 / g``); that maximum is bounded by the largest value on 513 points across
    the cell plus half their spacing times ``max |zeta'''| <= sum a_n k_n^3``.
    """
    log, setup, r = wavy
    waves = sea.waves_of(setup.load)
    t = 4.1
    r.render(t, camera="chase")
    x, y, z = vertices(r.model, r.data, r.sea.geom)
    hull = r.data.xpos[r.hull_body, :2]
    h = waves.components
    k = h.omega**2 / GRAVITY  # [rad/m]
    axis = np.array([math.cos(waves.direction), math.sin(waves.direction)])

    def zeta(s, derivative=0):
        """The derivative-th derivative of zeta along the waves at distances s [m], time t."""
        theta = np.multiply.outer(s, -k) + (h.omega * t + h.phase)
        return (np.cos(theta + derivative * math.pi / 2) * k**derivative) @ h.amplitude

    probe = np.random.default_rng(1).uniform(-5.0, 5.0, (2, 4))
    np.testing.assert_allclose(zeta(axis @ probe), waves.elevation(probe[0], probe[1], t), rtol=0, atol=1e-12)
    ds = math.hypot(x[0, 1] - x[0, 0], y[0, 1] - y[0, 0])  # grid step along the waves [m]
    third = float(np.sum(h.amplitude * k**3))  # >= |zeta'''| [1/m^2]
    rng = np.random.default_rng(0)
    rows = rng.integers(1, x.shape[0] - 2, 25)  # rows i and i + 1 untapered
    cols = rng.integers(int(0.2 * x.shape[1]), int(0.8 * x.shape[1]), 25)
    fractions = rng.uniform(0.35, 0.95, 25)  # off the cell's diagonal (a = 1/4) and its edges
    geomid = np.zeros(1, np.int32)
    hits, ratios = 0, []
    for i, j, a in zip(rows, cols, fractions):
        if math.hypot(x[i, j] - hull[0], y[i, j] - hull[1]) < r.length:
            continue  # the hull would be hit first
        p = np.array([x[i, j], y[i, j]])
        p += a * np.array([x[i, j + 1] - x[i, j], y[i, j + 1] - y[i, j]])  # along the waves
        p += 0.25 * np.array([x[i + 1, j] - x[i, j], y[i + 1, j] - y[i, j]])  # across the crests
        start, down = np.array([p[0], p[1], 10.0]), np.array([0.0, 0.0, -1.0])
        dist = mujoco.mj_ray(r.model, r.data, start, down, None, 1, -1, geomid)
        assert geomid[0] == r.sea.geom
        hit = 10.0 - dist
        assert hit == pytest.approx((1.0 - a) * z[i, j] + a * z[i, j + 1], abs=1e-9)  # on the field
        s0 = float(axis @ (x[i, j], y[i, j]))
        curvature = np.abs(zeta(s0 + np.linspace(0.0, ds, 513), 2)).max() + ds / 512 / 2 * third
        bound = a * (1.0 - a) * ds**2 / 2.0 * curvature
        error = abs(hit - float(waves.elevation(p[0], p[1], t)))
        assert error <= bound + 1e-7  # + float32 heights
        ratios.append(error / bound)
        hits += 1
    assert hits >= 15
    assert max(ratios) > 0.2  # the bound is not vacuous: some rays come close to it


def test_wave_scale_exaggerates_the_heights_only(wavy):
    from mjship.render.scene import ShipRenderer

    log, setup, _ = wavy
    waves = sea.waves_of(setup.load)
    with ShipRenderer(setup.plant, log, width=64, height=48, stern_view=False, waves=waves, wave_scale=3.0) as r:
        r.render(2.0, camera="chase", caption=False)
        x, y, z = vertices(r.model, r.data, r.sea.geom)
        bound = 3.0 * float(np.sum(waves.components.amplitude))
        inner = np.outer(sea.edge_weight(x.shape[0]), sea.edge_weight(x.shape[1])) == 1.0
        np.testing.assert_allclose(z[inner], 3.0 * waves.elevation(x, y, 2.0)[inner], atol=1e-6 * bound)
        np.testing.assert_allclose(r.sea.heights(), z, atol=1e-12)
        assert r.data.xpos[r.hull_body, 2] == pytest.approx(0.0, abs=1e-12)  # the hull stays at z = 0
    with pytest.raises(ValueError, match="wave scale"):
        ShipRenderer(setup.plant, log, width=64, height=48, stern_view=False, waves=waves, wave_scale=0.0)


def water_pixels(r, t: float, camera: str = "chase") -> np.ndarray:
    """Pixels showing the sea (plane or height field), away from the hull and its trail, (h, w) bool."""
    r._set_state(t)
    r._set_camera(camera, t, r.replay.state(t))
    if r.sea is not None:
        r._update_sea(t, camera)
    r.renderer.update_scene(r.data, r.camera)
    r.renderer.enable_segmentation_rendering()
    try:
        seg = r.renderer.render()
    finally:
        r.renderer.disable_segmentation_rendering()
    water = np.flatnonzero(
        np.isin(r.model.geom_type, [int(mujoco.mjtGeom.mjGEOM_PLANE), int(mujoco.mjtGeom.mjGEOM_HFIELD)])
    )
    mask = (seg[..., 1] == mujoco.mjtObj.mjOBJ_GEOM) & np.isin(seg[..., 0], water)
    hull = ndimage.binary_dilation(r.segmentation(t, camera=camera), iterations=10)
    return mask & ~hull


def test_wavy_water_moves_and_calm_water_stays(wavy, calm):
    for (log, setup, r), moves in ((wavy, True), (calm, False)):
        a, b = r.render(3.0, caption=False), r.render(6.5, caption=False)  # chase camera
        mask = water_pixels(r, 3.0) & water_pixels(r, 6.5)
        assert mask.mean() > 0.5
        diff = np.abs(a.astype(int) - b.astype(int)).max(axis=-1)[mask]
        if moves:
            assert np.mean(diff > 0) > 0.3, "the water pixels should change as the waves travel"
        else:
            assert diff.max() == 0


def test_calm_render_is_the_plain_copy(calm):
    """Calm water: no height field, the plant's model as it was, and the very same pixels."""
    from mjship.render.scene import ShipRenderer

    log, setup, r = calm
    assert r.sea is None and sea.waves_of(setup.load) is None
    assert r.model.nhfield == setup.plant.model.nhfield and r.model.ngeom == setup.plant.model.ngeom
    with ShipRenderer(setup.plant, log, width=320, height=240, stern_view=False) as plain:
        for camera in ("chase", "top"):
            np.testing.assert_array_equal(plain.render(5.0, camera=camera), r.render(5.0, camera=camera))
