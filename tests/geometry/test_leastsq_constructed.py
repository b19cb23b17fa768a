"""Least-squares fits on data whose answer is known by construction (domain-notes §6).

Deviations orthogonal to the Jacobian's columns make the chosen parameters the exact
least-squares solution (see tests/geometry/_constructed.py). Offsets run up to 1000 mm,
arcs down to 10 degrees and sizes from the minimum to 100 000 points; every case meets
the 1e-10 mm bar. The residual error is the input rounding (about 1e-13 at 1000 mm)
amplified by the fit's conditioning, which `condition_number` reports: about 2e3 for
a 10-degree arc, so 10 degrees at 1000 mm still lands near 2e-11.
"""

from __future__ import annotations

import numpy as np
import pytest

import gmpc

from . import _constructed as C

TOL = 1e-10
OFFSETS = [0.0, 1000.0]


def _dir_err(u, v):
    u, v = np.asarray(u), np.asarray(v) / np.linalg.norm(v)
    return min(np.abs(u - v).max(), np.abs(u + v).max())


@pytest.mark.parametrize("offset", OFFSETS)
@pytest.mark.parametrize("arc", [360, 180, 90, 45, 20, 10])
@pytest.mark.parametrize("n", [3, 4, 10, 1000])
def test_circle_2d(rng, offset, arc, n):
    center = np.array([offset, -0.7 * offset])
    pts = C.circle2d(rng, n=n, center=center, radius=25.0, arc_deg=arc)
    fit = gmpc.fit_circle(pts)
    assert np.abs(fit.center - center).max() <= TOL
    assert abs(fit.radius - 25.0) <= TOL
    assert fit.certified
    assert fit.normal is None
    # The deviations reproduce the constructed ones, so form_error is exact too.
    rho = np.hypot(*(pts - center).T) - 25.0
    np.testing.assert_allclose(fit.deviations, rho, rtol=0, atol=TOL)


@pytest.mark.parametrize("offset", OFFSETS)
@pytest.mark.parametrize("arc", [360, 90, 10])
def test_circle_3d(rng, offset, arc):
    center = np.array([offset, 0.4 * offset, -0.9 * offset])
    pts, normal = C.circle3d(rng, n=40, center=center, radius=12.0, arc_deg=arc)
    fit = gmpc.fit_circle(pts)
    assert np.abs(fit.center - center).max() <= TOL
    assert abs(fit.radius - 12.0) <= TOL
    assert _dir_err(fit.normal, normal) <= TOL


def test_circle_100000_points(rng):
    center = np.array([812.5, -433.25])
    pts = C.circle2d(rng, n=100_000, center=center, radius=40.0, amplitude=2e-3)
    fit = gmpc.fit_circle(pts)
    assert np.abs(fit.center - center).max() <= TOL
    assert abs(fit.radius - 40.0) <= TOL
    assert fit.arc_coverage_deg > 359.9


@pytest.mark.parametrize("offset", OFFSETS)
@pytest.mark.parametrize("n", [2, 3, 50, 100_000])
@pytest.mark.parametrize("dim", [2, 3])
def test_line(rng, offset, n, dim):
    point = np.full(dim, offset) * np.linspace(1, -0.5, dim)
    direction = np.array([0.8, 0.6, 0.3])[:dim]
    pts = C.line(rng, n=n, point=point, direction=direction)
    fit = gmpc.fit_line(pts)
    assert np.abs(fit.point - point).max() <= TOL
    assert _dir_err(fit.direction, direction) <= TOL
    # Oriented from the first point to the last.
    assert (pts[-1] - pts[0]) @ fit.direction > 0


@pytest.mark.parametrize("offset", OFFSETS)
@pytest.mark.parametrize("n", [3, 4, 200, 100_000])
def test_plane(rng, offset, n):
    point = np.array([offset, -offset, 0.5 * offset])
    normal = np.array([0.2, -0.3, 0.93])
    pts = C.plane(rng, n=n, point=point, normal=normal)
    fit = gmpc.fit_plane(pts)
    assert np.abs(fit.point - point).max() <= TOL
    assert _dir_err(fit.normal, normal) <= TOL
    assert fit.normal[np.argmax(np.abs(fit.normal))] > 0


@pytest.mark.parametrize("offset", OFFSETS)
@pytest.mark.parametrize("n", [4, 5, 300, 100_000])
@pytest.mark.parametrize("cap", [180, 60])
def test_sphere(rng, offset, n, cap):
    center = np.array([offset, 0.3 * offset, -offset])
    pts = C.sphere(rng, n=n, center=center, radius=10.0, cap_deg=cap)
    fit = gmpc.fit_sphere(pts)
    assert np.abs(fit.center - center).max() <= TOL
    assert abs(fit.radius - 10.0) <= TOL


@pytest.mark.parametrize("offset", OFFSETS)
@pytest.mark.parametrize("shape", ["long", "short"])
def test_cylinder(rng, offset, shape):
    point = np.array([offset, -0.5 * offset, 0.25 * offset])
    axis = np.array([0.3, 0.4, 0.866])
    length = 80.0 if shape == "long" else 4.0
    pts = C.cylinder(rng, n=400, point=point, axis=axis, radius=15.0, length=length)
    fit = gmpc.fit_cylinder(pts)
    assert _dir_err(fit.axis, axis) <= TOL
    assert abs(fit.radius - 15.0) <= TOL
    assert gmpc.distance_point_line(fit.point, (point, axis / np.linalg.norm(axis))) <= TOL
    assert fit.certified


def test_least_squares_form_error_is_peak_to_valley(rng):
    pts = C.circle2d(rng, n=60, center=(0, 0), radius=5.0, amplitude=1e-2)
    fit = gmpc.fit_circle(pts)
    assert fit.form_error == pytest.approx(np.ptp(fit.deviations), abs=1e-15)
    assert fit.outer_radius - fit.inner_radius == pytest.approx(fit.form_error, abs=1e-14)
    assert fit.rms == pytest.approx(np.sqrt(np.mean(fit.deviations**2)), rel=1e-14)


def test_uncertainty_matches_monte_carlo(rng):
    # sigma^2 (J^T J)^-1 is the covariance of the estimates for Gaussian noise; check
    # the radius's standard uncertainty against the spread of 400 refits (the sample
    # standard deviation of 400 draws is within +-10% of the truth at 3.5 sigma).
    theta = np.linspace(0, 2 * np.pi, 24, endpoint=False)
    truth = np.column_stack([10 * np.cos(theta), 10 * np.sin(theta)])
    sigma = 0.01
    radii, predicted = [], []
    for _ in range(400):
        fit = gmpc.fit_circle(truth + rng.normal(0, sigma, truth.shape))
        radii.append(fit.radius)
        predicted.append(fit.std_errors["radius"])
    expected = sigma / np.sqrt(24)  # radius std for n equally spaced points
    assert np.std(radii, ddof=1) == pytest.approx(expected, rel=0.13)
    assert np.mean(predicted) == pytest.approx(expected, rel=0.05)


def test_no_uncertainty_without_degrees_of_freedom():
    fit = gmpc.fit_circle([[0, 1], [1, 0], [-1, 0]])
    assert fit.covariance is None and fit.std_errors is None
    assert fit.to_dict()["std_errors"] is None
