"""The smallest enclosing circle inside the cylinder direction search, on nearly
coincident projected points (two rings of a shaft seen almost along its axis).

Found by i17c: 24 points (two rings of 12 at radius 6, rotated and shifted up to 800,
noise 0.002) made the circle through two nearly coincident support points miss one of
them by its own rounding; that point was taken for an outside one and the support
update raised a raw TypeError. Reference: an independent Nelder-Mead search over axis
directions, each scored by the smallest enclosing circle of the projected points.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import minimize

import gmpc
from gmpc.geometry._minzone_circle import _min_ball

from ..gdt._parts import move, ring, rotation


def _shafts(n):
    rng = np.random.default_rng(20261217)
    for _ in range(n):
        rot, shift = rotation(rng), rng.uniform(-800, 800, 3)
        pts = move(np.vstack([ring((30, 40), 6, z) for z in (3, 12)]), rot, shift)
        yield pts + rng.normal(scale=0.002, size=(24, 3))


def _radius_along(p, d):
    d = d / np.linalg.norm(d)
    a = np.cross(d, [1.0, 0.0, 0.0] if abs(d[0]) < 0.9 else [0.0, 1.0, 0.0])
    a /= np.linalg.norm(a)
    w = np.column_stack([p @ a, p @ np.cross(d, a)])
    return _min_ball(w, 1e-13)[1]


def test_nearly_coincident_support_points_do_not_break_the_circle():
    rng = np.random.default_rng(1)
    for k, pts in enumerate(_shafts(12)):
        fit = gmpc.fit_cylinder(pts, method="minimum_circumscribed")
        p = pts - pts.mean(axis=0)
        independent = min(
            minimize(lambda x, p=p: _radius_along(p, x), fit.axis + 0.02 * rng.normal(size=3),
                     method="Nelder-Mead", options={"xatol": 1e-12, "fatol": 1e-14,
                                                    "maxiter": 4000}).fun
            for _ in range(4))
        # Every point is held, and no direction found independently does better.
        assert fit.radius >= independent - 1e-9, k
        assert fit.radius <= independent + 1e-9, k
        assert fit.certified or any("locally optimal" in n for n in fit.notes), k
