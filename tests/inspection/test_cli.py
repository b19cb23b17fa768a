"""gmpc plan-inspection and gmpc inspect."""

from __future__ import annotations

import json

from click.testing import CliRunner

from gmpc.cli import cli

from ._designs import QUICK


def test_plan_inspection_json_and_program(tmp_path):
    out = tmp_path / "quick.avail"
    res = CliRunner().invoke(cli, ["plan-inspection", str(QUICK), "--json", "--runs", "6",
                                   "--program", str(out)])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    f = data["features"][0]
    assert (f["name"], f["n_points"], f["criterion"]) == ("BORE", 6, "minimum_zone")
    assert f["detection_probability"] == 0.5
    assert [c["name"] for c in f["characteristics"]] == ["BORE.roundness", "BORE.diameter"]
    assert data["lot"]["sample_size"] == 5 and data["lot"]["acceptance_number"] == 1
    assert len(data["lot"]["curve_p"]) == len(data["lot"]["curve_pa"]) == 41
    assert out.exists() and out.with_suffix(".toml").exists()
    assert "wrote" in res.stderr
    run = CliRunner().invoke(cli, ["run", str(out)])
    assert run.exit_code == 0, run.output
    assert "BORE_F" in run.stdout


def test_inspect_reports_counts_beside_the_plan(tmp_path):
    report = tmp_path / "parts.tsv"
    res = CliRunner().invoke(cli, ["inspect", str(QUICK), "--lot", "9", "--runs", "6",
                                   "--json", "--report", str(report)])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert data["lot_size"] == 9 and data["sample_size"] == 5
    assert data["decision"] in ("accept", "reject")
    assert sum(data["counts"][k] for k in ("true_accept", "false_accept", "true_reject",
                                           "false_reject")) == 5
    assert data["comparison"]["false_accept"]["predicted"] == data["plan"]["predictions"][
        "p_escape"]
    assert len(data["parts"]) == 5
    lines = report.read_text().splitlines()
    assert lines[0].split("\t")[:3] == ["part", "defect", "conforming"] and len(lines) == 6
    text = CliRunner().invoke(cli, ["inspect", str(QUICK), "--lot", "9", "--runs", "6"])
    assert text.exit_code == 0 and "escapes" in text.stdout


def test_a_bad_design_is_one_line_naming_the_key(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(QUICK.read_text().replace("accept_rate = 0.15", "accept_rate = 0.45"))
    res = CliRunner().invoke(cli, ["plan-inspection", str(bad)])
    assert res.exit_code == 1
    assert res.output.strip().splitlines() == [
        f"Error: {bad}: reliability.accept_rate: (0.45) must not exceed process.defect_rate "
        "(0.3): inspection cannot leave more defective parts than the process makes."]
