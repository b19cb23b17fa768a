"""Compiled least-squares line (2-D, 3-D) and plane for small point sets.

The principal-axis fits of `_leastsq`, step for step, as loops with the sums kept in
scalars: a fit of 100 points costs a few microseconds. Each kernel writes every
figure of its result into one output array (boxing several small arrays costs more
than the fit itself) and returns a status: 0 done; 1 the input needs a branch only
the numpy path has (a plane near the collinear threshold), which then decides and
raises as before; 2 the input fails the fast path's check (`_kernel_linalg.checked`),
and the full path names the error.
"""

from __future__ import annotations

import math

import numpy as np

from ._jit import jit
from ._kernel_linalg import (
    COORDINATE_LIMIT,
    EXTENT_FLOOR,
    centre,
    checked,
    derived,
    norm,
    orient,
    quad,
    sym_eig,
)

__all__ = ["line_fit", "plane_fit", "LINE_HEAD", "PLANE_HEAD"]

# is_thin's quick test for planes (see _leastsq_kernels).
_THIN_QUICK = (1e3 * 1e-10) ** 2
# The output layouts: the head (fixed figures), then the n deviations.
#   line, d = 2 or 3: point (d), direction (d), normal (d; 2-D only), covariance
#     (m x m, m = 2 (d = 2) or 4), form error, rms, condition, has-covariance, certified;
#   plane: point (3), normal (3), covariance (3 x 3), least and greatest deviation, rms,
#     condition, has-covariance, certified.
LINE_HEAD = (0, 0, 15, 30)
PLANE_HEAD = 21
# numba caches a kernel by its own file's stamp: this pin (the SHA-256 prefix of the
# source this file compiles against, checked by tests/geometry/test_kernel_pins.py)
# makes every edit there change this file too (see `_kernel_linalg`).
_PINNED = {"_kernel_linalg": "c9a80e60678a"}


@jit
def _gram(q):
    """The Gram matrix of the centred rows, summed in scalars (d = 2 or 3)."""
    n, d = q.shape
    g00 = g01 = g02 = g11 = g12 = g22 = 0.0
    if d == 2:
        for i in range(n):
            x = q[i, 0]
            y = q[i, 1]
            g00 += x * x
            g01 += x * y
            g11 += y * y
    else:
        for i in range(n):
            x = q[i, 0]
            y = q[i, 1]
            z = q[i, 2]
            g00 += x * x
            g01 += x * y
            g02 += x * z
            g11 += y * y
            g12 += y * z
            g22 += z * z
    g = np.empty((d, d))
    g[0, 0] = g00
    g[0, 1] = g[1, 0] = g01
    g[1, 1] = g11
    if d == 3:
        g[0, 2] = g[2, 0] = g02
        g[1, 2] = g[2, 1] = g12
        g[2, 2] = g22
    return g


@jit
def _along(q, v, out):
    """out_i = q_i . v."""
    n, d = q.shape
    for i in range(n):
        s = 0.0
        for k in range(d):
            s += q[i, k] * v[k]
        out[i] = s


@jit
def _line2(points, out, check):
    """The 2-D line of `line_fit` in four passes with every sum in a scalar.

    The same steps as the general kernel (centroid, principal axis of the Gram
    matrix, one tilt correction, orientation, deviations, normal equations), with the
    centred coordinates recomputed in each pass instead of stored and the 2 x 2
    eigenproblem and inverse in closed form. With `check`, the first pass also makes
    the checks of `checked(points, 2)`: a positive extent proves two distinct rows.
    """
    n = points.shape[0]
    r0 = points[0, 0]
    r1 = points[0, 1]
    m0 = m1 = 0.0
    ok = True
    l0 = l1 = h0 = h1 = 0.0
    for i in range(n):
        x, y = points[i, 0], points[i, 1]
        ok &= (abs(x) <= COORDINATE_LIMIT) & (abs(y) <= COORDINATE_LIMIT)
        e0, e1 = x - r0, y - r1
        l0, h0 = min(l0, e0), max(h0, e0)
        l1, h1 = min(l1, e1), max(h1, e1)
        m0 += e0
        m1 += e1
    if check and not (ok and max(h0 - l0, h1 - l1) >= EXTENT_FLOOR):
        return 2
    m0 /= n
    m1 /= n
    g00 = g01 = g11 = 0.0
    for i in range(n):
        x = (points[i, 0] - r0) - m0
        y = (points[i, 1] - r1) - m1
        g00 += x * x
        g01 += x * y
        g11 += y * y
    # Principal axis: angle half atan2(2 g01, g00 - g11); eigenvalues from the trace
    # and the determinant (the small one as det / large, free of cancellation).
    half = 0.5 * (g00 + g11)
    w0 = half + math.hypot(0.5 * (g00 - g11), g01)
    w1 = (g00 * g11 - g01 * g01) / w0 if w0 > 0.0 else 0.0
    theta = 0.5 * math.atan2(2.0 * g01, g00 - g11)
    a0 = math.cos(theta)
    a1 = math.sin(theta)
    # Tilt toward the normal axis (-a1, a0) by (s . r) / (s . s), s the projections.
    ss = sn = 0.0
    for i in range(n):
        x = (points[i, 0] - r0) - m0
        y = (points[i, 1] - r1) - m1
        t = x * a0 + y * a1
        ss += t * t
        sn += (y * a0 - x * a1) * t  # (normal axis . q) (direction . q)
    c0, c1 = a0, a1
    if ss > 0.0:
        t = sn / ss
        c0 -= t * a1
        c1 += t * a0
        size = math.hypot(c0, c1)
        c0 /= size
        c1 /= size
    # orient_along(direction, last - first), by the largest component when square.
    dot = c0 * (points[n - 1, 0] - points[0, 0]) + c1 * (points[n - 1, 1] - points[0, 1])
    if dot < 0.0 or (dot == 0.0 and (c1 if abs(c1) > abs(c0) else c0) < 0.0):
        c0 = -c0
        c1 = -c1
    dev = out[15:]
    sa = sd = ad = rr = 0.0
    lo = math.inf
    hi = -math.inf
    for i in range(n):
        x = (points[i, 0] - r0) - m0
        y = (points[i, 1] - r1) - m1
        t = x * c0 + y * c1  # the numpy path's `along`: along the final direction
        e = y * c0 - x * c1
        dev[i] = e
        sa += t
        sd += e
        ad += t * e
        rr += e * e
        lo = min(lo, e)
        hi = max(hi, e)
    scale = math.sqrt((g00 + g11) / n)
    if scale == 0.0:
        scale = 1.0
    # J^T J = [[n, -sa], [-sa, ss]] and J^T r = (-sd, ad): covariance and certificate.
    det = n * ss - sa * sa
    has_cov = n > 2 and det != 0.0
    if has_cov:
        f = rr / (n - 2) / det
        out[6] = f * ss
        out[7] = out[8] = f * sa
        out[9] = f * n
    slack = 1e-9 * math.sqrt(rr) + 64.0 * 2.220446049250313e-16 * scale * math.sqrt(n)
    certified = abs(sd) <= math.sqrt(n) * slack and abs(ad) <= math.sqrt(ss) * slack
    out[0] = r0 + m0
    out[1] = r1 + m1
    out[2] = c0
    out[3] = c1
    out[4] = -c1
    out[5] = c0
    gap = w0 - w1
    out[10] = hi - lo
    out[11] = math.sqrt(rr / n)
    out[12] = math.inf if gap <= 0.0 else w0 / gap
    out[13] = has_cov
    out[14] = certified
    return 0


@jit(hold_gil=True)  # small fits only (SMALL points at most)
def line_fit(points, out, check):
    """Least-squares line of (n, d) points into `out` (see LINE_HEAD); the status."""
    n, d = points.shape
    if d == 2:
        return _line2(points, out, check)
    if check and not checked(points, 2):
        return 2
    dev = out[LINE_HEAD[3]:]
    q = np.empty((n, 3))
    centroid, _ = centre(points, False, q)
    g = _gram(q)
    w, axes = sym_eig(g)
    direction = out[3:6]
    direction[:] = axes[0]
    along = np.empty(n)
    _along(q, direction, along)
    # Tilt the direction toward each perpendicular axis by (s . r_i) / (s . s).
    ss = 0.0
    for i in range(n):
        ss += along[i] * along[i]
    if ss > 0.0:
        for j in range(1, 3):
            t = 0.0
            for i in range(n):
                t += (q[i, 0] * axes[j, 0] + q[i, 1] * axes[j, 1]
                      + q[i, 2] * axes[j, 2]) * along[i]
            t /= ss
            for k in range(3):
                direction[k] += t * axes[j, k]
        size = norm(direction)
        for k in range(3):
            direction[k] /= size
        _along(q, direction, along)
    # orient_along(direction, last - first), by the largest component when square.
    dot = 0.0
    for k in range(3):
        dot += direction[k] * (points[n - 1, k] - points[0, k])
    if dot == 0.0:
        orient(direction)
    elif dot < 0.0:
        for k in range(3):
            direction[k] = -direction[k]
    if (direction[0] * axes[0, 0] + direction[1] * axes[0, 1]
            + direction[2] * axes[0, 2]) < 0.0:
        for i in range(n):
            along[i] = -along[i]
    scale = math.sqrt((g[0, 0] + g[1, 1] + g[2, 2]) / n)
    if scale == 0.0:
        scale = 1.0
    sa = 0.0
    for i in range(n):
        sa += along[i]
    e1 = np.empty(3)
    e2 = np.empty(3)
    c = axes[2]
    e1[0] = direction[1] * c[2] - direction[2] * c[1]
    e1[1] = direction[2] * c[0] - direction[0] * c[2]
    e1[2] = direction[0] * c[1] - direction[1] * c[0]
    size = norm(e1)
    for k in range(3):
        e1[k] /= size
    e2[0] = direction[1] * e1[2] - direction[2] * e1[1]
    e2[1] = direction[2] * e1[0] - direction[0] * e1[2]
    e2[2] = direction[0] * e1[1] - direction[1] * e1[0]
    s1 = s2 = a1 = a2 = rr = big = 0.0
    for i in range(n):
        r1 = q[i, 0] * e1[0] + q[i, 1] * e1[1] + q[i, 2] * e1[2]
        r2 = q[i, 0] * e2[0] + q[i, 1] * e2[1] + q[i, 2] * e2[2]
        s1 += r1
        s2 += r2
        a1 += along[i] * r1
        a2 += along[i] * r2
        rr += r1 * r1 + r2 * r2
        dev[i] = math.sqrt(r1 * r1 + r2 * r2)
        big = max(big, dev[i])
    # Two independent orthogonal residual components per point, each with the
    # Jacobian [-1, s] of a 2-D line.
    a = np.zeros((4, 4))
    a[0, 0] = a[1, 1] = n
    a[2, 2] = a[3, 3] = ss
    a[0, 2] = a[2, 0] = a[1, 3] = a[3, 1] = -sa
    grad = np.empty(4)
    grad[0] = -s1
    grad[1] = -s2
    grad[2] = a1
    grad[3] = a2
    cov = out[9:25].reshape((4, 4))
    has_cov, _, certified = derived(a, grad, rr, 2 * n, scale, 4, cov, False)
    rr = 0.0
    for i in range(n):
        rr += dev[i] * dev[i]
    for k in range(3):
        out[k] = centroid[k]
    gap = w[0] - w[1]
    out[25] = 2.0 * big
    out[26] = math.sqrt(rr / n)
    out[27] = math.inf if gap <= 0.0 else w[0] / gap
    out[28] = has_cov
    out[29] = certified
    return 0


@jit(hold_gil=True)  # small fits only (SMALL points at most)
def plane_fit(points, out, check):
    """Least-squares plane of (n, 3) points into `out` (see PLANE_HEAD); the status.

    Four passes with the sums in scalars; the centred coordinates are recomputed in
    each pass instead of stored.
    """
    n = points.shape[0]
    if check and not checked(points, 3):
        return 2
    dev = out[PLANE_HEAD:]
    r0, r1, r2 = points[0, 0], points[0, 1], points[0, 2]
    m0 = m1 = m2 = 0.0
    for i in range(n):
        m0 += points[i, 0] - r0
        m1 += points[i, 1] - r1
        m2 += points[i, 2] - r2
    m0 /= n
    m1 /= n
    m2 /= n
    g00 = g01 = g02 = g11 = g12 = g22 = 0.0
    for i in range(n):
        x = (points[i, 0] - r0) - m0
        y = (points[i, 1] - r1) - m1
        z = (points[i, 2] - r2) - m2
        g00 += x * x
        g01 += x * y
        g02 += x * z
        g11 += y * y
        g12 += y * z
        g22 += z * z
    gm = np.empty((3, 3))
    gm[0, 0], gm[0, 1], gm[0, 2] = g00, g01, g02
    gm[1, 0], gm[1, 1], gm[1, 2] = g01, g11, g12
    gm[2, 0], gm[2, 1], gm[2, 2] = g02, g12, g22
    w, axes = sym_eig(gm)
    if w[1] <= _THIN_QUICK * w[0]:
        return 1
    # One Gauss-Newton step on the two tilts, with residuals evaluated on the data.
    n0, n1, n2 = axes[2, 0], axes[2, 1], axes[2, 2]
    d0 = d1 = d2 = 0.0
    for i in range(n):
        x = (points[i, 0] - r0) - m0
        y = (points[i, 1] - r1) - m1
        z = (points[i, 2] - r2) - m2
        s = x * n0 + y * n1 + z * n2
        d0 += x * s
        d1 += y * s
        d2 += z * s
    normal = out[3:6]
    normal[:] = axes[2]
    for j in range(2):
        uu = quad(axes[j], gm, axes[j])
        if uu > 0.0:
            t = (axes[j, 0] * d0 + axes[j, 1] * d1 + axes[j, 2] * d2) / uu
            for k in range(3):
                normal[k] -= t * axes[j, k]
    size = norm(normal)
    for k in range(3):
        normal[k] /= size
    e1 = np.empty(3)
    e2 = np.empty(3)
    t = axes[0, 0] * normal[0] + axes[0, 1] * normal[1] + axes[0, 2] * normal[2]
    for k in range(3):
        e1[k] = axes[0, k] - t * normal[k]
    size = norm(e1)
    for k in range(3):
        e1[k] /= size
    orient(e1)  # as the numpy path: the eigenvector's sign is arbitrary
    e2[0] = normal[1] * e1[2] - normal[2] * e1[1]
    e2[1] = normal[2] * e1[0] - normal[0] * e1[2]
    e2[2] = normal[0] * e1[1] - normal[1] * e1[0]
    orient(normal)
    n0, n1, n2 = normal[0], normal[1], normal[2]
    sdev = d0 = d1 = d2 = u0 = u1 = u2 = rr = 0.0
    lo = math.inf
    hi = -math.inf
    for i in range(n):
        x = (points[i, 0] - r0) - m0
        y = (points[i, 1] - r1) - m1
        z = (points[i, 2] - r2) - m2
        s = x * n0 + y * n1 + z * n2
        dev[i] = s
        sdev += s
        rr += s * s
        lo = min(lo, s)
        hi = max(hi, s)
        d0 += x * s
        d1 += y * s
        d2 += z * s
        u0 += x
        u1 += y
        u2 += z
    a = np.empty((3, 3))
    a[0, 0] = n
    a[0, 1] = a[1, 0] = -(e1[0] * u0 + e1[1] * u1 + e1[2] * u2)
    a[0, 2] = a[2, 0] = -(e2[0] * u0 + e2[1] * u1 + e2[2] * u2)
    a[1, 1] = quad(e1, gm, e1)
    a[1, 2] = a[2, 1] = quad(e1, gm, e2)
    a[2, 2] = quad(e2, gm, e2)
    grad = np.empty(3)
    grad[0] = -sdev
    grad[1] = e1[0] * d0 + e1[1] * d1 + e1[2] * d2
    grad[2] = e2[0] * d0 + e2[1] * d1 + e2[2] * d2
    scale = math.sqrt((g00 + g11 + g22) / n)
    if scale == 0.0:
        scale = 1.0
    cov = out[6:15].reshape((3, 3))
    has_cov, _, certified = derived(a, grad, rr, n, scale, 3, cov, False)
    out[0] = r0 + m0
    out[1] = r1 + m1
    out[2] = r2 + m2
    gap = w[1] - w[2]
    out[15] = lo
    out[16] = hi
    out[17] = math.sqrt(rr / n)
    out[18] = math.inf if gap <= 0.0 else w[0] / gap
    out[19] = has_cov
    out[20] = certified
    return 0
