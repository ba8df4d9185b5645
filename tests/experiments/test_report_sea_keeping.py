"""``mjship report sea-keeping``: refuses a user's folder (the output-folder policy of
:mod:`mjship.core.outdir`); the quick report is strict JSON with every target row."""

import json
import math

import pytest

from mjship.cli import main


def test_refuses_to_replace_a_folder_it_did_not_write(tmp_path, capsys):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "notes.txt").write_text("keep me")
    assert main(["report", "sea-keeping", "--out", str(out), "--quick"]) == 2
    assert "folder exists and is not empty" in capsys.readouterr().err
    assert (out / "notes.txt").read_text() == "keep me"
    assert main(["report", "sea-keeping", "--out", str(out), "--quick", "--force"]) == 2
    assert "not a folder mjship wrote" in capsys.readouterr().err
    assert (out / "notes.txt").read_text() == "keep me"


def test_paper_a_report_still_registered():
    from mjship.cli.main import build_parser

    args = build_parser().parse_args(["report", "paper-a", "--out", "x"])
    assert args.report == "paper-a"


@pytest.mark.slow
def test_quick_report(tmp_path):
    out = tmp_path / "sk"
    assert main(["report", "sea-keeping", "--out", str(out), "--quick"]) == 0
    summary = json.loads((out / "summary.json").read_text(), parse_constant=lambda c: pytest.fail(c))
    items = {row["item"] for row in summary["targets"]}
    assert items == {"1", "2", "3", "4"}
    assert all(
        row["verdict"] in ("met", "reported", "not measured") or row["verdict"].startswith("MISSED")
        for row in summary["targets"]
    )
    # the cross-current row holds the measured ILOS offset of the run it reports
    ilos = summary["ilos"]["cross_current_ilos"]["legs"][0]["late_mean"]
    row = next(r for r in summary["targets"] if "ILOS" in r["target"] and "cross current" in r["target"])
    assert row["measured"] == pytest.approx(abs(ilos)) and math.isfinite(row["measured"])
    # the heading rows hold the observer run's numbers: to the tangent, and to the path-following heading
    eight = summary["wave_filter"]["cybership_eight"]["sea, model-based observer"]
    rows = {r["target"]: r for r in summary["targets"]}
    tangent = rows["CyberShip eight: heading error RMS, model-based observer"]
    assert tangent["measured"] == pytest.approx(math.degrees(eight["rms_heading_error"]))
    reading = next(r for t, r in rows.items() if t.startswith("(also) heading RMS against the heading"))
    assert reading["measured"] == pytest.approx(math.degrees(eight["rms_heading_to_floor"]))
    assert summary["wave_filter"]["cybership_heading_floor"] == eight["rms_heading_floor"]
    for name in ("report.md", "legs.png", "current_and_sea.png", "station_keep.png", "heading_floor.png"):
        assert (out / name).stat().st_size > 0
    assert main(["report", "sea-keeping", "--out", str(out), "--quick"]) == 2  # not replaced without --force
    assert main(["report", "sea-keeping", "--out", str(out), "--quick", "--force"]) == 0  # its own report is replaced
