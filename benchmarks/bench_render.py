"""Frames per second of mjship's offscreen renderer at 640x480 (EGL; Mesa llvmpipe on a CPU).

Measures, for each quality preset with and without the stern inset, the best of
``--repeats`` timed batches of ``--frames`` frames of the figure-eight run in calm
water (``eight``) and in a WMO moderate sea (``cybership-eight-moderate-sea``: the
height-field sea surface refilled and re-uploaded every frame; also drawn on the flat
sea, to isolate the surface's cost) (chase
camera; the best batch, because the machine is shared and the others' load only
ever slows a batch down):

* ``gl``      -- scene update, overlay geoms, MuJoCo render and pixel read-back;
* ``frame``   -- the same plus the caption strip (what a video frame costs);
* ``encode``  -- frames rendered and piped to ffmpeg (H.264), i.e. render + encode.

Usage: ``python benchmarks/bench_render.py [--frames 30] [--repeats 8] [--scenarios NAME ...] [--qualities fast high]``.

``--like-for-like`` measures instead mjship's frame (``gl``, without the stern inset) against
a stock ``mujoco.Renderer`` drawing the very same scene: a deep copy of mjship's render model
(its offscreen buffer, multisampling, clip planes and water texture), the same shadow and
reflection flags, and per frame ``update_scene`` with an ``MjData`` and camera prepared
beforehand, then the overlay geoms mjship added to that frame pasted into its scene as one
block of ``mjvGeom`` records.  The GL work is thus equal (the script checks that the two
frames are the same pixels); what differs is mjship's per-frame work: replaying the log
(interpolation, ``mj_forward``), the camera, the overlay geoms and their Python.  Timed
batches of the two alternate; each figure is the best batch; the load average is printed.
Below each row, mjship's frame timed part by part (replay, camera, scene update, propeller
blades, overlays, GL render and read-back; each the best batch) says where its time goes.
"""

from __future__ import annotations

import argparse
import copy
import os
import platform
import tempfile
import time

import mjship  # noqa: F401  (checks a MUJOCO_GL you set before mujoco is imported; EGL is chosen at the first frame)
from mjship.render import geoms
from mjship.render.scene import QUALITY, ShipRenderer
from mjship.render.sea import waves_of
from mjship.render.video import VideoOptions, write_video
from mjship.scenario.scenario import load_scenario


def best_rate(fn, frames: int, repeats: int) -> float:
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - start)
    return frames / best


def load() -> str:
    """The 1, 5 and 15 minute load averages (other jobs on the machine)."""
    return " ".join(f"{x:.2f}" for x in os.getloadavg())


def like_for_like(name: str, log, setup, quality: str, times: list[float], repeats: int) -> None:
    """One row: mjship's frames/s and a stock renderer's on the same scenes (see the module docstring)."""
    import mujoco
    import numpy as np

    lay = geoms.layout()
    with ShipRenderer(
        setup.plant, log, width=640, height=480, quality=quality, speedup=20.0, title=name, stern_view=False
    ) as r:
        model = copy.deepcopy(r.model)  # mjship's render model, as its renderer holds it
        stock = mujoco.Renderer(model, r.height, r.width)
        shadow, reflection, _ = QUALITY[quality]
        stock.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = shadow
        stock.scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = reflection
        frames = []  # (data, camera, overlay records, mjship's pixels) of each frame
        for t in times:
            pixels = r.render(t, caption=False).copy()
            scn = r.renderer.scene
            data, camera = copy.deepcopy(r.data), mujoco.MjvCamera()
            camera.type = r.camera.type
            camera.lookat[:], camera.distance = r.camera.lookat, r.camera.distance
            camera.azimuth, camera.elevation = r.camera.azimuth, r.camera.elevation
            stock.update_scene(data, camera)
            first = stock.scene.ngeom  # the geoms MuJoCo makes of the model; mjship's overlays follow
            if not np.array_equal(lay.records(scn, 0, first), lay.records(stock.scene, 0, first)):
                raise RuntimeError(f"t = {t}: the stock scene's model geoms differ from mjship's")
            frames.append((data, camera, lay.records(scn, first, scn.ngeom - first).copy(), pixels))
        geoms_per_frame = np.mean([first + len(f[2]) for f in frames])

        def draw(data, camera, overlays):
            stock.update_scene(data, camera)
            geoms.add_block(stock.scene, overlays)
            return stock.render()

        equal = all(np.array_equal(draw(*f[:3]), f[3]) for f in frames)

        def mjship_batch():
            for t in times:
                r.render(t, caption=False)

        def stock_batch():
            for f in frames:
                draw(*f[:3])

        n = len(times)
        before = load()
        best_m = best_s = float("inf")
        for _ in range(repeats):  # alternating batches: both see the same load
            for fn, which in ((mjship_batch, "m"), (stock_batch, "s")):
                start = time.perf_counter()
                fn()
                elapsed = time.perf_counter() - start
                if which == "m":
                    best_m = min(best_m, elapsed)
                else:
                    best_s = min(best_s, elapsed)
        stock.close()
        parts = frame_parts(r, times, repeats)
    extra = 1e3 * (best_m - best_s) / n
    print(
        f"| {name} | {quality} | {geoms_per_frame:.0f} | {n / best_m:.1f} | {n / best_s:.1f} | "
        f"{best_s / best_m:.2f} | {extra:.2f} | {'yes' if equal else 'NO'} | {before}; {load()} |",
        flush=True,
    )
    print(f"#   {name}, {quality}: parts of mjship's frame [ms] " + ", ".join(f"{k} {v:.2f}" for k, v in parts.items()))


def frame_parts(r: ShipRenderer, times: list[float], repeats: int) -> dict[str, float]:
    """mjship's frame (``render(t, caption=False)``, no inset) step by step [ms a frame], each the best batch."""
    best: dict[str, float] = {}
    for _ in range(repeats):
        total = dict.fromkeys(("replay", "camera", "update_scene", "blades", "overlays", "GL render"), 0.0)
        for t in times:
            t0 = time.perf_counter()
            state = r._set_state(t)
            t1 = time.perf_counter()
            r._set_camera("chase", t, state)
            t2 = time.perf_counter()
            r.renderer.update_scene(r.data, r.camera)
            t3 = time.perf_counter()
            r._moving_parts(r.renderer.scene, t)
            t4 = time.perf_counter()
            r._overlays(r.renderer.scene, t, state, "chase")
            t5 = time.perf_counter()
            r.renderer.render()
            t6 = time.perf_counter()
            for key, dt in zip(total, (t1 - t0, t2 - t1, t3 - t2, t4 - t3, t5 - t4, t6 - t5), strict=True):
                total[key] += dt
        for key, value in total.items():
            best[key] = min(best.get(key, float("inf")), 1e3 * value / len(times))
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=30)
    parser.add_argument("--repeats", type=int, default=8)
    parser.add_argument("--scenarios", nargs="+", default=["eight", "cybership-eight-moderate-sea"])
    parser.add_argument("--qualities", nargs="+", default=["fast", "high"])
    parser.add_argument(
        "--like-for-like", action="store_true", help="mjship's frames against a stock mujoco.Renderer's, same scenes"
    )
    args = parser.parse_args()
    n = args.frames
    times = [100.0 + 2.0 * k for k in range(n)]
    machine = platform.processor() or platform.machine()
    import mujoco
    import numpy

    print(
        f"# {machine}, {os.cpu_count()} CPUs, MUJOCO_GL={os.environ.get('MUJOCO_GL')}, "
        f"mujoco {mujoco.__version__}, numpy {numpy.__version__}, Python {platform.python_version()}, load average {load()}"
    )
    if args.like_for_like:
        print(
            "| run | quality | scene geoms per frame | mjship frames/s | stock mujoco.Renderer frames/s | ratio | "
            "mjship's extra ms per frame | same pixels | load average (start; end) |"
        )
        print("|---|---|---|---|---|---|---|---|---|")
        for name in args.scenarios:
            log, setup = load_scenario(name).run()
            for quality in args.qualities:
                like_for_like(name, log, setup, quality, times, args.repeats)
        return
    print("| sea | quality | stern inset | gl frames/s | frame (+caption) frames/s | render + encode frames/s |")
    print("|---|---|---|---|---|---|")
    runs = {name: load_scenario(name).run() for name in args.scenarios}
    cases = [(name, False) for name in runs] + [(name, True) for name in runs if waves_of(runs[name][1].load)]
    for quality, inset in (("fast", False), ("fast", True), ("high", False), ("high", True)):
        if quality not in args.qualities:
            continue
        for name, draw in cases:  # side by side: the same load on the machine
            log, setup = runs[name]
            waves = waves_of(setup.load) if draw else None  # a wavy run drawn on a flat sea, then its own sea
            with ShipRenderer(
                setup.plant,
                log,
                width=640,
                height=480,
                quality=quality,
                speedup=20.0,
                title=name,
                stern_view=inset,
                waves=waves,
            ) as r:
                r.render(0.0)  # warm-up: texture upload, shaders
                gl = best_rate(lambda: [r.render(t, caption=False) for t in times], n, args.repeats)
                frame = best_rate(lambda: [r.render(t) for t in times], n, args.repeats)
                # n frames: a run of n * speedup / fps seconds (the log is 400 s long)
                opts = VideoOptions(fps=30.0, speedup=400.0 * 30.0 / (n - 1), quality=quality)
                with tempfile.TemporaryDirectory() as tmp:
                    encode = best_rate(
                        lambda: write_video(r, os.path.join(tmp, "b.mp4"), options=opts, progress=False),
                        n,
                        args.repeats,
                    )
            sea = f"{name}: " + ("sea surface" if waves is not None else "flat sea")
            print(
                f"| {sea} | {quality} | {'yes' if inset else 'no'} | {gl:.1f} | {frame:.1f} | {encode:.1f} |",
                flush=True,
            )


if __name__ == "__main__":
    main()
