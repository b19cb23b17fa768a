"""Compiled arc coverage: the largest angular gap of 2-D points about a centre, in O(n).

Imported lazily (it loads numba through `_jit`). Self-contained: numba keys a kernel's
disk cache on its own file only.
"""

from __future__ import annotations

import math

import numpy as np

from ._jit import jit

__all__ = ["arc_gap", "quadrants_occupied", "arc_coverage_about", "chord_cover",
           "profile_pass"]


@jit
def _pseudo_angle(dx, dy):
    """A strictly increasing function of atan2(dy, dx) mod 2 pi, onto [0, 4).

    1 - dx / (|dx| + |dy|) on the upper half plane, 3 + dx / (|dx| + |dy|) on the lower:
    one branch, which compiles to a select.
    """
    s = abs(dx) + abs(dy)
    if s == 0.0:
        return 2.0 if math.atan2(dy, dx) > 3.0 else 0.0
    t = dx / s
    return 1.0 - t if dy >= 0.0 else 3.0 + t


@jit
def _gap_key(ax, ay, bx, by):
    """A strictly increasing function of the counter-clockwise angle from a to b."""
    return _pseudo_angle(ax * bx + ay * by, ax * by - ay * bx)


@jit
def _direction(p):
    """A vector whose pseudo-angle is p."""
    if p <= 2.0:
        t = 1.0 - p
        return t, 1.0 - abs(t)
    t = p - 3.0
    return t, abs(t) - 1.0


@jit
def _empty_buckets(nb):
    # Least and greatest side by side: one cache line per bucket on random access.
    bk = np.empty((nb, 2))
    for b in range(nb):
        bk[b, 0] = np.inf
        bk[b, 1] = -np.inf
    return bk


@jit
def _scan_buckets(bk):
    """The pseudo-angles bounding the largest gap between consecutive non-empty buckets.

    Gaps are measured between directions rebuilt from the pseudo-angles. Below a
    quarter turn (positive dot product) the angle rises with cross / dot, so those gaps
    are ranked by cross-multiplying, without a division; wider ones by `_gap_key`, and
    any of them beats every narrower one. Returns (p_from, p_to, key), key being
    `_gap_key` of the largest gap, or 4 when every point has one direction.
    """
    nb = bk.shape[0]
    first = -1
    last = -1
    wide = -1.0  # the largest key among gaps of a quarter turn or more
    dot_s, cross_s = 1.0, -1.0  # the largest gap below a quarter turn (none yet)
    wa = wb = sa = sb = 0.0
    for b in range(nb):
        if bk[b, 0] == np.inf:
            continue
        if first < 0:
            first = b
        else:
            ax, ay = _direction(bk[last, 1])
            bx, by = _direction(bk[b, 0])
            dot = ax * bx + ay * by
            cross = ax * by - ay * bx
            if dot > 0.0 and cross >= 0.0:
                if cross * dot_s > cross_s * dot:
                    dot_s, cross_s, sa, sb = dot, cross, bk[last, 1], bk[b, 0]
            else:
                key = _gap_key(ax, ay, bx, by)
                if key > wide:
                    wide, wa, wb = key, bk[last, 1], bk[b, 0]
        last = b
    if wide >= 0.0:
        best, pa, pb = wide, wa, wb
    elif cross_s >= 0.0:
        best, pa, pb = _pseudo_angle(dot_s, cross_s), sa, sb
    else:
        best, pa, pb = -1.0, 0.0, 0.0
    # The wrap-around gap, from the greatest pseudo-angle to the least.
    key = 4.0
    if bk[last, 1] != bk[first, 0]:
        ax, ay = _direction(bk[last, 1])
        bx, by = _direction(bk[first, 0])
        key = _gap_key(ax, ay, bx, by)
    if key > best:
        best, pa, pb = key, bk[last, 1], bk[first, 0]
    return pa, pb, best


@jit
def _pseudo_angles(x, y, cx, cy, out):
    """out[i] = the pseudo-angle of (x[i] - cx, y[i] - cy).

    In a loop the compiler vectorises; a point at the centre takes `_pseudo_angle`'s
    own rule.
    """
    n = x.shape[0]
    centred = False
    for i in range(n):
        dx, dy = x[i] - cx, y[i] - cy
        s = abs(dx) + abs(dy)
        centred |= s == 0.0
        t = dx / s if s > 0.0 else 0.0
        out[i] = 1.0 - t if dy >= 0.0 else 3.0 + t
    if centred:
        for i in range(n):
            out[i] = _pseudo_angle(x[i] - cx, y[i] - cy)


@jit
def _bucket_pseudo(pseudo, nb):
    """`_scan_buckets` of the pseudo-angles in nb buckets.

    Buckets keep only their least and greatest pseudo-angle, updated by min and max:
    data-dependent branches here would cost more than the arithmetic.
    """
    bk = _empty_buckets(nb)
    per = nb / 4.0
    for i in range(pseudo.shape[0]):
        p = pseudo[i]
        b = min(int(p * per), nb - 1)
        bk[b, 0] = min(bk[b, 0], p)
        bk[b, 1] = max(bk[b, 1], p)
    return _scan_buckets(bk)


@jit
def _angle_between(pa, pb):
    """The counter-clockwise angle from pseudo-angle pa to pb, in [0, 2 pi).

    From the directions rebuilt from the pseudo-angles: each is within a few units in
    the last place of the point's own direction, so the angle is exact to rounding.
    """
    ax, ay = _direction(pa)
    bx, by = _direction(pb)
    gap = math.atan2(ax * by - ay * bx, ax * bx + ay * by)
    return gap + 2.0 * math.pi if gap < 0.0 else gap


@jit
def arc_gap(x, y, cx, cy):
    """The largest angular gap between the directions from (cx, cy) to the points.

    Linear time: pseudo-angle buckets, then the exact angle between the two
    pseudo-angles that bound the largest gap between non-empty buckets. One bucket
    spans at most 8 / nb radians (d(angle)/d(pseudo-angle) <= 2), so once the best
    gap between buckets is at least that, no gap inside a bucket can be larger. A
    cache-friendly pass with n / 4 buckets settles most unordered inputs; otherwise
    4 n / 3 + 8 buckets always do, since the largest gap is at least 2 pi / n.
    """
    n = x.shape[0]
    if n < 2:
        return 2.0 * math.pi
    gap = 2.0 * math.pi
    pseudo = np.empty(n)
    _pseudo_angles(x, y, cx, cy, pseudo)
    for nb in (max(8, n // 4), (4 * n) // 3 + 8):
        pa, pb, key = _bucket_pseudo(pseudo, nb)
        if key >= 4.0:
            return 2.0 * math.pi
        gap = _angle_between(pa, pb)
        if gap >= 8.0 / nb:
            return gap
    return gap


@jit(reorder_sums=True)
def _square_sum_below(rr, top):
    """Subtract `top` from every rr; return the sum of squares of the results."""
    ss = 0.0
    for i in range(rr.size):
        rr[i] -= top
        ss += rr[i] * rr[i]
    return ss


@jit
def profile_pass(pts, o0, o1, c0, c1, rr):
    """Radii, their range and RMS about the largest, and the arc coverage, in one pass.

    The centre is (o0 + c0, o1 + c1), and offsets are taken as (p - o) - c: with o a
    data point and c small, they keep their precision however far the data lie from
    the origin. On entry rr holds the squared distances of the 2-D points from the
    centre, as the enclosing pass leaves them; on return, distance - r_out, where
    r_out is the largest distance. Returns (r_in, r_out, rms, coverage). The first
    bucket pass of `arc_gap` rides along; only when it cannot settle the gap does
    `arc_gap` run on its own. Roots and pseudo-angles are computed in loops of their
    own, without branches, which the compiler vectorises (a third faster than one
    loop that also fills the buckets).
    """
    n = pts.shape[0]
    nb = max(8, n // 4)
    # Roots, then pseudo-angles, in two loops: fused, they run at half the speed
    # (square roots and divisions share one unit).
    lo, hi = math.inf, -math.inf
    for i in range(n):
        rr[i] = math.sqrt(rr[i])
    for i in range(n):
        lo = min(lo, rr[i])
        hi = max(hi, rr[i])
    pseudo = np.empty(n)
    for i in range(n):
        dx = (pts[i, 0] - o0) - c0
        dy = (pts[i, 1] - o1) - c1
        s = abs(dx) + abs(dy)
        t = dx / s if s > 0.0 else 0.0
        pseudo[i] = 1.0 - t if dy >= 0.0 else 3.0 + t
    if lo == 0.0:  # a point at (or within underflow of) the centre: the careful rule
        for i in range(n):
            pseudo[i] = _pseudo_angle((pts[i, 0] - o0) - c0, (pts[i, 1] - o1) - c1)
    bk = _empty_buckets(nb)
    per = nb / 4.0
    for i in range(n):
        p = pseudo[i]
        b = min(int(p * per), nb - 1)
        bk[b, 0] = min(bk[b, 0], p)
        bk[b, 1] = max(bk[b, 1], p)
    ss = _square_sum_below(rr, hi)
    gap = 2.0 * math.pi
    if n >= 2:
        pa, pb, key = _scan_buckets(bk)
        if key < 4.0:
            gap = _angle_between(pa, pb)
            if gap < 8.0 / nb:
                pa, pb, key = _bucket_pseudo(pseudo, (4 * n) // 3 + 8)
                gap = _angle_between(pa, pb)
    return lo, hi, math.sqrt(ss / n), 2.0 * math.pi - gap


@jit
def quadrants_occupied(x, y, cx, cy):
    """Whether each open quadrant about (cx, cy) holds a point (then every gap < pi).

    The points are visited in 16 interleaved sweeps, so that a profile probed in
    sequence round the circle shows all four quadrants within a few points too.
    """
    q1 = q2 = q3 = q4 = False
    n = x.shape[0]
    step = 16 if n >= 64 else 1
    for s in range(step):
        for i in range(s, n, step):
            dx, dy = x[i] - cx, y[i] - cy
            if dx > 0.0 and dy > 0.0:
                q1 = True
            elif dx < 0.0 and dy > 0.0:
                q2 = True
            elif dx < 0.0 and dy < 0.0:
                q3 = True
            elif dx > 0.0 and dy < 0.0:
                q4 = True
            if q1 and q2 and q3 and q4:
                return True
    return False


@jit
def arc_coverage_about(x, y, cx, cy):
    """2 pi minus the largest angular gap about (cx, cy): the arc the points cover."""
    if x.shape[0] < 2:
        return 0.0
    return 2.0 * math.pi - arc_gap(x, y, cx, cy)


@jit
def chord_cover(x, y, kx, ky):
    """The coverage about (kx, ky) when it is under a half turn, else -1."""
    if quadrants_occupied(x, y, kx, ky):
        return -1.0
    cover = arc_coverage_about(x, y, kx, ky)
    return cover if cover < math.pi else -1.0
