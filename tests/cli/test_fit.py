"""`gmpc fit`: text and JSON output, methods, errors without tracebacks."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
from click.testing import CliRunner

from gmpc.cli import cli

from .._support import DATASETS, ROOT, nist_reference

NIST06 = DATASETS / "nist" / "nist_l2_circle2d_cir2d06.csv"


def run(*args):
    return CliRunner().invoke(cli, [str(a) for a in args])


def test_fit_circle_json_matches_nist():
    out = run("fit", "circle", NIST06, "--json")
    assert out.exit_code == 0, out.output
    data = json.loads(out.output)
    for key in ("method", "n_points", "form_error", "center", "radius", "normal",
                "deviations", "certified", "std_errors", "arc_coverage_deg"):
        assert key in data
    ref = nist_reference(NIST06)
    assert data["method"] == "least_squares" and data["n_points"] == 324
    np.testing.assert_allclose(data["center"], ref["centre"], atol=1e-10)
    assert 2 * data["radius"] == pytest.approx(ref["diameter"], abs=1e-10)


@pytest.mark.parametrize(("feature", "name", "keys"), [
    ("line", "nist_l2_line2d_lin2d1.csv", ("point", "direction")),
    ("plane", "nist_l2_plane_pla22.csv", ("point", "normal")),
    ("sphere", "nist_l2_sphere_sph11.csv", ("center", "radius")),
])
def test_fit_other_features(feature, name, keys):
    out = run("fit", feature, DATASETS / "nist" / name, "--json")
    assert out.exit_code == 0, out.output
    data = json.loads(out.output)
    assert data["feature"] == feature
    assert all(k in data for k in keys)


def test_text_output():
    out = run("fit", "circle", NIST06)
    assert out.exit_code == 0
    assert "circle fit: least squares, 324 points" in out.output
    assert "roundness" in out.output and "certified         yes" in out.output


def test_columns_option(tmp_path):
    out = run("fit", "circle", NIST06, "--columns", "0,1", "--json")
    data = json.loads(out.output)
    assert data["normal"] is None and len(data["center"]) == 2
    by_name = json.loads(run("fit", "circle", NIST06, "--columns", "x,y", "--json").output)
    assert by_name["center"] == data["center"]
    bad = run("fit", "circle", NIST06, "--columns", "a,b")
    assert bad.exit_code == 1
    assert bad.output == (f"Error: --columns ('a'): {NIST06} has no column named 'a'; the "
                          "columns are 'x', 'y', 'z'.\n")
    bad = run("fit", "circle", NIST06, "--columns", "0,7")
    assert bad.exit_code == 1 and "column 7 does not exist" in bad.output
    bad = run("fit", "circle", NIST06, "--columns", "0,,1")
    assert bad.exit_code == 1 and "comma-separated column numbers or names" in bad.output


def test_thesis_method_from_cli(tmp_path):
    p = tmp_path / "t.csv"
    p.write_text("x,y\n1,0\n0,1\n-1,0\n0,-1\n")
    data = json.loads(run("fit", "circle", p, "--method", "limacon", "--json").output)
    assert data["method"] == "limacon"


def test_bad_row_is_reported_with_its_line(tmp_path):
    p = tmp_path / "bad.csv"
    p.write_text("x,y\n1,2\n3,4\n5,six\n")
    out = run("fit", "circle", p)
    assert out.exit_code == 1
    assert out.output.strip() == (f"Error: {p}, line 4 ('5,six'): field 2 ('six') is not a "
                                  "number; expected 2 numbers separated by commas.")


def test_degenerate_input_is_one_line(tmp_path):
    p = tmp_path / "line.csv"
    p.write_text("0,0\n1,1\n2,2\n")
    out = run("fit", "circle", p)
    assert out.exit_code == 1
    assert out.output.strip() == (f"Error: {p}: the points are collinear; a circle needs "
                                  "points that are not all on one line.")


def test_unknown_method():
    out = run("fit", "circle", NIST06, "--method", "best")
    assert out.exit_code == 1
    assert out.output == ("Error: --method 'best' does not apply to a circle; choose "
                          "least-squares, limacon, minimum-zone, maximum-inscribed, "
                          "minimum-circumscribed.\n")
    assert "Traceback" not in out.output


def test_python_dash_m_and_no_traceback(tmp_path):
    env_cmd = [sys.executable, "-m", "gmpc", "fit", "circle", str(tmp_path / "missing.csv")]
    proc = subprocess.run(env_cmd, capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == 1
    assert "no such file" in proc.stderr and "Traceback" not in proc.stderr
    ok = subprocess.run([sys.executable, "-m", "gmpc", "--version"], capture_output=True,
                        text=True, cwd=ROOT)
    assert ok.returncode == 0 and "gmpc" in ok.stdout
