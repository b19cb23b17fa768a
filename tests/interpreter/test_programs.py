"""Every program in programs/ runs on its sidecar and meets its ``! expect:`` lines.

Forms of an expect line::

    ! expect: NAME[.AXIS][#K] = VALUE +- TOL   every printed value (or the K-th) of NAME
    ! expect: NAME count N                     NAME is printed exactly N times

Each program says, in its header, where its expected values come from.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from gmpc.interpreter import check, load_program, run_program
from gmpc.simulator import load_setup

PROGRAMS = Path(__file__).resolve().parents[2] / "programs"
_VALUE = re.compile(r"^!\s*expect:\s*([A-Z0-9_\[\]]+)(?:\.([XYZDRA]))?(?:#(\d+))?\s*=\s*"
                    r"(\S+)\s*\+-\s*(\S+)\s*$")
_COUNT = re.compile(r"^!\s*expect:\s*([A-Z0-9_\[\]]+)\s+count\s+(\d+)\s*$")


def expectations(text: str) -> list[tuple]:
    out = []
    for line in text.splitlines():
        if not re.match(r"^!\s*expect:", line):
            continue
        m = _VALUE.match(line)
        if m:
            name, axis, k, value, tol = m.groups()
            out.append(("value", name, axis, int(k) if k else None, float(value),
                        float(tol)))
            continue
        m = _COUNT.match(line)
        if not m:
            raise AssertionError(f"malformed expect line: {line!r}")
        out.append(("count", m.group(1), int(m.group(2))))
    return out


def _programs() -> list[Path]:
    found = sorted(PROGRAMS.glob("*.avail"))
    assert len(found) >= 6, "programs/ should hold the two appendices and four more"
    return found


@pytest.mark.parametrize("path", _programs(), ids=lambda p: p.stem)
def test_program_meets_its_expectations(path):
    text = path.read_text()
    expected = expectations(text)
    assert expected, f"{path.name} has no '! expect:' lines"
    assert check(text, path=str(path)) == ()
    setup = load_setup(path.with_suffix(".toml"))
    res = run_program(load_program(path), setup.machine, answers=setup.answers)
    assert res.complete
    # The only note a clean run may carry says which values the table leaves out.
    assert all("not in the table" in n for n in res.notes), res.notes
    for exp in expected:
        if exp[0] == "count":
            _, name, n = exp
            got = sum(1 for p in res.printed if p.name == name or
                      re.fullmatch(re.escape(name) + r"\[\d+\]", p.name))
            assert got == n, f"{name} printed {got} times, expected {n}"
            continue
        _, name, axis, k, value, tol = exp
        values = res.values(name, axis)
        assert values, f"{name} was never printed"
        if k is not None:
            assert len(values) >= k, f"{name} printed only {len(values)} times"
            values = [values[k - 1]]
        worst = max(abs(v - value) for v in values)
        assert worst <= tol, f"{name}{'.' + axis if axis else ''}: {values} vs {value} +- {tol}"


def test_expect_lines_are_parsed_strictly():
    assert expectations("! expect: DIAG1 = 6.1 +- 1e-3\n! expect: A.D#2 = 1 +- 0.1\n"
                        "! expect: SEA count 20\n") == [
        ("value", "DIAG1", None, None, 6.1, 1e-3), ("value", "A", "D", 2, 1.0, 0.1),
        ("count", "SEA", 20)]
    with pytest.raises(AssertionError, match="malformed"):
        expectations("! expect: DIAG1 6.1\n")
