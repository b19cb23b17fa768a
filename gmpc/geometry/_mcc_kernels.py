"""Compiled minimum circumscribed circle and sphere, with all the result's figures.

Both run one pass for the input checks (and, for circles, the algebraic circle's
sums), then Welzl on a growing working set (planar for circles, `_ball_kernels._welzl`
for spheres) with a vectorised distance pass over all points, then the figures from
the squared distances the last pass left (for circles, the profile pass of
`_arc_kernels`). Every figure goes into one output array (boxing small arrays costs
more than the whole fit on small inputs). Statuses: 0 done; 1 the data may be
collinear (circles) or collinear or coplanar (spheres), for the caller's careful path;
2 the input fails the checks of `_kernel_linalg.checked`, and the full path names the
error; 3 no convergence.
"""

from __future__ import annotations

import math

import numpy as np

from ._arc_kernels import chord_cover, profile_pass
from ._ball_kernels import _solve3, _welzl, certified, moments, regrown, support_rows
from ._jit import jit
from ._kernel_linalg import COORDINATE_LIMIT, EXTENT_FLOOR

__all__ = ["mcc_circle", "mcc_sphere", "CIRCLE_HEAD", "SPHERE_HEAD"]

# Output layouts: the head, then the n deviations (distance minus the radius).
#   circle: centre (2), inner and outer radius, rms, arc coverage, chord coverage (-1
#     when the arc spans a half turn or more), passes, certified, contacts (3; -1
#     unused), their deviations (3);
#   sphere: centre (3), inner and outer radius, rms, passes, certified, contacts (4),
#     their deviations (4).
CIRCLE_HEAD = 15
SPHERE_HEAD = 16
# numba caches a kernel by its own file's stamp: these pins (SHA-256 prefixes of the
# sources this file compiles against, checked by tests/geometry/test_kernel_pins.py)
# make every edit there change this file too (see `_kernel_linalg`).
_PINNED = {
    "_arc_kernels": "1a347f64a622", "_ball_kernels": "4de17147d7c2",
    "_kernel_linalg": "c9a80e60678a",
}


@jit
def _spans_plane(pts, support, r):
    """Whether three contacts form a triangle of height >= 1e-4 r.

    Then the data's singular values differ by less than 1e9 for any n up to 1e9
    (three points of height h spread any direction by h; all lie within 2 r), so they
    are not collinear in the sense of the careful check.
    """
    if support.size < 3:
        return False
    a, b, c = support[0], support[1], support[2]
    ux, uy = pts[b, 0] - pts[a, 0], pts[b, 1] - pts[a, 1]
    vx, vy = pts[c, 0] - pts[a, 0], pts[c, 1] - pts[a, 1]
    wx, wy = vx - ux, vy - uy
    longest = math.sqrt(max(ux * ux + uy * uy, vx * vx + vy * vy, wx * wx + wy * wy))
    return abs(ux * vy - uy * vx) / longest >= 1e-4 * r


@jit
def _nearly_collinear(pts):
    """Whether the centred Gram matrix's eigenvalues differ by more than 1e12."""
    _, s = moments(pts)
    a, b, cc = s[0, 0], s[0, 1], s[1, 1]
    lmax = 0.5 * (a + cc) + math.sqrt(0.25 * (a - cc) ** 2 + b * b)
    lmin = (a * cc - b * b) / lmax if lmax > 0.0 else 0.0
    return not lmin > 1e-12 * lmax


@jit
def _eig3(s):
    """Eigenvalues of a symmetric 3 x 3 matrix, decreasing (cyclic Jacobi)."""
    a = s.copy()
    for _ in range(50):
        off = a[0, 1] ** 2 + a[0, 2] ** 2 + a[1, 2] ** 2
        if off <= 1e-36 * (a[0, 0] ** 2 + a[1, 1] ** 2 + a[2, 2] ** 2) or off == 0.0:
            break
        for p, q in ((0, 1), (0, 2), (1, 2)):
            if a[p, q] == 0.0:
                continue
            theta = (a[q, q] - a[p, p]) / (2.0 * a[p, q])
            t = math.copysign(1.0, theta) / (abs(theta) + math.sqrt(theta * theta + 1.0))
            c = 1.0 / math.sqrt(t * t + 1.0)
            sn = t * c
            for k in range(3):  # columns p, q
                akp, akq = a[k, p], a[k, q]
                a[k, p], a[k, q] = c * akp - sn * akq, sn * akp + c * akq
            for k in range(3):  # rows p, q
                apk, aqk = a[p, k], a[q, k]
                a[p, k], a[q, k] = c * apk - sn * aqk, sn * apk + c * aqk
    w = np.array([a[0, 0], a[1, 1], a[2, 2]])
    w.sort()
    return w[::-1].copy()


@jit
def _spans_space(pts, support, r):
    """Whether four contacts form a tetrahedron of height >= 1e-4 r (see _spans_plane)."""
    if support.size < 4:
        return False
    a = support[0]
    u = np.empty((3, 3))
    for t in range(3):
        for k in range(3):
            u[t, k] = pts[support[t + 1], k] - pts[a, k]
    vol = abs(u[0, 0] * (u[1, 1] * u[2, 2] - u[1, 2] * u[2, 1])
              - u[0, 1] * (u[1, 0] * u[2, 2] - u[1, 2] * u[2, 0])
              + u[0, 2] * (u[1, 0] * u[2, 1] - u[1, 1] * u[2, 0]))
    # Twice the largest face area bounds the height: h >= vol / (largest face x 2).
    face = 0.0
    for i in range(4):
        for j in range(i + 1, 4):
            for k in range(j + 1, 4):
                p, q, s = support[i], support[j], support[k]
                x0, x1, x2 = (pts[q, 0] - pts[p, 0], pts[q, 1] - pts[p, 1],
                              pts[q, 2] - pts[p, 2])
                y0, y1, y2 = (pts[s, 0] - pts[p, 0], pts[s, 1] - pts[p, 1],
                              pts[s, 2] - pts[p, 2])
                c0, c1, c2 = x1 * y2 - x2 * y1, x2 * y0 - x0 * y2, x0 * y1 - x1 * y0
                face = max(face, math.sqrt(c0 * c0 + c1 * c1 + c2 * c2))
    return face > 0.0 and vol / face >= 1e-4 * r



@jit(reorder_sums=True)
def _first_pass(pts):
    """Input checks, extents and the algebraic (Kasa) circle's sums, in one pass.

    Returns (finite and within the coordinate limit, the extent, the largest
    |coordinate - pts[0]|, the Kasa centre relative to pts[0]). Coordinates are taken
    from pts[0], so every sum is of the spread's size. The sums' order does not matter
    here: the Kasa centre only decides whether an arc is short (`chord_cover`).
    """
    n = pts.shape[0]
    o0, o1 = pts[0, 0], pts[0, 1]
    ok = True
    lx = ly = hx = hy = 0.0
    sx = sy = sxx = sxy = syy = sbx = sby = sb = 0.0
    for i in range(n):
        x, y = pts[i, 0], pts[i, 1]
        ok &= (abs(x) <= COORDINATE_LIMIT) & (abs(y) <= COORDINATE_LIMIT)
        e0, e1 = x - o0, y - o1
        lx, hx = min(lx, e0), max(hx, e0)
        ly, hy = min(ly, e1), max(hy, e1)
        b = e0 * e0 + e1 * e1
        sx += e0
        sy += e1
        sxx += e0 * e0
        sxy += e0 * e1
        syy += e1 * e1
        sbx += b * e0
        sby += b * e1
        sb += b
    # x^2 + y^2 = 2 a x + 2 b y + c, by its normal equations.
    m = np.array([[sxx, sxy, sx, sbx], [sxy, syy, sy, sby], [sx, sy, float(n), sb]])
    sol = _solve3(m)
    big = max(hx, hy, -lx, -ly)
    return ok, max(hx - lx, hy - ly), big, 0.5 * sol[0], 0.5 * sol[1]


@jit
def _circle3(ax, ay, bx, by, cx, cy):
    """Centre and radius of the circle through three points; radius -1 if collinear.

    Solved from the vertex opposite the longest side (the widest angle): from another
    vertex of a thin triangle, such as a far outlier with two near neighbours across
    the circle, the two edge vectors are nearly parallel and the centre loses up to
    half its digits (1e-9 mm at 80 mm, seen).
    """
    ab = (bx - ax) ** 2 + (by - ay) ** 2
    bc = (cx - bx) ** 2 + (cy - by) ** 2
    ca = (ax - cx) ** 2 + (ay - cy) ** 2
    if ab >= bc and ab >= ca:  # c is opposite the longest side
        ax, ay, cx, cy = cx, cy, ax, ay
    elif ca >= bc:  # b is
        ax, ay, bx, by = bx, by, ax, ay
    ux, uy = bx - ax, by - ay
    vx, vy = cx - ax, cy - ay
    uu = ux * ux + uy * uy
    vv = vx * vx + vy * vy
    uv = ux * vx + uy * vy
    det = uu * vv - uv * uv
    if not det > 1e-28 * uu * vv:
        return ax, ay, -1.0
    l1 = 0.5 * vv * (uu - uv) / det
    l2 = 0.5 * uu * (vv - uv) / det
    ox, oy = l1 * ux + l2 * vx, l1 * uy + l2 * vy
    return ax + ox, ay + oy, math.sqrt(ox * ox + oy * oy)


@jit
def _outside(w, i, c0, c1, r, tol):
    x, y = w[i, 0] - c0, w[i, 1] - c1
    lim = r + tol
    return x * x + y * y > lim * lim


@jit
def _welzl_2d(w, m, tol, support):
    """Smallest circle of the first m rows of w (iterative Welzl), as scalars.

    The planar case of `_ball_kernels._welzl`, on scalars only; `support` receives
    the boundary rows (-1 unused). Returns (centre x, centre y, radius).
    """
    c0, c1, r = w[0, 0], w[0, 1], 0.0
    s0, s1, s2 = 0, -1, -1
    for i in range(1, m):
        if not _outside(w, i, c0, c1, r, tol):
            continue
        c0, c1, r = w[i, 0], w[i, 1], 0.0
        s0, s1, s2 = i, -1, -1
        for j in range(i):
            if not _outside(w, j, c0, c1, r, tol):
                continue
            hx, hy = 0.5 * (w[j, 0] - w[i, 0]), 0.5 * (w[j, 1] - w[i, 1])
            c0, c1, r = w[i, 0] + hx, w[i, 1] + hy, math.sqrt(hx * hx + hy * hy)
            s0, s1, s2 = i, j, -1
            for k in range(j):
                if not _outside(w, k, c0, c1, r, tol):
                    continue
                a0, a1, ra = _circle3(w[i, 0], w[i, 1], w[j, 0], w[j, 1], w[k, 0], w[k, 1])
                if ra < 0.0:  # collinear: the widest of the three diametral circles
                    for p, q in ((i, j), (i, k), (j, k)):
                        hx, hy = 0.5 * (w[q, 0] - w[p, 0]), 0.5 * (w[q, 1] - w[p, 1])
                        rq = math.sqrt(hx * hx + hy * hy)
                        if rq > ra:
                            a0, a1, ra = w[p, 0] + hx, w[p, 1] + hy, rq
                c0, c1, r = a0, a1, ra
                s0, s1, s2 = i, j, k
    support[0], support[1], support[2] = s0, s1, s2
    return c0, c1, r


@jit
def _farthest(d2, vidx, nv, lim, keep):
    """Keep between keep / 2 and `keep` of the nv violators vidx (d2 > lim), the farthest.

    Bisects a threshold between lim and the largest d2 instead of sorting, dropping
    the violators below it whenever more than `keep` lie beyond it (so the steps
    shrink): the working set needs far violators, not exactly the farthest `keep`.
    Returns the number kept, compacted to the front of vidx.
    """
    hi = lim
    for a in range(nv):
        hi = max(hi, d2[vidx[a]])
    lo = lim
    for _ in range(64):
        if nv <= keep:
            break
        thr = 0.5 * (lo + hi)
        count = 0
        for a in range(nv):
            count += d2[vidx[a]] > thr
        if 2 * count < keep:  # too few beyond: look higher up, keeping them all
            hi = thr
            continue
        t = 0
        for a in range(nv):
            i = vidx[a]
            vidx[t] = i
            t += d2[i] > thr
        nv, lo = t, thr
    return min(nv, keep)


@jit
def _squared_distances(pts, c, d2):
    """d2[i] = |pts[i] - pts[0] - c|^2, in loops without branches (vectorised).

    Offsets are taken as (p - pts[0]) - c, not p - (pts[0] + c): the centre's own
    rounding in input coordinates (an ulp of 1e6 is 1e-10) would otherwise swamp the
    rounding allowance of a small feature far from the origin.
    """
    n, d = pts.shape
    o0, o1, c0, c1 = pts[0, 0], pts[0, 1], c[0], c[1]
    if d == 2:
        for i in range(n):
            dx, dy = (pts[i, 0] - o0) - c0, (pts[i, 1] - o1) - c1
            d2[i] = dx * dx + dy * dy
    else:
        o2, c2 = pts[0, 2], c[2]
        for i in range(n):
            dx, dy = (pts[i, 0] - o0) - c0, (pts[i, 1] - o1) - c1
            dz = (pts[i, 2] - o2) - c2
            d2[i] = dx * dx + dy * dy + dz * dz


@jit
def _enclose(pts, tol, d2, max_passes, guess):
    """Smallest circle or sphere of the points, relative to pts[0], on a growing working set.

    The working set starts from 8 rows spread through the input and, when `guess` (a
    centre relative to pts[0], such as the algebraic circle's) is given, 24 to 48 of
    the points farthest from it: on a round profile they usually hold the contacts,
    and the first pass is the last. Each pass takes the
    exact ball of the working set (`_welzl_2d`, or `_ball_kernels._welzl` for spheres),
    the squared distances of every point from its centre and the violators; up to 48
    of the farthest join the working set after its old support. The radius grows at
    every pass, so this ends. On return d2 holds the squared distances from the final
    centre, for the profile pass.

    Returns (centre relative to pts[0], radius, support rows, passes); passes is -1
    when `max_passes` ran out.
    """
    n, d = pts.shape
    keep = 48
    cap = 64
    widx = np.empty(cap, np.int64)
    w = np.empty((cap, d))
    m = 0
    vidx = np.empty(n, np.int64)
    if guess.size == d:
        _squared_distances(pts, guess, d2)
        mean = 0.0
        for i in range(n):
            mean += d2[i]
        mean /= n
        nv = 0
        for i in range(n):
            vidx[nv] = i
            nv += d2[i] > mean
        if nv > keep:
            nv = _farthest(d2, vidx, nv, mean, keep)
        for a in range(nv):
            widx[m] = vidx[a]
            for k in range(d):
                w[m, k] = pts[vidx[a], k] - pts[0, k]
            m += 1
    for a in range(8):  # (a row already there only repeats a point: harmless)
        i = (a * n) // 8
        if m == 0 or widx[m - 1] != i:
            widx[m] = i
            for k in range(d):
                w[m, k] = pts[i, k] - pts[0, k]
            m += 1
    support = np.empty(d + 1, np.int64)
    c = np.zeros(d)
    r = 0.0
    for passes in range(1, max_passes + 1):
        if d == 2:
            c[0], c[1], r = _welzl_2d(w, m, tol, support)
        else:
            c, r = _welzl(w, m, tol, support)
        lim = (r + tol) * (r + tol)
        _squared_distances(pts, c, d2)
        nv = 0
        for i in range(n):
            vidx[nv] = i
            nv += d2[i] > lim
        if nv == 0:
            return c, r, support_rows(widx, support), passes
        if nv > keep:
            nv = _farthest(d2, vidx, nv, lim, keep)
        w, widx, m = regrown(pts, pts[0], w, widx, m, support, vidx, nv)
    return c, r, np.empty(0, np.int64), -1


@jit
def _first_pass_3d(pts):
    """Input checks, extent and the largest |coordinate - pts[0]| of (n, 3) points."""
    n = pts.shape[0]
    ok = True
    l0 = l1 = l2 = h0 = h1 = h2 = 0.0
    o0, o1, o2 = pts[0, 0], pts[0, 1], pts[0, 2]
    for i in range(n):
        x, y, z = pts[i, 0], pts[i, 1], pts[i, 2]
        ok &= ((abs(x) <= COORDINATE_LIMIT) & (abs(y) <= COORDINATE_LIMIT)
               & (abs(z) <= COORDINATE_LIMIT))
        e0, e1, e2 = x - o0, y - o1, z - o2
        l0, h0 = min(l0, e0), max(h0, e0)
        l1, h1 = min(l1, e1), max(h1, e1)
        l2, h2 = min(l2, e2), max(h2, e2)
    return ok, max(h0 - l0, h1 - l1, h2 - l2), max(h0, h1, h2, -l0, -l1, -l2)


@jit
def mcc_circle(pts, out, check, tol_rel):
    """The minimum circumscribed circle of (n, 2) points into `out` (CIRCLE_HEAD).

    With `check`, the input checks of `_kernel_linalg.checked` are made in the first
    pass: a positive extent proves the two distinct points the circle needs.
    """
    ok, extent, big, k0, k1 = _first_pass(pts)
    if check and not (ok and extent >= EXTENT_FLOOR):
        return 2
    tol = tol_rel * big
    dev = out[CIRCLE_HEAD:]
    guess = np.empty(2)
    guess[0], guess[1] = k0, k1
    if not (abs(k0) <= COORDINATE_LIMIT and abs(k1) <= COORDINATE_LIMIT):
        guess = np.empty(0)  # no algebraic circle (collinear-looking data)
    c, r, support, passes = _enclose(pts, tol, dev, 200, guess)
    if passes < 0:
        return 3
    if not _spans_plane(pts, support, r):
        if _nearly_collinear(pts):
            return 1
    origin = pts[0].copy()
    ok = certified(pts, origin, c, r, support, tol)
    cx, cy = origin[0] + c[0], origin[1] + c[1]
    r_in, r_out, rms, cover = profile_pass(pts, origin[0], origin[1], c[0], c[1], dev)
    # Coverage about the circle through the points (algebraic fit), not about the
    # circumscribed centre, which always sees an arc's chord as a diameter.
    chord = chord_cover(pts[:, 0], pts[:, 1], origin[0] + k0, origin[1] + k1)
    out[0], out[1], out[2], out[3], out[4], out[5] = cx, cy, r_in, r_out, rms, cover
    out[6], out[7], out[8] = chord, passes, ok
    for a in range(3):
        out[9 + a] = support[a] if a < support.size else -1
        out[12 + a] = dev[support[a]] if a < support.size else 0.0
    return 0


@jit(reorder_sums=True)
def _roots_below(d2, top):
    """Replace squared distances by distance - top; return their root mean square."""
    ss = 0.0
    for i in range(d2.size):
        d2[i] = math.sqrt(d2[i]) - top
        ss += d2[i] * d2[i]
    return math.sqrt(ss / d2.size)


@jit
def mcc_sphere(pts, out, check, tol_rel):
    """The minimum circumscribed sphere of (n, 3) points into `out` (SPHERE_HEAD).

    With `check`, the input checks of `_kernel_linalg.checked` are made in the first
    pass: a positive extent proves the two distinct points the ball needs.
    """
    ok, extent, big = _first_pass_3d(pts)
    if check and not (ok and extent >= EXTENT_FLOOR):
        return 2
    tol = tol_rel * big
    dev = out[SPHERE_HEAD:]
    c, r, support, passes = _enclose(pts, tol, dev, 200, np.empty(0))
    if passes < 0:
        return 3
    if not _spans_space(pts, support, r):
        _, s = moments(pts)
        w = _eig3(s)
        if not w[2] > 1e-12 * w[0]:
            return 1
    origin = pts[0].copy()
    x0, x1, x2 = origin[0] + c[0], origin[1] + c[1], origin[2] + c[2]
    lo, hi = math.inf, -math.inf
    for i in range(dev.size):
        lo = min(lo, dev[i])
        hi = max(hi, dev[i])
    lo, hi = math.sqrt(lo), math.sqrt(hi)
    ok = certified(pts, origin, c, r, support, tol)
    rms = _roots_below(dev, hi)
    out[0], out[1], out[2], out[3], out[4], out[5] = x0, x1, x2, lo, hi, rms
    out[6], out[7] = passes, ok
    for a in range(4):
        out[8 + a] = support[a] if a < support.size else -1
        out[12 + a] = dev[support[a]] if a < support.size else 0.0
    return 0
