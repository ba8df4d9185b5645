"""``mjship view SCENARIO``: watch a scenario run live in MuJoCo's interactive viewer (:mod:`mjship.render.live`).

Closing the window stops the run (exit status 0); a blow-up exits with status 3 as
``mjship run`` does.  When the run ends the window stays until closed, and mjship says
"run finished; close the window or press Ctrl-C" (Ctrl-C then also exits 0); ``--close-at-end``
ends with the run (what ``xvfb-run`` needs: there is no window to close there).  The viewer
opens a GLFW window, so it needs a display (on a headless machine:
``xvfb-run mjship view eight --close-at-end``); ``MUJOCO_GL`` is not used by it.
"""

from __future__ import annotations

import numpy as np

from mjship.cli.common import add_overrides, scenario_from_args

NO_DISPLAY = "no display: use xvfb-run, or `mjship render` for a video"


def display_problem() -> str | None:
    """Why no window can open here (``None``: a display to try).  Checked before the run, and before
    GLFW is imported (which prints warnings of its own when there is no display)."""
    import os
    import platform

    if platform.system() != "Linux":
        return None
    display = os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
    if not display:
        return NO_DISPLAY
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            import glfw
        except Exception:  # noqa: BLE001 - no GLFW library: the viewer says so itself
            return None
        if not glfw.init():
            return f"no display: cannot open {display!r}; use xvfb-run, or `mjship render` for a video"
    return None


def cmd_view(args) -> int:
    from mjship.cli.main import UsageError
    from mjship.render.live import view

    if not (args.speed > 0 and np.isfinite(args.speed)):
        raise UsageError(f"--speed must be a positive number, got {args.speed:g}")
    scenario = scenario_from_args(args)
    problem = display_problem()
    if problem is not None:
        raise UsageError(problem)
    try:
        import mujoco.viewer  # noqa: F401
    except ImportError as err:  # pragma: no cover - every mujoco wheel has it
        raise UsageError(f"the MuJoCo viewer is not available: {err}") from None
    return view(scenario, speed=args.speed, close_at_end=args.close_at_end)


def register(sub) -> None:
    p = sub.add_parser("view", help="watch a scenario run live in MuJoCo's interactive viewer")
    p.add_argument("scenario", help="scenario file or shipped name (e.g. eight)")
    p.add_argument("--speed", type=float, default=1.0, help="ship seconds per wall second (default 1: real time)")
    p.add_argument(
        "--close-at-end",
        action="store_true",
        help="close the window when the run ends (without it: wait for the window to close, or Ctrl-C)",
    )
    add_overrides(p)
    p.set_defaults(handler=cmd_view)
