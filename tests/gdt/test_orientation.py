"""Parallelism, perpendicularity and angularity: constructed zones and the definitions."""

import math
import re

import numpy as np
import pytest

import gmpc
from gmpc.gdt._zones import width_on_cone

from ._parts import grid, move, rotation, tilted_cylinder


def _datum_a(rot=None, shift=None):
    rot = np.eye(3) if rot is None else rot
    shift = np.zeros(3) if shift is None else shift
    u, v = grid()
    bottom = np.column_stack([100 * u, 60 * v, 0 * u])
    return gmpc.datum(move(bottom, rot, shift), label="A", outward=rot @ [0, 0, -1])


def test_parallelism_of_a_tilted_plane_is_its_rise():
    u, v = grid()
    # z = 20 + 0.0003 x over x in [5, 95]: the rise is 0.0003 * 90 = 0.027.
    top = np.column_stack([100 * u, 60 * v, 20 + 0.0003 * 100 * u])
    res = gmpc.parallelism(top, _datum_a(), tolerance=0.03)
    assert res.value == pytest.approx(0.0003 * 90, abs=1e-9)
    assert res.verdict == "conformance_proven"
    assert res.zone.shape == "two_planes"
    assert {c.role for c in res.contacts} == {"upper", "lower"}


def test_perpendicularity_of_a_leaning_face_is_its_lean():
    u, v = grid()
    # x = 0.03 z / 20 over z in [1, 19] (with a twist the zone may turn out of).
    face = np.column_stack([0.03 * 20 * v / 20 + 0.001 * u, 60 * u, 20 * v])
    res = gmpc.perpendicularity(face, _datum_a())
    # The zone may turn about z: the leaning face projects on A as a strip whose
    # narrowest width is, by construction, that of the projected rectangle with corners
    # (0.03 v + 0.001 u, 60 u) for u, v in [0.05, 0.95].
    corners = np.array([[0.03 * v + 0.001 * u, 60 * u] for u in (0.05, 0.95)
                        for v in (0.05, 0.95)])
    expected = gmpc.fit_line(corners, method="minimum_zone").form_error
    assert res.value == pytest.approx(expected, abs=1e-12)
    assert res.certified


def test_perpendicularity_agrees_with_the_straightness_of_the_projection(rng):
    # An independent route for gamma = 90 degrees: the minimum-zone straightness (its own
    # certified exchange algorithm) of the points projected on the datum plane.
    for _ in range(20):
        rot = rotation(rng)
        A = _datum_a(rot, rng.uniform(-300, 300, 3))
        u, v = grid(6)
        face = np.column_stack([rng.normal(scale=0.01, size=u.size) + 0.002 * v,
                                80 * u, 30 * v])
        face = move(face, rot, rng.uniform(-300, 300, 3))
        res = gmpc.perpendicularity(face, A)
        d = A.direction
        e1 = np.cross(d, [0.3, 0.5, 0.7])
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(d, e1)
        proj = np.column_stack([face @ e1, face @ e2])
        mz = gmpc.fit_line(proj - proj.mean(axis=0), method="minimum_zone")
        assert res.value == pytest.approx(mz.form_error, rel=1e-11, abs=1e-13)
        assert res.certified


def _brute_cone(points, d, gamma, near, span=0.5 * math.pi):
    """Dense scan of the azimuth, then bounded Brent refinement: an independent check."""
    from scipy.optimize import minimize_scalar

    u = np.cross([0.6, 0.0, 0.8], d)
    u /= np.linalg.norm(u)
    v = np.cross(d, u)
    phi0 = math.atan2(near @ v, near @ u)

    def width(phi):
        n = math.cos(gamma) * d + math.sin(gamma) * (math.cos(phi) * u + math.sin(phi) * v)
        f = points @ n
        return float(f.max() - f.min())

    lo, hi = phi0 - span, phi0 + span
    for _ in range(3):  # three ever finer scans about the best angle
        phis = np.linspace(lo, hi, 2001)
        w = np.array([width(p) for p in phis])
        k = int(np.argmin(w))
        step = phis[1] - phis[0]
        lo, hi = phis[k] - 2 * step, phis[k] + 2 * step
    res = minimize_scalar(width, bounds=(lo, hi), method="bounded",
                          options={"xatol": 1e-14})
    return min(res.fun, w[k])


def test_angularity_cone_search_is_never_beaten_by_a_dense_scan(rng):
    for _ in range(20):
        alpha = rng.uniform(0.2, 1.3)
        u, v = grid(6)
        t1 = np.array([math.cos(alpha), 0.0, math.sin(alpha)])
        n = np.array([-math.sin(alpha), 0.0, math.cos(alpha)])
        pts = (np.outer(40 * u, t1) + np.outer(30 * v, [0, 1, 0])
               + np.outer(rng.normal(scale=0.01, size=u.size) + 0.003 * v, n))
        z = np.array([0.0, 0.0, 1.0])
        zone = width_on_cone(pts, z, alpha, reference=n)
        brute = _brute_cone(pts, z, alpha, n)
        assert zone.certified
        assert zone.width <= brute + 1e-12
        assert zone.width == pytest.approx(brute, rel=1e-6)  # the scan stalls at kinks


def test_angularity_of_an_inclined_face_is_its_form_about_the_basic_angle():
    alpha = math.radians(30)
    u, v = grid()
    t1 = np.array([math.cos(alpha), 0.0, math.sin(alpha)])
    n = np.array([-math.sin(alpha), 0.0, math.cos(alpha)])
    # The face is turned 0.02 over its 40 mm slope length about its own y direction, a
    # change of angle that no turn about A's normal can take out.
    pts = np.outer(40 * u, t1) + np.outer(30 * v, [0, 1, 0]) + np.outer(0.02 * u, n)
    res = gmpc.angularity(pts + [10, 5, 3], _datum_a(), angle=alpha, tolerance=0.05)
    assert res.value == pytest.approx(0.02 * 0.9, abs=1e-9)
    assert res.certified and res.verdict == "conformance_proven"


def test_orientation_zone_is_never_narrower_than_the_form_zone(rng):
    A = _datum_a()
    for _ in range(15):
        u, v = grid(6)
        alpha = rng.uniform(0.1, 1.4)
        t1 = np.array([math.cos(alpha), 0.0, math.sin(alpha)])
        n = np.array([-math.sin(alpha), 0.0, math.cos(alpha)])
        pts = (np.outer(50 * u, t1) + np.outer(30 * v, [0, 1, 0])
               + np.outer(rng.normal(scale=0.01, size=u.size), n))
        flat = gmpc.fit_plane(pts, method="minimum_zone").form_error
        for res in (gmpc.angularity(pts, A, angle=alpha),
                    gmpc.perpendicularity(pts, A), gmpc.parallelism(pts, A)):
            assert res.value >= flat - 1e-12


def test_perpendicularity_of_a_tilted_hole_axis():
    # A hole of axis tilted by 0.001 rad from A's normal, measured in three rings.
    a = np.array([math.sin(0.001), 0.0, math.cos(0.001)])
    base = np.array([40.0, 30.0, 2.0])
    hole = tilted_cylinder(base, a, 5.0, [0.0, 7.0, 14.0])
    res = gmpc.perpendicularity(hole, _datum_a(), feature="hole", diameter=True,
                                tolerance=0.02)
    # The section centres lie on the axis at 0, 7 and 14 along it: 14 * sin(0.001) apart
    # across A.
    assert res.value == pytest.approx(14 * math.sin(0.001), abs=1e-9)
    assert res.zone.shape == "cylinder"
    assert res.verdict == "conformance_proven"
    # The least-squares axis between the extreme sections gives the same here.
    ls = gmpc.perpendicularity(hole, _datum_a(), feature="hole", diameter=True,
                               axis="least_squares")
    assert ls.value == pytest.approx(res.value, abs=1e-9)


def test_parallelism_of_an_axis_to_a_datum_axis():
    datum_hole = tilted_cylinder([0, 0, 0], [0, 0, 1], 10.0, [0, 10, 20])
    u, v = grid()
    plate = np.column_stack([100 * u - 50, 60 * v - 30, 0 * u])
    frame = gmpc.datum_frame(gmpc.datum_feature(plate, label="A", outward=[0, 0, -1]),
                             gmpc.datum_feature(datum_hole, label="B", feature="hole"))
    a = np.array([0.0, math.sin(0.002), math.cos(0.002)])
    other = tilted_cylinder([30, 0, 0], a, 4.0, [0, 10, 20])
    res = gmpc.parallelism(other, frame.B, feature="hole", diameter=True)
    assert res.value == pytest.approx(20 * math.sin(0.002), abs=1e-9)


def test_orientation_is_invariant_under_rigid_motion(rng):
    u, v = grid(6)
    alpha = 0.7
    t1 = np.array([math.cos(alpha), 0.0, math.sin(alpha)])
    n = np.array([-math.sin(alpha), 0.0, math.cos(alpha)])
    pts = (np.outer(50 * u, t1) + np.outer(30 * v, [0, 1, 0])
           + np.outer(rng.normal(scale=0.01, size=u.size), n))
    ref = [gmpc.angularity(pts, _datum_a(), angle=alpha).value,
           gmpc.perpendicularity(pts, _datum_a()).value]
    for _ in range(5):
        rot, shift = rotation(rng), rng.uniform(-900, 900, 3)
        A = _datum_a(rot, shift)
        moved = move(pts, rot, shift)
        got = [gmpc.angularity(moved, A, angle=alpha).value,
               gmpc.perpendicularity(moved, A).value]
        np.testing.assert_allclose(got, ref, atol=1e-9)


def test_uncertainty_goes_through_iso_14253():
    u, v = grid()
    top = np.column_stack([100 * u, 60 * v, 20 + 0.0003 * 100 * u])
    res = gmpc.parallelism(top, _datum_a(), tolerance=0.028, uncertainty=0.002)
    # 0.027 lies within the guard band 0.002 of the limit 0.028.
    assert res.verdict == "not_proven"
    assert res.decision.acceptance_high == pytest.approx(0.026)


@pytest.mark.parametrize("call, message", [
    (lambda pts, A: gmpc.perpendicularity(pts, A, diameter=True),
     "diameter=True (a cylindrical zone) applies to lines and axes, not to a plane."),
    (lambda pts, A: gmpc.parallelism(pts, A, feature="line", diameter=True),
     "parallelism of a line or axis to a datum plane has a zone of two parallel planes: "
     "use diameter=False."),
    (lambda pts, A: gmpc.angularity(pts, A, angle=30),
     "angle must lie between 0 and pi/2 radians (90 degrees), got 30"),
    (lambda pts, A: gmpc.perpendicularity(pts, "A"),
     "datum must be a Datum (for example frame.A from datum_frame(), or "
     "gmpc.gdt.datum(...)), got str."),
    (lambda pts, A: gmpc.perpendicularity(pts, A, tolerance=-1),
     "tolerance must be positive, got -1."),
    (lambda pts, A: gmpc.perpendicularity(pts, A, feature="cone"),
     "feature ('cone') must be one of 'plane', 'line', 'hole', 'shaft'."),
])
def test_orientation_errors(call, message):
    u, v = grid()
    face = np.column_stack([0 * u, 60 * u, 20 * v])
    with pytest.raises(gmpc.InvalidInputError, match=re.escape(message)):
        call(face, _datum_a())


def test_frame_is_not_a_datum():
    u, v = grid()
    bottom = np.column_stack([100 * u, 60 * v, 0 * u])
    frame = gmpc.datum_frame(gmpc.datum_feature(bottom, label="A", outward=[0, 0, -1]))
    with pytest.raises(gmpc.InvalidInputError, match=re.escape(
            "datum must be one datum such as frame.A, got the whole frame.")):
        gmpc.parallelism(bottom + [0, 0, 10], frame)


def test_dense_faces_are_solved_exactly(rng):
    # 1600 points on a thin strip: hundreds of points compete for the envelopes at any
    # angle, so the exact search must split its intervals until few do (a regression:
    # it once stopped and reported a zone 2.6 times too wide, uncertified).
    g = np.linspace(0.02, 0.98, 40)
    u, v = (a.ravel() for a in np.meshgrid(g, g))
    A = _datum_a()
    face = np.column_stack([rng.normal(scale=0.005, size=u.size) + 0.002 * v,
                            80 * u, 30 * v])
    res = gmpc.perpendicularity(face, A)
    proj = face[:, :2] - face[:, :2].mean(axis=0)
    mz = gmpc.fit_line(proj, method="minimum_zone")
    assert res.certified
    assert res.value == pytest.approx(mz.form_error, rel=1e-11)


def _frame_ab(rot=None, shift=None):
    """A (the bottom, z = 0) and B (the front, y = 0, held square to A)."""
    rot = np.eye(3) if rot is None else rot
    shift = np.zeros(3) if shift is None else shift
    u, v = grid()
    bottom = np.column_stack([100 * u, 60 * v, 0 * u])
    front = np.column_stack([100 * u, 0 * u, 20 * v])
    return gmpc.datum_frame(
        gmpc.datum_feature(move(bottom, rot, shift), label="A", outward=rot @ [0, 0, -1]),
        gmpc.datum_feature(move(front, rot, shift), label="B", outward=rot @ [0, -1, 0]))


def _inclined_face(alpha, psi):
    """A flat face at alpha to A (rising along x), turned by psi about A's normal."""
    u, v = grid()
    t1 = np.array([math.cos(alpha), 0.0, math.sin(alpha)])
    pts = np.outer(40 * u, t1) + np.outer(30 * v, [0, 1, 0])
    c, s = math.cos(psi), math.sin(psi)
    return pts @ np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]]).T + [10, 5, 3]


def test_secondary_datum_fixes_the_turn_about_the_primary():
    # A flat face at 30 degrees to A turned by psi about A's normal. Without a
    # secondary the zone turns with it (width 0). With B (the front) the zone's normal
    # is fixed at n0 = (-sin a, 0, cos a); the face's extents, 36 along its slope
    # direction and 27 along y, then span 36 sin a cos a (1 - cos psi) + 27 sin a sin psi
    # along n0.
    alpha, psi = math.radians(30), 0.002
    frame = _frame_ab()
    face = _inclined_face(alpha, psi)
    free = gmpc.angularity(face, frame.A, angle=alpha)
    assert free.value == pytest.approx(0.0, abs=1e-9)
    fixed = gmpc.angularity(face, frame.A, angle=alpha, secondary=frame.B, tolerance=0.1)
    sa, ca = math.sin(alpha), math.cos(alpha)
    expected = 36 * sa * ca * (1 - math.cos(psi)) + 27 * sa * math.sin(psi)
    assert fixed.value == pytest.approx(expected, abs=1e-9)
    assert fixed.certified and fixed.datums == ("A", "B")
    assert fixed.verdict == "conformance_proven"


def test_line_elements_perpendicular_in_a_section():
    # A line in A's plane out of square with B by theta over 90 mm: perpendicular to B
    # with A fixing the turn, it spans 90 sin(theta) along B's line; perpendicular to B
    # alone, the zone may turn to contain it (the section's plane).
    theta = 4e-4
    s = np.linspace(5, 95, 10)
    line = np.column_stack([10 + 0 * s, 0 * s, 0 * s]) + np.outer(
        s, [math.sin(theta), math.cos(theta), 0.0])
    frame = _frame_ab()
    res = gmpc.perpendicularity(line, frame.B, feature="line", secondary=frame.A)
    assert res.value == pytest.approx(90 * math.sin(theta), abs=1e-12)
    assert gmpc.perpendicularity(line, frame.B, feature="line").value < 1e-12


def test_secondary_is_invariant_under_rigid_motion(rng):
    alpha, psi = 0.6, 0.003
    face = _inclined_face(alpha, psi) + np.outer(rng.normal(scale=0.005, size=25),
                                                  [-math.sin(alpha), 0, math.cos(alpha)])
    frame = _frame_ab()
    ref = gmpc.angularity(face, frame.A, angle=alpha, secondary=frame.B).value
    for _ in range(5):
        rot, shift = rotation(rng), rng.uniform(-900, 900, 3)
        f = _frame_ab(rot, shift)
        got = gmpc.angularity(move(face, rot, shift), f.A, angle=alpha, secondary=f.B)
        assert got.value == pytest.approx(ref, abs=1e-9)


def test_secondary_errors():
    frame = _frame_ab()
    face = _inclined_face(0.5, 0.0)
    with pytest.raises(gmpc.InvalidInputError, match=re.escape(
            "secondary applies to a zone of two parallel planes (diameter=False)")):
        gmpc.perpendicularity(face, frame.A, feature="line", diameter=True,
                              secondary=frame.B)
    u, v = grid()
    leaning = gmpc.datum(np.column_stack([100 * u, 60 * v, 30 * v]), label="C",
                         outward=[0, -0.5, 1])
    with pytest.raises(gmpc.InvalidInputError, match=re.escape(
            "secondary datum C must be perpendicular to the datum (two datums of one "
            "reference frame are).")):
        gmpc.angularity(face, frame.A, angle=0.5, secondary=leaning)
