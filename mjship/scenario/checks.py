"""Checks made before a command starts work, worded in the user's keys and units."""

from __future__ import annotations

#: Default physics-step budget of one run: 25x the longest shipped scenario
#: (paper-a-five-state-physical, 2e5 steps); ``--max-steps`` raises it.
DEFAULT_MAX_STEPS = 5_000_000
#: Rough cost of one physics step with its control and logging [s] (CyberShip,
#: ~15 us measured on the development machine); only used to word the estimate.
SECONDS_PER_STEP = 15e-6


def _duration_words(seconds: float) -> str:
    if seconds < 120:
        return f"{seconds:.0f} s"
    if seconds < 7200:
        return f"{seconds / 60:.0f} min"
    if seconds < 2 * 86400:
        return f"{seconds / 3600:.1f} h"
    return f"{seconds / 86400:.3g} days"


def step_budget(settings: dict, *, max_steps: int | None = None) -> None:
    """Refuse a run whose physics steps exceed the budget, saying the estimate.

    ``settings`` is a scenario's ``[scenario]`` table with defaults
    (``duration``, ``timestep``, ``control_period`` in s).
    """
    from mjship.core.schema import ScenarioError

    budget = DEFAULT_MAX_STEPS if max_steps is None else max_steps
    steps = settings["duration"] / settings["timestep"]
    if steps <= budget:
        return
    rows = settings["duration"] / settings["control_period"]
    raise ScenarioError(
        f"[scenario].duration = {settings['duration']:g} s at [scenario].timestep = {settings['timestep']:g} s is "
        f"{steps:.3g} physics steps (about {_duration_words(steps * SECONDS_PER_STEP)}, {rows:.3g} log rows), over "
        f"the budget of {budget:.3g}; shorten the run, or pass --max-steps {int(steps) + 1} to run it anyway"
    )


def settle_time(settle: float, duration: float, *, flag: str = "--settle") -> None:
    """``--settle`` [s] must lie in [0, duration)."""
    from mjship.core.schema import ScenarioError

    if not (settle == settle and 0 <= settle < duration):
        raise ScenarioError(
            f"{flag} {settle:g}: must be at least 0 s and less than the run's [scenario].duration = {duration:g} s"
        )
