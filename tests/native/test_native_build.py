"""Building the native plugin on first use, and the fallback when it cannot be built."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

PROBE = (
    "from mjship.scenario.scenario import load_scenario; setup = load_scenario('eight').build(); "
    "print(setup.plant.native, setup.plant.integrator)"
)


def _run(code: str, **env) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, env={**os.environ, **env}, timeout=300
    )


def test_first_use_builds_into_an_empty_cache_and_reuses_it(tmp_path):
    first = _run(PROBE, MJSHIP_NATIVE_CACHE=str(tmp_path))
    assert first.returncode == 0, first.stderr
    assert first.stdout.split() == ["True", "rk4"] and first.stderr == ""
    built = list(tmp_path.glob("mjship_native_*.so"))
    assert len(built) == 1 and not list(tmp_path.glob("*.tmp*"))
    stamp = built[0].stat().st_mtime_ns
    again = _run(PROBE, MJSHIP_NATIVE_CACHE=str(tmp_path))
    assert again.stdout.split() == ["True", "rk4"] and built[0].stat().st_mtime_ns == stamp


def test_without_a_compiler_one_line_and_the_python_path(tmp_path):
    out = _run(PROBE, MJSHIP_NATIVE_CACHE=str(tmp_path), CC=str(tmp_path / "no-such-cc"))
    assert out.returncode == 0 and out.stdout.split() == ["False", "euler"]
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and "native hydrodynamics unavailable" in lines[0] and "Python path" in lines[0]
    assert not list(tmp_path.glob("*.so"))


def test_rk4_asked_for_without_a_compiler_is_a_clear_input_error(tmp_path):
    code = (
        "import sys; from mjship.cli import main; "
        "sys.exit(main(['run', 'eight', '--out', sys.argv[1], '--set', 'scenario.integrator=rk4']))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code, str(tmp_path / "out")],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
        env={**os.environ, "MJSHIP_NATIVE_CACHE": str(tmp_path), "CC": str(tmp_path / "no-cc")},
    )
    assert out.returncode == 2, out.stderr
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and "[scenario].integrator" in lines[0] and "rk4" in lines[0]
    assert not (tmp_path / "out").exists()


def test_editing_the_shared_header_rebuilds(tmp_path, monkeypatch):
    """The library's cache key covers the headers the plugins include, not only the .c files."""
    from mjship.native import build

    src = tmp_path / "src"
    src.mkdir()
    for name in (*build.SOURCES, *build.HEADERS):
        (src / name).write_bytes((build._HERE / name).read_bytes())
    assert "hull_common.h" in build.HEADERS
    cc = tmp_path / "fake-cc"  # writes the -o file: the key, not the compiler, is under test
    cc.write_text('#!/bin/sh\nwhile [ "$1" != "-o" ]; do shift; done\necho built > "$2"\n')
    cc.chmod(0o755)
    monkeypatch.setattr(build, "_HERE", src)
    monkeypatch.setenv("MJSHIP_NATIVE_CACHE", str(tmp_path / "cache"))
    monkeypatch.setenv("CC", str(cc))
    first = build.library_path()
    assert build.library_path() == first
    header = src / "hull_common.h"
    header.write_text(header.read_text() + "\n// edited\n")
    second = build.library_path()
    assert second != first and first.exists() and second.exists()
