"""Minimum-zone roundness: concentric circles of least radial separation, proven global.

Minimum zone (``"exchange"``, the default): from an algebraic start, the radial
deviations are linearised about the current centre, r_i(c + e) = r_i - u_i . e, and the
linearised Chebyshev problem is solved exactly by the dual-simplex exchange over a
working set of extreme points. Its reference (two outer and two inner contacts,
alternating in angle) fixes the exact centre, where the two outer and the two inner
contacts are equidistant; the problem is re-linearised there until the reference
repeats, and the answer is checked against every point (violators join the working
set). ``"voronoi"`` is the thesis's method (§2.7.1) and ``"lp"`` re-solves the seed's
Chebyshev LP with HiGHS at each linearisation.

The optimality condition for R - r is first order: with U and I the unit vectors from
the centre to the outer and inner contacts, the centre is a strict local minimum when
conv(I) - conv(U) holds the origin in its interior. For 2 + 2 contacts this is the
alternation of outer and inner in angle. A 3 + 1 or 1 + 3 configuration can never meet
it (a unit vector is never a convex combination of other unit vectors), so those cases
of the thesis are never optimal for R - r; they are optimal for R^2 - r^2.

Whatever the algorithm, `prove_global_zone` then proves the zone global or moves to
a better one (the problem is not convex); `certified=True` means that proof succeeded.
The minimum circumscribed and maximum inscribed circles live in `_circumscribed` and
`_inscribed`; `_min_ball` and `_welzl` stay importable here for the 3-D evaluators.
"""

from __future__ import annotations

import math

import numpy as np

from .._validation import check_option
from ..errors import ConvergenceError, DegenerateGeometryError
from ._centre_search import (
    Optimum,
    SearchOutcome,
    disc_region,
    piecewise_box_min,
    search_centres,
)
from ._circle_common import (
    Plane,
    centre_2_2,
    circle_result,
    circumcentre,
    dist,
    kasa_start,
    polygon_width_lower_bound,
)
from ._circumscribed import min_ball as _min_ball  # noqa: F401  (stable names for the
from ._circumscribed import smallest_ball as _welzl  # noqa: F401   3-D evaluators)
from ._minzone_core import (
    Reference,
    chebyshev_exchange,
    extreme_indices,
    is_dual_feasible,
    sharpness,
    spread_subset,
)
from ._minzone_small import EXCHANGE_NAME, SMALL, circle_zone_compiled, tiered_zone
from ._numerics import column_condition
from ._results import CircleFit

__all__ = ["circle_minimum_zone", "CIRCLE_MZ_ALGORITHMS"]

CIRCLE_MZ_ALGORITHMS = ("exchange", "voronoi", "lp")

_WORKING = 32


def _exact_centre(q: np.ndarray, ref: Reference, fallback: np.ndarray) -> np.ndarray:
    up = ref.index[ref.sign > 0]
    lo = ref.index[ref.sign < 0]
    try:
        if up.size == 2 and lo.size == 2:
            return centre_2_2(q[up[0]], q[up[1]], q[lo[0]], q[lo[1]])
        if up.size == 3:
            return circumcentre(*q[up])
        if lo.size == 3:
            return circumcentre(*q[lo])
    except np.linalg.LinAlgError:
        pass
    return fallback



# --- minimum zone -------------------------------------------------------------------

def _linearised(q: np.ndarray, c: np.ndarray):
    d = q - c
    r = np.sqrt(np.einsum("ij,ij->i", d, d))
    safe = np.where(r == 0.0, 1.0, r)
    g = np.empty((q.shape[0], 3))
    g[:, 0] = 1.0
    np.divide(d, safe[:, None], out=g[:, 1:])
    np.negative(g[:, 1:], out=g[:, 1:])
    return g, r


def _angle_reference(q: np.ndarray, c: np.ndarray) -> Reference | None:
    d = q - c
    order = np.argsort(np.arctan2(d[:, 1], d[:, 0]))
    m = order.shape[0]
    idx = order[(np.arange(4) * m) // 4]
    sign = np.array([1.0, -1.0, 1.0, -1.0])
    g, _ = _linearised(q[idx], c)
    if np.unique(idx).size == 4 and is_dual_feasible(g, sign):
        return Reference(idx, sign)
    return None


def _mz_subset(q: np.ndarray, c: np.ndarray, ref: Reference | None, tol: float,
               solver: str):
    """Minimum zone of the (small) set q from centre c; returns (centre, ref, iters)."""
    seen: set[tuple] = set()
    total = 0
    for _ in range(100):
        g, r = _linearised(q, c)
        if solver == "lp":
            from ._minzone_lp import solve_seed_lp

            theta, _, active, signs, _ = solve_seed_lp(g, r)
            ref = Reference(active, signs)
            it = 1
        else:
            if ref is None or not is_dual_feasible(g[ref.index], ref.sign):
                ref = _angle_reference(q, c)
                if ref is None:
                    raise DegenerateGeometryError(
                        "the points do not determine a minimum zone circle (too few "
                        "distinct directions from the centre)."
                    )
            try:
                theta, _, ref, it = chebyshev_exchange(g, r, ref, tol=tol)
            except ConvergenceError:
                # Near-degenerate references (a short, flat arc) can make the
                # exchange cycle; the LP settles the same linearised problem.
                from ._minzone_lp import solve_seed_lp

                theta, _, active, signs, _ = solve_seed_lp(g, r)
                ref, it = Reference(active, signs), 1
        total += it
        new_c = _exact_centre(q, ref, c + theta[1:])
        key = tuple(sorted(zip(ref.index.tolist(), ref.sign.tolist(), strict=True)))
        c = new_c
        if key in seen:
            return c, ref, total
        seen.add(key)
    raise ConvergenceError("the minimum-zone circle exchange did not settle.")


def _mz_certificate(q: np.ndarray, c: np.ndarray, r: np.ndarray, ref: Reference,
                    tol: float):
    """(locally certified, contacts as (index, role), condition, sharpness) at c.

    The sharpness kappa is the inradius about the origin of conv(I) - conv(U), with
    U and I the unit vectors to the outer and inner contacts; kappa > 0 is the strict
    alternation condition.
    """
    r_in, r_out = float(r.min()), float(r.max())
    up = ref.index[ref.sign > 0]
    lo = ref.index[ref.sign < 0]
    on = bool(np.all(np.abs(r[up] - r_out) <= 4 * tol)
              and np.all(np.abs(r[lo] - r_in) <= 4 * tol))
    def u(idx):
        # Unit vectors to the given points only: the whole set is not needed.
        rr = r[idx]
        return (q[idx] - c) / np.where(rr == 0, 1.0, rr)[:, None]

    kappa = sharpness(u(lo), u(up))
    g = np.column_stack([ref.sign[:, None] * np.column_stack(
        [np.ones(ref.index.size), -u(ref.index)]), np.ones(ref.index.size)])
    roles = [(int(i), "outer" if s > 0 else "inner")
             for i, s in zip(ref.index, ref.sign, strict=True)]
    if on and kappa <= 1e-12 and r_out - r_in > 4 * tol:
        # Ties: the condition holds if it holds for the whole active set.
        up = spread_subset(np.flatnonzero(r >= r_out - 4 * tol))
        lo = spread_subset(np.flatnonzero(r <= r_in + 4 * tol))
        kappa = sharpness(u(lo), u(up))
        if kappa > 1e-12:
            roles = [(int(i), "outer") for i in up] + [(int(i), "inner") for i in lo]
    certified = on and kappa > 1e-12
    return certified, roles, column_condition(g), (kappa if certified else 0.0)


def _exchange_from(q: np.ndarray, c: np.ndarray, tol: float, algorithm: str):
    """A local minimum zone from centre c: (centre, reference, distances, iterations)."""
    n = q.shape[0]
    r = dist(q, c)
    working = extreme_indices(r, _WORKING) if algorithm == "exchange" else np.arange(n)
    ref = None
    iters = 0
    for _ in range(100):
        local_ref = None
        if ref is not None:
            local_ref = Reference(np.searchsorted(working, ref.index), ref.sign)
        c, sub, it = _mz_subset(q[working], c, local_ref, tol, algorithm)
        iters += it
        ref = Reference(working[sub.index], sub.sign)
        r = dist(q, c)
        up = ref.index[ref.sign > 0]
        lo = ref.index[ref.sign < 0]
        if not (up.size and lo.size):
            # A linearised zone of width 0 (exactly round data): the LP names no
            # contact on one side.
            ref = Reference(np.array([int(np.argmax(r)), int(np.argmin(r))]),
                            np.array([1.0, -1.0]))
            return c, ref, r, iters
        hi_lim, lo_lim = float(r[up].max()), float(r[lo].min())
        excess = np.maximum(r - hi_lim, lo_lim - r)
        bad = np.flatnonzero(excess > tol)
        if bad.size == 0:
            return c, ref, r, iters
        if bad.size > 64:
            bad = bad[np.argpartition(-excess[bad], 64)[:64]]
        working = np.unique(np.concatenate([working, bad]))
    raise ConvergenceError("the minimum-zone circle exchange did not converge.")


def circle_minimum_zone(points: np.ndarray, *, algorithm: str = "exchange") -> CircleFit:
    """Minimum-zone roundness: concentric circles of least radial separation R - r."""
    algorithm = check_option(algorithm, name="algorithm", choices=CIRCLE_MZ_ALGORITHMS)
    if algorithm == "exchange" and points.shape[0] <= SMALL:
        return tiered_zone(circle_zone_compiled,
                           lambda p: _circle_zone_numpy(p, algorithm), points)
    return _circle_zone_numpy(points, algorithm)


def _circle_zone_numpy(points: np.ndarray, algorithm: str) -> CircleFit:
    plane = Plane(points)
    q, tol = plane.q, plane.tol
    n = q.shape[0]
    if n == 3:
        c = circumcentre(*q)
        return circle_result(
            plane, c, [(0, "outer"), (1, "outer"), (2, "outer")], method="minimum_zone",
            kind="mz", algorithm="circumcircle", iterations=0, certified=True,
            notes=("with fewer than 4 points a circle passes through all of them: the "
                   "roundness is 0 (thesis §2.7.1)",))
    c = kasa_start(q)
    r = dist(q, c)
    if float(r.max() - r.min()) <= 4 * tol:
        # Cocircular to rounding: the zone of width 0 is global, whatever the algorithm
        # (the Voronoi diagrams of cocircular points are degenerate).
        return circle_result(
            plane, c, [(int(np.argmax(r)), "outer"), (int(np.argmin(r)), "inner")],
            method="minimum_zone", kind="mz", algorithm="algebraic centre (cocircular "
            "points)", iterations=0, certified=True, dist=r,
            notes=("the points are cocircular to rounding: the zone has zero width",))
    if algorithm == "voronoi":
        from ._minzone_voronoi import voronoi_minimum_zone

        c, ref, case = voronoi_minimum_zone(q)
        name = f"nearest and farthest Voronoi diagrams (thesis §2.7.1, case {case})"
        iters = 0
        r = dist(q, c)
    else:
        c, ref, r, iters = _exchange_from(q, c, tol, algorithm)
        name = (EXCHANGE_NAME if algorithm == "exchange" else
                "seed Chebyshev LP (HiGHS) on the linearised zone, exact 2+2 centre")
    local_ok, roles, cond, kappa = _mz_certificate(q, c, r, ref, tol)
    notes = []
    if float(r.max() - r.min()) <= 4 * tol:
        notes.append("the points are cocircular to rounding: the zone has zero width")
        certified = True
    else:
        found = prove_global_zone(q, c, r, kappa, tol, algorithm)
        if found.best.extra is not None:
            # The search found a narrower zone than the local method's.
            c, ref, r, it = found.best.extra
            iters += it
            local_ok, roles, cond, kappa = _mz_certificate(q, c, r, ref, tol)
            name += "; moved to a narrower zone by the global search"
        certified = local_ok and found.proven
        if not local_ok:
            notes.append("the contacts do not satisfy the alternation condition; the "
                         "zone is not certified minimal")
        elif not found.proven:
            notes.append("the zone is a strict local minimum (its contacts alternate), "
                         f"but global optimality was not proven: {found.reason}")
    return circle_result(plane, c, roles, method="minimum_zone", kind="mz",
                         algorithm=name, iterations=iters, certified=certified,
                         notes=notes, condition=cond, dist=r)


def prove_global_zone(q: np.ndarray, c: np.ndarray, r: np.ndarray, kappa: float,
                      tol: float, algorithm: str) -> SearchOutcome:
    """Prove that the zone at centre c is the global minimum, or find a narrower one.

    * Near c: a local minimum with sharpness kappa and inner radius r_in has no
      better centre within 2 kappa r_in, since there
      R - r >= w + kappa |e| - |e|^2 / (2 r_in).
    * Far away: at distance t > R_max from c (R_max the largest distance of a point
      from c), R - r >= W - R_max^2 / (2 (t - R_max)), W the least width of the
      points, so every better centre lies within R_max + R_max^2 / (2 (W - w)).
    * Between them, boxes of centres are bounded from below by the linearised zone
      (convex outer distances, inner distances with their curvature bound), whose
      minimum over the box is exact for the linearisation; beyond 100 R_max, boxes of
      (direction, 1 / distance) by Lipschitz bounds.
    """
    n = q.shape[0]
    width = float(r.max() - r.min())
    # The bounds use a working subset (any subset gives valid lower bounds); exact
    # evaluations add the extreme points where the subset's bound was loose.
    if n <= 64:
        subset = np.arange(n)
    else:
        subset = np.unique(np.concatenate([extreme_indices(r, 16),
                                           np.linspace(0, n - 1, 32).astype(int)]))
    state = {"subset": subset}
    r_max = float(r.max())
    eta = 8.0 * tol
    incumbent = Optimum(c, width - eta, 2.0 * kappa * float(r.min()))
    w_low = polygon_width_lower_bound(q[subset])
    if w_low <= width + eta:
        w_low = _least_width(q)
    reach = (math.inf if w_low <= width + eta
             else r_max + r_max * r_max / (2.0 * (w_low - width)))
    if incumbent.radius >= reach or (
            math.isfinite(reach) and _annulus_clear(q[subset] - c, float(r.min()), width,
                                                    incumbent.radius, reach, eta)):
        return _settled(SearchOutcome(incumbent, True, 0, 0), c, width)

    def make(cen, ref, rr, it):
        ok, _, _, kap = _mz_certificate(q, cen, rr, ref, tol)
        rin = float(rr.min())
        rad = 2.0 * kap * rin if ok else 0.0
        return Optimum(cen, float(rr.max() - rr.min()) - eta, rad, (cen, ref, rr, it))

    def exact(cen):
        rr = dist(q, cen)
        grow = np.array([int(np.argmax(rr)), int(np.argmin(rr))])
        state["subset"] = np.union1d(state["subset"], grow)
        return float(rr.max() - rr.min())

    def local(cen):
        try:
            return make(*_exchange_from(q, cen, tol, "exchange" if algorithm == "voronoi"
                                        else algorithm))
        except (ConvergenceError, DegenerateGeometryError, np.linalg.LinAlgError):
            # A start far from any zone can be degenerate; the boxes still decide.
            return Optimum(cen, math.inf, 0.0)

    near = min(reach, 100.0 * r_max)
    out = search_centres(lambda x, hx, hy: _zone_box_bounds(q[state["subset"]], x, hx),
                         exact, local, incumbent, outside=disc_region(c, near),
                         boxes=c[None, :].copy(), half=(near, near), tol=eta)
    if out.proven and reach > near:
        best = out.best.value + eta
        if w_low <= best + eta:
            out.proven = False
            out.reason = (f"the points are as close to a pair of parallel lines (width "
                          f"{w_low:.3g} in the scaled data) as to concentric circles, so "
                          "the zone's centre may lie at infinity")
        else:
            far = _far_search(q, state, c, r_max, near, best, w_low, exact, local, out,
                              eta)
            far.boxes += out.boxes
            far.local_searches += out.local_searches
            out = far
    return _settled(out, c, width)


def _annulus_clear(x: np.ndarray, r_in: float, width: float, rho: float, reach: float,
                   eta: float, k: int = 64) -> bool:
    """Whether no centre c + e with rho <= |e| <= reach beats the zone of width w at c.

    For any points i, j: R - r >= d_i - d_j + (u_j - u_i).e - |e|^2 / (2 d_j) (the
    outer distance is convex, the inner one has that curvature bound). In each of k
    sectors of directions, the pair most opposed along the sector's axis is taken;
    the bound is concave in |e|, so its ends decide.
    """
    d = np.sqrt(np.einsum("ij,ij->i", x, x))
    if d.min() <= 0.0:
        return False
    u = x / d[:, None]
    ang = (np.arange(k) + 0.5) * (2.0 * math.pi / k)
    v = np.column_stack([np.cos(ang), np.sin(ang)])
    proj = u @ v.T
    i = np.argmin(proj, axis=0)  # outer point behind the move
    j = np.argmax(proj, axis=0)  # inner point ahead of it
    half = math.pi / k
    slope = (proj[j, np.arange(k)] - proj[i, np.arange(k)]
             - np.linalg.norm(u[j] - u[i], axis=1) * 2.0 * math.sin(half / 2.0))
    a = d[i] - d[j]
    curv = 1.0 / (2.0 * d[j])
    ends = np.minimum(a + rho * slope - rho * rho * curv,
                      a + reach * slope - reach * reach * curv)
    return bool(np.all(ends >= width - eta))


def _settled(out: SearchOutcome, c: np.ndarray, width: float) -> SearchOutcome:
    if out.best.extra is None:
        out.best = Optimum(c, width, out.best.radius, None)
    return out


def _zone_box_bounds(pts: np.ndarray, centres: np.ndarray, h: float):
    """Lower bounds of R - r over boxes of half-side h, and R - r of `pts` at the centres."""
    lb = np.empty(centres.shape[0])
    at = np.empty(centres.shape[0])
    diag2 = 2.0 * h * h
    for s in range(0, centres.shape[0], 1024):
        cen = centres[s:s + 1024]
        d = pts[None, :, :] - cen[:, None, :]
        dd = np.sqrt(np.einsum("ijk,ijk->ij", d, d))
        at[s:s + 1024] = dd.max(axis=1) - dd.min(axis=1)
        k = min(3, dd.shape[1])
        rows = np.arange(cen.shape[0])[:, None]
        out_i = np.argpartition(-dd, k - 1, axis=1)[:, :k]
        in_j = np.argpartition(dd, k - 1, axis=1)[:, :k]
        d_o, d_i = dd[rows, out_i], dd[rows, in_j]
        safe_o = np.where(d_o > 0, d_o, 1.0)
        safe_i = np.where(d_i > 0, d_i, 1.0)
        u_o = d[rows, out_i] / safe_o[..., None]
        u_i = d[rows, in_j] / safe_i[..., None]
        # Inner distances: d_j - u_j.e + |e|^2 / (2 d_j) bounds |x_j - e| from above for
        # every e, since (d - u.e + |e|^2 / 2d)^2 - |x - e|^2 = (u.e - |e|^2 / 2d)^2.
        pen = np.where(d_i > 0, diag2 / (2.0 * safe_i), math.sqrt(diag2))
        a = (d_o[:, :, None] - d_i[:, None, :] - pen[:, None, :]).reshape(cen.shape[0], -1)
        g = (u_i[:, None, :, :] - u_o[:, :, None, :]).reshape(cen.shape[0], -1, 2)
        lb[s:s + 1024] = piecewise_box_min(a, g, h, h)
    return lb, at


def _far_search(q, state, c, r_max, near, best, w_low, exact, local, prior, eta):
    """Centres beyond distance `near`, as boxes of (direction phi, s = 1 / distance).

    With x_i = q_i - c and u the direction, R - r = max g_i - min g_i where
    g_i = d_i - 1/s = (s |x_i|^2 - 2 x_i.u) / (|s x_i - u| + 1), which is smooth down
    to s = 0 (where it is the width along u). For s <= 1 / (2 R_max), |dg_i/dphi| <=
    2 R_max and 0 <= dg_i/ds <= 2 R_max^2, so R - r moves by at most
    4 R_max dphi + 2 R_max^2 ds over a box.
    """
    s_max = 1.0 / near
    reach = r_max + r_max * r_max / (2.0 * max(w_low - best, 1e-300))
    s_min = 1.0 / reach if reach > near else s_max

    def centre_of(par):
        u = np.column_stack([np.cos(par[:, 0]), np.sin(par[:, 0])])
        return c + u / par[:, 1:2]

    def lower(par, hp, hs):
        x = q[state["subset"]] - c
        xx = np.einsum("ij,ij->i", x, x)
        u = np.column_stack([np.cos(par[:, 0]), np.sin(par[:, 0])])
        sv = par[:, 1:2]
        dot = u @ x.T
        hmag = np.sqrt(np.maximum(1.0 - 2.0 * sv * dot + sv * sv * xx[None, :], 0.0))
        gval = (sv * xx[None, :] - 2.0 * dot) / (hmag + 1.0)
        at = gval.max(axis=1) - gval.min(axis=1)
        return at - 4.0 * r_max * hp - 2.0 * r_max * r_max * hs, at

    def outside(par, hp, hs):
        return (par[:, 1] + hs < s_min) | (par[:, 1] - hs > s_max)

    k = 64
    hp, hs = math.pi / k, 0.5 * (s_max - s_min)
    boxes = np.column_stack([(np.arange(k) + 0.5) * (2 * math.pi / k),
                             np.full(k, s_min + hs)])
    return search_centres(lower, exact, local, prior.best, outside=outside, boxes=boxes,
                          half=(hp, hs), tol=eta, to_centre=centre_of,
                          optima=prior.optima)


def _least_width(q: np.ndarray) -> float:
    """The least width of a 2-D point set, over the edges of its convex hull."""
    from scipy.spatial import ConvexHull, QhullError

    try:
        hp = q[ConvexHull(q).vertices]
    except QhullError:
        return 0.0
    edge = np.roll(hp, -1, axis=0) - hp
    length = np.hypot(edge[:, 0], edge[:, 1])
    best = math.inf
    for s in range(0, hp.shape[0], 256):
        rel = hp[None, :, :] - hp[s:s + 256, None, :]
        cross = np.abs(edge[s:s + 256, None, 0] * rel[..., 1]
                       - edge[s:s + 256, None, 1] * rel[..., 0])
        best = min(best, float((cross.max(axis=1) / length[s:s + 256]).min()))
    return best
