"""The exchange (dual simplex) solver for discrete Chebyshev problems, and certificates.

The vertical Chebyshev problem ``minimise h subject to |f_i - G_i theta| <= h`` has
p + 1 unknowns (theta, h). Its optimum is fixed by p + 1 reference points ("contacts")
on which the deviations are levelled at +h or -h. The dual simplex method below walks
from one such reference set to the next (Stiefel's exchange): each step solves a
(p+1) x (p+1) system and takes the worst violator into the reference set. Only the
violator search touches all points, so a step costs one vectorised pass.

The dual weights y of the reference satisfy ``sum(y_i s_i G_i) = 0``, ``sum(y) = 1``,
``y >= 0``: this is the alternation (de la Vallee Poussin) condition that certifies the
optimum, for lines (2-1 contacts), planes (facet-vertex or edge-edge) and the linearised
circle (2-2 contacts alternating in angle).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import ConvergenceError
from ._dual import basis_matrix, dual_weights, is_dual_feasible
from ._numerics import EPS

__all__ = [
    "Reference",
    "dual_weights",
    "is_dual_feasible",
    "chebyshev_exchange",
    "solve_on_working_set",
    "sharpness",
    "origin_in_hull",
    "min_width_2d",
    "extreme_indices",
    "fast_axes",
]


@dataclass
class Reference:
    """A reference (basis) of p + 1 points with the signs of their deviations."""

    index: np.ndarray  # global point indices
    sign: np.ndarray  # +1: f - G theta = +h (upper/outer), -1: = -h (lower/inner)


def chebyshev_exchange(g: np.ndarray, f: np.ndarray, ref: Reference, *, tol: float,
                       max_iter: int = 500):
    """Dual simplex for ``min h s.t. |f - g theta| <= h`` from a dual-feasible reference.

    Parameters
    ----------
    g : (n, p) array
        The basis functions at each point.
    f : (n,) array
        The values to approximate.
    ref : Reference
        A dual-feasible starting reference, indices into `g`.
    tol : float
        Violations up to `tol` count as satisfied (rounding of the deviations).

    Returns
    -------
    theta, h, ref, iterations
    """
    idx = ref.index.copy()
    sgn = ref.sign.astype(np.float64).copy()
    for it in range(1, max_iter + 1):
        a = basis_matrix(g[idx], sgn)
        x = np.linalg.solve(a, sgn * f[idx])
        theta, h = x[:-1], x[-1]
        d = f - g @ theta
        ad = np.abs(d)
        k = int(np.argmax(ad))
        if ad[k] - h <= tol:
            return theta, float(h), Reference(idx, sgn), it
        sk = 1.0 if d[k] > 0 else -1.0
        # The dual weights y and the entering column w in one factorisation of a^T
        # (two right-hand sides: the same numbers as two solves, for one call).
        rhs = np.zeros((a.shape[0], 2))
        rhs[-1, 0] = 1.0
        rhs[:-1, 1] = sk * g[k]
        rhs[-1, 1] = 1.0
        yw = np.linalg.solve(a.T, rhs)
        y, w = yw[:, 0], yw[:, 1]
        pos = w > 1e-14 * max(1.0, float(np.abs(w).max()))
        if not pos.any():
            raise ConvergenceError(
                "the Chebyshev exchange found no point to leave the reference set; the "
                "data are degenerate for this fit."
            )
        ratio = np.full(w.shape, np.inf)
        ratio[pos] = np.maximum(y[pos], 0.0) / w[pos]
        leave = int(np.argmin(ratio))
        idx[leave] = k
        sgn[leave] = sk
    raise ConvergenceError(
        f"the Chebyshev exchange did not converge in {max_iter} steps.",
    )


def solve_on_working_set(rows, resid, working: np.ndarray, ref: Reference, *,
                         tol: float, batch: int = 64):
    """Exchange on a working subset, then add violators from all points until none.

    ``rows(idx)`` returns ``(g[idx], f[idx])`` and ``resid(theta)`` returns
    ``f - g theta`` for all points, so the full (n, p) matrix is never built.
    `ref.index` must be a subset of `working` (global indices). Returns
    ``(theta, h, ref, iterations, passes)``; the answer is optimal for all points.
    """
    working = np.unique(np.concatenate([working, ref.index]))
    total = 0
    for passes in range(1, 200):
        pos = np.searchsorted(working, ref.index)
        gw, fw = rows(working)
        try:
            theta, h, sub_ref, it = chebyshev_exchange(gw, fw, Reference(pos, ref.sign),
                                                       tol=tol)
        except ConvergenceError:
            # Cycling on a near-degenerate reference: HiGHS settles the working set.
            from ._minzone_lp import solve_seed_lp

            theta, h, active, signs, _ = solve_seed_lp(gw, fw)
            sub_ref, it = Reference(active, signs), 1
        total += it
        ref = Reference(working[sub_ref.index], sub_ref.sign)
        d = np.abs(resid(theta)) - h
        bad = np.flatnonzero(d > tol)
        if bad.size == 0:
            return theta, h, ref, total, passes
        if bad.size > batch:
            bad = bad[np.argpartition(-d[bad], batch)[:batch]]
        working = np.unique(np.concatenate([working, bad]))
    raise ConvergenceError("the working-set exchange did not converge.")


def extreme_indices(values: np.ndarray, k: int) -> np.ndarray:
    """Indices of the k largest and k smallest values (unsorted, O(n))."""
    n = values.shape[0]
    if 2 * k >= n:
        return np.arange(n)
    return np.unique(np.concatenate([_top(values, k), _top(-values, k)]))


def _top(values: np.ndarray, k: int) -> np.ndarray:
    """Indices of the k largest values.

    On big inputs a threshold from a strided sample keeps the partition to a few
    hundred candidates; one comparison pass replaces a full argpartition.
    """
    n = values.shape[0]
    if n > 256 * k:
        sample = values[::n // 4096]
        j = max(1, (4 * k * sample.shape[0]) // n)
        t = np.partition(sample, sample.shape[0] - j)[sample.shape[0] - j]
        cand = np.flatnonzero(values >= t)
        if cand.size >= k:
            return cand[np.argpartition(values[cand], cand.size - k)[cand.size - k:]]
    return np.argpartition(values, n - k)[n - k:]


# --- certificates ----------------------------------------------------------------

def _hull_2d(pts: np.ndarray) -> np.ndarray:
    """Vertices of a small 2-D point set's convex hull, counter-clockwise (monotone chain)."""
    order = np.lexsort((pts[:, 1], pts[:, 0]))
    p = pts[order]
    if p.shape[0] <= 2:
        return p

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list[np.ndarray] = []
    for q in p:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], q) <= 0:
            lower.pop()
        lower.append(q)
    upper: list[np.ndarray] = []
    for q in p[::-1]:
        while len(upper) >= 2 and cross(upper[-2], upper[-1], q) <= 0:
            upper.pop()
        upper.append(q)
    return np.array(lower[:-1] + upper[:-1])


def _hull_edges(pts: np.ndarray):
    """Hull vertices (counter-clockwise), their outgoing edge vectors and lengths."""
    hull = _hull_2d(pts)
    edge = np.roll(hull, -1, axis=0) - hull
    return hull, edge, np.hypot(edge[:, 0], edge[:, 1])


def sharpness(lower: np.ndarray, upper: np.ndarray) -> float:
    """Inradius about the origin of conv(lower) - conv(upper); 0 if the origin is not inside.

    This is the least rate at which a Chebyshev objective grows away from a vertex
    where the contacts `lower` and `upper` (their gradients, as rows) are active: the
    strict alternation condition holds exactly when it is positive.
    """
    lower = np.atleast_2d(lower)
    upper = np.atleast_2d(upper)
    diff = (lower[:, None, :] - upper[None, :, :]).reshape(-1, lower.shape[1])
    if diff.shape[1] == 1:
        lo, hi = float(diff.min()), float(diff.max())
        return max(0.0, min(-lo, hi))
    hull, edge, length = _hull_edges(diff)
    if hull.shape[0] < 3:
        return 0.0
    # Signed distance of the origin to each edge, positive inside (counter-clockwise).
    dist = (edge[:, 0] * (-hull[:, 1]) - edge[:, 1] * (-hull[:, 0])) / length
    return max(0.0, float(dist.min()))


def origin_in_hull(u: np.ndarray, *, tol: float) -> bool:
    """Whether the origin lies in the convex hull of the rows of `u` (to `tol`)."""
    from scipy.optimize import nnls

    m = u.shape[0]
    big = 1e3
    a = np.vstack([u.T, big * np.ones((1, m))])
    b = np.concatenate([np.zeros(u.shape[1]), [big]])
    lam, _ = nnls(a, b)
    return bool(np.linalg.norm(u.T @ lam) <= tol and abs(lam.sum() - 1.0) <= 1e-9)


def min_width_2d(pts: np.ndarray) -> float:
    """Minimum width of a small 2-D point set (over the edges of its hull)."""
    hull, edge, length = _hull_edges(pts)
    if hull.shape[0] < 3:
        return 0.0
    rel = hull[None, :, :] - hull[:, None, :]
    dist = np.abs(edge[:, None, 0] * rel[:, :, 1] - edge[:, None, 1] * rel[:, :, 0])
    return float((dist.max(axis=1) / length).min())


def rounding_tol(scale: float, n_terms: int = 8) -> float:
    """Rounding allowance for deviations of coordinates of size `scale`."""
    return n_terms * 16.0 * EPS * max(scale, math.ldexp(1.0, -1000))


def fast_axes(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Singular values and right singular vectors of centred `q`, cheaply.

    The d x d Gram matrix gives them in one pass over the data, but squares the
    condition: when the smallest ratio is near its resolution (nearly collinear or
    coplanar data), the thin QR of `principal_axes` decides instead.
    """
    w, v = np.linalg.eigh(q.T @ q)
    w, v = w[::-1], v[:, ::-1]
    s = np.sqrt(np.maximum(w, 0.0))
    if s[-1] <= 1e-6 * s[0]:
        from ._numerics import principal_axes

        return principal_axes(q)
    return s, v.T


def spread_subset(index: np.ndarray, cap: int = 64) -> np.ndarray:
    """At most `cap` of `index`, evenly spread through it."""
    if index.size <= cap:
        return index
    return index[np.linspace(0, index.size - 1, cap).astype(int)]
