"""Compiled kernels for the smallest enclosing circle and sphere.

Imported lazily (it loads numba through `_jit`). Coordinates are taken relative to an
origin the caller passes (the centroid), so every squared distance is formed from
differences of the size of the data's spread, never of its distance from the origin.

numba keys a kernel's disk cache on its own file only, so the kernels here call no
compiled function of another module; `_mcc_kernels`, which builds on them, pins this
file's source (see `_kernel_linalg`).
"""

from __future__ import annotations

import math

import numpy as np

from ._jit import jit

__all__ = ["enclose", "enclose_from", "support_rows", "regrown", "moments",
           "support_weights", "hull_certificate",
           "certified", "seed", "radii", "radii_into", "deviations_into"]


@jit
def _at(pts, i, k, d):
    """pts[i, k], or 0 for the missing third coordinate of 2-D points."""
    return pts[i, k] if k < d else 0.0


@jit
def moments(pts):
    """Centroid and centred scatter matrix of (n, 2) or (n, 3) points, in two passes.

    The first pass averages offsets from the first point (so rounding is relative to
    the spread); the second sums centred products and corrects the centroid by the
    mean of the centred offsets. Scalar accumulators (not arrays) keep the loops in
    registers.
    """
    n, d = pts.shape
    r0, r1, r2 = pts[0, 0], pts[0, 1], _at(pts, 0, 2, d)
    a0 = a1 = a2 = 0.0
    for i in range(n):
        a0 += pts[i, 0] - r0
        a1 += pts[i, 1] - r1
        a2 += _at(pts, i, 2, d) - r2
    c0, c1, c2 = r0 + a0 / n, r1 + a1 / n, r2 + a2 / n
    m0 = m1 = m2 = s00 = s01 = s02 = s11 = s12 = s22 = 0.0
    for i in range(n):
        e0, e1, e2 = pts[i, 0] - c0, pts[i, 1] - c1, _at(pts, i, 2, d) - c2
        m0 += e0
        m1 += e1
        m2 += e2
        s00 += e0 * e0
        s01 += e0 * e1
        s02 += e0 * e2
        s11 += e1 * e1
        s12 += e1 * e2
        s22 += e2 * e2
    full = np.array([[s00 - m0 * m0 / n, s01 - m0 * m1 / n, s02 - m0 * m2 / n],
                     [s01 - m0 * m1 / n, s11 - m1 * m1 / n, s12 - m1 * m2 / n],
                     [s02 - m0 * m2 / n, s12 - m1 * m2 / n, s22 - m2 * m2 / n]])
    c = np.array([c0 + m0 / n, c1 + m1 / n, c2 + m2 / n])
    return c[:d].copy(), full[:d, :d].copy()


@jit
def _d2(pts, i, d, x0, x1, x2):
    """Squared distance from row i to (x0, x1, x2) (the third ignored for 2-D)."""
    t0, t1 = pts[i, 0] - x0, pts[i, 1] - x1
    if d == 2:
        return t0 * t0 + t1 * t1
    t2 = pts[i, 2] - x2
    return t0 * t0 + t1 * t1 + t2 * t2


@jit
def _d2_from(pts, i, origin, c):
    """Squared distance from row i to origin + c, from the offsets (p - origin) - c.

    Not p - (origin + c): the centre's rounding in input coordinates (an ulp of 1e6 is
    1e-10) would swamp the rounding allowance of a small feature far from the origin.
    """
    s = 0.0
    for k in range(pts.shape[1]):
        t = (pts[i, k] - origin[k]) - c[k]
        s += t * t
    return s


# --- balls through at most d + 1 boundary points -------------------------------------
# Centres are carried as three scalars (the third 0 for circles): small arrays here
# would live in memory and cost more than the arithmetic.

@jit
def _row(w, i, d):
    return w[i, 0], w[i, 1], (w[i, 2] if d == 3 else 0.0)


@jit
def _outside(w, i, d, c0, c1, c2, r, tol):
    x0, x1, x2 = _row(w, i, d)
    t0, t1, t2 = x0 - c0, x1 - c1, x2 - c2
    lim = r + tol
    return t0 * t0 + t1 * t1 + t2 * t2 > lim * lim


@jit
def _diametral(w, i, j, d):
    a0, a1, a2 = _row(w, i, d)
    b0, b1, b2 = _row(w, j, d)
    t0, t1, t2 = 0.5 * (b0 - a0), 0.5 * (b1 - a1), 0.5 * (b2 - a2)
    return a0 + t0, a1 + t1, a2 + t2, math.sqrt(t0 * t0 + t1 * t1 + t2 * t2)


@jit
def _sq(w, i, j, d):
    """Squared distance between rows i and j."""
    s = 0.0
    for k in range(d):
        t = w[i, k] - w[j, k]
        s += t * t
    return s


@jit
def _circumball3(w, i, j, k, d):
    """Ball with rows i, j, k on its boundary, centred in their plane; r = -1 if collinear.

    Solved from the vertex opposite the longest side: from another vertex of a thin
    triangle the edge vectors are nearly parallel and the centre loses digits.
    """
    ij = _sq(w, i, j, d)
    jk = _sq(w, j, k, d)
    ki = _sq(w, k, i, d)
    if ij >= jk and ij >= ki:  # k is opposite the longest side
        i, k = k, i
    elif ki >= jk:  # j is
        i, j = j, i
    p0, p1, p2 = _row(w, i, d)
    q0, q1, q2 = _row(w, j, d)
    s0, s1, s2 = _row(w, k, d)
    a0, a1, a2 = q0 - p0, q1 - p1, q2 - p2
    b0, b1, b2 = s0 - p0, s1 - p1, s2 - p2
    aa = a0 * a0 + a1 * a1 + a2 * a2
    ab = a0 * b0 + a1 * b1 + a2 * b2
    bb = b0 * b0 + b1 * b1 + b2 * b2
    det = aa * bb - ab * ab
    if not det > 1e-28 * aa * bb:
        return p0, p1, p2, -1.0
    l1 = 0.5 * bb * (aa - ab) / det
    l2 = 0.5 * aa * (bb - ab) / det
    o0, o1, o2 = l1 * a0 + l2 * b0, l1 * a1 + l2 * b1, l1 * a2 + l2 * b2
    return p0 + o0, p1 + o1, p2 + o2, math.sqrt(o0 * o0 + o1 * o1 + o2 * o2)


@jit
def _circumball4(w, i, j, k, m):
    """Sphere through four 3-D rows (relative to row i, Cramer's rule); r = -1 if coplanar."""
    p0, p1, p2 = w[i, 0], w[i, 1], w[i, 2]
    ax, ay, az = w[j, 0] - p0, w[j, 1] - p1, w[j, 2] - p2
    bx, by, bz = w[k, 0] - p0, w[k, 1] - p1, w[k, 2] - p2
    cx, cy, cz = w[m, 0] - p0, w[m, 1] - p1, w[m, 2] - p2
    # Rows a, b, c; right-hand side half the squared lengths.
    ra = 0.5 * (ax * ax + ay * ay + az * az)
    rb = 0.5 * (bx * bx + by * by + bz * bz)
    rc = 0.5 * (cx * cx + cy * cy + cz * cz)
    # Cofactors: b x c, c x a, a x b.
    bcx, bcy, bcz = by * cz - bz * cy, bz * cx - bx * cz, bx * cy - by * cx
    cax, cay, caz = cy * az - cz * ay, cz * ax - cx * az, cx * ay - cy * ax
    abx, aby, abz = ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx
    det = ax * bcx + ay * bcy + az * bcz
    if not abs(det) > 1e-14 * math.sqrt(ra * rb * rc) * 8.0:
        return p0, p1, p2, -1.0
    ux = (ra * bcx + rb * cax + rc * abx) / det
    uy = (ra * bcy + rb * cay + rc * aby) / det
    uz = (ra * bcz + rb * caz + rc * abz) / det
    return p0 + ux, p1 + uy, p2 + uz, math.sqrt(ux * ux + uy * uy + uz * uz)


@jit
def _widest_pair(w, idx, d):
    """Largest diametral ball of the given rows: for degenerate boundary sets."""
    best = (0.0, 0.0, 0.0, -1.0)
    for a in range(idx.size):
        for b in range(a + 1, idx.size):
            ball = _diametral(w, idx[a], idx[b], d)
            if ball[3] > best[3]:
                best = ball
    return best


@jit
def _welzl(w, m, tol, support):
    """Smallest ball of the first m rows of w (iterative Welzl, boundary sets <= d + 1).

    Exact in exact arithmetic for any order; `support` receives the boundary rows
    (-1 for unused slots). Returns (centre, radius).
    """
    d = w.shape[1]
    c0, c1, c2 = _row(w, 0, d)
    r = 0.0
    support[:] = -1
    support[0] = 0
    for i in range(1, m):
        if not _outside(w, i, d, c0, c1, c2, r, tol):
            continue
        c0, c1, c2 = _row(w, i, d)
        r = 0.0
        support[:] = -1
        support[0] = i
        for j in range(i):
            if not _outside(w, j, d, c0, c1, c2, r, tol):
                continue
            c0, c1, c2, r = _diametral(w, i, j, d)
            support[:] = -1
            support[0], support[1] = i, j
            for k in range(j):
                if not _outside(w, k, d, c0, c1, c2, r, tol):
                    continue
                c0, c1, c2, r = _circumball3(w, i, j, k, d)
                if r < 0.0:
                    c0, c1, c2, r = _widest_pair(w, np.array([i, j, k]), d)
                support[:] = -1
                support[0], support[1], support[2] = i, j, k
                if d < 3:
                    continue
                for q in range(k):
                    if not _outside(w, q, d, c0, c1, c2, r, tol):
                        continue
                    c0, c1, c2, r = _circumball4(w, i, j, k, q)
                    if r < 0.0:
                        c0, c1, c2, r = _widest_pair(w, np.array([i, j, k, q]), d)
                    support[0], support[1], support[2], support[3] = i, j, k, q
    c = np.empty(d)
    c[0], c[1] = c0, c1
    if d == 3:
        c[2] = c2
    return c, r


@jit
def _solve3(s):
    """Solve the 3 x 3 system s[:, :3] x = s[:, 3] in place (partial pivoting)."""
    for col in range(3):
        piv = col
        for r in range(col + 1, 3):
            if abs(s[r, col]) > abs(s[piv, col]):
                piv = r
        if s[piv, col] == 0.0:
            return np.zeros(3)
        for k in range(4):
            s[col, k], s[piv, k] = s[piv, k], s[col, k]
        for r in range(3):
            if r != col:
                f = s[r, col] / s[col, col]
                for k in range(col, 4):
                    s[r, k] -= f * s[col, k]
    return np.array([s[0, 3] / s[0, 0], s[1, 3] / s[1, 1], s[2, 3] / s[2, 2]])


@jit
def seed(pts, origin):
    """One pass: the points extreme along the +-axes, the axes' sum and x - y.

    Returns (indices of the 8 extremes, the largest |coordinate - origin|). The
    branches are running maxima, rarely taken, so they cost little.
    """
    n, d = pts.shape
    arg = np.zeros(8, np.int64)
    o0, o1 = origin[0], origin[1]
    o2 = origin[2] if d == 3 else 0.0
    b0 = b1 = b2 = b3 = b4 = b5 = b6 = b7 = -np.inf
    for i in range(n):
        e0, e1, e2 = pts[i, 0] - o0, pts[i, 1] - o1, _at(pts, i, 2, d) - o2
        if e0 > b0:
            b0, arg[0] = e0, i
        if -e0 > b1:
            b1, arg[1] = -e0, i
        if e1 > b2:
            b2, arg[2] = e1, i
        if -e1 > b3:
            b3, arg[3] = -e1, i
        if e2 > b4:
            b4, arg[4] = e2, i
        if -e2 > b5:
            b5, arg[5] = -e2, i
        if e0 + e1 + e2 > b6:
            b6, arg[6] = e0 + e1 + e2, i
        if e0 - e1 > b7:
            b7, arg[7] = e0 - e1, i
    return arg, max(b0, b1, b2, b3, b4, b5)


@jit
def enclose(pts, origin, tol, max_passes):
    """Smallest ball of all rows of pts, relative to `origin` (see `enclose_from`).

    A negative tol is relative: -tol times the largest |coordinate - origin|.
    """
    arg, big = seed(pts, origin)
    if tol < 0.0:
        tol = -tol * big
    return enclose_from(pts, origin, tol, arg, max_passes)


@jit
def enclose_from(pts, origin, tol, arg, max_passes):
    """Smallest ball of all rows of pts, relative to `origin`, on a growing working set.

    The working set starts from the rows `arg` (the extreme points); the exact ball
    of the working set is checked against every point in one pass, and the 48
    farthest violators join it (support first, so the next Welzl run starts from the
    last ball). The radius grows at every pass, so this ends.

    Returns (centre relative to origin, radius, support as row indices, passes); passes
    is -1 when `max_passes` ran out.
    """
    n, d = pts.shape
    keep = 48
    cap = 64
    widx = np.empty(cap, np.int64)
    w = np.empty((cap, d))
    m = 0
    for a in range(arg.size):
        dup = False
        for b in range(m):
            if widx[b] == arg[a]:
                dup = True
        if not dup:
            widx[m] = arg[a]
            m += 1
    for a in range(m):
        for k in range(d):
            w[a, k] = pts[widx[a], k] - origin[k]
    support = np.empty(d + 1, np.int64)
    vidx = np.empty(keep, np.int64)
    vd2 = np.empty(keep)
    c = np.zeros(d)
    r = 0.0
    for passes in range(1, max_passes + 1):
        c, r = _welzl(w, m, tol, support)
        lim = (r + tol) * (r + tol)
        nv = 0
        low = 0  # slot of the smallest kept violation once the buffer is full
        for i in range(n):
            d2 = _d2_from(pts, i, origin, c)
            if d2 <= lim:
                continue
            if nv < keep:
                vidx[nv], vd2[nv] = i, d2
                nv += 1
                if nv == keep:
                    low = 0
                    for a in range(1, keep):
                        if vd2[a] < vd2[low]:
                            low = a
            elif d2 > vd2[low]:
                vidx[low], vd2[low] = i, d2
                for a in range(keep):
                    if vd2[a] < vd2[low]:
                        low = a
        if nv == 0:
            return c, r, support_rows(widx, support), passes
        w, widx, m = regrown(pts, origin, w, widx, m, support, vidx, nv)
    out = np.empty(0, np.int64)
    return c, r, out, -1


@jit
def support_rows(widx, support):
    """The input rows of a working set's support (its -1 slots dropped)."""
    out = np.empty(support.size, np.int64)
    ns = 0
    for a in range(support.size):
        if support[a] >= 0:
            out[ns] = widx[support[a]]
            ns += 1
    return out[:ns]


@jit
def regrown(pts, origin, w, widx, m, support, vidx, nv):
    """The next working set: the support, then the violators vidx[:nv], then the rest.

    Support first, so that the next Welzl run starts from the last ball. Rows are
    stored relative to `origin`. Returns (rows, their input indices, their number).
    """
    d = pts.shape[1]
    cap = w.shape[0]
    while cap < m + nv:
        cap *= 2
    nw = np.empty((cap, d))
    nidx = np.empty(cap, np.int64)
    used = np.zeros(m, np.bool_)
    t = 0
    for a in range(support.size):
        s = support[a]
        if s >= 0 and not used[s]:
            used[s] = True
            nidx[t] = widx[s]
            for k in range(d):
                nw[t, k] = w[s, k]
            t += 1
    for a in range(nv):
        nidx[t] = vidx[a]
        for k in range(d):
            nw[t, k] = pts[vidx[a], k] - origin[k]
        t += 1
    for a in range(m):
        if not used[a]:
            nidx[t] = widx[a]
            for k in range(d):
                nw[t, k] = w[a, k]
            t += 1
    return nw, nidx, t


# --- optimality of a ball, and what the result needs ----------------------------------

@jit
def support_weights(u):
    """Affine weights of the rows of u whose combination is nearest the origin.

    Solves [U U^T 1; 1^T 0] [lam; mu] = [0; 1] by Gaussian elimination with partial
    pivoting. The ball is optimal when every weight is >= 0 and sum lam_i u_i = 0.
    Returns (lam, |sum lam_i u_i|); lam is empty when the system is singular.
    """
    m, d = u.shape
    a = np.zeros((m + 1, m + 2))
    for i in range(m):
        for j in range(m):
            t = 0.0
            for k in range(d):
                t += u[i, k] * u[j, k]
            a[i, j] = t
        a[i, m] = 1.0
        a[m, i] = 1.0
    a[m, m + 1] = 1.0
    size = m + 1
    for col in range(size):
        piv = col
        for row in range(col + 1, size):
            if abs(a[row, col]) > abs(a[piv, col]):
                piv = row
        if abs(a[piv, col]) < 1e-14:
            return np.empty(0), math.inf
        if piv != col:
            for k in range(size + 1):
                a[col, k], a[piv, k] = a[piv, k], a[col, k]
        for row in range(size):
            if row != col:
                f = a[row, col] / a[col, col]
                for k in range(col, size + 1):
                    a[row, k] -= f * a[col, k]
    lam = np.empty(m)
    for i in range(m):
        lam[i] = a[i, size] / a[i, i]
    res = 0.0
    for k in range(d):
        t = 0.0
        for i in range(m):
            t += lam[i] * u[i, k]
        res += t * t
    return lam, math.sqrt(res)


@jit
def radii(pts, origin, c):
    """Distances from origin + c to every point, with their min and max."""
    n, d = pts.shape
    x0, x1 = origin[0] + c[0], origin[1] + c[1]
    x2 = origin[2] + c[2] if d == 3 else 0.0
    out = np.empty(n)
    for i in range(n):
        out[i] = math.sqrt(_d2(pts, i, d, x0, x1, x2))
    lo, hi = math.inf, -math.inf
    for i in range(n):
        lo = min(lo, out[i])
        hi = max(hi, out[i])
    return out, lo, hi


@jit
def certified(pts, origin, c, r, support, tol):
    """Whether origin + c lies in the hull of its contacts (weights >= 0, residual 0).

    The contacts are the support first, then, where its weights fall short (a
    support found on cospherical data may hold the centre just outside), any point
    within `tol` of the sphere: Wolfe's nearest-point steps on the contact
    directions, each adding the contact farthest along the shortfall and dropping
    those whose weight turns negative. False when no contact lies beyond the
    shortfall (then the centre is not optimal) or after 64 steps.
    """
    n, d = pts.shape
    if r <= 0.0 or support.size == 0:
        return False
    u = np.empty((d + 1, d))
    m = support.size
    for a in range(m):
        for k in range(d):
            u[a, k] = (pts[support[a], k] - origin[k] - c[k]) / r
    lim = (r - tol) * (r - tol) if r > tol else 0.0
    for _ in range(64):
        lam, miss = support_weights(u[:m])
        if lam.size == 0:
            return False
        worst = 0
        for a in range(1, m):
            if lam[a] < lam[worst]:
                worst = a
        if lam[worst] < -1e-9:
            if m <= 2:
                return False
            u[worst:m - 1] = u[worst + 1:m].copy()
            m -= 1
            continue
        if miss <= 1e-9:
            return True
        if m > d:
            return False
        g = np.zeros(d)
        for a in range(m):
            for k in range(d):
                g[k] += lam[a] * u[a, k]
        best, arg = 0.0, -1
        for i in range(n):
            if _d2_from(pts, i, origin, c) < lim:
                continue
            t = 0.0
            for k in range(d):
                t += (pts[i, k] - origin[k] - c[k]) * g[k]
            t /= r
            if arg < 0 or t < best:
                best, arg = t, i
        if arg < 0 or best >= miss * miss - 1e-15:
            return False
        for k in range(d):
            u[m, k] = (pts[arg, k] - origin[k] - c[k]) / r
        m += 1
    return False


@jit
def hull_certificate(u):
    """Whether the origin lies in the hull of the rows of u (weights >= 0, residual 0)."""
    lam, miss = support_weights(u)
    return lam.size > 0 and lam.min() >= -1e-9 and miss <= 1e-9


@jit
def radii_into(pts, x0, x1, x2, out):
    """Fill out with the distances from (x0, x1, x2) to the rows; return (min, max)."""
    n, d = pts.shape
    for i in range(n):
        out[i] = math.sqrt(_d2(pts, i, d, x0, x1, x2))
    lo, hi = math.inf, -math.inf
    for i in range(n):
        lo = min(lo, out[i])
        hi = max(hi, out[i])
    return lo, hi


@jit
def deviations_into(out, radius):
    """Subtract radius from out in place; return the root mean square of the result."""
    ss = 0.0
    for i in range(out.size):
        out[i] -= radius
        ss += out[i] * out[i]
    return math.sqrt(ss / out.size)
