"""3-D zones with a known optimum: gmpc returns the constructed zone to 1e-9 relative.

The data (``_form3d_cases``) put contacts on the zone's surfaces with positive
multipliers, so the constructed feature satisfies the optimality condition by
construction; every other point lies strictly inside. Each set is moved by a random
rotation and an offset of up to 1000 (input units, as CMM coordinates in mm).
"""

from __future__ import annotations

import numpy as np
import pytest

import gmpc

from ._form3d_cases import constructed_cylinder, constructed_line, constructed_sphere

OFFSETS = [(0.0, 0.0, 0.0), (250.0, -400.0, 120.0), (1000.0, 1000.0, -1000.0)]
CYL = {"mz": "minimum_zone", "mic": "maximum_inscribed", "mcc": "minimum_circumscribed"}


def _check(fit, value, contacts, kind):
    got = fit.form_error if kind == "mz" else fit.radius
    assert abs(got - value) <= 1e-9 * value, (got, value)
    assert fit.certified, fit.notes
    assert set(contacts) <= {c.index for c in fit.contacts}


@pytest.mark.parametrize("kind", sorted(CYL))
@pytest.mark.parametrize("offset", OFFSETS)
@pytest.mark.parametrize("seed", [1, 2, 3])
def test_cylinder_returns_the_constructed_zone(kind, offset, seed):
    rng = np.random.default_rng(1000 * seed + len(kind))
    pts, value, contacts = constructed_cylinder(rng, kind, offset=offset)
    fit = gmpc.fit_cylinder(pts, method=CYL[kind])
    _check(fit, value, contacts, kind)
    roles = {c.role for c in fit.contacts}
    assert roles == {"mz": {"outer", "inner"}, "mic": {"inner"}, "mcc": {"outer"}}[kind]


@pytest.mark.parametrize("kind", sorted(CYL))
def test_short_cylinder_returns_the_constructed_zone(kind):
    # Length 6 against a diameter of 20: the axis direction is set by short levers.
    rng = np.random.default_rng(77)
    pts, value, contacts = constructed_cylinder(rng, kind, length=6.0, offset=(5, 6, 7))
    _check(gmpc.fit_cylinder(pts, method=CYL[kind]), value, contacts, kind)


@pytest.mark.parametrize("offset", OFFSETS)
@pytest.mark.parametrize("seed", [1, 2, 3])
def test_line_in_space_returns_the_constructed_zone(offset, seed):
    rng = np.random.default_rng(seed)
    pts, diameter, contacts = constructed_line(rng, offset=offset)
    fit = gmpc.fit_line(pts, method="minimum_zone")
    assert abs(fit.form_error - diameter) <= 1e-9 * diameter
    assert fit.certified, fit.notes
    assert set(contacts) <= {c.index for c in fit.contacts}
    assert fit.normal is None and fit.deviations.min() >= 0
    # .point and .direction are the zone's axis: the points' distances from that line,
    # recomputed here, are the deviations (to the rounding of coordinates up to 1000
    # mm, about 1e-13), and twice the largest is the zone.
    dist = np.linalg.norm(np.cross(pts - fit.point, fit.direction), axis=1)
    assert abs(np.linalg.norm(fit.direction) - 1) <= 1e-15
    assert np.abs(dist - fit.deviations).max() <= 1e-12
    assert abs(2 * dist.max() - fit.form_error) <= 1e-9 * diameter


@pytest.mark.parametrize("kind", ["mz", "mic"])
@pytest.mark.parametrize("offset", OFFSETS)
@pytest.mark.parametrize("seed", [1, 2, 3])
def test_sphere_returns_the_constructed_zone(kind, offset, seed):
    rng = np.random.default_rng(10 * seed + len(kind))
    pts, value, contacts = constructed_sphere(rng, kind, offset=offset)
    fit = gmpc.fit_sphere(pts, method=CYL[kind])
    _check(fit, value, contacts, kind)
