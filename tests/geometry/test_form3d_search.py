"""An independent multi-start search never finds a better 3-D zone than gmpc's.

On random data (form errors of a few lobes plus noise, any orientation), Nelder-Mead
minimises the true criterion over the axis (a point and a direction) or the centre,
from the least-squares feature and from random starts around it; it shares no code with
gmpc's solvers. It must never beat gmpc by more than 1e-9 relative. The larger campaign
behind the figures in docs/form-evaluation.md is ``tests/geometry/form3d_campaign.py``.
"""

from __future__ import annotations

import numpy as np
import pytest

import gmpc

from ._form3d_cases import criterion, search_axis, search_centre
from ._minzone_cases import rotation3

CYL = {"mz": "minimum_zone", "mic": "maximum_inscribed", "mcc": "minimum_circumscribed"}


def random_cylinder(rng, n=80):
    phi = rng.uniform(0, 2 * np.pi, n)
    z = rng.uniform(-15, 15, n)
    r = 10 + 0.01 * np.cos(rng.integers(2, 6) * phi + rng.uniform(0, 6)) \
        + 0.005 * rng.uniform(-1, 1, n) + 0.002 * z / 15
    pts = np.column_stack([r * np.cos(phi), r * np.sin(phi), z])
    return pts @ rotation3(rng).T + rng.uniform(-500, 500, 3)


def random_sphere(rng, n=80):
    u = rng.normal(size=(n, 3))
    u /= np.linalg.norm(u, axis=1)[:, None]
    r = 25 + 0.01 * u[:, 0] * u[:, 1] + 0.005 * rng.uniform(-1, 1, n)
    return u * r[:, None] + rng.uniform(-500, 500, 3)


def random_line(rng, n=80):
    t = np.sort(rng.uniform(0, 100, n))
    pts = np.column_stack([t, 0.003 * np.sin(t / 9) + 0.002 * rng.normal(size=n),
                           0.002 * rng.normal(size=n)])
    return pts @ rotation3(rng).T + rng.uniform(-500, 500, 3)


def _value(fit, kind):
    return {"mz": fit.form_error, "mcc": fit.radius, "mic": -fit.radius}[kind]


@pytest.mark.parametrize("kind", sorted(CYL))
@pytest.mark.parametrize("seed", range(3))
def test_no_better_cylinder(kind, seed):
    rng = np.random.default_rng(500 + seed)
    pts = random_cylinder(rng)
    fit = gmpc.fit_cylinder(pts, method=CYL[kind])
    ls = gmpc.fit_cylinder(pts)
    mine = _value(fit, kind)
    # The criterion of gmpc's own axis, recomputed independently.
    d = pts - fit.point
    own = criterion(np.linalg.norm(np.cross(d, fit.axis), axis=1), kind)
    assert abs(own - mine) <= 1e-12 * fit.radius
    best = search_axis(pts, kind, ls.point, ls.axis, starts=5, spread=(0.02, 0.5),
                       rng=rng)
    assert best >= mine - 1e-9 * abs(mine), (best, mine)


@pytest.mark.parametrize("kind", ["mz", "mic"])
@pytest.mark.parametrize("seed", range(3))
def test_no_better_sphere(kind, seed):
    rng = np.random.default_rng(700 + seed)
    pts = random_sphere(rng)
    fit = gmpc.fit_sphere(pts, method=CYL[kind])
    mine = _value(fit, kind)
    own = criterion(np.linalg.norm(pts - fit.center, axis=1), kind)
    assert abs(own - mine) <= 1e-12 * fit.radius
    ls = gmpc.fit_sphere(pts)
    best = search_centre(pts, kind, ls.center, starts=5, spread=(0.02, 1.0),
                         rng=rng)
    assert best >= mine - 1e-9 * abs(mine), (best, mine)


@pytest.mark.parametrize("seed", range(3))
def test_no_better_line_in_space(seed):
    rng = np.random.default_rng(900 + seed)
    pts = random_line(rng)
    fit = gmpc.fit_line(pts, method="minimum_zone")
    assert fit.certified, fit.notes
    radius = 0.5 * fit.form_error
    ls = gmpc.fit_line(pts)
    best = search_axis(pts, "mcc", ls.point, ls.direction, starts=5,
                       spread=(0.002, 0.01), rng=rng)
    assert best >= radius - 1e-9 * radius, (best, radius)


def test_inscribed_cylinder_steps_out_of_the_region_only_on_every_point():
    # Three lobed sections of a bore leaning 0.05 degrees (240 points each): the local
    # solver's working set once let a step run out of the feasible region and the fit
    # called a closed bore "not bounding an inscribed cylinder". A step that leaves the
    # region must improve on every point; here the missing points join the working set.
    th = np.radians(0.05)
    ax = np.array([np.sin(th), 0.0, np.cos(th)])
    e1 = np.cross(ax, [0.0, 1.0, 0.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(ax, e1)
    t = np.linspace(0, 2 * np.pi, 240, endpoint=False)
    phases = [(4.987649007986767, 0.3763075354246095), (4.952926880361335, 0.9870435988446078),
              (2.250881978979851, 1.9004289993417858)]
    pts = []
    for z, (p3, p5) in zip((-0.3, -0.6, -0.9), phases, strict=True):
        r = 1.5 + 0.0004 * np.cos(3 * t + p3) + 0.0002 * np.cos(5 * t + p5)
        c = np.array([2.0, 1.5, 0.0]) + z * ax
        pts.append(c + r[:, None] * (np.cos(t)[:, None] * e1 + np.sin(t)[:, None] * e2))
    pts = np.vstack(pts)
    fit = gmpc.fit_cylinder(pts, method="maximum_inscribed")
    assert fit.certified

    def inradius(point, axis):
        axis = axis / np.linalg.norm(axis)
        return np.linalg.norm(np.cross(pts - point, axis), axis=1).min()

    assert inradius(fit.point, fit.axis) >= fit.radius - 1e-12
    # No nearby axis holds a larger empty cylinder (a check independent of the proof).
    rng = np.random.default_rng(0)
    for _ in range(300):
        step = 10 ** rng.uniform(-7, -3)
        moved = inradius(fit.point + step * rng.normal(size=3),
                         fit.axis + step * rng.normal(size=3))
        assert moved <= fit.radius + 1e-12
