"""The seed's Chebyshev LP (seed 001, Eqs. 12, 15-19): matrices, solution, level data.

Reference values: the matrices are checked entry by entry against Eqs. 12, 15 and 17
(variable order of Eq. 16); solutions against profiles and grids built with a known
minimax line or plane (deviations levelled at +-h on 3 or 4 alternating points, the
rest strictly inside); level heights against a surface whose angle readings are
computed from it with asin (the inverse of Eqs. 18 and 19).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import gmpc
from gmpc.errors import InvalidInputError

from ._minzone_cases import rel


def test_straightness_matrices_follow_eq_12():
    z = [0.5, -1.0, 2.0, 0.25]
    lp = gmpc.chebyshev_lp(z, step=3.0)
    assert lp.kind == "straightness"
    assert lp.variables == ("h", "a0+", "a0-", "a1+", "a1-", "u1", "v1", "u2", "v2",
                            "u3", "v3", "u4", "v4")
    np.testing.assert_array_equal(lp.c, np.eye(13)[0])
    a_eq = lp.A_eq.toarray()
    for i in range(4):
        row = np.zeros(13)
        row[1:5] = [1.0, -1.0, 3.0 * i, -3.0 * i]
        row[5 + 2 * i: 7 + 2 * i] = [1.0, -1.0]
        np.testing.assert_array_equal(a_eq[i], row)
        up = np.zeros(13)
        up[0] = -1.0
        up[5 + 2 * i: 7 + 2 * i] = 1.0
        np.testing.assert_array_equal(lp.A_ub.toarray()[i], up)
    np.testing.assert_array_equal(lp.b_eq, z)
    np.testing.assert_array_equal(lp.b_ub, np.zeros(4))
    assert lp.bounds == [(0.0, None)] * 13


def test_flatness_matrices_follow_eq_17():
    m, n, b = 3, 2, 0.5
    z = np.arange(6.0).reshape(m, n)
    lp = gmpc.chebyshev_lp(z, step=b)
    assert lp.kind == "flatness"
    assert lp.variables[:9] == ("h", "a0+", "a0-", "a1+", "a1-", "a2+", "a2-", "u1", "v1")
    a = lp.A_eq.toarray()
    assert a.shape == (m * n, 7 + 2 * m * n)
    # Eq. 17: row 1 is (s, t) = (0, 0); row 2 is (1, 0); the last row is (m-1, n-1).
    np.testing.assert_array_equal(a[0, :9], [0, 1, -1, 0, 0, 0, 0, 1, -1])
    np.testing.assert_array_equal(a[1, :11], [0, 1, -1, b, -b, 0, 0, 0, 0, 1, -1])
    last = a[-1]
    np.testing.assert_array_equal(last[:7], [0, 1, -1, (m - 1) * b, -(m - 1) * b,
                                             (n - 1) * b, -(n - 1) * b])
    np.testing.assert_array_equal(last[-2:], [1, -1])
    # Row i = s + m t holds z[s, t].
    np.testing.assert_array_equal(lp.b_eq, z.ravel(order="F"))
    assert lp.to_dict()["kind"] == "flatness"


def test_straightness_touches_three_points(rng):
    # z = 0.4 + 0.02 x with deviations +h, -h, +h at x = 0, 5, 10 and smaller elsewhere.
    h = 0.3
    m = 11
    e = rng.uniform(-0.8 * h, 0.8 * h, m)
    e[[0, 5, 10]] = [h, -h, h]
    z = 0.4 + 0.02 * np.arange(m) * 2.0 + e
    fit = gmpc.solve_chebyshev_lp(gmpc.chebyshev_lp(z, step=2.0))
    assert rel(fit.h, h) <= 1e-12
    assert rel(fit.form_error, 2 * h) <= 1e-12
    np.testing.assert_allclose(fit.parameters, [0.4, 0.02], rtol=0, atol=1e-12)
    assert fit.n_contacts == 3
    assert sorted(g[0] for g in fit.grid_contacts) == [0, 5, 10]
    assert abs(fit.solver_h - h) <= 1e-7  # HiGHS's own feasibility tolerance
    np.testing.assert_allclose(fit.deviations, e, rtol=0, atol=1e-12)


def test_micrometre_zones_in_millimetres(rng):
    # A 2 um zone on a 10 mm offset: far below HiGHS's absolute 1e-7 unless scaled.
    h = 1e-3
    e = rng.uniform(-0.9 * h, 0.9 * h, 41)
    e[[3, 20, 37]] = [-h, h, -h]
    z = 10.0 + 1e-4 * np.arange(41) + e
    fit = gmpc.solve_chebyshev_lp(gmpc.chebyshev_lp(z, step=0.5))
    assert rel(fit.h, h) <= 1e-12
    assert sorted(g[0] for g in fit.grid_contacts) == [3, 20, 37]


def test_flatness_touches_four_points(rng):
    h = 0.05
    m, n, b = 6, 5, 10.0
    e = rng.uniform(-0.8 * h, 0.8 * h, (m, n))
    # Facet-vertex: +h at three corners of a triangle, -h at a point inside it.
    e[0, 0] = e[5, 0] = e[2, 4] = h
    e[2, 1] = -h
    s, t = np.meshgrid(np.arange(m), np.arange(n), indexing="ij")
    z = 1.0 + 0.001 * s * b - 0.002 * t * b + e
    fit = gmpc.solve_chebyshev_lp(gmpc.chebyshev_lp(z, step=b))
    assert rel(fit.h, h) <= 1e-12
    np.testing.assert_allclose(fit.parameters, [1.0, 0.001, -0.002], rtol=0, atol=1e-12)
    assert fit.n_contacts == 4
    assert sorted(fit.grid_contacts) == [(0, 0), (2, 1), (2, 4), (5, 0)]
    roles = dict(zip(fit.grid_contacts, (c.role for c in fit.contacts), strict=True))
    assert roles[(2, 1)] == "lower" and roles[(0, 0)] == "upper"


def test_lp_agrees_with_orthogonal_minimum_zone_after_cos_correction(rng):
    # A profile with a real slope: the vertical zone 2h shrinks by cos(atan(a1)).
    b = 2.0
    x = np.arange(40) * b
    z = 0.3 * x + 0.05 * np.sin(x / 7) + 0.01 * rng.normal(size=40)
    lp = gmpc.solve_chebyshev_lp(gmpc.chebyshev_lp(z, step=b))
    mz = gmpc.fit_line(np.column_stack([x, z]), method="minimum_zone")
    assert lp.form_error > mz.form_error * 1.04  # the uncorrected vertical zone
    assert rel(lp.orthogonal_form_error, mz.form_error) <= 1e-12
    assert {c.index for c in lp.contacts} == {c.index for c in mz.contacts}

    s, t = np.meshgrid(np.arange(8), np.arange(6), indexing="ij")
    grid = 0.05 * s * b + 0.02 * t * b + 0.01 * rng.normal(size=s.shape)
    lpp = gmpc.solve_chebyshev_lp(gmpc.chebyshev_lp(grid, step=b))
    pts = np.column_stack([s.ravel(order="F") * b, t.ravel(order="F") * b,
                           grid.ravel(order="F")])
    mzp = gmpc.fit_plane(pts, method="minimum_zone")
    assert rel(lpp.orthogonal_form_error, mzp.form_error) <= 1e-12
    assert {c.index for c in lpp.contacts} == {c.index for c in mzp.contacts}


def test_level_heights_invert_eqs_18_and_19(rng):
    m, n, b = 5, 7, 0.1
    s, t = np.meshgrid(np.arange(m), np.arange(n), indexing="ij")
    surface = 1e-4 * np.sin(s + 0.5 * t) + 2e-5 * rng.normal(size=(m, n))
    alpha = np.arcsin(np.diff(surface, axis=1) / b)
    beta = np.arcsin(np.diff(surface[:, 0]) / b)
    z = gmpc.level_heights(alpha, beta, base=b)
    np.testing.assert_allclose(z, surface - surface[0, 0], rtol=0, atol=1e-17)
    assert z[0, 0] == 0.0


def test_level_heights_feed_the_lp():
    # A level along flat generators tilted by 10 arc-seconds each step across.
    arcsec = math.pi / 648000
    alpha = np.zeros((4, 5))
    beta = np.full(3, 10 * arcsec)
    z = gmpc.level_heights(alpha, beta, base=0.2)
    fit = gmpc.solve_chebyshev_lp(gmpc.chebyshev_lp(z, step=0.2))
    assert fit.form_error <= 1e-15  # a tilted plane is perfectly flat


@pytest.mark.parametrize("z,match", [
    ([1.0, 2.0], "at least 3 heights"),
    ([[1.0, 2.0, 3.0]], "at least 2 x 2"),
    (np.zeros((2, 2, 2)), r"profile \(m,\) or a grid"),
    ([0.0, np.nan, 1.0], "finite"),
])
def test_bad_profiles(z, match):
    with pytest.raises(InvalidInputError, match=match):
        gmpc.chebyshev_lp(z)


def test_bad_step_and_readings():
    with pytest.raises(InvalidInputError, match="step must be positive"):
        gmpc.chebyshev_lp([0, 1, 0], step=0)
    with pytest.raises(InvalidInputError, match="beta must hold m - 1 = 2 readings"):
        gmpc.level_heights(np.zeros((3, 2)), [0.0], base=1.0)
    with pytest.raises(InvalidInputError, match=r"alpha must have shape \(m, n-1\)"):
        gmpc.level_heights(np.zeros(3), [0.0, 0.0], base=1.0)
    with pytest.raises(InvalidInputError, match="base must be positive"):
        gmpc.level_heights(np.zeros((3, 2)), [0.0, 0.0], base=-1.0)
    with pytest.raises(InvalidInputError, match="lp must be the ChebyshevLP"):
        gmpc.solve_chebyshev_lp({"c": [1]})
