"""Broken DMIS programs: each file in broken_dmis/ lists, at its end, the exact
diagnostics (code, line:column, message) that `check` must report for it, in order."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from click.testing import CliRunner

from gmpc.cli import cli
from gmpc.errors import ProgramSyntaxError
from gmpc.interpreter import check, parse

BROKEN = Path(__file__).parent / "broken_dmis"
_EXPECT = re.compile(r"^\$\$ expect-(error|warning): (\S+) (\d+):(\d+) (.*)$", re.M)


def _cases():
    files = sorted(BROKEN.glob("*.dmi"))
    assert len(files) >= 70
    return files


@pytest.mark.parametrize("path", _cases(), ids=lambda p: p.stem)
def test_broken_dmis_program_reports_exact_diagnostics(path):
    text = path.read_text()
    expected = [(sev, code, int(line), int(col), msg)
                for sev, code, line, col, msg in _EXPECT.findall(text)]
    assert expected, f"{path.name} lists no expected diagnostic"
    body = "".join(ln for ln in text.splitlines(True) if not ln.startswith("$$ expect-"))
    found = [(d.severity, d.code, d.line, d.column, d.message)
             for d in check(body, path=str(path), dialect="dmis")]
    assert found == expected


def test_every_statement_outside_the_subset_is_named_as_such():
    # Each DMIS 5.3 statement gmpc does not read gets E0105, never silence.
    from gmpc.interpreter._dmis_registry import COMMANDS
    from gmpc.interpreter._dmis_words import DMIS_MAJORS

    read = {major for major, _ in COMMANDS}
    outside = sorted(DMIS_MAJORS - read)
    assert len(outside) >= 95
    for major in outside:
        diags = check(f"DMISMN/'X',05.3\n{major}/1\nENDFIL\n", dialect="dmis")
        assert [d.code for d in diags] == ["E0105"], major
        assert diags[0].message.startswith(f"{major} is a DMIS statement outside gmpc's "
                                           "subset")


def test_parse_raises_the_first_error_and_carries_all():
    text = (BROKEN / "several_errors.dmi").read_text()
    with pytest.raises(ProgramSyntaxError) as info:
        parse(text, path="several_errors.dmi", dialect="dmis")
    err = info.value
    assert (err.line, err.column, err.code) == (3, 6, "E0101")
    assert err.message == ("FEAT/CIRCEL is not a FEAT form of gmpc's DMIS subset; did you "
                           "mean FEAT/CIRCLE? (and 2 more errors)")
    assert len(err.diagnostics) == 3


def test_rendering_has_position_source_line_and_caret():
    (d,) = check("DMISMN/'X',05.3\nF(C)=FEAT/CIRCEL,INNER,CART,0,0,0,0,0,1,10\nENDFIL\n",
                 path="p.dmi", dialect="dmis")
    assert d.render() == (
        "p.dmi:2:6: error[E0101]: FEAT/CIRCEL is not a FEAT form of gmpc's DMIS subset; "
        "did you mean FEAT/CIRCLE?\n"
        "  |\n"
        "2 | F(C)=FEAT/CIRCEL,INNER,CART,0,0,0,0,0,1,10\n"
        "  |      ^^^^^^^^^^^")


def test_a_continued_statement_is_one_statement_and_errors_point_at_its_lines():
    text = "DMISMN/'X',05.3\nGOTO/1,$\n  2,$\n  'Q'\nENDFIL\n"
    (d,) = check(text, dialect="dmis")
    assert (d.line, d.column, d.code) == (4, 3, "E0103")


def test_gmpc_check_reads_dmis_by_extension(tmp_path):
    bad = tmp_path / "bad.dmi"
    bad.write_text((BROKEN / "several_errors.dmi").read_text())
    res = CliRunner().invoke(cli, ["check", str(bad)])
    assert res.exit_code == 1
    assert f"{bad}: 3 errors, 0 warnings" in res.output
    assert "error[E0101]: FEAT/CIRCEL is not a FEAT form" in res.output
    good = Path(__file__).resolve().parents[2] / "programs" / "prismatic_block.dmi"
    res = CliRunner().invoke(cli, ["check", str(good)])
    assert res.exit_code == 0 and res.output.strip().endswith("prismatic_block.dmi: ok")


def test_clean_dmis_programs_have_no_diagnostics():
    root = Path(__file__).resolve().parents[2] / "programs"
    for p in sorted(root.glob("*.dmi")):
        assert check(p.read_text(), path=str(p), dialect="dmis") == (), p.name
