"""A resumed Monte Carlo is never silently wrong (issue 24): every chunk file records which chunk of
which experiment it is, and ``mjship mc --resume`` checks them all before it runs anything.

A chunk file that is not its chunk (another chunk of the same run copied over it, another
experiment's, one written before chunks recorded this) or cannot be read (truncated, empty,
garbage, a foreign .npz, pickled objects) is refused: one line naming the file and what to do,
exit status 2, no file of the folder changed.  Deleting the file named and resuming then ends
byte-identical to an uninterrupted run.

The chunk files are real ones, from one small run (4 samples of C1 and C3 in chunks of 2, 10 s).
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from mjship.cli.main import main
from mjship.experiments.paper_b.montecarlo import load_chunk, save_chunk

SCENARIO = """\
[scenario]
name = "mc-integrity"
duration = 10.0
timestep = 0.1
control_period = 0.1
seed = 11

[vessel]
model = "cybership"
params = "lefeber"
scale = 1.15

[controller]
type = "linear_algebra"
nominal = "lefeber"
integrators = 1
roots = [0.9]

[reference]
type = "eight"
a = 4.0
b = 2.0
period = 400.0

[initial]
x = -0.5
y = -0.5

[disturbance]
type = "paper_b"

[montecarlo]
integrators = [0, 2]
samples = 4
chunk = 2
sample_disturbance_seeds = true
"""

#: The outputs of a finished run: removed to make the copy look interrupted after its last chunk.
FINISHED = ("samples.csv", "summary.json", "table1.md", "fig3.png")


def _mc(folder: Path, scenario: Path, *extra: str) -> list[str]:
    return ["mc", str(scenario), "--out", str(folder), "--quiet", "--workers", "1", *extra]


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """An uninterrupted run ("whole") and another experiment's (seed 12), through the CLI."""
    base = tmp_path_factory.mktemp("mc-integrity")
    scenario = base / "mc.toml"
    scenario.write_text(SCENARIO)
    assert main(_mc(base / "whole", scenario)) == 0
    assert main(_mc(base / "other", scenario, "--seed", "12")) == 0
    names = sorted(p.name for p in (base / "whole" / "chunks").iterdir())
    assert names == ["C1-000000.npz", "C1-000002.npz", "C3-000000.npz", "C3-000002.npz"]
    return base


def _interrupted_copy(runs: Path, tmp_path: Path) -> Path:
    """The whole run as an interruption after its last chunk would leave it (chunks, run.json, no outputs)."""
    part = tmp_path / "part"
    shutil.copytree(runs / "whole", part)
    for name in FINISHED:
        (part / name).unlink()
    shutil.copy(runs / "whole" / "samples.csv", part / "samples.partial.csv")
    return part


def _snapshot(folder: Path) -> dict:
    return {str(p.relative_to(folder)): (p.read_bytes() if p.is_file() else "dir") for p in sorted(folder.rglob("*"))}


def _write(path: Path, data: bytes) -> None:
    path.unlink()
    path.write_bytes(data)


def _replaced_by_c3(part, runs):
    shutil.copy(part / "chunks" / "C3-000000.npz", part / "chunks" / "C1-000000.npz")


def _replaced_by_next(part, runs):
    shutil.copy(part / "chunks" / "C1-000002.npz", part / "chunks" / "C1-000000.npz")


def _other_experiment(part, runs):
    shutil.copy(runs / "other" / "chunks" / "C1-000000.npz", part / "chunks" / "C1-000000.npz")


def _old_format(part, runs):
    """As the previous mjship wrote it: name, label, p and anti_windup only in its meta."""
    path = part / "chunks" / "C1-000000.npz"
    r = load_chunk(path)
    old = {k: v for k, v in r.items() if k not in ("format", "run", "index", "start", "stop")}
    path.unlink()
    save_chunk(path.parent, old)


def _truncated(part, runs):
    path = part / "chunks" / "C1-000000.npz"
    _write(path, path.read_bytes()[: path.stat().st_size // 2])


def _empty(part, runs):
    _write(part / "chunks" / "C1-000000.npz", b"")


def _garbage(part, runs):
    _write(part / "chunks" / "C1-000000.npz", np.random.default_rng(0).bytes(3000))


def _foreign_npz(part, runs):
    path = part / "chunks" / "C1-000000.npz"
    path.unlink()
    np.savez(path, weights=np.arange(12.0).reshape(3, 4))


def _pickled_objects(part, runs):
    path = part / "chunks" / "C1-000000.npz"
    path.unlink()
    np.savez(path, meta='{"name": "C1-000000"}', sample=np.array([{"a": 1}, None], dtype=object))


CASES = [
    # (id, how the chunk file is spoilt, what the one line says besides the file's name)
    (
        "replaced-by-another-controllers-chunk",
        _replaced_by_c3,
        "holds chunk C3-000000 (C3, samples 0..1), not "
        "C1-000000 (C1, samples 0..1); delete it and --resume recomputes it",
    ),
    ("replaced-by-the-next-chunk", _replaced_by_next, "holds chunk C1-000002 (C1, samples 2..3), not C1-000000"),
    ("another-experiments-chunk", _other_experiment, "a chunk of another experiment"),
    ("written-by-an-older-mjship", _old_format, "written by an older mjship"),
    ("truncated", _truncated, "not a usable chunk file (truncated or corrupt .npz archive"),
    ("empty", _empty, "not a usable chunk file (an empty file); delete it and --resume recomputes it"),
    ("garbage", _garbage, "not a usable chunk file (not a .npz archive)"),
    ("foreign-npz", _foreign_npz, "not a usable chunk file (a .npz archive of something else: no chunk meta)"),
    ("pickled-objects", _pickled_objects, "it holds pickled Python objects, which are never loaded"),
]


@pytest.mark.slow  # among the default suite's slowest (~10-25 s on 2 cores); CI runs it
@pytest.mark.parametrize("spoil, fragment", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_a_bad_chunk_file_is_refused_in_one_line_and_nothing_changes(runs, tmp_path, capsys, spoil, fragment):
    part = _interrupted_copy(runs, tmp_path)
    spoil(part, runs)
    before = _snapshot(part)
    capsys.readouterr()
    assert main(_mc(part, runs / "mc.toml", "--resume")) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and captured.out == "", captured
    assert lines[0].startswith(f"mjship: error: --resume: {part / 'chunks' / 'C1-000000.npz'}: "), lines[0]
    assert fragment in lines[0], lines[0]
    assert "Traceback" not in captured.err
    assert _snapshot(part) == before  # nothing written, renamed or removed (not even samples.partial.csv)
    # what the line says to do: delete the file, resume, and the run is the uninterrupted one
    (part / "chunks" / "C1-000000.npz").unlink()
    assert main(_mc(part, runs / "mc.toml", "--resume")) == 0
    for name in ("samples.csv", "summary.json", "table1.md"):
        assert (part / name).read_bytes() == (runs / "whole" / name).read_bytes(), name


def test_every_bad_chunk_file_is_checked_before_work_starts(runs, tmp_path, capsys):
    """The first bad file is named, and the count of the others; no chunk is run meanwhile."""
    part = _interrupted_copy(runs, tmp_path)
    (part / "chunks" / "C1-000002.npz").unlink()  # a chunk still to run: it must not be run
    _empty(part, runs)
    spoilt = part / "chunks" / "C3-000002.npz"
    _write(spoilt, b"\x00" * 100)
    before = _snapshot(part)
    capsys.readouterr()
    assert main(_mc(part, runs / "mc.toml", "--resume")) == 2
    line = capsys.readouterr().err.strip()
    assert "\n" not in line and f"{part / 'chunks' / 'C1-000000.npz'}: not a usable chunk file (an empty file)" in line
    assert line.endswith("(1 more chunk file is not usable either: C3-000002.npz)"), line
    assert _snapshot(part) == before and not (part / "chunks" / "C1-000002.npz").exists()


@pytest.mark.slow  # among the default suite's slowest (~10-25 s on 2 cores); CI runs it
def test_a_bad_chunk_file_through_the_command_line_is_no_traceback(runs, tmp_path):
    """The installed command, a truncated chunk: stderr is the one line, exit status 2."""
    part = _interrupted_copy(runs, tmp_path)
    _truncated(part, runs)
    before = _snapshot(part)
    argv = [sys.executable, "-m", "mjship", *_mc(part, runs / "mc.toml", "--resume")]
    done = subprocess.run(argv, capture_output=True, text=True, timeout=120)
    assert done.returncode == 2, done.stderr
    assert done.stderr.count("\n") == 1 and "Traceback" not in done.stderr, done.stderr
    assert done.stderr.startswith(f"mjship: error: --resume: {part / 'chunks' / 'C1-000000.npz'}: not a usable")
    assert _snapshot(part) == before


def test_chunk_files_record_their_identity(runs):
    """Each file says which experiment (run.json's hash), chunk, controller and samples it holds."""
    import json

    from mjship.experiments.paper_b.montecarlo import CHUNK_FORMAT, run_id

    run = json.loads((runs / "whole" / "run.json").read_text())
    seen = []
    for path in sorted((runs / "whole" / "chunks").glob("*.npz")):
        r = load_chunk(path)
        assert r["format"] == CHUNK_FORMAT and r["run"] == run_id(run) and r["name"] == path.stem
        assert list(r["sample"]) == list(range(r["start"], r["stop"]))
        seen.append((r["index"], r["label"], r["start"], r["stop"]))
    assert sorted(seen) == [(0, "C1", 0, 2), (1, "C1", 2, 4), (2, "C3", 0, 2), (3, "C3", 2, 4)]
    other = json.loads((runs / "other" / "run.json").read_text())
    assert load_chunk(runs / "other" / "chunks" / "C1-000000.npz")["run"] == run_id(other) != run_id(run)


def test_a_clean_resume_is_byte_identical(runs, tmp_path):
    """Every chunk file intact, or some missing: --resume ends as the uninterrupted run."""
    part = _interrupted_copy(runs, tmp_path)
    (part / "chunks" / "C3-000000.npz").unlink()
    assert main(_mc(part, runs / "mc.toml", "--resume")) == 0
    for name in ("samples.csv", "summary.json", "table1.md"):
        assert (part / name).read_bytes() == (runs / "whole" / name).read_bytes(), name
    assert not (part / "samples.partial.csv").exists()
