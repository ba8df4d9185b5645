"""Offscreen rendering: frame sizes, vessel pixels against the camera projection, videos, GL errors."""

from __future__ import annotations

import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from mjship.render import backend
from mjship.render.replay import Replay, auto_speedup, frame_times, signed_distance_to_path
from mjship.scenario.scenario import Scenario

ROOT = Path(__file__).resolve().parents[2]


def schedule_run(thrust: float, duration: float = 20.0):
    """CyberShip from rest under a constant surge thrust [N] (0: it stays where it is)."""
    scenario = Scenario(
        {
            "scenario": {"name": f"thrust-{thrust:g}", "duration": duration, "timestep": 0.01, "control_period": 0.1},
            "vessel": {"model": "cybership"},
            "controller": {"type": "schedule", "times": [0.0], "commands": [[thrust, 0.0]]},
        }
    )
    log, setup = scenario.run()
    return log, setup


@pytest.fixture(scope="module")
def moving():
    from mjship.render.scene import ShipRenderer

    log, setup = schedule_run(1.0)
    with ShipRenderer(setup.plant, log, width=320, height=240) as renderer:
        yield log, renderer


@pytest.fixture(scope="module")
def still():
    from mjship.render.scene import ShipRenderer

    log, setup = schedule_run(0.0)
    with ShipRenderer(setup.plant, log, width=320, height=240) as renderer:
        yield log, renderer


def centroid(mask: np.ndarray) -> np.ndarray:
    rows, cols = np.nonzero(mask)
    return np.array([cols.mean(), rows.mean()])


# ----------------------------------------------------------- pure functions
def test_frame_times_count_and_spacing():
    t = frame_times(600.0, fps=30.0, speedup=50.0)
    assert len(t) == math.floor(600 * 30 / 50) + 1 == 361
    np.testing.assert_allclose(np.diff(t), 50 / 30)
    assert t[-1] <= 600.0


def test_auto_speedup_keeps_a_long_run_short():
    assert auto_speedup(600.0) == 50.0  # 1-2-5 steps: 20 s would need 30x
    assert auto_speedup(15.0) == 1.0
    for duration in (40.0, 100.0, 400.0, 3000.0):
        s = auto_speedup(duration)
        assert duration / s <= 20.0 < duration / (s / 2.5) or s <= 2


def test_cross_track_against_closed_forms():
    line = np.array([[0.0, 0.0], [10.0, 0.0]])
    np.testing.assert_allclose(signed_distance_to_path(np.array([[3.0, 1.5], [4.0, -2.0]]), line), [1.5, -2.0])
    theta = np.linspace(0, 2 * np.pi, 2001)  # counter-clockwise circle, R = 5: inside is to the left
    circle = 5 * np.column_stack([np.cos(theta), np.sin(theta)])
    d = signed_distance_to_path(np.array([[3.0, 0.0], [0.0, -7.0]]), circle)
    np.testing.assert_allclose(d, [2.0, -2.0], atol=1e-4)


def test_replay_interpolates_heading_across_the_wrap(moving):
    log, renderer = moving
    replay = renderer.replay
    fake = type(log)(
        np.array([0.0, 1.0]),
        np.array([[0, 0, 3.1, 0, 0, 0], [0, 0, -3.1, 0, 0, 0]], float),
        np.full((2, 2), np.nan),
        np.zeros((2, 2)),
        np.zeros((2, 2)),
        log.state_names,
        log.actuator_names,
    )
    r = Replay(fake, renderer.model, replay.dynamics, replay.index)
    # halfway between 3.1 and -3.1 + 2 pi is pi, not 0
    assert math.isclose(math.cos(r.state(0.5)[2]), -1.0, abs_tol=1e-12)
    r.set(renderer.data, renderer.model, 1.0)
    q = renderer.data.qpos[replay.index.qpos_slice]  # the same pose; the angle may be unwrapped
    np.testing.assert_array_equal(q[:2], fake.state[1, :2])
    assert math.isclose(math.remainder(q[2] - fake.state[1, 2], 2 * math.pi), 0.0, abs_tol=1e-12)


# ----------------------------------------------------------- frames
@pytest.mark.parametrize("camera", ["chase", "top"])
def test_frames_have_the_requested_size(moving, camera):
    from mjship.render.scene import ShipRenderer

    log, renderer = moving
    frame = renderer.render(10.0, camera=camera)
    assert frame.shape == (240, 320, 3) and frame.dtype == np.uint8
    with ShipRenderer(renderer_plant(renderer), log, width=200, height=112) as small:
        assert small.render(5.0, camera=camera).shape == (112, 200, 3)


def renderer_plant(renderer):
    class P:  # the parts of a Plant the renderer reads
        model = renderer.model
        dynamics = renderer.replay.dynamics
        vessel = type("V", (), {"index": renderer.index})()

    return P


def test_vessel_pixels_move_as_the_camera_projection_says(moving):
    log, renderer = moving
    t0, t1 = 5.0, 20.0
    a, b = renderer.segmentation(t0), renderer.segmentation(t1)
    assert a.sum() > 100 and b.sum() > 100  # the vessel is in view
    shift = centroid(b) - centroid(a)  # [px], image x right, image y down
    xy0, xy1 = (renderer.replay.state(t)[:2] for t in (t0, t1))
    # pinhole camera straight down: px per metre = (H / 2) / (distance tan(fovy / 2))
    renderer._set_camera("top", t1, renderer.replay.state(t1))
    scale = 120 / (renderer.camera.distance * math.tan(math.radians(renderer.model.vis.global_.fovy) / 2))
    expected = scale * np.array([xy1[0] - xy0[0], -(xy1[1] - xy0[1])])
    assert np.linalg.norm(expected) > 40  # a real move, many pixels
    np.testing.assert_allclose(shift, expected, rtol=0.03, atol=1.0)


def test_chase_camera_keeps_the_moving_vessel_centred(moving):
    log, renderer = moving
    for t in (5.0, 20.0):
        c = centroid(renderer.segmentation(t, camera="chase"))
        assert abs(c[0] - 160) < 32 and abs(c[1] - 120) < 36


def test_vessel_pixels_stay_put_in_a_still_run(still):
    log, renderer = still
    np.testing.assert_array_equal(log.state[-1], log.state[0])
    a, b = renderer.segmentation(2.0), renderer.segmentation(19.0)
    assert a.sum() > 100
    np.testing.assert_array_equal(a, b)


# ----------------------------------------------------------- video
def test_video_decodes_with_the_promised_frames_and_duration(moving, tmp_path):
    import imageio_ffmpeg

    from mjship.render.video import VideoOptions, write_video

    log, renderer = moving
    options = VideoOptions(width=320, height=240, fps=10.0, speedup=4.0)
    info = write_video(renderer, tmp_path / "run.mp4", options=options, progress=False)
    assert info.frames == math.floor(20.0 * 10 / 4) + 1 == 51
    reader = imageio_ffmpeg.read_frames(str(tmp_path / "run.mp4"))
    meta = next(reader)
    frames = [np.frombuffer(f, np.uint8).reshape(240, 320, 3) for f in reader]
    assert len(frames) == info.frames
    assert tuple(meta["size"]) == (320, 240) and meta["fps"] == 10.0
    assert abs(meta["duration"] - info.duration) <= 1 / 10
    assert meta["codec"].startswith("h264")
    # the decoded last frame is the rendered one, up to H.264 loss (PSNR > 28 dB)
    mse = np.mean((frames[-1].astype(float) - renderer.render(20.0).astype(float)) ** 2)
    assert 10 * math.log10(255**2 / mse) > 28
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.mp4"]  # no temporary left


def test_odd_sizes_are_refused():
    from mjship.render.video import VideoOptions

    with pytest.raises(ValueError, match="width must be an even"):
        VideoOptions(width=321)


# ----------------------------------------------------------- no GL
def _mjship(*args, env_gl: str, cwd: Path):
    env = dict(os.environ, MUJOCO_GL=env_gl, PYTHONPATH=str(ROOT))
    return subprocess.run(
        [sys.executable, "-m", "mjship", *args], cwd=cwd, env=env, capture_output=True, text=True, timeout=120
    )


@pytest.mark.parametrize("gl", ["osmesa", "no-such-backend"])
def test_missing_gl_gives_one_clear_line_and_no_output(gl, tmp_path):
    if gl == "osmesa" and backend._loadable("osmesa"):
        pytest.skip("libOSMesa is installed here")
    out = _mjship(
        "render", "open-loop-turn", "--out", "run.mp4", "--set", "scenario.duration=10.0", env_gl=gl, cwd=tmp_path
    )
    assert out.returncode == 2, out.stderr
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("mjship: error: no OpenGL for rendering"), out.stderr
    assert "MUJOCO_GL" in lines[0] and "Traceback" not in out.stderr
    out = _mjship(
        "run", "open-loop-turn", "--out", "r", "--video", "--set", "scenario.duration=10.0", env_gl=gl, cwd=tmp_path
    )
    assert out.returncode == 2 and "no OpenGL" in out.stderr
    assert list(tmp_path.iterdir()) == []  # nothing half-written


def test_physics_still_runs_without_gl(tmp_path):
    out = _mjship(
        "run", "open-loop-turn", "--out", "r", "--set", "scenario.duration=10.0", env_gl="no-such-backend", cwd=tmp_path
    )
    assert out.returncode == 0, out.stderr
    assert (tmp_path / "r" / "log.csv").exists()


# ----------------------------------------------------------- moving parts, wake, guidance
def test_propeller_spin_is_the_integrated_thrust(moving):
    log, renderer = moving  # constant full thrust from t = 0: spin = 1.5 rev/s of video * t / speedup
    t = log.t
    np.testing.assert_allclose(renderer._spin, 1.5 * 2 * np.pi / renderer.speedup * t, rtol=1e-12, atol=1e-12)


def test_still_run_propellers_do_not_turn(still):
    log, renderer = still
    np.testing.assert_array_equal(renderer._spin, 0.0)


def test_kelvin_arms_open_at_19_47_degrees():
    from mjship.render.geoms import kelvin_arms

    s = np.linspace(0, 5, 11)
    track = np.column_stack([-s, np.zeros_like(s)])  # sailed along +x, now at the origin
    port, starboard = kelvin_arms(track, np.zeros_like(s), s)
    np.testing.assert_allclose(port[:, 1], s / (2 * math.sqrt(2)), rtol=1e-12)  # tan(asin(1/3)) = 1/(2 sqrt 2)
    np.testing.assert_allclose(starboard[:, 1], -s / (2 * math.sqrt(2)), rtol=1e-12)


class _AheadOnTheXAxis:
    """A lookahead LOS on the route y = 0: the target is ``lookahead`` ahead of the ship's projection."""

    def __init__(self, lookahead):
        self.lookahead, self.calls = lookahead, 0
        self.route = type("R", (), {"waypoints": np.array([[0.0, 0.0], [100.0, 0.0]])})()

    def reset(self):
        self.calls = 0

    def __call__(self, position, velocity):
        self.calls += 1
        return type("Out", (), {"target": (position[0] + self.lookahead, 0.0)})()


def test_los_points_replay_the_guidance(moving):
    from mjship.render.guidance import los_points, route_of

    log, renderer = moving
    controller = type("C", (), {"guidance": _AheadOnTheXAxis(2.0)})()
    points = los_points(controller, log, renderer.replay.dynamics)
    np.testing.assert_allclose(points, np.column_stack([log.column("x") + 2.0, np.zeros(len(log.t))]))
    assert controller.guidance.calls == len(log.t)
    np.testing.assert_array_equal(route_of(controller), [[0, 0], [100, 0]])
    assert los_points(object(), log, renderer.replay.dynamics) is None


def test_container_rudder_turns_by_the_logged_angle():
    from mjship.render.scene import ShipRenderer

    scenario = (
        __import__("mjship.scenario.scenario", fromlist=["load_scenario"])
        .load_scenario("container-turning-circle")
        .with_changes("scenario", duration=100.0)
    )
    log, setup = scenario.run()
    with ShipRenderer(setup.plant, log, width=160, height=120) as r:
        t = 80.0
        frame = r.render(t)
        assert frame.shape == (120, 160, 3) and r.stern is not None
        delta = float(np.interp(t, log.t, log.column("delta")))
        assert math.radians(30) < delta <= math.radians(35) + 1e-9  # hard over by then
        m, d = r.model, r.data
        blade = mujoco_id(m, "geom", "rudder_blade")
        hull = r.hull_body
        x_blade, x_hull = d.geom_xmat[blade].reshape(3, 3)[:, 0], d.xmat[hull].reshape(3, 3)
        local = x_hull.T @ x_blade  # the blade's chord direction in the hull frame
        assert math.isclose(math.atan2(local[1], local[0]), delta, abs_tol=1e-9)
        assert math.isclose(r.caption_values(t, r.replay.state(t))["rudder"], delta, rel_tol=1e-12)


def mujoco_id(model, kind, name):
    import mujoco

    return mujoco.mj_name2id(model, getattr(mujoco.mjtObj, f"mjOBJ_{kind.upper()}"), name)


# ----------------------------------------------------------- CLI
def test_cli_still_and_sheet_have_the_requested_size(tmp_path):
    from PIL import Image

    from mjship.cli.main import main

    assert (
        main(
            [
                "render",
                "open-loop-turn",
                "--out",
                str(tmp_path / "s.png"),
                "--frame",
                "120",
                "--width",
                "320",
                "--height",
                "180",
                "--set",
                "scenario.duration=150.0",
            ]
        )
        == 0
    )
    assert Image.open(tmp_path / "s.png").size == (320, 180)
    assert (
        main(
            [
                "render",
                "open-loop-turn",
                "--out",
                str(tmp_path / "sheet.png"),
                "--sheet",
                "--width",
                "330",
                "--height",
                "240",
                "--set",
                "scenario.duration=150.0",
            ]
        )
        == 0
    )
    assert Image.open(tmp_path / "sheet.png").size == (3 * 110, 3 * 80)


def test_cli_refuses_a_wrong_suffix_and_leaves_nothing(tmp_path, capsys):
    from mjship.cli.main import main

    assert main(["render", "open-loop-turn", "--out", str(tmp_path / "x.gif")]) == 2
    assert "a video is written as .mp4" in capsys.readouterr().err
    assert main(["render", "open-loop-turn", "--out", str(tmp_path / "x.png"), "--frame", "999"]) == 2
    assert list(tmp_path.iterdir()) == []


@pytest.mark.slow  # among the default suite's slowest (~10-25 s on 2 cores); CI runs it
def test_run_with_video_adds_a_decodable_video(tmp_path):
    import imageio_ffmpeg

    from mjship.cli.main import main

    out = tmp_path / "r"
    assert main(["run", "open-loop-turn", "--out", str(out), "--video", "--set", "scenario.duration=2.0"]) == 0
    meta = next(imageio_ffmpeg.read_frames(str(out / "video.mp4")))
    # 2 s at the automatic speed-up (1x) and 30 frames/s: floor(2 * 30) + 1 = 61 frames
    assert tuple(meta["size"]) == (640, 480) and abs(meta["duration"] - 61 / 30) <= 1 / 30
    assert (out / "log.csv").exists() and (out / "summary.json").exists()
