"""The developed-cylinder and sphere maps: drawn, written, read back and checked.

Checks: the plotted points are the fit's (angle and height about its axis, latitude
and longitude about its centre, recomputed here), the colour scale spans exactly the
zone, the contacts are the fit's, the axes name their units, and no text is clipped
or overlaps another.
"""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.image import imread

import gmpc
from gmpc import reports
from gmpc.errors import InvalidInputError

from ._figcheck import artist, has_unit, layout_problems


def bore(rng, n=400, arc=2 * np.pi):
    th = rng.uniform(0, arc, n)
    z = rng.uniform(0, 30, n)
    r = 10 + 0.004 * np.cos(3 * th) + 0.002 * np.sin(z / 5) + 0.001 * rng.uniform(-1, 1, n)
    return np.column_stack([r * np.cos(th), r * np.sin(th), z]) + [100, 50, 20]


def ball(rng, n=400, cap_deg=180.0):
    ct = rng.uniform(np.cos(np.radians(cap_deg)), 1, n)
    st = np.sqrt(1 - ct ** 2)
    ph = rng.uniform(0, 2 * np.pi, n)
    u = np.column_stack([st * np.cos(ph), st * np.sin(ph), ct])
    return u * (25 + 0.003 * u[:, 0] * u[:, 1] + 0.001 * rng.uniform(-1, 1, n))[:, None]


def _colour_span(fig):
    cs = artist(fig, "surface")
    return float(cs.levels[0]), float(cs.levels[-1])


@pytest.mark.parametrize("method", ["minimum_zone", "maximum_inscribed",
                                    "minimum_circumscribed", "least_squares"])
def test_cylinder_map(tmp_path, method):
    pts = bore(np.random.default_rng(1))
    fit = gmpc.fit_cylinder(pts, method=method)
    fig = reports.plot_cylindricity(pts, fit=fit, path=tmp_path / "cyl.png")
    assert imread(tmp_path / "cyl.png").shape[2] in (3, 4)
    assert layout_problems(fig) == []
    ax = fig.axes[0]
    assert has_unit(ax.get_xlabel()) and has_unit(ax.get_ylabel())
    ang, z = artist(fig, "data").get_data()
    d = pts - fit.point
    height = d @ fit.axis
    np.testing.assert_allclose(np.sort(z), np.sort(height), atol=1e-9)
    assert ang.min() >= 0 and ang.max() < 360
    lo, hi = _colour_span(fig)
    assert abs((hi - lo) - fit.form_error * 1000) <= 1e-9 * fit.radius * 1000
    if fit.contacts:
        role = fit.contacts[0].role
        _, zc = artist(fig, f"contacts-{role}").get_data()
        want = [height[c.index] for c in fit.contacts if c.role == role]
        np.testing.assert_allclose(np.sort(zc), np.sort(want), atol=1e-9)


@pytest.mark.parametrize("cap", [180.0, 40.0])
def test_sphere_map(tmp_path, cap):
    pts = ball(np.random.default_rng(2), cap_deg=cap)
    fig = reports.plot_sphericity(pts, path=tmp_path / "sph.svg")
    assert (tmp_path / "sph.svg").read_text().lstrip().startswith("<?xml")
    assert layout_problems(fig) == []
    fit = gmpc.fit_sphere(pts, method="minimum_zone")
    lon, lat = artist(fig, "data").get_data()
    assert np.all(np.abs(lat) <= 90) and np.all(np.abs(lon) <= 180)
    # The angle of each point from the map's pole (latitude 90) is preserved.
    u = (pts - fit.center) / np.linalg.norm(pts - fit.center, axis=1)[:, None]
    if cap == 180.0:
        np.testing.assert_allclose(lat, np.degrees(np.arcsin(u[:, 2])), atol=1e-9)
    else:
        # The cap is centred: the angle from its mean direction is the angle from (0, 0).
        m = u.mean(axis=0) / np.linalg.norm(u.mean(axis=0))
        want = np.degrees(np.arccos(np.clip(u @ m, -1, 1)))
        got = np.degrees(np.arccos(np.cos(np.radians(lat)) * np.cos(np.radians(lon))))
        np.testing.assert_allclose(got, want, atol=1e-7)
    lo, hi = _colour_span(fig)
    assert abs((hi - lo) - fit.form_error * 1000) <= 1e-9


def _filled_fraction(fig, width, height):
    """The area the filled contours cover inside x in [0, width], over width * height."""
    total = 0.0
    for path in artist(fig, "surface").get_paths():
        for poly in path.to_polygons(closed_only=True):
            x, y = np.clip(poly[:, 0], 0.0, width), poly[:, 1]
            total += 0.5 * float(np.sum(x[:-1] * y[1:] - x[1:] * y[:-1]))
    return abs(total) / (width * height)


@pytest.mark.parametrize("arc_deg", [360, 180])
def test_the_map_covers_what_was_measured_and_nothing_else(arc_deg):
    # 3000 points: in a mesh built on degrees against millimetres every triangle is a
    # sliver and the border mask once emptied 84 % of a full bore's map; across a
    # half-bore's open side the map once showed colour where nothing was measured.
    rng = np.random.default_rng(5)
    pts = bore(rng, n=3000, arc=np.radians(arc_deg))
    fig = reports.plot_cylindricity(pts)
    _, z = artist(fig, "data").get_data()
    covered = _filled_fraction(fig, 360.0, float(np.ptp(z)))
    assert abs(covered - arc_deg / 360) <= 0.03, covered


def test_half_bore_map_and_bad_fit():
    pts = bore(np.random.default_rng(3), arc=np.pi)
    fig = reports.plot_cylindricity(pts)
    ang, _ = artist(fig, "data").get_data()
    assert np.ptp(ang) < 181
    with pytest.raises(InvalidInputError, match="fit was made to"):
        reports.plot_cylindricity(pts[:50], fit=gmpc.fit_cylinder(pts))
    with pytest.raises(InvalidInputError, match="method"):
        reports.plot_sphericity(ball(np.random.default_rng(1)), method="hull")
