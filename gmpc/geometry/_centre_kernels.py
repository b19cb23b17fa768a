"""Compiled centring and scaling of large point sets (see `_numerics.centre_and_scale`).

Imported lazily (it loads numba through `_jit`). Self-contained: numba keys a kernel's
disk cache on its own file only.
"""

from __future__ import annotations

import math

import numpy as np

from ._jit import jit

__all__ = ["centre_and_scale"]


@jit
def centre_and_scale(pts):
    """(centroid, scale, (pts - centroid) / scale) of (n, d) points, in three passes.

    The centroid averages offsets from the first point and is corrected by the mean
    of the centred offsets, so its rounding is relative to the data's spread, not to
    their distance from the origin; the scale is the rms distance from it (1 when
    every point coincides).
    """
    n, d = pts.shape
    c = np.zeros(d)
    for i in range(n):
        for k in range(d):
            c[k] += pts[i, k] - pts[0, k]
    for k in range(d):
        c[k] = pts[0, k] + c[k] / n
    q = np.empty((n, d))
    m = np.zeros(d)
    for i in range(n):
        for k in range(d):
            t = pts[i, k] - c[k]
            q[i, k] = t
            m[k] += t
    ss = 0.0
    for k in range(d):
        m[k] /= n
        c[k] += m[k]
    for i in range(n):
        for k in range(d):
            t = q[i, k] - m[k]
            q[i, k] = t
            ss += t * t
    scale = math.sqrt(ss / n)
    if scale == 0.0:
        scale = 1.0
    for i in range(n):
        for k in range(d):
            q[i, k] /= scale
    return c, scale, q
