"""What the installed distribution promises: version, licence, typing marker, optional extras."""

import importlib.metadata as md
import sys
from importlib import resources

import pytest

import mjship


def test_version_and_licence_come_from_the_distribution():
    assert mjship.__version__ == md.version("mjship")
    meta = md.metadata("mjship")
    assert meta["License-Expression"] == "Apache-2.0"
    extras = set(meta.get_all("Provides-Extra"))
    assert {"video", "gym", "dask", "test"} <= extras
    requires = md.requires("mjship")
    assert not any(r.startswith("imageio-ffmpeg") and "extra" not in r for r in requires)  # video is optional
    assert any(r.replace(" ", "").startswith("mujoco<5,>=3.3.6") or r.replace(" ", "").startswith("mujoco>=3.3.6")
               for r in requires)


def test_py_typed_is_shipped():
    assert resources.files("mjship").joinpath("py.typed").is_file()


def test_without_imageio_ffmpeg_the_video_paths_say_which_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "imageio_ffmpeg", None)  # import fails as if not installed
    from mjship.cli import UsageError
    from mjship.cli import render as commands
    from mjship.render import video
    with pytest.raises(UsageError, match=r"^writing videos needs imageio-ffmpeg: pip install 'mjship\[video\]'$"):
        commands.check_gl(video=True)
    with pytest.raises(ImportError, match=r"pip install 'mjship\[video\]'"):
        video.write_video(None, "x.mp4", options=None)
