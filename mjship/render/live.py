"""MuJoCo's interactive viewer on a live run (``mjship view SCENARIO``, :mod:`mjship.cli.view`).

The scenario's closed loop (:func:`mjship.core.simulate.simulate`) runs in this thread on the
plant's own ``MjModel`` / ``MjData``; after every control period the viewer (MuJoCo's
*passive* viewer, ``mujoco.viewer.launch_passive``) is synchronised and the loop waits until
the wall clock has caught up with ``ship time / speed`` -- real time at ``--speed 1``.  The
reference path (dashed, light) and the track sailed so far (solid) are drawn as user-scene
geoms, as in the videos (a waypoint route as its legs).  The camera tracks the hull (MuJoCo's
tracking camera, from a few hull lengths; the viewer's own camera keys and mouse switch it to a
free camera), and the top-left corner shows the speed-up achieved so far against the one asked
for.  Closing the window stops the run (exit status 0); a blow-up
raises :class:`~mjship.core.vessel.SimulationError` (``mjship view`` exits with status 3, as ``mjship run`` does).

The viewer opens a GLFW window, so it needs a display (on a headless machine:
``xvfb-run mjship view eight``); ``MUJOCO_GL`` is not used by it.
"""

from __future__ import annotations

import sys
import time

import numpy as np

#: Most line segments drawn for the reference path and for the track (user-scene budget).
PATH_SEGMENTS = 400
TRACK_SEGMENTS = 400
_PATH_RGBA = np.array([1.0, 1.0, 1.0, 0.55], np.float32)
_TRACK_RGBA = np.array([1.0, 0.45, 0.1, 0.9], np.float32)


class ViewerClosed(Exception):
    """The user closed the window."""


def _segment(scene, a, b, rgba, width: float, z: float) -> None:
    """Append a line from ``a`` to ``b`` (world ``[x, y]`` [m]) at height ``z`` to the user scene."""
    import mujoco

    if scene.ngeom >= scene.maxgeom:
        return
    geom = scene.geoms[scene.ngeom]
    mujoco.mjv_initGeom(geom, mujoco.mjtGeom.mjGEOM_LINE, np.zeros(3), np.zeros(3), np.zeros(9), rgba)
    mujoco.mjv_connector(geom, mujoco.mjtGeom.mjGEOM_LINE, width, np.array([a[0], a[1], z]), np.array([b[0], b[1], z]))
    scene.ngeom += 1


def path_points(reference, duration: float, n: int = PATH_SEGMENTS + 1, *, controller=None) -> np.ndarray:
    """``(m, 2)`` points [m] of the path to draw: a route's waypoints (the reference's, or the guidance's of
    ``controller``), else the reference's positions over the run; empty where there is no path (a
    heading-only reference)."""
    waypoints = getattr(reference, "waypoints", None)
    if waypoints is None and controller is not None:
        from mjship.render.guidance import route_of

        waypoints = route_of(controller)
    if waypoints is not None:
        return np.asarray(waypoints, float)[:, :2]
    if reference is None:
        return np.empty((0, 2))
    points = np.asarray(reference.position(np.linspace(0.0, duration, n)), float)
    return points[np.all(np.isfinite(points), axis=1)]


class LiveRun:
    """The pacing and drawing done after every control period (``simulate``'s ``progress`` hook).

    Parameters
    ----------
    handle : the passive viewer's handle (``sync``, ``is_running``, ``lock``, ``user_scn``).
    plant : the scenario's plant (its ``data.time`` and hull position are read).
    path : ``(m, 2)`` reference path [m]; duration : run length [s]; speed : ship seconds per wall second.
    control_period : [s]; the track gets one point every ``duration / TRACK_SEGMENTS`` seconds.
    """

    def __init__(self, handle, plant, *, path: np.ndarray, duration: float, speed: float, control_period: float):
        self.handle, self.plant, self.path, self.speed = handle, plant, path, float(speed)
        self.control_period = float(control_period)
        self.every = max(1, int(round(duration / TRACK_SEGMENTS / self.control_period)))
        self.track = [self._position()]
        self.started = time.perf_counter()
        self.ship_time = 0.0

    def _position(self) -> np.ndarray:
        q = self.plant.vessel.q
        names = self.plant.dynamics.q_names
        return np.array([q[names.index("x")], q[names.index("y")]])

    def _redraw(self) -> None:
        scene = self.handle.user_scn
        scene.ngeom = 0
        z = 0.01
        for a, b in zip(self.path[:-1], self.path[1:]):
            _segment(scene, a, b, _PATH_RGBA, 2.0, z)
        for a, b in zip(self.track[:-1], self.track[1:]):
            _segment(scene, a, b, _TRACK_RGBA, 3.0, z)

    def achieved(self, wall: float) -> float:
        """Ship seconds per wall second so far."""
        return self.ship_time / wall if wall > 0 else float("inf")

    def status(self, wall: float):
        """The viewer's top-left overlay: the speed-up achieved against the one asked for, and ship time."""
        import mujoco

        achieved = self.achieved(wall)
        behind = " (the machine is too slow for it)" if achieved < 0.95 * self.speed else ""
        return (
            mujoco.mjtFontScale.mjFONTSCALE_150,
            mujoco.mjtGridPos.mjGRID_TOPLEFT,
            "speed-up\nship time",
            f"{achieved:.1f}x of {self.speed:g}x{behind}\n{self.ship_time:.1f} s",
        )

    def __call__(self, done: int, total: int) -> None:
        if not self.handle.is_running():
            raise ViewerClosed
        self.ship_time = done * self.control_period
        if done % self.every == 0 or done == total:
            self.track.append(self._position())
        with self.handle.lock():
            self._redraw()
        wall = time.perf_counter() - self.started
        if wall > 0 and hasattr(self.handle, "set_texts"):
            self.handle.set_texts(self.status(wall))
        self.handle.sync()
        wait = self.started + self.ship_time / self.speed - time.perf_counter()
        if wait > 0:
            time.sleep(wait)


def view(scenario, *, speed: float = 1.0, close_at_end: bool = False, out=sys.stdout) -> int:
    """Run ``scenario`` live in the passive viewer; return the exit status."""
    from mjship.render.backend import close_viewer, open_viewer

    setup = scenario.build()
    s = scenario.settings
    plant = setup.plant
    plant.reset(setup.q0, setup.nu0)
    handle, ui_threads = open_viewer(plant.model, plant.data, plant.vessel.body)
    live = LiveRun(
        handle,
        plant,
        path=path_points(setup.reference, s["duration"], controller=setup.controller),
        duration=s["duration"],
        speed=speed,
        control_period=s["control_period"],
    )
    closed = False
    try:
        scenario.simulate(setup, progress=live)
        if not close_at_end and handle.is_running():  # the run is over: the window stays until closed
            print("run finished; close the window or press Ctrl-C", file=sys.stderr, flush=True)
            try:
                while handle.is_running():
                    time.sleep(0.05)
            except KeyboardInterrupt:  # the way out under xvfb-run, where no window can be closed
                pass
    except ViewerClosed:
        closed = True
    finally:
        close_viewer(handle, ui_threads)
    wall = time.perf_counter() - live.started
    state = "window closed at" if closed else "ran"
    print(
        f"{scenario.name}: {state} {live.ship_time:.1f} s of ship time in {wall:.2f} s of wall time (asked {speed:g}x)",
        file=out,
    )
    return 0
