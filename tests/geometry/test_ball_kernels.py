"""The compiled enclosing-ball and arc-coverage kernels against independent references.

References: exhaustive enumeration of every ball through 2 or 3 points (circles) or 2,
3 or 4 points (spheres), the smallest one holding every point being the minimum
circumscribed ball by definition; and the sort-based largest angular gap
(`gmpc.geometry._numerics.arc_coverage`).
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

import gmpc
from gmpc.errors import DegenerateGeometryError
from gmpc.geometry import _arc_kernels as kernels
from gmpc.geometry._circumscribed import min_ball, smallest_ball
from gmpc.geometry._numerics import arc_coverage


def _ball_through(p: np.ndarray) -> tuple[np.ndarray, float] | None:
    """The ball with every row of p on its boundary, centred in their affine hull."""
    a = p[1:] - p[0]
    g = a @ a.T
    if abs(np.linalg.det(g)) <= 1e-12 * max(1.0, float(np.trace(g))) ** len(a):
        return None
    lam = np.linalg.solve(2.0 * g, np.einsum("ij,ij->i", a, a))
    c = p[0] + lam @ a
    return c, float(np.linalg.norm(c - p[0]))


def _enumerated_radius(p: np.ndarray) -> float:
    best = math.inf
    for size in range(2, p.shape[1] + 2):
        for idx in itertools.combinations(range(p.shape[0]), size):
            ball = _ball_through(p[list(idx)])
            if ball is None:
                continue
            c, r = ball
            if r < best and np.all(np.linalg.norm(p - c, axis=1) <= r * (1 + 1e-12)):
                best = r
    return best


@pytest.mark.parametrize("d", [2, 3])
def test_min_ball_matches_enumeration(d):
    rng = np.random.default_rng(7 + d)
    worst = 0.0
    for trial in range(150 if d == 2 else 60):
        n = int(rng.integers(d + 1, 10 if d == 3 else 14))
        p = rng.normal(size=(n, d)) * rng.uniform(0.1, 10.0, d)
        if trial % 3 == 0:  # points on a sphere: every point is (nearly) a contact
            p = p / np.linalg.norm(p, axis=1)[:, None]
        p = p + rng.uniform(-100, 100, d)
        ref = _enumerated_radius(p)
        q = p - p.mean(axis=0)
        c, r, support, passes = min_ball(q, 1e-13)
        assert passes >= 1
        assert np.all(np.linalg.norm(q - c, axis=1) <= r * (1 + 1e-12))
        worst = max(worst, abs(r - ref) / ref)
        c2, r2, support2 = smallest_ball(p, 1e-12)
        assert abs(r2 - ref) <= 1e-12 * ref
        assert len(support2) >= 2
    assert worst <= 1e-12


def test_fit_mcc_contacts_are_optimal_on_large_sets():
    rng = np.random.default_rng(11)
    for n in (1000, 20_000):
        th = rng.uniform(0, 2 * np.pi, n)
        r = 40 + 0.004 * np.cos(3 * th) + 0.001 * rng.normal(size=n)
        pts = np.column_stack([120 + r * np.cos(th), -35 + r * np.sin(th)])
        fit = gmpc.fit_circle(pts, method="minimum_circumscribed")
        assert fit.certified
        dist = np.linalg.norm(pts - fit.center, axis=1)
        assert dist.max() == pytest.approx(fit.radius, rel=1e-15)
        # The enumerated ball of the contacts and the farthest few points agrees.
        near = np.argsort(-dist)[:12]
        assert fit.radius == pytest.approx(_enumerated_radius(pts[near]), rel=1e-12)
        assert np.allclose(fit.deviations, dist - fit.radius, rtol=0, atol=1e-12)
        ball = rng.normal(size=(n, 3))
        ball = 12.7 * ball / np.linalg.norm(ball, axis=1)[:, None] + [5.0, 6.0, 7.0]
        sf = gmpc.fit_sphere(ball, method="minimum_circumscribed")
        assert sf.certified and not sf.notes
        assert np.linalg.norm(ball - sf.center, axis=1).max() == pytest.approx(
            sf.radius, rel=1e-15)
        assert sf.radius == pytest.approx(12.7, rel=1e-12)


def test_mcc_degenerate_inputs_take_the_careful_path():
    x = np.linspace(0.0, 10.0, 50)
    with pytest.raises(DegenerateGeometryError, match="collinear"):
        gmpc.fit_circle(np.column_stack([x, 2 * x + 1]), method="minimum_circumscribed")
    with pytest.raises(DegenerateGeometryError, match="collinear"):
        gmpc.fit_sphere(np.column_stack([x, 2 * x, -x]), method="minimum_circumscribed")
    th = np.linspace(0, 2 * np.pi, 40, endpoint=False)
    flat = np.column_stack([3 * np.cos(th), 3 * np.sin(th), np.zeros(40)])
    sf = gmpc.fit_sphere(flat, method="minimum_circumscribed")
    assert sf.radius == pytest.approx(3.0, rel=1e-14)
    assert any("coplanar" in note for note in sf.notes)
    # A short arc: the circle is set by the chord, and the fit says so.
    arc = np.column_stack([np.cos(th[:8] / 4), np.sin(th[:8] / 4)])
    fit = gmpc.fit_circle(arc, method="minimum_circumscribed")
    assert any("chord" in note for note in fit.notes)


def _angles(p, c):
    d = p - c
    return np.arctan2(d[:, 1], d[:, 0])


def test_mcc_sphere_certified_on_cospherical_points():
    # Points on one sphere, and a support whose tetrahedron leaves the centre outside
    # (all four in one cap): the support alone proves nothing, and only other points
    # of the sphere, every one a contact, prove the ball optimal. A working set can
    # end on such a support on cospherical data (a 2e5-point seed once did).
    from gmpc.geometry import _ball_kernels

    rng = np.random.default_rng(1)
    p = rng.normal(size=(20_000, 3))
    p = 12.7 * p / np.linalg.norm(p, axis=1)[:, None] + [5.0, 6.0, 7.0]
    centre = np.array([5.0, 6.0, 7.0])
    cap = np.flatnonzero((p - centre) @ [0.0, 0.0, 1.0] > 12.0)[:4]
    u = (p[cap] - centre) / 12.7
    assert not _ball_kernels.hull_certificate(u)
    origin = p[0].copy()
    r = float(np.linalg.norm(p - centre, axis=1).max())
    assert _ball_kernels.certified(p, origin, centre - origin, r, cap, 1e-12 * 20)
    # Half the sphere: the centre is not optimal, whatever the contacts.
    half = np.ascontiguousarray(p[(p - centre)[:, 2] > 0.0])
    assert not _ball_kernels.certified(half, origin, centre - origin, r, cap, 1e-12 * 20)
    fit = gmpc.fit_sphere(p, method="minimum_circumscribed")
    assert fit.certified
    assert fit.radius == pytest.approx(12.7, rel=1e-14)
    assert np.linalg.norm(p - fit.center, axis=1).max() <= fit.radius * (1 + 1e-15)


@pytest.mark.parametrize("kind", ["random", "equal", "arc", "clustered", "duplicates"])
def test_arc_coverage_kernel_matches_sorting(kind):
    rng = np.random.default_rng(["random", "equal", "arc", "clustered"].index(kind)
                                if kind != "duplicates" else 99)
    for n in (2, 3, 5, 17, 100, 1000, 12_345):
        if kind == "random":
            th = rng.uniform(-np.pi, np.pi, n)
        elif kind == "equal":
            th = np.linspace(0, 2 * np.pi, n, endpoint=False) + 0.3
        elif kind == "arc":
            th = rng.uniform(0.2, 0.2 + rng.uniform(0.01, 6.2), n)
        elif kind == "clustered":
            th = rng.choice([0.0, 1.0, 4.0], n) + 1e-9 * rng.normal(size=n)
        else:
            th = np.repeat(rng.uniform(0, 2 * np.pi, max(1, n // 3)), 3)[:n]
        p = np.column_stack([7 + 2 * np.cos(th), -3 + 2 * np.sin(th)])
        ref = arc_coverage(_angles(p, [7.0, -3.0]))
        got = kernels.arc_coverage_about(p[:, 0], p[:, 1], 7.0, -3.0)
        assert got == pytest.approx(ref, abs=4e-15)


def test_arc_coverage_kernel_edge_cases():
    one_way = np.array([[1.0, 1.0], [2.0, 2.0], [3.0, 3.0]])
    def cover(p):
        return kernels.arc_coverage_about(p[:, 0], p[:, 1], 0.0, 0.0)

    assert cover(one_way) == 0.0
    assert cover(one_way[:1]) == 0.0
    assert cover(np.array([[1.0, 0.0], [-1.0, 0.0]])) == pytest.approx(math.pi)
    # The pseudo-angle rises strictly with the angle, through every axis crossing.
    th = np.linspace(0, 2 * np.pi, 4001)[:-1]
    psi = [kernels._pseudo_angle(math.cos(t), math.sin(t)) for t in th]
    assert np.all(np.diff(psi) > 0) and psi[0] == 0.0 and psi[-1] < 4.0


def test_jit_falls_back_to_no_cache_where_none_can_be_written(monkeypatch):
    import numba

    from gmpc.geometry import _jit

    calls = []
    real = numba.njit

    def fake_njit(*args, cache=False, **kwargs):
        calls.append(cache)
        if cache:
            raise RuntimeError("cannot cache function 'f': no locator available")
        return real(*args, cache=cache, **kwargs)

    monkeypatch.setattr(_jit.numba, "njit", fake_njit)

    def twice(x):
        return 2.0 * x

    compiled = _jit.jit(twice)
    assert calls == [True, False]
    assert compiled(2.5) == 5.0


def test_small_fits_do_not_load_the_compiler():
    import os
    import subprocess
    import sys

    code = ("import sys, numpy as np, gmpc\n"
            "p = np.random.default_rng(0).normal(size=(500, 2))\n"
            "gmpc.fit_circle(p); gmpc.fit_circle(p, method='minimum_zone')\n"
            "gmpc.fit_line(p); gmpc.fit_line(p, method='minimum_zone')\n"
            "print('numba' in sys.modules)\n")
    # The default setting: small fits start on numpy (gmpc/geometry/_tiers.py).
    env = {k: v for k, v in os.environ.items() if k != "GMPC_COMPILED"}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, env=env)
    assert out.stdout.strip() == "False"


# The fast lane of the minimum circumscribed circle and sphere
# (`_circumscribed.quick`): a float64 array goes straight to the fused kernel, which
# makes `as_points`'s checks itself; the result must be the full path's, bit for bit.


def _fields(fit):
    return (fit.center.tolist(), fit.radius, fit.inner_radius, fit.deviations.tolist(),
            fit.rms, getattr(fit, "arc_coverage", None), fit.certified, fit.notes,
            fit.iterations, [(c.index, c.role, c.deviation) for c in fit.contacts])


@pytest.mark.parametrize("d", [2, 3])
def test_the_circumscribed_fast_lane_is_the_full_path(d):
    from gmpc.geometry import _circumscribed

    rng = np.random.default_rng(40 + d)
    full = (_circumscribed.circle_minimum_circumscribed if d == 2
            else _circumscribed.sphere_minimum_circumscribed)
    feature = "circle" if d == 2 else "sphere"
    lanes = 0
    for k in range(200):
        n = int(rng.integers(2, 400))
        pts = rng.normal(size=(n, d)) * rng.uniform(0.1, 100) + rng.uniform(-500, 500, d)
        if k % 4 == 0:  # arcs and caps, where the chord note appears
            t = rng.uniform(0, rng.uniform(0.5, 3.0), n)
            pts = 30 * np.column_stack([np.cos(t), np.sin(t)] + ([np.zeros(n)] if d == 3
                                                                    else []))
            if d == 3:
                pts[:, 2] = rng.normal(size=n)
        quick = _circumscribed.quick(feature, pts)
        if quick is None:  # possibly degenerate (two points, say): the careful path
            assert d == 3 and np.linalg.matrix_rank(pts - pts[0], tol=1e-6) < 3
            continue
        lanes += 1
        assert _fields(quick) == _fields(full(pts))
        assert not quick.deviations.flags.writeable
        assert not quick.deviations.base.flags.writeable
    assert lanes >= 190


@pytest.mark.parametrize("d", [2, 3])
def test_bad_input_gives_the_same_error_on_the_circumscribed_fast_lane(d):
    from gmpc.geometry import _circumscribed, _registry

    feature = "circle" if d == 2 else "sphere"
    good = np.random.default_rng(3).normal(size=(20, d))
    bad_sets = [np.full((5, d), 2.0), good * 1e-103]
    for value in (np.nan, np.inf, 1e101):
        bad = good.copy()
        bad[4, 0] = value
        bad_sets.append(bad)
    fit = getattr(gmpc, f"fit_{feature}")
    for bad in bad_sets:
        assert _circumscribed.quick(feature, bad) is None
        with pytest.raises(gmpc.errors.GmpcError) as fast:
            fit(bad, method="minimum_circumscribed")
        with pytest.raises(gmpc.errors.GmpcError) as full:
            _registry.dispatch(feature, bad, "minimum_circumscribed", {})
        assert (type(fast.value), str(fast.value)) == (type(full.value), str(full.value))
