"""Each model folder's ``preview.png``: its ``scene.xml`` drawn by a stock ``mujoco.Renderer``.

``python -m mjship.vessels.preview [VESSEL ...]`` (default: every folder under ``models_xml/``)
writes ``models_xml/<vessel>/preview.png`` of the source tree, 960 x 540, from MuJoCo's default free
camera (the scene's ``<statistic>`` and ``<visual><global azimuth elevation>``) at the model's first
keyframe (or its rest pose), with only MuJoCo and ``mjship.plugin_library()``, as a plain MuJoCo
user would see the model.  Needs an OpenGL backend (``MUJOCO_GL=egl`` headless).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import mujoco

from mjship.core.engine import plugin_library
from mjship.core.simulate import MODELS_DIR

WIDTH, HEIGHT = 960, 540


def folders() -> list[str]:
    """The model folders under ``models_xml/`` (each holds a ``scene.xml``)."""
    return sorted(p.parent.name for p in MODELS_DIR.glob("*/scene.xml"))


def render(vessel: str):
    """The preview image of ``vessel``'s scene: ``(HEIGHT, WIDTH, 3)`` uint8."""
    mujoco.mj_loadPluginLibrary(plugin_library())
    model = mujoco.MjModel.from_xml_path(str(MODELS_DIR / vessel / "scene.xml"))
    data = mujoco.MjData(model)
    if model.nkey:
        mujoco.mj_resetDataKeyframe(model, data, 0)
    mujoco.mj_forward(model, data)
    camera = mujoco.MjvCamera()
    mujoco.mjv_defaultFreeCamera(model, camera)
    with mujoco.Renderer(model, HEIGHT, WIDTH) as renderer:
        renderer.update_scene(data, camera)
        return renderer.render()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m mjship.vessels.preview", description=__doc__.splitlines()[0])
    parser.add_argument("vessels", nargs="*", help=f"model folders (default: {' '.join(folders())})")
    args = parser.parse_args(argv)
    unknown = sorted(set(args.vessels) - set(folders()))
    if unknown:
        print(f"mjship.vessels.preview: no model folder {unknown[0]!r} (have: {', '.join(folders())})", file=sys.stderr)
        return 2
    from PIL import Image

    for vessel in args.vessels or folders():
        path = Path(MODELS_DIR / vessel / "preview.png")
        Image.fromarray(render(vessel)).save(path)
        print(f"-> {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
