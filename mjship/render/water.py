"""A procedural, tileable water texture, so that the sea reads as water.

The shipped scenes colour the sea plane with a smooth gradient, which at the
scale of a hull looks like flat paint.  :func:`water_texture` replaces that
texture's pixels with a shaded field of small waves: a height field made of
plane waves whose wave numbers are whole multiples of the tile (so the tile
repeats seamlessly), lit by a low sun, with sparse glints.  It is written into
the render model's ``tex_data``; the physics model is never touched.
"""

from __future__ import annotations

import functools

import mujoco
import numpy as np

DEEP = np.array([0.05, 0.22, 0.35])  # RGB in [0, 1], trough colour
LIGHT = np.array([0.16, 0.42, 0.56])  # crest facing the sun
GLINT = np.array([0.80, 0.90, 0.95])  # sun glint


@functools.lru_cache(maxsize=4)
def water_texture(size: int, *, seed: int = 7, waves: int = 48) -> np.ndarray:
    """Shaded wave pattern, shape ``(size, size, 3)``, dtype uint8 (read-only); tiles seamlessly."""
    rng = np.random.default_rng(seed)
    u = np.arange(size) / size
    x, y = np.meshgrid(u, u, indexing="xy")
    hx = np.zeros((size, size))
    hy = np.zeros((size, size))
    main = 0.35  # mean wave direction [rad]: wind-driven seas share a direction
    for _ in range(waves):
        k = rng.uniform(3.0, 14.0)
        angle = main + rng.normal(0.0, 0.6)
        kx, ky = np.round(k * np.cos(angle)), np.round(k * np.sin(angle))
        if kx == 0 and ky == 0:
            continue
        amp = 1.0 / np.hypot(kx, ky) ** 1.2
        phase = 2 * np.pi * (kx * x + ky * y) + rng.uniform(0, 2 * np.pi)
        # gradient of amp sin(phase): slopes give the shading
        hx += amp * kx * np.cos(phase)
        hy += amp * ky * np.cos(phase)
    scale = np.sqrt(np.mean(hx**2 + hy**2))
    hx, hy = hx / scale, hy / scale
    normal = np.stack([-0.25 * hx, -0.25 * hy, np.ones_like(hx)], axis=-1)
    normal /= np.linalg.norm(normal, axis=-1, keepdims=True)
    sun = np.array([0.5, 0.3, 0.8]) / np.linalg.norm([0.5, 0.3, 0.8])
    lit = np.clip(normal @ sun, 0, 1)
    lit = (lit - lit.min()) / (np.ptp(lit) + 1e-12)
    colour = DEEP + (LIGHT - DEEP) * lit[..., None] ** 1.5
    glint = np.clip((lit - 0.93) / 0.07, 0, 1)[..., None] ** 2
    colour = colour + (GLINT - colour) * 0.6 * glint
    pixels = np.round(255 * np.clip(colour, 0, 1)).astype(np.uint8)
    pixels.flags.writeable = False  # cached: shared between renderers
    return pixels


def paint_water(model: mujoco.MjModel, *, tile: float) -> bool:
    """Put the wave texture on the sea plane of ``model``, ``tile`` metres per repeat.

    The sea is the plane geom named ``water`` (else the first plane).  Returns
    False, changing nothing, when it has no 2-D RGB texture to paint.
    """
    planes = [g for g in range(model.ngeom) if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_PLANE]
    named = [g for g in planes if model.geom(g).name == "water"]
    geoms = named or planes[:1]
    if not geoms or model.geom_matid[geoms[0]] < 0:
        return False
    mat = model.geom_matid[geoms[0]]
    tex = model.mat_texid[mat, mujoco.mjtTextureRole.mjTEXROLE_RGB]
    if tex < 0 or model.tex_type[tex] != mujoco.mjtTexture.mjTEXTURE_2D or model.tex_nchannel[tex] != 3:
        return False
    w, h, adr = model.tex_width[tex], model.tex_height[tex], model.tex_adr[tex]
    size = min(w, h)
    pixels = np.resize(water_texture(size), (h, w, 3)) if (w, h) != (size, size) else water_texture(size)
    model.tex_data[adr : adr + w * h * 3] = pixels.reshape(-1)
    model.mat_texuniform[mat] = True
    model.mat_texrepeat[mat] = 1.0 / tile  # repeats per metre with texuniform
    return True
