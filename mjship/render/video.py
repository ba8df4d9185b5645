"""Videos, stills and contact sheets of runs: H.264 mp4 through imageio-ffmpeg, PNG through Pillow.

A run is simulated once (:meth:`mjship.scenario.scenario.Scenario.run`), then replayed
at the video's frame times only: ``n = floor(duration fps / speedup) + 1``
frames, so a 600 s manoeuvre at the automatic speed-up (a 1-2-5 step that keeps
the video within 20 s) is a 20 s clip.  Rendering and encoding overlap: ffmpeg
runs in its own process.  Every file is written all-or-nothing.
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
import os
import re
import sys
import tempfile
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw, ImageFont
from tqdm import tqdm

from mjship.core.progress import stream as progress_stream
from mjship.render.replay import auto_speedup, frame_times
from mjship.render.scene import CAMERAS, QUALITY, ShipRenderer


@dataclasses.dataclass(frozen=True)
class VideoOptions:
    """How to film a run.

    Attributes
    ----------
    width, height : frame size [px], even (H.264 with 4:2:0 chroma needs it).
    fps : frames per second of the video.
    speedup : simulated seconds per video second; None picks :func:`auto_speedup`.
    longest : the longest video [s] the automatic speed-up aims for.
    camera : "chase" (follows the vessel) or "top" (frames the whole route).
    quality : "fast" or "high" (shadows, reflections, multisampling).
    crf : H.264 constant rate factor (lower: better and bigger).
    """

    width: int = 640
    height: int = 480
    fps: float = 30.0
    speedup: float | None = None
    longest: float = 20.0
    camera: str = "chase"
    quality: str = "fast"
    crf: int = 23

    def __post_init__(self):
        for name in ("width", "height"):
            value = getattr(self, name)
            if not isinstance(value, int) or not 16 <= value <= 4096 or value % 2:
                raise ValueError(f"{name} must be an even number of pixels in 16..4096, got {value!r}")
        if not (math.isfinite(self.fps) and 0 < self.fps <= 240):
            raise ValueError(f"fps must be in (0, 240], got {self.fps!r}")
        if self.speedup is not None and not (math.isfinite(self.speedup) and self.speedup > 0):
            raise ValueError(f"speedup must be a positive number, got {self.speedup!r}")
        if self.camera not in CAMERAS:
            raise ValueError(f"camera must be one of {', '.join(CAMERAS)}, got {self.camera!r}")
        if self.quality not in QUALITY:
            raise ValueError(f"quality must be one of {', '.join(QUALITY)}, got {self.quality!r}")

    def speedup_for(self, duration: float) -> float:
        return self.speedup if self.speedup is not None else auto_speedup(duration, longest=self.longest)


@dataclasses.dataclass(frozen=True)
class VideoInfo:
    """What a written video holds: ``frames`` frames at ``fps``, i.e. ``duration = frames / fps`` [s]."""

    path: Path
    frames: int
    fps: float
    speedup: float

    @property
    def duration(self) -> float:
        return self.frames / self.fps


@contextlib.contextmanager
def atomic_file(path: str | Path):
    """Yield a temporary path beside ``path`` (same suffix) that becomes ``path`` only on success.

    The temporary is ``.STEM.partial-PID-XXXX.SUFFIX`` (the pattern :mod:`mjship.core.outdir` cleans up
    after a killed process).  ``path`` already such a temporary of this process (the CLI's
    :func:`~mjship.core.outdir.output_file`) is written directly: no temporary of a temporary.
    """
    path = Path(path)
    if re.match(rf"^\..+\.partial-{os.getpid()}-", path.name):
        yield path
        return
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.stem}.partial-{os.getpid()}-", suffix=path.suffix, dir=path.parent)
    os.close(fd)
    try:
        yield Path(tmp)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def make_renderer(setup, log, options: VideoOptions, *, title: str, width=None, height=None, **kwargs):
    """A :class:`ShipRenderer` of the run ``setup`` made, with its LOS points, route and waves if it has any."""
    from mjship.render.guidance import los_points, route_of
    from mjship.render.sea import waves_of

    kwargs.setdefault("waves", waves_of(setup.load))  # the sea the hull felt (None: calm water)
    return ShipRenderer(
        setup.plant,
        log,
        width=width or options.width,
        height=height or options.height,
        quality=options.quality,
        speedup=options.speedup_for(float(log.t[-1])),
        title=title,
        los=los_points(setup.controller, log, setup.plant.dynamics),
        path=route_of(setup.controller),
        **kwargs,
    )


def write_video(renderer: ShipRenderer, path: str | Path, *, options: VideoOptions, progress: bool = True) -> VideoInfo:
    """Render ``renderer``'s run at the video frame times and encode it to ``path`` (H.264 mp4).

    The frame size is the renderer's; fps and speed-up are ``options``'.
    """
    try:
        import imageio_ffmpeg
    except ImportError:
        raise ImportError("writing videos needs imageio-ffmpeg: pip install 'mjship[video]'") from None

    speedup = options.speedup_for(renderer.replay.t_end)
    times = frame_times(renderer.replay.t_end, fps=options.fps, speedup=speedup)
    path = Path(path)
    with atomic_file(path) as tmp:
        writer = imageio_ffmpeg.write_frames(
            str(tmp),
            (renderer.width, renderer.height),
            fps=options.fps,
            codec="libx264",
            pix_fmt_out="yuv420p",
            quality=None,
            macro_block_size=2,
            ffmpeg_log_level="error",
            output_params=["-crf", str(options.crf), "-preset", "veryfast", "-movflags", "+faststart"],
        )
        writer.send(None)  # start ffmpeg
        try:
            shown = re.sub(r"^\.(.+)\.partial-\d+-[^.]+(\.\w+)$", r"\1\2", path.name)  # the name it will get
            for t in tqdm(
                times,
                desc=f"render {shown}",
                unit="frame",
                leave=False,
                disable=not progress,
                file=progress_stream(),  # one line per state outside a terminal
                mininterval=0.1 if sys.stderr.isatty() else 10.0,
                delay=0.0 if sys.stderr.isatty() else 5.0,
            ):
                writer.send(np.ascontiguousarray(renderer.render(float(t), camera=options.camera)))
        finally:
            writer.close()
    return VideoInfo(path, len(times), options.fps, speedup)


def render_log(
    setup, log, path: str | Path, *, options: VideoOptions = VideoOptions(), title: str = "", progress: bool = True
) -> VideoInfo:
    """Film the logged run of ``setup`` (a :class:`~mjship.scenario.scenario.Setup`) into an mp4 at ``path``."""
    with make_renderer(setup, log, options, title=title) as renderer:
        return write_video(renderer, path, options=options, progress=progress)


def render_video(
    scenario, path: str | Path, *, options: VideoOptions = VideoOptions(), progress: bool = True
) -> VideoInfo:
    """Run ``scenario`` (a :class:`~mjship.scenario.scenario.Scenario`) and film it into ``path``."""
    log, setup = scenario.run()
    return render_log(setup, log, path, options=options, title=scenario.name, progress=progress)


def save_png(frame: np.ndarray, path: str | Path) -> None:
    with atomic_file(path) as tmp:
        Image.fromarray(frame).save(tmp, format="PNG", optimize=True)


def render_still(
    setup, log, path: str | Path, t: float, *, options: VideoOptions = VideoOptions(), title: str = ""
) -> None:
    """One frame at simulation time ``t`` [s] as a PNG."""
    if not (0 <= t <= float(log.t[-1])):
        raise ValueError(f"frame time {t:g} s lies outside the run (0 to {float(log.t[-1]):g} s)")
    with make_renderer(setup, log, options, title=title) as renderer:
        save_png(renderer.render(t, camera=options.camera), path)


def contact_sheet(
    setup,
    log,
    path: str | Path,
    *,
    options: VideoOptions = VideoOptions(),
    title: str = "",
    columns: int = 3,
    rows: int = 3,
) -> np.ndarray:
    """A grid of frames along the route as a PNG: the whole route from above, then chase views.

    The first tile is the top-down view at the end of the run (the whole wake);
    the others are chase views at evenly spaced times.  Each tile is
    ``options.width / columns`` by ``options.height / rows`` pixels (made even).
    Returns the sheet, (rows * tile_h, columns * tile_w, 3) uint8.
    """
    if columns < 1 or rows < 1 or columns * rows < 2:
        raise ValueError(f"a contact sheet needs at least 2 tiles, got {columns} x {rows}")
    tile_w, tile_h = options.width // columns // 2 * 2, options.height // rows // 2 * 2
    t_end = float(log.t[-1])
    times = np.linspace(0.0, t_end, columns * rows - 1)
    sheet = np.zeros((rows * tile_h, columns * tile_w, 3), np.uint8)
    with make_renderer(
        setup,
        log,
        options,
        title="",
        width=tile_w,
        height=tile_h,
        caption_fields=("t", "cross_track"),
        stern_view=False,
    ) as renderer:
        tiles = [renderer.render(t_end, camera="top")] + [renderer.render(float(t), camera="chase") for t in times]
    for k, tile in enumerate(tiles):
        r, c = divmod(k, columns)
        sheet[r * tile_h : (r + 1) * tile_h, c * tile_w : (c + 1) * tile_w] = tile
    if title:
        image = Image.fromarray(sheet)
        font = ImageFont.load_default(size=max(10, tile_h // 12))
        ImageDraw.Draw(image).text((6, 4), title, font=font, fill=(255, 255, 255))
        sheet = np.asarray(image)
    save_png(sheet, path)
    return sheet
