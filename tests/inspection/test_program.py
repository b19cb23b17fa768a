"""The generated program: it checks, runs, measures the planned points and reports them."""

from __future__ import annotations

import tomllib

import numpy as np
import pytest
from click.testing import CliRunner

import gmpc
from gmpc.cli import cli
from gmpc.inspection import design_from_dict, plan_inspection, read_design, write_program
from gmpc.inspection._measure import MeasurementSession
from gmpc.inspection._process import draw_part
from gmpc.inspection._program import printed_names
from gmpc.inspection._toml import dumps_toml
from gmpc.interpreter import check

from ._designs import BLOCK, CAST, QUICK, perfect_dict, quick_plan


@pytest.fixture(scope="module")
def block_plan():
    return plan_inspection(read_design(BLOCK), runs=4)


@pytest.fixture(scope="module")
def cast_plan():
    return plan_inspection(read_design(CAST), runs=4)


@pytest.mark.parametrize("which", ["block", "cast", "quick"])
def test_generated_programs_check_run_and_report_every_feature(which, block_plan, cast_plan,
                                                               tmp_path, monkeypatch):
    plan = {"block": block_plan, "cast": cast_plan, "quick": quick_plan()}[which]
    assert [d for d in check(plan.program) if d.severity == "error"] == []
    prog, side = write_program(plan, tmp_path / "inspect.avail")
    runner = CliRunner()
    res = runner.invoke(cli, ["check", prog])
    assert res.exit_code == 0, res.output
    res = runner.invoke(cli, ["run", prog, "--json", str(tmp_path / "run.json")])
    assert res.exit_code == 0, res.output
    assert "=== END OF PROGRAM: complete" in res.output
    import json

    printed = {p["name"] for p in json.loads((tmp_path / "run.json").read_text())["printed"]}
    for f in plan.design_obj.inspect:
        for c in f.characteristics:
            name, _ = printed_names(f)[c.quantity]
            assert name in printed, (c.name, name)


def test_the_program_measures_exactly_the_planned_points():
    # On a perfect part, with no noise and no operator scatter, every measured point is
    # the planned nominal point (the bore's wall passes through them).
    design = design_from_dict(perfect_dict(), path=QUICK)
    plan = plan_inspection(design, runs=2)
    session = MeasurementSession(design, plan.program)
    part = draw_part(design, np.random.default_rng(0), defect=False)
    run = session.measure(part.data, 0)
    pts = np.asarray(run.result.elements["BORE_P"]["points"])
    np.testing.assert_allclose(pts, plan.features[0].points, atol=1e-9)
    assert len(pts) == plan.features[0].n_points == 7


def test_the_programs_own_evaluation_agrees_with_gmpc_geometry(block_plan):
    design = block_plan.design_obj
    session = MeasurementSession(design, block_plan.program)
    part = draw_part(design, np.random.default_rng(4), defect=False)
    run = session.measure(part.data, 4)
    res = run.result
    for f in design.inspect:
        for c in f.characteristics:
            name, axis = printed_names(f)[c.quantity]
            shown = res.values(name, axis)[-1]
            # the program prints least-squares edges and minimum zones, as evaluated here
            assert shown == pytest.approx(run.values[c.name], rel=1e-9, abs=1e-12), c.name
    pts = np.asarray(res.elements["TOPF_P"]["points"])
    assert res.values("TOPF_F", "D")[-1] == pytest.approx(
        gmpc.fit_plane(pts, method="minimum_zone").form_error, rel=1e-9)


def test_the_plans_cycle_time_is_the_simulated_run(cast_plan):
    ct = cast_plan.cycle_time
    assert ct["points"] == 20 + 7 and ct["manual_points"] == 7  # the clock counts both
    assert ct["manual"] == pytest.approx(7 * 5.0)  # manual_time = 5 s per operator hit
    assert ct["total"] == pytest.approx(ct["moving"] + ct["probing"] + ct["manual"])
    # 20 probings of approach_distance 0.0917 in at 0.2 in/s with a dwell of 0.2 s each
    assert cast_plan.features[0].cycle_time > 20 * (0.0917 / 0.2 + 0.2)


def test_sidecar_round_trips_through_toml(cast_plan, tmp_path):
    from gmpc.inspection import sidecar_data

    data = sidecar_data(cast_plan)
    assert tomllib.loads(dumps_toml(data, header="a\nb")) == data
    assert data["operator"]["TOP"] == {"feature": "plate", "face": "top"}


def test_write_program_keeps_the_design_and_edited_files(tmp_path):
    # issue 15, section 1, in the Python API: the sidecar of bore.avail is bore.toml
    design_path = tmp_path / "bore.toml"
    design_path.write_text(QUICK.read_text())
    plan = plan_inspection(read_design(design_path), runs=4)
    with pytest.raises(gmpc.InvalidInputError, match="the sidecar of path .* is one of "
                                                     "this command's inputs"):
        write_program(plan, tmp_path / "bore.avail", force=True)
    assert design_path.read_text() == QUICK.read_text()
    prog, side = write_program(plan, tmp_path / "inspect.avail")
    with pytest.raises(gmpc.InvalidInputError, match="exists and may hold edits; pass "
                                                     "force=True"):
        write_program(plan, prog)
    assert write_program(plan, prog, force=True) == (prog, side)
