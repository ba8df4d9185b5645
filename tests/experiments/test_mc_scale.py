"""The Monte Carlo output stage scales: streamed samples.csv, small chunk files, bounded memory,
a bounded fig3, and a default chunk size that leaves work for every worker (issue 11, item 5)."""

import json
import subprocess
import sys
import textwrap
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest

from mjship.experiments.paper_b import mc_plots, mc_run
from mjship.experiments.paper_b.mc_run import Interrupted, run_experiment
from mjship.experiments.paper_b.montecarlo import (
    CHUNKS_PER_WORKER,
    MAX_CHUNK,
    default_chunk,
    executor_workers,
    fig3_stride,
    kept_samples,
    load_chunk,
)
from tests.experiments.test_montecarlo import InterruptingExecutor, small


@pytest.mark.parametrize(
    "samples, variants, workers",
    [(1000, 3, 2), (7, 2, 2), (1000, 3, 32), (100000, 3, 2), (1000, 1, 3), (10, 3, 4), (3, 1, 8), (640, 2, 16)],
)
def test_default_chunk_leaves_work_for_every_worker(samples, variants, workers):
    size = default_chunk(samples, variants, workers)
    chunks = variants * -(-samples // size)
    assert 1 <= size <= MAX_CHUNK
    if samples * variants >= CHUNKS_PER_WORKER * workers:
        assert chunks >= CHUNKS_PER_WORKER * workers  # every worker has work, and more than one chunk of it
    else:
        assert size == 1  # as many chunks as there are samples
    if size > 1:
        assert chunks % workers == 0 or size == MAX_CHUNK  # no worker idles while the last round runs
    if 1 < size < MAX_CHUNK:  # and not many more chunks than that (each costs a batch's fixed overhead)
        assert chunks <= CHUNKS_PER_WORKER * workers + workers


@pytest.mark.slow  # among the default suite's slowest (~10-25 s on 2 cores); CI runs it
def test_executor_workers_and_the_chunk_recorded_for_resume(tmp_path):
    assert executor_workers(ThreadPoolExecutor(3)) == 3
    with ProcessPoolExecutor(2) as pool:
        assert executor_workers(pool) == 2

    class Client:  # what distributed.Client.get_executor() wraps
        def nthreads(self):
            return {"tcp://a:1": 2, "tcp://b:1": 4}

    class ClusterExecutor:
        _client = Client()

    assert executor_workers(ClusterExecutor()) == 6
    assert executor_workers(object()) is None
    # no [montecarlo].chunk: the size follows the executor's 3 workers, and run.json says which it was
    experiment = small(montecarlo={"chunk": None, "samples": 12})
    run_experiment(experiment, tmp_path / "a", executor=ThreadPoolExecutor(3), progress=False)
    size = default_chunk(12, 2, 3)
    assert json.loads((tmp_path / "a" / "run.json").read_text())["chunk"] == size == 4
    assert len(list((tmp_path / "a" / "chunks").glob("*.npz"))) == 6 == CHUNKS_PER_WORKER * 3
    # an interrupted run resumed on another executor cuts the same chunks (the recorded size)
    with pytest.raises(Interrupted):
        run_experiment(experiment, tmp_path / "b", executor=InterruptingExecutor(2), progress=False)
    assert json.loads((tmp_path / "b" / "run.json").read_text())["chunk"] == default_chunk(12, 2, 1) == 12
    run_experiment(experiment, tmp_path / "b", executor=ThreadPoolExecutor(3), resume=True, progress=False)
    assert {p.name for p in (tmp_path / "b" / "chunks").glob("*.npz")} == {"C1-000000.npz", "C3-000000.npz"}
    assert (tmp_path / "b" / "samples.csv").read_bytes() == (tmp_path / "a" / "samples.csv").read_bytes()


def test_samples_csv_is_streamed_in_order_as_chunks_finish(tmp_path, monkeypatch):
    """While the run goes, samples.partial.csv is always a prefix of the final samples.csv."""
    snapshots = []
    mark_done = mc_run.SampleStream.mark_done

    def spy(self, names, result=None):
        mark_done(self, names, result)
        snapshots.append(self.path.read_bytes())
        assert not (self.path.parent / "samples.csv").exists()

    monkeypatch.setattr(mc_run.SampleStream, "mark_done", spy)
    run_experiment(small(montecarlo={"chunk": 2}), tmp_path / "a", executor=ThreadPoolExecutor(3), progress=False)
    final = (tmp_path / "a" / "samples.csv").read_bytes()
    assert not (tmp_path / "a" / "samples.partial.csv").exists()
    assert len(snapshots) == 1 + 8  # the resumed chunks (none), then each of 2 x 4 chunks
    lines = [len(s.splitlines()) for s in snapshots]
    assert lines == sorted(lines) and lines[-1] == 1 + 14 and lines[0] == 1
    assert all(final.startswith(s) for s in snapshots)
    # the same bytes with one chunk of everything (another chunking, another completion order)
    monkeypatch.undo()
    run_experiment(small(montecarlo={"chunk": 7}), tmp_path / "b", executor=ThreadPoolExecutor(1), progress=False)
    assert (tmp_path / "b" / "samples.csv").read_bytes() == final


def test_chunk_files_keep_scores_and_a_bounded_set_of_trajectories(tmp_path):
    experiment = small(montecarlo={"chunk": 7, "samples": 60})
    run_experiment(experiment, tmp_path / "a", executor=ThreadPoolExecutor(2), progress=False)
    stride = fig3_stride(60)
    assert stride == 2
    for path in (tmp_path / "a" / "chunks").glob("*.npz"):
        r = load_chunk(path)
        n = len(r["sample"])
        assert len(r["cost"]) == len(r["roots"]) == len(r["gains"]) == n
        # every stride-th sample, the chunk's best and its worst converged sample: no more
        ok = ~r["diverged"]
        best = r["sample"][ok][np.argmin(r["cost"][ok])]
        worst = r["sample"][ok][np.argmax(r["cost"][ok])]
        expected = set(r["sample"][r["sample"] % stride == 0]) | {best, worst}
        assert set(r["kept"]) == expected and r["trajectory"].shape[0] == len(expected)
        assert len(expected) <= -(-n // stride) + 2
    np.testing.assert_array_equal(
        kept_samples(np.arange(5, 10), np.array([3.0, 1, 2, 9, 4]), np.zeros(5, bool), 3), [1, 3, 4]
    )


@pytest.mark.slow  # among the default suite's slowest (~10-25 s on 2 cores); CI runs it
def test_fig3_shows_the_best_the_worst_and_evenly_spaced_trials_and_says_how_many(tmp_path, monkeypatch):
    figures, drawn = [], []
    monkeypatch.setattr(mc_plots.plt, "close", lambda fig: figures.append(fig))
    figure_data = mc_run.SampleStream.figure_data
    monkeypatch.setattr(
        mc_run.SampleStream, "figure_data", lambda self, r: drawn.append(figure_data(self, r)) or drawn[-1]
    )
    experiment = small(montecarlo={"chunk": 7, "samples": 60})
    run_experiment(experiment, tmp_path / "a", executor=ThreadPoolExecutor(2), progress=False)
    csv = np.genfromtxt(tmp_path / "a" / "samples.csv", delimiter=",", names=True, dtype=None, encoding=None)
    for col, data in enumerate(drawn[0]):
        rows = csv[csv["controller"] == data["label"]]
        ok = rows["diverged"] == 0
        best, worst = rows["sample"][ok][np.argmin(rows["cost"][ok])], rows["sample"][ok][np.argmax(rows["cost"][ok])]
        expected = set(range(0, 60, 2)) | {best, worst}
        assert set(data["kept"]) == expected
        assert dict(zip(data["kept"], data["role"]))[best] == "best"
        assert dict(zip(data["kept"], data["role"]))[worst] == "worst"
        ax = figures[0].axes[col]  # the top row: trajectories
        title = ax.get_title()
        assert f"{len(expected)} of 60 trials shown" in title and "samples 0, 2, 4, ..." in title
        lines = sum(len(c.get_segments()) for c in ax.collections) + sum(
            1 for ln in ax.get_lines() if "converged trial" in ln.get_label()
        )
        assert lines == len(expected)
    import matplotlib.pyplot as plt

    plt.close(figures[0])


RSS_SCRIPT = textwrap.dedent(
    """
    import json, resource, sys
    from mjship.experiments.paper_b.mc_run import run_experiment
    from mjship.experiments.paper_b.montecarlo import Experiment
    from mjship.scenario.scenario import Scenario
    from tests.experiments.test_montecarlo import SMALL

    data = {**SMALL, "scenario": {**SMALL["scenario"], "duration": 0.2}}
    data["montecarlo"] = {**SMALL["montecarlo"], "integrators": [1], "samples": int(sys.argv[2])}
    del data["montecarlo"]["chunk"]  # the default chunk size
    experiment = Experiment.from_scenario(Scenario(data))
    run_experiment(experiment, sys.argv[1], progress=False)
    print(json.dumps({
        "self_kb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss,
        "children_kb": resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss,
    }))
    """
)


def _peak_rss(tmp_path, samples):
    run = subprocess.run(
        [sys.executable, "-c", RSS_SCRIPT, str(tmp_path / f"mc{samples}"), str(samples)],
        capture_output=True,
        text=True,
        check=True,
        cwd=str(Path(__file__).resolve().parents[2]),  # the repository root: `tests` importable
    )
    return json.loads(run.stdout.strip().splitlines()[-1])


@pytest.mark.slow
def test_a_hundred_thousand_samples_run_in_bounded_memory(tmp_path):
    """10^5 samples (of a 0.2 s scenario: the outputs are the same size as a long run's but for fig3's
    few trajectories) stay under 1 GB peak RSS in the parent and in each worker, and the parent's peak
    grows by far less than the ~3.2 KB a sample that holding every trajectory of a 400 s run would take."""
    small_run, big_run = _peak_rss(tmp_path, 2_000), _peak_rss(tmp_path, 100_000)
    assert big_run["self_kb"] < 1_000_000 and big_run["children_kb"] < 1_000_000
    per_sample = (big_run["self_kb"] - small_run["self_kb"]) * 1024 / 98_000
    assert per_sample < 1000, per_sample  # bytes a sample held in the parent (the scores: ~100)
    lines = (tmp_path / "mc100000" / "samples.csv").read_text().count("\n")
    assert lines == 1 + 100_000


@pytest.mark.slow  # ~8 s: a real mc stopped by SIGTERM
def test_sigterm_leaves_no_output_that_looks_complete(tmp_path):
    """``mjship mc`` killed with SIGTERM mid-run: exit 143 (128 + SIGTERM, as every mjship command), the done chunks' rows in samples.partial.csv
    (a prefix of what the full run writes), no samples.csv, summary.json, table1.md or fig3.png."""
    import signal
    import time

    from tests.experiments.test_montecarlo import SMALL, _toml

    path = tmp_path / "mc.toml"
    path.write_text(
        "".join(
            f"[{section}]\n" + "".join(f"{k} = {_toml(v)}\n" for k, v in table.items())
            for section, table in SMALL.items()
        )
    )
    out = tmp_path / "out"
    argv = [sys.executable, "-m", "mjship.cli.main", "mc", str(path), "--samples", "12", "--chunk", "1"]
    proc = subprocess.Popen(argv + ["--out", str(out), "--quiet", "--workers", "1"], stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and len(list((out / "chunks").glob("*.npz"))) < 3:
        time.sleep(0.05)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 143, err
    assert "samples.partial.csv" in err and "--resume" in err
    for name in ("samples.csv", "summary.json", "table1.md", "fig3.png"):
        assert not (out / name).exists(), name
    assert not list(out.glob(".*tmp*"))
    partial = (out / "samples.partial.csv").read_text()
    done = len(list((out / "chunks").glob("*.npz")))
    assert partial.count("\n") == 1 + done
    assert subprocess.run(argv + ["--out", str(out), "--quiet", "--resume"], capture_output=True).returncode == 0
    assert not (out / "samples.partial.csv").exists()
    whole = (out / "samples.csv").read_text()
    assert whole.count("\n") == 1 + 2 * 12
    rows = set(whole.splitlines())
    assert set(partial.splitlines()) <= rows  # the interrupted run's rows are the final ones


class _TempWritingExecutor(ThreadPoolExecutor):
    """Like test_montecarlo's InterruptingExecutor, but the interrupting job first leaves a chunk's
    half-written temporary file (what save_chunk writes before its rename) in chunks/."""

    def __init__(self, folder: Path, stop_at: int):
        super().__init__(1)
        self.folder, self.count, self.stop_at = folder, 0, stop_at

    def submit(self, fn, *args):
        self.count += 1
        if self.count == self.stop_at:
            return super().submit(self._half_saved_then_interrupt)
        return super().submit(fn, *args)

    def _half_saved_then_interrupt(self):
        self.folder.mkdir(parents=True, exist_ok=True)
        (self.folder / ".C3-000000.tmp.npz").write_bytes(b"PK\x03\x04 half a zip")
        raise KeyboardInterrupt


@pytest.mark.slow  # among the default suite's slowest (~10-25 s on 2 cores); CI runs it
def test_an_interruption_while_a_chunk_is_being_saved_counts_only_saved_chunks(tmp_path):
    """The half-written temporary file is neither read nor counted; a resume removes it and
    finishes with the same samples.csv as an uninterrupted run."""
    run_experiment(small(), tmp_path / "whole", executor=ThreadPoolExecutor(2), progress=False)
    part = tmp_path / "part"
    with pytest.raises(Interrupted) as stop:
        run_experiment(small(), part, executor=_TempWritingExecutor(part / "chunks", 3), progress=False)
    saved = sorted(p.name for p in (part / "chunks").glob("[!.]*.npz"))
    assert stop.value.done == len(saved) == 2 < stop.value.total
    rows = (part / "samples.partial.csv").read_text().splitlines()
    whole = (tmp_path / "whole" / "samples.csv").read_text().splitlines()
    assert rows == whole[: len(rows)] and len(rows) < len(whole)  # a prefix, each saved chunk once
    run_experiment(small(), part, executor=ThreadPoolExecutor(2), resume=True, progress=False)
    assert not list((part / "chunks").glob(".*"))
    assert (part / "samples.csv").read_bytes() == (tmp_path / "whole" / "samples.csv").read_bytes()


@pytest.mark.slow  # among the default suite's slowest (~10-25 s on 2 cores); CI runs it
def test_an_interruption_while_finishing_leaves_nothing_that_looks_complete(tmp_path, monkeypatch):
    """Ctrl-C inside the last stage (fig3, table1, summary.json): no temporary file stays, no
    samples.csv/fig3.png/table1.md without summary.json; --resume then writes the same outputs."""
    run_experiment(small(), tmp_path / "whole", executor=ThreadPoolExecutor(2), progress=False)
    real = mc_run.write_table1

    def interrupted_table(path, summary):
        real(path, summary)
        raise KeyboardInterrupt

    monkeypatch.setattr(mc_run, "write_table1", interrupted_table)
    part = tmp_path / "part"
    with pytest.raises(Interrupted) as stop:
        run_experiment(small(), part, executor=ThreadPoolExecutor(2), progress=False)
    assert stop.value.done == stop.value.total == 6
    left = sorted(p.name for p in part.iterdir())
    assert left == ["chunks", "run.json", "samples.partial.csv"], left
    monkeypatch.setattr(mc_run, "write_table1", real)
    run_experiment(small(), part, executor=ThreadPoolExecutor(2), resume=True, progress=False)
    for name in ("samples.csv", "table1.md"):
        assert (part / name).read_bytes() == (tmp_path / "whole" / name).read_bytes()


@pytest.mark.slow  # among the default suite's slowest (~10-25 s on 2 cores); CI runs it
def test_chunk_files_written_before_the_kept_key_still_load(tmp_path):
    """A chunk saved by mjship before the output stage kept only fig3's trajectories holds every
    sample's trajectory and no "kept": it loads with kept = every sample (so --resume works)."""
    from mjship.experiments.paper_b.montecarlo import save_chunk

    run_experiment(small(), tmp_path / "run", executor=ThreadPoolExecutor(2), progress=False)
    path = sorted((tmp_path / "run" / "chunks").glob("*.npz"))[0]
    r = load_chunk(path)
    n = len(r["sample"])
    old = {k: v for k, v in r.items() if k not in ("kept", "trajectory")}
    old["trajectory"] = np.zeros((n, 3, 2))
    save_chunk(tmp_path / "old", old)
    back = load_chunk(tmp_path / "old" / path.name)
    assert list(back["kept"]) == list(r["sample"]) and back["trajectory"].shape[0] == n
