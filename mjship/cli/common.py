"""What the commands share: the scenario named on the command line with its ``--set`` overrides, a progress bar."""

from __future__ import annotations

import sys
import tomllib

from tqdm import tqdm

from mjship.core.progress import stream as progress_stream
from mjship.scenario.checks import DEFAULT_MAX_STEPS, SECONDS_PER_STEP, step_budget
from mjship.scenario.scenario import Scenario, ScenarioError, load_scenario


def add_overrides(parser) -> None:
    parser.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="SECTION.KEY=VALUE",
        help='override a scenario value, e.g. --set vessel.params="lefeber" (VALUE is a TOML value; repeatable)',
    )
    parser.add_argument(
        "--max-steps",
        type=int,
        default=None,
        metavar="N",
        help=f"refuse a run of more than N physics steps (duration / timestep; default "
        f"{DEFAULT_MAX_STEPS:.0e}, about {DEFAULT_MAX_STEPS * SECONDS_PER_STEP / 60:.0f} min)",
    )


def scenario_from_args(args) -> Scenario:
    """The scenario named on the command line, with its ``--set`` overrides applied."""
    scenario = load_scenario(args.scenario)
    for item in args.overrides:
        key, sep, value = item.partition("=")
        section, dot, name = key.partition(".")
        if not sep or not dot or not name:
            raise ScenarioError(f"--set {item!r}: expected SECTION.KEY=VALUE")
        try:
            parsed = tomllib.loads(f"v = {value}")["v"]
        except tomllib.TOMLDecodeError:
            parsed = value  # a bare word is a string
        try:
            scenario = scenario.with_changes(section, **{name: parsed})
        except ScenarioError as err:
            raise ScenarioError(f"--set {item}: {err}") from None
    max_steps = getattr(args, "max_steps", None)
    if max_steps is not None and max_steps < 1:
        raise ScenarioError(f"--max-steps {max_steps}: must be at least 1")
    step_budget(scenario.settings, max_steps=max_steps)
    return scenario


def _progress(description: str):
    """A progress line on stderr for runs that last: in a terminal from the start, in a log
    file (not a terminal) only once the run has taken 5 s, then every ~10 s and at the end."""
    tty = sys.stderr.isatty()
    bar = tqdm(
        total=None,
        desc=description,
        unit="step",
        leave=not tty,
        disable=False,
        file=progress_stream(),  # one line per state outside a terminal
        mininterval=0.1 if tty else 10.0,
        delay=0.0 if tty else 5.0,
    )

    def update(done, total):
        if bar.total is None:
            bar.total = total
        bar.update(done - bar.n)
        if done == total:
            bar.close()

    return update
