"""Choosing MuJoCo's OpenGL backend when something first renders, never at ``import mjship``.

MuJoCo (``mujoco.gl_context``) and dm_control (``dm_control._render``) read ``MUJOCO_GL``
once, when they are imported, and a value MuJoCo rejects makes ``import mujoco`` itself
fail.  Choosing ``egl`` for the whole process at import time is harmful: with PyTorch
installed, loading libEGL before torch lazily imports triton crashes the process on a
headless machine (Stable-Baselines3's PPO segfaults building its optimiser).  So:

* :func:`check_user_choice` (:mod:`mjship.core.gl`) runs at ``import mjship`` and only looks at a value the *user*
  set: one MuJoCo would reject, or a backend whose library cannot be loaded, is remembered
  and replaced by ``disable`` so that the physics still imports; rendering then raises
  :class:`GLUnavailableError` with that one-line reason.  ``MUJOCO_GL`` unset stays unset
  and no GL library is loaded.
* :func:`select_backend` runs just before mjship makes its first GL context (the offscreen
  renderer, the Gymnasium ``render()``).  With ``MUJOCO_GL`` unset on Linux it picks
  ``egl`` (headless, works through Mesa on CPU-only machines), or ``osmesa`` when only
  libOSMesa is installed, sets ``MUJOCO_GL`` and, when mujoco / dm_control were imported
  earlier with the variable unset (they then chose GLFW), points their context class at
  the chosen backend.  A value the user set is always respected.

This module uses the standard library (and :mod:`mjship.core.gl`) only: it must not import mujoco at import time.
"""

from __future__ import annotations

import os
import platform
import sys

from mjship.core import gl as _gl


class GLUnavailableError(RuntimeError):
    """No OpenGL context can be made for offscreen rendering; the message says why."""


_selected = False

#: shared with mjship.core.gl (the import-time check); read as backend.PROBLEM too
_loadable = _gl._loadable
check_user_choice = _gl.check_user_choice


def __getattr__(name: str):
    if name == "PROBLEM":
        return _gl.PROBLEM
    raise AttributeError(f"module 'mjship.render.backend' has no attribute {name!r}")


def select_backend() -> str | None:
    """Before the first GL context: choose a backend if the user did not; return the problem or None."""
    global _selected
    check_user_choice()
    if _selected or _gl.PROBLEM is not None:
        return _gl.PROBLEM
    _selected = True
    if os.environ.get("MUJOCO_GL") or platform.system() != "Linux":
        return None  # the user's choice, or MuJoCo's own default (cgl, wgl or glfw) off Linux
    for name in ("egl", "osmesa"):
        if _loadable(name):
            os.environ["MUJOCO_GL"] = name
            _rebind(name)
            return None
    _gl.PROBLEM = "no offscreen OpenGL library found (install Mesa's libEGL, e.g. apt install libegl1)"
    return _gl.PROBLEM


def _rebind(name: str) -> None:
    """Point an already imported mujoco / dm_control (which chose GLFW) at backend ``name``."""
    if "mujoco" in sys.modules:
        import importlib

        context = importlib.import_module(f"mujoco.{name}").GLContext
        # where mujoco.Renderer looks its context class up: mujoco 4 and mujoco 3.x
        for module in ("mujoco.rendering.classic.gl_context", "mujoco.gl_context"):
            try:
                importlib.import_module(module).GLContext = context
            except ImportError:
                continue
    render = sys.modules.get("dm_control._render")
    if render is not None:
        if name == "egl":
            from dm_control._render.pyopengl.egl_renderer import EGLContext as context
        else:
            from dm_control._render.pyopengl.osmesa_renderer import OSMesaContext as context
        render.Renderer, render.BACKEND, render.USING_GPU = context, name, name == "egl"


def gl_error(err: BaseException | None = None) -> GLUnavailableError:
    """The error to raise when a GL context could not be made (``err``: what MuJoCo raised)."""
    if _gl.PROBLEM is not None:
        return GLUnavailableError(f"no OpenGL for rendering: {_gl.PROBLEM}")
    backend = os.environ.get("MUJOCO_GL", "<unset>")
    reason = str(err).strip().splitlines()[0] if err is not None and str(err).strip() else type(err).__name__
    return GLUnavailableError(f"no OpenGL for rendering (MUJOCO_GL={backend!r}): {reason}")


def track_hull(handle, model, body: int, *, lengths: float = 4.0) -> None:
    """Point a viewer's camera at hull ``body`` of ``model`` and follow it (MuJoCo's tracking camera), from
    ``lengths`` hull lengths away, looking down 25 deg (``mjship view`` and the Gymnasium envs' ``"human"``
    mode)."""
    import mujoco

    from mjship.core.vessel import hull_length

    with handle.lock():
        handle.cam.type = mujoco.mjtCamera.mjCAMERA_TRACKING
        handle.cam.trackbodyid = body
        handle.cam.distance = lengths * hull_length(model, body)
        handle.cam.elevation = -25.0
        handle.cam.azimuth = 135.0


def open_viewer(model, data, body: int):
    """MuJoCo's passive viewer on ``model``/``data`` (no side panels), its camera tracking hull ``body``
    (:func:`track_hull`); returns the handle and the UI threads it started, for :func:`close_viewer`."""
    import threading

    import mujoco.viewer

    before = set(threading.enumerate())
    handle = mujoco.viewer.launch_passive(model, data, show_left_ui=False, show_right_ui=False)
    threads = set(threading.enumerate()) - before
    track_hull(handle, model, body)
    return handle, threads


def close_viewer(handle, threads) -> None:
    """Close a viewer of :func:`open_viewer` and wait for its UI threads: a daemon UI thread killed at
    interpreter exit aborts the process."""
    handle.close()
    for thread in threads:
        thread.join(timeout=10.0)
