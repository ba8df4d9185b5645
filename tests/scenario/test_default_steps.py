"""Issue 20's step rule holds for every shipped scenario (:mod:`mjship.scenario.steps`).

A shipped scenario's step (its vessel's RK4 step, fitted to the control period, unless the file
names a smaller one) is the largest candidate ``Ts / n`` (n in the 1-2-5 series) whose largest
position error against the converged run stays below 1e-6 m: at the step the error is below, at the
next larger candidate it is not (unless the step is the control period itself).

The converged run is the scenario at 1/8 of its step; its difference ``d`` from a run at 1/4 bounds
its own error for any convergence order >= 1 (``e(h) <= d(2h, h)``), and each verdict must hold by
more than ``d`` (the tightest, ``container-ilos-route``: 9.58e-7 m at its step, d = 1.5e-8 m).
The margins each holds by are in benchmarks/README.md ("Default steps"); the errors are truncation
errors of the integrator (RK4: 16x per halving), far above round-off (~1e-10 m over these runs),
so they do not move between supported MuJoCo/numpy versions.
"""

from __future__ import annotations

import pytest

from mjship.scenario.scenario import load_scenario, shipped_scenarios
from mjship.scenario.steps import REFERENCE_DIVISOR, TOLERANCE, candidate_steps, errors, next_larger, run_at

SHIPPED = shipped_scenarios()

#: Scenarios that keep their file's step because no candidate meets the rule: a body-frame load
#: (paper B's eq. 32 disturbance, waves, wind) is turned into a world wrench at the start of each
#: physics step and held over it while the hull turns, so the error is first order in the step
#: (0.16-0.18 m/s x step on paper B's circles), and 1e-6 m would need a step below Ts / 1000.  The test
#: shows it over the prefix given [s] (a wave step costs ~10x a calm one in Python): the prefix is the
#: start of the whole run (the same draws), so the whole run's largest error is at least the prefix's.
FIRST_ORDER: dict[str, float] = {
    "paper-b-4.4-circle-10": 100.0,
    "paper-b-4.4-circle-5.5": 100.0,
    "paper-b-4.4-circle-7.5": 100.0,
    "cybership-eight-moderate-sea": 10.0,
    "container-course-rough-sea": 30.0,
    "container-los-route-rough-sea": 20.0,
    "container-ilos-route-rough-sea": 20.0,
}

#: Scenarios whose step is set by what the nominal run does not show (each reason in its file).
#: paper-b-mc-eight: its saturating Monte Carlo samples need 0.02 s (C1's sample 435 is 1.9e-6 m
#: off at 0.025 s); its nominal run is within 1e-6 m at the step, which is what is checked here.
SAMPLES_NEED_LESS = {"paper-b-mc-eight"}

#: Scenarios whose run does not converge with the step, so no step meets the rule and the file keeps
#: its own: paper-a-los-route's run at 0.0025 s is 3.8e-2 m off the run at 0.005 s, and every
#: candidate 0.12-0.70 m off (benchmarks/README.md, "Default steps"); showing that here would take
#: 2 M physics steps.
NOT_CONVERGED = {"paper-a-los-route"}


def _rk4(name: str) -> bool:
    return load_scenario(name).vessel()[0].timestep is not None


RK4 = [n for n in SHIPPED if _rk4(n) and n not in FIRST_ORDER and n not in NOT_CONVERGED]
EULER = [n for n in SHIPPED if not _rk4(n)]


@pytest.mark.slow
@pytest.mark.parametrize("name", RK4)
def test_the_default_step_is_the_largest_within_a_micrometre_of_the_converged_run(name):
    scenario = load_scenario(name)
    s = scenario.settings
    step, period = s["timestep"], s["control_period"]
    reference = run_at(scenario, step / REFERENCE_DIVISOR)
    # d bounds the reference's own error: each verdict below holds with the true error anywhere in +-d
    d = errors(run_at(scenario, 2 * step / REFERENCE_DIVISOR), reference)[0]
    assert d < TOLERANCE / 10, f"reference not converged: {d:.3e} m"
    error = errors(run_at(scenario, step), reference)[0]
    assert error + d < TOLERANCE, f"{name} at {step:g} s: {error:.3e} m (+- {d:.1e})"
    larger = next_larger(step, period)
    if larger is not None and name not in SAMPLES_NEED_LESS:
        coarse = errors(run_at(scenario, larger), reference)[0]
        assert coarse - d >= TOLERANCE, f"{name}: {larger:g} s is within {coarse:.3e} m (+- {d:.1e}): could be larger"


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(FIRST_ORDER))
def test_a_load_held_over_each_physics_step_leaves_a_low_order_error_so_the_file_keeps_its_step(name):
    scenario = load_scenario(name)
    s = scenario.settings
    step, period, duration = s["timestep"], s["control_period"], FIRST_ORDER[name]
    assert "timestep" in scenario.data["scenario"]
    reference = run_at(scenario, step / REFERENCE_DIVISOR, duration=duration)
    error = errors(run_at(scenario, step, duration=duration), reference)[0]
    half = errors(run_at(scenario, step / 2, duration=duration), reference)[0]
    # With e(h) = C h^p and a reference at h/8, e(h) / e(h/2) = (1 - 8^-p) / (2^-p - 8^-p): 1.5 as
    # p -> 0, 2.33 at first order, 4.2 at second, ~16 at RK4's fourth.  The measured ratio gives p;
    # the step the rule would need is then h (1e-6 m / e(h))^(1/p), below the series' finest (Ts/1000).
    ratio = error / half
    assert ratio < 3.0, f"{name}: {error:.3e} / {half:.3e} m: not a low-order error"
    order = _order(ratio)
    needed = 0.0 if order == 0.0 else step * (TOLERANCE / error) ** (1 / order)
    assert error >= TOLERANCE and needed < min(candidate_steps(period)), (name, error, order, needed)


def _order(ratio: float) -> float:
    """The order p with (1 - 8^-p) / (2^-p - 8^-p) = ratio (0 at or below the p -> 0 limit, 1.5)."""

    def r(p):
        return (1 - 8.0**-p) / (2.0**-p - 8.0**-p)

    if ratio <= 1.5:
        return 0.0
    lo, hi = 1e-6, 8.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if r(mid) < ratio else (lo, mid)
    return hi


@pytest.mark.parametrize("name", sorted(NOT_CONVERGED | set(FIRST_ORDER)))
def test_a_scenario_the_rule_cannot_serve_names_its_own_step(name):
    assert "timestep" in load_scenario(name).data["scenario"]


@pytest.mark.parametrize("name", EULER)
def test_a_vessel_without_an_rk4_step_runs_euler_at_its_files_step(name):
    """The linear plants (paper A) have no plugin: the rule (an RK4 rule) does not apply, the
    file's step stands, and ``auto`` runs Euler."""
    scenario = load_scenario(name)
    assert "timestep" in scenario.data["scenario"]
    assert scenario.build().plant.integrator == "euler"
