"""Maximum inscribed circle against exhaustive enumeration on thousands of small sets.

Reference: brute_mic_closed (_minzone_cases), which tries the circumcentre of every
three points inside the hull and every point of a hull edge where the clearance can
peak (its ends and its crossings with the bisector of every pair of points), and takes
the largest clearance. It shares no code with gmpc's MIC.

gmpc proves the MIC by one of two routes (see gmpc/geometry/_inscribed.py): inside a
disc holding the points, without the hull, when the circle is centred inside the
region; otherwise over the hull itself. Both are checked here, and against each other.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import gmpc
from gmpc.errors import DegenerateGeometryError
from gmpc.geometry import _inscribed
from gmpc.geometry._circle_common import Plane, kasa_start

from .._support import loads_numba
from ._minzone_cases import brute_mic_closed, rel, ring


def _noisy(rng, n):
    return ring(rng, n, noise=rng.uniform(0.001, 0.5), amp=rng.uniform(0.0, 0.5))


def _arc(rng, n):
    arc = math.radians(rng.uniform(180.0, 360.0))
    return ring(rng, n, noise=rng.uniform(0.0, 0.2), amp=rng.uniform(0.0, 0.2), arc=arc)


def _clusters(rng, n):
    seeds = ring(rng, int(rng.integers(3, 7)), noise=0.3, amp=0.0)
    spread = rng.uniform(0.05, 1.5)
    return seeds[rng.integers(0, seeds.shape[0], n)] + rng.normal(scale=spread, size=(n, 2))


def _outliers(rng, n):
    pts = ring(rng, n, noise=0.01, amp=0.05)
    k = int(rng.integers(1, 4))
    pts[:k] *= rng.uniform(0.3, 1.8, (k, 1))
    return pts


def _disc(rng, n):
    r, t = 10.0 * np.sqrt(rng.uniform(size=n)), rng.uniform(0.0, 2.0 * np.pi, n)
    return np.column_stack([r * np.cos(t), r * np.sin(t)])


KINDS = {"noisy circles": _noisy, "partial arcs 180-360 deg": _arc, "clusters": _clusters,
         "outliers": _outliers, "random discs": _disc}


@pytest.mark.parametrize("kind", KINDS)
def test_mic_matches_enumeration_on_random_sets(kind):
    rng = np.random.default_rng(1200 + list(KINDS).index(kind))
    make = KINDS[kind]
    solved = routes = 0
    for _ in range(400):
        pts = make(rng, int(rng.integers(5, 26))) + rng.uniform(-50.0, 50.0, 2)
        try:
            fit = gmpc.fit_circle(pts, method="maximum_inscribed")
        except DegenerateGeometryError as exc:
            # Only where the profile does not enclose the centre of its circle.
            assert "do not bound an inscribed circle" in str(exc)
            continue
        solved += 1
        routes += fit.algorithm.startswith("largest empty circle in a disc")
        assert rel(fit.radius, brute_mic_closed(pts)) <= 1e-12, kind
        assert fit.certified
        d = np.linalg.norm(pts - fit.center, axis=1)
        assert d.min() >= fit.radius * (1 - 1e-12)
        assert {c.index for c in fit.contacts} >= {int(np.argmin(d))}
    # Most sets are settled, and the hull-free route takes a share of them.
    assert solved >= 200, solved
    assert routes >= 5, routes


def _both_routes(pts):
    plane = Plane(pts)
    start = kasa_start(plane.q)
    fast = _inscribed._mic_interior(plane.q, plane.tol, start)
    if fast is None:
        return plane, None, None
    # Where the hull-free route answers, the hull route must give the same circle.
    return plane, fast, _inscribed._mic_in_hull(plane.q, plane.tol, start)


@pytest.mark.parametrize("n", [8, 40, 200, 3000])
def test_the_two_routes_agree(n):
    rng = np.random.default_rng(1300 + n)
    agreed = 0
    for _ in range(40):
        pts = ring(rng, n, noise=rng.uniform(0.001, 0.05), amp=rng.uniform(0.0, 0.1),
                   spread=True)
        plane, fast, full = _both_routes(pts)
        if fast is None:
            continue
        agreed += 1
        scale = plane.scale
        c_fast, c_full = fast[0], full[0]
        assert np.abs(c_fast - c_full).max() * scale <= 1e-12 * 10.0
        assert rel(fast[1].min(), full[1].min()) <= 1e-14
        assert set(fast[2].tolist()) == set(full[2].tolist())
        assert full[4] and not full[5]  # the hull route: certified, no boundary note
    assert agreed >= 30, agreed


def test_the_hull_free_route_declines_a_centre_on_a_chord():
    # A 186-degree arc whose largest empty circle sits on the chord across the gap
    # (found in test_mic_centred_on_the_chord_of_a_gap): only the hull route may answer.
    for seed in range(40):
        pts = ring(np.random.default_rng(900 + seed), 50, noise=0.02, amp=0.0,
                   arc=np.radians(186))
        try:
            fit = gmpc.fit_circle(pts, method="maximum_inscribed")
        except DegenerateGeometryError:
            continue
        if any("chord" in note for note in fit.notes):
            plane = Plane(pts)
            assert _inscribed._mic_interior(plane.q, plane.tol, kasa_start(plane.q)) is None
            assert fit.algorithm.startswith("largest empty circle in the hull")
            return
    pytest.fail("no noisy arc of 186 degrees had its inscribed circle on the chord")


def test_a_lobed_bore_takes_the_hull_free_route():
    rng = np.random.default_rng(1400)
    th = rng.uniform(0.0, 2.0 * np.pi, 20_000)
    r = 40.0 + 0.004 * np.cos(3 * th) + 0.001 * rng.normal(size=th.size)
    pts = np.column_stack([r * np.cos(th), r * np.sin(th)])
    fit = gmpc.fit_circle(pts, method="maximum_inscribed")
    assert fit.algorithm.startswith("largest empty circle in a disc")
    assert fit.certified
    # Every point is at least the radius from the centre, and the contacts surround it.
    d = np.linalg.norm(pts - fit.center, axis=1)
    assert d.min() >= fit.radius * (1 - 1e-15)
    ang = np.sort([math.atan2(*(pts[c.index] - fit.center)[::-1]) for c in fit.contacts])
    assert np.diff(np.append(ang, ang[0] + 2 * np.pi)).max() < np.pi


def test_small_mic_does_not_load_the_compiler():
    # The compiled distance pass starts above _numerics.COMPILED_FROM (4096) points.
    assert not loads_numba(
        "import numpy as np, gmpc\n"
        "t = np.random.default_rng(0).uniform(0, 6.28, 4096)\n"
        "for n in (8, 500, 4096):\n"
        "    p = np.column_stack([np.cos(t[:n]), np.sin(t[:n])])\n"
        "    gmpc.fit_circle(p, method='maximum_inscribed')\n"
        "a = np.column_stack([np.cos(0.75 * t[:300]), np.sin(0.75 * t[:300])])\n"
        "gmpc.fit_circle(a, method='maximum_inscribed')")


@pytest.mark.parametrize("arc_deg,n", [(190, 10_000), (270, 60_000), (360, 20_000),
                                       (120, 8_000)])
def test_compiled_hull_prefilter_matches_numpy_and_keeps_the_hull(arc_deg, n, monkeypatch):
    from scipy.spatial import ConvexHull

    rng = np.random.default_rng(1500 + arc_deg)
    pts = ring(rng, n, noise=0.02, amp=0.05, arc=math.radians(arc_deg))
    plane = Plane(pts)
    start = kasa_start(plane.q)
    compiled = _inscribed._hull_candidates(plane.q, start)
    monkeypatch.setattr(_inscribed, "COMPILED_FROM", 10**9)
    np.testing.assert_array_equal(compiled, _inscribed._hull_candidates(plane.q, start))
    assert set(ConvexHull(plane.q).vertices.tolist()) <= set(compiled.tolist())
    if arc_deg >= 190:  # the filter applies (no gap of a half-turn) and discards most
        assert compiled.size < n // 10
