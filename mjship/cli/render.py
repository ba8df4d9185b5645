"""``mjship render``: a video, a still or a contact sheet of a scenario; ``mjship run --video``."""

from __future__ import annotations

from pathlib import Path

from mjship.render import backend

SUFFIX = {"video": ".mp4", "frame": ".png", "sheet": ".png"}

#: The most video frames ``mjship render`` makes unless ``--max-frames`` allows more (10 min at 30 frames/s).
DEFAULT_MAX_FRAMES = 18_000

#: About how long one frame takes to render and encode (640x480, fast quality) [s]: the estimate's basis.
SECONDS_PER_FRAME = 0.02


def _usage(message: str):
    from mjship.cli.main import UsageError

    return UsageError(message)


def options_from_args(args):
    """:class:`~mjship.render.video.VideoOptions` from the command line (UsageError when wrong)."""
    from mjship.render.video import VideoOptions

    try:
        return VideoOptions(
            width=args.width,
            height=args.height,
            fps=args.fps,
            speedup=args.speedup,
            camera=args.camera,
            quality=args.quality,
        )
    except ValueError as err:
        raise _usage(str(err)) from None


def default_options():
    from mjship.render.video import VideoOptions

    return VideoOptions()


def check_gl(*, video: bool = True) -> None:
    """Fail early, before any simulation, when rendering (or, ``video``, encoding) cannot work."""
    if backend.select_backend() is not None:
        raise _usage(str(backend.gl_error()))
    import importlib.util

    if video and importlib.util.find_spec("imageio_ffmpeg") is None:
        raise _usage("writing videos needs imageio-ffmpeg: pip install 'mjship[video]'")


def film(setup, log, path: Path, *, kind: str, options, title: str, t: float | None = None):
    """Write the video, still (at ``t``) or contact sheet of a logged run; GL problems -> UsageError."""
    from mjship.render import video

    try:
        if kind == "frame":
            return video.render_still(setup, log, path, t, options=options, title=title)
        if kind == "sheet":
            return video.contact_sheet(setup, log, path, options=options, title=title)
        return video.render_log(setup, log, path, options=options, title=title)
    except backend.GLUnavailableError as err:
        raise _usage(str(err)) from None


def _duration_text(seconds: float) -> str:
    if seconds < 120:
        return f"{seconds:.0f} s"
    if seconds < 7200:
        return f"{seconds / 60:.0f} min"
    return f"{seconds / 3600:.3g} h"


def frame_budget(duration: float, options, *, max_frames: int | None) -> int:
    """The number of video frames a ``duration`` s run becomes; UsageError over the budget (``--max-frames``)."""
    import math

    speedup = options.speedup_for(duration)
    frames = int(math.floor(duration * options.fps / speedup + 1e-9)) + 1
    budget = DEFAULT_MAX_FRAMES if max_frames is None else max_frames
    if frames > budget:
        raise _usage(
            f"--speedup {speedup:g}: a {duration:g} s run at {options.fps:g} frames/s is {frames:.3g} frames "
            f"({_duration_text(frames / options.fps)} of video, about {_duration_text(frames * SECONDS_PER_FRAME)} "
            f"to render), over the budget of {budget:.3g} frames; raise --speedup, or pass --max-frames {frames} "
            "to render it anyway"
        )
    return frames


def cmd_render(args) -> int:
    from mjship.cli.common import _progress, scenario_from_args

    kind = "frame" if args.frame is not None else ("sheet" if args.sheet else "video")
    if args.frame is not None and args.sheet:
        raise _usage("give --frame T or --sheet, not both")
    from mjship.core.outdir import check_out_file, output_file

    out = Path(args.out)
    check_out_file(args.out, force=args.force)
    if out.suffix.lower() != SUFFIX[kind]:
        raise _usage(f"--out {args.out!r}: a {kind} is written as {SUFFIX[kind]}")
    options = options_from_args(args)
    if args.max_frames is not None and args.max_frames < 1:
        raise _usage(f"--max-frames {args.max_frames}: must be at least 1")
    scenario = scenario_from_args(args)
    duration = scenario.settings["duration"]
    if args.frame is not None and not 0 <= args.frame <= duration:
        raise _usage(f"--frame {args.frame:g}: outside the run (0 to {duration:g} s)")
    frames = frame_budget(duration, options, max_frames=args.max_frames) if kind == "video" else 0
    check_gl(video=kind == "video")
    if kind == "video":
        import sys

        print(
            f"{scenario.name}: {frames} frames to render ({_duration_text(frames / options.fps)} of video at "
            f"{options.fps:g} frames/s, {options.speedup_for(duration):g}x), about "
            f"{_duration_text(frames * SECONDS_PER_FRAME)}",
            file=sys.stderr,
        )
    with output_file(args.out, force=args.force) as tmp:
        log, setup = scenario.run(progress=_progress(scenario.name))
        info = film(setup, log, tmp, kind=kind, options=options, title=scenario.name, t=args.frame)
    if kind == "video":
        print(
            f"{scenario.name}: {info.frames} frames, {info.duration:.1f} s at {info.fps:g} frames/s "
            f"({info.speedup:g}x) -> {out}"
        )
    else:
        print(f"{scenario.name}: {kind} -> {out}")
    return 0


def add_video_options(p) -> None:
    p.add_argument("--width", type=int, default=640, help="frame width [px] (even; default 640)")
    p.add_argument("--height", type=int, default=480, help="frame height [px] (even; default 480)")
    p.add_argument("--fps", type=float, default=30.0, help="video frames per second (default 30)")
    p.add_argument(
        "--speedup",
        type=float,
        default=None,
        help="simulated seconds per video second (default: fit the run into 20 s)",
    )
    p.add_argument(
        "--max-frames",
        type=int,
        default=None,
        metavar="N",
        help=f"refuse a video of more than N frames (default {DEFAULT_MAX_FRAMES}: 10 min at 30 frames/s)",
    )
    p.add_argument(
        "--camera",
        choices=("chase", "top"),
        default="chase",
        help="chase: follow the vessel; top: the whole route from above",
    )
    p.add_argument(
        "--quality", choices=("fast", "high"), default="fast", help="high: shadows, reflections, anti-aliasing (slower)"
    )


def register(sub) -> None:
    from mjship.cli.common import add_overrides

    p = sub.add_parser("render", help="film a scenario: H.264 mp4, a still (--frame T) or a contact sheet")
    p.add_argument("scenario", help="scenario file or shipped scenario name (see 'mjship list')")
    p.add_argument("--out", required=True, help="output file: .mp4 (video) or .png (--frame, --sheet)")
    p.add_argument("--frame", type=float, default=None, metavar="T", help="write the frame at T seconds as PNG")
    p.add_argument("--sheet", action="store_true", help="write a contact sheet of the route as PNG")
    from mjship.core.outdir import add_force_argument

    add_force_argument(p, what="file")
    add_video_options(p)
    add_overrides(p)
    p.set_defaults(handler=cmd_render)
