"""Minimum-zone roundness is the global optimum, and certified=True means it was proven.

Reference values:

* exhaustive enumeration of every 2+2 centre and every circumcentre of three points
  (`brute_roundness`), on thousands of small random sets of the kinds where a local
  method can stop early (form error of a quarter of the radius or more): noisy partial
  arcs, clusters, large outliers and random discs;
* the six points of Gander, Golub and Strebel, "Least-squares fitting of circles and
  ellipses", BIT 34 (1994) 558-578, whose global minimum zone (found here by the same
  enumeration) is 1.35362, at centre (4.77273, 0.40909), while the zone nearest the
  least-squares centre (4.6, 4.4) is 1.38785;
* constructions with several competing local minima: an ellipse and a two-lobe profile
  with an offset.
"""

from __future__ import annotations

import numpy as np
import pytest

import gmpc
from gmpc.geometry import _tiers

from ._minzone_cases import brute_roundness, rel


@pytest.fixture(autouse=True, params=["never", "always"])
def tier(request):
    """Every test on both tiers of small fits (GMPC_COMPILED=never and always)."""
    saved = _tiers._mode
    _tiers._mode = request.param
    yield request.param
    _tiers._mode = saved


KINDS = ("partial_arc", "clusters", "outliers", "random_disc")
CASES_PER_KIND = 1000


def _hard_case(kind: str, rng: np.random.Generator) -> np.ndarray:
    n = int(rng.integers(5, 13))
    if kind == "partial_arc":
        th = rng.uniform(0, rng.uniform(np.radians(30), 2 * np.pi), n)
        r = 1 + rng.uniform(0.05, 0.5) * rng.normal(size=n)
    elif kind == "clusters":
        m = int(rng.integers(2, 5))
        th = rng.uniform(0, 2 * np.pi, m)[rng.integers(m, size=n)] + 0.2 * rng.normal(size=n)
        r = 1 + 0.1 * rng.normal(size=n)
    elif kind == "outliers":
        th = rng.uniform(0, 2 * np.pi, n)
        r = 1 + 0.01 * rng.normal(size=n)
        j = rng.integers(n, size=int(rng.integers(1, 3)))
        r[j] *= rng.uniform(0.3, 2.0, j.size)
    else:
        th = rng.uniform(0, 2 * np.pi, n)
        r = np.sqrt(rng.uniform(0, 1, n))
    return 10 * np.column_stack([r * np.cos(th), r * np.sin(th)]) + rng.uniform(-50, 50, 2)


@pytest.mark.parametrize("kind", KINDS)
def test_default_is_global_on_hard_random_sets(kind):
    rng = np.random.default_rng(KINDS.index(kind) + 1200)
    worst, uncertified = 0.0, 0
    for _ in range(CASES_PER_KIND):
        pts = _hard_case(kind, rng)
        fit = gmpc.fit_circle(pts, method="minimum_zone")
        best = brute_roundness(pts)
        # Never below the enumeration (which holds the optimum), never above it.
        assert fit.form_error >= best * (1 - 1e-12)
        assert rel(fit.form_error, best) <= 1e-10
        worst = max(worst, rel(fit.form_error, best))
        uncertified += not fit.certified
        if not fit.certified:
            assert any("not proven" in note or "not certified" in note
                       for note in fit.notes)
    assert worst <= 1e-10
    # The search has a budget: a few sets (5 and 7 of 1000 partial arcs and clusters
    # when this was written) keep their exact zone but are left unproven, with a note.
    assert uncertified <= CASES_PER_KIND // 100


GGS = np.array([[1, 7], [2, 6], [5, 8], [7, 7], [9, 5], [3, 7]], dtype=float)


@pytest.mark.parametrize("algorithm", ["exchange", "lp", "voronoi"])
def test_gander_golub_strebel_points(algorithm):
    fit = gmpc.fit_circle(GGS, method="minimum_zone", algorithm=algorithm)
    np.testing.assert_allclose(fit.form_error, brute_roundness(GGS), rtol=1e-12)
    np.testing.assert_allclose(fit.form_error, 1.35362, atol=5e-6)
    np.testing.assert_allclose(fit.center, [4.77273, 0.40909], atol=5e-6)
    assert fit.certified
    assert sorted(c.role for c in fit.contacts) == ["inner", "inner", "outer", "outer"]


def _ellipse(n: int, a: float, b: float, rng: np.random.Generator) -> np.ndarray:
    t = rng.uniform(0, 2 * np.pi, n)
    return np.column_stack([a * np.cos(t), b * np.sin(t)])


@pytest.mark.parametrize("ratio", [1.2, 1.6, 2.5, 4.0])
def test_ellipses(ratio, rng):
    # Eccentric ellipses have competing local minima off the centre; the enumeration
    # over 24 points is the reference.
    pts = _ellipse(24, 10.0 * ratio, 10.0, rng) + [300.0, -40.0]
    fit = gmpc.fit_circle(pts, method="minimum_zone")
    np.testing.assert_allclose(fit.form_error, brute_roundness(pts), rtol=1e-12)
    if ratio <= 2.5:
        assert fit.certified
    else:
        # So elongated that the search may stop at its budget (it did here when this
        # was written): the zone is still exact, and the note says it is unproven.
        assert fit.certified or "not proven" in fit.notes[0]


@pytest.mark.parametrize("offset", [0.0, 0.3, 0.8, 1.5])
def test_two_lobes_with_offset(offset, rng):
    # r = 10 + 2 cos(2 theta) + offset cos(theta): two deep lobes, made unequal by the
    # offset term, give two rival centres along the lobe axis.
    th = np.sort(rng.uniform(0, 2 * np.pi, 28))
    r = 10 + 2 * np.cos(2 * th) + offset * np.cos(th) + 0.01 * rng.normal(size=th.size)
    pts = np.column_stack([r * np.cos(th), r * np.sin(th)])
    fit = gmpc.fit_circle(pts, method="minimum_zone")
    np.testing.assert_allclose(fit.form_error, brute_roundness(pts), rtol=1e-12)
    assert fit.certified


def test_exactly_round_points_with_every_algorithm():
    # Integer points on a circle of radius 25 (Pythagorean triples): zero width.
    pts = np.array([[25, 0], [7, 24], [15, 20], [20, 15], [24, 7], [0, 25], [-7, 24],
                    [-25, 0], [0, -25], [-20, -15]], dtype=float)
    for algorithm in ("exchange", "lp", "voronoi"):
        fit = gmpc.fit_circle(pts, method="minimum_zone", algorithm=algorithm)
        assert fit.form_error <= 1e-13
        np.testing.assert_allclose(fit.radius, 25.0, rtol=1e-14)
        assert fit.certified
        assert fit.notes == ("the points are cocircular to rounding: the zone has zero "
                             "width",)


@pytest.mark.parametrize("algorithm", ["exchange", "lp", "voronoi"])
def test_lp_degenerate_inputs_from_the_fuzz(algorithm):
    # Issue 15 section 7: 3 distinct points repeated, a boolean array.
    three = np.repeat(np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]), 10, axis=0)
    fit = gmpc.fit_circle(three, method="minimum_zone", algorithm=algorithm)
    assert fit.form_error <= 1e-15
    boolean = np.array([[True, False], [False, True], [True, True], [False, False]])
    fit = gmpc.fit_circle(boolean, method="minimum_zone", algorithm=algorithm)
    np.testing.assert_allclose(fit.radius, np.sqrt(0.5), rtol=1e-14)
    assert fit.form_error <= 1e-15
