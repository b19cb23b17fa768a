"""Broken programs: each file in broken/ lists, at its end, the exact diagnostics
(code, line:column, message) that `check` must report for it, in order."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from gmpc.errors import ProgramSyntaxError
from gmpc.interpreter import check, parse

BROKEN = Path(__file__).parent / "broken"
_EXPECT = re.compile(r"^! expect-(error|warning): (\S+) (\d+):(\d+) (.*)$", re.M)


def _cases():
    files = sorted(BROKEN.glob("*.avail"))
    assert len(files) >= 40
    return files


@pytest.mark.parametrize("path", _cases(), ids=lambda p: p.stem)
def test_broken_program_reports_exact_diagnostics(path):
    text = path.read_text()
    expected = [(sev, code, int(line), int(col), msg)
                for sev, code, line, col, msg in _EXPECT.findall(text)]
    assert expected, f"{path.name} lists no expected diagnostic"
    # The expectations come last, so dropping them moves no position; they must go
    # because a message may itself hold a brace.
    body = "".join(ln for ln in text.splitlines(True) if not ln.startswith("! expect-"))
    found = [(d.severity, d.code, d.line, d.column, d.message)
             for d in check(body, path=str(path))]
    assert found == expected


def test_parse_raises_the_first_error_and_carries_all():
    text = (BROKEN / "several_errors.avail").read_text()
    with pytest.raises(ProgramSyntaxError) as info:
        parse(text, path="several_errors.avail")
    err = info.value
    assert (err.line, err.column, err.code) == (4, 27, "E0201")
    assert err.message == "undefined name TOPP; did you mean TOP? (and 2 more errors)"
    assert err.source_line == "A.SC1 = CALCULATION/COPY; TOPP.SC1"
    assert len(err.diagnostics) == 3


def test_rendering_has_position_source_line_and_caret():
    (d,) = check("TOP = GEOMETRIK/PLANE;\n  MANUAL/; 3\n  DONE/;\n", path="p.avail")
    assert d.render() == (
        "p.avail:1:7: error[E0101]: unknown command GEOMETRIK/PLANE; did you mean "
        "GEOMETRIC/PLANE?\n"
        "  |\n"
        "1 | TOP = GEOMETRIK/PLANE;\n"
        "  |       ^^^^^^^^^^^^^^^"
    )


def test_notes_point_at_the_related_line():
    (d,) = check("GOTO/LABEL; INSIDE\nLOOP/TIMES; 3,1,1\nINSIDE = LABEL/;\nENDOF/LOOP;\n")
    assert d.note == "label INSIDE is at line 3"
    assert d.render().endswith("  = note: label INSIDE is at line 3")


def test_clean_programs_have_no_diagnostics():
    root = Path(__file__).resolve().parents[2] / "programs"
    programs = sorted(root.glob("*.avail"))
    assert programs
    for p in programs:
        assert check(p.read_text(), path=str(p)) == (), p.name
