"""3-D fits from the fewest points each criterion accepts up to a million points.

Reference values: the constructed zones of ``_form3d_cases`` (contacts placed so that
the optimality conditions hold by construction), returned to 1e-9 relative.

With the fewest points the problems are far from convex: the least-squares reference
(which centres the feasible region) is itself unreliable, a constructed axis can lie
outside the region, and one inside it is a strict local optimum that need not be the best
in the region (five points leave room for larger empty cylinders elsewhere). So each
answer must lie in the region and be certified, and be no worse than the constructed
optimum when that lies in the region; or gmpc must raise ``DegenerateGeometryError``
naming ``max_offset`` (the best of the region is on its edge). Most cases must give the
constructed zone exactly.
"""

from __future__ import annotations

import numpy as np
import pytest

import gmpc
from gmpc.errors import DegenerateGeometryError

from ._form3d_cases import constructed_cylinder, constructed_line, constructed_sphere

CYL = {"mz": "minimum_zone", "mic": "maximum_inscribed", "mcc": "minimum_circumscribed"}
FAR = (1000.0, -1000.0, 1000.0)


def _value(fit, kind):
    return fit.form_error if kind == "mz" else fit.radius


def _stations(pts, ls, point, direction):
    """Distances from the least-squares axis at which an axis crosses the end planes."""
    a = ls.axis
    s = (pts - ls.point) @ a
    out = []
    for end in (s.min(), s.max()):
        t = (ls.point + end * a - point) @ a / (direction @ a)
        x = point + t * direction
        out.append(float(np.linalg.norm(np.cross(x - ls.point, a))))
    return max(out)


@pytest.mark.parametrize("kind", sorted(CYL))
def test_the_fewest_points_for_a_cylinder(kind):
    # 6 points: for cylindricity every point is a contact (3 outer, 3 inner); for the
    # inscribed and circumscribed cylinders 5 contacts and one point off the surface.
    exact = 0
    sign = -1.0 if kind == "mic" else 1.0
    for seed in range(12):
        pts, value, contacts, (p0, d) = constructed_cylinder(
            np.random.default_rng(seed), kind, n=6, offset=FAR, with_axis=True)
        ls = gmpc.fit_cylinder(pts)
        region = 0.2 * ls.radius
        try:
            fit = gmpc.fit_cylinder(pts, method=CYL[kind])
        except DegenerateGeometryError as exc:
            assert "max_offset" in str(exc)
            continue
        got = _value(fit, kind)
        assert fit.certified, (seed, fit.notes)
        assert _stations(pts, ls, fit.point, fit.axis) <= region * (1 + 1e-9)
        if _stations(pts, ls, p0, d) <= region:
            assert sign * (got - value) <= 1e-9 * value, (seed, got, value)
        if abs(got - value) <= 1e-9 * value:
            exact += 1
            assert set(contacts) <= {c.index for c in fit.contacts}
    assert exact >= 6, exact


def test_a_distant_worse_optimum_of_some_contacts_is_not_an_exit():
    # Here Newton on four of the five contacts converges to a KKT point 9 mm away with a
    # larger radius; that step is rejected, not taken as leaving the region.
    pts, radius, contacts = constructed_cylinder(np.random.default_rng(11), "mcc", n=6,
                                                 offset=FAR)
    fit = gmpc.fit_cylinder(pts, method="minimum_circumscribed")
    assert abs(fit.radius - radius) <= 1e-9 * radius and fit.certified
    assert set(contacts) <= {c.index for c in fit.contacts}


def test_the_fewest_points_for_a_sphere_and_a_line():
    for seed in range(5):
        # Sphericity: 3 outer and 2 inner contacts, nothing else.
        pts, width, contacts = constructed_sphere(np.random.default_rng(seed), "mz", n=5,
                                                  offset=FAR)
        fit = gmpc.fit_sphere(pts, method="minimum_zone")
        assert abs(fit.form_error - width) <= 1e-9 * width and fit.certified
        assert set(contacts) == {c.index for c in fit.contacts}
        # Straightness in space: 5 contacts and one point inside the zone.
        pts, diameter, contacts = constructed_line(np.random.default_rng(seed), n=6,
                                                   offset=FAR)
        fit = gmpc.fit_line(pts, method="minimum_zone")
        assert abs(fit.form_error - diameter) <= 1e-9 * diameter and fit.certified
        assert set(contacts) <= {c.index for c in fit.contacts}


def test_the_fewest_points_for_an_inscribed_sphere():
    # 4 contacts surrounding the centre and one point outside. Five points leave room
    # for larger empty spheres elsewhere; whichever answer gmpc gives lies in the region
    # and is at least as large as the constructed one, or it says why there is none.
    returned = 0
    for seed in range(12):
        pts, radius, _ = constructed_sphere(np.random.default_rng(seed), "mic", n=5,
                                            offset=FAR)
        ls = gmpc.fit_sphere(pts)
        try:
            fit = gmpc.fit_sphere(pts, method="maximum_inscribed")
        except DegenerateGeometryError as exc:
            # The points surround the centre: the message must not blame a small cap.
            assert "max_offset" in str(exc) and "they surround" in str(exc)
            continue
        returned += 1
        assert fit.certified and fit.radius >= radius * (1 - 1e-9)
        assert np.linalg.norm(fit.center - ls.center) <= 0.2 * ls.radius * (1 + 1e-9)
        assert abs(np.linalg.norm(pts - fit.center, axis=1).min() - fit.radius) <= 1e-12 * radius
    assert returned >= 3, returned


@pytest.mark.parametrize("kind", sorted(CYL))
def test_a_million_points_on_a_cylinder(kind):
    pts, value, contacts = constructed_cylinder(np.random.default_rng(31), kind,
                                                n=1_000_000, offset=FAR)
    fit = gmpc.fit_cylinder(pts, method=CYL[kind])
    assert abs(_value(fit, kind) - value) <= 1e-9 * value
    assert fit.certified, fit.notes
    assert set(contacts) <= {c.index for c in fit.contacts}
    assert fit.n_points == 1_000_000 and fit.deviations.shape == (1_000_000,)


def test_a_million_points_on_a_sphere_and_a_line():
    for kind in ("mz", "mic"):
        pts, value, contacts = constructed_sphere(np.random.default_rng(32), kind,
                                                  n=1_000_000, offset=FAR)
        fit = gmpc.fit_sphere(pts, method=CYL[kind])
        assert abs(_value(fit, kind) - value) <= 1e-9 * value and fit.certified, kind
        assert set(contacts) <= {c.index for c in fit.contacts}
    pts, diameter, contacts = constructed_line(np.random.default_rng(33), n=1_000_000,
                                               offset=FAR)
    fit = gmpc.fit_line(pts, method="minimum_zone")
    assert abs(fit.form_error - diameter) <= 1e-9 * diameter and fit.certified
    assert set(contacts) <= {c.index for c in fit.contacts}
