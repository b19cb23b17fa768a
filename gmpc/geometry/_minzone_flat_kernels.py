"""Compiled minimum-zone straightness and flatness for small sets, step for step numpy's.

`flat_zone` runs what `_minzone_flat._zone` and `_finish` do for
``algorithm="exchange"``: the exchange over a working set of extreme points in a frame
re-aligned with each optimum's normal until the contacts repeat, then the certificate
(contacts on the zone, strict alternation) and the cone bound that proves the zone
global. Wherever numpy would take another branch (an exchange that cycles and needs
the LP, no alternating start, ties, a zone the bound does not prove, which numpy
settles by the hull), it returns a non-zero status and numpy decides from the start.

The solver, hull and eigenvalues are `_minzone_kernel_common`'s, whose source is
pinned below (numba's per-file cache does not see changes to kernels that a kernel
calls in another module). Imported lazily (it imports numba).
"""

from __future__ import annotations

import math

import numpy as np

from ._jit import jit
from ._minzone_kernel_common import condition as _condition
from ._minzone_kernel_common import dual_feasible as _dual_feasible
from ._minzone_kernel_common import exchange as _exchange
from ._minzone_kernel_common import extremes as _extremes
from ._minzone_kernel_common import hull as _hull
from ._minzone_kernel_common import origin_depth as _origin_depth
from ._minzone_kernel_common import solve as _solve

# The helpers' source, pinned (see `_minzone_kernel_common`).
_PINNED = {"_minzone_kernel_common": "a7a73b5062fd"}

__all__ = ["flat_zone"]

_WORKING = 32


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
    return _origin_depth(pts)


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
