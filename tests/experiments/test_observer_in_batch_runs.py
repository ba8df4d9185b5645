"""``[observer]`` in the Monte Carlo paths: paper B's batched experiment and the ``[sweep]`` runs
feed their controllers the wave filter's estimate, as a single scenario run does."""

import copy
import math
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from mjship.controllers.observer import ObservedController, WaveObserver
from mjship.experiments.paper_b.mc_run import run_experiment
from mjship.experiments.paper_b.montecarlo import Experiment
from mjship.experiments.sweep import Sweep
from mjship.scenario.scenario import Scenario, ScenarioError, load_scenario

SMALL = {
    "scenario": {"name": "mc-observer", "duration": 20.0, "timestep": 0.1, "control_period": 0.1, "seed": 11},
    "vessel": {"model": "cybership", "params": "lefeber", "scale": 1.15},
    "controller": {"type": "linear_algebra", "nominal": "lefeber", "integrators": 1, "roots": [0.9]},
    "reference": {"type": "eight", "a": 4.0, "b": 2.0, "period": 400.0},
    "initial": {"x": -0.5, "y": -0.5},
    "disturbance": {"type": "paper_b"},
    "observer": {"type": "wave_filter", "peak_period": 0.82, "frequency": "peak", "channels": ["u", "v", "r"]},
    "montecarlo": {"integrators": [1], "samples": 3, "chunk": 2, "sample_disturbance_seeds": True},
}


def _costs(tmp_path, data, name):
    experiment = Experiment.from_scenario(Scenario(data))
    run_experiment(experiment, tmp_path / name, executor=ThreadPoolExecutor(2), progress=False)
    rows = (tmp_path / name / "samples.csv").read_text().splitlines()
    header = rows[0].split(",")
    return experiment, {int(r.split(",")[3]): float(r.split(",")[header.index("cost")]) for r in rows[1:]}


def test_batch_wave_filter_equals_one_filter_per_vessel():
    """The batched observer on a fleet's states ``(n, 6)``: each row as its own scalar observer."""
    rng = np.random.default_rng(3)
    names = ("x", "y", "psi", "u", "v", "r")
    batch = WaveObserver(names, w0=7.66, period=0.1)
    singles = [WaveObserver(names, w0=7.66, period=0.1) for _ in range(4)]
    states = np.cumsum(rng.normal(size=(50, 4, 6)), axis=0) * 0.01
    states[:, :, 2] += 3.0  # headings crossing pi
    for k in range(50):
        est = batch(states[k])
        for i, ob in enumerate(singles):
            assert np.allclose(est[i], ob(states[k, i]), rtol=0, atol=1e-12)
    kept = batch.take([1, 3])  # a batch run that drops samples keeps the survivors' filter states
    assert np.allclose(
        kept(states[-1, [1, 3]] + 0.01), [singles[1](states[-1, 1] + 0.01), singles[3](states[-1, 3] + 0.01)]
    )


@pytest.mark.slow  # among the default suite's slowest (~10-25 s on 2 cores); CI runs it
def test_montecarlo_sample_with_observer_equals_its_scenario_run_alone(tmp_path):
    experiment, costs = _costs(tmp_path, SMALL, "with")
    variant = experiment.variants[0]
    for index in (0, 2):
        scenario = experiment.single_scenario(variant, index)
        log, setup = scenario.run()
        assert isinstance(setup.controller, ObservedController)
        assert math.isclose(costs[index], log.summary(setup.limits)["cost_eq29"], rel_tol=1e-9)
    _, plain = _costs(tmp_path, {k: v for k, v in SMALL.items() if k != "observer"}, "without")
    assert all(abs(costs[i] - plain[i]) > 1e-6 * plain[i] for i in costs)  # the filter is really in the loop


@pytest.mark.parametrize(
    "change, key",
    [
        ({"type": "model", "channels": None}, r"\[observer\].type"),  # (channels: a wave filter's key)
        ({"frequency": "encounter"}, r"\[observer\].frequency"),
        ({"peak_period": None}, r"\[observer\].peak_period"),
    ],
)
def test_montecarlo_rejects_an_observer_without_a_batched_version(tmp_path, change, key):
    data = copy.deepcopy(SMALL)
    data["observer"].update(change)
    data["observer"] = {k: v for k, v in data["observer"].items() if v is not None}
    with pytest.raises(ScenarioError, match=key):  # before any sample runs
        Experiment.from_scenario(Scenario(data))


@pytest.mark.slow  # among the default suite's slowest (~10-25 s on 2 cores); CI runs it
def test_sweep_samples_run_with_the_observer():
    scenario = load_scenario("container-mc-tytus-heading").with_changes("scenario", duration=20.0)
    data = copy.deepcopy(scenario.data)
    data["observer"] = {"type": "wave_filter", "peak_period": 9.0, "frequency": "peak"}
    sweep = Sweep.from_scenario(Scenario(data, scenario.source), samples=2, seed=5)
    rows = sweep.run()
    for row in rows:
        alone = sweep.sample_scenario(row["sample"])
        log, setup = alone.run()
        assert isinstance(setup.controller, ObservedController)
        error = np.angle(np.exp(1j * (setup.reference(log.t) - log.column("psi"))))
        assert row["score"] == pytest.approx(float(np.sqrt(np.mean(error**2))), rel=1e-12)
    data.pop("observer")
    plain = Sweep.from_scenario(Scenario(data, scenario.source), samples=2, seed=5).run()
    assert [r["score"] for r in plain] != [r["score"] for r in rows]
