"""frame_from_datums: the frame built from established datums (the one frame builder).

Every expected frame is known by construction: datums are made on the axes of a frame
chosen by the test, and the frame built from them must be that frame.
"""

import doctest
import itertools
import re

import numpy as np
import pytest

import gmpc
from gmpc.errors import DegenerateGeometryError, InvalidInputError
from gmpc.gdt import Datum, _construct, frame_from_datums

from ._parts import block, grid, move, ring, rotation, tilted_cylinder

L = "xyz"


def test_docstring_examples():
    failed, attempted = doctest.testmod(_construct, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert attempted > 0 and failed == 0


def _block_datums(rot, shift):
    """The bottom, left and front faces of a block whose corner is `shift`, axes `rot`."""
    e = rot.T  # rows: the block's x, y, z in machine coordinates
    A = Datum.from_geometry("plane", shift + 10 * e[0] + 7 * e[1], -e[2], label="A")
    B = Datum.from_geometry("plane", shift + 4 * e[1] + 3 * e[2], -e[0], label="B")
    C = Datum.from_geometry("plane", shift + 9 * e[0] + 2 * e[2], -e[1], label="C")
    return A, B, C


def test_321_planes_give_the_block_frame(rng):
    for _ in range(20):
        rot, shift = rotation(rng), rng.uniform(-500, 500, 3)
        frame = frame_from_datums(_block_datums(rot, shift))
        np.testing.assert_allclose(frame.rotation, rot.T, atol=1e-15)
        np.testing.assert_allclose(frame.origin, shift, atol=1e-12)
        assert frame.free == () and frame.axes == "zxy"
        assert np.linalg.det(frame.rotation) == pytest.approx(1.0, abs=1e-15)


def test_rigid_motion_invariance(rng):
    """Moving the datums and the start frame together moves the frame with them."""
    rot0 = rotation(rng)
    plane = Datum.from_geometry("plane", [1, 2, 3], rot0 @ [0.05, 0, -1], label="A")
    line = Datum.from_geometry("line", [5, -2, 3], rot0 @ [1, 0.1, 0.02], label="B")
    point = Datum.from_geometry("point", [7, 8, 1], label="C")
    hole = Datum.from_geometry("axis", [30, 40, 0], rot0 @ [-0.05, 0, 1], label="D")
    cases = [
        ([plane, line, point], dict(directions=["-z", "x", None], origins=["z", "", "xy"])),
        ([plane, hole, point], dict()),  # default roles: D sets x, y; C clocks
        ([plane], dict()),
        ([plane, line], dict(origins=["z", "y"])),
    ]
    probe = np.array([[3.0, -4.0, 12.0], [-20.0, 5.0, 1.0]])
    start = (np.array([2.0, -1.0, 0.5]), rotation(rng).T)
    for datums, kw in cases:
        ref = frame_from_datums(datums, start=start, **kw)
        if datums[1:2] == [hole]:  # D locates across A, C clocks about D: all fixed
            assert ref.free == ()
        for _ in range(5):
            rot, shift = rotation(rng), rng.uniform(-800, 800, 3)
            moved = [Datum.from_geometry(d.kind, rot @ d.point + shift,
                                         None if d.direction is None else rot @ d.direction,
                                         label=d.label) for d in datums]
            s = (rot @ start[0] + shift, start[1] @ rot.T)
            frame = frame_from_datums(moved, start=s, **kw)
            np.testing.assert_allclose(frame.to_frame(probe @ rot.T + shift),
                                       ref.to_frame(probe), atol=1e-12)
            assert frame.free == ref.free


@pytest.mark.parametrize("a, b", [(a, b) for a in L for b in L if a != b])
@pytest.mark.parametrize("sa, sb", list(itertools.product("+-", repeat=2)))
def test_every_axis_word_and_sign(a, b, sa, sb, rng):
    """The first datum's direction is axis `a` (signed), the second's made square is `b`."""
    rot, shift = rotation(rng), rng.uniform(-100, 100, 3)
    n1, n2 = rot[:, 0], rot[:, 1] + 0.3 * rot[:, 0]  # the second is not square to the first
    P = Datum.from_geometry("plane", shift, n1, label="P")
    Q = Datum.from_geometry("line", shift + 5 * rot[:, 2], n2, label="Q")
    frame = frame_from_datums([P, Q], directions=[sa + a, sb + b], origins=[a, ""])
    ia, ib = L.index(a), L.index(b)
    sign_a, sign_b = (1 if sa == "+" else -1), (1 if sb == "+" else -1)
    np.testing.assert_allclose(frame.rotation[ia], sign_a * n1, atol=1e-15)
    np.testing.assert_allclose(frame.rotation[ib], sign_b * rot[:, 1], atol=1e-15)
    np.testing.assert_allclose(frame.rotation @ frame.rotation.T, np.eye(3), atol=1e-15)
    assert np.linalg.det(frame.rotation) == pytest.approx(1.0, abs=1e-15)
    assert frame.axes[:2] == a + b
    # The origin moved along a only, onto the plane; the others are the start's (0).
    assert frame.to_frame(shift)[ia] == pytest.approx(0.0, abs=1e-12)
    assert sorted(frame.free) == sorted(f"t{c}" for c in L if c != a)


def test_partial_origins_keep_the_start_frame():
    start_o = np.array([1.0, 2.0, 3.0])
    A = Datum.from_geometry("plane", [0, 0, 10], [0, 0, 1], label="A")
    Q = Datum.from_geometry("point", [7, 8, 9], label="Q")
    frame = frame_from_datums([A, Q], directions=["z", None], origins=["z", "x"],
                              start=(start_o, np.eye(3)))
    np.testing.assert_array_equal(frame.origin, [7.0, 2.0, 10.0])
    np.testing.assert_array_equal(frame.rotation, np.eye(3))
    assert frame.free == ("rz", "ty")
    assert "the rotation about the z axis is free" in frame.notes[0]
    # No directions at all: the rotation is the start's; only the origin moves.
    turned = rotation(np.random.default_rng(3))
    f2 = frame_from_datums([Q], directions=[None], origins=["xz"], start=(start_o, turned))
    np.testing.assert_array_equal(f2.rotation, turned)
    q = f2.to_frame([7, 8, 9])
    assert q[0] == pytest.approx(0, abs=1e-12) and q[2] == pytest.approx(0, abs=1e-12)
    assert f2.to_frame(start_o)[1] == pytest.approx(0, abs=1e-12)
    assert f2.free == ("rx", "ry", "rz", "ty")


def test_a_non_square_datum_sets_the_origin_where_it_lies_along_the_axis():
    """A plane tilted 45 degrees sets the x origin where the x axis through the start
    origin meets it; a skew line, at its point nearest the start origin."""
    tilted = Datum.from_geometry("plane", [10, 0, 0], [1, 0, 1], label="T")
    f = frame_from_datums([tilted], directions=[None], origins=["x"],
                          start=(np.array([0.0, 0.0, 4.0]), np.eye(3)))
    # The plane x + z = 10 meets the line (t, 0, 4) at t = 6.
    np.testing.assert_allclose(f.origin, [6, 0, 4], atol=1e-12)
    line = Datum.from_geometry("line", [0, 5, 0], [1, 0, 1], label="S")
    f = frame_from_datums([line], directions=[None], origins=["y"],
                          start=(np.array([2.0, 0.0, 0.0]), np.eye(3)))
    np.testing.assert_allclose(f.origin, [2, 5, 0], atol=1e-12)


def test_clocking_from_an_earlier_axis():
    A = Datum.from_geometry("plane", [0, 0, 0], [0, 0, -1], label="A")
    B = Datum.from_geometry("axis", [30, 40, 0], [0, 0, 1], label="B")
    C = Datum.from_geometry("point", [90, 40, 5], label="C")
    frame = frame_from_datums([A, B, C])  # default roles
    np.testing.assert_allclose(frame.to_frame([90, 40, 0]), [60, 0, 0], atol=1e-12)
    assert frame.free == ()
    f45 = frame_from_datums([A, B, C], clocking=np.pi / 4)
    q = f45.to_frame([90, 40, 0])
    assert q[0] == pytest.approx(q[1], abs=1e-12) and q[0] > 0


def test_bad_input():
    A = Datum.from_geometry("plane", [0, 0, 0], [0, 0, -1], label="A")
    A2 = Datum.from_geometry("plane", [0, 0, 5], [0, 0, 1], label="A2")
    B = Datum.from_geometry("plane", [0, 0, 0], [-1, 0, 0], label="B")
    C = Datum.from_geometry("plane", [0, 0, 0], [0, -1, 0], label="C")
    P = Datum.from_geometry("point", [1, 2, 3], label="P")
    with pytest.raises(DegenerateGeometryError, match=re.escape(
            "datum A2 is parallel to the primary A, so it cannot set a second axis")):
        frame_from_datums([A, A2], directions=["z", "x"])
    with pytest.raises(DegenerateGeometryError, match="datum P is a point: it has no "
                                                      "direction to set the frame's z axis"):
        frame_from_datums([P, A])
    with pytest.raises(InvalidInputError, match="three datums set axis directions"):
        frame_from_datums([A, B, C], directions=["z", "x", "y"])
    with pytest.raises(InvalidInputError, match=re.escape(
            "origins: the z origin is set twice, by A and A2; a frame is over-constrained.")):
        frame_from_datums([A, A2], directions=["z", None], origins=["z", "z"])
    with pytest.raises(InvalidInputError, match="both set the z axis"):
        frame_from_datums([A, B], directions=["z", "-z"])
    with pytest.raises(DegenerateGeometryError, match="plane parallel to the x axis"):
        frame_from_datums([A], origins=["x"])
    for kw, msg in [
        (dict(directions=["q"]), "directions[0] must be an axis letter"),
        (dict(directions=["z", "x"]), "directions must have one entry per datum (1)"),
        (dict(origins=["zz"]), "origins[0] must be axis letters"),
        (dict(axes="zzz"), "axes must be one of"),
        (dict(directions=["z"], axes="xyz"), "axes ('xyz') must begin with"),
        (dict(start=([0, 0, 0], np.ones((3, 3)))), "start's rotation must be a proper"),
        (dict(start="here"), "start must be a DatumFrame or an (origin, rotation) pair"),
        (dict(clocking=float("nan")), "clocking must be a finite angle"),
    ]:
        with pytest.raises(InvalidInputError, match=re.escape(msg)):
            frame_from_datums([A], **kw)
    with pytest.raises(InvalidInputError, match=re.escape("datums[1] must be a Datum")):
        frame_from_datums([A, "B"])
    with pytest.raises(InvalidInputError, match="datums is empty"):
        frame_from_datums([])
    with pytest.raises(InvalidInputError, match="direction is required for a plane datum"):
        Datum.from_geometry("plane", [0, 0, 0], label="A")
    with pytest.raises(InvalidInputError, match="direction must be a finite non-zero"):
        Datum.from_geometry("line", [0, 0, 0], [0, 0, 0], label="L")
    with pytest.raises(InvalidInputError, match="point must be a finite 3-vector"):
        Datum.from_geometry("point", [0, np.nan, 0], label="P")
    with pytest.raises(InvalidInputError, match="kind must be one of"):
        Datum.from_geometry("cone", [0, 0, 0], [0, 0, 1], label="K")


def test_given_datums_and_their_frame_are_json_ready():
    import json

    A = Datum.from_geometry("plane", [0, 0, 0], [0, 0, 2], label="A")
    P = Datum.from_geometry("point", [1, 2, 3], label="P")
    assert A.direction.tolist() == [0.0, 0.0, 1.0]  # made unit
    d = json.loads(json.dumps(frame_from_datums([A, P]).to_dict()))
    assert d["datums"][1]["direction"] is None and d["datums"][1]["n_points"] == 0
    assert d["origin"] == [1.0, 2.0, 0.0] and d["free"] == ["rz"]


def _same(f, g):
    np.testing.assert_array_equal(f.rotation, g.rotation)
    np.testing.assert_array_equal(f.origin, g.origin)
    assert f.free == g.free


def test_datum_frame_is_association_then_frame_from_datums(rng):
    """datum_frame equals frame_from_datums of its own datums, bit for bit, with the
    roles its rules give (here, the defaults) and the start it documents: the primary
    feature's centroid, and the machine axes for a rotation left free."""
    bottom, left, front = block()
    rot, shift = rotation(rng), rng.uniform(-300, 300, 3)
    pts = [move(p + rng.normal(scale=0.002, size=p.shape), rot, shift)
           for p in (bottom, left, front)]
    feats = [gmpc.datum_feature(p, label=lab, outward=rot @ n) for p, lab, n in
             zip(pts, "ABC", ([0, 0, -1], [-1, 0, 0], [0, -1, 0]), strict=True)]
    # datum_frame's convention for a free rotation: the second axis along machine x,
    # or y when the primary direction is within acos(0.9) of x.
    e3 = -feats[0].outward
    free_start = np.eye(3) if abs(e3[0]) <= 0.9 else np.array([[0, 1, 0], [1, 0, 0],
                                                                [0, 0, -1.0]])
    for k in (1, 2, 3):
        start = (pts[0].mean(axis=0), free_start if k == 1 else np.eye(3))
        for axes in ("zxy", "xyz", "yzx") if k == 3 else ("zxy",):
            f = gmpc.datum_frame(*feats[:k], axes=axes)
            _same(f, frame_from_datums(f.datums, axes=axes, start=start))
    # A plate with two holes (B locates, C clocks), and a shaft with a shoulder.
    u, v = grid()
    plate = np.column_stack([120 * u, 80 * v, 0 * u])
    hb = np.vstack([ring((30, 40), 6.0, z) for z in (3, 12)])
    hc = np.vstack([ring((90, 40), 4.0, z) for z in (3, 12)])
    A = gmpc.datum_feature(plate, label="A", outward=[0, 0, -1])
    B = gmpc.datum_feature(hb, label="B", feature="hole")
    C = gmpc.datum_feature(hc, label="C", feature="hole", location=[60, 60])
    f = gmpc.datum_frame(A, B, C)
    _same(f, frame_from_datums(f.datums, start=(plate.mean(axis=0), np.eye(3)),
                               clocking=np.pi / 4))
    shaft = tilted_cylinder([10, 20, 0], [0, 0, 1], 8.0, [5, 15, 25])
    r, t = 15 * np.sqrt(u), 2 * np.pi * v
    shoulder = np.column_stack([10 + r * np.cos(t), 20 + r * np.sin(t), 0 * u])
    S = gmpc.datum_feature(shaft, label="S", feature="shaft", method="least_squares")
    H = gmpc.datum_feature(shoulder, label="H", outward=[0, 0, -1])
    f = gmpc.datum_frame(S, H)
    _same(f, frame_from_datums(f.datums, start=(shaft.mean(axis=0), np.eye(3))))
