"""Rigorous bounds on the distances of points from a moved axis or centre.

Everything here is in the station coordinates of a fixed reference chart (see
``_form3d_charts``): a line L(x) passes through A = (x_lo, z_lo) and B = (x_hi, z_hi)
in the chart's local frame. For a point Q with foot F* = (1 - s*) A* + s* B* on L(x*),
distance r* and unit vector u* from F* to Q, and any x with |x - x*| <= nu (Euclidean
norm in R^4):

* upper: r(x) <= |Q - P(x, s*)| <= r* + g.(x - x*) + gamma,
  gamma = (c nu)^2 / (2 (r* - c nu)), with g = -((1 - s*) u*_xy, s* u*_xy) the gradient
  of r at x* and c = sqrt((1 - s*)^2 + s*^2) >= |g|; and simply r(x) <= r* + c nu;
* lower: r(x) >= u*.(Q - P(x, s)) at the foot parameter s of L(x), which equals
  r* + g.(x - x*) - (s - s*) u*_xy.(dx_hi - dx_lo); the axial shift of the foot obeys
  (s - s*)^2 L^2 <= |Q - P(x, s*)|^2 - r(x)^2, and the two together bound the last term
  by beta, the positive root of beta^2 = B beta + C with B = 4 nu^2 a / L^2,
  C = 2 nu^2 (2 a gamma + gamma^2) / L^2, a = r* + c nu, L = z_hi - z_lo.

For a centre (a sphere), r(c) = |Q - c| is convex and 1-Lipschitz: beta = 0, c = 1,
gamma = nu^2 / (2 (r* - nu)).
"""

from __future__ import annotations

import numpy as np

__all__ = ["AxisTerms", "axis_terms", "centre_terms", "gamma", "beta", "inradius"]


class AxisTerms:
    """Distances, gradients, levers and foot fractions of points from a line."""

    __slots__ = ("r", "g", "c", "s", "length")

    def __init__(self, r, g, c, s, length):
        self.r, self.g, self.c, self.s, self.length = r, g, c, s, length


def axis_terms(loc: np.ndarray, x: np.ndarray, z_lo: float, z_hi: float) -> AxisTerms:
    """Terms of points `loc` (local coordinates of the reference chart) for the line x."""
    a = np.array([x[0], x[1], z_lo])
    b = np.array([x[2], x[3], z_hi])
    d = b - a
    ld = float(np.linalg.norm(d))
    e = d / ld
    rel = loc - a
    t = rel @ e
    v = rel - t[:, None] * e
    r = np.sqrt(np.einsum("ij,ij->i", v, v))
    s = t / ld
    with np.errstate(invalid="ignore", divide="ignore"):
        u = v[:, :2] / r[:, None]
    u = np.nan_to_num(u)
    g = -np.column_stack([(1.0 - s)[:, None] * u, s[:, None] * u])
    c = np.sqrt((1.0 - s) ** 2 + s * s)
    return AxisTerms(r, g, c, s, z_hi - z_lo)


def centre_terms(q: np.ndarray, centre: np.ndarray):
    """(r, g) of points from a centre: r = |q - c|, g = -(q - c)/r."""
    d = q - centre
    r = np.sqrt(np.einsum("ij,ij->i", d, d))
    with np.errstate(invalid="ignore", divide="ignore"):
        g = -d / r[:, None]
    return r, np.nan_to_num(g)


def gamma(r: np.ndarray, c: np.ndarray, nu) -> np.ndarray:
    """Upper Taylor remainder; inf where the point may lie on the moved feature.

    `nu` is a float or an array that broadcasts with `r` and `c` (e.g. ``r[:, None]``
    against a row of radii).
    """
    cn = c * nu
    r = np.broadcast_to(r, cn.shape)
    out = np.full(cn.shape, np.inf)
    ok = r > cn
    out[ok] = cn[ok] ** 2 / (2.0 * (r[ok] - cn[ok]))
    return out


def beta(r: np.ndarray, c: np.ndarray, nu, length: float | None) -> np.ndarray:
    """Lower Taylor remainder of the axis distances (0 for a centre: `length` None).

    `nu` broadcasts as in :func:`gamma`.
    """
    if length is None:
        return np.zeros(np.broadcast_shapes(np.shape(r), np.shape(c), np.shape(nu)))
    gm = gamma(r, c, nu)
    a = r + c * nu
    big_b = 4.0 * nu * nu * a / length ** 2
    big_c = 2.0 * nu * nu * (2.0 * a * gm + gm * gm) / length ** 2
    with np.errstate(invalid="ignore"):
        out = 0.5 * (big_b + np.sqrt(big_b * big_b + 4.0 * big_c))
    return np.where(np.isfinite(gm), out, np.inf)


def inradius(v: np.ndarray) -> float:
    """Radius of the largest ball about the origin inside conv(rows of v); 0 if none.

    This is min over unit u of max_k v_k . u: the least rate at which the largest of the
    linear functions v_k . x grows in any direction.
    """
    from scipy.spatial import ConvexHull, QhullError

    v = np.asarray(v, dtype=np.float64)
    m, p = v.shape
    if m < p + 1 or np.linalg.matrix_rank(v - v.mean(axis=0), tol=1e-12) < p:
        return 0.0
    try:
        hull = ConvexHull(v)
    except (QhullError, ValueError):
        return 0.0
    eq = hull.equations  # n . x + off <= 0 inside, |n| = 1
    dist = -eq[:, -1]
    return max(0.0, float(dist.min()))
