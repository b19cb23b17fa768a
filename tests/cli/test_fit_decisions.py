"""`gmpc fit` as a script uses it: verdicts as exit codes, units, files never lost.

Reference values: the NIST circle cir2d06 (324 points; least-squares roundness
0.09771639808 mm, from this repository's own NIST test, tests/geometry/test_nist.py),
and points constructed on exact circles.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from click.testing import CliRunner

from gmpc.cli import cli

from .._support import DATASETS

NIST06 = DATASETS / "nist" / "nist_l2_circle2d_cir2d06.csv"


def run(*args):
    return CliRunner().invoke(cli, [str(a) for a in args])


@pytest.fixture
def circle(tmp_path):
    """12 points on an exact circle of radius 10 about (100, 200), plus 1 um of form."""
    th = 2 * np.pi * np.arange(12) / 12
    r = 10 + 0.0005 * np.cos(3 * th)  # roundness 0.001 mm (three lobes)
    p = tmp_path / "ring.csv"
    np.savetxt(p, np.column_stack([100 + r * np.cos(th), 200 + r * np.sin(th)]),
               delimiter=",", header="x,y", comments="")
    return p


@pytest.mark.parametrize("args,status,verdict", [
    (("--tolerance", "0.002"), 0, "PASS"),
    (("--tolerance", "0.0005"), 4, "FAIL"),
    # ISO 14253-1 with MZ roundness 0.001 and U = 0.0003: conformance is proven when
    # 0.001 <= T - U, nonconformance when 0.001 > T + U; between, neither
    (("--tolerance", "0.002", "--uncertainty", "0.0003"), 0, "CONFORMANCE PROVEN"),
    (("--tolerance", "0.0012", "--uncertainty", "0.0003"), 3, "NOT PROVEN"),
    (("--tolerance", "0.0006", "--uncertainty", "0.0003"), 4, "NONCONFORMANCE PROVEN"),
])
def test_tolerance_verdict_is_printed_and_is_the_exit_status(circle, args, status, verdict):
    r = run("fit", "circle", circle, "-m", "minimum-zone", *args)
    assert r.exit_code == status, r.output
    line = next(ln for ln in r.output.splitlines() if "roundness verdict" in ln)
    assert line.split()[2].rstrip(":") == verdict.split()[0]
    assert verdict in line


def test_verdicts_in_json_and_the_diameter(circle):
    r = run("fit", "circle", circle, "--json", "--diameter", "20", "--diameter-tolerance",
            "0.01", "--tolerance", "0.002")
    assert r.exit_code == 0
    data = json.loads(r.stdout)
    assert data["unit"] == "mm"
    assert data["decisions"]["roundness"]["verdict"] == "conformance_proven"
    assert data["decisions"]["diameter"]["verdict"] == "conformance_proven"
    r = run("fit", "circle", circle, "--diameter", "20.05", "--diameter-tolerance", "0.01")
    assert r.exit_code == 4 and "diameter verdict  FAIL" in r.output


def test_nist_roundness_decided_in_micrometres():
    # cir2d06: LS roundness 0.09771639808 mm = 97.71639808 um
    r = run("fit", "circle", NIST06, "--columns", "x,y", "--output-unit", "um",
            "--tolerance", "0.1", "--json")
    data = json.loads(r.stdout)
    assert r.exit_code == 0 and data["unit"] == "um"
    assert data["form_error"] == pytest.approx(97.71639808, abs=1e-7)
    mm = json.loads(run("fit", "circle", NIST06, "--columns", "x,y", "--json").stdout)
    np.testing.assert_allclose(np.array(data["center"]) / 1000, mm["center"], rtol=1e-13)
    assert data["radius"] / 1000 == pytest.approx(mm["radius"], rel=1e-13)
    # the tolerance is given in --unit (mm): 0.1 mm = 100 um, so 97.7 um passes
    assert data["decisions"]["roundness"]["upper"] == pytest.approx(100.0, rel=1e-15)


def test_every_length_in_the_text_report_has_its_unit(circle):
    r = run("fit", "circle", circle, "--unit", "in")
    assert r.exit_code == 0
    lines = r.output.splitlines()
    assert lines[0].endswith("; lengths in inches")
    for label in ("center", "radius", "diameter", "roundness", "rms residual"):
        row = next(ln for ln in lines if ln.strip().startswith(label))
        assert row.endswith(" in"), row
    assert "center_x" in r.output and "radius" in r.output
    std = next(ln for ln in lines if "std. uncertainty" in ln)
    assert std.count(" in") == 3


def test_zero_to_rounding_prints_zero(tmp_path):
    # An exact circle: the minimum zone is 0 to rounding (about 2e-14 before the fix)
    th = 2 * np.pi * np.arange(12) / 12
    p = tmp_path / "exact.csv"
    np.savetxt(p, np.column_stack([100 + 10 * np.cos(th), 200 + 10 * np.sin(th)]),
               delimiter=",")
    r = run("fit", "circle", p, "-m", "minimum-zone")
    assert "  roundness         0 mm" in r.output
    assert "e-1" not in r.output  # no 1e-14 or 1e-15 left anywhere
    # JSON keeps the computed value for programs
    raw = json.loads(run("fit", "circle", p, "-m", "minimum-zone", "--json").stdout)
    assert 0 < raw["form_error"] < 1e-12


def test_csv_header_states_the_unit(circle, tmp_path):
    out = tmp_path / "dev.csv"
    r = run("fit", "circle", circle, "--output-unit", "um", "--csv", out)
    assert r.exit_code == 0
    text = out.read_text().splitlines()
    assert text[0].endswith("lengths in \u00b5m")
    assert text[1] == "index,x_um,y_um,deviation_um,contact"


def test_bad_unit_is_refused_before_any_file_is_written(circle, tmp_path):
    out = tmp_path / "dev.csv"
    r = run("fit", "circle", circle, "--unit", "furlong", "--plot", tmp_path / "f.png",
            "--csv", out)
    assert r.exit_code == 1
    assert "'furlong' is not a length unit; use mm, um (or \u00b5m), m or in." in r.output
    assert not out.exists() and not (tmp_path / "f.png").exists()
    r = run("fit", "circle", circle, "--output-unit", "parsec")
    assert r.exit_code == 1 and "'parsec' is not a length unit" in r.output


def test_fit_never_writes_over_its_input(circle):
    before = circle.read_bytes()
    for option in ("--csv", "--qif"):
        r = run("fit", "circle", circle, option, circle, "--tolerance", "0.1")
        assert r.exit_code == 1
        assert f"Error: {option} ('{circle}') is one of this command's inputs" in r.output
    assert circle.read_bytes() == before


def test_report_files_are_replaced_atomically(circle, tmp_path):
    out = tmp_path / "dev.csv"
    out.write_text("an older report\n")
    assert run("fit", "circle", circle, "--csv", out).exit_code == 0
    assert out.read_text().startswith("# ")
    assert [p.name for p in tmp_path.iterdir() if p.name.endswith(".part")] == []


@pytest.mark.parametrize("name,what", [("CIR\x011", "a control character (U+0001)"),
                                       ("BORE 1", "white space"),
                                       ("A\x7f", "a control character (U+007F)")])
def test_qif_name_with_control_characters_is_refused(circle, tmp_path, name, what):
    qif = tmp_path / "c.qif"
    r = run("fit", "circle", circle, "--qif", qif, "--tolerance", "0.01", "--name", name)
    assert r.exit_code == 1
    assert f"--name ({name!r}) holds {what}" in r.output
    assert not qif.exists()


def test_delimiter_option_and_sniffing(tmp_path):
    p = tmp_path / "tabs.csv"  # tab-separated under a .csv name (issue 15, section 2)
    th = 2 * np.pi * np.arange(8) / 8
    p.write_text("".join(f"{10 * np.cos(t):.6f}\t{10 * np.sin(t):.6f}\n" for t in th))
    sniffed = json.loads(run("fit", "circle", p, "--json").stdout)
    given = json.loads(run("fit", "circle", p, "--delimiter", "tab", "--json").stdout)
    assert sniffed["radius"] == given["radius"] == pytest.approx(10, abs=1e-6)
    r = run("fit", "circle", p, "--delimiter", ".")
    assert r.exit_code == 1 and "--delimiter ('.') must be" in r.output


def test_help_lists_methods_and_algorithms():
    r = run("fit", "--help")
    assert "circle: least-squares, limacon, minimum-zone (exchange, voronoi, lp), " \
           "maximum-inscribed, minimum-circumscribed" in r.output
    assert "line: least-squares, minimum-zone (exchange, rotating-calipers, hull, lp)" \
        in r.output


def test_limacon_on_off_origin_data_warns_loudly(circle):
    r = run("fit", "circle", circle, "-m", "limacon")
    assert r.exit_code == 0
    assert r.stderr.startswith("Warning: the limacon result is meaningless here: it puts "
                               "the centre")


@pytest.mark.parametrize(("feature", "text", "message"), [
    ("plane", "1,2\n3,4\n5,6\n", "holds 2 coordinates per point; a plane needs 3: choose "
                                 "them with --columns (e.g. --columns 0,1,2)."),
    ("circle", "1\n2\n3\n", "holds 1 coordinate per point; a circle needs 2 or 3"),
    ("circle", "1,2\n3,4\n", ": the points must hold at least 3 points for a circle"),
    ("circle", "1,1\n1,1\n1,1\n", ": the points are all identical"),
])
def test_point_errors_name_the_file_not_the_python_parameter(tmp_path, feature, text,
                                                            message):
    # issue 15, section 4: CLI errors name what the user gave, not `points`
    p = tmp_path / "pts.csv"
    p.write_text(text)
    r = run("fit", feature, p)
    assert r.exit_code == 1
    assert r.output.startswith(f"Error: {p}") and message in r.output
    assert "points must have shape" not in r.output
