"""Every DMIS program in programs/ runs on its sidecar and meets its ``$$ expect:`` lines.

Forms of an expect line::

    $$ expect: LABEL.key = VALUE +- TOL    every output record LABEL has values[key] there
    $$ expect: LABEL.key = WORD            ... equal to WORD (INTOL, OUTOL)
    $$ expect: LABEL count N               LABEL is output exactly N times

Each program says, in its header, where its expected values come from. The translation
of Appendix A must agree with the AVAIL program it was translated from.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from gmpc.interpreter import check, load_program, read_source, run_program
from gmpc.simulator import load_setup

PROGRAMS = Path(__file__).resolve().parents[2] / "programs"
_VALUE = re.compile(r"^\$\$\s*expect:\s*(\w+\(\w+\))\.(\w+)\s*=\s*(\S+)(?:\s*\+-\s*(\S+))?\s*$")
_COUNT = re.compile(r"^\$\$\s*expect:\s*(\w+\(\w+\))\s+count\s+(\d+)\s*$")


def expectations(text: str) -> list[tuple]:
    out = []
    for line in text.splitlines():
        if not re.match(r"^\$\$\s*expect:", line):
            continue
        m = _VALUE.match(line)
        if m:
            label, key, value, tol = m.groups()
            out.append(("value", label, key, value, None if tol is None else float(tol)))
            continue
        m = _COUNT.match(line)
        if not m:
            raise AssertionError(f"malformed expect line: {line!r}")
        out.append(("count", m.group(1), int(m.group(2))))
    return out


def _programs() -> list[Path]:
    found = sorted(PROGRAMS.glob("*.dmi"))
    assert len(found) >= 2, "programs/ should hold the prismatic block and Appendix A in DMIS"
    return found


def _run(path: Path, seed: int | None = None):
    setup = load_setup(path.with_suffix(".toml"), seed=seed)
    return run_program(load_program(path), setup.machine, answers=setup.answers,
                       device_files=False)


@pytest.mark.parametrize("path", _programs(), ids=lambda p: p.stem)
def test_dmis_program_meets_its_expectations(path):
    text = path.read_text()
    expected = expectations(text)
    assert expected, f"{path.name} has no '$$ expect:' lines"
    assert check(text, path=str(path), dialect="dmis") == ()
    res = _run(path)
    assert res.complete and res.dialect == "dmis"
    for exp in expected:
        if exp[0] == "count":
            _, label, n = exp
            got = sum(1 for o in res.outputs if o["label"] == label)
            assert got == n, f"{label} output {got} times, expected {n}"
            continue
        _, label, key, value, tol = exp
        records = [o for o in res.outputs if o["label"] == label]
        assert records, f"{label} was never output"
        for o in records:
            got = o["values"][key]
            if tol is None:
                assert got == value, (label, key, got)
            else:
                assert abs(got - float(value)) <= tol, (label, key, got, value, tol)


def test_expect_lines_are_parsed_strictly():
    assert expectations("$$ expect: TA(T1).actual = 0.5 +- 1e-9\n$$ expect: TA(T1).status "
                        "= INTOL\n$$ expect: FA(C) count 2\n") == [
        ("value", "TA(T1)", "actual", "0.5", 1e-9), ("value", "TA(T1)", "status", "INTOL",
                                                     None), ("count", "FA(C)", 2)]
    with pytest.raises(AssertionError, match="malformed"):
        expectations("$$ expect: TA(T1) 0.5\n")


@pytest.mark.parametrize("seed", [1993, 7])
def test_appendix_a_in_dmis_agrees_with_the_avail_program(seed):
    # Same sidecar, same seed: the same operator hits and probe noise in the same order.
    avail_path = PROGRAMS / "appendix_a_rectangle.avail"
    setup = load_setup(avail_path.with_suffix(".toml"), seed=seed)
    avail = run_program(load_program(avail_path), setup.machine, answers=setup.answers)
    dmis = _run(PROGRAMS / "appendix_a_rectangle.dmi", seed=seed)
    for name in ("DIAG1", "DIAG2", "SEA", "SWA"):
        a = avail.values(name)
        d = [o["values"]["actual"] for o in dmis.outputs if o["label"] == f"TA({name})"]
        assert len(a) == len(d) == 20
        # Measured: 5e-14 at most (seed 1993); the float64 rounding of two computations.
        assert max(abs(x - y) for x, y in zip(a, d, strict=True)) < 1e-12, name
    # The corners, as AVAIL prints them (X, Y in the alignment).
    nwc = [o["values"] for o in dmis.outputs if o["label"] == "FA(NWC)"]
    for a, d in zip([p.values for p in avail.printed if p.name == "NWC"], nwc, strict=True):
        assert abs(a["X"] - d["x"]) < 1e-12 and abs(a["Y"] - d["y"]) < 1e-12


def test_the_block_program_writes_its_device_file(tmp_path):
    path = PROGRAMS / "prismatic_block.dmi"
    setup = load_setup(path.with_suffix(".toml"))
    res = run_program(load_program(path), setup.machine, output_dir=tmp_path)
    (file, text), = res.devices.items()
    assert Path(file) == tmp_path / "prismatic_block.dmo"
    lines = text.splitlines()
    assert lines[:3] == ["DMISMN/'PRISMATIC BLOCK',05.3", "FILNAM/'PRISMATIC_BLOCK',05.3",
                         "UNITS/MM,ANGDEC"]
    assert lines[-1] == "ENDFIL"
    assert "TA(POS2) = TOL/POS,2D,0.044721,OUTOL" in lines
    assert not list(tmp_path.iterdir())  # the library writes nothing itself


def test_shipped_dmis_programs_read_as_text():
    for path in _programs():
        assert read_source(path).startswith("DMISMN/")
