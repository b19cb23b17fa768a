"""DMIS DATSET and AVAIL ALIGNMENT/PART are built on gmpc.gdt.frame_from_datums.

The oracles below are the interpreters' own frame algorithms as they were before they
were moved onto the shared builder (gmpc before issue 17's last item), written out
again here: the shared builder must give DMIS the same bits and AVAIL the same frame to
rounding, on random datums in random coordinate systems.
"""

import math

import numpy as np
import pytest

from gmpc.errors import DegenerateGeometryError
from gmpc.interpreter._dmis_geometry import datum_frame
from gmpc.interpreter._elements import (
    Alignment,
    Circle,
    Cylinder,
    Line,
    Plane,
    Point,
    Sphere,
)

_IDX = {"X": 0, "Y": 1, "Z": 2}


def _vec(el):
    if isinstance(el, Plane | Circle):
        return el.normal
    if isinstance(el, Line):
        return el.direction
    if isinstance(el, Cylinder):
        return el.axis
    return el.dir if isinstance(el, Point) else None


def _loc(el):
    if isinstance(el, Point):
        return el.pos
    return el.center if isinstance(el, Circle | Sphere) else el.point


def _unit(v):
    return v / math.sqrt(float(v @ v))


def _cross(a, b):
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]])


def _old_datset(current, specs):
    """DATSET as gmpc computed it before (its own 3-2-1 builder)."""
    dirs = [(_IDX[w.lstrip("-")[0]], el, -1.0 if w.startswith("-") else 1.0)
            for el, words in specs for w in words if w.endswith("DIR")]
    rot = current.rot.copy()
    if dirs:
        (ia, ea, sa), rest = dirs[0], dirs[1:]
        axes = {ia: sa * _unit(_vec(ea))}
        if rest:
            ib, eb, sb = rest[0]
            vb = sb * _vec(eb)
        else:
            ib = (ia + 1) % 3
            vb = current.rot[:, ib]
            if abs(float(vb @ axes[ia])) > 1 - 1e-9:
                ib = (ia + 2) % 3
                vb = current.rot[:, ib]
        w = vb - float(vb @ axes[ia]) * axes[ia]
        axes[ib] = _unit(w)
        ic = 3 - ia - ib
        axes[ic] = _cross(axes[(ic + 1) % 3], axes[(ic + 2) % 3])
        rot = np.column_stack([axes[0], axes[1], axes[2]])
    origin = current.origin.copy()
    new = origin.copy()
    for el, words in specs:
        for w in words:
            if not w.endswith("ORIG"):
                continue
            e = rot[:, _IDX[w[0]]]
            if isinstance(el, Plane):
                den = float(e @ el.normal)
                if abs(den) < 1e-9:
                    raise DegenerateGeometryError("plane along the axis")
                p = origin + (float((el.point - origin) @ el.normal) / den) * e
            elif isinstance(el, Line | Cylinder):
                d = _vec(el)
                if abs(float(e @ d)) > 1 - 1e-9:
                    raise DegenerateGeometryError("line along the axis")
                p = el.point + float((origin - el.point) @ d) * d
            else:
                p = _loc(el)
            new = new + float((p - new) @ e) * e
    return rot, new


def _rotation(rng):
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    return q if np.linalg.det(q) > 0 else -q


def _tilt(rng, v, s):
    w = v + rng.normal(scale=s, size=3)
    return w / np.linalg.norm(w)


WORDS = [
    [["ZDIR", "ZORIG"], ["XDIR", "YORIG"], ["XORIG"]],
    [["ZDIR", "ZORIG"], ["-YDIR", "YORIG"], ["XORIG"]],
    [["-ZDIR", "ZORIG"], ["XDIR"], ["XORIG", "YORIG"]],
    [["ZDIR", "ZORIG"]],
    [["YDIR"], ["XORIG"], ["ZORIG"]],
    [["XORIG"], ["YORIG"], ["ZORIG"]],
]


def test_datset_is_bit_identical_to_its_former_builder(rng):
    compared = refused = 0
    for trial in range(120):
        rot, o = _rotation(rng), rng.uniform(-500, 500, 3)
        cur = Alignment(_rotation(rng), rng.uniform(-100, 100, 3))
        at = [o + rot @ rng.uniform(-50, 50, 3) for _ in range(3)]
        plane = Plane(at[0], _tilt(rng, rot[:, 2], 1e-3))
        second = [Line(at[1], _tilt(rng, rot[:, 0], 0.2)),
                  Plane(at[1], _tilt(rng, rot[:, 0], 1e-3)),
                  Cylinder(at[1], _tilt(rng, rot[:, 0], 1e-3), 5.0)][trial % 3]
        third = [Point(at[2]), Plane(at[2], _tilt(rng, rot[:, 1], 1e-3)),
                 Circle(at[2], _tilt(rng, rot[:, 2], 1e-3), 3.0), Sphere(at[2], 4.0)][trial % 4]
        for words in WORDS:
            specs = [(el, w) for el, w in zip((plane, second, third), words, strict=False)]
            try:
                want = _old_datset(cur, specs)
            except DegenerateGeometryError:
                with pytest.raises(DegenerateGeometryError):
                    datum_frame(cur, specs)
                refused += 1
                continue
            got = datum_frame(cur, specs)
            np.testing.assert_array_equal(got.rot, want[0])
            np.testing.assert_array_equal(got.origin, want[1])
            compared += 1
    assert compared + refused == 120 * len(WORDS) and compared > 500


def test_datset_errors_name_the_datum():
    cur = Alignment()
    a = Plane(np.zeros(3), np.array([0.0, 0.0, 1.0]))
    b = Plane(np.ones(3), np.array([0.0, 0.0, 1.0]))
    with pytest.raises(DegenerateGeometryError, match="datum B is parallel to the primary A"):
        datum_frame(cur, [(a, ["ZDIR"]), (b, ["XDIR"])], ["A", "B"])
    with pytest.raises(DegenerateGeometryError, match="datum S has no direction"):
        datum_frame(cur, [(a, ["ZDIR"]), (Sphere(np.ones(3), 2.0), ["XDIR"])], ["A", "S"])
    with pytest.raises(DegenerateGeometryError, match="plane parallel to the x axis"):
        datum_frame(cur, [(a, ["ZDIR", "XORIG"])], ["A"])


def test_align_part_matches_its_former_formula(rng):
    """ALIGNMENT/PART: z the plane's normal, x the line made square, the origin the
    point's coordinates along the axes named and the previous origin's along the rest."""
    from gmpc.interpreter._avail_handlers import h_align_part

    class VM:
        def __init__(self, align, els):
            self.align, self.els = align, els

        def feature(self, ref, kinds, what):
            return self.els[ref]

        def name_of(self, ref):
            return "PLN LIN PNT".split()[ref]

        def emit(self, *args, **kw):
            pass

    class Ins:
        def __init__(self, axes):
            self.args = (0, 1, 2, axes)

    worst = 0.0
    for _ in range(100):
        rot, o = _rotation(rng), rng.uniform(-500, 500, 3)
        prev = Alignment(_rotation(rng), rng.uniform(-100, 100, 3))
        plane = Plane(o, _tilt(rng, rot[:, 2], 1e-2))
        line = Line(o + rot @ [10, 3, 0.1], _tilt(rng, rot[:, 0], 0.3))
        p = o + rot @ rng.uniform(-50, 50, 3)
        for axes in ("XYZ", "XY", "Z", "YZ"):
            vm = VM(prev, [plane, line, Point(p)])
            h_align_part(vm, Ins(axes))
            z = plane.normal / np.linalg.norm(plane.normal)
            x = _unit(line.direction - float(line.direction @ z) * z)
            want = np.column_stack([x, _cross(z, x), z])
            origin = sum(float((p if c in axes else prev.origin) @ e) * e
                         for c, e in zip("XYZ", want.T, strict=True))
            np.testing.assert_array_equal(vm.align.rot, want)
            worst = max(worst, float(np.abs(vm.align.origin - origin).max()))
    # The origin is summed in another order: a few ulp of coordinates up to ~600 mm.
    assert worst <= 4 * np.spacing(1024.0)
