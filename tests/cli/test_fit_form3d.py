"""``gmpc fit cylinder|sphere|line`` with the 3-D Chebyshev-type methods.

Reference values: the constructed zones of tests/geometry/_form3d_cases.py, whose
minimum zone (or inscribed radius) is known by construction. QIF output is validated
against gmpc's subset schema, and the official QIF 3.0 schema when GMPC_QIF_SCHEMA
points at it (tests/qif/_schema.py).
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from click.testing import CliRunner
from lxml import etree

import gmpc
from gmpc.cli import cli

from ..geometry._form3d_cases import (
    constructed_cylinder,
    constructed_line,
    constructed_sphere,
    sector_cylinder,
)
from ..qif._schema import assert_valid

NS = {"q": "http://qifstandards.org/xsd/qif3"}


def _write(path, pts):
    np.savetxt(path, pts, delimiter=",", header="x,y,z", comments="")
    return path


@pytest.fixture
def bore(tmp_path):
    pts, value, contacts = constructed_cylinder(np.random.default_rng(8), "mic",
                                                offset=(200.0, -100.0, 50.0))
    return _write(tmp_path / "bore.csv", pts), value, contacts


def run(*args):
    return CliRunner().invoke(cli, [str(a) for a in args])


def test_cylindricity_json(tmp_path):
    pts, width, contacts = constructed_cylinder(np.random.default_rng(9), "mz")
    path = _write(tmp_path / "cyl.csv", pts)
    res = run("fit", "cylinder", path, "-m", "minimum-zone", "--json")
    assert res.exit_code == 0, res.output
    out = json.loads(res.output)
    assert abs(out["form_error"] - width) <= 1e-9 * width
    assert out["certified"] is True and out["notes"]
    assert set(contacts) <= {c["index"] for c in out["contacts"]}


def test_cylindricity_qif(tmp_path):
    pts, width, _ = constructed_cylinder(np.random.default_rng(10), "mz",
                                         offset=(300.0, 40.0, -20.0))
    path = _write(tmp_path / "cyl.csv", pts)
    qif = tmp_path / "cyl.qif"
    res = run("fit", "cylinder", path, "-m", "minimum-zone", "--tolerance", 2 * width,
              "--qif", qif)
    assert res.exit_code == 0, res.output
    assert_valid(qif)
    root = etree.parse(str(qif)).getroot()
    value = float(root.find(".//q:CylindricityCharacteristicMeasurement/q:Value", NS).text)
    assert abs(value - width) <= 1e-9 * width
    res = run("fit", "cylinder", path, "-m", "minimum-zone", "--tolerance", 0.5 * width)
    assert res.exit_code == 4, res.output


def test_hole_size_by_inscribed_cylinder_with_qif(bore, tmp_path):
    path, radius, _ = bore
    qif = tmp_path / "bore.qif"
    res = run("fit", "cylinder", path, "-m", "maximum-inscribed", "--diameter",
              2 * radius, "--diameter-tolerance", 0.01, "--side", "internal", "--qif", qif)
    assert res.exit_code == 0, res.output
    assert "certified         yes (5 contacts)" in res.output
    assert_valid(qif)
    root = etree.parse(str(qif)).getroot()
    assert root.find(".//q:SubstituteFeatureAlgorithmEnum", NS).text == "MAXINSCRIBED"
    value = float(root.find(".//q:DiameterCharacteristicMeasurement/q:Value", NS).text)
    assert abs(value - 2 * radius) <= 1e-9 * radius


def test_a_half_bore_has_no_inscribed_cylinder(tmp_path):
    half = sector_cylinder(np.random.default_rng(7), 300, arc_deg=180)
    res = run("fit", "cylinder", _write(tmp_path / "half.csv", half), "-m",
              "maximum-inscribed")
    assert res.exit_code == 1
    assert "do not bound an inscribed cylinder" in res.output


def test_straightness_in_space_with_a_diameter_zone(tmp_path):
    pts, diameter, _ = constructed_line(np.random.default_rng(4))
    path = _write(tmp_path / "axis.csv", pts)
    qif = tmp_path / "axis.qif"
    res = run("fit", "line", path, "-m", "minimum-zone", "--tolerance", 2 * diameter,
              "--qif", qif)
    assert res.exit_code == 0, res.output
    assert_valid(qif)
    root = etree.parse(str(qif)).getroot()
    assert root.find(".//q:DiametricalZone", NS) is not None
    res = run("fit", "line", path, "-m", "minimum-zone", "--tolerance", 0.5 * diameter)
    assert res.exit_code == 4
    res = run("fit", "line", path, "-m", "minimum-zone", "-a", "hull")
    assert res.exit_code == 1 and "straightness in a plane" in res.output


def test_sphericity_plot_and_qif(tmp_path):
    pts, width, _ = constructed_sphere(np.random.default_rng(5), "mz")
    path = _write(tmp_path / "ball.csv", pts)
    png, qif = tmp_path / "ball.png", tmp_path / "ball.qif"
    res = run("fit", "sphere", path, "-m", "minimum-zone", "--tolerance", 2 * width,
              "--plot", png, "--qif", qif)
    assert res.exit_code == 0, res.output
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert_valid(qif)
    value = float(etree.parse(str(qif)).getroot().find(
        ".//q:SphericityCharacteristicMeasurement/q:Value", NS).text)
    assert abs(value - width) <= 1e-9 * width


def test_cylinder_plot_and_max_offset(tmp_path):
    pts, _, _ = constructed_cylinder(np.random.default_rng(6), "mcc")
    path = _write(tmp_path / "shaft.csv", pts)
    png = tmp_path / "shaft.png"
    res = run("fit", "cylinder", path, "-m", "minimum-circumscribed", "--max-offset", 0.5,
              "--plot", png)
    assert res.exit_code == 0, res.output
    assert png.exists()
    res = run("fit", "cylinder", path, "--max-offset", 0.5)
    assert res.exit_code == 1 and "--max-offset" in res.output
    res = run("fit", "cylinder", path, "-m", "minimum-zone", "--max-offset", 1e-9)
    assert res.exit_code == 1 and "more than --max-offset=1e-09" in res.output


@pytest.mark.parametrize("seed", range(6))
def test_line_in_one_plane_reports_an_exact_inf_condition(tmp_path, seed):
    # Points in the plane z = 0: the zone's 3 contacts fix the in-plane offset, tilt and
    # radius; the out-of-plane offset and tilt change the zone only to second order, so
    # the 5-column contact Jacobian has rank 3. Rounding used to print 1e8 or inf by seed.
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, 100.0, 50)
    pts = np.column_stack([t, 0.01 * rng.standard_normal(50), np.zeros(50)])
    fit = gmpc.fit_line(pts, method="minimum_zone")
    assert len(fit.contacts) < 5 and fit.condition_number == math.inf
    res = CliRunner().invoke(cli, ["fit", "line", str(_write(tmp_path / "l.csv", pts)),
                                   "-m", "minimum-zone"])
    assert res.exit_code == 0, res.output
    assert "condition         inf (the contacts fix some parameters only to second order)" \
        in res.stdout


def test_line_in_space_keeps_a_finite_condition_off_one_plane():
    pts, _, _ = constructed_line(np.random.default_rng(3))
    fit = gmpc.fit_line(pts, method="minimum_zone")
    assert len(fit.contacts) >= 5 and math.isfinite(fit.condition_number)
