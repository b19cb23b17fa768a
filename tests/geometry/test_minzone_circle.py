"""Minimum-zone roundness, maximum inscribed and minimum circumscribed circles and spheres.

Reference values: constructions with a known optimum (domain notes §6: two outer and
two inner contacts alternating in angle with every other point strictly inside; three
contacts on a circle around the centre for MIC and MCC), and brute-force enumeration of
every candidate centre on small sets (_minzone_cases). NIST's 2-D circle sets serve
for the order relations and cross-checks between algorithms.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import gmpc
from gmpc.errors import DegenerateGeometryError, InvalidInputError

from ._minzone_cases import (
    brute_mcc,
    brute_mic,
    brute_mic_closed,
    brute_roundness,
    nist_circles,
    rel,
    ring,
    rotation2,
    rotation3,
    roundness_known,
)

MZ_ALGORITHMS = ("exchange", "voronoi", "lp")


# --- minimum zone --------------------------------------------------------------------

@pytest.mark.parametrize("algorithm", MZ_ALGORITHMS)
def test_constructed_alternating_contacts(rng, algorithm):
    local, w, roles = roundness_known(rng)
    pts = local @ rotation2(1.1).T + [25.0, -3.0]
    fit = gmpc.fit_circle(pts, method="minimum_zone", algorithm=algorithm)
    assert rel(fit.form_error, w) <= 1e-12
    np.testing.assert_allclose(fit.center, [25.0, -3.0], rtol=0, atol=1e-12)
    assert rel(fit.outer_radius, 10.0) <= 1e-13
    assert fit.certified
    assert {c.index: c.role for c in fit.contacts} == roles


@pytest.mark.parametrize("n", [4, 7, 12, 25])
@pytest.mark.parametrize("seed", range(4))
def test_matches_exhaustive_enumeration(n, seed):
    rng = np.random.default_rng(200 + seed)
    pts = ring(rng, n, noise=0.05, amp=0.1) + [3.0, 4.0]
    ref = brute_roundness(pts)
    for algorithm in MZ_ALGORITHMS:
        fit = gmpc.fit_circle(pts, method="minimum_zone", algorithm=algorithm)
        assert rel(fit.form_error, ref) <= 1e-12, algorithm
        assert fit.certified
        # Optimal for R - r is always 2 outer + 2 inner (see docs/form-evaluation.md).
        assert sorted(c.role for c in fit.contacts) == ["inner", "inner", "outer", "outer"]


@pytest.mark.parametrize("n", [60, 3000])
def test_algorithms_agree(rng, n):
    pts = ring(rng, n)
    fits = [gmpc.fit_circle(pts, method="minimum_zone", algorithm=a) for a in MZ_ALGORITHMS
            if not (a == "lp" and n > 1000)]
    for fit in fits[1:]:
        assert rel(fit.form_error, fits[0].form_error) <= 1e-12, fit.algorithm
        np.testing.assert_allclose(fit.center, fits[0].center, rtol=0, atol=1e-12)


@pytest.mark.parametrize("name,pts", nist_circles(), ids=lambda v: v if isinstance(v, str)
                         else "")
def test_order_on_nist_sets(name, pts):
    ls = gmpc.fit_circle(pts)
    mz = gmpc.fit_circle(pts, method="minimum_zone")
    mcc = gmpc.fit_circle(pts, method="minimum_circumscribed")
    # A theorem (MZ minimises R - r over centres), up to rounding: with 3 points both
    # form errors are rounding noise of a few 1e-15.
    assert mz.form_error <= ls.form_error + 1e-13 * ls.radius
    if math.degrees(ls.arc_coverage) > 270 or pts.shape[0] == 3:
        assert ls.radius <= mcc.radius * (1 + 1e-15)  # equal for 3 points
    else:
        # Not a theorem: on a half or quarter arc (NIST cir2d03, cir2d15) the
        # circumscribed circle can be smaller than the least-squares one.
        assert name in ("nist_l2_circle2d_cir2d03", "nist_l2_circle2d_cir2d15")
    if pts.shape[0] >= 4:
        vor = gmpc.fit_circle(pts, method="minimum_zone", algorithm="voronoi")
        assert rel(vor.form_error, mz.form_error) <= 1e-12
    try:
        mic = gmpc.fit_circle(pts, method="maximum_inscribed")
    except DegenerateGeometryError as exc:
        # Only sets whose arc cannot bound an inscribed circle may refuse.
        assert math.degrees(ls.arc_coverage) < 200, name
        assert "do not bound an inscribed circle" in str(exc)
    else:
        assert mic.radius <= ls.radius * (1 + 1e-15)  # equal for 3 points


@pytest.mark.parametrize("seed", range(5))
def test_order_on_random_rings(seed):
    rng = np.random.default_rng(300 + seed)
    pts = ring(rng, 200, amp=0.05 * (seed + 1))
    ls = gmpc.fit_circle(pts)
    mz = gmpc.fit_circle(pts, method="minimum_zone")
    mic = gmpc.fit_circle(pts, method="maximum_inscribed")
    mcc = gmpc.fit_circle(pts, method="minimum_circumscribed")
    assert mz.form_error <= ls.form_error
    assert mic.radius <= ls.radius <= mcc.radius
    assert mic.certified and mcc.certified and mz.certified


def test_rigid_motion(rng):
    pts = ring(rng, 500)
    base = {m: gmpc.fit_circle(pts, method=m) for m in
            ("minimum_zone", "maximum_inscribed", "minimum_circumscribed")}
    rot = rotation2(2.3)
    shift = np.array([-40.0, 17.0])
    for m, b in base.items():
        fit = gmpc.fit_circle(pts @ rot.T + shift, method=m)
        assert rel(fit.form_error, b.form_error) <= 1e-12, m
        assert rel(fit.radius, b.radius) <= 1e-12, m
        np.testing.assert_allclose(fit.center, rot @ b.center + shift, rtol=0, atol=1e-11)


def test_three_d_circle_reports_the_plane(rng):
    pts2 = ring(rng, 100)
    rot = rotation3(rng)
    pts = np.column_stack([pts2, np.zeros(100)]) @ rot.T + [1.0, 2.0, 3.0]
    flat = gmpc.fit_circle(pts2, method="minimum_zone")
    fit = gmpc.fit_circle(pts, method="minimum_zone")
    assert rel(fit.form_error, flat.form_error) <= 1e-12
    assert min(np.abs(fit.normal - rot[:, 2]).max(), np.abs(fit.normal + rot[:, 2]).max()) \
        <= 1e-12
    np.testing.assert_allclose(fit.center, rot @ np.append(flat.center, 0) + [1, 2, 3],
                               rtol=0, atol=1e-11)


def test_short_arc_minimum_zone_is_certified(rng):
    pts = ring(rng, 80, arc=math.radians(60))
    fit = gmpc.fit_circle(pts, method="minimum_zone")
    vor = gmpc.fit_circle(pts, method="minimum_zone", algorithm="voronoi")
    assert fit.certified
    assert rel(fit.form_error, vor.form_error) <= 1e-12


@pytest.mark.parametrize("seed", range(4))
def test_very_short_flat_arc(seed):
    # 11 degrees of arc with noise of a third of the sagitta: nearly a line, where the
    # reference sets are nearly degenerate.
    rng = np.random.default_rng(700 + seed)
    pts = ring(rng, 300, noise=0.02, arc=0.2) + rng.normal(size=2) * 100
    fit = gmpc.fit_circle(pts, method="minimum_zone")
    vor = gmpc.fit_circle(pts, method="minimum_zone", algorithm="voronoi")
    assert rel(fit.form_error, vor.form_error) <= 1e-12
    # certified=True needs the global proof; on a nearly straight arc the search may
    # stop at its budget, and then the result must say so.
    assert fit.certified or any("global optimality was not proven" in note
                                for note in fit.notes)


def test_voronoi_when_the_hull_is_a_triangle(rng):
    # Three hull vertices: the farthest-point diagram is their circumcentre.
    inner = ring(rng, 12, radius=2.0, noise=0.05)
    pts = np.vstack([[[10.0, 0.0], [-5.0, 8.66], [-5.0, -8.66]], inner])
    vor = gmpc.fit_circle(pts, method="minimum_zone", algorithm="voronoi")
    assert rel(vor.form_error, brute_roundness(pts)) <= 1e-12
    assert rel(vor.form_error, gmpc.fit_circle(pts, method="minimum_zone").form_error) \
        <= 1e-12


def test_three_points_have_zero_roundness():
    fit = gmpc.fit_circle([[1, 0], [0, 1], [-1, 0]], method="minimum_zone")
    assert fit.form_error <= 1e-15
    assert "fewer than 4 points" in fit.notes[0]
    assert rel(fit.radius, 1.0) <= 1e-15


def test_cocircular_points():
    th = np.linspace(0, 2 * np.pi, 13)[:-1]
    pts = np.column_stack([5 * np.cos(th), 5 * np.sin(th)])
    for method in ("minimum_zone", "maximum_inscribed", "minimum_circumscribed"):
        fit = gmpc.fit_circle(pts, method=method)
        assert fit.form_error <= 1e-14, method
        assert rel(fit.radius, 5.0) <= 1e-14, method
    assert "cocircular" in gmpc.fit_circle(pts, method="minimum_zone").notes[0]


def test_collinear_points_are_rejected():
    t = np.linspace(0, 1, 8)
    for method in ("minimum_zone", "maximum_inscribed", "minimum_circumscribed"):
        with pytest.raises(DegenerateGeometryError, match="collinear"):
            gmpc.fit_circle(np.column_stack([t, t]), method=method)


def test_too_few_points():
    with pytest.raises(InvalidInputError, match="at least 3 points"):
        gmpc.fit_circle([[0, 0], [1, 1]], method="minimum_zone")


def test_duplicates_change_nothing(rng):
    pts = ring(rng, 50)
    both = np.vstack([pts, pts[::-1]])
    for method in ("minimum_zone", "maximum_inscribed", "minimum_circumscribed"):
        a = gmpc.fit_circle(pts, method=method)
        b = gmpc.fit_circle(both, method=method)
        assert rel(a.form_error, b.form_error) <= 1e-12, method
        assert rel(a.radius, b.radius) <= 1e-12, method


def test_every_point_on_the_zone_boundary():
    # 16 points alternating exactly between radii 10 and 9.9.
    th = np.arange(16) * np.pi / 8
    r = np.where(np.arange(16) % 2 == 0, 10.0, 9.9)
    pts = np.column_stack([r * np.cos(th), r * np.sin(th)])
    for algorithm in MZ_ALGORITHMS:
        fit = gmpc.fit_circle(pts, method="minimum_zone", algorithm=algorithm)
        assert rel(fit.form_error, 0.1) <= 1e-12, algorithm
        assert fit.certified


# --- inscribed and circumscribed -----------------------------------------------------

def test_constructed_mcc_and_mic(rng):
    th = rng.uniform(0, 2 * np.pi, 60)
    r = rng.uniform(8.0, 9.5, 60)
    th[:3] = np.radians([20.0, 140.0, 260.0])
    r[:3] = 10.0
    pts = np.column_stack([r * np.cos(th), r * np.sin(th)]) + [4.0, 4.0]
    mcc = gmpc.fit_circle(pts, method="minimum_circumscribed")
    assert rel(mcc.radius, 10.0) <= 1e-13
    np.testing.assert_allclose(mcc.center, [4.0, 4.0], rtol=0, atol=1e-12)
    assert sorted(c.index for c in mcc.contacts) == [0, 1, 2]
    assert mcc.certified and all(c.role == "outer" for c in mcc.contacts)

    r2 = rng.uniform(10.5, 12.0, 60)
    r2[:3] = 10.0
    pts = np.column_stack([r2 * np.cos(th), r2 * np.sin(th)])
    mic = gmpc.fit_circle(pts, method="maximum_inscribed")
    assert rel(mic.radius, 10.0) <= 1e-13
    np.testing.assert_allclose(mic.center, [0.0, 0.0], rtol=0, atol=1e-12)
    assert sorted(c.index for c in mic.contacts) == [0, 1, 2]
    assert mic.certified and all(c.role == "inner" for c in mic.contacts)
    assert abs(mic.form_error - (mic.outer_radius - mic.inner_radius)) == 0.0


@pytest.mark.parametrize("n", [5, 12, 25])
@pytest.mark.parametrize("seed", range(4))
def test_mcc_mic_match_enumeration(n, seed):
    rng = np.random.default_rng(400 + seed)
    pts = ring(rng, n, noise=0.1, amp=0.2, spread=True) - [7.0, 2.0]
    mcc = gmpc.fit_circle(pts, method="minimum_circumscribed")
    assert rel(mcc.radius, brute_mcc(pts)) <= 1e-12
    assert mcc.certified
    mic = gmpc.fit_circle(pts, method="maximum_inscribed")
    assert rel(mic.radius, brute_mic(pts)) <= 1e-12


def test_diametral_mcc():
    pts = [[-1.0, 0.0], [1.0, 0.0], [0.0, 0.5], [0.2, -0.3]]
    fit = gmpc.fit_circle(pts, method="minimum_circumscribed")
    assert rel(fit.radius, 1.0) <= 1e-15
    assert sorted(c.index for c in fit.contacts) == [0, 1]
    assert fit.certified


@pytest.mark.parametrize("arc_deg", [45.0, 85.0, 170.0])
def test_mic_on_a_short_arc_is_refused(rng, arc_deg):
    pts = ring(rng, 60, arc=math.radians(arc_deg))
    with pytest.raises(DegenerateGeometryError, match="do not bound an inscribed circle"):
        gmpc.fit_circle(pts, method="maximum_inscribed")


def test_mic_on_a_long_arc_is_accepted(rng):
    pts = ring(rng, 200, arc=math.radians(300))
    fit = gmpc.fit_circle(pts, method="maximum_inscribed")
    assert fit.certified
    assert fit.radius <= gmpc.fit_circle(pts).radius


@pytest.mark.parametrize("arc_deg", [181.0, 200.0, 250.0, 311.0])
def test_mic_on_arcs_over_a_half_turn(arc_deg):
    # Issue 12: arcs from 180 to 311 degrees used to raise. Noise-free points on an arc
    # of more than a half-turn: the inscribed circle is the arc's own circle.
    th = np.radians(np.linspace(0.0, arc_deg, 90))
    pts = 25.0 * np.column_stack([np.cos(th), np.sin(th)]) + [3.0, -8.0]
    fit = gmpc.fit_circle(pts, method="maximum_inscribed")
    assert rel(fit.radius, 25.0) <= 1e-13
    np.testing.assert_allclose(fit.center, [3.0, -8.0], rtol=0, atol=1e-11)
    assert fit.certified and len(fit.contacts) >= 3


def test_mic_boundary_is_a_half_turn():
    # The definition's boundary: an arc under 180 degrees does not enclose its centre.
    for arc_deg, ok in ((179.0, False), (181.0, True)):
        th = np.radians(np.linspace(0.0, arc_deg, 60))
        pts = 10.0 * np.column_stack([np.cos(th), np.sin(th)])
        if ok:
            assert rel(gmpc.fit_circle(pts, method="maximum_inscribed").radius, 10.0) <= 1e-13
        else:
            with pytest.raises(DegenerateGeometryError, match="180 degrees"):
                gmpc.fit_circle(pts, method="maximum_inscribed")


def test_mic_centred_on_the_chord_of_a_gap(rng):
    # A noisy arc just over a half-turn can have its largest empty circle on the chord
    # across the gap; it is returned, proven, with a note saying where it is centred.
    for seed in range(40):
        r2 = np.random.default_rng(900 + seed)
        pts = ring(r2, 50, noise=0.02, amp=0.0, arc=np.radians(186))
        try:
            fit = gmpc.fit_circle(pts, method="maximum_inscribed")
        except DegenerateGeometryError:
            continue
        assert rel(fit.radius, brute_mic_closed(pts)) <= 1e-12
        if any("chord" in note for note in fit.notes):
            assert fit.certified
            return
    pytest.fail("no noisy arc of 186 degrees had its inscribed circle on the chord")


@pytest.mark.parametrize("seed", range(15))
def test_mic_on_noisy_partial_arcs_matches_enumeration(seed):
    rng = np.random.default_rng(950 + seed)
    arc = np.radians(rng.uniform(190, 340))
    pts = ring(rng, 40, noise=0.05, amp=0.1, arc=arc) + rng.uniform(-20, 20, 2)
    fit = gmpc.fit_circle(pts, method="maximum_inscribed")
    assert rel(fit.radius, brute_mic_closed(pts)) <= 1e-12
    assert fit.certified


def test_mic_on_noise_free_circles_is_exact():
    # Issue 12: 1.4e-9 (n = 1e4) to 2.3e-7 (1e5) too small, and 628 s at 1e5.
    for n in (10_000, 30_000, 100_000):
        t = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
        pts = 40.0 * np.column_stack([np.cos(t), np.sin(t)]) + [120.0, -35.0]
        fit = gmpc.fit_circle(pts, method="maximum_inscribed")
        assert rel(fit.radius, 40.0) <= 4e-15
        np.testing.assert_allclose(fit.center, [120.0, -35.0], rtol=0, atol=1e-12)
        assert fit.certified and fit.iterations == 1


def test_mcc_on_a_short_arc_says_so(rng):
    pts = ring(rng, 60, arc=math.radians(80))
    fit = gmpc.fit_circle(pts, method="minimum_circumscribed")
    assert fit.certified
    assert "span only" in fit.notes[0] and "chord" in fit.notes[0]


def test_non_unique_mic_is_reported():
    # The boundary of a 4 x 2 rectangle at unit steps: the empty circles centred at
    # (1.5, 1) and (2.5, 1) both have radius sqrt(1.25), and none is larger.
    pts = np.array([[x, y] for x in range(5) for y in (0, 2)] + [[0, 1], [4, 1]], float)
    fit = gmpc.fit_circle(pts, method="maximum_inscribed")
    assert rel(fit.radius, math.sqrt(1.25)) <= 1e-15
    assert not fit.certified
    assert any("not unique" in note for note in fit.notes)


# --- sphere --------------------------------------------------------------------------

def test_constructed_sphere_mcc(rng):
    u = rng.normal(size=(80, 3))
    u /= np.linalg.norm(u, axis=1)[:, None]
    r = rng.uniform(4.0, 4.8, 80)
    u[:4] = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]]) / math.sqrt(3)
    r[:4] = 5.0
    pts = u * r[:, None] + [1.0, -2.0, 3.0]
    fit = gmpc.fit_sphere(pts, method="minimum_circumscribed")
    assert rel(fit.radius, 5.0) <= 1e-13
    np.testing.assert_allclose(fit.center, [1.0, -2.0, 3.0], rtol=0, atol=1e-12)
    assert sorted(c.index for c in fit.contacts) == [0, 1, 2, 3]
    assert fit.certified
    assert fit.radius >= gmpc.fit_sphere(pts).radius


@pytest.mark.parametrize("seed", range(4))
def test_sphere_mcc_matches_enumeration(seed):
    rng = np.random.default_rng(500 + seed)
    pts = rng.normal(size=(10, 3)) * [3.0, 2.0, 1.0]
    fit = gmpc.fit_sphere(pts, method="minimum_circumscribed")
    assert rel(fit.radius, brute_mcc(pts)) <= 1e-12
    assert fit.certified


def test_sphere_mcc_nist_and_rigid_motion(rng):
    from .._support import DATASETS, load_csv

    _, pts = load_csv(DATASETS / "nist" / "nist_l2_sphere_sph11.csv")
    fit = gmpc.fit_sphere(pts, method="minimum_circumscribed")
    assert fit.radius >= gmpc.fit_sphere(pts).radius
    assert fit.certified
    rot = rotation3(rng)
    moved = gmpc.fit_sphere(pts @ rot.T + 3.0, method="minimum_circumscribed")
    assert rel(moved.radius, fit.radius) <= 1e-12


def test_sphere_mcc_degenerate():
    with pytest.raises(DegenerateGeometryError, match="collinear"):
        gmpc.fit_sphere(np.linspace(0, 1, 5)[:, None] * [1, 1, 1],
                        method="minimum_circumscribed")
    flat = gmpc.fit_sphere([[1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0]],
                           method="minimum_circumscribed")
    assert rel(flat.radius, 1.0) <= 1e-15
    assert "coplanar" in flat.notes[0]
