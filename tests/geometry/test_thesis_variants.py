"""The thesis's two least-squares variants (Kim 1993, §3.2.1 and §3.6.1)."""

from __future__ import annotations

import numpy as np
import pytest

import gmpc
from gmpc.errors import UnreliableResultWarning
from gmpc.geometry import limacon_from_sums

from .._support import DATASETS, load_csv

TABLE_3_1 = DATASETS / "thesis" / "table_3_1_least_squares_center.csv"


def test_table_3_1_from_the_printed_totals():
    # Thesis Table 3.1: printed totals sum(x) = 0.54, sum(y) = 0.57, sum(r) = 17.42 over
    # 12 radii; the text gives a = +0.0900, b = +0.0950, R = 1.4516 (R is truncated:
    # 17.42 / 12 = 1.451666...).
    res = limacon_from_sums(sum_x=0.54, sum_y=0.57, sum_r=17.42, n=12)
    assert res.a == pytest.approx(0.0900, abs=5e-5)
    assert res.b == pytest.approx(0.0950, abs=5e-5)
    assert res.radius == pytest.approx(17.42 / 12, rel=1e-15)
    assert np.floor(res.radius * 1e4) / 1e4 == pytest.approx(1.4516, abs=1e-12)


def test_table_3_1_from_the_rows():
    # The printed rows sum to 0.49 and 0.61, not to the printed totals (a misprint in
    # the table, recorded in the dataset), so from the rows a = 2*0.49/12 and
    # b = 2*0.61/12. The radius column is the chart reading, passed as `radii`.
    _, rows = load_csv(TABLE_3_1)
    pts, radii = rows[:, 1:3], rows[:, 3]
    assert pts[:, 0].sum() == pytest.approx(0.49, abs=1e-12)
    assert pts[:, 1].sum() == pytest.approx(0.61, abs=1e-12)
    fit = gmpc.fit_circle(pts, method="limacon", radii=radii)
    np.testing.assert_allclose(fit.center, [2 * 0.49 / 12, 2 * 0.61 / 12], rtol=1e-13)
    assert fit.radius == pytest.approx(17.42 / 12, rel=1e-13)
    # The totals-based and rows-based centres differ by (0.0083, -0.0067) in.
    totals = limacon_from_sums(sum_x=0.54, sum_y=0.57, sum_r=17.42, n=12)
    np.testing.assert_allclose(fit.center - [totals.a, totals.b],
                               [2 * (0.49 - 0.54) / 12, 2 * (0.61 - 0.57) / 12], atol=1e-13)
    assert not fit.certified and fit.notes


def test_limacon_centre_is_exact_for_an_even_number_of_rays():
    # For a perfect circle sampled by n equally spaced rays from the chart centre O,
    # the odd-symmetric part of each ordinate is exactly c cos(theta - alpha), so
    # a = 2 sum(x)/n is exact for even n; R = sum(r)/n is short by c^2/(4R) to first
    # order. Reference: the analytic ray-circle intersection below.
    radius, c = 1.5, np.array([0.09, 0.095])
    for n in (4, 12, 60):
        th = 2 * np.pi * np.arange(1, n + 1) / n
        u = np.column_stack([np.cos(th), np.sin(th)])
        uc = u @ c
        r = uc + np.sqrt(radius**2 - c @ c + uc**2)
        fit = gmpc.fit_circle(u * r[:, None], method="limacon")
        np.testing.assert_allclose(fit.center, c, atol=1e-15)
        assert fit.radius - radius == pytest.approx(-(c @ c) / (4 * radius), rel=2e-3)


def test_limacon_fails_without_equal_spacing():
    # Inclusive 0..360 spacing (AUTO/CIR, see docs) repeats the first ray: the formula
    # then reports a = 2R/N for a centred circle, the drift of thesis Tables 4.2/4.3.
    radius = 1.52
    for n in (4, 10, 20):
        th = np.radians(np.linspace(0, 360, n))
        pts = radius * np.column_stack([np.cos(th), np.sin(th)])
        # the premise fails, and gmpc says so (issue 15, section 4)
        with pytest.warns(UnreliableResultWarning, match="the limacon result is meaningless here"):
            fit = gmpc.fit_circle(pts, method="limacon")
        assert fit.center[0] == pytest.approx(2 * radius / n, rel=1e-12)
        assert abs(gmpc.fit_circle(pts).center).max() < 1e-14


def test_limacon_warns_on_points_spread_about_an_off_origin_centre():
    # issue 15, section 4: 36 points evenly spread about (100, 50), R = 10. The closed
    # form returns twice the centre, (200, 100); gmpc warns that this is meaningless.
    th = 2 * np.pi * np.arange(36) / 36
    pts = np.column_stack([100 + 10 * np.cos(th), 50 + 10 * np.sin(th)])
    with pytest.warns(UnreliableResultWarning,
                      match=r"puts the centre at \(200, 100\), but fitted on the points"):
        fit = gmpc.fit_circle(pts, method="limacon")
    np.testing.assert_allclose(fit.center, [200, 100], rtol=1e-13)
    # the same points about the origin satisfy the premise: no warning (filterwarnings
    # turns any warning into an error here)
    gmpc.fit_circle(pts - [100, 50], method="limacon")


def test_vertical_plane_matches_an_independent_ols():
    # Reference: statsmodels OLS of z on (1, x, y), an independent implementation of
    # the thesis's normal equations (§3.6.1).
    import statsmodels.api as sm

    rng = np.random.default_rng(7)
    xy = rng.uniform(0, 300, (50, 2)) + [600.0, -250.0]
    z = 0.01 * xy[:, 0] - 0.02 * xy[:, 1] + 12 + rng.normal(0, 0.004, 50)
    pts = np.column_stack([xy, z])
    fit = gmpc.fit_plane(pts, method="vertical_least_squares")
    ols = sm.OLS(z, sm.add_constant(xy)).fit()
    c, a, b = ols.params
    normal = np.array([-a, -b, 1]) / np.sqrt(1 + a * a + b * b)
    np.testing.assert_allclose(fit.normal, normal, rtol=0, atol=1e-12)
    d = (z - (a * xy[:, 0] + b * xy[:, 1] + c)) / np.sqrt(1 + a * a + b * b)
    np.testing.assert_allclose(fit.deviations, d, rtol=0, atol=1e-10)
    assert fit.form_error == pytest.approx(np.ptp(d), abs=1e-10)
    assert fit.certified


def test_vertical_plane_rejects_a_plane_seen_edge_on():
    pts = [[0, 0, 0], [1, 1, 5], [2, 2, 1], [3, 3, 2]]
    with pytest.raises(gmpc.DegenerateGeometryError, match="collinear in x-y"):
        gmpc.fit_plane(pts, method="vertical_least_squares")
