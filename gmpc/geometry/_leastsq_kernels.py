"""Compiled least-squares circle (2-D), sphere and plane for small point sets.

The algorithms of `_leastsq`, step for step, as loops: a fit of 100 points costs
microseconds instead of hundreds of small numpy calls. Each kernel also computes the
derived figures (covariance, condition number, certificate). Status 1 means the input
needs a branch only the numpy path has (near the collinear or coplanar threshold,
normal equations too poorly conditioned for a direct solve, no convergence); the
caller then runs numpy, which decides and raises as before. Self-contained: numba's
per-file cache does not notice edits to kernels imported from another module.
"""

from __future__ import annotations

import math

import numpy as np

from ._jit import jit

__all__ = ["radial_fit", "plane_fit"]

_EPS = 2.220446049250313e-16
_FLAT = 1e-10
# is_thin's quick test: the k-th eigenvalue of the Gram matrix above this ratio of the
# largest one settles "not thin" (the numpy path's own threshold, (1e3 * _FLAT)^2).
_THIN_QUICK = (1e3 * _FLAT) ** 2
_MAX_ITER = 200


@jit
def _sym_eig(a):
    """Eigenvalues (decreasing) and eigenvectors (rows) of a small symmetric matrix.

    Cyclic Jacobi rotations: accurate to rounding relative to the largest eigenvalue,
    like LAPACK's, and free of any library call.
    """
    m = a.shape[0]
    w = a.copy()
    v = np.eye(m)
    for _ in range(60):
        rotated = False
        for p in range(m - 1):
            for q in range(p + 1, m):
                apq = w[p, q]
                # Negligible against the diagonal (the test that keeps Jacobi's small
                # eigenvalues relatively accurate): drop it instead of rotating.
                if abs(apq) <= 1e-18 * math.sqrt(abs(w[p, p] * w[q, q])):
                    w[p, q] = 0.0
                    w[q, p] = 0.0
                    continue
                rotated = True
                theta = (w[q, q] - w[p, p]) / (2.0 * apq)
                if abs(theta) > 1e150:
                    t = 0.5 / abs(theta)
                else:
                    t = 1.0 / (abs(theta) + math.sqrt(theta * theta + 1.0))
                if theta < 0.0:
                    t = -t
                c = 1.0 / math.sqrt(t * t + 1.0)
                s = t * c
                for k in range(m):
                    if k != p and k != q:
                        akp = w[k, p]
                        akq = w[k, q]
                        w[k, p] = w[p, k] = c * akp - s * akq
                        w[k, q] = w[q, k] = s * akp + c * akq
                    vkp = v[k, p]
                    vkq = v[k, q]
                    v[k, p] = c * vkp - s * vkq
                    v[k, q] = s * vkp + c * vkq
                # The rotation zeroes this pair exactly; store that, not its rounding.
                w[p, p] -= t * apq
                w[q, q] += t * apq
                w[p, q] = w[q, p] = 0.0
        if not rotated:
            break
    # Decreasing order, eigenvectors as rows (a selection sort: m <= 4).
    vals = np.empty(m)
    for i in range(m):
        vals[i] = w[i, i]
    for i in range(m):
        best = i
        for j in range(i + 1, m):
            if vals[j] > vals[best]:
                best = j
        if best != i:
            vals[i], vals[best] = vals[best], vals[i]
            for k in range(m):
                v[k, i], v[k, best] = v[k, best], v[k, i]
    return vals, v.T


@jit
def _lu(a, rhs):
    """Solve a x = rhs for every column of rhs, in place; the LU factor, or None.

    Gaussian elimination with partial pivoting on a copy of a; None if a is singular.
    """
    m = a.shape[0]
    lu = a.copy()
    for k in range(m):
        piv = k
        for i in range(k + 1, m):
            if abs(lu[i, k]) > abs(lu[piv, k]):
                piv = i
        if lu[piv, k] == 0.0:
            return None
        if piv != k:
            for j in range(m):
                lu[k, j], lu[piv, j] = lu[piv, j], lu[k, j]
            for j in range(rhs.shape[1]):
                rhs[k, j], rhs[piv, j] = rhs[piv, j], rhs[k, j]
        for i in range(k + 1, m):
            f = lu[i, k] / lu[k, k]
            for j in range(k + 1, m):
                lu[i, j] -= f * lu[k, j]
            for j in range(rhs.shape[1]):
                rhs[i, j] -= f * rhs[k, j]
    for c in range(rhs.shape[1]):
        for k in range(m - 1, -1, -1):
            t = rhs[k, c]
            for j in range(k + 1, m):
                t -= lu[k, j] * rhs[j, c]
            rhs[k, c] = t / lu[k, k]
    return lu


@jit
def _solve(a, b, out):
    """Solve a x = b (partial pivoting) into out; False if a is singular."""
    out[:] = b
    return _lu(a, out.reshape((out.shape[0], 1))) is not None


@jit
def _inverse(a, out):
    """Inverse of a small matrix into out; False if singular."""
    out[:, :] = 0.0
    for i in range(a.shape[0]):
        out[i, i] = 1.0
    return _lu(a, out) is not None


@jit
def _derived(a, g, resid, scale, n_params, cov):
    """(has covariance, condition number, certified) from A = J^T J and g = J^T r.

    The numpy path's covariance_normal, condition_normal and stationary_normal.
    """
    n = resid.shape[0]
    m = a.shape[0]
    rr = 0.0
    for i in range(n):
        rr += resid[i] * resid[i]
    has_cov = False
    if n - n_params > 0 and _inverse(a, cov):
        sigma2 = rr / (n - n_params)
        for i in range(m):
            for j in range(m):
                cov[i, j] *= sigma2
        has_cov = True
    norms = np.sqrt(np.diag(a))
    nz = np.where(norms == 0.0, 1.0, norms)
    w, _ = _sym_eig(a / np.outer(nz, nz))
    cond = math.inf if w[m - 1] <= 0.0 else math.sqrt(w[0] / w[m - 1])
    rn = math.sqrt(rr)
    slack = 1e-9 * rn + 64.0 * _EPS * scale * math.sqrt(n)
    certified = True
    for i in range(m):
        if abs(g[i]) > norms[i] * slack:
            certified = False
    return has_cov, cond, certified


@jit
def _centre(points, scaled, q):
    """Centroid and scale, and q = (points - centroid) / scale, both (n, d)."""
    n, d = points.shape
    centroid = np.empty(d)
    for k in range(d):
        ref = points[0, k]
        s = 0.0
        for i in range(n):
            q[i, k] = points[i, k] - ref
            s += q[i, k]
        m = s / n
        for i in range(n):
            q[i, k] -= m
        centroid[k] = ref + m
    scale = 1.0
    if scaled:
        ss = 0.0
        for i in range(n):
            for k in range(d):
                ss += q[i, k] * q[i, k]
        scale = math.sqrt(ss / n)
        if scale == 0.0:
            scale = 1.0
        for i in range(n):
            for k in range(d):
                q[i, k] /= scale
    return centroid, scale


@jit
def _gram(q):
    n, d = q.shape
    g = np.zeros((d, d))
    for i in range(n):
        for a in range(d):
            for b in range(a, d):
                g[a, b] += q[i, a] * q[i, b]
    for a in range(d):
        for b in range(a):
            g[a, b] = g[b, a]
    return g


@jit
def _radial(q, x, a, g):
    """A = J^T J and g = J^T r of the radial residuals about x; returns |r|^2.

    The residuals are rho_i - R about centre x[:-1] and J = [-u, -1], u the unit
    vectors from the centre. One pass with the sums in scalar accumulators (three
    times faster than accumulating into array entries); for circles (d = 2) the third
    coordinate is taken as zero.
    """
    n, d = q.shape
    three = d == 3
    cx, cy, cz, big_r = x[0], x[1], x[2] if three else 0.0, x[d]
    s00 = s01 = s02 = s11 = s12 = s22 = s0 = s1 = s2 = g0 = g1 = g2 = sr = rr = 0.0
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
def _radial_resid(q, x, r, u):
    """Residuals rho_i - R (into r) and unit vectors (into u, (n, d)) about x."""
    n, d = q.shape
    for i in range(n):
        rho = 0.0
        for k in range(d):
            dk = q[i, k] - x[k]
            u[i, k] = dk
            rho += dk * dk
        rho = math.sqrt(rho)
        inv = 1.0 / rho if rho > 0.0 else 0.0
        for k in range(d):
            u[i, k] *= inv
        r[i] = rho - x[d]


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
            return _solve(a, neg, step)
        w, _ = _sym_eig(a)
        if w[m - 1] > 1e-10 * w[0]:
            return _solve(a, neg, step)
        return False
    b = a.copy()
    for i in range(m):
        di = a[i, i] if a[i, i] != 0.0 else 1.0
        b[i, i] += lam * di
    return _solve(b, neg, step)


@jit
def _orient(v):
    """Flip v in place so that its largest-magnitude component is positive."""
    big = 0
    for k in range(v.shape[0]):
        if abs(v[k]) > abs(v[big]):
            big = k
    if v[big] < 0.0:
        v *= -1.0


@jit
def _quad(u, m, v):
    """u^T m v for 3-vectors."""
    s = 0.0
    for k in range(3):
        for t in range(3):
            s += u[k] * m[k, t] * v[t]
    return s


@jit
def _norm(v):
    s = 0.0
    for i in range(v.shape[0]):
        s += v[i] * v[i]
    return math.sqrt(s)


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
    cost = _radial(q, x, a, g)
    lam = 0.0
    tol = 8.0 * _EPS
    floor = q.shape[0] * (16.0 * _EPS) ** 2
    for it in range(1, _MAX_ITER + 1):
        if cost <= floor:
            return 0, it
        if not _gn_step(a, g, lam, step):
            return 1, it
        size = _norm(step)
        if size <= tol * (1.0 + _norm(x)):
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
        cn = _radial(q, xn, an, gn)
        if math.isfinite(cn) and cn <= cost * (1.0 + 4.0 * _EPS) + 1e-300:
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
    tol = 8.0 * _EPS
    while True:
        if it >= _MAX_ITER:
            return 1, it
        it += 1
        for i in range(m):
            x[i] += step[i]
        _radial(q, x, a, g)
        if not _gn_step(a, g, 0.0, step):
            return 1, it
        size = _norm(step)
        if size < best:
            best = size
            best_x[:] = x
        if size <= tol * (1.0 + _norm(x)) or size > 0.5 * prev:
            break
        prev = size
    x[:] = best_x
    return 0, it


@jit
def _kasa(q, x):
    """Algebraic (Kasa) start in centred, scaled coordinates, into x.

    Returns the status (1: singular, or too thin to settle here) after the numpy
    path's is_thin test on the Gram matrix, which is the block a[:d, :d] of the sums.
    """
    n, d = q.shape
    m = d + 1
    a = np.zeros((m, m))
    rhs = np.zeros(m)
    for i in range(n):
        b = 0.0
        for k in range(d):
            b += q[i, k] * q[i, k]
        for k in range(d):
            for j in range(k, d):
                a[k, j] += q[i, k] * q[i, j]
            a[k, d] += q[i, k]
            rhs[k] += q[i, k] * b
        rhs[d] += b
    for k in range(m):
        for j in range(k):
            a[k, j] = a[j, k]
    w, _ = _sym_eig(a[:d, :d].copy())
    # Collinear (and, for spheres, coplanar) data near the threshold: numpy decides.
    if w[1] <= _THIN_QUICK * w[0] or (d == 3 and w[2] <= _THIN_QUICK * w[0]):
        return 1
    a[d, d] = n
    sol = np.empty(m)
    if not _solve(a, rhs, sol):
        return 1
    cc = 0.0
    for k in range(d):
        x[k] = sol[k] / 2.0
        cc += x[k] * x[k]
    x[d] = math.sqrt(max(sol[d] + cc, 1e-300))
    return 0


@jit
def _arc_cover(q, cx, cy):
    """2*pi minus the largest angular gap of the points about (cx, cy) (arc_coverage)."""
    n = q.shape[0]
    if n < 2:
        return 0.0
    two_pi = 2.0 * math.pi
    t = np.empty(n)
    for i in range(n):
        ang = math.atan2(q[i, 1] - cy, q[i, 0] - cx)
        # np.mod's convention: the result has the divisor's sign.
        if ang < 0.0:
            ang += two_pi
        t[i] = ang
    t.sort()
    gap = two_pi - (t[n - 1] - t[0])
    for i in range(1, n):
        if t[i] - t[i - 1] > gap:
            gap = t[i] - t[i - 1]
    return two_pi - gap


@jit
def _stats(resid):
    """Least and greatest residual, and the rms."""
    lo = math.inf
    hi = -math.inf
    rr = 0.0
    for v in resid:
        lo = min(lo, v)
        hi = max(hi, v)
        rr += v * v
    return lo, hi, math.sqrt(rr / resid.shape[0])


@jit
def radial_fit(points):
    """Least-squares circle (d = 2) or sphere (d = 3) of (n, d) points.

    Returns (status, centre, resid, cov, iterations, flags, info) with flags =
    (has covariance, certified) and info = (radius, least resid, greatest resid, rms,
    arc coverage, condition); see the module docstring for `status`.
    """
    n, d = points.shape
    m = d + 1
    q = np.empty((n, d))
    centroid, scale = _centre(points, True, q)
    centre = np.empty(d)
    resid = np.empty(n)
    cov = np.empty((m, m))
    info = np.zeros(6)
    x = np.empty(m)
    if _kasa(q, x):
        return 1, centre, resid, cov, 0, (False, False), info
    status, iters = _gauss_newton(q, x)
    if status != 0:
        return 1, centre, resid, cov, iters, (False, False), info
    if d == 2:
        info[4] = _arc_cover(q, x[0], x[1])
    # One Gauss-Newton step in the input's own units removes the rounding of mapping
    # the scaled solution back; residuals are updated linearly (the step is tiny).
    start = np.append(centroid + scale * x[:d], scale * x[d])
    a = np.empty((m, m))
    g = np.empty(m)
    u = np.empty((n, d))
    _radial(points, start, a, g)
    _radial_resid(points, start, resid, u)
    step = np.empty(m)
    if _solve(a, -g, step):
        for i in range(n):
            corr = step[d]
            for k in range(d):
                corr += u[i, k] * step[k]
            resid[i] -= corr
        g = g + (a * step).sum(axis=1)
        start += step
    centre[:] = start[:d]
    has_cov, cond, certified = _derived(a, g, resid, scale, m, cov)
    lo, hi, rms = _stats(resid)
    info[0], info[1], info[2], info[3], info[5] = start[d], lo, hi, rms, cond
    return 0, centre, resid, cov, iters, (has_cov, certified), info


@jit
def plane_fit(points):
    """Least-squares plane of (n, 3) points, as `_leastsq.plane_least_squares`.

    Returns (status, centroid, normal, dev, cov, flags, info) with flags = (has
    covariance, certified) and info = (least dev, greatest dev, rms, condition).
    """
    n = points.shape[0]
    q = np.empty((n, 3))
    centroid, _ = _centre(points, False, q)
    normal = np.empty(3)
    dev = np.empty(n)
    cov = np.empty((3, 3))
    info = np.zeros(4)
    gm = _gram(q)
    w, axes = _sym_eig(gm)
    if w[1] <= _THIN_QUICK * w[0]:
        return 1, centroid, normal, dev, cov, (False, False), info
    for k in range(3):
        normal[k] = axes[2, k]
    qd = np.empty(3)
    e1 = np.empty(3)
    e2 = np.empty(3)
    sums = np.zeros(3)
    sdev = 0.0
    for _pass in range(2):
        qd[:] = 0.0
        sums[:] = 0.0
        sdev = 0.0
        for i in range(n):
            s = q[i, 0] * normal[0] + q[i, 1] * normal[1] + q[i, 2] * normal[2]
            dev[i] = s
            sdev += s
            for k in range(3):
                qd[k] += q[i, k] * s
                sums[k] += q[i, k]
        if _pass == 1:
            break
        # One Gauss-Newton step on the two tilts, with residuals evaluated on the data.
        for j in range(2):
            uu = _quad(axes[j], gm, axes[j])
            if uu > 0.0:
                normal -= (axes[j] * qd).sum() / uu * axes[j]
        normal /= _norm(normal)
        e1[:] = axes[0] - (axes[0] * normal).sum() * normal
        e1 /= _norm(e1)
        _orient(e1)  # as the numpy path: the eigenvector's sign is arbitrary
        e2[0] = normal[1] * e1[2] - normal[2] * e1[1]
        e2[1] = normal[2] * e1[0] - normal[0] * e1[2]
        e2[2] = normal[0] * e1[1] - normal[1] * e1[0]
        _orient(normal)
    a = np.empty((3, 3))
    a[0, 0] = n
    a[0, 1] = a[1, 0] = -(e1[0] * sums[0] + e1[1] * sums[1] + e1[2] * sums[2])
    a[0, 2] = a[2, 0] = -(e2[0] * sums[0] + e2[1] * sums[1] + e2[2] * sums[2])
    a[1, 1] = _quad(e1, gm, e1)
    a[1, 2] = a[2, 1] = _quad(e1, gm, e2)
    a[2, 2] = _quad(e2, gm, e2)
    grad = np.empty(3)
    grad[0] = -sdev
    grad[1] = e1[0] * qd[0] + e1[1] * qd[1] + e1[2] * qd[2]
    grad[2] = e2[0] * qd[0] + e2[1] * qd[1] + e2[2] * qd[2]
    scale = math.sqrt((gm[0, 0] + gm[1, 1] + gm[2, 2]) / n)
    if scale == 0.0:
        scale = 1.0
    has_cov, _, certified = _derived(a, grad, dev, scale, 3, cov)
    gap = w[1] - w[2]
    lo, hi, rms = _stats(dev)
    info[0] = lo
    info[1] = hi
    info[2] = rms
    info[3] = math.inf if gap <= 0.0 else w[0] / gap
    return 0, centroid, normal, dev, cov, (has_cov, certified), info
