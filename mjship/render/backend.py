"""Choosing MuJoCo's OpenGL backend for offscreen rendering, before MuJoCo is imported.

MuJoCo reads ``MUJOCO_GL`` once, when ``mujoco`` is first imported, and a bad
choice (an unknown value, or ``osmesa``/``egl`` without its library) makes that
import itself fail with a traceback, which would take the physics down with it.
:func:`select_backend` therefore runs from ``mjship/__init__.py``, ahead of every
``import mujoco`` in mjship:

* ``MUJOCO_GL`` unset: ``egl`` (headless, works through Mesa on CPU-only
  machines), or ``osmesa`` when only libOSMesa is installed;
* a value MuJoCo would reject, or a backend whose library cannot be loaded:
  the problem is remembered, and ``MUJOCO_GL`` becomes ``disable`` so that the
  physics still imports; rendering then raises :class:`GLUnavailableError`
  with that one-line reason.

This module uses the standard library only: it must not import mujoco.
"""

from __future__ import annotations

import ctypes
import os
import platform
import sys

#: What each Linux backend needs loaded (the names PyOpenGL tries).
_LIBRARIES = {
    "egl": ("libEGL.so.1", "libEGL.so"),
    "osmesa": ("libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so"),
}
_VALID = {"Linux": ("egl", "osmesa", "glfw", "glx"), "Darwin": ("cgl", "glfw"), "Windows": ("wgl", "glfw")}
_OFF = ("disable", "disabled", "off", "false", "0")
_ON = ("enable", "enabled", "on", "true", "1", "")


class GLUnavailableError(RuntimeError):
    """No OpenGL context can be made for offscreen rendering; the message says why."""


#: Why rendering cannot work in this process (None: no problem known yet).
PROBLEM: str | None = None
_selected = False
_late = False  # mujoco was imported before the backend could be chosen


def _loadable(backend: str) -> bool:
    for name in _LIBRARIES.get(backend, ()):
        try:
            ctypes.CDLL(name, mode=ctypes.RTLD_GLOBAL)
            return True
        except OSError:
            continue
    return backend not in _LIBRARIES


def select_backend() -> str | None:
    """Set ``MUJOCO_GL`` for this process if needed; return the reason rendering cannot work, or None."""
    global PROBLEM, _selected, _late
    if _selected:
        return PROBLEM
    _selected = True
    if "mujoco" in sys.modules:  # too late to choose: MuJoCo has read MUJOCO_GL already
        _late = not os.environ.get("MUJOCO_GL")
        return None
    system = platform.system()
    requested = os.environ.get("MUJOCO_GL")
    value = (requested or "").lower().strip()
    if not value:
        if system != "Linux":
            return None  # MuJoCo's own default (cgl, wgl or glfw) is right there
        for backend in ("egl", "osmesa"):
            if _loadable(backend):
                os.environ["MUJOCO_GL"] = backend
                return None
        PROBLEM = "no offscreen OpenGL library found (install Mesa's libEGL, e.g. apt install libegl1)"
    elif value in _OFF:
        PROBLEM = f"rendering is switched off (MUJOCO_GL={requested!r})"
    elif value not in _VALID.get(system, ("glfw",)) + _ON:
        PROBLEM = (f"MUJOCO_GL={requested!r} is not a backend MuJoCo knows "
                   f"(on {system}: {', '.join(_VALID.get(system, ('glfw',)))})")
    elif (value in ("glfw", "glx") and system == "Linux"
          and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))):
        PROBLEM = (f"MUJOCO_GL={requested!r} needs a display and none is set (DISPLAY is empty); "
                   f"use MUJOCO_GL=egl for offscreen rendering")
    elif not _loadable(value):
        PROBLEM = (f"MUJOCO_GL={requested!r} but its library ({_LIBRARIES[value][-1]}) cannot be loaded; "
                   f"install it or use MUJOCO_GL=egl")
    if PROBLEM is not None:
        os.environ["MUJOCO_GL"] = "disable"  # keep `import mujoco` (the physics) working
    return PROBLEM


def gl_error(err: BaseException | None = None) -> GLUnavailableError:
    """The error to raise when a GL context could not be made (``err``: what MuJoCo raised)."""
    if PROBLEM is not None:
        return GLUnavailableError(f"no OpenGL for rendering: {PROBLEM}")
    backend = os.environ.get("MUJOCO_GL", "<unset>")
    reason = str(err).strip().splitlines()[0] if err is not None and str(err).strip() else type(err).__name__
    hint = " (mujoco was imported before mjship with MUJOCO_GL unset: set MUJOCO_GL=egl)" if _late else ""
    return GLUnavailableError(f"no OpenGL for rendering (MUJOCO_GL={backend!r}): {reason}{hint}")
