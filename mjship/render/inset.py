"""The stern inset: a small view of the propellers and rudder, through the water.

From the chase or top camera the propellers and rudder sit under the hull and
the opaque sea plane, so a second, small renderer (its own GL context, sharing
the render model) looks at the stern from behind and a little below the
waterline level, with the sea plane hidden (geom group 0) and a translucent
box standing in for the water, so that what is submerged reads as such.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from mjship.render.geoms import add_geom

WATER_RGBA = (0.10, 0.38, 0.55, 0.35)  # translucent sea in the inset
BORDER = (235, 235, 235)


class SternView:
    """A small camera on the stern of one hull.

    Parameters
    ----------
    model : the render model.
    width, height : inset size [px].
    length : hull length [m]; stern_x : aft end of the hull in its body frame [m].
    """

    def __init__(self, model: mujoco.MjModel, *, width: int, height: int, length: float, stern_x: float):
        buffer = model.vis.global_.offwidth, model.vis.global_.offheight
        model.vis.global_.offwidth, model.vis.global_.offheight = width, height  # a buffer just this big
        try:
            self.renderer = mujoco.Renderer(model, height, width)
        finally:
            model.vis.global_.offwidth, model.vis.global_.offheight = buffer
        # no shadow map (a 2048^2 pass per frame on a CPU) and no reflection (the sea plane is hidden)
        self.renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = False
        self.renderer.scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = False
        self.option = mujoco.MjvOption()
        self.option.geomgroup[0] = 0  # hide the sea plane
        self.camera = mujoco.MjvCamera()
        self.camera.type = mujoco.mjtCamera.mjCAMERA_FREE
        self.length, self.stern_x = length, stern_x
        self.width, self.height = width, height

    @property
    def scene(self) -> mujoco.MjvScene:
        return self.renderer.scene

    def update(self, data: mujoco.MjData, body: int) -> None:
        """Aim at the stern of ``body`` and fill the scene (then decorate it, then :meth:`render`)."""
        L, rot = self.length, data.xmat[body].reshape(3, 3)
        stern = data.xpos[body] + rot @ np.array([self.stern_x + 0.12 * L, 0.0, -0.04 * L])
        heading = math.degrees(math.atan2(rot[1, 0], rot[0, 0]))
        cam = self.camera
        cam.lookat[:] = stern
        cam.distance = 0.32 * L
        cam.azimuth = heading + 20.0  # from astern, a little off the starboard quarter
        cam.elevation = -8.0
        self.renderer.update_scene(data, cam, scene_option=self.option)
        add_geom(
            self.scene,
            mujoco.mjtGeom.mjGEOM_BOX,
            np.array([2 * L, 2 * L, 0.5 * L]),
            np.array([stern[0], stern[1], -0.5 * L]),
            np.eye(3).ravel(),
            np.array(WATER_RGBA),
        )

    def render(self) -> np.ndarray:
        image = self.renderer.render()
        image[0, :], image[-1, :], image[:, 0], image[:, -1] = BORDER, BORDER, BORDER, BORDER
        return image

    def close(self) -> None:
        self.renderer.close()
