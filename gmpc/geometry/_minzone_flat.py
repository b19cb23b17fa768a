"""Minimum-zone straightness and flatness: the narrowest pair of parallel lines or planes.

Default algorithm ``"exchange"``: in a frame whose last axis is the current normal, the
vertical Chebyshev problem is solved exactly by the dual-simplex exchange over a working
set of extreme points (with violators added from all points); the optimum's normal
(from its 3 or 4 contacts) becomes the next frame, until the contacts repeat. Each
frame's optimum is at least as narrow as the last, so the loop ends at a zone whose
contacts satisfy the alternation condition in their own frame: a strict local minimum
of the orthogonal width.

Global optimality is then proved by a bound: a direction at angle theta from the
normal gives a width of at least sin(theta) D - w, with D a lower bound on the width of
the points' projection, so only directions with sin(theta) < 2 w / D can do better; in
that cone the width grows at least as kappa |g| - w |g|^2 / 2 (kappa the sharpness of
the contacts, g the slope), which is positive when kappa > w tan(theta) / 2.

Seed algorithms for straightness: ``"hull"`` (thesis §3.3.1, every hull edge against
every hull vertex) and ``"rotating_calipers"`` (the same minimum in O(h)); ``"lp"``
solves the seed's Chebyshev LP (HiGHS) in re-aligned frames for lines and planes.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .._results import Contact, taking_ownership
from .._validation import check_option
from ..errors import DegenerateGeometryError
from ._minzone_core import (
    Reference,
    dual_weights,
    extreme_indices,
    fast_axes,
    is_dual_feasible,
    min_width_2d,
    rounding_tol,
    sharpness,
    solve_on_working_set,
    spread_subset,
)
from ._minzone_lp import solve_seed_lp
from ._minzone_small import COLD_FLAT, SMALL, tiered_zone
from ._numerics import (
    centre_and_scale,
    column_condition,
    orient_along,
    orient_largest_positive,
)
from ._results import LineFit, PlaneFit

# Constructors that take ownership of the freshly computed arrays (`taking_ownership`):
# a minimum-zone fit of 100 points spends tens of microseconds on building results.
_CONTACT = taking_ownership(Contact)
_LINE = taking_ownership(LineFit)
_PLANE = taking_ownership(PlaneFit)

__all__ = ["line_minimum_zone", "plane_minimum_zone", "LINE_ALGORITHMS",
           "PLANE_ALGORITHMS"]

LINE_ALGORITHMS = ("exchange", "rotating_calipers", "hull", "lp")
PLANE_ALGORITHMS = ("exchange", "lp")

_FLAT = 1e-10
_KERNELS = "_minzone_flat_kernels"
_WORKING = 32


def _frame(normal: np.ndarray) -> np.ndarray:
    """Rows: an orthonormal basis of the hyperplane normal to `normal`, then `normal`."""
    d = normal.shape[0]
    if d == 2:
        return np.array([[normal[1], -normal[0]], normal])
    helper = np.eye(3)[int(np.argmin(np.abs(normal)))]
    e1 = np.cross(helper, normal)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(normal, e1)
    return np.vstack([e1, e2, normal])


def _initial_reference(x: np.ndarray) -> Reference | None:
    """A dual-feasible reference from the in-frame coordinates x (n, d-1)."""
    n, k = x.shape
    if k == 1:
        xs = x[:, 0]
        lo, hi = int(np.argmin(xs)), int(np.argmax(xs))
        mid = int(np.argmin(np.abs(xs - 0.5 * (xs[lo] + xs[hi]))))
        idx = np.array([lo, mid, hi])
        sign = np.array([1.0, -1.0, 1.0])
    else:
        # Three support points 120 degrees apart, and the point nearest their centroid.
        dirs = np.array([[math.cos(a), math.sin(a)] for a in (0.5 * math.pi,
                         0.5 * math.pi + 2.0944, 0.5 * math.pi + 4.1888)])
        tri = np.argmax(x @ dirs.T, axis=0)
        cen = x[tri].mean(axis=0)
        inner = int(np.argmin(np.einsum("ij,ij->i", x - cen, x - cen)))
        idx = np.array([*tri, inner])
        sign = np.array([1.0, 1.0, 1.0, -1.0])
    g = np.column_stack([np.ones(idx.shape[0]), x[idx]])
    if np.unique(idx).shape[0] == idx.shape[0] and is_dual_feasible(g, sign):
        return Reference(idx, sign)
    return None


def _reference_by_lp(gw: np.ndarray, fw: np.ndarray, working: np.ndarray) -> Reference:
    """A reference from the LP on the working set (rows gw, fw of `working`)."""
    _, _, active, signs, _ = solve_seed_lp(gw, fw)
    if active.shape[0] != gw.shape[1] + 1 or not is_dual_feasible(gw[active], signs):
        raise DegenerateGeometryError(
            "the points do not determine a minimum zone (too few in general position)."
        )
    return Reference(working[active], signs)


def _to_frame(q: np.ndarray, normal: np.ndarray):
    basis = _frame(normal)
    return basis, q @ np.ascontiguousarray(basis.T)


def _solve_in_frame(local: np.ndarray, ref: Reference | None, tol: float, algorithm: str):
    n = local.shape[0]
    z = local[:, -1]

    def rows(idx):
        return np.column_stack([np.ones(idx.size), local[idx, :-1]]), local[idx, -1]

    if algorithm == "lp":
        g, f = rows(np.arange(n))
        theta, _, active, signs, _ = solve_seed_lp(g, f)
        ref = Reference(active, signs)
        if active.shape[0] != g.shape[1] + 1 or not is_dual_feasible(g[active], signs):
            raise DegenerateGeometryError(
                "the points do not determine a minimum zone (too few in general position)."
            )
        return theta, ref, 1

    def resid(theta):
        return local @ np.append(-theta[1:], 1.0) - theta[0]

    working = extreme_indices(z, _WORKING)
    if ref is None or not is_dual_feasible(rows(ref.index)[0], ref.sign):
        ref = _initial_reference(local[working, :-1])
        if ref is not None:
            ref = Reference(working[ref.index], ref.sign)
        else:
            gw, fw = rows(working)
            ref = _reference_by_lp(gw, fw, working)
    theta, _, ref, iters, _ = solve_on_working_set(rows, resid, working, ref, tol=tol)
    return theta, ref, iters


def _is_fixed_point(local: np.ndarray, ref: Reference, tol: float) -> bool:
    """Whether `ref` is already optimal for the vertical problem in this frame."""
    z = local[:, -1]
    upper, lower = float(z.max()), float(z.min())
    zr = local[ref.index, -1]
    on = np.where(ref.sign > 0, np.abs(zr - upper), np.abs(zr - lower)) <= 4 * tol
    g = np.column_stack([np.ones(ref.index.size), local[ref.index, :-1]])
    return bool(on.all()) and is_dual_feasible(g, ref.sign)


def _zone(points: np.ndarray, algorithm: str):
    """Minimum zone of 2-D (lines) or 3-D (planes) points in scaled coordinates."""
    n, d = points.shape
    centroid, scale, q = centre_and_scale(points)
    s, vt = fast_axes(q)
    # (The registry has already rejected sets of identical points.)
    if d == 3 and s[1] <= _FLAT * s[0]:
        raise DegenerateGeometryError(
            "points are collinear; a plane needs points that are not all on one line."
        )
    tol = rounding_tol(float(np.abs(q).max()))
    normal = vt[d - 1]
    if s[d - 1] <= _FLAT * s[0]:
        # Exactly straight or flat to rounding: the zone is the principal plane.
        return _finish(points, centroid, scale, q, normal, None, tol, 0, algorithm,
                       notes=("the points are collinear or coplanar to rounding; the "
                              "zone has zero width and no contacts",))
    ref = None
    seen: set[tuple] = set()
    total = 0
    basis, local = _to_frame(q, normal)
    for _ in range(100):
        theta, ref, iters = _solve_in_frame(local, ref, tol, algorithm)
        total += iters
        key = tuple(sorted(zip(ref.index.tolist(), ref.sign.tolist(), strict=True)))
        if key in seen:
            break
        seen.add(key)
        # The zone planes are z = theta0 + theta1 x (+ theta2 y) in this frame.
        local_normal = np.concatenate([-theta[1:], [1.0]])
        normal = basis.T @ (local_normal / np.linalg.norm(local_normal))
        basis, local = _to_frame(q, normal)
        if _is_fixed_point(local, ref, tol):
            break
    return _finish(points, centroid, scale, q, normal, ref, tol, total, algorithm,
                   frame=(basis, local))


def _finish(points, centroid, scale, q, normal, ref, tol, iterations, algorithm,
            notes=(), frame=None):
    n, d = points.shape
    basis, local = _to_frame(q, normal) if frame is None else frame
    x, z = local[:, :-1], np.ascontiguousarray(local[:, -1])
    upper, lower = float(z.max()), float(z.min())
    width = upper - lower
    mid = 0.5 * (upper + lower)
    notes = list(notes)
    certified = False
    contacts: tuple[Contact, ...] = ()
    condition = 1.0
    if ref is None:
        certified = width <= 4 * tol
    else:
        is_up = ref.sign > 0
        on_boundary = np.where(is_up, np.abs(z[ref.index] - upper),
                               np.abs(z[ref.index] - lower)) <= 4 * tol
        kappa = sharpness(x[ref.index[~is_up]], x[ref.index[is_up]])
        g = np.column_stack([np.ones(ref.index.shape[0]), x[ref.index]])
        condition = column_condition(np.column_stack([ref.sign[:, None] * g,
                                                      np.ones(g.shape[0])]))
        alternation = kappa > 1e-12
        if ref.index.size == d + 1:
            y = dual_weights(g, ref.sign)
            alternation = alternation and y is not None and bool(np.all(y > 1e-12))
        if on_boundary.all() and not alternation:
            # Ties: the condition holds if it holds for the whole active set.
            top = spread_subset(np.flatnonzero(z >= upper - 4 * tol))
            bot = spread_subset(np.flatnonzero(z <= lower + 4 * tol))
            kappa = sharpness(x[bot], x[top])
            if kappa > 1e-12:
                alternation = True
                ref = Reference(np.concatenate([top, bot]),
                                np.concatenate([np.ones(top.size), -np.ones(bot.size)]))
        certified = bool(on_boundary.all() and alternation)
        if not certified:
            notes.append("the contacts do not satisfy the alternation condition; the "
                         "zone is not certified minimal")
        else:
            extent = _projected_width(x, z, ref.index, d)
            bound_ok = False
            if extent > 2.0 * width:
                sin_t = 2.0 * width / extent
                tan_t = sin_t / math.sqrt(1.0 - sin_t * sin_t)
                bound_ok = kappa > 0.5 * width * tan_t
            if not bound_ok:
                notes.append("the alternation condition holds (a strict local minimum), "
                             "but the zone is too wide for the extent of the points to "
                             "prove it global")
        contacts = tuple(
            _CONTACT(index=int(i), role="upper" if sg > 0 else "lower",
                     deviation=float(scale * (z[i] - mid)))
            for i, sg in zip(ref.index, ref.sign, strict=True))
    return _build(points, centroid, scale, normal, width, mid, scale * (z - mid), contacts,
                  notes, condition, iterations, certified, algorithm)


def _build(points, centroid, scale, normal, width, mid, dev, contacts, notes, condition,
           iterations, certified, algorithm):
    """The LineFit or PlaneFit of a zone: normal oriented, deviations in input units.

    Contacts are listed by point index, so that both tiers (whose exchanges may pivot
    in another order) report them alike.
    """
    contacts = tuple(sorted(contacts, key=lambda c: c.index))
    n, d = points.shape
    rms = math.sqrt(float(dev @ dev) / n)
    point = centroid + scale * mid * normal
    name = {"exchange": "exchange (dual simplex, re-aligned frame)",
            "lp": "seed Chebyshev LP (HiGHS), re-aligned frame",
            "rotating_calipers": "convex hull + rotating calipers",
            "hull": "convex hull, every edge against every vertex (thesis §3.3.1)"}[algorithm]
    common = dict(method="minimum_zone", algorithm=name, n_points=n, point=point,
                  form_error=float(scale * width), deviations=dev, rms=rms,
                  covariance=None, condition_number=float(condition),
                  iterations=int(iterations), certified=certified, contacts=contacts,
                  notes=tuple(notes))
    if d == 2:
        direction = orient_along(np.array([normal[1], -normal[0]]), points[-1] - points[0])
        if float(direction @ np.array([normal[1], -normal[0]])) < 0:
            normal = -normal
            common["deviations"] = -dev
            common["contacts"] = tuple(
                _CONTACT(index=c.index, role="lower" if c.role == "upper" else "upper",
                         deviation=-c.deviation) for c in contacts)
        return _LINE(direction=direction, normal=normal,
                     parameter_names=("offset", "angle"), **common)
    oriented = orient_largest_positive(normal)
    if oriented[0] != normal[0] or oriented[1] != normal[1] or oriented[2] != normal[2]:
        common["deviations"] = -dev
        common["contacts"] = tuple(
            _CONTACT(index=c.index, role="lower" if c.role == "upper" else "upper",
                     deviation=-c.deviation) for c in contacts)
    return _PLANE(normal=oriented, parameter_names=("offset", "tilt_1", "tilt_2"),
                  **common)


def _projected_width(x: np.ndarray, z: np.ndarray, ref_index: np.ndarray, d: int) -> float:
    """A lower bound on the width of the points' projection onto the zone's plane."""
    if d == 2:
        return float(x[:, 0].max() - x[:, 0].min())
    # The width of any subset is a lower bound: the contacts and the extremes in x, y.
    xs, ys = x[:, 0], x[:, 1]
    sub = np.unique(np.concatenate([ref_index, [np.argmax(xs), np.argmin(xs),
                                                np.argmax(ys), np.argmin(ys)]]))
    return min_width_2d(x[sub])


def _caliper_zone(points: np.ndarray, algorithm: str):
    from scipy.spatial import ConvexHull, QhullError

    centroid, scale, q = centre_and_scale(points)
    s, vt = fast_axes(q)
    tol = rounding_tol(float(np.abs(q).max()))
    if s[1] <= _FLAT * s[0]:
        return _finish(points, centroid, scale, q, vt[1], None, tol, 0, algorithm,
                       notes=("the points are collinear to rounding; the zone has zero "
                              "width and no contacts",))
    try:
        hull = ConvexHull(q)
    except QhullError as exc:
        raise DegenerateGeometryError(
            f"the convex hull of the points could not be built ({exc.args[0][:60]}...)."
        ) from None
    v = hull.vertices  # counter-clockwise
    hp = q[v]
    h = hp.shape[0]
    nxt = np.roll(np.arange(h), -1)
    edges = hp[nxt] - hp
    length = np.hypot(edges[:, 0], edges[:, 1])
    if algorithm == "hull":
        # Thesis §3.3.1: for each edge, the largest distance of any hull vertex; then
        # the smallest of those maxima.
        best, best_e, best_j = math.inf, -1, -1
        for e in range(h):
            rel = hp - hp[e]
            dist = (edges[e, 0] * rel[:, 1] - edges[e, 1] * rel[:, 0]) / length[e]
            j = int(np.argmax(dist))
            if dist[j] < best:
                best, best_e, best_j = float(dist[j]), e, j
    else:
        # Rotating calipers: the antipodal vertex only moves forward with the edge.
        best, best_e, best_j = math.inf, -1, -1
        j = 1

        def dist_to(e: int, k: int) -> float:
            rel = hp[k] - hp[e]
            return float((edges[e, 0] * rel[1] - edges[e, 1] * rel[0]) / length[e])

        for e in range(h):
            while dist_to(e, (j + 1) % h) >= dist_to(e, j) and (j + 1) % h != e:
                j = (j + 1) % h
            dj = dist_to(e, j)
            if dj < best:
                best, best_e, best_j = dj, e, j
    e0, e1 = v[best_e], v[nxt[best_e]]
    direction = q[e1] - q[e0]
    normal = np.array([-direction[1], direction[0]]) / np.linalg.norm(direction)
    # The pair lies on the "lower" line (deviation 0 along the inward normal).
    ref = Reference(np.array([e0, e1, v[best_j]]), np.array([-1.0, -1.0, 1.0]))
    fit = _finish(points, centroid, scale, q, normal, ref, tol, h, algorithm)
    # Every hull edge was tried, so the zone is global whatever the local bound says.
    return dataclasses.replace(
        fit, notes=tuple(n for n in fit.notes if "prove it global" not in n))


def _zone_compiled(points: np.ndarray):
    """The exchange's zone on the compiled kernel, or None to let numpy decide."""
    from . import _minzone_flat_kernels

    n, d = points.shape
    # numpy's frame and start normal (the sign of the least axis sets the exchange's
    # pivots, so the same start gives the contacts in numpy's order too).
    centroid, scale, q = centre_and_scale(points)
    s, vt = fast_axes(q)
    if s[d - 1] <= 1e-6 * s[0]:
        return None  # numpy's frame switches to a QR there
    status, normal, idx, sgn, z, info, iters = _minzone_flat_kernels.flat_zone(
        np.ascontiguousarray(q), np.ascontiguousarray(vt[d - 1]),
        rounding_tol(float(np.abs(q).max())))
    if status:
        return None
    width, mid, cond = info.tolist()
    dev = scale * (z - mid)
    contacts = tuple(_CONTACT(index=int(i), role="upper" if sg > 0 else "lower",
                              deviation=float(dev[i]))
                     for i, sg in zip(idx.tolist(), sgn.tolist(), strict=True))
    return _build(points, centroid, scale, normal, width, mid, dev, contacts, [], cond,
                  iters, True, "exchange")


def line_minimum_zone(points: np.ndarray, *, algorithm: str = "exchange") -> LineFit:
    """Minimum-zone (Chebyshev) straightness of 2-D points, orthogonal distances."""
    algorithm = check_option(algorithm, name="algorithm", choices=LINE_ALGORITHMS)
    if algorithm == "exchange" and points.shape[0] <= SMALL:
        return tiered_zone(_zone_compiled, _line_numpy, points, kernels=_KERNELS,
                           cold=COLD_FLAT)
    return _line_numpy(points, algorithm)


def _line_numpy(points: np.ndarray, algorithm: str = "exchange") -> LineFit:
    if algorithm in ("hull", "rotating_calipers"):
        return _caliper_zone(points, algorithm)
    try:
        fit = _zone(points, algorithm)
    except DegenerateGeometryError:
        if algorithm == "lp":
            raise
        # No alternating reference in the least-squares frame (points that share an
        # abscissa there, such as [a, -2a, a]); the hull's edges always settle it.
        return _caliper_zone(points, "rotating_calipers")
    if not fit.certified or any("prove it global" in note for note in fit.notes):
        # The exhaustive hull search settles what the exchange could not (a
        # non-alternating stop on tied data) or the bound could not prove.
        return _caliper_zone(points, "rotating_calipers")
    return fit


def plane_minimum_zone(points: np.ndarray, *, algorithm: str = "exchange") -> PlaneFit:
    """Minimum-zone (Chebyshev) flatness of 3-D points, orthogonal distances."""
    algorithm = check_option(algorithm, name="algorithm", choices=PLANE_ALGORITHMS)
    if algorithm == "exchange" and points.shape[0] <= SMALL:
        return tiered_zone(_zone_compiled, _plane_numpy, points, kernels=_KERNELS,
                           cold=COLD_FLAT)
    return _plane_numpy(points, algorithm)


def _plane_numpy(points: np.ndarray, algorithm: str = "exchange") -> PlaneFit:
    try:
        fit = _zone(points, algorithm)
    except DegenerateGeometryError as exc:
        if algorithm == "lp":
            raise
        from scipy.spatial import QhullError

        try:
            return _hull_zone_3d(points, algorithm)
        except QhullError:  # no solid hull either: the first diagnosis stands
            raise exc from None
    if algorithm != "lp" and (not fit.certified
                              or any("prove it global" in note for note in fit.notes)):
        # A thick point set, or an exchange that stopped without alternation: settle
        # it by enumerating the hull's candidate zones.
        return _hull_zone_3d(points, algorithm)
    return fit


def _hull_zone_3d(points: np.ndarray, algorithm: str) -> PlaneFit:
    """The exact minimum width over the hull's facet-vertex and antipodal edge-edge zones.

    The narrowest slab has one plane through a hull facet, or both planes through hull
    edges whose directions span them (Houle and Toussaint). An edge supports the
    directions between the normals of its two facets, so an edge-edge candidate counts
    only when its normal lies in the first edge's cone and its opposite in the second's:
    that test is cheap, and only the candidates passing it are projected.
    """
    from scipy.spatial import ConvexHull

    centroid, scale, q = centre_and_scale(points)
    tol = rounding_tol(float(np.abs(q).max()))
    hull = ConvexHull(q)
    tri, nbr, fn = hull.simplices, hull.neighbors, hull.equations[:, :3]
    # Each edge once: the edge opposite vertex k of facet i, with its other facet.
    rows, ks = np.nonzero(nbr > np.arange(tri.shape[0])[:, None])
    ends = np.stack([tri[rows, (ks + 1) % 3], tri[rows, (ks + 2) % 3]], axis=1)
    fa, fb = fn[rows], fn[nbr[rows, ks]]
    d = q[ends[:, 1]] - q[ends[:, 0]]
    cone = np.cross(fa, fb)
    verts = q[hull.vertices]
    cands = [fn]
    m = d.shape[0]
    for s in range(0, m, 256):
        nn = np.cross(d[s:s + 256, None, :], d[None, :, :])  # (b, m, 3)
        ca, cb, cc = fa[s:s + 256, None, :], fb[s:s + 256, None, :], cone[s:s + 256, None, :]
        # Orient each normal into the first edge's cone, then test the second edge.
        into = (np.einsum("ijk,ijk->ij", np.cross(ca, nn), cc) >= 0) & (
            np.einsum("ijk,ijk->ij", np.cross(nn, cb), cc) >= 0)
        back = (np.einsum("ijk,ijk->ij", np.cross(ca, -nn), cc) >= 0) & (
            np.einsum("ijk,ijk->ij", np.cross(-nn, cb), cc) >= 0)
        nn = np.where(into[..., None], nn, -nn)
        ok = into | back
        m2 = -nn
        ok &= (np.einsum("ijk,jk->ij", np.cross(fa[None, :, :], m2), cone) >= 0) & (
            np.einsum("ijk,jk->ij", np.cross(m2, fb[None, :, :]), cone) >= 0)
        cands.append(nn[ok])
    normals = np.vstack(cands)
    length = np.linalg.norm(normals, axis=1)
    normals = normals[length > 1e-12] / length[length > 1e-12, None]
    best, best_n = math.inf, None
    for i in range(0, normals.shape[0], 4096):
        proj = verts @ normals[i:i + 4096].T
        width = proj.max(axis=0) - proj.min(axis=0)
        k = int(np.argmin(width))
        if width[k] < best:
            best, best_n = float(width[k]), normals[i + k]
    basis, local = _to_frame(q, best_n)
    z = local[:, -1]
    top = spread_subset(np.flatnonzero(z >= z.max() - 4 * tol))
    bot = spread_subset(np.flatnonzero(z <= z.min() + 4 * tol))
    ref = Reference(np.concatenate([top, bot]),
                    np.concatenate([np.ones(top.size), -np.ones(bot.size)]))
    fit = _finish(points, centroid, scale, q, best_n, ref, tol, 0, algorithm,
                  frame=(basis, local))
    notes = tuple(n for n in fit.notes if "prove it global" not in n)
    return dataclasses.replace(
        fit, notes=notes,
        algorithm=fit.algorithm + "; global by enumerating the hull's facet-vertex and "
                                  "antipodal edge-edge zones")

