"""Numerical building blocks shared by the fits: frames, Gauss-Newton, certificates."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from ..errors import ConvergenceError

EPS = float(np.finfo(np.float64).eps)

__all__ = [
    "EPS",
    "centre_and_scale",
    "centred_columns",
    "is_thin",
    "gram",
    "combine",
    "principal_axes",
    "orient_largest_positive",
    "orient_along",
    "gauss_newton",
    "is_stationary",
    "stationary_normal",
    "column_condition",
    "condition_normal",
    "covariance",
    "covariance_normal",
    "arc_coverage",
    "arc_coverage_about",
]


# Below this many points the numpy paths are as fast as a compiled pass, and a first
# call does not pay for loading numba (about 0.2-0.5 s) and its cached kernels.
COMPILED_FROM = 4096


def centre_and_scale(points: np.ndarray) -> tuple[np.ndarray, float, np.ndarray]:
    """Return (centroid, scale, scaled) with scaled = (points - centroid) / scale.

    The scale is the rms distance from the centroid, so the scaled data have unit
    spread; CMM data sit far from the origin with tiny deviations, and solving in
    these coordinates keeps every step at the float64 limit.
    """
    if points.shape[0] > COMPILED_FROM and points.flags.c_contiguous:
        from . import _centre_kernels

        centroid, scale, q = _centre_kernels.centre_and_scale(points)
        return centroid, float(scale), q
    # Averaging offsets from one data point keeps the centroid's rounding error
    # relative to the spread of the data rather than to its distance from the origin.
    ref = points[0]
    q = points - ref
    shift = q.mean(axis=0)
    q -= shift
    centroid = ref + shift
    scale = math.sqrt(float(np.einsum("ij,ij->", q, q)) / points.shape[0])
    if scale == 0.0:
        scale = 1.0
    q /= scale
    return centroid, scale, q


def centred_columns(points: np.ndarray, *, scaled: bool = True
                    ) -> tuple[np.ndarray, float, list[np.ndarray]]:
    """Like :func:`centre_and_scale`, but as contiguous columns (one array per axis).

    Iterative fits read each coordinate many times; contiguous columns make those
    passes cheap, and building them directly avoids an (n, d) temporary.
    """
    n, d = points.shape
    ref = points[0]
    cols = [points[:, k] - ref[k] for k in range(d)]
    shift = np.array([c.mean() for c in cols])
    for c, m in zip(cols, shift, strict=True):
        c -= m
    if not scaled:
        return ref + shift, 1.0, cols
    scale = math.sqrt(sum(float(c @ c) for c in cols) / n)
    if scale == 0.0:
        scale = 1.0
    for c in cols:
        c /= scale
    return ref + shift, scale, cols


def gram(cols: list[np.ndarray]) -> np.ndarray:
    """The Gram matrix of columns: one pass of dot products."""
    d = len(cols)
    out = np.empty((d, d))
    for i in range(d):
        for j in range(i, d):
            out[i, j] = out[j, i] = float(cols[i] @ cols[j])
    return out


def is_thin(cols: list[np.ndarray], k: int, ratio: float,
            gram_matrix: np.ndarray | None = None) -> bool:
    """Whether the k-th singular value of the centred data is <= ratio * the largest.

    The Gram matrix settles clear cases in one pass; only near the threshold (where
    it would lose the digits) is the exact QR/SVD computed.
    """
    g = gram(cols) if gram_matrix is None else gram_matrix
    w = np.linalg.eigvalsh(g)[::-1]
    if w[k] > (1e3 * ratio) ** 2 * w[0]:
        return False
    s, _ = principal_axes(np.column_stack(cols))
    return bool(s[k] <= ratio * s[0])


def combine(cols: list[np.ndarray], v: np.ndarray) -> np.ndarray:
    """sum_k cols[k] * v[k]: the coordinates of the data along `v`."""
    out = cols[0] * v[0]
    for c, vk in zip(cols[1:], v[1:], strict=True):
        out += c * vk
    return out


def principal_axes(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Singular values and right singular vectors (rows) of a centred array.

    A thin QR first reduces the (n, d) array to d x d, so big inputs cost one pass.
    """
    if q.shape[0] > 4 * q.shape[1]:
        r = np.linalg.qr(q, mode="r")
        _, s, vt = np.linalg.svd(r)
    else:
        _, s, vt = np.linalg.svd(q, full_matrices=True)
        s = np.concatenate([s, np.zeros(q.shape[1] - s.shape[0])])
    return s, vt


def orient_largest_positive(v: np.ndarray) -> np.ndarray:
    """Flip `v` so that its largest-magnitude component is positive."""
    i = int(np.argmax(np.abs(v)))
    return -v if v[i] < 0 else v


def orient_along(v: np.ndarray, ref: np.ndarray) -> np.ndarray:
    """Flip `v` so that it points along `ref` (or by the largest component if ref ~ 0)."""
    d = float(np.dot(v, ref))
    if d == 0.0:
        return orient_largest_positive(v)
    return -v if d < 0 else v


def covariance_normal(a: np.ndarray, resid: np.ndarray, n_params: int) -> np.ndarray | None:
    """sigma^2 A^-1 for A = J^T J, sigma^2 = |r|^2 / (n - p); None without degrees of freedom."""
    dof = resid.shape[0] - n_params
    if dof <= 0:
        return None
    sigma2 = float(resid @ resid) / dof
    try:
        inv = np.linalg.inv(a)
    except np.linalg.LinAlgError:
        return None
    return sigma2 * inv


def covariance(jac: np.ndarray, resid: np.ndarray, n_params: int) -> np.ndarray | None:
    """sigma^2 (J^T J)^-1 with sigma^2 = |r|^2 / (n - p); None without degrees of freedom."""
    return covariance_normal(jac.T @ jac, resid, n_params)


def condition_normal(a: np.ndarray) -> float:
    """Condition number of J (columns scaled to unit norm), from A = J^T J."""
    norms = np.sqrt(np.diag(a)).copy()
    norms[norms == 0] = 1.0
    w = np.linalg.eigvalsh(a / np.outer(norms, norms))
    if w[0] <= 0:
        return math.inf
    return math.sqrt(w[-1] / w[0])


def column_condition(jac: np.ndarray) -> float:
    """Condition number of `jac` after scaling each column to unit norm."""
    return condition_normal(jac.T @ jac)


def stationary_normal(a: np.ndarray, g: np.ndarray, resid: np.ndarray,
                      scale: float = 1.0) -> bool:
    """Check J^T r = 0 to rounding, given A = J^T J and g = J^T r.

    Each component of g is compared with what rounding of the residuals (about
    eps * scale each) can produce, and with a 1e-9 cosine between r and the column.
    """
    n = resid.shape[0]
    cn = np.sqrt(np.diag(a))
    rn = math.sqrt(float(resid @ resid))
    bound = cn * (1e-9 * rn + 64.0 * EPS * scale * math.sqrt(n))
    return bool(np.all(np.abs(g) <= bound))


def is_stationary(jac: np.ndarray, resid: np.ndarray, scale: float = 1.0) -> bool:
    """Check the least-squares optimality condition J^T r = 0 to rounding."""
    return stationary_normal(jac.T @ jac, jac.T @ resid, resid, scale)


def gauss_newton(
    fun: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray, np.ndarray]],
    x0: np.ndarray,
    *,
    jac: Callable[[np.ndarray], np.ndarray] | None = None,
    max_iter: int = 200,
    what: str = "fit",
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, int]:
    """Minimise |r(x)|^2 by Gauss-Newton with Levenberg-Marquardt safeguarding.

    Parameters
    ----------
    fun : callable
        ``fun(x) -> (r, A, g)``: the residuals, A = J^T J and g = J^T r. Working
        with the normal equations keeps each iteration to a few passes over the data.
    x0 : numpy.ndarray
        Starting point, in well-scaled coordinates.
    jac : callable, optional
        ``jac(x) -> J``, used for a QR step when A is too poorly conditioned for
        the normal equations.

    Returns
    -------
    x, r, A, g, iterations
        The solution, with the residuals and normal equations there.

    Raises
    ------
    ConvergenceError
        If the steps have not shrunk to rounding level after `max_iter` iterations.
    """
    x = np.array(x0, dtype=np.float64)
    r, a, g = fun(x)
    cost = float(r @ r)
    lam = 0.0
    tol = 8.0 * EPS
    # Residuals at the rounding level of the (unit-scaled) data: an exact fit, such
    # as three points on a circle. Its steps are rounding noise times the condition
    # number and can stay above `tol` forever, so stop here.
    floor = r.size * (16.0 * EPS) ** 2
    for it in range(1, max_iter + 1):
        if cost <= floor:
            return x, r, a, g, it
        step = _solve_step(a, g, lam, x, r, jac)
        size = float(np.linalg.norm(step))
        if size <= tol * (1.0 + float(np.linalg.norm(x))):
            return x, r, a, g, it
        # Gauss-Newton's predicted decrease of the cost; once it is a tiny part of
        # the cost, the cost's own rounding noise (from the cancellation inside each
        # residual) can exceed it, so comparing costs would reject exact steps.
        pred = -float(g @ step) if lam == 0.0 else math.inf
        if pred <= 1e-6 * cost:
            return _polish(fun, jac, x, r, a, g, step, it, max_iter, what)
        xn = x + step
        rn, an, gn = fun(xn)
        cn = float(rn @ rn)
        if np.isfinite(cn) and cn <= cost * (1.0 + 4.0 * EPS) + 1e-300:
            x, r, a, g = xn, rn, an, gn
            cost = cn
            lam = 0.0 if lam < 1e-12 else lam / 10.0
        else:
            lam = 1e-6 if lam == 0.0 else lam * 10.0
            if lam > 1e12:
                # No descent direction left: at a minimum to rounding.
                return x, r, a, g, it
    raise ConvergenceError(
        f"the least-squares {what} did not converge in {max_iter} iterations.",
        partial=x,
    )


def _polish(fun, jac, x, r, a, g, step, it, max_iter, what):
    """Plain Gauss-Newton steps inside the quadratic basin, down to rounding level.

    The steps shrink quadratically until rounding noise in the residuals takes
    over; the iterate whose outgoing step is smallest is returned.
    """
    prev = float(np.linalg.norm(step))
    best = (prev, x, r, a, g)
    tol = 8.0 * EPS
    while True:
        if it >= max_iter:
            raise ConvergenceError(
                f"the least-squares {what} did not converge in {max_iter} iterations.",
                partial=x,
            )
        it += 1
        x = x + step
        r, a, g = fun(x)
        step = _solve_step(a, g, 0.0, x, r, jac)
        size = float(np.linalg.norm(step))
        if size < best[0]:
            best = (size, x, r, a, g)
        if size <= tol * (1.0 + float(np.linalg.norm(x))) or size > 0.5 * prev:
            # Converged, or the steps stopped halving: the rounding floor.
            break
        prev = size
    _, x, r, a, g = best
    return x, r, a, g, it


def _solve_step(a, g, lam, x, r, jac):
    if lam == 0.0:
        w = np.linalg.eigvalsh(a)
        if w[0] > 1e-10 * w[-1]:
            try:
                return np.linalg.solve(a, -g)
            except np.linalg.LinAlgError:
                pass
        if jac is not None:
            # Poorly conditioned normal equations: use QR on J itself.
            return np.linalg.lstsq(jac(x), -r, rcond=None)[0]
        return np.linalg.lstsq(a, -g, rcond=None)[0]
    diag = np.diag(a).copy()
    diag[diag == 0] = 1.0
    return np.linalg.solve(a + lam * np.diag(diag), -g)


def arc_coverage_about(x: np.ndarray, y: np.ndarray, cx: float, cy: float) -> float:
    """The arc that points (x, y) cover about (cx, cy), in radians, in O(n).

    The same value as ``arc_coverage(arctan2(y - cy, x - cx))`` (to rounding). Large
    sets skip the n arctangents and the sort with a compiled pseudo-angle bucket pass;
    small ones keep the sort, which is cheap there and needs no compiler loaded.
    """
    if x.shape[0] <= COMPILED_FROM:
        return arc_coverage(np.arctan2(y - cy, x - cx))
    from . import _arc_kernels

    return float(_arc_kernels.arc_coverage_about(x, y, float(cx), float(cy)))


def arc_coverage(angles: np.ndarray) -> float:
    """2*pi minus the largest gap between the angles (radians), computed exactly."""
    if angles.size < 2:
        return 0.0
    two_pi = 2.0 * math.pi
    t = np.sort(np.mod(angles, two_pi))
    gaps = np.diff(t)
    return two_pi - max(float(gaps.max()), two_pi - float(t[-1] - t[0]))
