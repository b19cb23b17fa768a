"""Uncertainty of flatness from electronic-level readings (seed 001, Eqs. 18-19, Table 5)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gmpc.geometry import level_heights
from gmpc.inspection import level_flatness_uncertainty, level_readings


def _granite(seed: int = 5) -> np.ndarray:
    # a smooth random 300 x 500 mm surface of 10 um peak-to-valley on a 50 mm grid
    from scipy.ndimage import gaussian_filter

    r = gaussian_filter(np.random.default_rng(seed).standard_normal((7, 11)), 1.5)
    r = r / (r.max() - r.min()) * 10e-3
    return r - r[0, 0]


def test_readings_invert_eqs_18_and_19():
    z = _granite()
    a, b = level_readings(z, base=50.0)
    np.testing.assert_allclose(level_heights(a, b, base=50.0), z, atol=1e-15)


def test_a_two_by_two_grid_has_a_closed_form():
    # Four points: both flatness values are |z00 - z01 - z10 + z11|/2 = b|sin a1 - sin a0|/2
    # (the beta reading cancels), so u = (b/2) sqrt(cos^2 a0 + cos^2 a1) u_angle for both.
    alpha = np.array([[1e-4], [-2e-4]])
    beta = np.array([5e-5])
    b, ua = 100.0, 3e-6
    r = level_flatness_uncertainty(alpha, beta, base=b, u_angle=ua, runs=200, rng=1)
    expected = b * abs(math.sin(-2e-4) - math.sin(1e-4)) / 2
    assert r.minimum_zone == pytest.approx(expected, rel=1e-9)
    assert r.least_squares == pytest.approx(expected, rel=1e-9)
    u = b / 2 * math.sqrt(math.cos(1e-4) ** 2 + math.cos(2e-4) ** 2) * ua
    assert r.u_mz_gum == pytest.approx(u, rel=1e-9)
    assert r.u_ls_gum == pytest.approx(u, rel=1e-9)


def test_gum_sensitivities_match_finite_differences():
    z = _granite()
    a, b = level_readings(z, base=50.0)
    r = level_flatness_uncertainty(a, b, base=50.0, u_angle=1e-6, runs=2, rng=0)
    ca, cb = r.sensitivities["mz"]
    la, lb = r.sensitivities["ls"]
    from gmpc.inspection._indirect import _flatness

    def both(aa, bb):
        zz = level_heights(aa, bb, base=50.0)
        m, n = zz.shape
        s, t = np.meshgrid(np.arange(m), np.arange(n), indexing="ij")
        gg = np.column_stack([np.ones(m * n), s.ravel(order="F") * 50.0,
                              t.ravel(order="F") * 50.0])
        fit, ls, _ = _flatness(zz, 50.0, gg)
        return fit.form_error, ls

    h = 1e-9
    for (i, j) in [(0, 0), (3, 4), (6, 9), (2, 7)]:
        ap, am = a.copy(), a.copy()
        ap[i, j] += h
        am[i, j] -= h
        (mp, lp), (mm, lm) = both(ap, b), both(am, b)
        assert (mp - mm) / (2 * h) == pytest.approx(ca[i, j], rel=1e-5, abs=1e-6)
        assert (lp - lm) / (2 * h) == pytest.approx(la[i, j], rel=1e-5, abs=1e-6)
    for k in (0, 3, 5):
        bp, bm = b.copy(), b.copy()
        bp[k] += h
        bm[k] -= h
        (mp, lp), (mm, lm) = both(a, bp), both(a, bm)
        assert (mp - mm) / (2 * h) == pytest.approx(cb[k], rel=1e-5, abs=1e-6)
        assert (lp - lm) / (2 * h) == pytest.approx(lb[k], rel=1e-5, abs=1e-6)


def test_monte_carlo_agrees_with_the_gum_on_a_smooth_surface():
    z = _granite()
    a, b = level_readings(z, base=50.0)
    r = level_flatness_uncertainty(a, b, base=50.0, u_angle=2e-6, runs=400, rng=3)
    assert r.contacts == 4  # de la Vallee Poussin: four points define the zone
    for gum, mc in ((r.u_mz_gum, r.u_mz_mc), (r.u_ls_gum, r.u_ls_mc)):
        se = mc / math.sqrt(2 * (r.mc_runs - 1))
        assert abs(mc - gum) < 4 * se, (gum, mc, se)
    # on this surface the least-squares result is the more uncertain, as in Table 5
    assert r.ratio_gum > 1.3 and r.ratio_mc > 1.3
