"""Paper B's Monte Carlo on the mjx engine (``[montecarlo].engine = "mjx"``, ``mjship mc --engine mjx``) on the
JAX CPU device: every sample's score is the MuJoCo engine's to round-off (the same RK4 step, the same
controller, scoring and files), and what the MJX path does not run is refused before any work."""

import numpy as np
import pytest

from mjship.mjx import missing

if missing():
    pytest.skip(missing(), allow_module_level=True)

from mjship.cli.main import main  # noqa: E402
from mjship.core.schema import ScenarioError  # noqa: E402
from mjship.experiments.paper_b.montecarlo import Experiment, run_chunk  # noqa: E402
from mjship.mjx.engine import MjxEngineFleet, bucket  # noqa: E402
from mjship.scenario.scenario import load_scenario  # noqa: E402


def _scores(engine: str, samples: int, duration: float, **disturbance):
    scenario = load_scenario("paper-b-mc-eight").with_changes("scenario", duration=duration)
    if disturbance:
        scenario = scenario.with_changes("disturbance", **disturbance)
    experiment = Experiment.from_scenario(scenario.with_changes("montecarlo", engine=engine), samples=samples, seed=1)
    return [run_chunk(chunk) for chunk in experiment.chunks(samples)]


def test_every_sample_on_mjx_scores_as_on_the_mujoco_engine():
    """3 controllers x 6 samples x 40 s of paper-b-mc-eight (RK4 0.02 s).  Open loop the MJX step equals the C
    plugin's to ~1e-14 m over 120 s (test_mjx_fleet.py); in closed loop a sample that saturates amplifies that
    round-off (the clamp switches where the two differ by an ulp), so the bound is the issue's own: the median
    cost within 1e-9 relative, every one within 1e-4 (measured, 60 s, 8 samples: worst 7.4e-6 for a C2 sample
    saturated 78 % of its periods; the others 1e-15 to 1e-7).  The flags are the same."""
    cpu, mjx = _scores("mujoco", 6, 40.0), _scores("mjx", 6, 40.0)
    relative = []
    for a, b in zip(cpu, mjx):
        assert a["label"] == b["label"]
        np.testing.assert_array_equal(a["diverged"], b["diverged"])
        relative.append(np.abs(a["cost"] - b["cost"]) / np.abs(a["cost"]))
    relative = np.concatenate(relative)
    assert np.median(relative) <= 1e-9 and relative.max() <= 1e-4, relative


def test_disturbed_samples_on_mjx_score_as_on_the_mujoco_engine():
    """Paper B's disturbance (its loads evaluated on the host every physics step and written as xfrc_applied, as
    for the MuJoCo engine) on 3 controllers x 4 samples x 30 s: the same flags, the median cost within 1e-9
    relative and every one within 1e-4 (the calm-water test's bounds and reasons; measured, 8 samples x 60 s:
    median 5.0e-12, worst 1.6e-8), and the disturbance is felt: every cost differs from its calm one by more than
    0.1 %, ten times the bound (measured: 0.78 % to 1.8e6 times)."""
    kw = {"type": "paper_b"}
    cpu, mjx = _scores("mujoco", 4, 30.0, **kw), _scores("mjx", 4, 30.0, **kw)
    calm = _scores("mujoco", 4, 30.0)
    relative, felt = [], []
    for a, b, c in zip(cpu, mjx, calm):
        assert a["label"] == b["label"]
        np.testing.assert_array_equal(a["diverged"], b["diverged"])
        relative.append(np.abs(a["cost"] - b["cost"]) / np.abs(a["cost"]))
        felt.append(np.abs(a["cost"] - c["cost"]) / np.abs(c["cost"]))
    relative = np.concatenate(relative)
    assert np.median(relative) <= 1e-9 and relative.max() <= 1e-4, relative
    assert np.concatenate(felt).min() > 1e-3, felt


def test_a_compacted_fleet_steps_its_hulls_bit_for_bit_as_the_whole_fleet():
    """A shared fleet's run is given a power-of-two number of rows (bucket): 13 hulls run as 16 and 7 as 8; a
    hull's step does not depend on the rows beside it, so take() changes nothing."""
    scenario = load_scenario("paper-b-mc-eight").with_changes("montecarlo", engine="mjx")
    experiment = Experiment.from_scenario(scenario, samples=13, seed=1)
    fleet = experiment.chunk_setup(experiment.chunks(13)[0])["plant"]
    assert isinstance(fleet, MjxEngineFleet) and (bucket(13), bucket(7), bucket(1)) == (16, 8, 8)
    rng = np.random.default_rng(0)
    fleet.reset(np.zeros(3), np.stack([rng.uniform(0.05, 0.2, 13), np.zeros(13), rng.uniform(-0.05, 0.05, 13)], 1))
    fleet.actuator_force(rng.uniform(-1.0, 1.0, (13, 2)))
    part = fleet.take(np.arange(7))
    fleet.advance(5)
    part.advance(5)
    np.testing.assert_array_equal(fleet.state[:7], part.state)
    assert np.abs(fleet.state[:, 1:4]).max() > 0.01  # the hulls moved


def test_what_mjx_does_not_run_is_refused_naming_the_key(tmp_path, capsys):
    base = load_scenario("paper-b-mc-eight").with_changes("montecarlo", engine="mjx")
    with pytest.raises(ScenarioError, match=r'\[montecarlo\]\.engine: "mjx": .*RK4 only'):
        Experiment.from_scenario(base.with_changes("scenario", integrator="euler", timestep=0.01), samples=2)
    out = tmp_path / "run"
    assert (
        main(["mc", "paper-b-mc-eight", "--engine", "mjx", "--workers", "2", "--samples", "2", "--out", str(out)]) == 2
    )
    assert "--workers: the mjx engine runs its chunks in this process" in capsys.readouterr().err
    assert not out.exists()


def test_loads_on_hulls_of_different_centres_of_mass_are_refused():
    """MJX applies xfrc_applied at its one device model's centre of mass: a fleet whose hulls' centres of mass
    differ gets its loads refused (one line), not applied at the wrong point; without loads it runs."""
    import copy

    scenario = load_scenario("paper-b-mc-eight").with_changes("montecarlo", engine="mjx")
    experiment = Experiment.from_scenario(scenario, samples=2, seed=1)
    fleet = experiment.chunk_setup(experiment.chunks(2)[0])["plant"]
    other = copy.copy(fleet.model)
    other.body_ipos[fleet._body, 0] += 0.01
    from mjship.core.engine_fleet import EngineFleet

    mixed = MjxEngineFleet(EngineFleet([fleet.model, other], fleet.dynamics), fleet._plain)
    mixed.reset(np.zeros(3), np.array([[0.1, 0.0, 0.0], [0.1, 0.0, 0.0]]))
    with pytest.raises(ValueError, match="centres of mass differ"):
        mixed.substep(np.ones((2, 3)))
    assert not mixed.advance(2).any()
