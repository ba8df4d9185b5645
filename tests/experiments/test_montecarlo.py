"""The Monte Carlo experiment: sample size, reproducibility, resume, executors, CLI, flags."""

import math
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor

import numpy as np
import pytest

from mjship.cli.main import main
from mjship.controllers.gains import gains_from_roots
from mjship.experiments.paper_b.mc_run import Interrupted, run_experiment
from mjship.experiments.paper_b.montecarlo import Experiment, achieved_eps, sample_size
from mjship.scenario.scenario import Scenario, ScenarioError, load_scenario

SMALL = {
    "scenario": {"name": "mc-small", "duration": 20.0, "timestep": 0.1, "control_period": 0.1, "seed": 11},
    "vessel": {"model": "cybership", "params": "lefeber", "scale": 1.15},
    "controller": {"type": "linear_algebra", "nominal": "lefeber", "integrators": 1, "roots": [0.9]},
    "reference": {"type": "eight", "a": 4.0, "b": 2.0, "period": 400.0},
    "initial": {"x": -0.5, "y": -0.5},
    "disturbance": {"type": "paper_b"},
    "montecarlo": {
        "integrators": [0, 2],
        "samples": 7,
        "chunk": 3,
        "plant_scale_range": [1.0, 1.3],
        "sample_disturbance_seeds": True,
    },
}


def small(**changes) -> Experiment:
    scenario = Scenario(SMALL)
    for section, values in changes.items():
        scenario = scenario.with_changes(section, **values)
    return Experiment.from_scenario(scenario)


def test_tempo_ishii_sample_size():
    assert sample_size(0.007, 0.01) == 656  # paper B section 4.1
    for eps, delta in [(0.007, 0.01), (0.05, 0.05), (0.001, 1e-6), (0.5, 0.5)]:
        n = sample_size(eps, delta)
        # the least N with (1 - eps)^N <= delta
        assert (1 - eps) ** n <= delta * (1 + 1e-12) and (1 - eps) ** (n - 1) > delta
        assert achieved_eps(n, delta) <= eps + 1e-15
    assert sample_size(0.5, 0.5) == 1
    with pytest.raises(ValueError):
        sample_size(0.0, 0.01)


def test_default_sample_size_and_the_shipped_experiment():
    assert small(montecarlo={"samples": None}).samples == 656
    paper = Experiment.from_scenario(load_scenario("paper-b-mc-eight"))
    assert paper.samples == 1000 and [v.p for v in paper.variants][:3] == [0, 1, 2]
    assert paper.scenario.settings["control_period"] == 0.1


def test_roots_are_uniform_on_the_range_and_gains_follow_eq_30_31():
    experiment = small()
    roots = np.array([experiment.draws(experiment.variants[1], i)["roots"] for i in range(400)])
    assert roots.shape == (400, 3) and roots.min() > 0.5 and roots.max() < 0.99
    assert abs(roots.mean() - 0.745) < 0.02  # mean of U(0.5, 0.99)
    r1, r2, r3 = roots[0]
    k, (k1, k2) = gains_from_roots(roots[0], 0.1)
    assert math.isclose(k, r1 * r2 * r3)
    assert math.isclose(k1, (2 * r1 * r2 * r3 + 1 - r1 * r2 - r1 * r3 - r2 * r3) / 0.1)
    assert math.isclose(k2, (1 - r1 - r2 - r3 - r1 * r2 * r3 + r1 * r2 + r1 * r3 + r2 * r3) / 0.01)


def test_a_sample_of_the_experiment_equals_its_scenario_run_alone(tmp_path):
    experiment = small()
    summary = run_experiment(experiment, tmp_path / "run", executor=ThreadPoolExecutor(2), progress=False)
    rows = (tmp_path / "run" / "samples.csv").read_text().splitlines()
    header = rows[0].split(",")
    for variant, index in [(experiment.variants[0], 4), (experiment.variants[1], 6)]:
        row = dict(
            zip(
                header,
                next(r for r in rows[1:] if r.startswith(f"{variant.label},") and r.split(",")[3] == str(index)).split(
                    ","
                ),
            )
        )
        log, setup = experiment.single_scenario(variant, index).run()
        assert math.isclose(float(row["cost"]), log.summary(setup.limits)["cost_eq29"], rel_tol=1e-11)
        assert math.isclose(float(row["max_error"]), log.position_error.max(), rel_tol=1e-11)
    assert set(summary["controllers"]) == {"C1", "C3"}
    # summary: the best sample is the least cost in samples.csv, the empirical maximum the largest
    costs = {
        label: [float(r.split(",")[header.index("cost")]) for r in rows[1:] if r.startswith(label + ",")]
        for label in ("C1", "C3")
    }
    for label, c in summary["controllers"].items():
        assert c["best"]["cost"] == min(costs[label]) and c["empirical_max_cost"] == max(costs[label])
        assert c["guarantee"]["eps"] == pytest.approx(1 - 0.01 ** (1 / 7)) and c["guarantee"]["delta"] == 0.01


@pytest.mark.slow  # among the default suite's slowest (~10-25 s on 2 cores); CI runs it
def test_fixed_seed_reproduces_samples_csv_exactly_across_executors_and_chunking(tmp_path):
    run_experiment(small(), tmp_path / "a", executor=ThreadPoolExecutor(2), progress=False)
    with ProcessPoolExecutor(2) as pool:
        run_experiment(small(montecarlo={"chunk": 7}), tmp_path / "b", executor=pool, progress=False)
    a, b = (tmp_path / d / "samples.csv" for d in "ab")
    assert a.read_bytes() == b.read_bytes()
    assert len(a.read_text().splitlines()) == 1 + 2 * 7
    run_experiment(small(scenario={"seed": 12}), tmp_path / "c", executor=ThreadPoolExecutor(2), progress=False)
    assert (tmp_path / "c" / "samples.csv").read_bytes() != a.read_bytes()


class InterruptingExecutor(ThreadPoolExecutor):
    """Runs chunks, but the ``stop_at``-th one ends in a KeyboardInterrupt (as Ctrl-C would)."""

    def __init__(self, stop_at):
        super().__init__(1)
        self.count, self.stop_at = 0, stop_at

    def submit(self, fn, *args):
        self.count += 1
        if self.count == self.stop_at:
            return super().submit(_interrupt)  # after the chunks before it, on the one worker
        return super().submit(fn, *args)


def _interrupt():
    raise KeyboardInterrupt


@pytest.mark.slow  # among the default suite's slowest (~10-25 s on 2 cores); CI runs it
def test_resume_after_an_interruption_equals_an_uninterrupted_run(tmp_path):
    run_experiment(small(), tmp_path / "whole", executor=ThreadPoolExecutor(2), progress=False)
    with pytest.raises(Interrupted) as stop:
        run_experiment(small(), tmp_path / "part", executor=InterruptingExecutor(3), progress=False)
    assert 0 < stop.value.done < stop.value.total == 6
    # an interrupted run leaves its rows in samples.partial.csv, never a samples.csv that looks complete
    partial = (tmp_path / "part" / "samples.partial.csv").read_text().splitlines()
    assert 1 < len(partial) < 1 + 14 and not (tmp_path / "part" / "summary.json").exists()
    assert not any((tmp_path / "part" / name).exists() for name in ("samples.csv", "table1.md", "fig3.png"))
    with pytest.raises(ScenarioError, match="--resume"):
        run_experiment(small(), tmp_path / "part", progress=False)  # not without --resume
    with pytest.raises(ScenarioError, match="different experiment"):
        run_experiment(small(scenario={"seed": 3}), tmp_path / "part", resume=True, progress=False)
    run_experiment(small(), tmp_path / "part", executor=ThreadPoolExecutor(2), resume=True, progress=False)
    for name in ("samples.csv", "summary.json", "table1.md"):
        assert (tmp_path / "part" / name).read_bytes() == (tmp_path / "whole" / name).read_bytes()


def test_diverging_samples_are_flagged_in_samples_csv_and_the_summary(tmp_path):
    # a 3 N head-on load beats the 1 N thruster: every ship is pushed away and lost
    experiment = small(
        disturbance={"type": "constant", "force": [-3.0, 0.0, 0.0]},
        montecarlo={"divergence_error": 3.0, "integrators": [1]},
    )
    summary = run_experiment(experiment, tmp_path / "d", executor=ThreadPoolExecutor(1), progress=False)
    rows = [r.split(",") for r in (tmp_path / "d" / "samples.csv").read_text().splitlines()]
    col = {name: i for i, name in enumerate(rows[0])}
    assert all(
        r[col["diverged"]] == "1" and r[col["diverged_reason"]] == "error" and r[col["cost"]] == "nan" for r in rows[1:]
    )
    c2 = summary["controllers"]["C2"]
    assert c2["diverged"] == 7 and "best" not in c2 and c2["empirical_max_cost"] == math.inf


@pytest.mark.slow  # among the default suite's slowest (~10-25 s on 2 cores); CI runs it
def test_cli_runs_and_rejects_bad_input_without_output(tmp_path, capsys):
    import tomllib  # noqa: F401  (the scenario is written as TOML below)

    path = tmp_path / "mc.toml"
    lines = []
    for section, table in SMALL.items():
        lines.append(f"[{section}]")
        for key, value in table.items():
            lines.append(f"{key} = {_toml(value)}")
    path.write_text("\n".join(lines) + "\n")
    out = tmp_path / "out"
    assert main(["mc", str(path), "--samples", "2", "--out", str(out), "--quiet", "--workers", "1"]) == 0
    assert {p.name for p in out.iterdir()} >= {"samples.csv", "summary.json", "fig3.png", "table1.md", "run.json"}
    assert "C3: min cost" in capsys.readouterr().out
    bad = tmp_path / "bad"
    assert main(["mc", str(path), "--out", str(bad), "--set", "montecarlo.roots_range=[0.5, 1.5]"]) == 2
    assert main(["mc", str(path), "--out", str(bad), "--set", "montecarlo.colour=1"]) == 2
    assert "[montecarlo]" in capsys.readouterr().err
    assert not bad.exists()


def _toml(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, list):
        return "[" + ", ".join(_toml(v) for v in value) + "]"
    return repr(value)


def test_the_python_api_on_a_used_folder_names_both_fixes(tmp_path):
    """run_experiment into a folder that holds a run: a ScenarioError naming resume=True and a new folder."""
    from mjship.core.schema import ScenarioError

    (tmp_path / "mc").mkdir()
    (tmp_path / "mc" / "notes.txt").write_text("mine")
    with pytest.raises(ScenarioError, match=r"resume=True\).*new folder"):
        run_experiment(small(), tmp_path / "mc", executor=ThreadPoolExecutor(1), progress=False)
    assert [p.name for p in (tmp_path / "mc").iterdir()] == ["notes.txt"]


def test_the_mjx_engine_is_refused_in_one_line_before_any_work_where_it_cannot_run(monkeypatch, tmp_path, capsys):
    """``--engine mjx`` (``[montecarlo].engine``) without jax or mujoco-mjx, an engine that is not one, and
    ``--engine`` on a ``[sweep]``: exit 2, one line naming the key, no folder.  (Where jax is installed,
    tests/mjx/test_mjx_monte_carlo.py runs the engine itself.)"""
    import mjship.mjx

    monkeypatch.setattr(mjship.mjx, "missing", lambda: "mjship.mjx needs jax: pip install 'mjship[mjx]'")
    cases = [
        (["paper-b-mc-eight", "--engine", "mjx"], '[montecarlo].engine: "mjx": mjship.mjx needs jax'),
        (["paper-b-mc-eight", "--set", "montecarlo.engine=mjx"], '[montecarlo].engine: "mjx": mjship.mjx needs jax'),
        (["paper-b-mc-eight", "--set", "montecarlo.engine=warp"], "[montecarlo].engine"),
        (["container-mc-tytus-heading", "--engine", "mjx"], "--engine: a [sweep] runs its samples as single scenarios"),
    ]
    for i, (argv, line) in enumerate(cases):
        out = tmp_path / f"run{i}"
        assert main(["mc", *argv, "--samples", "2", "--out", str(out), "--quiet"]) == 2
        err = capsys.readouterr().err
        assert line in err and err.count("\n") == 1, err
        assert not out.exists()
