"""3-D Chebyshev-type fits: invariance, ordering, the inputs the issue lists, bad input.

Invariance uses fixed, well-conditioned sets (zones about 0.1 % of the radius, and 1 %
of the length of the line) moved by random rotations and translations up to 100, where
the rounding of the moved coordinates stays below the 1e-12 relative bar (as in
test_minzone_invariance). For thinner lines the rounding of the input alone sets the
floor: a 100 mm line with a 14 um zone has coordinates 3500 times the zone, and its
invariance is about 1e-12 (docs/form-evaluation.md).
"""

from __future__ import annotations

import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import gmpc
from gmpc.errors import DegenerateGeometryError, InvalidInputError

from ._form3d_cases import constructed_cylinder, sector_cylinder
from ._minzone_cases import rel, rotation3
from .test_form3d_search import random_cylinder, random_line, random_sphere

CYL = ("minimum_zone", "maximum_inscribed", "minimum_circumscribed")
SPH = ("minimum_zone", "maximum_inscribed")

_RNG = np.random.default_rng(4242)
CYLINDER = random_cylinder(_RNG, 150) - [0, 0, 0]
CYLINDER -= CYLINDER.mean(axis=0)
SPHERE = random_sphere(_RNG, 150)
SPHERE -= SPHERE.mean(axis=0)
_t = np.linspace(0, 20, 150)
LINE = np.column_stack([_t, 0.1 * np.sin(_t / 3), 0.05 * np.cos(_t / 2)]) + 0.02 * _RNG.normal(
    size=(150, 3))
LINE -= LINE.mean(axis=0)
BASE = {("cylinder", m): gmpc.fit_cylinder(CYLINDER, method=m) for m in CYL}
BASE.update({("sphere", m): gmpc.fit_sphere(SPHERE, method=m) for m in SPH})
BASE["line"] = gmpc.fit_line(LINE, method="minimum_zone")

seeds = st.integers(0, 2**32 - 1)
shifts = st.floats(-100, 100, allow_nan=False)


@settings(max_examples=6)
@given(seeds, shifts, shifts, shifts)
def test_rigid_motions_change_nothing(seed, dx, dy, dz):
    # The solved criterion (zone width, or inscribed / circumscribed radius) to 1e-12.
    # The peak-to-valley about an inscribed or circumscribed feature is a difference of
    # distances to a centre fixed by 4 or 5 contacts, which amplify the rounding of
    # the moved coordinates (about 1e-14) by their conditioning: it gets 1e-10.
    rot = rotation3(np.random.default_rng(seed))
    move = np.array([dx, dy, dz])
    for m in CYL:
        fit = gmpc.fit_cylinder(CYLINDER @ rot.T + move, method=m)
        base = BASE[("cylinder", m)]
        main = (fit.form_error, base.form_error) if m == "minimum_zone" else (
            fit.radius, base.radius)
        assert rel(*main) <= 1e-12, m
        assert rel(fit.form_error, base.form_error) <= 1e-10, m
        assert abs(abs(fit.axis @ (rot @ base.axis)) - 1) <= 1e-12
    for m in SPH:
        fit = gmpc.fit_sphere(SPHERE @ rot.T + move, method=m)
        base = BASE[("sphere", m)]
        main = (fit.form_error, base.form_error) if m == "minimum_zone" else (
            fit.radius, base.radius)
        assert rel(*main) <= 1e-12, m
        assert rel(fit.form_error, base.form_error) <= 1e-10, m
        assert np.abs(fit.center - (rot @ base.center + move)).max() <= 1e-11
    fit = gmpc.fit_line(LINE @ rot.T + move, method="minimum_zone")
    assert rel(fit.form_error, BASE["line"].form_error) <= 1e-12


@pytest.mark.parametrize("seed", range(3))
def test_inscribed_least_squares_circumscribed_order(seed):
    rng = np.random.default_rng(seed)
    cyl = random_cylinder(rng, 200)
    radii = [gmpc.fit_cylinder(cyl, method=m).radius
             for m in ("maximum_inscribed", "least_squares", "minimum_circumscribed")]
    assert radii[0] < radii[1] < radii[2]
    sph = random_sphere(rng, 200)
    radii = [gmpc.fit_sphere(sph, method=m).radius
             for m in ("maximum_inscribed", "least_squares", "minimum_circumscribed")]
    assert radii[0] < radii[1] < radii[2]


@pytest.mark.parametrize("seed", range(3))
def test_minimum_zone_is_no_wider_than_least_squares(seed):
    rng = np.random.default_rng(seed)
    cyl = random_cylinder(rng, 200)
    assert (gmpc.fit_cylinder(cyl, method="minimum_zone").form_error
            <= gmpc.fit_cylinder(cyl).form_error)
    sph = random_sphere(rng, 200)
    assert (gmpc.fit_sphere(sph, method="minimum_zone").form_error
            <= gmpc.fit_sphere(sph).form_error)
    line = random_line(rng, 200)
    assert (gmpc.fit_line(line, method="minimum_zone").form_error
            <= gmpc.fit_line(line).form_error)


def _cap(rng, n, half_deg, radius=25.0):
    ct = rng.uniform(np.cos(np.radians(half_deg)), 1, n)
    st_ = np.sqrt(1 - ct ** 2)
    ph = rng.uniform(0, 2 * np.pi, n)
    u = np.column_stack([st_ * np.cos(ph), st_ * np.sin(ph), ct]) @ rotation3(rng).T
    return u * (radius + 0.005 * rng.uniform(-1, 1, n))[:, None] + [-1000, 500, 1000]


def test_half_bore_zone_and_circumscribed_but_no_inscribed():
    pts = sector_cylinder(np.random.default_rng(5), 400, arc_deg=180)
    mz = gmpc.fit_cylinder(pts, method="minimum_zone")
    assert mz.certified and mz.form_error <= gmpc.fit_cylinder(pts).form_error
    assert abs(mz.radius - 10) < 0.01
    mcc = gmpc.fit_cylinder(pts, method="minimum_circumscribed")
    assert any("chord" in note for note in mcc.notes)
    with pytest.raises(DegenerateGeometryError, match="do not bound an inscribed cylinder"):
        gmpc.fit_cylinder(pts, method="maximum_inscribed")


def test_short_cylinder():
    pts = sector_cylinder(np.random.default_rng(6), 400, length=4.0)
    for m in CYL:
        fit = gmpc.fit_cylinder(pts, method=m)
        assert fit.certified, (m, fit.notes)
        assert abs(fit.radius - 10) < 0.011


@pytest.mark.parametrize("half_deg", [30, 60, 90])
def test_caps_down_to_thirty_degrees(half_deg):
    pts = _cap(np.random.default_rng(half_deg), 600, half_deg)
    fit = gmpc.fit_sphere(pts, method="minimum_zone")
    assert fit.certified, fit.notes
    assert fit.form_error <= gmpc.fit_sphere(pts).form_error
    assert abs(fit.radius - 25) < 0.01


@pytest.mark.parametrize("half_deg", [30, 80, 92])
def test_cap_too_small_for_an_inscribed_sphere(half_deg):
    pts = _cap(np.random.default_rng(half_deg), 600, half_deg)
    with pytest.raises(DegenerateGeometryError, match=r"cap of \d+\.\d degrees half-angle"):
        gmpc.fit_sphere(pts, method="maximum_inscribed")


def test_inscribed_sphere_of_more_than_a_hemisphere():
    fit = gmpc.fit_sphere(_cap(np.random.default_rng(1), 800, 120), method="maximum_inscribed")
    assert fit.certified and abs(fit.radius - 24.995) < 0.005


def test_points_in_one_plane_are_not_a_cylinder():
    phi = np.linspace(0, 2 * np.pi, 40, endpoint=False)
    ring = np.column_stack([10 * np.cos(phi), 10 * np.sin(phi), np.zeros(40)])
    for m in CYL:
        with pytest.raises(DegenerateGeometryError, match="points lie in one plane"):
            gmpc.fit_cylinder(ring, method=m)


def test_bad_max_offset_and_algorithm():
    pts, _, _ = constructed_cylinder(np.random.default_rng(0), "mz", n=60)
    with pytest.raises(InvalidInputError, match=re.escape("max_offset must be")):
        gmpc.fit_cylinder(pts, method="minimum_zone", max_offset=-1)
    with pytest.raises(InvalidInputError, match=re.escape("max_offset must be")):
        gmpc.fit_cylinder(pts, method="minimum_zone", max_offset="wide")
    with pytest.raises(InvalidInputError, match=re.escape("applies to straightness in a "
                                                          "plane")):
        gmpc.fit_line(pts, method="minimum_zone", algorithm="hull")
    with pytest.raises(InvalidInputError, match="at least 6 points"):
        gmpc.fit_cylinder(pts[:5], method="maximum_inscribed")


def test_a_tight_region_is_reported():
    pts, _, _ = constructed_cylinder(np.random.default_rng(0), "mz", n=60)
    ls = gmpc.fit_cylinder(pts)
    mz = gmpc.fit_cylinder(pts, method="minimum_zone")
    far = np.linalg.norm(np.cross(mz.point - ls.point, ls.axis))
    with pytest.raises(DegenerateGeometryError, match="max_offset"):
        gmpc.fit_cylinder(pts, method="minimum_zone", max_offset=far / 100)


def test_collinear_points_give_a_zero_zone_in_space():
    t = np.linspace(0, 10, 7)
    fit = gmpc.fit_line(np.column_stack([t, 2 * t, -t]) + 1000, method="minimum_zone")
    assert fit.form_error <= 1e-9 and fit.certified and fit.notes


def test_results_serialise():
    fit = BASE[("cylinder", "minimum_zone")]
    d = fit.to_dict()
    assert d["method"] == "minimum_zone" and d["notes"] and len(d["contacts"]) == 6
    assert "CylinderFit(" in repr(fit)


def test_a_sparse_short_set_has_a_smaller_enclosing_cylinder_far_outside_the_region():
    # Four rings of five points (radius 10, 10 long, random angles): the circumscribed
    # cylinder about the rings' own axis is certified in the region, while an axis
    # tilted by 81 degrees (found by a 300-start Nelder-Mead search, refined here from
    # its end point) encloses every point in a cylinder 1 % thinner. Hence the region.
    from scipy.optimize import minimize

    rng = np.random.default_rng(11)
    length = rng.choice([10.0, 20.0, 40.0])
    pts = np.vstack([np.column_stack([10 * np.cos(p), 10 * np.sin(p),
                                      np.full(5, length * k / 3)])
                     for k in range(4) for p in [rng.uniform(0, 2 * np.pi, 5)]])
    fit = gmpc.fit_cylinder(pts, method="minimum_circumscribed")
    assert fit.certified and abs(fit.radius - 10.0) <= 1e-12 * 10

    def enclosing(v):
        d = np.array([v[2], v[3], 1.0])
        return np.linalg.norm(np.cross(pts - [v[0], v[1], 0.0], d / np.linalg.norm(d)),
                              axis=1).max()

    far = minimize(enclosing, [41.08, -1.177, -6.257, 0.1802], method="Nelder-Mead",
                   options={"xatol": 1e-10, "fatol": 1e-12, "maxfev": 4000})
    tilt = np.degrees(np.arctan(np.hypot(far.x[2], far.x[3])))
    assert far.fun <= 0.99 * fit.radius and tilt > 80
    with pytest.raises(DegenerateGeometryError, match="max_offset=20"):
        gmpc.fit_cylinder(pts, method="minimum_circumscribed", max_offset=20)


def test_what_is_not_proved_is_said():
    # A round blob is no line: its axis direction is not bounded by its length.
    blob = np.random.default_rng(1).normal(size=(50, 3))
    fit = gmpc.fit_line(blob, method="minimum_zone")
    assert not fit.certified
    assert fit.notes[0].startswith("locally optimal: the points are not long enough")
    # Sparse cylinders of 8 points: some results are proved, some only local; each
    # uncertified one says which it is, and every certified one says "global".
    said = {True: 0, False: 0}
    for seed in range(10):
        pts = sector_cylinder(np.random.default_rng(seed), 8, form=0.01)
        for m in CYL:
            try:
                fit = gmpc.fit_cylinder(pts, method=m)
            except DegenerateGeometryError as exc:
                assert "max_offset" in str(exc)
                continue
            said[fit.certified] += 1
            if fit.certified:
                assert fit.notes[0].startswith("global in the feasible region")
            else:
                assert fit.notes[0].startswith(("locally optimal", "not proved optimal"))
    assert said[False] >= 1 and said[True] >= 10, said
