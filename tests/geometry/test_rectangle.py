"""Rectangle evaluation (thesis §3.5 and Appendix A) and the angle and distance rules."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from click.testing import CliRunner

import gmpc
from gmpc.cli import cli

from .._support import DATASETS

EXAMPLE = DATASETS / "examples" / "rectangle_edges.csv"


def _edges(corners, *, shift=(0.0, 0.0), angle=0.0, per_edge=2):
    c, s = math.cos(angle), math.sin(angle)
    rot = np.array([[c, -s], [s, c]])
    sw, se, ne, nw = (rot @ np.asarray(p, float) + shift for p in corners)
    ts = np.linspace(1 / 3, 2 / 3, per_edge)
    seg = lambda a, b: np.array([a + t * (b - a) for t in ts])  # noqa: E731
    return seg(sw, se), seg(sw, nw), seg(nw, ne), seg(se, ne)


@pytest.mark.parametrize("angle", [0.0, 0.3, -2.0])
@pytest.mark.parametrize("shift", [(0.0, 0.0), (250.0, -130.0)])
def test_perfect_5_by_3_5_rectangle(angle, shift):
    # Thesis part (Chapter 4): 5.0 x 3.5 in, so both diagonals are sqrt(5^2 + 3.5^2) =
    # 6.10327780786 and both diagonal angles atan(3.5/5) = 34.9920201986 deg.
    res = gmpc.evaluate_rectangle(*_edges([(0, 0), (5, 0), (5, 3.5), (0, 3.5)],
                                          shift=shift, angle=angle))
    assert res.diagonal_1 == pytest.approx(math.hypot(5, 3.5), abs=1e-12)
    assert res.diagonal_2 == pytest.approx(math.hypot(5, 3.5), abs=1e-12)
    assert res.sea_deg == pytest.approx(math.degrees(math.atan(0.7)), abs=1e-10)
    assert res.swa_deg == pytest.approx(34.9920202, abs=1e-7)
    assert res.width == pytest.approx(3.5, abs=1e-12)
    assert res.length == pytest.approx(5.0, abs=1e-12)
    np.testing.assert_allclose(res.squareness, 0, atol=1e-12)


def _example():
    text = [ln for ln in EXAMPLE.read_text().splitlines() if ln and not ln.startswith("#")]
    assert text[0].split(",") == ["edge", "x", "y"]
    rows = [ln.split(",") for ln in text[1:]]
    pts = {e: np.array([[float(r[1]), float(r[2])] for r in rows if r[0] == e])
           for e in ("front", "left", "back", "right")}
    return gmpc.evaluate_rectangle(pts["front"], pts["left"], pts["back"], pts["right"])


def test_constructed_non_square_plate_matches_its_construction():
    # datasets/examples/rectangle_edges.csv: corners (0,0), (5,0), (4.99,3.49), (0,3.5).
    res = _example()
    np.testing.assert_allclose(res.nec, [4.99, 3.49], atol=1e-12)
    np.testing.assert_allclose(res.nwc, [0.0, 3.5], atol=1e-12)
    assert res.diagonal_1 == pytest.approx(math.hypot(4.99, 3.49), abs=1e-12)
    assert res.diagonal_2 == pytest.approx(math.hypot(5.0, 3.5), abs=1e-12)
    assert res.swa_deg == pytest.approx(math.degrees(math.atan2(3.49, 4.99)), abs=1e-10)
    assert res.sea_deg == pytest.approx(math.degrees(math.atan2(3.5, 5.0)), abs=1e-10)
    # Interior angles of a quadrilateral sum to 360 degrees.
    assert res.squareness.sum() == pytest.approx(0.0, abs=1e-12)
    # The corner at NEC between the edges to NWC and to SEC.
    expected_nec = math.degrees(math.atan2(0.01, 3.49) + math.atan2(0.01, 4.99))
    assert res.squareness_deg[2] == pytest.approx(expected_nec, abs=1e-9)


def test_same_rectangle_through_gmpc_fit():
    lib = _example()
    out = CliRunner().invoke(cli, ["fit", "rectangle", str(EXAMPLE), "--json"])
    assert out.exit_code == 0, out.output
    data = json.loads(out.output)
    assert data["feature"] == "rectangle"
    for key in ("diagonal_1", "diagonal_2", "width", "length", "sea_deg", "swa_deg"):
        assert data[key] == pytest.approx(getattr(lib, key), abs=1e-14)
    text = CliRunner().invoke(cli, ["fit", "rectangle", str(EXAMPLE)])
    assert "DIAG1 ORIGIN-NEC  6.0893514" in text.output
    assert "SWA               34.9688953 deg" in text.output


def test_rectangle_edges_must_be_2d_lines():
    bad = gmpc.fit_line(np.array([[0, 0, 0], [1, 0, 0.0]]))
    good = np.array([[0, 0], [1, 0.0]])
    with pytest.raises(gmpc.InvalidInputError, match="front must be a 2-D line"):
        gmpc.evaluate_rectangle(bad, good, good + [0, 1], [[1, 0], [1, 1]])


# --- angles and distances ------------------------------------------------------------

def _line(p, d):
    p, d = np.asarray(p, float), np.asarray(d, float)
    return gmpc.fit_line(np.array([p, p + d]))


def _plane(n, p=(0, 0, 0)):
    n = np.asarray(n, float) / np.linalg.norm(n)
    helper = np.eye(3)[int(np.argmin(np.abs(n)))]
    e1 = np.cross(n, helper)
    e2 = np.cross(n, e1)
    return gmpc.fit_plane(np.array([p, p + e1, p + e2, p + e1 + e2]))


def test_angle_between_lines_is_order_independent_and_directed():
    a, b = _line([0, 0], [1, 0]), _line([0, 0], [-5, 3.5])
    assert gmpc.angle_between(a, b) == gmpc.angle_between(b, a)
    assert math.degrees(gmpc.angle_between(a, b)) == pytest.approx(
        180 - math.degrees(math.atan(0.7)), abs=1e-12)
    assert math.degrees(gmpc.angle_between(a, b, acute=True)) == pytest.approx(
        math.degrees(math.atan(0.7)), abs=1e-12)


def test_angle_between_planes_is_the_normals_angle():
    # Thesis §3.6.3: cos(theta) = N1.N2 / (|N1| |N2|).
    p, q = _plane([0, 0, 1]), _plane([0, 1, 1])
    assert math.degrees(gmpc.angle_between(p, q)) == pytest.approx(45.0, abs=1e-12)


def test_line_perpendicular_to_plane_is_90_degrees():
    plane = _plane([0.2, 0.3, 1.0])
    line = _line([0, 0, 0], np.array([0.2, 0.3, 1.0]))
    assert math.degrees(gmpc.angle_between(line, plane)) == pytest.approx(90.0, abs=1e-12)
    assert math.degrees(gmpc.angle_between(plane, line)) == pytest.approx(90.0, abs=1e-12)
    inplane = _line([0, 0, 0], np.cross([0.2, 0.3, 1.0], [1, 0, 0]))
    assert gmpc.angle_between(inplane, plane) == pytest.approx(0.0, abs=1e-12)
    tilted = _line([0, 0, 0], [1, 0, 1])
    assert math.degrees(gmpc.angle_between(tilted, _plane([0, 0, 1]))) == pytest.approx(45.0)


def test_distances():
    assert gmpc.distance_point_point([0, 0, 0], [1, 2, 2]) == pytest.approx(3.0)
    assert gmpc.distance_point_point([1, 1], [4, 5]) == pytest.approx(5.0)
    assert gmpc.distance_point_line([3, 4], ([0, 0], [1, 0])) == pytest.approx(4.0)
    assert gmpc.distance_point_line([0, 0, 7], _line([0, 0, 0], [1, 1, 0])) == pytest.approx(7)
    assert gmpc.distance_point_plane([0, 0, 2], _plane([0, 0, 1])) == pytest.approx(2.0)
    assert gmpc.distance_between_lines(([0, 0], [1, 0]), ([5, 2], [-1, 0])) == pytest.approx(2)


def test_distance_between_non_parallel_lines_is_refused():
    with pytest.raises(gmpc.InvalidInputError, match="degrees from parallel"):
        gmpc.distance_between_lines(([0, 0], [1, 0]), ([0, 1], [1, 1]))


def test_intersections():
    p = gmpc.intersect_lines(([0, 0], [1, 0]), ([2, -1], [0, 1]))
    np.testing.assert_allclose(p, [2, 0], atol=1e-15)
    with pytest.raises(gmpc.DegenerateGeometryError, match="parallel"):
        gmpc.intersect_lines(([0, 0], [1, 0]), ([0, 1], [1, 0]))
    # Skew 3-D lines: the midpoint of the common perpendicular.
    m = gmpc.intersect_lines(([0, 0, 0], [1, 0, 0]), ([0, 0, 2], [0, 1, 0]))
    np.testing.assert_allclose(m, [0, 0, 1], atol=1e-15)
