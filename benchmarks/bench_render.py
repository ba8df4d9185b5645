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
"""

from __future__ import annotations

import argparse
import os
import platform
import tempfile
import time

import mjship  # noqa: F401  (checks a MUJOCO_GL you set before mujoco is imported; EGL is chosen at the first frame)
from mjship.render.scene import ShipRenderer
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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=30)
    parser.add_argument("--repeats", type=int, default=8)
    parser.add_argument("--scenarios", nargs="+", default=["eight", "cybership-eight-moderate-sea"])
    parser.add_argument("--qualities", nargs="+", default=["fast", "high"])
    args = parser.parse_args()
    n = args.frames
    times = [100.0 + 2.0 * k for k in range(n)]
    machine = platform.processor() or platform.machine()
    print(f"# {machine}, {os.cpu_count()} CPUs, MUJOCO_GL={os.environ.get('MUJOCO_GL')}")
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
