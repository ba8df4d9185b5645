"""Offscreen rendering of mjship runs: frames, stills, contact sheets and H.264 videos.

Importing this package (which ``import mjship`` does first) chooses MuJoCo's
OpenGL backend -- ``MUJOCO_GL=egl`` unless the user has chosen -- before mujoco
is imported; see :mod:`mjship.render.backend`.  If your code imports ``mujoco``
itself, import ``mjship`` before it, or set ``MUJOCO_GL=egl`` in the
environment.

The renderer (:class:`~mjship.render.scene.ShipRenderer`) and the video writer
(:mod:`mjship.render.video`) are loaded on first use, so ``import mjship``
stays light::

    from mjship.render import render_video
    render_video(load_scenario("eight"), "eight.mp4")
"""

from mjship.render.backend import GLUnavailableError, select_backend

select_backend()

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
