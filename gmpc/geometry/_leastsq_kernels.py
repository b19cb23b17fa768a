"""Compiled least-squares circle (2-D) and sphere for small point sets.

The algorithms of `_leastsq`, step for step, as loops: a fit of 100 points costs
microseconds instead of hundreds of small numpy calls. Each kernel also computes the
derived figures (covariance, condition number, certificate). Status 1 means the input
needs a branch only the numpy path has (near the collinear or coplanar threshold,
normal equations too poorly conditioned for a direct solve, no convergence); the
caller then runs numpy, which decides and raises as before. Status 2: the input fails
the fast path's check (`_kernel_linalg.checked`); the full path then names the error.
"""

from __future__ import annotations

import math

import numpy as np

from ._arc_kernels import arc_coverage_about
from ._jit import jit
from ._kernel_linalg import EPS, centre, checked, derived, norm, solve, stats, sym_eig

__all__ = ["radial_fit"]

_FLAT = 1e-10
# is_thin's quick test: the k-th eigenvalue of the Gram matrix above this ratio of the
# largest one settles "not thin" (the numpy path's own threshold, (1e3 * _FLAT)^2).
_THIN_QUICK = (1e3 * _FLAT) ** 2
_MAX_ITER = 200
# numba caches a kernel by its own file's stamp: these pins (SHA-256 prefixes of the
# sources this file compiles against, checked by tests/geometry/test_kernel_pins.py)
# make every edit there change this file too (see `_kernel_linalg`).
_PINNED = {"_arc_kernels": "1a347f64a622", "_kernel_linalg": "c9a80e60678a"}


@jit
def _radial(q, x, a, g, r_out, u_out):
    """A = J^T J and g = J^T r of the radial residuals about x; returns |r|^2.

    With a non-empty `r_out` the pass also stores the residuals there and the unit
    vectors in `u_out` ((n, d)), for the final step's linear update.

    The residuals are rho_i - R about centre x[:-1] and J = [-u, -1], u the unit
    vectors from the centre. One pass with the sums in scalar accumulators (three
    times faster than accumulating into array entries); for circles (d = 2) the third
    coordinate is taken as zero.
    """
    n, d = q.shape
    three = d == 3
    cx, cy, cz, big_r = x[0], x[1], x[2] if three else 0.0, x[d]
    s00 = s01 = s02 = s11 = s12 = s22 = s0 = s1 = s2 = g0 = g1 = g2 = sr = rr = 0.0
    store = r_out.shape[0] > 0
    for i in range(n):
        dx = q[i, 0] - cx
        dy = q[i, 1] - cy
        dz = q[i, 2] - cz if three else 0.0
        rho = math.sqrt(dx * dx + dy * dy + dz * dz)
        inv = 1.0 / rho if rho > 0.0 else 0.0
        ux = dx * inv
        uy = dy * inv
        uz = dz * inv
        r = rho - big_r
        if store:
            r_out[i] = r
            u_out[i, 0] = ux
            u_out[i, 1] = uy
            if three:
                u_out[i, 2] = uz
        s00 += ux * ux
        s01 += ux * uy
        s02 += ux * uz
        s11 += uy * uy
        s12 += uy * uz
        s22 += uz * uz
        s0 += ux
        s1 += uy
        s2 += uz
        g0 += ux * r
        g1 += uy * r
        g2 += uz * r
        sr += r
        rr += r * r
    a[0, 0] = s00
    a[0, 1] = a[1, 0] = s01
    a[1, 1] = s11
    a[0, d] = a[d, 0] = s0
    a[1, d] = a[d, 1] = s1
    g[0] = -g0
    g[1] = -g1
    if three:
        a[0, 2] = a[2, 0] = s02
        a[1, 2] = a[2, 1] = s12
        a[2, 2] = s22
        a[2, 3] = a[3, 2] = s2
        g[2] = -g2
    a[d, d] = n
    g[d] = -sr
    return rr


@jit
def _gn_step(a, g, lam, step):
    """The Gauss-Newton (lam = 0) or damped step; False where the numpy path uses QR."""
    m = a.shape[0]
    neg = -g
    if lam == 0.0:
        # The numpy path solves when eigvalsh(A) puts the smallest eigenvalue above
        # 1e-10 of the largest. Gershgorin's discs settle the clear cases (a margin of
        # 100 covers the rounding of either estimate); Jacobi decides the rest.
        lo = math.inf
        hi = 0.0
        for i in range(m):
            off = 0.0
            for j in range(m):
                if j != i:
                    off += abs(a[i, j])
            lo = min(lo, a[i, i] - off)
            hi = max(hi, a[i, i] + off)
        if lo > 1e-8 * hi:
            return solve(a, neg, step)
        w, _ = sym_eig(a)
        if w[m - 1] > 1e-10 * w[0]:
            return solve(a, neg, step)
        return False
    b = a.copy()
    for i in range(m):
        di = a[i, i] if a[i, i] != 0.0 else 1.0
        b[i, i] += lam * di
    return solve(b, neg, step)








@jit
def _gauss_newton(q, x):
    """gauss_newton + _polish of `_numerics` on the radial model; (status, iterations)."""
    m = x.shape[0]
    a = np.empty((m, m))
    g = np.empty(m)
    an = np.empty((m, m))
    gn = np.empty(m)
    step = np.empty(m)
    xn = np.empty(m)
    none, none2 = np.empty(0), np.empty((0, 0))  # _radial's outputs, unused here
    cost = _radial(q, x, a, g, none, none2)
    lam = 0.0
    tol = 8.0 * EPS
    floor = q.shape[0] * (16.0 * EPS) ** 2
    for it in range(1, _MAX_ITER + 1):
        if cost <= floor:
            return 0, it
        if not _gn_step(a, g, lam, step):
            return 1, it
        size = norm(step)
        if size <= tol * (1.0 + norm(x)):
            return 0, it
        pred = math.inf
        if lam == 0.0:
            pred = 0.0
            for i in range(m):
                pred -= g[i] * step[i]
        if pred <= 1e-6 * cost:
            return _polish(q, x, step, it, size)
        for i in range(m):
            xn[i] = x[i] + step[i]
        cn = _radial(q, xn, an, gn, none, none2)
        if math.isfinite(cn) and cn <= cost * (1.0 + 4.0 * EPS) + 1e-300:
            x[:] = xn
            a, an = an, a
            g, gn = gn, g
            cost = cn
            lam = 0.0 if lam < 1e-12 else lam / 10.0
        else:
            lam = 1e-6 if lam == 0.0 else lam * 10.0
            if lam > 1e12:
                return 0, it
    return 1, _MAX_ITER


@jit
def _polish(q, x, step, it, prev):
    """Plain Gauss-Newton steps down to the rounding floor; keeps the best iterate."""
    m = x.shape[0]
    a = np.empty((m, m))
    g = np.empty(m)
    best = prev
    best_x = x.copy()
    tol = 8.0 * EPS
    while True:
        if it >= _MAX_ITER:
            return 1, it
        it += 1
        for i in range(m):
            x[i] += step[i]
        _radial(q, x, a, g, np.empty(0), np.empty((0, 0)))
        if not _gn_step(a, g, 0.0, step):
            return 1, it
        size = norm(step)
        if size < best:
            best = size
            best_x[:] = x
        if size <= tol * (1.0 + norm(x)) or size > 0.5 * prev:
            break
        prev = size
    x[:] = best_x
    return 0, it


@jit
def _kasa(q, x):
    """Algebraic (Kasa) start in centred, scaled coordinates, into x.

    Returns the status (1: singular, or too thin to settle here) after the numpy
    path's is_thin test on the Gram matrix, which is the block a[:d, :d] of the sums.
    The sums are kept in scalars (for circles the third coordinate is zero).
    """
    n, d = q.shape
    m = d + 1
    three = d == 3
    s00 = s01 = s02 = s11 = s12 = s22 = s0 = s1 = s2 = r0 = r1 = r2 = r3 = 0.0
    for i in range(n):
        u = q[i, 0]
        v = q[i, 1]
        w = q[i, 2] if three else 0.0
        b = u * u + v * v + w * w
        s00 += u * u
        s01 += u * v
        s02 += u * w
        s11 += v * v
        s12 += v * w
        s22 += w * w
        s0 += u
        s1 += v
        s2 += w
        r0 += u * b
        r1 += v * b
        r2 += w * b
        r3 += b
    a = np.empty((m, m))
    rhs = np.empty(m)
    a[0, 0] = s00
    a[0, 1] = a[1, 0] = s01
    a[1, 1] = s11
    a[0, d] = a[d, 0] = s0
    a[1, d] = a[d, 1] = s1
    rhs[0] = r0
    rhs[1] = r1
    if three:
        a[0, 2] = a[2, 0] = s02
        a[1, 2] = a[2, 1] = s12
        a[2, 2] = s22
        a[2, 3] = a[3, 2] = s2
        rhs[2] = r2
    rhs[d] = r3
    w, _ = sym_eig(a[:d, :d].copy())
    # Collinear (and, for spheres, coplanar) data near the threshold: numpy decides.
    if w[1] <= _THIN_QUICK * w[0] or (d == 3 and w[2] <= _THIN_QUICK * w[0]):
        return 1
    a[d, d] = n
    sol = np.empty(m)
    if not solve(a, rhs, sol):
        return 1
    cc = 0.0
    for k in range(d):
        x[k] = sol[k] / 2.0
        cc += x[k] * x[k]
    x[d] = math.sqrt(max(sol[d] + cc, 1e-300))
    return 0


@jit(hold_gil=True)  # small fits only (SMALL points at most)
def radial_fit(points, out, check):
    """Least-squares circle (d = 2) or sphere (d = 3) of (n, d) points, into `out`.

    `out` (length RADIAL_HEAD[d] + n) receives the centre (d), the covariance
    ((d + 1)^2), then radius, least and greatest residual, rms, arc coverage,
    condition, iterations, has-covariance and certified, then the residuals. Returns
    the status (module docstring); with `check`, 2 when the input fails `checked`.
    """
    n, d = points.shape
    m = d + 1
    if check and not checked(points, m):
        return 2
    head = d + m * m + 9
    resid = out[head:]
    q = np.empty((n, d))
    centroid, scale = centre(points, True, q)
    x = np.empty(m)
    if _kasa(q, x):
        return 1
    status, iters = _gauss_newton(q, x)
    if status != 0:
        return 1
    cover = arc_coverage_about(q[:, 0], q[:, 1], x[0], x[1]) if d == 2 else 0.0
    # One Gauss-Newton step in the input's own units removes the rounding of mapping
    # the scaled solution back; residuals are updated linearly (the step is tiny).
    start = np.empty(m)
    for k in range(d):
        start[k] = centroid[k] + scale * x[k]
    start[d] = scale * x[d]
    a = np.empty((m, m))
    g = np.empty(m)
    u = np.empty((n, d))
    _radial(points, start, a, g, resid, u)
    step = np.empty(m)
    if solve(a, -g, step):
        for i in range(n):
            corr = step[d]
            for k in range(d):
                corr += u[i, k] * step[k]
            resid[i] -= corr
        for i in range(m):
            for j in range(m):
                g[i] += a[i, j] * step[j]
            start[i] += step[i]
    lo, hi, rr = stats(resid)
    rms = math.sqrt(rr / n)
    cov = out[d:d + m * m].reshape((m, m))
    has_cov, cond, certified = derived(a, g, rr, n, scale, m, cov)
    out[:d] = start[:d]
    info = out[d + m * m:head]
    info[0], info[1], info[2], info[3], info[4] = start[d], lo, hi, rms, cover
    info[5], info[6], info[7], info[8] = cond, iters, has_cov, certified
    return 0
