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
    "principal_axes",
    "orient_largest_positive",
    "orient_along",
    "gauss_newton",
    "is_stationary",
    "column_condition",
    "covariance",
    "arc_coverage",
]


def centre_and_scale(points: np.ndarray) -> tuple[np.ndarray, float, np.ndarray]:
    """Return (centroid, scale, scaled) with scaled = (points - centroid) / scale.

    The scale is the rms distance from the centroid, so the scaled data have unit
    spread; CMM data sit far from the origin with tiny deviations, and solving in
    these coordinates keeps every step at the float64 limit.
    """
    # Averaging offsets from one data point keeps the centroid's rounding error
    # relative to the spread of the data rather than to its distance from the origin.
    ref = points[0]
    centroid = ref + (points - ref).mean(axis=0)
    q = points - centroid
    scale = math.sqrt(float(np.einsum("ij,ij->", q, q)) / points.shape[0])
    if scale == 0.0:
        scale = 1.0
    return centroid, scale, q / scale


def principal_axes(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Singular values and right singular vectors (rows) of a centred array.

    A thin QR first reduces the (n, d) array to d x d, so big inputs cost one pass.
    """
    if q.shape[0] > 4 * q.shape[1]:
        r = np.linalg.qr(q, mode="r")
        _, s, vt = np.linalg.svd(r)
    else:
        _, s, vt = np.linalg.svd(q, full_matrices=False)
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


def covariance(jac: np.ndarray, resid: np.ndarray, n_params: int) -> np.ndarray | None:
    """sigma^2 (J^T J)^-1 with sigma^2 = |r|^2 / (n - p); None without degrees of freedom."""
    dof = resid.shape[0] - n_params
    if dof <= 0:
        return None
    sigma2 = float(resid @ resid) / dof
    jtj = jac.T @ jac
    try:
        inv = np.linalg.inv(jtj)
    except np.linalg.LinAlgError:
        return None
    return sigma2 * inv


def column_condition(jac: np.ndarray) -> float:
    """Condition number of `jac` after scaling each column to unit norm."""
    norms = np.sqrt(np.einsum("ij,ij->j", jac, jac))
    norms[norms == 0] = 1.0
    gram = (jac.T @ jac) / np.outer(norms, norms)
    w = np.linalg.eigvalsh(gram)
    if w[0] <= 0:
        return math.inf
    return math.sqrt(w[-1] / w[0])


def is_stationary(jac: np.ndarray, resid: np.ndarray, scale: float = 1.0) -> bool:
    """Check the least-squares optimality condition J^T r = 0 to rounding.

    Each component of J^T r is compared with what rounding of the residuals (about
    eps * scale each) can produce, and with a 1e-9 cosine between r and the column.
    """
    n = resid.shape[0]
    g = np.abs(jac.T @ resid)
    cn = np.sqrt(np.einsum("ij,ij->j", jac, jac))
    rn = math.sqrt(float(resid @ resid))
    bound = cn * (1e-9 * rn + 64.0 * EPS * scale * math.sqrt(n))
    return bool(np.all(g <= bound))


def gauss_newton(
    fun: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]],
    x0: np.ndarray,
    *,
    max_iter: int = 200,
    what: str = "fit",
) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """Minimise |r(x)|^2 by Gauss-Newton with Levenberg-Marquardt safeguarding.

    Parameters
    ----------
    fun : callable
        ``fun(x) -> (r, J)``, the residuals and their Jacobian.
    x0 : numpy.ndarray
        Starting point, in well-scaled coordinates.

    Returns
    -------
    x, r, J, iterations
        The solution, with the residuals and Jacobian there.

    Raises
    ------
    ConvergenceError
        If the steps have not shrunk to rounding level after `max_iter` iterations.
    """
    x = np.array(x0, dtype=np.float64)
    r, jac = fun(x)
    cost = float(r @ r)
    lam = 0.0
    tol = 8.0 * EPS
    for it in range(1, max_iter + 1):
        g = jac.T @ r
        a = jac.T @ jac
        diag = np.diag(a).copy()
        diag[diag == 0] = 1.0
        step = _solve_step(jac, r, a, g, lam, diag)
        size = float(np.linalg.norm(step))
        xsize = 1.0 + float(np.linalg.norm(x))
        small = size <= tol * xsize
        # Near the minimum the cost cannot see the step (its rounding noise, from the
        # cancellation in each residual, is far larger than the decrease), but the
        # Gauss-Newton step is still exact: trust it when it is tiny.
        local = lam == 0.0 and size <= 1e-8 * xsize
        xn = x + step
        rn, jn = fun(xn)
        cn = float(rn @ rn)
        if np.isfinite(cn) and (local or cn <= cost * (1.0 + 4.0 * EPS) + 1e-300):
            x, r, jac = xn, rn, jn
            cost = cn
            lam = 0.0 if lam < 1e-12 else lam / 10.0
            if small:
                return x, r, jac, it
        else:
            if small:
                return x, r, jac, it
            lam = 1e-6 if lam == 0.0 else lam * 10.0
            if lam > 1e12:
                # No descent direction left: at a minimum to rounding.
                return x, r, jac, it
    raise ConvergenceError(
        f"the least-squares {what} did not converge in {max_iter} iterations.",
        partial=x,
    )


def _solve_step(jac, r, a, g, lam, diag):
    if lam == 0.0:
        w = np.linalg.eigvalsh(a)
        if w[0] > 1e-10 * w[-1]:
            try:
                return np.linalg.solve(a, -g)
            except np.linalg.LinAlgError:
                pass
        # Poorly conditioned normal equations: use QR on J itself.
        return np.linalg.lstsq(jac, -r, rcond=None)[0]
    return np.linalg.solve(a + lam * np.diag(diag), -g)


def arc_coverage(angles: np.ndarray) -> float:
    """2*pi minus the largest gap between sorted angles (radians)."""
    if angles.size < 2:
        return 0.0
    t = np.sort(np.mod(angles, 2.0 * math.pi))
    gaps = np.diff(t)
    wrap = 2.0 * math.pi - (t[-1] - t[0])
    biggest = max(float(gaps.max()) if gaps.size else 0.0, wrap)
    return 2.0 * math.pi - biggest
