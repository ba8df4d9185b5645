"""What the commands share: the scenario named on the command line with its ``--set`` overrides, a progress bar."""

from __future__ import annotations

import sys
import tomllib

from tqdm import tqdm

from mjship.scenario.scenario import Scenario, ScenarioError, load_scenario


def add_overrides(parser) -> None:
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="SECTION.KEY=VALUE",
                        help="override a scenario value, e.g. --set vessel.params=\"lefeber\" "
                             "(VALUE is a TOML value; repeatable)")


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
        scenario = scenario.with_changes(section, **{name: parsed})
    return scenario


def _progress(description: str):
    bar = tqdm(total=None, desc=description, unit="step", leave=False, disable=None, file=sys.stderr)

    def update(done, total):
        if bar.total is None:
            bar.total = total
        bar.n = done
        if done == total or done % 50 == 0:
            bar.refresh()
        if done == total:
            bar.close()
    return update
