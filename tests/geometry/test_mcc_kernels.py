"""The fused minimum circumscribed circle and sphere kernels against independent routes.

The compiled lane (`_mcc_kernels`: a planar Welzl on a working set seeded by spread
rows, a vectorised distance pass, the profile pass on the squared distances it leaves)
is checked figure by figure against routes that share none of it:

* the radius against `_ball_kernels.enclose` (the general-dimension Welzl, seeded by
  the extreme points, keeping its violators in a streaming top-48) and, for small sets,
  against the enumeration of every circle through 2 or 3 points;
* deviations, RMS and inner radius against numpy on the returned centre;
* arc coverage against the sort-based `_numerics.arc_coverage`;
* the short-arc note against numpy's algebraic (Kasa) circle and that sort.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

import gmpc
from gmpc.geometry import _ball_kernels, _circumscribed, _mcc_kernels
from gmpc.geometry._circle_common import kasa_start
from gmpc.geometry._numerics import arc_coverage

KINDS = ["disc", "ring", "sorted ring", "arc", "clusters", "grid ties", "duplicates",
         "outlier", "tiny far away"]


def _points(kind: str, rng: np.random.Generator) -> np.ndarray:
    n = int(rng.integers(3, 3000))
    th = rng.uniform(0, 2 * math.pi, n)
    ring = 40 + 0.004 * np.cos(3 * th) + 0.001 * rng.normal(size=n)
    if kind == "disc":
        return rng.uniform(-1, 1, (n, 2)) * rng.uniform(0.1, 100)
    if kind in ("ring", "sorted ring"):
        if kind == "sorted ring":
            th = np.sort(th)
        return np.column_stack([120 + ring * np.cos(th), -35 + ring * np.sin(th)])
    if kind == "arc":
        span = rng.uniform(0.2, 6.2)
        t = np.sort(rng.uniform(0, span, n))
        r = 30 + 0.002 * rng.normal(size=n)
        return np.column_stack([r * np.cos(t), r * np.sin(t)])
    if kind == "clusters":
        centres = rng.uniform(-50, 50, (int(rng.integers(2, 6)), 2))
        return centres[rng.integers(0, len(centres), n)] + rng.normal(size=(n, 2))
    if kind == "grid ties":  # many points exactly on the circle: ties everywhere
        g = np.array([(x, y) for x in range(-5, 6) for y in range(-5, 6)
                      if x * x + y * y <= 25], float)
        return g[rng.permutation(len(g))]
    if kind == "duplicates":
        base = rng.normal(size=(max(3, n // 10), 2))
        return base[rng.integers(0, len(base), n)]
    if kind == "outlier":
        p = np.column_stack([ring * np.cos(th), ring * np.sin(th)])
        p[int(rng.integers(0, n))] *= 3.0
        return p
    return 1e6 + 1e-6 * rng.normal(size=(n, 2))  # tiny far away


def _kasa_coverage(p: np.ndarray) -> float:
    c = kasa_start(p - p[0]) + p[0]
    return arc_coverage(np.arctan2(p[:, 1] - c[1], p[:, 0] - c[0]))


def _enumerated_radius(p: np.ndarray) -> float:
    best = math.inf
    for size in (2, 3):
        for idx in itertools.combinations(range(len(p)), size):
            q = p[list(idx)]
            if size == 2:
                c = q.mean(axis=0)
            else:
                a = q[1:] - q[0]
                g = a @ a.T
                if abs(np.linalg.det(g)) <= 1e-12 * np.trace(g) ** 2:
                    continue
                c = q[0] + np.linalg.solve(2 * g, np.einsum("ij,ij->i", a, a)) @ a
            r = float(np.linalg.norm(q[0] - c))
            if r < best and np.all(np.linalg.norm(p - c, axis=1) <= r * (1 + 1e-12)):
                best = r
    return best


@pytest.mark.parametrize("kind", KINDS)
def test_compiled_circle_matches_independent_routes(kind):
    rng = np.random.default_rng(KINDS.index(kind) + 700)
    for _ in range(25):
        p = np.ascontiguousarray(_points(kind, rng))
        fit = gmpc.fit_circle(p, method="minimum_circumscribed")
        assert fit.algorithm == _circumscribed._ALGORITHM and fit.normal is None
        spread = float(np.abs(p - p[0]).max())
        c, r, _, _ = _ball_kernels.enclose(p, p.mean(axis=0), -1e-15, 200)
        assert abs(fit.radius - r) <= 1e-13 * spread
        # Distances from the centre as rounded in input coordinates: one ulp of the
        # coordinates more (1e-10 at 1e6, against a 1e-6 feature there).
        spread += 1e13 * 4 * np.finfo(float).eps * float(np.abs(p).max())
        if len(p) <= 12:
            assert fit.radius == pytest.approx(_enumerated_radius(p), rel=1e-12)
        dist = np.linalg.norm(p - fit.center, axis=1)
        assert dist.max() <= fit.radius + 1e-13 * spread
        assert np.allclose(fit.deviations, dist - fit.radius, rtol=0, atol=1e-13 * spread)
        assert fit.inner_radius == pytest.approx(dist.min(), abs=1e-13 * spread)
        assert fit.rms == pytest.approx(math.sqrt(np.mean((dist - dist.max()) ** 2)),
                                        rel=1e-12, abs=1e-13 * spread)
        cover = arc_coverage(np.arctan2(p[:, 1] - fit.center[1], p[:, 0] - fit.center[0]))
        if kind != "tiny far away":  # there the rounded centre turns angles by 1e-4
            assert fit.arc_coverage == pytest.approx(cover, abs=1e-12)
        assert fit.certified and fit.iterations >= 1
        assert 2 <= len(fit.contacts) <= 3
        for contact in fit.contacts:
            assert contact.role == "outer"
            assert contact.deviation == fit.deviations[contact.index]
            assert abs(contact.deviation) <= 1e-13 * spread
        kasa = _kasa_coverage(p)
        if abs(kasa - math.pi) > 1e-9:
            assert any("span only" in note for note in fit.notes) == (kasa < math.pi)


@pytest.mark.parametrize("kind", ["ball", "shell", "cap", "clusters"])
def test_compiled_sphere_matches_independent_routes(kind):
    rng = np.random.default_rng(["ball", "shell", "cap", "clusters"].index(kind) + 800)
    for _ in range(20):
        n = int(rng.integers(5, 3000))
        p = rng.normal(size=(n, 3))
        if kind in ("shell", "cap"):
            p = 12.7 * p / np.linalg.norm(p, axis=1)[:, None] + 1e-3 * rng.normal(size=(n, 3))
            if kind == "cap":
                p = p[p[:, 2] > rng.uniform(-10, 10)]
                if len(p) < 5:
                    continue
        elif kind == "clusters":
            centres = rng.uniform(-20, 20, (4, 3))
            p = centres[rng.integers(0, 4, n)] + 0.1 * p
        p = np.ascontiguousarray(p + rng.uniform(-100, 100, 3))
        fit = gmpc.fit_sphere(p, method="minimum_circumscribed")
        spread = float(np.abs(p - p[0]).max())
        c, r, _, _ = _ball_kernels.enclose(p, p.mean(axis=0), -1e-15, 200)
        assert abs(fit.radius - r) <= 1e-13 * spread
        dist = np.linalg.norm(p - fit.center, axis=1)
        assert dist.max() <= fit.radius + 1e-13 * spread
        assert np.allclose(fit.deviations, dist - fit.radius, rtol=0, atol=1e-13 * spread)
        assert fit.rms == pytest.approx(math.sqrt(np.mean((dist - dist.max()) ** 2)),
                                        rel=1e-12, abs=1e-13 * spread)
        assert fit.certified and 2 <= len(fit.contacts) <= 4
        for contact in fit.contacts:
            assert contact.deviation == fit.deviations[contact.index]


def test_farthest_keeps_only_far_violators():
    rng = np.random.default_rng(5)
    for _ in range(200):
        n = int(rng.integers(1, 2000))
        d2 = rng.uniform(0, 10, n) ** rng.uniform(0.2, 5)
        lim = float(np.quantile(d2, rng.uniform(0, 0.99)))
        vidx = np.flatnonzero(d2 > lim).astype(np.int64)
        if vidx.size == 0:
            continue
        before = set(vidx.tolist())
        kept = _mcc_kernels._farthest(d2, vidx, vidx.size, lim, 48)
        assert 1 <= kept <= 48
        chosen = set(vidx[:kept].tolist())
        assert chosen <= before and len(chosen) == kept
        dropped = before - chosen
        if dropped:  # the kept ones are the far ones: none dropped lies beyond them
            assert min(d2[list(chosen)]) >= max(d2[list(dropped)])


def test_quadrant_test_visits_every_point():
    from gmpc.geometry import _arc_kernels

    rng = np.random.default_rng(6)
    for n in (1, 5, 63, 64, 65, 1000):
        for span in (1.0, 3.0, 4.8, 6.2):
            t = np.sort(rng.uniform(0, span, n))
            x, y = np.cos(t), np.sin(t)
            seen = {(bool(a > 0), bool(b > 0)) for a, b in zip(x, y, strict=True)
                    if a != 0 and b != 0}
            assert _arc_kernels.quadrants_occupied(x, y, 0.0, 0.0) == (len(seen) == 4)


def test_head_layouts_agree():
    assert _circumscribed._CIRCLE_HEAD == _mcc_kernels.CIRCLE_HEAD
    assert _circumscribed._SPHERE_HEAD == _mcc_kernels.SPHERE_HEAD



def test_circle_through_a_thin_triangle_is_accurate():
    # A far outlier and two near neighbours across the circle (the case that once
    # left two contacts 1e-9 mm inside their own circle at 80 mm): every vertex,
    # in every order, within 1e-13 of the radius.
    from gmpc.geometry import _ball_kernels

    rng = np.random.default_rng(9)
    for _ in range(200):
        far = np.array([-120.0, 0.0]) + rng.normal(size=2)
        a = np.array([40.0, 0.0]) + rng.normal(size=2)
        b = a + 1e-3 * rng.normal(size=2)
        tri = np.array([far, a, b])
        for order in itertools.permutations(range(3)):
            q = tri[list(order)]
            cx, cy, r = _mcc_kernels._circle3(*q[0], *q[1], *q[2])
            assert np.abs(np.linalg.norm(q - [cx, cy], axis=1) - r).max() <= 1e-13 * r
            w = np.ascontiguousarray(q)
            x0, x1, _, rb = _ball_kernels._circumball3(w, 0, 1, 2, 2)
            assert np.abs(np.linalg.norm(q - [x0, x1], axis=1) - rb).max() <= 1e-13 * rb
