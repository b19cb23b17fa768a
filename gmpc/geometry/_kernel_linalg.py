"""Small dense linear algebra and checks shared by the compiled least-squares kernels.

Jacobi eigen-decomposition, LU solves and inverses, the derived figures of a fit
(covariance, condition number, certificate) and the input check of the fast call path,
for matrices of at most 4 x 4. Kernel modules that import these pin this file's
source (`_PINNED`): numba caches a kernel by its own file only, so without the pin a
kernel compiled against an older helper would outlive an edit here.
"""

from __future__ import annotations

import math

import numpy as np

from ._jit import jit

__all__ = ["sym_eig", "lu", "solve", "inverse", "derived", "orient", "quad", "norm",
           "stats", "checked", "centre", "EPS", "COORDINATE_LIMIT", "EXTENT_FLOOR"]

EPS = 2.220446049250313e-16
# gmpc._validation's limits, repeated as literals for the compiled check (a test keeps
# them equal).
COORDINATE_LIMIT = 1e100
EXTENT_FLOOR = 1e-100


@jit
def sym_eig(a):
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
def lu(a, rhs):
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
def solve(a, b, out):
    """Solve a x = b (partial pivoting) into out; False if a is singular."""
    out[:] = b
    return lu(a, out.reshape((out.shape[0], 1))) is not None


@jit
def inverse(a, out):
    """Inverse of a small matrix into out; False if singular."""
    out[:, :] = 0.0
    for i in range(a.shape[0]):
        out[i, i] = 1.0
    return lu(a, out) is not None


@jit
def derived(a, g, rr, nres, scale, n_params, cov, with_cond=True):
    """(has covariance, condition number, certified) from A = J^T J and g = J^T r.

    `rr` is |r|^2 over `nres` residuals. The numpy path's covariance_normal,
    condition_normal and stationary_normal; without `with_cond` the condition number
    (an eigenproblem) is skipped and returned as NaN, for fits that report another.
    """
    m = a.shape[0]
    has_cov = False
    if nres - n_params > 0 and inverse(a, cov):
        sigma2 = rr / (nres - n_params)
        for i in range(m):
            for j in range(m):
                cov[i, j] *= sigma2
        has_cov = True
    cond = math.nan
    if with_cond:
        norms = np.empty(m)
        scaled = np.empty((m, m))
        for i in range(m):
            norms[i] = math.sqrt(a[i, i]) if a[i, i] > 0.0 else 1.0
        for i in range(m):
            for j in range(m):
                scaled[i, j] = a[i, j] / (norms[i] * norms[j])
        w, _ = sym_eig(scaled)
        cond = math.inf if w[m - 1] <= 0.0 else math.sqrt(w[0] / w[m - 1])
    slack = 1e-9 * math.sqrt(rr) + 64.0 * EPS * scale * math.sqrt(nres)
    certified = True
    for i in range(m):
        if abs(g[i]) > math.sqrt(a[i, i]) * slack:
            certified = False
    return has_cov, cond, certified


@jit
def orient(v):
    """Flip v in place so that its largest-magnitude component is positive."""
    big = 0
    for k in range(v.shape[0]):
        if abs(v[k]) > abs(v[big]):
            big = k
    if v[big] < 0.0:
        v *= -1.0


@jit
def quad(u, m, v):
    """u^T m v for 3-vectors."""
    s = 0.0
    for k in range(3):
        for t in range(3):
            s += u[k] * m[k, t] * v[t]
    return s


@jit
def norm(v):
    s = 0.0
    for i in range(v.shape[0]):
        s += v[i] * v[i]
    return math.sqrt(s)


@jit
def stats(resid):
    """Least and greatest residual, and the sum of squares."""
    lo = math.inf
    hi = -math.inf
    rr = 0.0
    for v in resid:
        lo = min(lo, v)
        hi = max(hi, v)
        rr += v * v
    return lo, hi, rr


@jit
def checked(points, k):
    """Whether `points` passes `as_points`: finite, within the limits, k distinct rows.

    The fast call path's validation, in one pass plus a short search: any failure
    sends the call to the full path, which raises the error it names.
    """
    n, d = points.shape
    ext = 0.0
    for j in range(d):
        lo = hi = points[0, j]
        for i in range(n):
            v = points[i, j]
            if not abs(v) <= COORDINATE_LIMIT:  # also NaN
                return False
            lo = min(lo, v)
            hi = max(hi, v)
        ext = max(ext, hi - lo)
    if 0.0 < ext < EXTENT_FLOOR:
        return False
    found = np.empty(k, np.int64)
    m = 0
    for i in range(n):
        new = True
        for t in range(m):
            same = True
            for j in range(d):
                if points[i, j] != points[found[t], j]:
                    same = False
                    break
            if same:
                new = False
                break
        if new:
            found[m] = i
            m += 1
            if m == k:
                return True
    return False


@jit
def centre(points, scaled, q):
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
