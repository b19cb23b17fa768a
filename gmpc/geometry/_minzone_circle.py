"""Minimum-zone roundness, maximum inscribed and minimum circumscribed circles and spheres.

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

The minimum circumscribed circle or sphere is found by Welzl's algorithm on a working
set, checked against all points. The maximum inscribed circle is the largest empty
circle centred in the convex hull: the best Delaunay circumcentre inside the hull,
compared with the best centre on the hull's boundary.
"""

from __future__ import annotations

import math

import numpy as np

from .._results import Contact
from .._validation import check_option
from ..errors import ConvergenceError, DegenerateGeometryError
from ._leastsq import project_to_plane
from ._minzone_core import (
    Reference,
    chebyshev_exchange,
    extreme_indices,
    fast_axes,
    is_dual_feasible,
    origin_in_hull,
    rounding_tol,
    sharpness,
    spread_subset,
)
from ._numerics import arc_coverage, centre_and_scale, column_condition
from ._results import CircleFit, SphereFit

__all__ = [
    "circle_minimum_zone",
    "circle_maximum_inscribed",
    "circle_minimum_circumscribed",
    "sphere_minimum_circumscribed",
    "CIRCLE_MZ_ALGORITHMS",
]

CIRCLE_MZ_ALGORITHMS = ("exchange", "voronoi", "lp")

_FLAT = 1e-10
_WORKING = 32


# --- shared -------------------------------------------------------------------------

class _Plane:
    """2-D coordinates of the input (projected onto the LS plane for 3-D input)."""

    def __init__(self, points: np.ndarray):
        self.dim = points.shape[1]
        if self.dim == 2:
            self.uv = points
            self.normal = None
        else:
            self.uv, self.origin, self.e1, self.e2, self.normal = project_to_plane(points)
        self.centroid, self.scale, self.q = centre_and_scale(self.uv)
        s, _ = fast_axes(self.q)
        if s[1] <= _FLAT * s[0]:
            raise DegenerateGeometryError(
                "points are collinear; a circle needs points that are not all on one line."
            )
        self.tol = rounding_tol(float(np.abs(self.q).max()))

    def to_input(self, c: np.ndarray) -> np.ndarray:
        c2 = self.centroid + self.scale * c
        if self.dim == 2:
            return c2
        return self.origin + c2[0] * self.e1 + c2[1] * self.e2


def _dist(q: np.ndarray, c: np.ndarray) -> np.ndarray:
    d = q - c
    return np.sqrt(np.einsum("ij,ij->i", d, d))


def _circumcentre(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Centre of the circle through three 2-D points (relative to `a` for accuracy)."""
    ba, ca = b - a, c - a
    m = 2.0 * np.array([ba, ca])
    rhs = np.array([ba @ ba, ca @ ca])
    return a + np.linalg.solve(m, rhs)


def _centre_2_2(a, b, c, d) -> np.ndarray:
    """The point equidistant from a and b and from c and d (two bisectors)."""
    m = 2.0 * np.array([b - a, d - c])
    rhs = np.array([b @ b - a @ a, d @ d - c @ c])
    return np.linalg.solve(m, rhs)


def _exact_centre(q: np.ndarray, ref: Reference, fallback: np.ndarray) -> np.ndarray:
    up = ref.index[ref.sign > 0]
    lo = ref.index[ref.sign < 0]
    try:
        if up.size == 2 and lo.size == 2:
            return _centre_2_2(q[up[0]], q[up[1]], q[lo[0]], q[lo[1]])
        if up.size == 3:
            return _circumcentre(*q[up])
        if lo.size == 3:
            return _circumcentre(*q[lo])
    except np.linalg.LinAlgError:
        pass
    return fallback


def _kasa_start(q: np.ndarray) -> np.ndarray:
    step = max(1, q.shape[0] // 4096)
    s = q[::step]
    a = np.column_stack([s, np.ones(s.shape[0])])
    sol = np.linalg.lstsq(a, np.einsum("ij,ij->i", s, s), rcond=None)[0]
    return sol[:2] / 2.0


def _circle_result(plane: _Plane, c: np.ndarray, contacts, *, method: str, kind: str,
                   algorithm: str, iterations: int, certified: bool, notes,
                   condition: float = 1.0, dist: np.ndarray | None = None) -> CircleFit:
    r = (_dist(plane.q, c) if dist is None else dist) * plane.scale
    r_in, r_out = float(r.min()), float(r.max())
    radius = {"mz": 0.5 * (r_in + r_out), "mic": r_in, "mcc": r_out}[kind]
    dev = r - radius
    n = r.shape[0]
    d = plane.q - c
    angles = np.arctan2(d[:, 1], d[:, 0])
    names = ("center_x", "center_y", "radius") if plane.dim == 2 else (
        "center_u", "center_v", "radius")
    return CircleFit(
        method=method, algorithm=algorithm, n_points=n, center=plane.to_input(c),
        radius=float(radius), inner_radius=r_in, outer_radius=r_out, normal=plane.normal,
        form_error=float(r_out - r_in), deviations=dev,
        rms=math.sqrt(float(dev @ dev) / n), arc_coverage=arc_coverage(angles),
        covariance=None, parameter_names=names, condition_number=float(condition),
        iterations=int(iterations), certified=bool(certified),
        contacts=tuple(Contact(index=int(i), role=role, deviation=float(dev[i]))
                       for i, role in contacts),
        notes=tuple(notes))


# --- minimum zone -------------------------------------------------------------------

def _linearised(q: np.ndarray, c: np.ndarray):
    d = q - c
    r = np.sqrt(np.einsum("ij,ij->i", d, d))
    safe = np.where(r == 0.0, 1.0, r)
    u = d / safe[:, None]
    return np.column_stack([np.ones(q.shape[0]), -u]), r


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
    """(certified, contacts as (index, role), condition) at centre c, distances r."""
    r_in, r_out = float(r.min()), float(r.max())
    up = ref.index[ref.sign > 0]
    lo = ref.index[ref.sign < 0]
    on = bool(np.all(np.abs(r[up] - r_out) <= 4 * tol)
              and np.all(np.abs(r[lo] - r_in) <= 4 * tol))
    safe = np.where(r == 0, 1.0, r)
    u = (q - c) / safe[:, None]
    kappa = sharpness(u[lo], u[up])
    g = np.column_stack([ref.sign[:, None] * np.column_stack(
        [np.ones(ref.index.size), -u[ref.index]]), np.ones(ref.index.size)])
    roles = [(int(i), "outer" if s > 0 else "inner")
             for i, s in zip(ref.index, ref.sign, strict=True)]
    if on and kappa <= 1e-12 and r_out - r_in > 4 * tol:
        # Ties: the condition holds if it holds for the whole active set.
        up = spread_subset(np.flatnonzero(r >= r_out - 4 * tol))
        lo = spread_subset(np.flatnonzero(r <= r_in + 4 * tol))
        kappa = sharpness(u[lo], u[up])
        if kappa > 1e-12:
            roles = [(int(i), "outer") for i in up] + [(int(i), "inner") for i in lo]
    return on and kappa > 1e-12, roles, column_condition(g)


def circle_minimum_zone(points: np.ndarray, *, algorithm: str = "exchange") -> CircleFit:
    """Minimum-zone roundness: concentric circles of least radial separation R - r."""
    algorithm = check_option(algorithm, name="algorithm", choices=CIRCLE_MZ_ALGORITHMS)
    plane = _Plane(points)
    q, tol = plane.q, plane.tol
    n = q.shape[0]
    if n == 3:
        c = _circumcentre(*q)
        return _circle_result(
            plane, c, [(0, "outer"), (1, "outer"), (2, "outer")], method="minimum_zone",
            kind="mz", algorithm="circumcircle", iterations=0, certified=True,
            notes=("with fewer than 4 points a circle passes through all of them: the "
                   "roundness is 0 (thesis §2.7.1)",))
    if algorithm == "voronoi":
        from ._minzone_voronoi import voronoi_minimum_zone

        c, ref, case = voronoi_minimum_zone(q)
        name = f"nearest and farthest Voronoi diagrams (thesis §2.7.1, case {case})"
        iters = 0
        r = _dist(q, c)
    else:
        c = _kasa_start(q)
        r = _dist(q, c)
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
            r = _dist(q, c)
            up = ref.index[ref.sign > 0]
            lo = ref.index[ref.sign < 0]
            hi_lim, lo_lim = float(r[up].max()), float(r[lo].min())
            excess = np.maximum(r - hi_lim, lo_lim - r)
            bad = np.flatnonzero(excess > tol)
            if bad.size == 0:
                break
            if bad.size > 64:
                bad = bad[np.argpartition(-excess[bad], 64)[:64]]
            working = np.unique(np.concatenate([working, bad]))
        else:
            raise ConvergenceError("the minimum-zone circle exchange did not converge.")
        name = ("exchange (dual simplex on the linearised zone, exact 2+2 centre)"
                if algorithm == "exchange" else
                "seed Chebyshev LP (HiGHS) on the linearised zone, exact 2+2 centre")
    certified, roles, cond = _mz_certificate(q, c, r, ref, tol)
    notes = []
    if float(r.max() - r.min()) <= 4 * tol:
        notes.append("the points are cocircular to rounding: the zone has zero width")
    elif not certified:
        notes.append("the contacts do not satisfy the alternation condition; the zone "
                     "is not certified minimal")
    return _circle_result(plane, c, roles, method="minimum_zone", kind="mz",
                          algorithm=name, iterations=iters, certified=certified,
                          notes=notes, condition=cond, dist=r)


# --- minimum circumscribed ------------------------------------------------------------

def _ball(support: list[np.ndarray]) -> tuple[np.ndarray, float]:
    p0 = support[0]
    if len(support) == 1:
        return p0.copy(), 0.0
    a = np.array([p - p0 for p in support[1:]])
    m = 2.0 * a @ a.T
    rhs = np.einsum("ij,ij->i", a, a)
    lam = np.linalg.lstsq(m, rhs, rcond=None)[0]
    c = p0 + lam @ a
    return c, float(np.linalg.norm(c - p0))


def _welzl(pts: np.ndarray, tol: float) -> tuple[np.ndarray, float, list[int]]:
    """Smallest enclosing ball of a small set (move-to-front Welzl); returns support."""
    d = pts.shape[1]
    order = list(range(pts.shape[0]))

    def mtf(end: int, support: list[int]):
        if support:
            c, r = _ball([pts[i] for i in support])
        else:
            c, r = pts[order[0]].copy(), -1.0
        if len(support) == d + 1:
            return c, r, support
        best_support = list(support)
        i = 0
        while i < end:
            k = order[i]
            if r < 0 or np.linalg.norm(pts[k] - c) > r + tol:
                c, r, best_support = mtf(i, support + [k])
                order.insert(0, order.pop(i))
            i += 1
        return c, r, best_support

    c, r, support = mtf(len(order), [])
    return c, r, support


def _min_ball(q: np.ndarray, tol: float):
    """Smallest enclosing ball of q by Welzl on a working set checked against all points."""
    n, d = q.shape
    dirs = np.vstack([np.eye(d), -np.eye(d)])
    if d == 2:
        ang = np.linspace(0, 2 * math.pi, 16, endpoint=False)
        dirs = np.column_stack([np.cos(ang), np.sin(ang)])
    working = np.unique(np.argmax(q @ np.ascontiguousarray(dirs.T), axis=0))
    passes = 0
    for passes in range(1, 200):
        c, r, support = _welzl(q[working], tol)
        dist = _dist(q, c)
        bad = np.flatnonzero(dist > r + tol)
        if bad.size == 0:
            return c, r, working[support], passes
        if bad.size > 16:
            bad = bad[np.argpartition(-dist[bad], 16)[:16]]
        working = np.concatenate([working[support], bad,
                                  np.setdiff1d(working, working[support])])
    raise ConvergenceError("the minimum circumscribed ball did not converge.")


def circle_minimum_circumscribed(points: np.ndarray) -> CircleFit:
    """The smallest circle containing every point (Welzl on a working set)."""
    plane = _Plane(points)
    c, r, support, passes = _min_ball(plane.q, plane.tol)
    u = (plane.q[support] - c) / r
    certified = origin_in_hull(u, tol=1e-9)
    notes = []
    # Coverage about the circle through the points (algebraic fit), not about the
    # circumscribed centre, which always sees an arc's chord as a diameter.
    d = plane.q - _kasa_start(plane.q)
    cover = arc_coverage(np.arctan2(d[:, 1], d[:, 0]))
    if cover < math.pi:
        notes.append(f"the points span only {math.degrees(cover):.1f} degrees of the "
                     "circle through them: the circumscribed circle is set by the chord "
                     "of the arc, not by its curvature")
    return _circle_result(plane, c, [(i, "outer") for i in support],
                          method="minimum_circumscribed", kind="mcc",
                          algorithm="Welzl on a working set checked against all points",
                          iterations=passes, certified=certified, notes=notes)


def sphere_minimum_circumscribed(points: np.ndarray) -> SphereFit:
    """The smallest sphere containing every point (Welzl on a working set)."""
    centroid, scale, q = centre_and_scale(points)
    s, _ = fast_axes(q)
    if s[1] <= _FLAT * s[0]:
        raise DegenerateGeometryError(
            "points are collinear; a sphere needs points that are not all on one line."
        )
    tol = rounding_tol(float(np.abs(q).max()))
    c, r, support, passes = _min_ball(q, tol)
    u = (q[support] - c) / r
    certified = origin_in_hull(u, tol=1e-9)
    notes = []
    if s[2] <= _FLAT * s[0]:
        notes.append("the points are coplanar: the sphere is the smallest one through "
                     "their circumscribed circle")
    rr = _dist(q, c) * scale
    radius = float(rr.max())
    dev = rr - radius
    n = q.shape[0]
    return SphereFit(
        method="minimum_circumscribed",
        algorithm="Welzl on a working set checked against all points",
        n_points=n, center=centroid + scale * c, radius=radius,
        inner_radius=float(rr.min()), outer_radius=radius,
        form_error=float(radius - rr.min()), deviations=dev,
        rms=math.sqrt(float(dev @ dev) / n), covariance=None,
        parameter_names=("center_x", "center_y", "center_z", "radius"),
        condition_number=1.0, iterations=passes, certified=certified,
        contacts=tuple(Contact(index=int(i), role="outer", deviation=float(dev[i]))
                       for i in support),
        notes=tuple(notes))


# --- maximum inscribed --------------------------------------------------------------

def _best_on_segment(q: np.ndarray, a: int, b: int, stop: float) -> float:
    """Largest distance to the nearest point along the hull edge from q[a] to q[b].

    The walk visits the nearest-point Voronoi cells the edge crosses and returns as
    soon as the distance exceeds `stop`.
    """
    pa, e = q[a], q[b] - q[a]
    t, site, best = 0.0, a, 0.0
    rel = q - pa
    base = np.einsum("ij,ij->i", rel, rel)
    proj = rel @ e
    for _ in range(q.shape[0]):
        # Where does point j become as near as the current site?
        den = 2.0 * (proj - proj[site])
        num = base - base[site]
        with np.errstate(divide="ignore", invalid="ignore"):
            tj = np.where(den > 0, num / den, np.inf)
        tj[site] = np.inf
        tj[tj <= t] = np.inf
        j = int(np.argmin(tj))
        if not np.isfinite(tj[j]) or tj[j] >= 1.0:
            break
        t = float(tj[j])
        x = pa + t * e
        best = max(best, float(np.linalg.norm(x - q[site])))
        if best > stop:
            return best
        site = j
    return best


def circle_maximum_inscribed(points: np.ndarray) -> CircleFit:
    """The largest circle with no point strictly inside, centred in the convex hull."""
    from scipy.spatial import ConvexHull, Delaunay

    plane = _Plane(points)
    q, tol = plane.q, plane.tol
    tri = Delaunay(q)
    simp = tri.simplices
    a, b, c3 = q[simp[:, 0]], q[simp[:, 1]], q[simp[:, 2]]
    ba, ca = b - a, c3 - a
    den = 2.0 * (ba[:, 0] * ca[:, 1] - ba[:, 1] * ca[:, 0])
    ok = np.abs(den) > 1e-14
    bb = np.einsum("ij,ij->i", ba, ba)
    cc = np.einsum("ij,ij->i", ca, ca)
    with np.errstate(divide="ignore", invalid="ignore"):
        ux = (ca[:, 1] * bb - ba[:, 1] * cc) / den
        uy = (ba[:, 0] * cc - ca[:, 0] * bb) / den
    centres = a + np.column_stack([ux, uy])
    radii = np.hypot(ux, uy)
    # Largest first; the hull test (a point-location walk) runs only on a short list.
    lo, hi = q.min(axis=0), q.max(axis=0)
    boxed = ok & np.all((centres >= lo) & (centres <= hi), axis=1)
    order = np.flatnonzero(boxed)
    order = order[np.argsort(-radii[order])]
    cand = np.empty(0, dtype=int)
    for start in range(0, order.size, 256):
        block = order[start:start + 256]
        cand = block[tri.find_simplex(centres[block]) >= 0]
        if cand.size:
            break
    if not cand.size:
        raise DegenerateGeometryError(
            "the points do not bound an inscribed circle: no empty circle through three "
            "of them is centred inside their convex hull."
        )
    k = int(cand[0])
    centre = _circumcentre(*q[simp[k]])
    dist = _dist(q, centre)
    rho = float(dist.min())
    # A larger empty circle centred on the hull boundary leaks through a gap.
    hull = ConvexHull(q)
    hv = hull.vertices
    nxt = np.roll(hv, -1)
    edge_len = np.linalg.norm(q[nxt] - q[hv], axis=1)
    boundary = 0.0
    for i in np.flatnonzero(edge_len > 2.0 * rho):
        boundary = max(boundary, _best_on_segment(q, int(hv[i]), int(nxt[i]), rho + tol))
        if boundary > rho + tol:
            break
    d = q - centre
    cover = math.degrees(arc_coverage(np.arctan2(d[:, 1], d[:, 0])))
    if boundary > rho + tol:
        raise DegenerateGeometryError(
            f"the points do not bound an inscribed circle: they cover {cover:.1f} degrees "
            "about the best centre, and a larger empty circle is centred on the hull "
            "boundary, in the gap of the profile."
        )
    contacts = np.flatnonzero(dist <= rho + 4 * tol)
    u = (q[contacts] - centre) / dist[contacts][:, None]
    certified = origin_in_hull(u, tol=1e-9) and contacts.size >= 3
    notes = []
    close = order[radii[order] >= radii[k] - 8 * tol]
    close = close[tri.find_simplex(centres[close]) >= 0]
    far = np.linalg.norm(centres[close] - centre, axis=1) > 1e3 * tol
    if far.any():
        certified = False
        notes.append("the maximum inscribed circle is not unique: "
                     f"{int(far.sum()) + 1} centres give the same radius to rounding")
    if not certified and not notes:
        notes.append("the contacts do not surround the centre; the inscribed circle is "
                     "not certified maximal")
    return _circle_result(plane, centre, [(int(i), "inner") for i in contacts],
                          method="maximum_inscribed", kind="mic",
                          algorithm="Delaunay circumcentres in the hull (nearest Voronoi "
                                    "vertices)", iterations=0, certified=certified,
                          notes=notes)
