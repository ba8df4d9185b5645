"""At ``import mjship``: a ``MUJOCO_GL`` the *user* set is checked before any mjship module imports mujoco.

MuJoCo reads ``MUJOCO_GL`` once, when ``mujoco`` is first imported, and a value it rejects
(or ``egl``/``osmesa`` without its library) makes that import itself fail with a traceback,
taking the physics down with it.  :func:`check_user_choice` (called by ``mjship/__init__.py``)
remembers such a problem in :data:`PROBLEM` and sets ``MUJOCO_GL=disable`` so that the physics
still imports; rendering then fails with that one-line reason.  ``MUJOCO_GL`` unset stays unset
and no GL library is loaded: the backend is chosen at the first render
(:func:`mjship.render.backend.select_backend`).

Standard library only, and outside :mod:`mjship.render`, so ``import mjship`` stays light.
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

#: Why rendering cannot work in this process (None: no problem known yet).
PROBLEM: str | None = None
_checked = False


def _loadable(backend: str) -> bool:
    for name in _LIBRARIES.get(backend, ()):
        try:
            ctypes.CDLL(name, mode=ctypes.RTLD_GLOBAL)
            return True
        except OSError:
            continue
    return backend not in _LIBRARIES


def check_user_choice() -> str | None:
    """At import: validate a ``MUJOCO_GL`` the user set (nothing when unset); return the problem or None."""
    global PROBLEM, _checked
    if _checked or "dm_control._render" in sys.modules:  # dm_control (and mujoco) have read the variable
        _checked = True
        return PROBLEM
    _checked = True  # mujoco imported already (it accepted the value): the checks below still word rendering's error
    system = platform.system()
    requested = os.environ.get("MUJOCO_GL")
    if requested is None:
        return None
    value = requested.lower().strip()
    if value in _OFF:
        PROBLEM = f"rendering is switched off (MUJOCO_GL={requested!r})"
    elif value not in _VALID.get(system, ("glfw",)) + _ON:
        PROBLEM = (
            f"MUJOCO_GL={requested!r} is not a backend MuJoCo knows "
            f"(on {system}: {', '.join(_VALID.get(system, ('glfw',)))})"
        )
    elif (
        value in ("glfw", "glx")
        and system == "Linux"
        and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))
    ):
        # mujoco imports fine with it; only a GL context would fail (with GLFW's warnings first),
        # so the user's value stays and rendering refuses with this line instead.
        PROBLEM = (
            f"MUJOCO_GL={requested!r} needs a display and none is set (DISPLAY is empty); "
            f"use MUJOCO_GL=egl for offscreen rendering"
        )
        if value == "glx":
            os.environ["MUJOCO_GL"] = "disable"  # dm_control rejects glx at import, taking the physics down
        return PROBLEM
    elif value == "glx":
        PROBLEM = (
            f"MUJOCO_GL={requested!r} is not accepted by dm_control, which mjship's tasks use; "
            f"use MUJOCO_GL=glfw for a window (GLX under X11) or MUJOCO_GL=egl offscreen"
        )
    elif not _loadable(value):
        PROBLEM = (
            f"MUJOCO_GL={requested!r} but its library ({_LIBRARIES[value][-1]}) cannot be loaded; "
            f"install it or use MUJOCO_GL=egl"
        )
    if PROBLEM is not None:
        os.environ["MUJOCO_GL"] = "disable"  # keep `import mujoco` (the physics) working
    return PROBLEM
