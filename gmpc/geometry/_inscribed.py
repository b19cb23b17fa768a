"""Maximum inscribed circle: the largest empty circle centred in the region the profile bounds.

Definition. The region the profile bounds is the convex hull of its points (a gap in
the profile is closed by the chord across it). The maximum inscribed circle is the
largest circle centred in that region with no point strictly inside. It exists when
the profile encloses the centre of the circle through it, that is when the algebraic
(Kasa) centre of the points lies in their hull; an arc under 180 degrees does not, and
gets a DegenerateGeometryError.

Algorithm. The clearance G(c) = min_i |p_i - c| is maximised over the hull exactly
for a working set W of points, by enumerating its candidates: the circumcentres of
W's Delaunay triangles that lie in the hull (the nearest-point Voronoi vertices), and
the best point on each hull edge long enough to matter (a walk through W's Voronoi
cells along the edge). Since G <= G_W everywhere, the best candidate c is the global
maximum of G as soon as no point lies inside its circle; otherwise the points inside
join W and the step repeats. W starts from the points nearest the algebraic centre
and a spread sample, so it stays small on any profile that goes round.
"""

from __future__ import annotations

import functools
import itertools
import math

import numpy as np

from ..errors import DegenerateGeometryError
from ._circle_common import Plane, circle_result, dist, kasa_start
from ._minzone_core import origin_in_hull
from ._numerics import arc_coverage_about
from ._results import CircleFit

__all__ = ["circle_maximum_inscribed"]

def _best_on_segment(w: np.ndarray, pa: np.ndarray, pb: np.ndarray):
    """The point of the segment pa-pb farthest from its nearest point of w, and that distance.

    The walk visits the nearest-point Voronoi cells the segment crosses; the clearance
    along it is largest at a cell boundary or an end.
    """
    e = pb - pa
    rel = w - pa
    base = np.einsum("ij,ij->i", rel, rel)
    proj = rel @ e
    site = int(np.argmin(base))
    t = 0.0
    best_x, best = pa, float(math.sqrt(base[site]))
    for _ in range(w.shape[0]):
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
        d = float(np.linalg.norm(x - w[site]))
        if d > best:
            best, best_x = d, x
        site = j
    d_end = float(np.sqrt(np.min(np.einsum("ij,ij->i", w - pb, w - pb))))
    if d_end > best:
        best, best_x = d_end, pb
    return best_x, best

def _hull_candidates(q: np.ndarray, s: np.ndarray, k: int = 1024) -> np.ndarray:
    """Indices of the points that may be hull vertices (a superset), in O(n log k).

    The farthest point from s in each of k angular sectors is a point of the set; the
    star-shaped polygon through them, in angular order, lies inside the hull, and a
    point inside that polygon cannot be a hull vertex.
    """
    d = q - s
    theta = np.arctan2(d[:, 1], d[:, 0])
    r = np.hypot(d[:, 0], d[:, 1])
    sector = np.minimum(((theta + math.pi) * (k / (2 * math.pi))).astype(np.intp), k - 1)
    best = np.full(k, -1.0)
    np.maximum.at(best, sector, r)
    filled = np.flatnonzero(best >= 0)
    # The polygon lies in the hull only if s does: require every gap between filled
    # sectors to be well under a half-turn.
    gaps = np.diff(np.concatenate([filled, [filled[0] + k]])) if filled.size else [k]
    if filled.size < 3 or max(gaps) >= k // 2 - 2:
        return np.arange(q.shape[0])
    # One vertex per filled sector: the point that reached the sector's maximum.
    is_top = r >= best[sector]
    top = np.full(k, -1)
    top[sector[is_top]] = np.flatnonzero(is_top)
    vert = top[filled]
    vt = theta[vert]
    order = np.argsort(vt)
    vert, vt = vert[order], vt[order]
    # The polygon edge that spans each point's angle, and the point's side of it.
    pos = np.searchsorted(vt, theta) % vert.size
    a, b = vert[pos - 1], vert[pos]
    ea, eb = d[a], d[b]
    side = (eb[:, 0] - ea[:, 0]) * (d[:, 1] - ea[:, 1]) - (eb[:, 1] - ea[:, 1]) * (
        d[:, 0] - ea[:, 0])
    span = (ea[:, 0] * eb[:, 1] - ea[:, 1] * eb[:, 0])
    # Counter-clockwise edge seen from s: inside means strictly left of it.
    scale = np.hypot(eb[:, 0] - ea[:, 0], eb[:, 1] - ea[:, 1]) * np.maximum(r, 1e-300)
    inside = (span > 0) & (side > 1e-9 * scale)
    keep = ~inside
    keep[vert] = True
    return np.flatnonzero(keep)


def _monotone_chain(q: np.ndarray) -> np.ndarray:
    """Indices of the convex hull's vertices, counter-clockwise (Andrew's algorithm)."""
    order = np.lexsort((q[:, 1], q[:, 0])).tolist()
    pts = q.tolist()

    def half(seq):
        out: list[int] = []
        for i in seq:
            while len(out) >= 2:
                o, a = pts[out[-2]], pts[out[-1]]
                b = pts[i]
                if (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]) > 0:
                    break
                out.pop()
            out.append(i)
        return out

    lower, upper = half(order), half(order[::-1])
    return np.array(lower[:-1] + upper[:-1], dtype=np.intp)


class _Hull:
    """The convex hull of the points: its half-planes and its edges."""

    def __init__(self, q: np.ndarray, start: np.ndarray):
        from scipy.spatial import ConvexHull, QhullError

        if q.shape[0] <= 256:
            # Qhull's fixed cost dominates small sets; the monotone chain does not.
            self.vertices = _monotone_chain(q)
        else:
            cand = _hull_candidates(q, start) if q.shape[0] > 2048 else np.arange(q.shape[0])
            try:
                self.vertices = cand[ConvexHull(q[cand]).vertices]  # counter-clockwise
            except QhullError as exc:
                raise DegenerateGeometryError(
                    "the convex hull of the points could not be built "
                    f"({exc.args[0][:60]}...)."
                ) from None
        v = q[self.vertices]
        edge = np.roll(v, -1, axis=0) - v
        self.a = np.column_stack([edge[:, 1], -edge[:, 0]])
        self.a /= np.maximum(np.hypot(self.a[:, 0], self.a[:, 1]), 1e-300)[:, None]
        self.b = np.einsum("ij,ij->i", self.a, v)
        self.slack = 1e-12 * max(1.0, float(np.abs(self.b).max()))

    def contains(self, x: np.ndarray) -> np.ndarray:
        return np.all(x @ self.a.T <= self.b + self.slack, axis=1)


@functools.lru_cache(maxsize=32)
def _triples(m: int) -> np.ndarray:
    return np.array(list(itertools.combinations(range(m), 3)), dtype=np.intp)


def _candidates(q: np.ndarray, w_idx: np.ndarray, hull: _Hull, floor: float):
    """(centres, clearances to W) of every local maximum of G_W in the hull."""
    from scipy.spatial import Delaunay, QhullError

    w = q[w_idx]
    centres, values = [], []
    if 3 <= w_idx.size <= 16:
        # Few points: every circumcentre of three is a candidate (the Voronoi vertices
        # are among them), cheaper than a Delaunay triangulation.
        tri = _triples(int(w_idx.size))
    elif w_idx.size > 16:
        try:
            tri = Delaunay(w).simplices
        except QhullError:
            tri = np.empty((0, 3), dtype=int)
    else:
        tri = np.empty((0, 3), dtype=int)
    if tri.shape[0]:
        a, b, c = w[tri[:, 0]], w[tri[:, 1]], w[tri[:, 2]]
        ba, ca = b - a, c - a
        den = 2.0 * (ba[:, 0] * ca[:, 1] - ba[:, 1] * ca[:, 0])
        ok = np.abs(den) > 1e-14
        bb, cc = np.einsum("ij,ij->i", ba, ba), np.einsum("ij,ij->i", ca, ca)
        with np.errstate(divide="ignore", invalid="ignore"):
            cen = a + np.column_stack([(ca[:, 1] * bb - ba[:, 1] * cc) / den,
                                       (ba[:, 0] * cc - ca[:, 0] * bb) / den])
        cen = cen[ok]
        cen = cen[hull.contains(cen)]
        if cen.shape[0]:
            d = w[None, :, :] - cen[:, None, :] if cen.shape[0] * w.shape[0] < 4e6 else None
            if d is not None:
                val = np.sqrt(np.einsum("ijk,ijk->ij", d, d).min(axis=1))
            else:
                from scipy.spatial import cKDTree

                val = cKDTree(w).query(cen)[0]
            centres.append(cen)
            values.append(val)
    best = max([float(v.max()) for v in values], default=floor)
    hv = hull.vertices
    nxt = np.roll(hv, -1)
    length = np.linalg.norm(q[nxt] - q[hv], axis=1)
    # On an edge whose ends are data points, the clearance is at most half its length.
    for k in np.flatnonzero(length > 2.0 * best):
        x, val = _best_on_segment(w, q[hv[k]], q[nxt[k]])
        centres.append(x[None, :])
        values.append(np.array([val]))
    if not centres:
        return np.empty((0, 2)), np.empty(0)
    return np.vstack(centres), np.concatenate(values)

def _refined_centre(q: np.ndarray, c: np.ndarray, tol: float) -> np.ndarray:
    """The circumcentre of three well-spread contacts, when they surround c.

    On noise-free circles every point is a contact to rounding and the Delaunay
    triangle that won may be a sliver, whose circumcentre loses digits; three contacts
    about 120 degrees apart fix the same centre to the float64 limit.
    """
    d = dist(q, c)
    near = np.flatnonzero(d <= d.min() + 1e3 * tol)
    if near.size < 4:
        return c
    ang = np.arctan2(q[near, 1] - c[1], q[near, 0] - c[0])
    pick = []
    for target in (0.0, 2.0 * math.pi / 3, 4.0 * math.pi / 3):
        gap = np.abs(np.angle(np.exp(1j * (ang - ang[0] - target))))
        pick.append(int(near[np.argmin(gap)]))
    a, b, e = q[pick[0]], q[pick[1]], q[pick[2]]
    m = 2.0 * np.array([b - a, e - a])
    if abs(np.linalg.det(m)) <= 1e-12 * float(np.abs(m).max()) ** 2:
        return c
    new = a + np.linalg.solve(m, np.array([(b - a) @ (b - a), (e - a) @ (e - a)]))
    dn = dist(q, new)
    return new if dn.min() >= d.min() - 4 * tol else c

def circle_maximum_inscribed(points: np.ndarray) -> CircleFit:
    """The largest circle with no point inside, centred in the region the profile bounds."""
    plane = Plane(points)
    q, tol = plane.q, plane.tol
    n = q.shape[0]
    start = kasa_start(q)
    hull = _Hull(q, start)
    if not hull.contains(start[None, :])[0]:
        d = q - start
        cover = math.degrees(arc_coverage_about(d[:, 0], d[:, 1], 0.0, 0.0))
        raise DegenerateGeometryError(
            f"the points do not bound an inscribed circle: they cover {cover:.1f} degrees "
            "of the circle through them, which leaves its centre outside the region they "
            "bound (an arc needs more than 180 degrees)."
        )
    r0 = dist(q, start)
    if n <= 128:
        w_idx = np.arange(n)
    else:
        w_idx = np.unique(np.concatenate([
            np.argpartition(r0, 32)[:32], np.linspace(0, n - 1, 64).astype(int),
            hull.vertices[np.linspace(0, hull.vertices.size - 1, 16).astype(int)]]))
    passes = 0
    for _ in range(99):
        passes += 1
        cen, val = _candidates(q, w_idx, hull, 0.0)
        if not val.size:
            raise DegenerateGeometryError(
                "the points do not bound an inscribed circle: no empty circle is centred "
                "in the region they bound."
            )
        k = int(np.argmax(val))
        centre, rho_w = cen[k], float(val[k])
        d = dist(q, centre)
        inside = np.flatnonzero(d < rho_w - tol)
        if not inside.size:
            break
        if inside.size > 32:
            inside = inside[np.argpartition(d[inside], 32)[:32]]
        w_idx = np.union1d(w_idx, inside)
    else:  # pragma: no cover - each pass adds points, so W reaches all of them
        raise DegenerateGeometryError("the inscribed circle search did not settle.")
    if hull.contains(centre[None, :])[0]:
        centre = _refined_centre(q, centre, tol)
    d = dist(q, centre)
    rho = float(d.min())
    contacts = np.flatnonzero(d <= rho + 4 * tol)
    notes = []
    certified = True
    close = cen[(val >= rho_w - 8 * tol)]
    far = np.linalg.norm(close - centre, axis=1) > 1e3 * tol
    if far.any():
        certified = False
        notes.append("the maximum inscribed circle is not unique: "
                     f"{int(far.sum()) + 1} centres give the same radius to rounding")
    u = (q[contacts] - centre) / np.maximum(d[contacts], 1e-300)[:, None]
    if not origin_in_hull(u, tol=1e-9):
        notes.append("the circle is centred on the boundary of the region the points "
                     "bound (the chord across a gap in the profile): it is the largest "
                     "one centred in that region")
    return circle_result(plane, centre, [(int(i), "inner") for i in contacts],
                         method="maximum_inscribed", kind="mic",
                         algorithm="largest empty circle in the hull, on a working set "
                                   "checked against all points", iterations=passes,
                         certified=certified, notes=notes, dist=d)
