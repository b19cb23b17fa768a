"""Compiled frame and summary around the small roundness kernel (`_minzone_kernels`).

`circle_frame` does for (n, 2) points what `Plane`, `kasa_start` and the cocircular
test do on numpy; `circle_summary` what `circle_result` computes (deviations in input
units, rms, arc coverage) and the contacts' condition number (`column_condition`).
Called around `_minzone_kernels.circle_zone` by `_minzone_small`. The shared helpers
live in `_minzone_kernel_common`, whose source is pinned below (numba's per-file cache
does not see changes to kernels that a kernel calls in another module). Imported
lazily (it imports numba).
"""

from __future__ import annotations

import math

import numpy as np

from ._jit import jit
from ._minzone_kernel_common import (
    condition as _condition,
)

# The helpers' source, pinned (see `_minzone_kernel_common`).
_PINNED = {"_minzone_kernel_common": "a7a73b5062fd"}

__all__ = ["circle_frame", "circle_summary"]

_EPS = 2.220446049250313e-16


@jit
def _kasa(q):
    """Algebraic centre, least squares of |q|^2 = 2 c.q + k by normal equations.

    q is centred and scaled, so they are well conditioned; Cramer's rule solves them.
    Returns (centre, ok).
    """
    a = np.zeros((3, 3))
    b = np.zeros(3)
    for i in range(q.shape[0]):
        x, y = q[i, 0], q[i, 1]
        s = x * x + y * y
        row = (x, y, 1.0)
        for j in range(3):
            b[j] += row[j] * s
            for k in range(3):
                a[j, k] += row[j] * row[k]
    det = _det3(a)
    out = np.zeros(2)
    if not abs(det) > 0.0:
        return out, False
    for col in range(2):
        m = a.copy()
        for j in range(3):
            m[j, col] = b[j]
        out[col] = 0.5 * _det3(m) / det
    return out, True


@jit
def _det3(m):
    return (m[0, 0] * (m[1, 1] * m[2, 2] - m[1, 2] * m[2, 1])
            - m[0, 1] * (m[1, 0] * m[2, 2] - m[1, 2] * m[2, 0])
            + m[0, 2] * (m[1, 0] * m[2, 1] - m[1, 1] * m[2, 0]))


@jit
def circle_frame(points):
    """`centre_and_scale`'s frame of (n, 2) points, the rounding tolerance and the start.

    Returns (status, centroid, scale, q, start, tol). Status 0: go on to the zone;
    otherwise numpy decides: 20 near the collinearity threshold (the squared ratio of
    the singular values within 1e4 of numpy's), 21 a singular Kasa system, 22 points
    cocircular to rounding (numpy's note), 23 fewer than 4 points.
    """
    n = points.shape[0]
    q = np.empty((n, 2))
    mx, my = 0.0, 0.0
    for i in range(n):
        q[i, 0] = points[i, 0] - points[0, 0]
        q[i, 1] = points[i, 1] - points[0, 1]
        mx += q[i, 0]
        my += q[i, 1]
    mx /= n
    my /= n
    ss = 0.0
    for i in range(n):
        q[i, 0] -= mx
        q[i, 1] -= my
        ss += q[i, 0] * q[i, 0] + q[i, 1] * q[i, 1]
    scale = math.sqrt(ss / n)
    if scale == 0.0:
        scale = 1.0
    sxx = sxy = syy = 0.0
    big = 0.0
    for i in range(n):
        q[i, 0] /= scale
        q[i, 1] /= scale
        sxx += q[i, 0] * q[i, 0]
        sxy += q[i, 0] * q[i, 1]
        syy += q[i, 1] * q[i, 1]
        big = max(big, abs(q[i, 0]), abs(q[i, 1]))
    centroid = np.array([points[0, 0] + mx, points[0, 1] + my])
    half, gap = 0.5 * (sxx + syy), math.hypot(0.5 * (sxx - syy), sxy)
    tol = 8 * 16.0 * _EPS * max(big, 2.0 ** -1000)
    c0 = np.zeros(2)
    if n < 4:
        return 23, centroid, scale, q, c0, tol
    if not half - gap > 1e-16 * (half + gap):
        return 20, centroid, scale, q, c0, tol
    c0, ok = _kasa(q)
    if not ok:
        return 21, centroid, scale, q, c0, tol
    lo, hi = math.inf, -math.inf
    for i in range(n):
        r = math.hypot(q[i, 0] - c0[0], q[i, 1] - c0[1])
        lo = min(lo, r)
        hi = max(hi, r)
    if hi - lo <= 4 * tol:
        return 22, centroid, scale, q, c0, tol
    return 0, centroid, scale, q, c0, tol


@jit
def circle_summary(q, c, r, idx, sgn, centroid, scale):
    """The result's numbers at centre c of the scaled points q (distances r).

    Returns (centre, deviations, info) in input units, with info = (radius, inner,
    outer, rms, arc coverage, condition), as `circle_result` computes them.
    """
    n = q.shape[0]
    u = np.empty((4, 2))
    for k in range(4):
        u[k, 0] = (q[idx[k], 0] - c[0]) / r[idx[k]]
        u[k, 1] = (q[idx[k], 1] - c[1]) / r[idx[k]]
    info = np.empty(6)
    jac = np.empty((4, 4))
    for k in range(4):
        jac[k, 0] = sgn[k]
        jac[k, 1] = -sgn[k] * u[k, 0]
        jac[k, 2] = -sgn[k] * u[k, 1]
        jac[k, 3] = 1.0
    info[5] = _condition(jac)
    rr = r * scale
    lo, hi = rr.min(), rr.max()
    radius = 0.5 * (lo + hi)
    dev = rr - radius
    ang = np.empty(n)
    for i in range(n):
        ang[i] = math.atan2(q[i, 1] - c[1], q[i, 0] - c[0]) % (2.0 * math.pi)
    ang.sort()
    widest = 2.0 * math.pi - (ang[-1] - ang[0])
    for i in range(1, n):
        widest = max(widest, ang[i] - ang[i - 1])
    info[0], info[1], info[2] = radius, lo, hi
    info[3] = math.sqrt((dev * dev).sum() / n)
    info[4] = 2.0 * math.pi - widest
    centre = np.array([centroid[0] + scale * c[0], centroid[1] + scale * c[1]])
    return centre, dev, info
