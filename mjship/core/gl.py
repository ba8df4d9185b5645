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


# -- MuJoCo's GLFW context, loaded when one is made ------------------------------------------------
# With MUJOCO_GL unset on Linux, `import mujoco` imports its GLFW context (mujoco.glfw), which imports
# the glfw package and loads libglfw (~0.05-0.15 s, and GLFW's warnings where there is no display)
# for a physics run that never renders.  defer_glfw() puts a stand-in module at "mujoco.glfw" before
# mujoco is imported: its GLContext loads the real module when a context is first made, then
# points mujoco at the real class, so a context made later is MuJoCo's own GLFW context as before.

_REAL = "mujoco.glfw"
#: where mujoco keeps its context class (mujoco 4: rendering.classic; mujoco 3.x: gl_context)
_HOLDERS = ("mujoco.rendering.classic.gl_context", "mujoco.rendering.classic.renderer", "mujoco.gl_context", "mujoco")


class _DeferredGLFWContext:
    """Stands for ``mujoco.glfw.GLContext`` until a context is made: then it is one (a subclass of
    this class and of the real one, so subclasses MuJoCo forms, e.g. its renderer's, keep working)."""

    _mixed: dict = {}

    def __new__(cls, *args, **kwargs):
        real = real_glfw_context()
        mixed = cls._mixed.get(cls)
        if mixed is None:
            mixed = cls._mixed[cls] = type(cls.__name__, (cls, real), {})
        return object.__new__(mixed)  # Python then calls the real __init__(*args, **kwargs)


def real_glfw_context() -> type:
    """MuJoCo's GLFW context class, importing it (and glfw) now; mujoco is pointed at it."""
    stand_in = sys.modules.get(_REAL)
    if stand_in is not None and getattr(stand_in, "_mjship_deferred", False):
        del sys.modules[_REAL]
    import importlib

    real = importlib.import_module(_REAL).GLContext
    for name in _HOLDERS:
        holder = sys.modules.get(name)
        if holder is not None and getattr(holder, "GLContext", None) is _DeferredGLFWContext:
            holder.GLContext = real  # type: ignore[attr-defined]
    return real


def defer_glfw() -> bool:
    """Before mujoco is imported, on Linux with ``MUJOCO_GL`` unset (MuJoCo would choose GLFW): put the
    stand-in at ``mujoco.glfw``.  True if it did."""
    if platform.system() != "Linux" or os.environ.get("MUJOCO_GL") is not None:
        return False
    if "mujoco" in sys.modules or _REAL in sys.modules:
        return False
    import types

    stand_in = types.ModuleType(_REAL, "mjship's stand-in for mujoco.glfw until a GLFW context is made")
    stand_in.GLContext = _DeferredGLFWContext  # type: ignore[attr-defined]
    stand_in._mjship_deferred = True  # type: ignore[attr-defined]
    sys.modules[_REAL] = stand_in
    return True
