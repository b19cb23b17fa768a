"""Small dense linear algebra shared by the compiled minimum-zone kernels.

The LU solve, the Chebyshev exchange (dual simplex) and its dual feasibility test,
the monotone-chain hull, the extreme-point working set and the Jacobi eigenvalues of
the small matrices of `_minzone_kernels`, `_minzone_flat_kernels` and
`_minzone_circle_kernels`, each written to follow the numpy step it replaces. Those
modules pin this file's source (`_PINNED`): numba caches a kernel by its own file
only, so the pin makes an edit here invalidate them too.
"""

from __future__ import annotations

import math

import numpy as np

from ._jit import jit

__all__ = ["solve", "basis", "dual_feasible", "exchange", "cross", "hull",
           "origin_depth", "extremes", "least_axis", "condition"]


@jit
def solve(a, b, trans):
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
def basis(g, idx, sgn):
    m = idx.shape[0]
    p = g.shape[1]
    a = np.empty((m, p + 1))
    for i in range(m):
        for j in range(p):
            a[i, j] = sgn[i] * g[idx[i], j]
        a[i, p] = 1.0
    return a


@jit
def dual_feasible(g, idx, sgn):
    a = basis(g, idx, sgn)
    e = np.zeros(a.shape[0])
    e[-1] = 1.0
    y, ok = solve(a, e, True)
    if not ok:
        return False
    for v in y:
        if not math.isfinite(v) or v < -1e-12:
            return False
    return True


@jit
def exchange(g, f, idx, sgn, tol, max_iter=500):
    """Dual simplex as `chebyshev_exchange`; idx and sgn are updated in place.

    Returns (theta, h, iterations, ok); ok is False where numpy would raise.
    """
    n, p = g.shape
    m = p + 1
    theta = np.zeros(p)
    e = np.zeros(m)
    e[-1] = 1.0
    for it in range(1, max_iter + 1):
        a = basis(g, idx, sgn)
        rhs = np.empty(m)
        for i in range(m):
            rhs[i] = sgn[i] * f[idx[i]]
        x, ok = solve(a, rhs, False)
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
        y, ok1 = solve(a, e, True)
        col = np.empty(m)
        for j in range(p):
            col[j] = sk * g[k, j]
        col[p] = 1.0
        w, ok2 = solve(a, col, True)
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
def cross(o, a, b):
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


@jit
def hull(pts):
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
        while k >= 2 and cross(out[k - 2], out[k - 1], p[i]) <= 0:
            k -= 1
        out[k] = p[i]
        k += 1
    lower_end = k
    start = k
    for i in range(m - 1, -1, -1):
        while k - start >= 2 and cross(out[k - 2], out[k - 1], p[i]) <= 0:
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
def origin_depth(pts):
    """How far the origin lies inside the hull of 2-D `pts` (0 outside or when flat).

    The least distance from the origin to an edge line of the counter-clockwise hull.
    """
    h_pts = hull(pts)
    h = h_pts.shape[0]
    if h < 3:
        return 0.0
    best = math.inf
    for e in range(h):
        nx = (e + 1) % h
        ex, ey = h_pts[nx, 0] - h_pts[e, 0], h_pts[nx, 1] - h_pts[e, 1]
        best = min(best, (ex * (-h_pts[e, 1]) - ey * (-h_pts[e, 0])) / math.hypot(ex, ey))
    return max(0.0, best)


@jit
def extremes(r, k):
    """Sorted indices of the k largest and k smallest r (all when 2 k >= n)."""
    n = r.shape[0]
    if 2 * k >= n:
        return np.arange(n)
    order = np.argsort(r)
    return np.unique(np.concatenate((order[:k], order[n - k:])))


@jit
def least_axis(a):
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
def condition(jac):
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
    hi, lo, _ = least_axis(a)
    return math.inf if lo <= 0.0 else math.sqrt(hi / lo)
