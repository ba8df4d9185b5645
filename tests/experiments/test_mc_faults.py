"""``mjship mc`` faults: a full disk stops the run at once; workers (local or Dask) die with a parent killed by
kill -9; a second run into a folder another one is writing is refused."""

from __future__ import annotations

import errno
import os
import signal
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest

from mjship.cli import main
from mjship.core.outdir import OutputError
from mjship.experiments.paper_b import mc_run

ROOT = Path(__file__).resolve().parents[2]
SHORT = ["--set", "scenario.duration=20", "--samples", "4", "--chunk", "1", "--quiet"]


def _full_disk_after(monkeypatch, good: int):
    """``save_chunk`` saves ``good`` chunks, then fails as a full disk does (leaving its temporary)."""
    real = mc_run.save_chunk
    calls = {"n": 0}

    def save(folder, result, identity=None):
        calls["n"] += 1
        if calls["n"] > good:
            folder.mkdir(parents=True, exist_ok=True)
            (folder / f".{result['name']}.tmp.npz").write_bytes(b"half")
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        real(folder, result, identity)

    monkeypatch.setattr(mc_run, "save_chunk", save)


def test_full_disk_stops_at_once_names_the_file_and_resume(tmp_path, monkeypatch, capsys):
    _full_disk_after(monkeypatch, good=1)
    out = tmp_path / "mc"
    assert main(["mc", "paper-b-mc-eight", *SHORT, "--out", str(out)]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in lines[0], lines
    assert lines[0].startswith(f"mjship: error: {out}/chunks/C")
    assert ".npz: No space left on device; 1 of 12 chunks are saved in " in lines[0]
    assert lines[0].endswith(": free some space, then continue with --resume")
    assert [p.name for p in (out / "chunks").iterdir()] == [next((out / "chunks").glob("*.npz")).name]
    assert not (out / "summary.json").exists()


@pytest.mark.slow  # ~15 s: the experiment twice (stopped and resumed, and uninterrupted)
def test_resume_after_a_full_disk_ends_as_an_uninterrupted_run(tmp_path, monkeypatch, capsys):
    """After the full disk's stop, ``--resume`` (space freed) runs the rest: the same bytes as one run in one go."""
    _full_disk_after(monkeypatch, good=3)
    part, whole = tmp_path / "part", tmp_path / "whole"
    assert main(["mc", "paper-b-mc-eight", *SHORT, "--out", str(part)]) == 2
    assert "continue with --resume" in capsys.readouterr().err
    monkeypatch.undo()  # the space is back
    assert main(["mc", "paper-b-mc-eight", *SHORT, "--out", str(part), "--resume"]) == 0
    assert main(["mc", "paper-b-mc-eight", *SHORT, "--out", str(whole)]) == 0
    for name in ("samples.csv", "table1.md"):
        assert (part / name).read_bytes() == (whole / name).read_bytes(), name
    assert sorted(p.name for p in (part / "chunks").iterdir()) == sorted(p.name for p in (whole / "chunks").iterdir())


def test_full_disk_cancels_the_pending_chunks(tmp_path, monkeypatch):
    """The chunks still queued are not computed (one worker: at most the chunk running is lost)."""
    _full_disk_after(monkeypatch, good=0)
    ran = []
    real = mc_run.run_chunk

    def counted(chunk):
        ran.append(chunk.name)
        return real(chunk)

    monkeypatch.setattr(mc_run, "run_chunk", counted)
    from mjship.experiments.paper_b.montecarlo import Experiment
    from mjship.scenario.scenario import load_scenario

    sc = load_scenario("paper-b-mc-eight").with_changes("montecarlo", chunk=1).with_changes("scenario", duration=20)
    with ThreadPoolExecutor(max_workers=1) as pool, pytest.raises(OSError, match="continue with --resume") as err:
        mc_run.run_experiment(
            Experiment.from_scenario(sc, samples=4, seed=None), tmp_path / "mc", executor=pool, progress=False
        )
    assert err.value.errno == errno.ENOSPC
    assert len(ran) <= 2  # of 12
    assert not list((tmp_path / "mc" / "chunks").glob(".*"))  # the half-saved temporary is gone


def _children(pid: int) -> list[int]:
    found = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                stat = (entry / "stat").read_text()
            except OSError:
                continue
            if int(stat.rsplit(")", 1)[1].split()[1]) == pid:
                found.append(int(entry.name))
    return found


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


def _descendants(pid: int) -> list[int]:
    found = []
    for kid in _children(pid):
        found += [kid, *_descendants(kid)]
    return found


def _has_dask() -> bool:
    try:
        import dask.distributed  # noqa: F401
    except ImportError:
        return False
    return True


@pytest.mark.slow  # ~4 s a case (Dask: ~10 s): a real mc killed with kill -9
@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
@pytest.mark.parametrize("workers", [None, "2", "dask"])
def test_workers_die_with_a_parent_killed_by_kill_9(tmp_path, workers):
    """No worker survives its parent: local process pools, and a --dask LocalCluster's workers (and the
    multiprocessing helper processes it starts)."""
    if workers == "dask" and not _has_dask():
        pytest.skip("dask.distributed is not installed (the dask extra)")
    argv = ["mc", "paper-b-mc-eight", "--samples", "200", "--chunk", "1", "--out", str(tmp_path / "mc")]
    argv += {None: [], "2": ["--workers", "2"], "dask": ["--dask", "--workers", "2"]}[workers]
    errors = tmp_path / "stderr.txt"  # what the run said, for the message of a run that never got going
    with errors.open("w") as stream:
        proc = subprocess.Popen(
            [sys.executable, "-m", "mjship", *argv],
            env=dict(os.environ, PYTHONPATH=str(ROOT)),
            stdout=subprocess.DEVNULL,
            stderr=stream,
        )
    deadline = time.monotonic() + 120
    kids: list[int] = []
    while time.monotonic() < deadline and proc.poll() is None:
        kids = _descendants(proc.pid)
        if kids and (tmp_path / "mc" / "chunks").is_dir():  # a chunk is saved: the workers are at work
            kids = _descendants(proc.pid)
            break
        time.sleep(0.1)
    if not kids:
        status = proc.poll()
        proc.kill()  # not left running behind a failed test
        proc.wait(timeout=30)
        raise AssertionError(
            f"the run never started its workers (exit status {status}, load average {os.getloadavg()}): "
            f"{errors.read_text()[-2000:]}"
        )
    assert workers != "dask" or len(kids) >= 2, kids  # both Dask workers are there
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=30)
    deadline = time.monotonic() + 15
    while time.monotonic() < deadline and any(_alive(k) for k in kids):
        time.sleep(0.1)
    left = [k for k in kids if _alive(k)]
    for k in left:  # do not leave them behind if the test fails
        os.kill(k, signal.SIGKILL)
    assert not left, f"workers {left} outlived their parent"


def _mc(*argv, cwd: Path) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "mjship", "mc", "paper-b-mc-eight", *SHORT, *argv],
        cwd=cwd,
        env=dict(os.environ, PYTHONPATH=str(ROOT)),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


@pytest.mark.slow  # ~30 s: three real mc processes and an uninterrupted run to compare with
@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="SIGSTOP/SIGCONT")
def test_a_second_mc_into_a_folder_being_written_is_refused(tmp_path):
    """Two ``mjship mc`` into one new folder at once: the second is refused (exit 2, one line naming the
    folder and the run that holds it), and so are ``--resume`` of it and the Python API; the first ends
    exactly as an uninterrupted run does (samples.csv, table1.md byte-identical)."""
    from concurrent.futures import ThreadPoolExecutor

    from mjship.experiments.paper_b.montecarlo import Experiment
    from mjship.scenario.scenario import load_scenario

    first = _mc("--workers", "1", "--out", "same", cwd=tmp_path)
    lock = tmp_path / ".same.mjship-lock"
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and first.poll() is None:
        if lock.exists() and lock.read_text().strip() == str(first.pid):
            break
        time.sleep(0.02)
    assert lock.exists(), "the first run never took its lock"
    os.kill(first.pid, signal.SIGSTOP)  # it holds the folder while the others try (no race on how long it runs)
    try:
        refusal = (
            f"--out 'same': another mjship (pid {first.pid}) is writing it now; wait until it ends, "
            "or name another folder"
        )
        for extra in ([], ["--resume"]):
            other = _mc("--out", "same", *extra, cwd=tmp_path)
            out, err = other.communicate(timeout=120)
            assert other.returncode == 2, (extra, err)
            assert err.strip().splitlines() == [f"mjship: error: {refusal}"], extra
            assert out == ""
        sc = load_scenario("paper-b-mc-eight").with_changes("scenario", duration=20).with_changes("montecarlo", chunk=1)
        experiment = Experiment.from_scenario(sc, samples=4, seed=None)
        for resume in (False, True):
            with pytest.raises(OutputError) as refused:
                mc_run.run_experiment(experiment, tmp_path / "same", resume=resume, progress=False)
            assert str(refused.value) == refusal.replace("'same'", repr(str(tmp_path / "same")))
    finally:
        os.kill(first.pid, signal.SIGCONT)
    out, err = first.communicate(timeout=300)
    assert first.returncode == 0, err
    assert "-> same/" in out
    assert not lock.exists()  # removed by its holder at the end
    mc_run.run_experiment(experiment, tmp_path / "whole", executor=ThreadPoolExecutor(2), progress=False)
    for name in ("samples.csv", "table1.md"):
        assert (tmp_path / "same" / name).read_bytes() == (tmp_path / "whole" / name).read_bytes(), name


def test_resume_of_a_folder_whose_run_has_only_taken_its_lock_names_that_run(tmp_path):
    """The window the test above can hit under load: the first run holds the lock but has not yet made the
    folder.  ``--resume`` then names that run (as it does once the folder exists), not "holds no run"; and
    with nobody holding it, a lock file left behind changes nothing (the kernel dropped the lock)."""
    from mjship.core.outdir import locked
    from mjship.experiments.paper_b.montecarlo import Experiment
    from mjship.scenario.scenario import load_scenario

    sc = load_scenario("paper-b-mc-eight").with_changes("scenario", duration=20).with_changes("montecarlo", chunk=1)
    experiment = Experiment.from_scenario(sc, samples=2, seed=None)
    out = tmp_path / "same"
    with locked(out.absolute(), text=str(out)):  # another open file description: flock conflicts in-process
        assert not out.exists()
        with pytest.raises(OutputError) as refused:
            mc_run.run_experiment(experiment, out, resume=True, progress=False)
        assert str(refused.value) == (
            f"--out {str(out)!r}: another mjship (pid {os.getpid()}) is writing it now; wait until it ends, "
            "or name another folder"
        )
    (tmp_path / ".same.mjship-lock").write_text("12345\n")  # left by a killed run: nobody holds it
    with pytest.raises(mc_run.ScenarioError, match="holds no run"):
        mc_run.run_experiment(experiment, out, resume=True, progress=False)
    assert sorted(p.name for p in tmp_path.iterdir()) == [".same.mjship-lock"]  # nothing made


def test_die_with_parent_does_nothing_in_the_main_process():
    from mjship.core.outdir import die_with_parent

    die_with_parent()  # no exit, no thread
    assert np.isfinite(1.0)
