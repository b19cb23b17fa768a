"""Compiled passes over every point of a 3-D fit: local coordinates and distances.

The 3-D solvers read all points a few times per call (distances at each accepted step,
the local frame for a certificate). In numpy each pass makes a temporary array per
operation; these loops read the three coordinate columns once. The arithmetic is the
same, in the same order, as the numpy expressions in ``_form3d_charts`` (no fused
multiply-add), so both give identical bits. Imported lazily, and only for large sets,
so that ``import gmpc`` never loads numba.
"""

from __future__ import annotations

import numpy as np

from ._jit import jit

__all__ = ["rotate_columns", "axis_distances", "centre_distances"]


@jit
def _rel(c0, c1, c2, origin, i):
    return c0[i] - origin[0], c1[i] - origin[1], c2[i] - origin[2]


@jit
def rotate_columns(c0, c1, c2, origin, rows):
    """out[j, i] = rows[j] . (q_i - origin), q_i = (c0[i], c1[i], c2[i])."""
    n = c0.shape[0]
    k = rows.shape[0]
    out = np.empty((k, n))
    for i in range(n):
        d0, d1, d2 = _rel(c0, c1, c2, origin, i)
        for j in range(k):
            out[j, i] = d0 * rows[j, 0] + d1 * rows[j, 1] + d2 * rows[j, 2]
    return out


@jit
def axis_distances(c0, c1, c2, origin, rows):
    """Distances from the line through `origin` normal to rows[0] and rows[1]."""
    n = c0.shape[0]
    out = np.empty(n)
    for i in range(n):
        d0, d1, d2 = _rel(c0, c1, c2, origin, i)
        x = d0 * rows[0, 0] + d1 * rows[0, 1] + d2 * rows[0, 2]
        y = d0 * rows[1, 0] + d1 * rows[1, 1] + d2 * rows[1, 2]
        out[i] = np.sqrt(x * x + y * y)
    return out


@jit
def centre_distances(c0, c1, c2, centre):
    """Distances from `centre`."""
    n = c0.shape[0]
    out = np.empty(n)
    for i in range(n):
        d0, d1, d2 = _rel(c0, c1, c2, centre, i)
        out[i] = np.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
    return out
