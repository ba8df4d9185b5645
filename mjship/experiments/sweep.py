"""Monte Carlo over scenario parameters, for any vessel and controller, through the public scenario API.

A ``[sweep]`` table in a scenario file draws, for sample ``i``, every parameter
named in ``[sweep.ranges]`` uniformly from its ``[lo, hi]`` with its own generator
``numpy.random.default_rng([seed, i])`` (a sample is the same whatever the chunking
or the executor), runs the scenario with those values
(:meth:`~mjship.scenario.scenario.Scenario.with_changes`, :meth:`~Scenario.run`) and
scores it by one number of its ``summary.json`` (``score``, a dotted key such as
``"heading.rms_heading_error"`` or ``"track.rms_cross_track"``)::

    [sweep]
    samples = 32
    score = "heading.rms_heading_error"
    chunk = 4                  # samples per unit of work
    [sweep.ranges]
    "controller.k" = [10.0, 1000.0]
    "controller.lam" = [0.5, 2.0]

Nothing here knows a vessel: what the scenario builds, the sweep runs.  (Paper B's
batched tuning of C1/C2/C3, :mod:`mjship.experiments.paper_b.montecarlo`, runs a fleet
in one MjModel where the vessel offers one.)
"""

from __future__ import annotations

import dataclasses
import math
import os
from concurrent.futures import Executor

import numpy as np

from mjship.core.schema import ScenarioError, take
from mjship.core.vessel import SimulationError
from mjship.scenario.scenario import Scenario
from mjship.scenario.sweep_fields import SWEEP_FIELDS, check_sweep

#: Largest default unit of work [samples] (a sweep's samples run one after the other: no batch to fill).
MAX_SWEEP_CHUNK = 8


@dataclasses.dataclass(frozen=True)
class SweepChunk:
    """A picklable unit of work: samples ``start .. stop-1``."""

    data: dict
    start: int
    stop: int
    seed: int


@dataclasses.dataclass
class Sweep:
    """A validated parameter Monte Carlo built from a scenario with a ``[sweep]`` table."""

    scenario: Scenario
    options: dict
    samples: int
    seed: int

    @classmethod
    def from_scenario(cls, scenario: Scenario, *, samples: int | None = None, seed: int | None = None) -> Sweep:
        if "sweep" not in scenario.data:
            raise ScenarioError("missing section [sweep]")
        check_sweep(scenario.data["sweep"])
        options = take(scenario.data["sweep"], SWEEP_FIELDS, "[sweep]")
        from mjship.experiments.paper_b.montecarlo import checked_samples_and_seed

        n, seed = checked_samples_and_seed(
            options["samples"] if samples is None else samples, scenario.settings["seed"] if seed is None else seed
        )
        sweep = cls(scenario, options, n, seed)
        sweep.sample_scenario(0).build()  # fail early: every drawn key must be one the scenario accepts
        return sweep

    def draws(self, index: int) -> dict[str, float]:
        """The parameter values of sample ``index``, by dotted key (drawn in sorted key order)."""
        rng = np.random.default_rng([self.seed, index])
        return {key: float(rng.uniform(lo, hi)) for key, (lo, hi) in sorted(self.options["ranges"].items())}

    def sample_scenario(self, index: int) -> Scenario:
        """Sample ``index`` as an ordinary scenario (no ``[sweep]`` table)."""
        data = {k: v for k, v in self.scenario.data.items() if k != "sweep"}
        scenario = Scenario(data, self.scenario.source)
        for key, value in self.draws(index).items():
            section, name = key.split(".")
            scenario = scenario.with_changes(section, **{name: value})
        return scenario

    def chunks(self, workers: int | None = None) -> list[SweepChunk]:
        """The units of work: ``[sweep].chunk`` samples each, or by default at most :data:`MAX_SWEEP_CHUNK`
        and at least two per worker (``workers``: None for this machine's CPUs)."""
        size = self.options["chunk"]
        if size is None:
            from mjship.experiments.paper_b.montecarlo import default_chunk

            size = default_chunk(self.samples, 1, workers or os.cpu_count() or 1, cap=MAX_SWEEP_CHUNK)
        return [
            SweepChunk(self.scenario.data, start, min(start + size, self.samples), self.seed)
            for start in range(0, self.samples, size)
        ]

    def run(self, executor: Executor | None = None) -> list[dict]:
        """Every sample's row (``sample``, the drawn values, ``score``, ``diverged``), in sample order."""
        from mjship.experiments.paper_b.montecarlo import executor_workers

        chunks = self.chunks(None if executor is None else executor_workers(executor))
        parts = list(map(run_sweep_chunk, chunks)) if executor is None else list(executor.map(run_sweep_chunk, chunks))
        return [row for part in parts for row in part]

    def summary(self, rows: list[dict]) -> dict:
        """Strict-JSON summary: the best sample (least score) and the score's spread."""
        scores = np.array([r["score"] for r in rows if not r["diverged"]], float)
        best = min((r for r in rows if not r["diverged"]), key=lambda r: r["score"], default=None)
        return {
            "scenario": self.scenario.name,
            "samples": self.samples,
            "seed": self.seed,
            "score": self.options["score"],
            "ranges": self.options["ranges"],
            "diverged": sum(r["diverged"] for r in rows),
            "best": best,
            "score_min": float(scores.min()) if len(scores) else None,
            "score_median": float(np.median(scores)) if len(scores) else None,
            "score_max": float(scores.max()) if len(scores) else None,
        }


def score_of(summary: dict, key: str) -> float:
    """The number at dotted ``key`` of a run's summary (``ScenarioError`` naming the key if absent)."""
    value = summary
    for part in key.split("."):
        if not isinstance(value, dict) or part not in value:
            raise ScenarioError(
                f"[sweep].score: {key!r} is not in this run's summary.json (top-level keys: {', '.join(summary)})"
            )
        value = value[part]
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ScenarioError(f"[sweep].score: {key!r} is not a number ({value!r})")
    return float(value)


def run_sweep_chunk(chunk: SweepChunk) -> list[dict]:
    """Run samples ``chunk.start .. chunk.stop - 1`` one after the other (in a worker, or here)."""
    base = Scenario(chunk.data)
    options = take(chunk.data["sweep"], SWEEP_FIELDS, "[sweep]")
    sweep = Sweep(base, options, chunk.stop, chunk.seed)
    rows = []
    for i in range(chunk.start, chunk.stop):
        scenario = sweep.sample_scenario(i)
        row: dict = {"sample": i, **sweep.draws(i)}
        try:
            log, setup = scenario.run()
        except SimulationError as err:
            rows.append({**row, "score": None, "diverged": True, "reason": str(err)})
            continue
        score = score_of(scenario.summary(log, setup), options["score"])
        rows.append({**row, "score": score, "diverged": not math.isfinite(score), "reason": ""})
    return rows
