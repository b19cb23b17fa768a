"""The plan as DMIS: it checks, runs, measures the planned points in the AVAIL program's
order, and gives the same values, and so the same decisions, as the AVAIL program."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from click.testing import CliRunner

from gmpc.cli import cli
from gmpc.errors import InvalidInputError
from gmpc.inspection import design_from_dict, plan_inspection, read_design, write_program
from gmpc.inspection._design_gdt import CALLOUTS
from gmpc.inspection._dmis_program import dmis_program_text
from gmpc.inspection._measure import MeasurementSession, decide_part
from gmpc.inspection._process import draw_part
from gmpc.interpreter import check, parse

from ._designs import BLOCK, CAST, QUICK, quick_dict, quick_plan


@pytest.fixture(scope="module")
def plans():
    return {"quick": quick_plan(), "cast": plan_inspection(read_design(CAST), runs=4),
            "block": plan_inspection(read_design(BLOCK), runs=4),
            "position": plan_inspection(read_design(CAST.with_name(
                "cast_bore_position.toml")), runs=4),
            "callouts": plan_inspection(read_design(CAST.with_name(
                "cast_bore_callouts.toml")), runs=4),
            "faces": plan_inspection(read_design(CAST.with_name("block_faces.toml")),
                                     runs=4)}


def _dmis(plan):
    return dmis_program_text(plan.design_obj, plan.features, source=plan.design)


@pytest.mark.parametrize("which", ["quick", "cast", "block", "position", "callouts",
                                   "faces"])
def test_the_dmis_plan_takes_the_avail_program_s_points_and_values(plans, which):
    plan = plans[which]
    design = plan.design_obj
    text = _dmis(plan)
    assert check(text, dialect="dmis") == ()
    session = MeasurementSession(design, plan.program)
    dmis_session = MeasurementSession(design, text, dialect="dmis")
    U = {c.name: c.expanded_uncertainty for f in plan.features for c in f.characteristics}
    rng = np.random.default_rng(20261216)
    agree = 0
    for k in range(6):
        part = draw_part(design, rng, defect=bool(k % 2))
        seed = np.random.SeedSequence([7, k])
        avail = session.measure(part.data, seed).values
        run = dmis_session.measure(part.data, np.random.SeedSequence([7, k]))
        dmis, res = run.values, run.result
        assert dmis.keys() == avail.keys()
        for name, v in avail.items():
            assert abs(dmis[name] - v) < 1e-9, (name, dmis[name], v)
        # The program's own outputs are those values, and their INTOL/OUTOL the
        # specification's verdict on them.
        outputs = {o["label"]: o["values"] for o in res.outputs if o["label"][:2] == "TA"}
        for f in design.inspect:
            for c in f.characteristics:
                if c.quantity in CALLOUTS:  # GD&T: evaluated by gmpc, as for AVAIL
                    continue
                label = next(lab for lab in outputs if lab.startswith(f"TA({f.name}_") and
                             _quantity(lab, f.name) == c.quantity)
                got = outputs[label]
                assert abs(got["actual"] - avail[c.name]) < 1e-9, (label, got, avail[c.name])
                inside = (c.lower is None or c.lower <= avail[c.name]) and \
                    (c.upper is None or avail[c.name] <= c.upper)
                assert got["status"] == ("INTOL" if inside else "OUTOL")
        agree += decide_part(design, dmis, U)[0] == decide_part(design, avail, U)[0]
    assert agree == 6


def _quantity(label: str, name: str) -> str:
    code = label[len(f"TA({name}_"):-1]
    return {"R": "roundness", "D": "diameter", "S": "straightness", "F": "flatness",
            "D1": "diagonal_1", "D2": "diagonal_2", "A1": "swa", "A2": "sea"}[code]


def test_plan_inspection_writes_dmis_by_the_extension_and_it_runs(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    runner = CliRunner()
    res = runner.invoke(cli, ["plan-inspection", str(QUICK), "--runs", "4", "--program",
                              "bore.dmi"])
    assert res.exit_code == 0, res.output
    text = (tmp_path / "bore.dmi").read_text()
    assert text.startswith("DMISMN/'QUICK_BORE',05.3\n")
    assert (tmp_path / "bore.toml").exists()
    res = runner.invoke(cli, ["run", "bore.dmi", "--json", "run.json"])
    assert res.exit_code in (0, 4), res.output
    assert "=== END OF PROGRAM: complete" in res.output
    res = runner.invoke(cli, ["check", "bore.dmi"])
    assert res.exit_code == 0


def test_write_program_keeps_avail_for_other_names(plans, tmp_path):
    from pathlib import Path

    prog, _ = write_program(plans["quick"], tmp_path / "bore.avail")
    assert Path(prog).read_text() == plans["quick"].program
    prog, _ = write_program(plans["quick"], tmp_path / "bore_d.DMIS")
    assert Path(prog).read_text().startswith("DMISMN/")


INJECTED = ["x\nTEXT/OUTFIL,'INJECTED'", "x\nGOTO/0,0,-100", "x'\nGOTO/0,0,-100\n$$",
            "x $\nGOTO/0,0,-100"]


@pytest.mark.parametrize("text", INJECTED)
def test_design_text_cannot_add_dmis_statements(text):
    def program(description, source="design.toml"):
        d = quick_dict()
        d["description"] = description
        design = design_from_dict(d, path=QUICK)
        return dmis_program_text(design, quick_plan().features, source=source)

    clean = parse(program("plain"), dialect="dmis").statements
    for prog in (program(text), program("plain", source=text)):
        assert check(prog, dialect="dmis") == ()
        got = parse(prog, dialect="dmis").statements
        assert [(s.command, len(s.args)) for s in got] == \
            [(s.command, len(s.args)) for s in clean]
        # Whatever was injected stays in a comment or in the program's quoted name.
        for line in prog.splitlines():
            if "INJECTED" in line or "0,0,-100" in line:
                assert line.startswith(("$$ ", "DMISMN/'")), line


def test_a_feature_name_that_is_not_a_name_is_refused():
    design = design_from_dict(quick_dict(), path=QUICK)
    bad = dataclasses.replace(quick_plan().features[0], name="BORE)=FEAT")
    design = dataclasses.replace(
        design, inspect=(dataclasses.replace(design.inspect[0], name=bad.name),))
    with pytest.raises(InvalidInputError, match="a feature's name .* cannot be written into"):
        dmis_program_text(design, [bad], source="d.toml")
