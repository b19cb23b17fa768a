"""Compiled minimum-zone roundness for small sets: the numpy algorithm, step for step.

`circle_zone` runs what `_minzone_circle` does for ``algorithm="exchange"``: the
exchange over a working set of extreme points, re-linearised at the exact centre
until the reference repeats, the local certificate (on-boundary contacts, the
sharpness of the alternation) and the cheap global proof (the polygon width bound and
the annulus test of `prove_global_zone`). Whenever the numpy path would take a branch
not written here (an exchange that cycles and needs the LP, ties among the contacts,
a zone the annulus test does not settle, a singular centre system), it returns a
non-zero status and numpy decides from the start: so a certified result from here was
proven by the same test.

The solver and hull are `_minzone_kernel_common`'s, whose source is pinned below
(numba's per-file cache does not see changes to kernels that a kernel calls in another
module). Imported lazily (it imports numba).
"""

from __future__ import annotations

import math

import numpy as np

from ._jit import jit
from ._minzone_kernel_common import dual_feasible as _dual_feasible
from ._minzone_kernel_common import exchange as _exchange
from ._minzone_kernel_common import extremes as _extremes
from ._minzone_kernel_common import origin_depth as _origin_depth
from ._minzone_kernel_common import solve as _solve

# The helpers' source, pinned (see `_minzone_kernel_common`).
_PINNED = {"_minzone_kernel_common": "a7a73b5062fd"}

__all__ = ["circle_zone"]

_WORKING = 32
_MAX_REFS = 100


@jit
def _linearised(q, c):
    """Rows [1, -u_i] and distances r_i of q about c."""
    n = q.shape[0]
    g = np.empty((n, 3))
    r = np.empty(n)
    for i in range(n):
        dx, dy = q[i, 0] - c[0], q[i, 1] - c[1]
        ri = math.sqrt(dx * dx + dy * dy)
        s = ri if ri != 0.0 else 1.0
        g[i, 0] = 1.0
        g[i, 1] = -dx / s
        g[i, 2] = -dy / s
        r[i] = ri
    return g, r


@jit
def _circumcentre(a0, a1, b0, b1, c0, c1):
    m = np.array([[2.0 * (b0 - a0), 2.0 * (b1 - a1)], [2.0 * (c0 - a0), 2.0 * (c1 - a1)]])
    rhs = np.array([(b0 - a0) ** 2 + (b1 - a1) ** 2, (c0 - a0) ** 2 + (c1 - a1) ** 2])
    x, ok = _solve(m, rhs, False)
    x[0] += a0
    x[1] += a1
    return x, ok


@jit
def _exact_centre(q, idx, sgn, fx, fy):
    """As `_minzone_circle._exact_centre`: 2+2 bisectors, or a 3-point circumcentre."""
    up = [idx[k] for k in range(idx.shape[0]) if sgn[k] > 0]
    lo = [idx[k] for k in range(idx.shape[0]) if sgn[k] < 0]
    out = np.array([fx, fy])
    if len(up) == 2 and len(lo) == 2:
        a, b, c, d = q[up[0]], q[up[1]], q[lo[0]], q[lo[1]]
        m = np.array([[2.0 * (b[0] - a[0]), 2.0 * (b[1] - a[1])],
                      [2.0 * (d[0] - c[0]), 2.0 * (d[1] - c[1])]])
        rhs = np.array([b[0] * b[0] + b[1] * b[1] - (a[0] * a[0] + a[1] * a[1]),
                        d[0] * d[0] + d[1] * d[1] - (c[0] * c[0] + c[1] * c[1])])
        x, ok = _solve(m, rhs, False)
        return x if ok else out
    three = up if len(up) == 3 else lo
    if len(three) == 3:
        a, b, c = q[three[0]], q[three[1]], q[three[2]]
        x, ok = _circumcentre(a[0], a[1], b[0], b[1], c[0], c[1])
        return x if ok else out
    return out


@jit
def _angle_reference(q, c, idx, sgn):
    """As `_angle_reference`: four points at quarter turns of angle. False if none."""
    m = q.shape[0]
    ang = np.empty(m)
    for i in range(m):
        ang[i] = math.atan2(q[i, 1] - c[1], q[i, 0] - c[0])
    order = np.argsort(ang)
    for k in range(4):
        idx[k] = order[(k * m) // 4]
        sgn[k] = 1.0 if k % 2 == 0 else -1.0
    for a in range(4):
        for b in range(a + 1, 4):
            if idx[a] == idx[b]:
                return False
    g, _ = _linearised(q, c)
    return _dual_feasible(g, idx, sgn)


@jit
def _key(idx, sgn):
    order = np.argsort(idx)
    out = np.empty(8)
    for k in range(4):
        out[2 * k] = idx[order[k]]
        out[2 * k + 1] = sgn[order[k]]
    return out


@jit
def _subset_zone(q, c, idx, sgn, have_ref, tol):
    """As `_mz_subset` (exchange): (centre, iterations, status); idx/sgn updated."""
    seen = np.empty((_MAX_REFS, 8))
    total = 0
    for n_seen in range(_MAX_REFS):
        g, r = _linearised(q, c)
        if not have_ref or not _dual_feasible(g, idx, sgn):
            if not _angle_reference(q, c, idx, sgn):
                return c, total, 2
            have_ref = True
        theta, _, it, ok = _exchange(g, r, idx, sgn, tol)
        if not ok:
            return c, total, 3
        total += it
        c = _exact_centre(q, idx, sgn, c[0] + theta[1], c[1] + theta[2])
        key = _key(idx, sgn)
        for s in range(n_seen):
            same = True
            for k in range(8):
                if seen[s, k] != key[k]:
                    same = False
                    break
            if same:
                return c, total, 0
        seen[n_seen] = key
    return c, total, 4


@jit
def _dist(q, c):
    r = np.empty(q.shape[0])
    for i in range(q.shape[0]):
        dx, dy = q[i, 0] - c[0], q[i, 1] - c[1]
        r[i] = math.sqrt(dx * dx + dy * dy)
    return r


@jit
def _exchange_from(q, c, tol):
    """As `_exchange_from` (exchange): (centre, idx, sgn, r, iterations, status)."""
    r = _dist(q, c)
    working = _extremes(r, _WORKING)
    idx = np.zeros(4, dtype=np.int64)
    sgn = np.zeros(4)
    have = False
    iters = 0
    for _ in range(100):
        local = np.searchsorted(working, idx)
        c, it, status = _subset_zone(q[working], c, local, sgn, have, tol)
        if status:
            return c, idx, sgn, r, iters, status
        have = True
        iters += it
        idx = working[local]
        r = _dist(q, c)
        hi_lim = -math.inf
        lo_lim = math.inf
        for k in range(4):
            if sgn[k] > 0:
                hi_lim = max(hi_lim, r[idx[k]])
            else:
                lo_lim = min(lo_lim, r[idx[k]])
        if not (math.isfinite(hi_lim) and math.isfinite(lo_lim)):
            return c, idx, sgn, r, iters, 5
        excess = np.maximum(r - hi_lim, lo_lim - r)
        bad = np.flatnonzero(excess > tol)
        if bad.size == 0:
            return c, idx, sgn, r, iters, 0
        if bad.size > 64:
            bad = bad[np.argsort(-excess[bad])[:64]]
        working = np.unique(np.concatenate((working, bad)))
    return c, idx, sgn, r, iters, 6


@jit
def _sharpness(lower, upper):
    """As `_minzone_core.sharpness` for 2-D gradients (rows)."""
    m = lower.shape[0] * upper.shape[0]
    pts = np.empty((m, 2))
    k = 0
    for i in range(lower.shape[0]):
        for j in range(upper.shape[0]):
            pts[k, 0] = lower[i, 0] - upper[j, 0]
            pts[k, 1] = lower[i, 1] - upper[j, 1]
            k += 1
    return _origin_depth(pts)


@jit
def _units(q, c, r, idx):
    u = np.empty((idx.shape[0], 2))
    for k in range(idx.shape[0]):
        rr = r[idx[k]]
        s = rr if rr != 0.0 else 1.0
        u[k, 0] = (q[idx[k], 0] - c[0]) / s
        u[k, 1] = (q[idx[k], 1] - c[1]) / s
    return u


@jit
def _width_lower_bound(pts, k=16):
    """As `_circle_common.polygon_width_lower_bound`."""
    idx = np.empty(k, dtype=np.int64)
    for a in range(k):
        ang = a * (2.0 * math.pi / k)
        cx, cy = math.cos(ang), math.sin(ang)
        best = -math.inf
        for i in range(pts.shape[0]):
            v = pts[i, 0] * cx + pts[i, 1] * cy
            if v > best:
                best = v
                idx[a] = i
    keep = [idx[0]]
    for a in range(1, k):
        if idx[a] != idx[a - 1]:
            keep.append(idx[a])
    if len(keep) > 1 and keep[0] == keep[-1]:
        keep.pop()
    m = len(keep)
    if m < 3:
        return 0.0
    best = math.inf
    for e in range(m):
        a, b = pts[keep[e]], pts[keep[(e + 1) % m]]
        ex, ey = b[0] - a[0], b[1] - a[1]
        length = math.hypot(ex, ey)
        if length > 0:
            far = 0.0
            for j in range(m):
                p = pts[keep[j]]
                far = max(far, abs(ex * (p[1] - a[1]) - ey * (p[0] - a[0])))
            best = min(best, far / length)
    return best


@jit
def _annulus_clear(x, r_in, width, rho, reach, eta, k=64):
    """As `_minzone_circle._annulus_clear`."""
    n = x.shape[0]
    d = np.empty(n)
    u = np.empty((n, 2))
    for i in range(n):
        d[i] = math.sqrt(x[i, 0] * x[i, 0] + x[i, 1] * x[i, 1])
        if d[i] <= 0.0:
            return False
        u[i, 0] = x[i, 0] / d[i]
        u[i, 1] = x[i, 1] / d[i]
    half = math.pi / k
    shrink = 2.0 * math.sin(half / 2.0)
    for a in range(k):
        ang = (a + 0.5) * (2.0 * math.pi / k)
        vx, vy = math.cos(ang), math.sin(ang)
        i_min, j_max = 0, 0
        p_min, p_max = math.inf, -math.inf
        for t in range(n):
            p = u[t, 0] * vx + u[t, 1] * vy
            if p < p_min:
                p_min = p
                i_min = t
            if p > p_max:
                p_max = p
                j_max = t
        slope = p_max - p_min - math.hypot(u[j_max, 0] - u[i_min, 0],
                                           u[j_max, 1] - u[i_min, 1]) * shrink
        base = d[i_min] - d[j_max]
        curv = 1.0 / (2.0 * d[j_max])
        end = min(base + rho * slope - rho * rho * curv,
                  base + reach * slope - reach * reach * curv)
        if not end >= width - eta:
            return False
    return True


@jit
def _proof_subset(r):
    n = r.shape[0]
    if n <= 64:
        return np.arange(n)
    spread = np.empty(32, dtype=np.int64)
    for k in range(32):
        spread[k] = int(k * ((n - 1) / 31.0))
    spread[31] = n - 1  # np.linspace ends exactly at its stop
    return np.unique(np.concatenate((_extremes(r, 16), spread)))


@jit
def circle_zone(q, c0, tol):
    """Minimum-zone roundness of the scaled 2-D points q from the start c0.

    Returns (status, centre, reference indices, signs, distances, iterations,
    sharpness). Status 0: the zone is a strict local minimum proven global by the
    annulus test; any other status: the numpy path must decide (see the module).
    """
    c, idx, sgn, r, iters, status = _exchange_from(q, c0.copy(), tol)
    kappa = 0.0
    if status:
        return status, c, idx, sgn, r, iters, kappa
    r_in, r_out = r.min(), r.max()
    if r_out - r_in <= 4 * tol:
        return 9, c, idx, sgn, r, iters, kappa  # cocircular: numpy's note
    n_up = 0
    for k in range(4):
        if sgn[k] > 0:
            n_up += 1
            on = abs(r[idx[k]] - r_out) <= 4 * tol
        else:
            on = abs(r[idx[k]] - r_in) <= 4 * tol
        if not on:
            return 10, c, idx, sgn, r, iters, kappa
    if n_up == 0 or n_up == 4:
        return 11, c, idx, sgn, r, iters, kappa
    up = np.empty(n_up, dtype=np.int64)
    lo = np.empty(4 - n_up, dtype=np.int64)
    a = b = 0
    for k in range(4):
        if sgn[k] > 0:
            up[a] = idx[k]
            a += 1
        else:
            lo[b] = idx[k]
            b += 1
    kappa = _sharpness(_units(q, c, r, lo), _units(q, c, r, up))
    if not kappa > 1e-12:
        # Ties, or no alternation: numpy's tie rule and its search decide.
        return 12, c, idx, sgn, r, iters, kappa
    # prove_global_zone's first test: the annulus between the local radius and the
    # reach of any better centre is clear.
    width = r_out - r_in
    eta = 8.0 * tol
    radius = 2.0 * kappa * r_in
    sub = _proof_subset(r)
    pts = q[sub]
    w_low = _width_lower_bound(pts)
    if w_low <= width + eta:
        return 13, c, idx, sgn, r, iters, kappa
    reach = r_out + r_out * r_out / (2.0 * (w_low - width))
    if radius >= reach:
        return 0, c, idx, sgn, r, iters, kappa
    x = np.empty_like(pts)
    for i in range(pts.shape[0]):
        x[i, 0] = pts[i, 0] - c[0]
        x[i, 1] = pts[i, 1] - c[1]
    if _annulus_clear(x, r_in, width, radius, reach, eta):
        return 0, c, idx, sgn, r, iters, kappa
    return 14, c, idx, sgn, r, iters, kappa
