"""``mjship view``: the live run's pacing and drawing, and the real viewer under Xvfb."""

import contextlib
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from mjship.render import live as viewer
from mjship.scenario.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[2]


class FakeHandle:
    """What LiveRun uses of the passive viewer's handle, with a real MjvScene as the user scene."""

    def __init__(self, maxgeom=1000):
        import mujoco

        self.user_scn = mujoco.MjvScene(mujoco.MjModel.from_xml_string("<mujoco/>"), maxgeom=maxgeom)
        self.cam = mujoco.MjvCamera()
        self.syncs = 0
        self.running = True

    def is_running(self):
        return self.running

    @contextlib.contextmanager
    def lock(self):
        yield

    def sync(self):
        self.syncs += 1


def _live_run(speed, duration=6.0):
    scenario = load_scenario("eight").with_changes("scenario", duration=duration)
    setup = scenario.build()
    s = scenario.settings
    handle = FakeHandle()
    live = viewer.LiveRun(
        handle,
        setup.plant,
        path=viewer.path_points(setup.reference, duration),
        duration=duration,
        speed=speed,
        control_period=s["control_period"],
    )
    from mjship.core.simulate import simulate

    started = time.perf_counter()
    log = simulate(
        setup.plant,
        setup.controller,
        setup.reference,
        duration=duration,
        control_period=s["control_period"],
        q0=setup.q0,
        nu0=setup.nu0,
        load=setup.load,
        seed=s["seed"],
        progress=live,
    )
    return log, live, handle, time.perf_counter() - started, setup


def test_live_run_is_paced_and_draws_the_path_and_the_track():
    log, live, handle, wall, setup = _live_run(speed=4.0)
    assert wall >= 6.0 / 4.0 - 0.02  # never ahead of ship time / speed
    n = len(log.t) - 1
    assert handle.syncs == n  # one viewer sync per control period
    # the track points are the logged hull positions every `every` periods (and the last)
    every = live.every
    rows = sorted(set(range(0, n + 1, every)) | {n})
    expected = np.column_stack([log.column("x"), log.column("y")])[rows]
    np.testing.assert_allclose(np.array(live.track), expected, rtol=0, atol=1e-12)
    # path segments then track segments, as lines at the water surface
    n_path = viewer.PATH_SEGMENTS
    assert handle.user_scn.ngeom == n_path + len(live.track) - 1
    ref = setup.reference.position(np.linspace(0.0, 6.0, n_path + 1))
    for k in (0, 137, n_path - 1):  # a line geom starts at its first point, its length along its z axis
        g = handle.user_scn.geoms[k]
        np.testing.assert_allclose(g.pos[:2], ref[k], atol=1e-6)
        assert g.size[2] == pytest.approx(np.hypot(*(ref[k + 1] - ref[k])), rel=1e-5)
    g = handle.user_scn.geoms[n_path]  # the track's first segment starts at the initial position
    np.testing.assert_allclose(g.pos[:2], expected[0], atol=1e-6)


def test_closing_the_window_stops_the_run():
    scenario = load_scenario("eight").with_changes("scenario", duration=50.0)
    setup = scenario.build()
    handle = FakeHandle()
    live = viewer.LiveRun(handle, setup.plant, path=np.zeros((0, 2)), duration=50.0, speed=1e6, control_period=0.1)
    live(1, 500)
    handle.running = False
    with pytest.raises(viewer.ViewerClosed):
        live(2, 500)


def test_bad_speed_is_one_line_exit_2(capsys):
    from mjship.cli import main

    assert main(["view", "eight", "--speed", "0"]) == 2
    assert capsys.readouterr().err.strip() == "mjship: error: --speed must be a positive number, got 0"


@pytest.fixture
def xvfb():
    binary = shutil.which("Xvfb")
    if binary is None:
        pytest.skip("Xvfb is not installed")
    for display in range(90, 110):
        if not Path(f"/tmp/.X11-unix/X{display}").exists() and not Path(f"/tmp/.X{display}-lock").exists():
            break
    proc = subprocess.Popen(
        [binary, f":{display}", "-screen", "0", "1024x768x24", "-nolisten", "tcp"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    for _ in range(100):
        if Path(f"/tmp/.X11-unix/X{display}").exists():
            break
        time.sleep(0.05)
    else:
        proc.kill()
        pytest.skip("Xvfb did not start")
    yield f":{display}"
    proc.terminate()
    proc.wait(timeout=10)


def test_viewer_under_xvfb_runs_paced_and_closes_cleanly(xvfb):
    env = {k: v for k, v in os.environ.items() if k != "MUJOCO_GL"}
    env.update(DISPLAY=xvfb, PYTHONPATH=str(ROOT))
    out = subprocess.run(
        [
            sys.executable,
            "-m",
            "mjship",
            "view",
            "eight",
            "--set",
            "scenario.duration=3.0",
            "--speed",
            "1.5",
            "--close-at-end",
        ],
        env=env,
        capture_output=True,
        text=True,
        timeout=180,
    )
    assert out.returncode == 0, out.stderr
    assert "Traceback" not in out.stderr and "Assertion" not in out.stderr
    match = re.search(r"ran 3\.0 s of ship time in ([0-9.]+) s of wall time", out.stdout)
    assert match, out.stdout
    assert float(match.group(1)) >= 3.0 / 1.5 - 0.02  # paced: 3 s of ship time at 1.5x take 2 s


class _EndingHandle(FakeHandle):
    """A window nobody closes (as under xvfb-run) until the test does."""

    def is_running(self):
        return self.running

    def close(self):
        self.running = False


@pytest.mark.parametrize("how", ["window closed", "ctrl-c"])
def test_after_the_run_the_viewer_says_how_to_end(monkeypatch, capsys, how):
    """The run is over and the window stays: mjship says so on stderr; Ctrl-C then ends it with status 0."""
    import mujoco.viewer

    handle = _EndingHandle()
    monkeypatch.setattr(mujoco.viewer, "launch_passive", lambda *a, **k: handle)
    ticks = {"n": 0}

    def sleep(seconds):
        ticks["n"] += 1
        assert ticks["n"] < 100_000, "the viewer never said the run was over"
        if "run finished; close the window or press Ctrl-C" in capsys.readouterr().err:
            if how == "ctrl-c":
                raise KeyboardInterrupt
            handle.running = False

    monkeypatch.setattr(viewer.time, "sleep", sleep)
    scenario = load_scenario("eight").with_changes("scenario", duration=1.0)
    assert viewer.view(scenario, speed=1000.0) == 0
    assert not handle.running and ticks["n"] >= 1


def test_close_at_end_ends_without_waiting(monkeypatch, capsys):
    import mujoco.viewer

    handle = _EndingHandle()
    monkeypatch.setattr(mujoco.viewer, "launch_passive", lambda *a, **k: handle)
    scenario = load_scenario("eight").with_changes("scenario", duration=1.0)
    assert viewer.view(scenario, speed=1000.0, close_at_end=True) == 0
    assert "run finished" not in capsys.readouterr().err


@pytest.mark.slow  # ~20-60 s: a real viewer rendering with llvmpipe, and three settled screenshots
@pytest.mark.parametrize("scenario, route", [("paper-a-los-route", True), ("eight", False)])
def test_viewer_tracks_the_ship_and_draws_the_route_under_xvfb(xvfb, tmp_path, scenario, route):
    """A screenshot of the real viewer: the ship is in frame, at the window's centre (the tracking camera; the
    LOS route's ship starts 300 m from the scene centre, where a free camera showed only sea), and the path
    is drawn where it is a waypoint route (a time reference is drawn for the run's 2 s only: under the hull).  Each is a difference of two screenshots of the same frame: with and
    without the path geoms, with and without the ship's geoms."""
    pytest.importorskip("PIL.ImageGrab")
    env = {k: v for k, v in os.environ.items() if k != "MUJOCO_GL"}
    env.update(DISPLAY=xvfb, PYTHONPATH=str(ROOT))
    out = tmp_path / "shots.npz"
    script = Path(__file__).with_name("viewer_screenshots.py")
    proc = subprocess.run(
        [sys.executable, str(script), scenario, "2.0", str(out)], env=env, capture_output=True, text=True, timeout=300
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    shots = np.load(out)
    drawn, no_path, no_ship = (shots[k].astype(np.int16) for k in ("all", "no_path", "no_ship"))
    window = np.argwhere(drawn.max(axis=2) > 0)  # the viewer window on the black root window
    (top, left), (bottom, right) = window.min(axis=0), window.max(axis=0)
    path = np.abs(drawn - no_path).max(axis=2) > 20
    ship = np.abs(no_path - no_ship).max(axis=2) > 20
    if route:
        assert path.sum() > 200, f"{path.sum()} pixels of path drawn"
    assert ship.sum() > 500, f"{ship.sum()} pixels of ship in frame"
    centre = np.array([(top + bottom) / 2, (left + right) / 2])
    size = np.array([bottom - top, right - left])
    offset = np.abs(np.argwhere(ship).mean(axis=0) - centre) / size
    assert (offset < 0.15).all(), f"the ship is {offset} window sizes off the centre"


@pytest.mark.slow  # a real viewer window under Xvfb
def test_gymnasium_human_render_mode_opens_the_viewer_under_xvfb(xvfb):
    """``render_mode="human"`` opens MuJoCo's passive viewer on the env's own physics, its camera tracking the
    hull, synchronised at every ``render()``; ``close()`` closes it."""
    env = {k: v for k, v in os.environ.items() if k != "MUJOCO_GL"}
    env.update(DISPLAY=xvfb, PYTHONPATH=str(ROOT))
    code = (
        "import gymnasium as gym, mujoco, numpy as np, mjship.gym\n"
        "env = gym.make('mjship/CyberShip-TrackCircle-v0', render_mode='human')\n"
        "env.reset(seed=0)\n"
        "for _ in range(5):\n"
        "    env.step(np.zeros(2)); assert env.render() is None\n"
        "viewer = env.unwrapped._viewer\n"
        "assert viewer.is_running() and viewer.cam.type == mujoco.mjtCamera.mjCAMERA_TRACKING\n"
        "assert viewer.cam.trackbodyid == env.unwrapped.physics.vessel.body\n"
        "assert viewer.d is not None\n"
        "env.close()\n"
        "assert env.unwrapped._viewer is None\n"
        "print('ok')\n"
    )
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=180)
    assert out.returncode == 0, out.stderr[-3000:]
    assert out.stdout.strip().endswith("ok")
