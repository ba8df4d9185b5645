"""mjship's loops step without MuJoCo's timer callback (``mjcb_time``); ``timer=True`` keeps it.

MuJoCo times every pipeline stage through the global callback ``mjcb_time`` into ``data.timer``
(its profiler).  The Python bindings install a C timer there (mujoco 4.x at import, 3.x whenever
an ``MjData`` is made), and on a small hull reading the clock is 40-60 % of an ``mj_step``.
:func:`untimed` sets the pointer to NULL for the length of one of mjship's loops and puts back
exactly what was there (the bindings' timer, a user's own callback, or NULL): what is lost is
``data.timer[...].duration``, which stays zero inside mjship's runs (``number`` still counts
the calls).  To keep it: ``timer=True`` (:func:`mjship.core.simulate.simulate`,
:func:`mjship.core.batch_sim.simulate_batch`) or ``MJSHIP_TIMER=1`` in the environment.

How: ``mjcb_time`` is a public global of MuJoCo's C API (``MJAPI extern mjfTime mjcb_time``); it
is read and written through ``ctypes`` in the library the bindings loaded, because the bindings'
own setter cannot clear it on mujoco 4.x (``set_mjcb_time(None)`` reinstalls their timer there;
only ``mj_resetCallbacks``, which clears every global callback, gives NULL).  Where that library
is not found, :func:`untimed` falls back on the bindings' API: ``mj_resetCallbacks`` where no
other global callback is set, else ``set_mjcb_time(None)``, and ``set_mjcb_time(get_mjcb_time())``
after (the user's Python callback, or the bindings' timer: on mujoco 3.x that one comes back at
the next ``MjData`` made).  On mujoco 3.x the bindings reinstall their timer whenever an ``MjData``
is made, inside a block too, so mjship makes none in its loops.

Thread safety: the pointer is one per process, shared by every thread that steps MuJoCo.
Nested and concurrent :func:`untimed` blocks (mjship runs in several threads) share one count
under a lock: the first to enter saves and clears the pointer, the last to leave restores it, so
the value saved is the one from before any of them.  While any of them runs, every other
thread's ``mj_step`` is untimed too, and a callback another thread installs meanwhile is replaced
by the saved one at the end.
"""

from __future__ import annotations

import contextlib
import ctypes
import os
import threading
from pathlib import Path

import mujoco

#: The environment variable that keeps the timer in mjship's loops (``1``) or not (``0``, unset).
ENV = "MJSHIP_TIMER"

_lock = threading.Lock()
_depth = 0
_saved: object = None  # the raw pointer (ctypes path) or the bindings' callback (API path)
_cell: ctypes.c_void_p | None = None
_looked_up = False  # _cell: the library's mjcb_time, None where not found


def _library_cell() -> ctypes.c_void_p | None:
    """``mjcb_time`` in the MuJoCo library the bindings loaded, or ``None`` where not found."""
    global _cell, _looked_up
    if not _looked_up:
        _looked_up = True
        folder = Path(mujoco.__file__).parent
        for pattern in ("libmujoco.so*", "libmujoco*.dylib", "mujoco.dll"):
            for path in sorted(folder.glob(pattern)):
                try:
                    _cell = ctypes.c_void_p.in_dll(ctypes.CDLL(str(path)), "mjcb_time")
                except (OSError, ValueError):
                    continue
                return _cell
    return _cell


_OTHERS = ("control", "passive", "act_bias", "act_dyn", "act_gain", "contactfilter", "sensor")


def keep_timer(timer: bool | None = None) -> bool:
    """Whether a loop keeps the timer: ``timer`` where given, else ``MJSHIP_TIMER`` (``ValueError`` unless 0 or 1)."""
    if timer is not None:
        return bool(timer)
    value = os.environ.get(ENV, "").strip()
    if value not in ("", "0", "1"):
        raise ValueError(f"{ENV} must be 0 or 1, got {value!r}")
    return value == "1"


def _clear() -> object:
    cell = _library_cell()
    if cell is not None:
        saved, cell.value = cell.value, None
        return saved
    saved = mujoco.get_mjcb_time()
    if all(getattr(mujoco, f"get_mjcb_{name}")() is None for name in _OTHERS):
        mujoco.mj_resetCallbacks()  # NULL on every version
    else:
        mujoco.set_mjcb_time(None)  # NULL on mujoco 3.x; the bindings' timer on 4.x
    return saved


def _restore(saved: object) -> None:
    cell = _library_cell()
    if cell is not None:
        cell.value = saved  # type: ignore[assignment]
    else:
        mujoco.set_mjcb_time(saved)


@contextlib.contextmanager
def untimed(timer: bool | None = None):
    """Run the block with ``mjcb_time`` NULL (unless :func:`keep_timer`), restoring it after, also on an exception."""
    global _depth, _saved
    if keep_timer(timer):
        yield
        return
    with _lock:
        if _depth == 0:
            _saved = _clear()
        _depth += 1
    try:
        yield
    finally:
        with _lock:
            _depth -= 1
            if _depth == 0:
                _restore(_saved)
                _saved = None


def lean_process() -> None:
    """No timer in this process from now on (mjship's Monte Carlo workers): ``mjcb_time`` set to NULL.

    Where the library is not found, ``mj_resetCallbacks`` where no other global callback is set.
    An :func:`untimed` block then saves and restores NULL; called while blocks run (in other
    threads), it makes the last of them restore NULL.
    """
    global _saved
    with _lock:
        if _depth:
            _saved = None
        else:
            _clear()


__all__ = ["ENV", "keep_timer", "lean_process", "untimed"]
