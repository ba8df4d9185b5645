"""The [sweep] Monte Carlo on the container ship: Tytus k, lambda drawn, scored by RMS heading error."""

import csv
import json

import numpy as np
import pytest

from mjship.cli.main import main
from mjship.core.schema import ScenarioError
from mjship.experiments.sweep import Sweep
from mjship.scenario.scenario import load_scenario

NAME = "container-mc-tytus-heading"


def _short(duration=40.0, **sweep):
    scenario = load_scenario(NAME).with_changes("scenario", duration=duration)
    return scenario.with_changes("sweep", **sweep) if sweep else scenario


def test_each_score_is_the_rms_heading_error_of_that_gain_run_alone():
    sweep = Sweep.from_scenario(_short(chunk=2), samples=3, seed=5)
    rows = sweep.run()
    assert [r["sample"] for r in rows] == [0, 1, 2]
    for row in rows:
        assert 3.0 <= row["controller.k"] <= 300.0 and 0.5 <= row["controller.lam"] <= 2.0
        # the same gains set by hand on the shipped scenario, the error computed here from the log
        alone = _short().with_changes("controller", k=row["controller.k"], lam=row["controller.lam"])
        log, setup = alone.run()
        error = np.angle(np.exp(1j * (setup.reference(log.t) - log.column("psi"))))
        assert row["score"] == pytest.approx(float(np.sqrt(np.mean(error**2))), rel=1e-9)
        assert not row["diverged"]


def test_a_sample_does_not_depend_on_the_chunking():
    one = Sweep.from_scenario(_short(duration=10.0, chunk=1), samples=3, seed=2).run()
    three = Sweep.from_scenario(_short(duration=10.0, chunk=3), samples=3, seed=2).run()
    assert one == three
    other_seed = Sweep.from_scenario(_short(duration=10.0, chunk=3), samples=3, seed=3).run()
    assert other_seed[0]["controller.k"] != one[0]["controller.k"]


def test_a_parameter_the_scenario_does_not_take_fails_before_running():
    bad = _short().with_changes("sweep", ranges={"controller.gain": [1.0, 2.0]})
    with pytest.raises(ScenarioError, match="gain"):
        Sweep.from_scenario(bad, samples=2)


def test_mjship_mc_runs_a_sweep(tmp_path):
    out = tmp_path / "mc"
    assert main(["mc", NAME, "--out", str(out), "--samples", "2", "--quiet", "--set", "scenario.duration=10.0"]) == 0
    with open(out / "samples.csv") as fh:
        rows = list(csv.DictReader(fh))
    summary = json.loads((out / "summary.json").read_text())
    assert len(rows) == 2 and summary["samples"] == 2
    assert summary["best"]["score"] == pytest.approx(min(float(r["score"]) for r in rows), rel=1e-15)
    # the summary explains itself (issue 12): the scenario as run, every key, and what ran it
    import mjship

    assert summary["resolved_scenario"]["scenario"]["duration"] == 10.0
    assert summary["resolved_scenario"]["sweep"]["ranges"] == summary["ranges"]
    assert summary["provenance"]["mjship"] == mjship.__version__


def test_the_default_chunk_gives_every_worker_work():
    from concurrent.futures import ThreadPoolExecutor

    sweep = Sweep.from_scenario(_short(duration=2.0, chunk=None), samples=12, seed=2)  # the file sets 4
    assert sweep.options["chunk"] is None
    for workers in (1, 2, 3, 6):
        chunks = sweep.chunks(workers)
        assert len(chunks) >= 2 * workers and max(c.stop - c.start for c in chunks) <= 8
        assert [i for c in chunks for i in range(c.start, c.stop)] == list(range(12))
    assert [c.stop - c.start for c in sweep.chunks(1)] == [6, 6]  # two units for one worker, even
    rows = sweep.run(ThreadPoolExecutor(3))
    assert [r["sample"] for r in rows] == list(range(12))
    assert rows == Sweep.from_scenario(_short(duration=2.0, chunk=12), samples=12, seed=2).run()
