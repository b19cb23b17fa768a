"""Compiled hull prefilter for the maximum inscribed circle's hull route (large sets).

Imported lazily (it loads numba through `_jit`), only above `_numerics.COMPILED_FROM`
points. Self-contained: numba keys a kernel's disk cache on its own file only.
"""

from __future__ import annotations

import math

import numpy as np

from ._jit import jit

__all__ = ["star_filter"]


@jit
def star_filter(q, sx, sy, k):
    """Mask of the points that may be hull vertices, and whether the filter applied.

    Same rule as `_inscribed._hull_candidates`: the farthest point from s in each of k
    angular sectors; the star-shaped polygon through them, in angular order, lies in
    the hull when every gap between filled sectors is well under a half-turn, and a
    point strictly inside it cannot be a hull vertex. Two passes, no sort.
    """
    n = q.shape[0]
    best = np.full(k, -1.0)
    top = np.full(k, -1, dtype=np.int64)
    theta = np.empty(n)
    sector = np.empty(n, dtype=np.int64)
    scale = k / (2.0 * math.pi)
    for i in range(n):
        dx, dy = q[i, 0] - sx, q[i, 1] - sy
        t = math.atan2(dy, dx)
        s = min(int((t + math.pi) * scale), k - 1)
        theta[i] = t
        sector[i] = s
        r = math.hypot(dx, dy)
        if r > best[s]:
            best[s] = r
            top[s] = i
    keep = np.ones(n, dtype=np.bool_)
    # Filled sectors in angular order, each one's place among them, and the gaps.
    place = np.full(k, -1, dtype=np.int64)
    filled = np.empty(k, dtype=np.int64)
    m = 0
    for s in range(k):
        if top[s] >= 0:
            place[s] = m
            filled[m] = s
            m += 1
    if m < 3:
        return keep, False
    for j in range(m):
        nxt = filled[j + 1] if j + 1 < m else filled[0] + k
        if nxt - filled[j] >= k // 2 - 2:
            return keep, False
    for i in range(n):
        s = sector[i]
        j = place[s]
        v = top[s]
        if theta[i] <= theta[v]:
            a, b = top[filled[j - 1 if j > 0 else m - 1]], v
        else:
            a, b = v, top[filled[j + 1 if j + 1 < m else 0]]
        ax, ay = q[a, 0] - sx, q[a, 1] - sy
        bx, by = q[b, 0] - sx, q[b, 1] - sy
        dx, dy = q[i, 0] - sx, q[i, 1] - sy
        side = (bx - ax) * (dy - ay) - (by - ay) * (dx - ax)
        span = ax * by - ay * bx
        lim = 1e-9 * math.hypot(bx - ax, by - ay) * max(math.hypot(dx, dy), 1e-300)
        if span > 0 and side > lim:
            keep[i] = False
    for j in range(m):
        keep[top[filled[j]]] = True
    return keep, True
