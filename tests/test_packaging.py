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
    assert any(
        r.replace(" ", "").startswith("mujoco<5,>=3.3.6") or r.replace(" ", "").startswith("mujoco>=3.3.6")
        for r in requires
    )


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


def test_controllers_install_as_a_subpackage_only():
    """controllers/ is shipped as mjship.controllers: a top-level `controllers` (a name taken on the
    package index) is neither installed by mjship nor needed by it."""
    # The installed wheel's RECORD (a source checkout's mjship.egg-info, first on sys.path, lists the tree).
    dists = [d for d in md.distributions() if d.metadata["Name"] == "mjship" and str(d._path).endswith(".dist-info")]
    files = [f for d in dists for f in (d.files or [])]
    installed = {f.parts[0] for f in files if f.suffix == ".py"}
    if "mjship" not in installed:
        pytest.skip("an editable install lists no package files")
    assert "controllers" not in installed
    assert any(f.parts[:2] == ("mjship", "controllers") and f.name == "tytus.py" for f in files)
    import mjship.controllers.tytus as tytus

    assert tytus.__name__ == "mjship.controllers.tytus"
    assert not any(name == "controllers" or name.startswith("controllers.") for name in sys.modules)


def test_the_native_plugins_headers_are_package_data():
    """Every file a plugin's C source includes with quotes ships with it (the build compiles the installed copy)."""
    import fnmatch
    import re
    import tomllib
    from pathlib import Path

    native = resources.files("mjship.native")  # the installed (or checked-out) package's own sources
    included = {
        name
        for source in native.iterdir()
        if source.name.endswith(".c")
        for name in re.findall(r'^#include "([^"]+)"', source.read_text(), flags=re.M)
    }
    assert "hull_common.h" in included
    for name in included:
        assert native.joinpath(name).is_file()
    pyproject = Path(__file__).resolve().parent.parent / "pyproject.toml"
    if pyproject.is_file():  # in the source tree (the floors run copies tests/ outside it)
        patterns = tomllib.loads(pyproject.read_text())["tool"]["setuptools"]["package-data"]["mjship.native"]
        for name in included:
            assert any(fnmatch.fnmatch(name, p) for p in patterns), name
    dists = [d for d in md.distributions() if d.metadata["Name"] == "mjship" and str(d._path).endswith(".dist-info")]
    files = {f.as_posix() for d in dists for f in (d.files or [])}
    if any(f.startswith("mjship/") and f.endswith(".py") for f in files):  # an installed wheel's RECORD
        assert {f"mjship/native/{name}" for name in included} <= files
