"""Compiled minimum circumscribed circle and sphere, with all the result's figures.

Built on the enclosing-ball kernels of `_ball_kernels` and the profile pass of
`_arc_kernels`; every figure goes into one output array (boxing small arrays costs
more than the whole fit on small inputs). Statuses: 0 done; 1 the data may be
collinear (circles) or collinear or coplanar (spheres), for the caller's careful path;
2 the input fails the fast path's check (`_kernel_linalg.checked`), and the full path
names the error; 3 no convergence.
"""

from __future__ import annotations

import math

import numpy as np

from ._arc_kernels import chord_cover, profile_pass
from ._ball_kernels import certified, deviations_into, enclose_from, moments, radii_into, seed
from ._jit import jit
from ._kernel_linalg import checked

__all__ = ["mcc_circle", "mcc_sphere", "CIRCLE_HEAD", "SPHERE_HEAD"]

# Output layouts: the head, then the n deviations (distance minus the radius).
#   circle: centre (2), inner and outer radius, rms, arc coverage, chord coverage (-1
#     when the arc spans a half turn or more), passes, certified, contacts (3; -1 unused);
#   sphere: centre (3), inner and outer radius, rms, passes, certified, contacts (4).
CIRCLE_HEAD = 12
SPHERE_HEAD = 12
# numba caches a kernel by its own file's stamp: these pins (SHA-256 prefixes of the
# sources this file compiles against, checked by tests/geometry/test_kernel_pins.py)
# make every edit there change this file too (see `_kernel_linalg`).
_PINNED = {
    "_arc_kernels": "81434fdd7227", "_ball_kernels": "4bb76cc6f9ce",
    "_kernel_linalg": "c9a80e60678a",
}


@jit
def _spans_plane(pts, support, r):
    """Whether three contacts form a triangle of height >= 1e-4 r.

    Then the data's singular values differ by less than 1e9 for any n up to 1e9
    (three points of height h spread any direction by h; all lie within 2 r), so they
    are not collinear in the sense of the careful check.
    """
    if support.size < 3:
        return False
    a, b, c = support[0], support[1], support[2]
    ux, uy = pts[b, 0] - pts[a, 0], pts[b, 1] - pts[a, 1]
    vx, vy = pts[c, 0] - pts[a, 0], pts[c, 1] - pts[a, 1]
    wx, wy = vx - ux, vy - uy
    longest = math.sqrt(max(ux * ux + uy * uy, vx * vx + vy * vy, wx * wx + wy * wy))
    return abs(ux * vy - uy * vx) / longest >= 1e-4 * r


@jit
def _nearly_collinear(pts):
    """Whether the centred Gram matrix's eigenvalues differ by more than 1e12."""
    _, s = moments(pts)
    a, b, cc = s[0, 0], s[0, 1], s[1, 1]
    lmax = 0.5 * (a + cc) + math.sqrt(0.25 * (a - cc) ** 2 + b * b)
    lmin = (a * cc - b * b) / lmax if lmax > 0.0 else 0.0
    return not lmin > 1e-12 * lmax


@jit
def _eig3(s):
    """Eigenvalues of a symmetric 3 x 3 matrix, decreasing (cyclic Jacobi)."""
    a = s.copy()
    for _ in range(50):
        off = a[0, 1] ** 2 + a[0, 2] ** 2 + a[1, 2] ** 2
        if off <= 1e-36 * (a[0, 0] ** 2 + a[1, 1] ** 2 + a[2, 2] ** 2) or off == 0.0:
            break
        for p, q in ((0, 1), (0, 2), (1, 2)):
            if a[p, q] == 0.0:
                continue
            theta = (a[q, q] - a[p, p]) / (2.0 * a[p, q])
            t = math.copysign(1.0, theta) / (abs(theta) + math.sqrt(theta * theta + 1.0))
            c = 1.0 / math.sqrt(t * t + 1.0)
            sn = t * c
            for k in range(3):  # columns p, q
                akp, akq = a[k, p], a[k, q]
                a[k, p], a[k, q] = c * akp - sn * akq, sn * akp + c * akq
            for k in range(3):  # rows p, q
                apk, aqk = a[p, k], a[q, k]
                a[p, k], a[q, k] = c * apk - sn * aqk, sn * apk + c * aqk
    w = np.array([a[0, 0], a[1, 1], a[2, 2]])
    w.sort()
    return w[::-1].copy()


@jit
def _spans_space(pts, support, r):
    """Whether four contacts form a tetrahedron of height >= 1e-4 r (see _spans_plane)."""
    if support.size < 4:
        return False
    a = support[0]
    u = np.empty((3, 3))
    for t in range(3):
        for k in range(3):
            u[t, k] = pts[support[t + 1], k] - pts[a, k]
    vol = abs(u[0, 0] * (u[1, 1] * u[2, 2] - u[1, 2] * u[2, 1])
              - u[0, 1] * (u[1, 0] * u[2, 2] - u[1, 2] * u[2, 0])
              + u[0, 2] * (u[1, 0] * u[2, 1] - u[1, 1] * u[2, 0]))
    # Twice the largest face area bounds the height: h >= vol / (largest face x 2).
    face = 0.0
    for i in range(4):
        for j in range(i + 1, 4):
            for k in range(j + 1, 4):
                p, q, s = support[i], support[j], support[k]
                x0, x1, x2 = (pts[q, 0] - pts[p, 0], pts[q, 1] - pts[p, 1],
                              pts[q, 2] - pts[p, 2])
                y0, y1, y2 = (pts[s, 0] - pts[p, 0], pts[s, 1] - pts[p, 1],
                              pts[s, 2] - pts[p, 2])
                c0, c1, c2 = x1 * y2 - x2 * y1, x2 * y0 - x0 * y2, x0 * y1 - x1 * y0
                face = max(face, math.sqrt(c0 * c0 + c1 * c1 + c2 * c2))
    return face > 0.0 and vol / face >= 1e-4 * r



@jit
def mcc_circle(pts, out, check, tol_rel):
    """The minimum circumscribed circle of (n, 2) points into `out` (CIRCLE_HEAD)."""
    if check and not checked(pts, 2):
        return 2
    origin = pts[0].copy()
    arg, big, kc = seed(pts, origin, True)
    c, r, support, passes = enclose_from(pts, origin, tol_rel * big, arg, 200)
    if passes < 0:
        return 3
    if not _spans_plane(pts, support, r):
        if _nearly_collinear(pts):
            return 1
    ok = certified(pts, origin, c, r, support, tol_rel * big)
    cx, cy = origin[0] + c[0], origin[1] + c[1]
    r_in, r_out, rms, cover = profile_pass(pts, cx, cy, out[CIRCLE_HEAD:])
    # Coverage about the circle through the points (algebraic fit), not about the
    # circumscribed centre, which always sees an arc's chord as a diameter.
    chord = chord_cover(pts[:, 0], pts[:, 1], origin[0] + kc[0], origin[1] + kc[1])
    out[0], out[1], out[2], out[3], out[4], out[5] = cx, cy, r_in, r_out, rms, cover
    out[6], out[7], out[8] = chord, passes, ok
    for a in range(3):
        out[9 + a] = support[a] if a < support.size else -1
    return 0


@jit
def mcc_sphere(pts, out, check, tol_rel):
    """The minimum circumscribed sphere of (n, 3) points into `out` (SPHERE_HEAD)."""
    if check and not checked(pts, 2):
        return 2
    origin = pts[0].copy()
    arg, big, _ = seed(pts, origin, False)
    c, r, support, passes = enclose_from(pts, origin, tol_rel * big, arg, 200)
    if passes < 0:
        return 3
    if not _spans_space(pts, support, r):
        _, s = moments(pts)
        w = _eig3(s)
        if not w[2] > 1e-12 * w[0]:
            return 1
    x0, x1, x2 = origin[0] + c[0], origin[1] + c[1], origin[2] + c[2]
    dev = out[SPHERE_HEAD:]
    lo, hi = radii_into(pts, x0, x1, x2, dev)
    ok = certified(pts, origin, c, r, support, tol_rel * big)
    rms = deviations_into(dev, hi)
    out[0], out[1], out[2], out[3], out[4], out[5] = x0, x1, x2, lo, hi, rms
    out[6], out[7] = passes, ok
    for a in range(4):
        out[8 + a] = support[a] if a < support.size else -1
    return 0
