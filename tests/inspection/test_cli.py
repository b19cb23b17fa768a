"""gmpc plan-inspection and gmpc inspect."""

from __future__ import annotations

import json

import pytest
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
    assert data["lot_size"] == 9 and data["sample_size"] == 5 and data["unit"] == "mm"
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


# ---------------------------------------------------------------------------------
# Issue 15: no lost data, surviving failed Monte Carlo runs, verdicts, bounds


def _invoke(*args):
    return CliRunner().invoke(cli, [str(a) for a in args])


def _scattered(tmp_path, scatter: float, name: str = "bore.toml"):
    """The quick bore with the operator's manual hits scattered by `scatter` mm."""
    design = tmp_path / name
    design.write_text(QUICK.read_text().replace("manual_scatter = 0.002",
                                                f"manual_scatter = {scatter}"))
    return design


def test_program_named_like_the_design_never_replaces_it(tmp_path):
    # issue 15, section 1: the sidecar of cast_bore.avail is cast_bore.toml, the design
    design = tmp_path / "cast_bore.toml"
    design.write_text(QUICK.read_text())
    before = design.read_bytes()
    for extra in ((), ("--force",)):
        res = _invoke("plan-inspection", design, "--runs", "6", "--program",
                      tmp_path / "cast_bore.avail", *extra)
        assert res.exit_code == 1
        assert res.stderr == (f"Error: the sidecar of --program ('{tmp_path}/cast_bore.toml') "
                              f"is one of this command's inputs ('{design}'); choose another "
                              "file so that the input is kept.\n")
    assert design.read_bytes() == before
    assert not (tmp_path / "cast_bore.avail").exists()
    res = _invoke("plan-inspection", design, "--program", design)
    assert res.exit_code == 1 and "must not end in .toml" in res.stderr


def test_existing_program_and_sidecar_need_force(tmp_path):
    prog = tmp_path / "quick.avail"
    prog.write_text("! my edits\n")
    res = _invoke("plan-inspection", QUICK, "--runs", "6", "--program", prog)
    assert res.exit_code == 1
    assert f"--program ('{prog}') exists and may hold your edits; give --force" in res.stderr
    assert prog.read_text() == "! my edits\n"
    prog.unlink()
    prog.with_suffix(".toml").write_text("# my sidecar\n")
    res = _invoke("plan-inspection", QUICK, "--runs", "6", "--program", prog)
    assert res.exit_code == 1 and "the sidecar of --program" in res.stderr
    assert not prog.exists()
    res = _invoke("plan-inspection", QUICK, "--runs", "6", "--program", prog, "--force")
    assert res.exit_code == 0, res.output
    assert prog.read_text().startswith("!") and "BORE" in prog.read_text()
    assert "[probe]" in prog.with_suffix(".toml").read_text()
    assert [p.name for p in tmp_path.iterdir() if p.name.endswith(".part")] == []


def test_a_few_failed_monte_carlo_runs_are_reported_with_their_seeds(tmp_path):
    # Operator hits scattered by 0.3 mm: 2 of the 20 runs find no surface (10%, allowed)
    design = _scattered(tmp_path, 0.3)
    res = _invoke("plan-inspection", design, "--runs", "20", "--json")
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    failed = data["mc_failures"]
    assert [f["run"] for f in failed] == [5, 15]
    assert failed[0]["seed"] == "numpy.random.SeedSequence([77, 7]).spawn(20)[5]"
    assert "surface not found" in failed[0]["message"]
    assert any("2 of 20 Monte Carlo runs failed (runs 5, 15)" in n for n in data["notes"])
    assert res.stderr.startswith("Warning: 2 Monte Carlo runs of 20 failed")
    # the seed draws the run again: the same run fails the same way
    import numpy as np

    from gmpc.errors import MachineError, ProgramError
    from gmpc.inspection import plan_inspection, read_design
    from gmpc.inspection._measure import MeasurementSession
    from gmpc.inspection._process import draw_part

    plan = plan_inspection(read_design(design), runs=20)
    child = np.random.SeedSequence([77, 7]).spawn(20)[5]  # the reported seed, as Python
    part_seq, machine_seq = child.spawn(2)
    part = draw_part(plan.design_obj, np.random.default_rng(part_seq), defect=False)
    session = MeasurementSession(plan.design_obj, plan.program)
    with pytest.raises((MachineError, ProgramError)) as info:
        session.measure(part.data, machine_seq)
    assert str(info.value) == failed[0]["message"]


def test_too_many_failed_runs_write_the_program_so_line_numbers_mean_something(tmp_path):
    design = _scattered(tmp_path, 1.0)
    prog = tmp_path / "prog.avail"
    res = _invoke("plan-inspection", design, "--runs", "20", "--program", prog)
    assert res.exit_code == 1
    msg = res.stderr
    assert msg.startswith("Error: the Monte Carlo study failed in 9 of 20 runs (at most 10% "
                          "may fail); the first, run 0, on the generated program: MEASURE/")
    assert msg.rstrip().endswith(f"(line numbers refer to {prog}, written; no sidecar, "
                                 "since nothing was planned)")
    import re

    line = int(re.search(r"at line (\d+), column", msg).group(1))
    assert prog.read_text().splitlines()[line - 1].strip().startswith("MEASURE/")
    assert not prog.with_suffix(".toml").exists()
    res = _invoke("plan-inspection", design, "--runs", "20")
    assert "give --program FILE to write it" in res.stderr


def test_inspect_exit_status_is_the_lot_decision(tmp_path):
    res = _invoke("inspect", QUICK, "--lot", "9", "--runs", "6", "--json")
    assert json.loads(res.stdout)["decision"] == "accept" and res.exit_code == 0
    # every bore made 0.12 mm oversize in diameter (tolerance +-0.1): the lot is rejected
    oversize = tmp_path / "oversize.toml"
    oversize.write_text(QUICK.read_text().replace("radius = { value = 0.0, sigma = 0.01 }",
                                                  "radius = { value = 0.06, sigma = 0.001 }"))
    res = _invoke("inspect", oversize, "--lot", "9", "--runs", "6", "--json")
    data = json.loads(res.stdout)
    assert data["decision"] == "reject" and res.exit_code == 4
    assert data["counts"]["rejected"] == 5
    text = _invoke("inspect", oversize, "--lot", "9", "--runs", "6")
    assert text.exit_code == 4 and "lot REJECTED" in text.stdout


def test_inspect_report_never_replaces_the_design(tmp_path):
    design = tmp_path / "d.toml"
    design.write_text(QUICK.read_text())
    res = _invoke("inspect", design, "--lot", "9", "--runs", "6", "--report", design)
    assert res.exit_code == 1 and "--report" in res.stderr
    assert design.read_text() == QUICK.read_text()


def test_huge_lots_and_point_counts_are_refused_up_front(tmp_path):
    import time

    t0 = time.perf_counter()
    res = _invoke("inspect", QUICK, "--lot", "1000000000", "--runs", "6")
    assert res.exit_code == 1
    assert res.stderr == ("Error: a lot of 1,000,000,000 parts needs 1e+09 points, more than "
                          "the budget of 10,000,000; raise it with --max-points if the work "
                          "is intended.\n")
    design = tmp_path / "many.toml"
    text = QUICK.read_text()
    assert "[[inspect]]" in text
    design.write_text(text.replace('surface = "bore"', 'surface = "bore"\npoints = 1000000',
                                   1))
    res = _invoke("plan-inspection", design)
    assert res.exit_code == 1
    assert "30 Monte Carlo runs of the program's 1,000,000 points needs" in res.stderr
    assert "--max-points" in res.stderr
    assert time.perf_counter() - t0 < 20  # refused before the work (it took minutes)
    res = _invoke("inspect", QUICK, "--lot", "9", "--runs", "6", "--max-points", "100")
    assert res.exit_code == 1 and "budget of 100;" in res.stderr


def test_timeout_stops_the_study(tmp_path):
    res = _invoke("plan-inspection", QUICK, "--runs", "2000", "--timeout", "0.5")
    assert res.exit_code == 1
    assert "the Monte Carlo study, after" in res.stderr
    assert "stopped at the time limit of 0.5 s; raise it with --timeout" in res.stderr


def test_lot_report_grammar():
    import dataclasses

    from gmpc.cli._inspect import format_lot
    from gmpc.inspection import inspect_lot

    from ._designs import quick_plan

    lot = inspect_lot(quick_plan(), lot_size=1)
    one = dataclasses.replace(lot, decision="accept", counts={
        **lot.counts, "false_accept": 1, "outgoing_nonconforming": 1, "inspected": 1,
        "not_proven": 1})
    text = format_lot(one, "quick.toml", 77)
    assert "GMP/C lot of 1 part from" in text
    assert "1 part; 1 verdict not proven" in text
    assert "1 nonconforming part passed the inspection" in text
    assert "1 nonconforming part goes to the customer" in text
