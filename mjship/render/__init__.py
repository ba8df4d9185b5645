"""Offscreen rendering of mjship runs: frames, stills, contact sheets and H.264 videos.

MuJoCo's OpenGL backend is chosen when the first frame is rendered, never at
import -- ``MUJOCO_GL=egl`` (or ``osmesa``) unless the user has chosen; see
:mod:`mjship.render.backend`.

The renderer (:class:`~mjship.render.scene.ShipRenderer`) and the video writer
(:mod:`mjship.render.video`) are loaded on first use, so ``import mjship``
stays light::

    from mjship.render import render_video
    render_video(load_scenario("eight"), "eight.mp4")
"""

from mjship.render.backend import GLUnavailableError

_LAZY = {
    "ShipRenderer": "mjship.render.scene",
    "render_video": "mjship.render.video",
    "render_still": "mjship.render.video",
    "contact_sheet": "mjship.render.video",
    "VideoOptions": "mjship.render.video",
}

__all__ = ["GLUnavailableError", *_LAZY]


def __getattr__(name):
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'mjship.render' has no attribute {name!r}")
