"""Regenerate the gallery in renders/: short, small clips and stills of shipped scenarios.

Run from the repository root: ``python renders/make_gallery.py`` (a few minutes
on two CPU cores); ``python renders/make_gallery.py STEM ...`` remakes only those
clips (and the GIF and contact sheet only with ``eight-top``).  Every file is rendered from a fresh simulation of a shipped
scenario; sizes are kept small (each file < 2 MB) so that they can live in git.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
from PIL import Image

import mjship  # noqa: F401  (chooses MUJOCO_GL=egl before mujoco is imported)
from mjship.render.video import VideoOptions, contact_sheet, make_renderer, save_png, write_video
from mjship.scenario.scenario import load_scenario, shipped_scenarios

HERE = Path(__file__).resolve().parent
CLIP = dict(width=480, height=270, fps=15.0, longest=12.0, quality="high", crf=28)

#: (file stem, scenario, camera, still time [s])
ITEMS = [
    ("eight-chase", "eight", "chase", 150.0),
    ("eight-top", "eight", "top", 400.0),
    ("container-turning-circle-top", "container-turning-circle", "top", 1200.0),
    ("container-turning-circle-chase", "container-turning-circle", "chase", 150.0),
    ("container-zigzag-10-10-chase", "container-zigzag-10-10", "chase", 300.0),
    # paper A's LOS route (enclosure LOS + Tytus chain) comes with the tytus branch; rendered once shipped
    ("paper-a-los-route-top", "paper-a-los-route", "top", 900.0),
    ("paper-a-los-route-chase", "paper-a-los-route", "chase", 900.0),
    # the sea surface follows the waves the hull felt (WMO rough, Hs 3.25 m, from the starboard bow)
    ("container-course-rough-sea-chase", "container-course-rough-sea", "chase", 300.0),
    # Fossen's Otter USV (the third vessel, mjship/vessels/otter) on its figure-eight
    ("otter-eight-chase", "otter-eight", "chase", 60.0),
    ("otter-eight-top", "otter-eight", "top", 240.0),
]


def gif(renderer, path: Path, *, camera: str, frames: int = 60, fps: float = 10.0) -> None:
    """A looping GIF of ``frames`` frames over the whole run (adaptive palette per frame)."""
    times = np.linspace(0.0, renderer.replay.t_end, frames)
    images = [Image.fromarray(renderer.render(float(t), camera=camera)).quantize(colors=96) for t in times]
    images[0].save(path, save_all=True, append_images=images[1:], duration=round(1000 / fps), loop=0, optimize=True)


def main(only: list[str]) -> int:
    runs = {}
    for stem, name, camera, still in ITEMS:
        if only and stem not in only:
            continue
        if name not in shipped_scenarios():
            print(f"skipping {stem}: no shipped scenario {name!r} here", file=sys.stderr)
            continue
        if name not in runs:
            print(f"simulating {name}", file=sys.stderr)
            runs[name] = load_scenario(name).run()
        log, setup = runs[name]
        options = VideoOptions(camera=camera, **CLIP)
        with make_renderer(setup, log, options, title=name) as renderer:
            write_video(renderer, HERE / f"{stem}.mp4", options=options)
            save_png(renderer.render(still, camera=camera), HERE / f"{stem}.png")
    if "eight" in runs:
        log, setup = runs["eight"]
        small = VideoOptions(width=320, height=180, quality="high")
        with make_renderer(setup, log, small, title="eight") as renderer:
            gif(renderer, HERE / "eight-top.gif", camera="top")
        contact_sheet(
            setup,
            log,
            HERE / "eight-sheet.png",
            options=VideoOptions(width=720, height=408, quality="high"),
            title="eight",
        )
    for path in sorted(HERE.iterdir()):
        if path.suffix in (".mp4", ".png", ".gif"):
            size = path.stat().st_size
            print(f"{path.name:40s} {size / 1e6:6.2f} MB")
            if size > 2e6:
                print(f"  {path.name} is over 2 MB", file=sys.stderr)
                return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
