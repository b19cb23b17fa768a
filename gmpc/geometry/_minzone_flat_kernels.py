"""Compiled minimum-zone straightness and flatness for small sets, step for step numpy's.

`flat_zone` runs what `_minzone_flat._zone` and `_finish` do for
``algorithm="exchange"``: the exchange over a working set of extreme points in a frame
re-aligned with each optimum's normal until the contacts repeat, then the certificate
(contacts on the zone, strict alternation) and the cone bound that proves the zone
global. Wherever numpy would take another branch (an exchange that cycles and needs
the LP, no alternating start, ties, a zone the bound does not prove, which numpy
settles by the hull), it returns a non-zero status and numpy decides from the start.

Self-contained on purpose (numba's per-file cache does not see changes to kernels
that a kernel calls in another module), so the small solver below repeats the one in
`_minzone_kernels`. Imported lazily (it imports numba).
"""

from __future__ import annotations

import math

import numpy as np

from ._jit import jit

__all__ = ["flat_zone"]

_WORKING = 32


@jit
def _solve(a, b, trans):
    """X with a x = b (or a^T x = b), Gaussian elimination with partial pivoting.

    Returns (x, ok); ok is False on an exactly zero pivot (where LAPACK raises).
    """
    m = a.shape[0]
    w = np.empty((m, m))
    for i in range(m):
        for j in range(m):
            w[i, j] = a[j, i] if trans else a[i, j]
    x = b.copy()
    for k in range(m):
        p = k
        big = abs(w[k, k])
        for i in range(k + 1, m):
            if abs(w[i, k]) > big:
                big = abs(w[i, k])
                p = i
        if big == 0.0:
            return x, False
        if p != k:
            for j in range(m):
                w[k, j], w[p, j] = w[p, j], w[k, j]
            x[k], x[p] = x[p], x[k]
        for i in range(k + 1, m):
            f = w[i, k] / w[k, k]
            if f != 0.0:
                for j in range(k + 1, m):
                    w[i, j] -= f * w[k, j]
                x[i] -= f * x[k]
    for k in range(m - 1, -1, -1):
        s = x[k]
        for j in range(k + 1, m):
            s -= w[k, j] * x[j]
        x[k] = s / w[k, k]
    return x, True


@jit
def _basis(g, idx, sgn):
    m = idx.shape[0]
    p = g.shape[1]
    a = np.empty((m, p + 1))
    for i in range(m):
        for j in range(p):
            a[i, j] = sgn[i] * g[idx[i], j]
        a[i, p] = 1.0
    return a


@jit
def _dual_feasible(g, idx, sgn):
    a = _basis(g, idx, sgn)
    e = np.zeros(a.shape[0])
    e[-1] = 1.0
    y, ok = _solve(a, e, True)
    if not ok:
        return False
    for v in y:
        if not math.isfinite(v) or v < -1e-12:
            return False
    return True


@jit
def _exchange(g, f, idx, sgn, tol, max_iter=500):
    """Dual simplex as `chebyshev_exchange`; idx and sgn are updated in place.

    Returns (theta, h, iterations, ok); ok is False where numpy would raise.
    """
    n, p = g.shape
    m = p + 1
    theta = np.zeros(p)
    e = np.zeros(m)
    e[-1] = 1.0
    for it in range(1, max_iter + 1):
        a = _basis(g, idx, sgn)
        rhs = np.empty(m)
        for i in range(m):
            rhs[i] = sgn[i] * f[idx[i]]
        x, ok = _solve(a, rhs, False)
        if not ok:
            return theta, 0.0, it, False
        theta = x[:p].copy()
        h = x[p]
        k = 0
        dk = 0.0
        best = -1.0
        for i in range(n):
            s = 0.0
            for j in range(p):
                s += g[i, j] * theta[j]
            d = f[i] - s
            if abs(d) > best:
                best = abs(d)
                k = i
                dk = d
        if best - h <= tol:
            return theta, h, it, True
        sk = 1.0 if dk > 0 else -1.0
        y, ok1 = _solve(a, e, True)
        col = np.empty(m)
        for j in range(p):
            col[j] = sk * g[k, j]
        col[p] = 1.0
        w, ok2 = _solve(a, col, True)
        if not (ok1 and ok2):
            return theta, h, it, False
        wmax = 0.0
        for v in w:
            wmax = max(wmax, abs(v))
        lim = 1e-14 * max(1.0, wmax)
        leave = -1
        ratio = math.inf
        for i in range(m):
            if w[i] > lim:
                t = max(y[i], 0.0) / w[i]
                if t < ratio:
                    ratio = t
                    leave = i
        if leave < 0:
            return theta, h, it, False
        idx[leave] = k
        sgn[leave] = sk
    return theta, 0.0, max_iter, False


@jit
def _cross(o, a, b):
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


@jit
def _hull(pts):
    """Counter-clockwise hull vertices (monotone chain, as `_minzone_core._hull_2d`)."""
    m = pts.shape[0]
    # lexsort((y, x)): a stable sort by x after one by y.
    by_y = np.argsort(pts[:, 1], kind="mergesort")
    order = by_y[np.argsort(pts[by_y, 0], kind="mergesort")]
    p = pts[order]
    if m <= 2:
        return p
    out = np.empty((2 * m, 2))
    k = 0
    for i in range(m):
        while k >= 2 and _cross(out[k - 2], out[k - 1], p[i]) <= 0:
            k -= 1
        out[k] = p[i]
        k += 1
    lower_end = k
    start = k
    for i in range(m - 1, -1, -1):
        while k - start >= 2 and _cross(out[k - 2], out[k - 1], p[i]) <= 0:
            k -= 1
        out[k] = p[i]
        k += 1
    res = np.empty((lower_end - 1 + (k - start) - 1, 2))
    j = 0
    for i in range(lower_end - 1):
        res[j] = out[i]
        j += 1
    for i in range(start, k - 1):
        res[j] = out[i]
        j += 1
    return res


@jit
def _frame(normal):
    """As `_minzone_flat._frame`: rows e1 (, e2), normal."""
    d = normal.shape[0]
    basis = np.empty((d, d))
    if d == 2:
        basis[0, 0], basis[0, 1] = normal[1], -normal[0]
        basis[1, 0], basis[1, 1] = normal[0], normal[1]
        return basis
    k = np.argmin(np.abs(normal))
    h = np.zeros(3)
    h[k] = 1.0
    e1 = np.array([h[1] * normal[2] - h[2] * normal[1], h[2] * normal[0] - h[0] * normal[2],
                   h[0] * normal[1] - h[1] * normal[0]])
    e1 /= math.sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2])
    basis[0] = e1
    basis[1, 0] = normal[1] * e1[2] - normal[2] * e1[1]
    basis[1, 1] = normal[2] * e1[0] - normal[0] * e1[2]
    basis[1, 2] = normal[0] * e1[1] - normal[1] * e1[0]
    basis[2] = normal
    return basis


@jit
def _to_frame(q, normal):
    basis = _frame(normal)
    n, d = q.shape
    local = np.empty((n, d))
    for i in range(n):
        for j in range(d):
            s = 0.0
            for k in range(d):
                s += q[i, k] * basis[j, k]
            local[i, j] = s
    return basis, local


@jit
def _rows(local, idx):
    m, d = idx.shape[0], local.shape[1]
    g = np.empty((m, d))
    f = np.empty(m)
    for a in range(m):
        g[a, 0] = 1.0
        for j in range(d - 1):
            g[a, j + 1] = local[idx[a], j]
        f[a] = local[idx[a], d - 1]
    return g, f


@jit
def _extremes(z, k):
    n = z.shape[0]
    if 2 * k >= n:
        return np.arange(n)
    order = np.argsort(z)
    return np.unique(np.concatenate((order[:k], order[n - k:])))


@jit
def _initial_reference(x):
    """As `_minzone_flat._initial_reference` on in-frame coordinates x: (idx, sgn, ok)."""
    n, k = x.shape
    if k == 1:
        lo, hi = np.argmin(x[:, 0]), np.argmax(x[:, 0])
        mid = np.argmin(np.abs(x[:, 0] - 0.5 * (x[lo, 0] + x[hi, 0])))
        idx = np.array([lo, mid, hi])
        sgn = np.array([1.0, -1.0, 1.0])
    else:
        idx = np.empty(4, dtype=np.int64)
        cx = cy = 0.0
        for a, ang in enumerate((0.5 * math.pi, 0.5 * math.pi + 2.0944,
                                 0.5 * math.pi + 4.1888)):
            vx, vy = math.cos(ang), math.sin(ang)
            best = -math.inf
            for i in range(n):
                v = x[i, 0] * vx + x[i, 1] * vy
                if v > best:
                    best = v
                    idx[a] = i
            cx += x[idx[a], 0]
            cy += x[idx[a], 1]
        cx /= 3.0
        cy /= 3.0
        best = math.inf
        for i in range(n):
            dd = (x[i, 0] - cx) ** 2 + (x[i, 1] - cy) ** 2
            if dd < best:
                best = dd
                idx[3] = i
        sgn = np.array([1.0, 1.0, 1.0, -1.0])
    m = idx.shape[0]
    for a in range(m):
        for b in range(a + 1, m):
            if idx[a] == idx[b]:
                return idx, sgn, False
    g = np.empty((m, k + 1))
    for a in range(m):
        g[a, 0] = 1.0
        for j in range(k):
            g[a, j + 1] = x[idx[a], j]
    return idx, sgn, _dual_feasible(g, np.arange(m), sgn)


@jit
def _resid(local, theta):
    n, d = local.shape
    out = np.empty(n)
    for i in range(n):
        s = 0.0
        for j in range(d - 1):
            s += local[i, j] * (-theta[j + 1])
        out[i] = (s + local[i, d - 1]) - theta[0]
    return out


@jit
def _solve_in_frame(local, idx, sgn, have, tol):
    """As `_solve_in_frame` (exchange) with `solve_on_working_set`: (theta, its, status)."""
    n, d = local.shape
    working = _extremes(local[:, d - 1], _WORKING)
    theta = np.zeros(d)
    if have:
        g, _ = _rows(local, idx)
        have = _dual_feasible(g, np.arange(idx.shape[0]), sgn)
    if not have:
        loc, s0, ok = _initial_reference(local[working, :d - 1])
        if not ok:
            return theta, 0, 30  # numpy asks the LP for a start
        idx[:] = working[loc]
        sgn[:] = s0
    working = np.unique(np.concatenate((working, idx)))
    total = 0
    for _ in range(1, 200):
        pos = np.searchsorted(working, idx)
        gw, fw = _rows(local, working)
        theta, h, it, ok = _exchange(gw, fw, pos, sgn, tol)
        if not ok:
            return theta, total, 31  # numpy settles a cycling exchange by the LP
        total += it
        idx[:] = working[pos]
        dev = np.abs(_resid(local, theta)) - h
        bad = np.flatnonzero(dev > tol)
        if bad.size == 0:
            return theta, total, 0
        if bad.size > 64:
            bad = bad[np.argsort(-dev[bad])[:64]]
        working = np.unique(np.concatenate((working, bad)))
    return theta, total, 32


@jit
def _fixed_point(local, idx, sgn, tol):
    d = local.shape[1]
    z = local[:, d - 1]
    upper, lower = z.max(), z.min()
    for a in range(idx.shape[0]):
        zr = z[idx[a]]
        if abs(zr - upper if sgn[a] > 0 else zr - lower) > 4 * tol:
            return False
    g, _ = _rows(local, idx)
    return _dual_feasible(g, np.arange(idx.shape[0]), sgn)


@jit
def _sharpness(x, idx, sgn):
    """As `sharpness(x[lower], x[upper])` for 1-D or 2-D in-frame coordinates."""
    k = x.shape[1]
    lo = [a for a in range(idx.shape[0]) if sgn[a] < 0]
    up = [a for a in range(idx.shape[0]) if sgn[a] > 0]
    pts = np.empty((len(lo) * len(up), k))
    m = 0
    for a in lo:
        for b in up:
            for j in range(k):
                pts[m, j] = x[idx[a], j] - x[idx[b], j]
            m += 1
    if m == 0:
        return 0.0
    if k == 1:
        return max(0.0, min(-pts[:, 0].min(), pts[:, 0].max()))
    hull = _hull(pts)
    h = hull.shape[0]
    if h < 3:
        return 0.0
    best = math.inf
    for e in range(h):
        nx = (e + 1) % h
        ex, ey = hull[nx, 0] - hull[e, 0], hull[nx, 1] - hull[e, 1]
        best = min(best, (ex * (-hull[e, 1]) - ey * (-hull[e, 0])) / math.hypot(ex, ey))
    return max(0.0, best)


@jit
def _condition(jac):
    """As `column_condition(jac)`: the column-scaled normal matrix's eigenvalues."""
    m = jac.shape[1]
    a = jac.T @ jac
    norms = np.sqrt(np.diag(a).copy())
    for i in range(m):
        if norms[i] == 0.0:
            norms[i] = 1.0
    for i in range(m):
        for j in range(m):
            a[i, j] /= norms[i] * norms[j]
    hi, lo, _ = _least_axis(a)
    return math.inf if lo <= 0.0 else math.sqrt(hi / lo)


@jit
def _min_width(pts):
    """As `_minzone_core.min_width_2d`: over the edges of the hull of a small set."""
    hull = _hull(pts)
    h = hull.shape[0]
    if h < 3:
        return 0.0
    best = math.inf
    for e in range(h):
        nx = (e + 1) % h
        ex, ey = hull[nx, 0] - hull[e, 0], hull[nx, 1] - hull[e, 1]
        far = 0.0
        for j in range(h):
            far = max(far, abs(ex * (hull[j, 1] - hull[e, 1]) - ey * (hull[j, 0] - hull[e, 0])))
        best = min(best, far / math.hypot(ex, ey))
    return best


@jit
def flat_zone(q, normal, tol):
    """Minimum-zone straightness (d = 2) or flatness (d = 3) of scaled points q.

    `normal` is the least-squares normal (numpy's start). Returns (status, normal,
    reference indices, signs, z, info, iterations) with z the in-frame heights and
    info = (width, mid-height, condition). Status 0: certified and proven global by
    the cone bound; any other: numpy decides (see the module).
    """
    n, d = q.shape
    idx = np.zeros(d + 1, dtype=np.int64)
    sgn = np.zeros(d + 1)
    info = np.zeros(3)
    basis, local = _to_frame(q, normal)
    seen = np.empty((100, 2 * (d + 1)))
    total = 0
    have = False
    for n_seen in range(100):
        theta, its, status = _solve_in_frame(local, idx, sgn, have, tol)
        if status:
            return status, normal, idx, sgn, local[:, d - 1].copy(), info, total
        have = True
        total += its
        order = np.argsort(idx)
        key = np.empty(2 * (d + 1))
        for a in range(d + 1):
            key[2 * a] = idx[order[a]]
            key[2 * a + 1] = sgn[order[a]]
        repeat = False
        for s in range(n_seen):
            same = True
            for a in range(2 * (d + 1)):
                if seen[s, a] != key[a]:
                    same = False
                    break
            if same:
                repeat = True
                break
        if repeat:
            break
        seen[n_seen] = key
        ln = np.empty(d)
        for j in range(d - 1):
            ln[j] = -theta[j + 1]
        ln[d - 1] = 1.0
        ln /= math.sqrt((ln * ln).sum())
        normal = basis.T @ ln
        basis, local = _to_frame(q, normal)
        if _fixed_point(local, idx, sgn, tol):
            break
    x = local[:, :d - 1]
    z = local[:, d - 1].copy()
    upper, lower = z.max(), z.min()
    width = upper - lower
    for a in range(d + 1):
        off = z[idx[a]] - upper if sgn[a] > 0 else z[idx[a]] - lower
        if abs(off) > 4 * tol:
            return 40, normal, idx, sgn, z, info, total
    kappa = _sharpness(x, idx, sgn)
    g, _ = _rows(local, idx)
    jac = np.empty((d + 1, d + 1))
    for a in range(d + 1):
        for j in range(d):
            jac[a, j] = sgn[a] * g[a, j]
        jac[a, d] = 1.0
    e = np.zeros(d + 1)
    e[-1] = 1.0
    y, ok = _solve(jac, e, True)
    if not (kappa > 1e-12 and ok):
        return 41, normal, idx, sgn, z, info, total
    for v in y:
        if not v > 1e-12:
            return 41, normal, idx, sgn, z, info, total
    if d == 2:
        extent = x[:, 0].max() - x[:, 0].min()
    else:
        extra = np.array([np.argmax(x[:, 0]), np.argmin(x[:, 0]), np.argmax(x[:, 1]),
                          np.argmin(x[:, 1])])
        sub = np.unique(np.concatenate((idx, extra)))
        extent = _min_width(x[sub])
    if not extent > 2.0 * width:
        return 42, normal, idx, sgn, z, info, total
    sin_t = 2.0 * width / extent
    tan_t = sin_t / math.sqrt(1.0 - sin_t * sin_t)
    if not kappa > 0.5 * width * tan_t:
        return 42, normal, idx, sgn, z, info, total
    info[0] = width
    info[1] = 0.5 * (upper + lower)
    info[2] = _condition(jac)
    return 0, normal, idx, sgn, z, info, total


@jit
def _least_axis(a):
    """Largest and smallest eigenvalue, and the smallest's eigenvector (cyclic Jacobi)."""
    m = a.shape[0]
    a = a.copy()
    v = np.eye(m)
    for _ in range(50):
        off = 0.0
        for i in range(m):
            for j in range(i + 1, m):
                off += a[i, j] * a[i, j]
        if off <= 1e-36 * (a[0, 0] ** 2 + a[m - 1, m - 1] ** 2):
            break
        for p in range(m):
            for r in range(p + 1, m):
                if a[p, r] == 0.0:
                    continue
                theta = (a[r, r] - a[p, p]) / (2.0 * a[p, r])
                t = math.copysign(1.0, theta) / (abs(theta) + math.sqrt(theta * theta + 1.0))
                cs = 1.0 / math.sqrt(t * t + 1.0)
                sn = t * cs
                for k in range(m):
                    akp, akr = a[k, p], a[k, r]
                    a[k, p] = cs * akp - sn * akr
                    a[k, r] = sn * akp + cs * akr
                for k in range(m):
                    apk, ark = a[p, k], a[r, k]
                    a[p, k] = cs * apk - sn * ark
                    a[r, k] = sn * apk + cs * ark
                for k in range(m):
                    vkp, vkr = v[k, p], v[k, r]
                    v[k, p] = cs * vkp - sn * vkr
                    v[k, r] = sn * vkp + cs * vkr
    lo, hi = 0, 0
    for i in range(m):
        if a[i, i] < a[lo, lo]:
            lo = i
        if a[i, i] > a[hi, hi]:
            hi = i
    return a[hi, hi], a[lo, lo], v[:, lo].copy()


@jit
def flat_zone_points(points):
    """`flat_zone` of raw (n, d) points, from the least-squares normal.

    The frame is `centre_and_scale`'s and the start the Gram matrix's least axis, as
    in `fast_axes`. Returns (status, centroid, scale, normal, reference indices, signs, z, info,
    iterations); near-degenerate sets (least singular value within 1e-6 of the
    largest, where numpy switches to a QR) go to numpy with status 50.
    """
    n, d = points.shape
    q = np.empty((n, d))
    shift = np.zeros(d)
    for i in range(n):
        for j in range(d):
            q[i, j] = points[i, j] - points[0, j]
            shift[j] += q[i, j]
    shift /= n
    ss = 0.0
    for i in range(n):
        for j in range(d):
            q[i, j] -= shift[j]
            ss += q[i, j] * q[i, j]
    scale = math.sqrt(ss / n)
    if scale == 0.0:
        scale = 1.0
    q /= scale
    centroid = points[0] + shift
    w_big, w_small, normal = _least_axis(q.T @ q)
    idx = np.zeros(d + 1, dtype=np.int64)
    sgn = np.zeros(d + 1)
    if not w_small > 1e-12 * w_big:
        return 50, centroid, scale, normal, idx, sgn, q[:, 0].copy(), np.zeros(3), 0
    tol = 8 * 16.0 * 2.220446049250313e-16 * max(np.abs(q).max(), 2.0 ** -1000)
    status, normal, idx, sgn, z, info, iters = flat_zone(q, normal, tol)
    return status, centroid, scale, normal, idx, sgn, z, info, iters
