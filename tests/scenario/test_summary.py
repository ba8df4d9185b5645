"""summary.json is the same from the Python API and from ``mjship run`` (sections included)."""

import json

from mjship.cli.main import main
from mjship.core.output import write_json
from mjship.scenario.scenario import load_scenario


def _without_wall_time(summary: dict) -> dict:
    return {k: v for k, v in summary.items() if k != "wall_time_s"}


def test_python_api_summary_equals_mjship_run(tmp_path):
    out = tmp_path / "run"
    assert main(["run", "container-zigzag-10-10", "--out", str(out), "--set", "scenario.duration=200.0"]) == 0
    from_cli = json.loads((out / "summary.json").read_text())
    scenario = load_scenario("container-zigzag-10-10").with_changes("scenario", duration=200.0)
    log, setup = scenario.run()
    write_json(scenario.summary(log, setup), tmp_path / "api.json")
    from_api = json.loads((tmp_path / "api.json").read_text())
    assert "manoeuvre" in from_api  # a section that used to come only from the command line
    assert _without_wall_time(from_api) == _without_wall_time(from_cli)
