"""Detection probabilities against closed forms and constructions with known answers."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from scipy import special
from shapely.geometry import Point, box

from gmpc.errors import InvalidInputError
from gmpc.planning import arc_angles, detection_probability, grid_points, line_positions
from gmpc.planning._faces import DISK_VERTICES, defect_polygon, erode


def circle(n, layout="equal", theta=5.0, **kw):
    return detection_probability("circle", cone_angle=theta, n_points=n, layout=layout, **kw)


def test_domain_notes_table():
    # domain-notes §4: N = 36, theta = 5 deg: 0.5 (equal), 0.479 (jittered), 0.396 (random)
    assert round(circle(36), 3) == 0.5
    assert round(circle(36, "jittered"), 3) == 0.479
    assert round(circle(36, "random"), 3) == 0.396


@pytest.mark.parametrize("theta", [1.0, 5.0, 7.0, 30.0, 100.0, 250.0, 360.0])
@pytest.mark.parametrize("n", [1, 2, 3, 10, 36, 72, 200])
def test_closed_forms(theta, n):
    # Thesis §3.1.2: P = theta/(360/N), capped at 1; independent uniform hits:
    # 1 - (1 - theta/360)^N; jittered: t - t^3/6 (t <= 1), 1 - (2 - t)^3/6 (1 <= t <= 2).
    t = n * theta / 360
    assert circle(n, theta=theta) == pytest.approx(min(1.0, t), abs=1e-14)
    assert circle(n, "random", theta=theta) == pytest.approx(1 - (1 - theta / 360) ** n,
                                                             abs=1e-14)
    if n == 1:
        jit = t  # one cell: a single uniform hit
    elif t <= 1:
        jit = t - t**3 / 6
    elif t <= 2:
        jit = 1 - (2 - t) ** 3 / 6
    else:
        jit = 1.0
    assert circle(n, "jittered", theta=theta) == pytest.approx(jit, abs=1e-13)


@pytest.mark.parametrize("n", [2, 3, 36, 73])
def test_inclusive_sweep_repeats_its_first_hit(n):
    # AUTO/CIR over 0-360 inclusive: N hits sit on N - 1 distinct angles (domain-notes §2)
    assert circle(n, "inclusive") == pytest.approx(min(1.0, (n - 1) * 5 / 360), abs=1e-14)


@pytest.mark.parametrize("n", [3, 36, 100])
def test_fixed_hits_sweep_agrees_with_the_equal_formula(n):
    # two code paths: the interval sweep over given angles, and the closed form
    hits = arc_angles(n, start=0.3, end=0.3 + 2 * math.pi)
    p = detection_probability("circle", cone_angle=5, hits=hits)
    assert p == pytest.approx(circle(n), abs=1e-13)


def test_depth_and_noise_on_circles():
    # q = Phi((delta - T)/sigma) with T = 3 sigma by default; equal spacing with t <= 1
    # has K in {0, 1}: P = q t. Random: P = 1 - (1 - q theta/360)^N. Jittered (t <= 1):
    # P = q t - q^2 t^3/6 (the generating-function integral, done by hand).
    depth, noise = 0.01, 0.002
    q = special.ndtr((depth - 3 * noise) / noise)
    t = 36 * 5 / 360
    kw = dict(depth=depth, noise=noise)
    assert circle(36, **kw) == pytest.approx(q * t, abs=1e-14)
    assert circle(36, "random", **kw) == pytest.approx(1 - (1 - q * 5 / 360) ** 36, abs=1e-14)
    assert circle(36, "jittered", **kw) == pytest.approx(q * t - q * q * t**3 / 6, abs=1e-13)


def test_equal_spacing_with_several_hits_on_the_defect():
    # t = 2.5: K = 2 or 3 with probabilities 1/2 each: P = 1 - ((1-q)^2 + (1-q)^3)/2
    q = special.ndtr((1.0 - 0.5) / 0.4)
    p = circle(18, theta=50, depth=1.0, noise=0.4, threshold=0.5)
    assert p == pytest.approx(1 - ((1 - q) ** 2 + (1 - q) ** 3) / 2, abs=1e-14)


def test_noise_free_depth_is_all_or_nothing():
    assert circle(36, depth=0.01, noise=0) == circle(36)
    assert circle(36, depth=0.01, noise=0, threshold=0.01) == 0.0


# --- lines ----------------------------------------------------------------------------

@pytest.mark.parametrize("n", [2, 5, 20, 40])
def test_line_equal_spacing_with_a_small_defect(n):
    # cell-centred hits, w <= h/2: each hit detects the placements u in [x - w, x], all
    # inside [0, L - w] and disjoint, so P = N w/(L - w) exactly.
    w, L = 1.0, 100.0
    p = detection_probability("line", defect_width=w, length=L, n_points=n)
    assert p == pytest.approx(n * w / (L - w), abs=1e-14)


@pytest.mark.parametrize("n", [2, 5, 20])
def test_line_inclusive_ends_find_nothing_of_a_defect_wholly_on_the_line(n):
    # the end hits only see defects touching the ends (placements of measure zero):
    # P = (N - 2) w/(L - w) for w < L/(N - 1)
    w, L = 1.0, 100.0
    p = detection_probability("line", defect_width=w, length=L, n_points=n,
                              layout="inclusive")
    assert p == pytest.approx((n - 2) * w / (L - w), abs=1e-14)


def test_line_random_and_dense_layouts():
    p = detection_probability("line", defect_width=3, length=50, n_points=9, layout="random")
    assert p == pytest.approx(1 - (1 - 3 / 50) ** 9, abs=1e-14)
    assert detection_probability("line", defect_width=3, length=50, n_points=17) == 1.0
    assert detection_probability("line", defect_width=3, length=50, n_points=34,
                                 layout="jittered") == pytest.approx(1.0, abs=1e-14)


def test_line_given_hits():
    x = line_positions(7, length=50)
    p = detection_probability("line", defect_width=3, length=50, hits=x)
    assert p == detection_probability("line", defect_width=3, length=50, n_points=7)


# --- planes ---------------------------------------------------------------------------

def test_erosion_of_a_face_with_a_hole_is_exact():
    # square defect side s on a W x H face with a centred square hole of side h:
    # area where the defect fits = (W - s)(H - s) - (h + s)^2
    W, H, h, s = 100.0, 60.0, 10.0, 4.0
    face = box(0, 0, W, H).difference(box(45, 25, 55, 35))
    fits = erode(face, defect_polygon(s * s, "square"))
    assert fits.area == pytest.approx((W - s) * (H - s) - (h + s) ** 2, rel=1e-12)


def test_disk_defect_polygon_has_the_disk_area():
    poly = defect_polygon(20.0, "disk")
    assert poly.area == pytest.approx(20.0, rel=1e-13)
    assert len(poly.exterior.coords) == DISK_VERTICES + 1


@pytest.mark.parametrize("shape", ["square", "disk"])
def test_one_hit_in_the_middle(shape):
    # a single central hit detects placements within the defect around it: P = a/|F - D|
    # with F - D the face shrunk by the defect's half-extent (R for the 128-gon).
    W, H, a = 100.0, 60.0, 25.0
    half = math.sqrt(a) / 2 if shape == "square" else math.sqrt(
        2 * a / (DISK_VERTICES * math.sin(2 * math.pi / DISK_VERTICES)))
    p = detection_probability("plane", defect_area=a, face=(W, H), defect_shape=shape,
                              hits=[[50.0, 30.0]])
    assert p == pytest.approx(a / ((W - 2 * half) * (H - 2 * half)), rel=1e-12)


def test_plane_random_layout():
    p = detection_probability("plane", defect_area=30, face=(100, 60), n_points=40,
                              layout="random")
    assert p == pytest.approx(1 - (1 - 30 / 6000) ** 40, abs=1e-14)


def test_square_defect_on_a_dense_grid_is_always_found():
    # a square of side 10 always contains a node of a grid of pitch <= 10
    hits = grid_points((100, 60), spacing=10)
    p = detection_probability("plane", defect_area=100, face=(100, 60),
                              defect_shape="square", hits=hits)
    assert p == pytest.approx(1.0, abs=1e-12)


def test_plane_depth_uses_the_count_arrangement():
    # two coincident hits: K is 0 or 2, so P = (1 - (1 - q)^2) a/|F - D|
    q = special.ndtr((1.0 - 0.3) / 0.4)
    hits = [[50.0, 30.0], [50.0, 30.0]]
    p1 = detection_probability("plane", defect_area=25, face=(100, 60), defect_shape="square",
                               hits=hits[:1])
    p2 = detection_probability("plane", defect_area=25, face=(100, 60), defect_shape="square",
                               hits=hits, depth=1.0, noise=0.4, threshold=0.3)
    assert p2 == pytest.approx((1 - (1 - q) ** 2) * p1, rel=1e-12)


@pytest.mark.parametrize("layout", ["grid", "hammersley", "halton", "random"])
def test_plane_probability_grows_with_points(layout):
    face = box(0, 0, 100, 60).difference(Point(50, 30).buffer(12))
    ps = [detection_probability("plane", defect_area=20, face=face, n_points=n,
                                layout=layout) for n in (10, 40, 160)]
    assert 0 < ps[0] < ps[1] < ps[2] <= 1


# --- bad input ----------------------------------------------------------------------------

@pytest.mark.parametrize("bad", [-5, 0, 360.5, 400])
def test_cone_angle_range(bad):
    with pytest.raises(InvalidInputError, match=re.escape(
            f"cone_angle must lie in (0, 360] degrees, got {bad!r}.")):
        detection_probability("circle", cone_angle=bad, n_points=10)


def test_bad_input_messages():
    cases = [
        (dict(feature="circle", n_points=10), "cone_angle (degrees) is required for a circle."),
        (dict(feature="circle", cone_angle=5, defect_width=1, n_points=10),
         "defect_width does not apply to a circle; got 1."),
        (dict(feature="line", defect_width=5, length=5, n_points=3),
         "defect_width (5) must be less than length (5)."),
        (dict(feature="plane", defect_area=1e6, face=(10, 10), n_points=3),
         "a disk defect of area 1000000.0 does not fit on the face."),
        (dict(feature="circle", cone_angle=5), "detection_probability needs exactly one of "
                                               "n_points and hits."),
        (dict(feature="circle", cone_angle=5, n_points=3, noise=0.1),
         "noise and threshold need a defect depth; got no depth."),
        (dict(feature="line", defect_width=1, length=10, hits=[11.0]),
         "hits value 0 (11) lies outside the line [0, 10]."),
        (dict(feature="plane", defect_area=1, face=(10, 10), hits=[[5, 5], [12, 5]]),
         "hits row 1 (12, 5) lies outside the face."),
        (dict(feature="circle", cone_angle=5, n_points=1, layout="inclusive"),
         "n_points must be at least 2 for the inclusive layout, got 1."),
        (dict(feature="line", defect_width=1, length=10, n_points=3, defect_shape="square"),
         "defect_shape applies to planes, not to a line; got 'square'."),
    ]
    for kwargs, msg in cases:
        with pytest.raises(InvalidInputError, match=re.escape(msg)):
            detection_probability(**kwargs)


def test_layout_must_suit_the_feature():
    with pytest.raises(InvalidInputError, match=re.escape(
            "layout ('grid') must be one of 'equal', 'inclusive', 'jittered', 'random' for a "
            "circle.")):
        detection_probability("circle", cone_angle=5, n_points=10, layout="grid")


def test_probabilities_are_never_nan():
    for n in (1, 2, 3, 1000):
        for layout in ("equal", "jittered", "random", "inclusive"):
            if layout == "inclusive" and n < 2:
                continue
            p = circle(n, layout, theta=359.9, depth=1, noise=1)
            assert np.isfinite(p) and 0 <= p <= 1
