"""The median plane of a width datum feature, and the symmetry of a circle about it."""

import math
import re

import numpy as np
import pytest

import gmpc
from gmpc.errors import DegenerateGeometryError, InvalidInputError
from gmpc.gdt import width_datum

from ._parts import block, grid, move, ring, rotation


def _faces(theta=0.0, length=100.0, width=60.0, height=20.0):
    """A block's bottom (A), front (turned by theta about its centre, in A's plane) and
    back faces."""
    u, v = grid(lo=0.0, hi=1.0)
    bottom, _, _ = block(length, width, height)
    x = length * u
    front = np.column_stack([x, (x - length / 2) * math.tan(theta), height * v])
    back = np.column_stack([x, np.full_like(x, width), height * v])
    return bottom, front, back


def _primary(bottom, rot=None, shift=(0.0, 0.0, 0.0)):
    rot = np.eye(3) if rot is None else rot
    return gmpc.datum(move(bottom, rot, shift), label="A", outward=rot @ [0, 0, -1])


def test_a_square_tab_gives_its_mid_plane():
    bottom, front, back = _faces()
    d = width_datum(back, front, label="B", primary=_primary(bottom), outward=[0, 1, 0])
    assert d.kind == "plane" and d.feature == "width" and d.certified
    assert d.size == pytest.approx(60.0, abs=1e-12)
    assert d.direction == pytest.approx([0, 1, 0], abs=1e-15)
    assert d.point[1] == pytest.approx(30.0, abs=1e-12)
    assert d.form_error == pytest.approx(0.0, abs=1e-12)
    assert d.constraint == "perpendicular to A"


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_a_turned_face_turns_the_pair(seed):
    # The front turned by theta about (50, 0): the narrowest pair lies along it, and
    # reaches the back's far corner (0, 60): separation 60 cos(theta) + 50 sin(theta),
    # smaller than the pair along the back, 60 + 50 tan(theta). The same part moved
    # anywhere gives the same datum, moved with it.
    theta = math.radians(0.2)
    rot = rotation(np.random.default_rng(seed))
    shift = np.array([10.0, -20.0, 5.0])
    bottom, front, back = _faces(theta)
    d = width_datum(move(back, rot, shift), move(front, rot, shift), label="B",
                    primary=_primary(bottom, rot, shift), outward=rot @ [0, 1, 0])
    size = 60 * math.cos(theta) + 50 * math.sin(theta)
    assert d.size == pytest.approx(size, abs=1e-9)
    normal = [-math.sin(theta), math.cos(theta), 0.0]
    assert d.direction == pytest.approx(rot @ normal, abs=1e-12)
    # The median plane is size/2 from the front's line through (50, 0).
    assert float((d.point - move([50.0, 0, 0], rot, shift)) @ d.direction) == \
        pytest.approx(size / 2, abs=1e-9)
    assert d.certified
    # The back's far corner (x = 0) touches; its other end (x = 100) is deepest.
    assert d.form_error == pytest.approx(100 * math.sin(theta), abs=1e-9)


def test_the_faces_pair_not_one_across_their_ends():
    # Left and right sides 100 apart, each 60 long: the points fit between two planes
    # 60 apart across the faces' ends, but the datum is the pair of the faces, 100 apart.
    u, v = grid(lo=0.0, hi=1.0)
    bottom, _, _ = block()
    left = np.column_stack([0 * u, 60 * u, 20 * v])
    right = left + [100.0, 0, 0]
    d = width_datum(right, left, label="C", primary=_primary(bottom), outward=[1, 0, 0])
    assert d.size == pytest.approx(100.0, abs=1e-12)
    assert d.point[0] == pytest.approx(50.0, abs=1e-12)


def test_symmetry_of_a_circle_about_the_median_plane():
    # A bore centred 0.01 off the mid-plane y = 30: symmetry 0.02.
    bottom, front, back = _faces()
    A = _primary(bottom)
    median = width_datum(back, front, label="B", primary=A, outward=[0, 1, 0])
    res = gmpc.symmetry(ring((40.0, 30.01), 8.0, 10.0), median, feature="circle",
                        axis=A.direction, tolerance=0.05)
    assert res.value == pytest.approx(0.02, abs=1e-9)
    assert res.feature == "circle" and res.datums == ("B",)
    assert res.verdict == "conformance_proven"


@pytest.mark.parametrize("kwargs, error, message", [
    (dict(outward=[0, 0, 1]), InvalidInputError,
     "outward [0.0, 0.0, 1.0] is more than 45 degrees out of the plane of the primary "
     "datum A"),
    (dict(outward=[0, -1, 0]), DegenerateGeometryError,
     "datum B: the faces' points overlap across the pair's normal"),
    (dict(label="B!"), InvalidInputError, "label must be a datum letter"),
])
def test_bad_width_datums(kwargs, error, message):
    bottom, front, back = _faces()
    args = dict(label="B", primary=_primary(bottom), outward=[0, 1, 0]) | kwargs
    with pytest.raises(error, match=re.escape(message)):
        width_datum(back, front, **args)


def test_bad_symmetry_of_a_circle():
    bottom, front, back = _faces()
    A = _primary(bottom)
    median = width_datum(back, front, label="B", primary=A, outward=[0, 1, 0])
    circle = ring((40.0, 30.0), 8.0, 10.0)
    with pytest.raises(InvalidInputError, match="axis is required for feature='circle'"):
        gmpc.symmetry(circle, median, feature="circle")
    with pytest.raises(InvalidInputError, match="opposite applies to a median surface"):
        gmpc.symmetry(circle, median, feature="circle", axis=A.direction, opposite=circle)
    with pytest.raises(InvalidInputError, match="opposite is required for a median"):
        gmpc.symmetry(circle, median)
