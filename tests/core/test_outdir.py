"""Output folders: nothing of the user's is lost, no hidden partial folder survives any exit."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from mjship.cli import main
from mjship.core.outdir import MANIFEST, OutputError, file_digest, output_file, output_folder

SHORT = ["--set", "scenario.duration=2"]


def _hidden(folder: Path) -> list[str]:
    return [p.name for p in folder.iterdir() if ".partial-" in p.name or ".old-" in p.name]


def test_run_writes_a_manifest_of_exactly_its_files(tmp_path):
    out = tmp_path / "r"
    assert main(["run", "eight", *SHORT, "--out", str(out)]) == 0
    manifest = json.loads((out / MANIFEST).read_text())
    files = {p.relative_to(out).as_posix() for p in out.rglob("*") if p.is_file() and p.name != MANIFEST}
    assert set(manifest["files"]) == files
    for rel, entry in manifest["files"].items():
        assert entry["sha256"] == file_digest(out / rel) and entry["bytes"] == (out / rel).stat().st_size


def test_force_replaces_only_mjship_files(tmp_path, capsys):
    out = tmp_path / "r"
    assert main(["compare", "eight", "--set", "scenario.duration=1", "--out", str(out)]) == 0
    (out / "precious.txt").write_text("mine\n")
    (out / "notes").mkdir()
    (out / "notes" / "a.md").write_text("also mine\n")
    (out / "C1" / "extra.txt").write_text("mine too\n")
    old_log = (out / "C1" / "log.csv").read_text()
    assert main(["compare", "eight", "--set", "scenario.duration=2", "--out", str(out)]) == 2  # no --force
    assert "not empty" in capsys.readouterr().err
    assert main(["compare", "eight", "--set", "scenario.duration=2", "--out", str(out), "--force"]) == 0
    assert (out / "precious.txt").read_text() == "mine\n"
    assert (out / "notes" / "a.md").read_text() == "also mine\n"
    assert (out / "C1" / "extra.txt").read_text() == "mine too\n"
    new_log = (out / "C1" / "log.csv").read_text()
    assert new_log != old_log and len(new_log.splitlines()) == 1 + 21  # 2 s at 0.1 s, t = 0 included
    manifest = json.loads((out / MANIFEST).read_text())
    assert "precious.txt" not in manifest["files"] and "C1/extra.txt" not in manifest["files"]
    assert _hidden(tmp_path) == []


def test_force_refuses_a_changed_mjship_file_before_work(tmp_path, capsys):
    out = tmp_path / "r"
    assert main(["run", "eight", *SHORT, "--out", str(out)]) == 0
    (out / "summary.json").write_text('{"edited": true}\n')
    assert main(["run", "eight", *SHORT, "--out", str(out), "--force"]) == 2
    assert "summary.json was changed since mjship wrote it" in capsys.readouterr().err
    assert (out / "summary.json").read_text() == '{"edited": true}\n'


def test_force_never_overwrites_a_user_file_at_an_output_name(tmp_path):
    out = tmp_path / "r"
    out.mkdir()
    (out / MANIFEST).write_text(json.dumps({"files": {}}))
    (out / "log.csv").write_text("my own log\n")
    with pytest.raises(OutputError, match="log.csv is not mjship's"):
        with output_folder(out, force=True) as tmp:
            (tmp / "log.csv").write_text("new\n")
    assert (out / "log.csv").read_text() == "my own log\n" and _hidden(tmp_path) == []


def test_failure_leaves_nothing_not_even_created_parents(tmp_path):
    out = tmp_path / "a" / "b" / "run"
    with pytest.raises(RuntimeError):
        with output_folder(out) as tmp:
            (tmp / "x").write_text("half")
            raise RuntimeError("boom")
    assert list(tmp_path.iterdir()) == []


def test_stale_partial_of_a_dead_process_is_removed(tmp_path):
    dead = subprocess.run(
        [sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True
    ).stdout.strip()
    stale = tmp_path / f".run.partial-{dead}-abcd"
    stale.mkdir()
    (stale / "log.csv").write_text("half")
    with output_folder(tmp_path / "run") as tmp:
        (tmp / "log.csv").write_text("done")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]


def test_output_file_refuses_existing_and_replaces_with_force(tmp_path):
    target = tmp_path / "still.png"
    target.write_bytes(b"user")
    with pytest.raises(OutputError, match="file exists"):
        with output_file(target):
            pass
    with output_file(target, force=True) as tmp:
        assert tmp.suffix == ".png" and tmp.parent == tmp_path
        tmp.write_bytes(b"new")
    assert target.read_bytes() == b"new" and sorted(p.name for p in tmp_path.iterdir()) == ["still.png"]


def test_sigterm_leaves_no_partial_folder(tmp_path):
    """SIGTERM during a run: exit status 143, one line, no hidden partial folder, no output folder."""
    out = tmp_path / "run"
    proc = subprocess.Popen(
        [sys.executable, "-m", "mjship", "run", "eight", "--out", str(out)],
        stderr=subprocess.PIPE,
        stdout=subprocess.PIPE,
        text=True,
    )
    deadline = time.monotonic() + 60
    while not _hidden(tmp_path) and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.05)
    assert _hidden(tmp_path), "the run never started writing"
    time.sleep(0.3)  # well inside the 400 s simulation
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 143
    assert err.strip().splitlines()[-1] == "mjship: terminated (SIGTERM); no partial output left"
    assert "Traceback" not in err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.skipif(os.geteuid() == 0, reason="root can write anywhere")
def test_unwritable_parent_is_refused(tmp_path, capsys):
    locked = tmp_path / "locked"
    locked.mkdir(mode=0o500)
    assert main(["run", "eight", *SHORT, "--out", str(locked / "x")]) == 2
    assert "permission denied" in capsys.readouterr().err
