"""Least-squares fits against NIST's reference pairs (ASME B89.4.10 default tests).

Reference values: NIST Algorithm Testing System "L2 reference pairs", quoted in the
'# reference:' lines of datasets/nist/*.csv; NIST states every printed digit is correct.
The bar is 1e-10 (mm) in centre, radius and direction: ten times better than the best
pip-installable peer measured on the same sets (engeom, 1.4e-9).
"""

from __future__ import annotations

import numpy as np
import pytest

import gmpc

from .._support import DATASETS, load_csv, nist_reference

TOL = 1e-10

CIRCLES = sorted((DATASETS / "nist").glob("nist_l2_circle2d_*.csv"))


def _direction_error(u, v):
    return min(np.abs(u - v).max(), np.abs(u + v).max())


def test_the_sample_is_complete():
    assert len(CIRCLES) == 5
    assert len(list((DATASETS / "nist").glob("*.csv"))) == 8


@pytest.mark.parametrize("path", CIRCLES, ids=lambda p: p.stem)
def test_circle(path):
    _, pts = load_csv(path)
    ref = nist_reference(path)
    fit = gmpc.fit_circle(pts)
    np.testing.assert_allclose(fit.center, ref["centre"], rtol=0, atol=TOL)
    assert abs(2 * fit.radius - ref["diameter"]) <= TOL
    assert _direction_error(fit.normal, ref["plane normal"]) <= TOL
    assert fit.certified


@pytest.mark.parametrize("path", CIRCLES, ids=lambda p: p.stem)
def test_circle_in_its_own_plane_as_2d(path):
    # NIST's 2-D circles lie in a coordinate plane: dropping the constant coordinate
    # must give the same circle through the 2-D code path.
    _, pts = load_csv(path)
    ref = nist_reference(path)
    keep = [i for i in range(3) if np.ptp(pts[:, i]) > 0]
    fit = gmpc.fit_circle(pts[:, keep])
    np.testing.assert_allclose(fit.center, ref["centre"][keep], rtol=0, atol=TOL)
    assert abs(2 * fit.radius - ref["diameter"]) <= TOL


def test_sphere():
    path = DATASETS / "nist" / "nist_l2_sphere_sph11.csv"
    _, pts = load_csv(path)
    ref = nist_reference(path)
    fit = gmpc.fit_sphere(pts)
    np.testing.assert_allclose(fit.center, ref["centre"], rtol=0, atol=TOL)
    assert abs(2 * fit.radius - ref["diameter"]) <= TOL


def test_plane():
    path = DATASETS / "nist" / "nist_l2_plane_pla22.csv"
    _, pts = load_csv(path)
    ref = nist_reference(path)
    fit = gmpc.fit_plane(pts)
    np.testing.assert_allclose(fit.point, ref["point on plane"], rtol=0, atol=TOL)
    assert _direction_error(fit.normal, ref["unit normal"]) <= TOL


def test_line():
    path = DATASETS / "nist" / "nist_l2_line2d_lin2d1.csv"
    _, pts = load_csv(path)
    ref = nist_reference(path)
    fit = gmpc.fit_line(pts)
    np.testing.assert_allclose(fit.point, ref["point on line"], rtol=0, atol=TOL)
    assert _direction_error(fit.direction, ref["direction cosines"]) <= TOL
