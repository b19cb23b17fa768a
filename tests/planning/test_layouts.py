"""Layouts for part programs: arcs, lines, grids, Hammersley, Halton, faces with holes."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
import shapely
from scipy.stats import qmc
from shapely.geometry import Point, Polygon, box

from gmpc.errors import DegenerateGeometryError, InvalidInputError
from gmpc.planning import (
    arc_angles,
    circle_points,
    face_points,
    grid_points,
    halton,
    hammersley,
    line_points,
    line_positions,
)

TWO_PI = 2 * math.pi


def test_equal_arc_spacing():
    a = arc_angles(8)
    np.testing.assert_allclose(a, np.arange(8) * TWO_PI / 8, rtol=0, atol=1e-15)


def test_inclusive_full_sweep_repeats_the_first_hit():
    # AUTO/CIR semantics (domain-notes §2): hits from start to end inclusive
    a = arc_angles(5, layout="inclusive")
    assert a[0] == 0.0 and a[-1] == pytest.approx(TWO_PI, abs=1e-15)
    distinct = np.unique(np.round(np.mod(a, TWO_PI), 12) % round(TWO_PI, 12))
    assert distinct.size == 4
    np.testing.assert_allclose(np.diff(a), TWO_PI / 4, rtol=0, atol=1e-15)


def test_inclusive_partial_arc_and_clockwise_sweep():
    a = arc_angles(4, start=math.radians(30), end=math.radians(120), layout="inclusive")
    np.testing.assert_allclose(np.degrees(a), [30, 60, 90, 120], rtol=0, atol=1e-12)
    b = arc_angles(3, start=math.pi, end=0.0, layout="inclusive")
    np.testing.assert_allclose(b, [math.pi, math.pi / 2, 0.0], rtol=0, atol=1e-15)


def test_jittered_has_one_hit_per_cell_and_is_seeded():
    a = arc_angles(12, layout="jittered", rng=4)
    cells = np.floor(a / (TWO_PI / 12)).astype(int)
    assert cells.tolist() == list(range(12))
    np.testing.assert_array_equal(a, arc_angles(12, layout="jittered", rng=4))
    assert not np.array_equal(a, arc_angles(12, layout="jittered", rng=5))


def test_random_arc_is_seeded_and_in_range():
    gen = np.random.default_rng(9)
    a = arc_angles(50, start=1.0, end=2.0, layout="random", rng=gen)
    assert a.min() >= 1.0 and a.max() < 2.0
    np.testing.assert_array_equal(arc_angles(50, start=1.0, end=2.0, layout="random", rng=9),
                                  a)


def test_circle_points_lie_on_the_circle():
    p = circle_points(7, center=(10.0, -3.0), radius=2.5)
    np.testing.assert_allclose(np.hypot(p[:, 0] - 10, p[:, 1] + 3), 2.5, rtol=0, atol=1e-14)
    np.testing.assert_allclose(p[0], [12.5, -3.0], rtol=0, atol=1e-14)


def test_circle_points_in_3d_on_a_tilted_plane():
    normal = np.array([1.0, 1.0, 1.0]) / math.sqrt(3)
    c = np.array([1.0, 2.0, 3.0])
    p = circle_points(9, center=c, radius=4.0, normal=normal, layout="random", rng=1)
    np.testing.assert_allclose(np.linalg.norm(p - c, axis=1), 4.0, rtol=0, atol=1e-13)
    np.testing.assert_allclose((p - c) @ normal, 0.0, rtol=0, atol=1e-13)
    flat = circle_points(4, center=(0, 0, 5), radius=1.0)
    np.testing.assert_allclose(flat[:, 2], 5.0)


def test_line_layouts():
    np.testing.assert_allclose(line_positions(4, length=8), [1, 3, 5, 7])
    np.testing.assert_allclose(line_positions(5, length=8, layout="inclusive"), [0, 2, 4, 6, 8])
    j = line_positions(4, length=8, layout="jittered", rng=2)
    assert (np.floor(j / 2) == np.arange(4)).all()
    p = line_points(3, start=(0, 0, 0), end=(0, 0, 9))
    np.testing.assert_allclose(p, [[0, 0, 1.5], [0, 0, 4.5], [0, 0, 7.5]])


def test_hammersley_values():
    # ((k + 1/2)/n, van der Corput base 2 of k): 0, 1/2, 1/4, 3/4, 1/8, ...
    h = hammersley(8)
    np.testing.assert_allclose(h[:, 0], (np.arange(8) + 0.5) / 8)
    np.testing.assert_allclose(h[:, 1], [0, 0.5, 0.25, 0.75, 0.125, 0.625, 0.375, 0.875])
    # centred: up by 2^-(3+1) for n = 8, so nothing sits on the edge y = 0
    np.testing.assert_allclose(hammersley(8, centred=True)[:, 1], h[:, 1] + 1 / 16)


def test_halton_matches_scipy():
    # scipy's unscrambled Halton starts at the origin; ours skips it by default
    ref = qmc.Halton(d=2, scramble=False).random(33)
    np.testing.assert_allclose(halton(32), ref[1:], rtol=0, atol=1e-15)
    np.testing.assert_allclose(halton(33, skip=0), ref, rtol=0, atol=1e-15)


FACE = box(0, 0, 100, 60).difference(Point(50, 30).buffer(12))


@pytest.mark.parametrize("layout", ["hammersley", "halton", "random"])
@pytest.mark.parametrize("n", [1, 17, 200])
def test_face_points_count_and_stay_on_the_face(layout, n):
    pts = face_points(FACE, n, layout=layout, rng=3)
    assert pts.shape == (n, 2)
    assert shapely.contains_xy(FACE, pts[:, 0], pts[:, 1]).all()


def test_face_points_on_a_rectangle_are_the_scaled_sets():
    np.testing.assert_allclose(face_points((100, 60), 16),
                               hammersley(16, centred=True) * [100, 60])
    np.testing.assert_allclose(face_points((100, 60), 16, layout="halton"),
                               halton(16) * [100, 60])


def test_margin_keeps_hits_off_the_edges_and_the_hole():
    pts = face_points(FACE, 300, layout="halton", margin=2.0)
    d = shapely.distance(FACE.boundary, shapely.points(pts))
    assert d.min() >= 2.0 - 1e-6  # the inner buffer's arcs are polygonal
    g = grid_points(FACE, spacing=5, margin=2.0)
    assert shapely.distance(FACE.boundary, shapely.points(g)).min() >= 2.0 - 1e-6


def test_grid_points():
    g = grid_points((20, 10), spacing=5)
    assert g.shape == (8, 2)
    np.testing.assert_allclose(np.unique(g[:, 0]), [2.5, 7.5, 12.5, 17.5])
    np.testing.assert_allclose(np.unique(g[:, 1]), [2.5, 7.5])
    s = grid_points((20, 10), shape=(2, 5))
    np.testing.assert_allclose(np.unique(s[:, 0]), [5, 15])
    holed = grid_points(FACE, spacing=4)
    assert not shapely.intersects_xy(Point(50, 30).buffer(12), holed[:, 0], holed[:, 1]).any()


def test_outline_as_vertices():
    tri = face_points([[0, 0], [10, 0], [0, 10]], 25, layout="halton")
    assert shapely.contains_xy(Polygon([[0, 0], [10, 0], [0, 10]]), tri[:, 0], tri[:, 1]).all()


@pytest.mark.parametrize("call,exc,msg", [
    (lambda: arc_angles(0), InvalidInputError, "n must be at least 1, got 0."),
    (lambda: arc_angles(1, layout="inclusive"), InvalidInputError,
     "n must be at least 2 for the inclusive layout (it places hits at both ends), got 1."),
    (lambda: arc_angles(3, start=1.0, end=1.0), InvalidInputError,
     "end (1.0) must differ from start (1.0)."),
    (lambda: circle_points(3, center=(0, 0), radius=0), InvalidInputError,
     "radius must be positive, got 0."),
    (lambda: line_points(3, start=(1, 1), end=(1, 1)), DegenerateGeometryError,
     "start and end coincide; a line needs two points."),
    (lambda: face_points((10, 10), 5, margin=6), InvalidInputError,
     "margin (6.0) leaves no room on the face for any hit."),
    (lambda: face_points("square", 5), InvalidInputError,
     "face must be a shapely Polygon, a (width, height) pair or an (n, 2) array of outline "
     "vertices, got str."),
    (lambda: grid_points((10, 10), spacing=1, shape=(2, 2)), InvalidInputError,
     "grid_points needs exactly one of spacing and shape."),
    (lambda: face_points(Polygon([[0, 0], [1, 1], [1, 0], [0, 1]]), 3), InvalidInputError,
     "face must be a valid polygon of positive area"),
])
def test_errors(call, exc, msg):
    with pytest.raises(exc, match=re.escape(msg)):
        call()
