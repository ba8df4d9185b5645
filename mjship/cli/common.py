"""What the commands share: the scenario named on the command line with its ``--set`` overrides, a progress bar."""

from __future__ import annotations

import sys
import tomllib

from tqdm import tqdm

from mjship.core.progress import stream as progress_stream
from mjship.scenario.checks import DEFAULT_MAX_STEPS, SECONDS_PER_STEP, step_budget
from mjship.scenario.scenario import Scenario, ScenarioError, load_scenario, shadowed_shipped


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


def _shown(item: str) -> str:
    """``item`` as an error message echoes it: at most 80 characters."""
    return item if len(item) <= 80 else f"{item[:60]}... ({len(item)} characters)"


def parse_value(item: str, value: str):
    """The one TOML value of ``--set KEY=VALUE`` (a bare word is a string); anything else is refused:
    a second line or a ``#`` comment would otherwise be dropped silently."""
    if "\n" in value or "\r" in value:
        raise ScenarioError(f"--set {_shown(item)!r}: the value must be one TOML value on one line (it has a newline)")
    try:
        parsed = tomllib.loads(f"v = {value}")["v"]
    except tomllib.TOMLDecodeError:
        if "#" in value:
            raise ScenarioError(
                f"--set {_shown(item)!r}: the value must be one TOML value (quote a string that has a '#')"
            ) from None
        return value  # a bare word is a string
    try:  # a comment after the value swallows the closing bracket: `[20.0 # twenty]`
        single = tomllib.loads(f"v = [{value}]")["v"]
    except tomllib.TOMLDecodeError:
        single = None
    if single is None or len(single) != 1:
        raise ScenarioError(
            f"--set {_shown(item)!r}: the value must be one TOML value, with nothing after it (no '#' comment)"
        )
    return parsed


def note_seed(seed, where: str) -> None:
    """Say what a seed of more than 64 bits does (it is used, not truncated): one line on stderr."""
    if isinstance(seed, int) and seed >= 2**64:
        print(
            f"mjship: note: {where} = {str(seed)[:12]}... ({len(str(seed))} digits) is used in full: "
            f"numpy.random.default_rng takes any non-negative integer; summary.json records it",
            file=sys.stderr,
        )


def scenario_from_args(args) -> Scenario:
    """The scenario named on the command line, with its ``--set`` overrides applied."""
    shadowed = shadowed_shipped(args.scenario)
    if shadowed is not None:
        print(
            f"mjship: note: {shadowed!r} is the local file ./{shadowed}, not the shipped scenario {shadowed} "
            f"(rename the file to use that)",
            file=sys.stderr,
        )
    scenario = load_scenario(args.scenario)
    for item in args.overrides:
        key, sep, value = item.partition("=")
        section, dot, name = key.partition(".")
        if not sep or not dot or not name:
            raise ScenarioError(f"--set {item!r}: expected SECTION.KEY=VALUE")
        parsed = parse_value(item, value)
        try:
            scenario = scenario.with_changes(section, **{name: parsed})
        except ScenarioError as err:
            raise ScenarioError(f"--set {_shown(item)}: {err}") from None
    note_seed(scenario.settings["seed"], "[scenario].seed")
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
