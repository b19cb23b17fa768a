"""Maximum inscribed circle: the largest empty circle centred in the region the profile bounds.

Definition. The region the profile bounds is the convex hull of its points (a gap in
the profile is closed by the chord across it). The maximum inscribed circle is the
largest circle centred in that region with no point strictly inside. It exists when
the profile encloses the centre of the circle through it, that is when the algebraic
(Kasa) centre of the points lies in their hull; an arc under 180 degrees does not, and
gets a DegenerateGeometryError.

Algorithm. The clearance G(c) = min_i |p_i - c| is maximised exactly for a working set
W of points, by enumerating its candidates, and checked against all points: since
G <= G_W everywhere, the best candidate c is the global maximum of G as soon as no point
lies inside its circle; otherwise the points inside join W and the step repeats. W
starts from the points nearest the algebraic centre and a spread sample, so it stays
small on any profile that goes round. Two routes differ in the region searched:

* Hull-free (tried first). Every point lies in the disc D about the algebraic centre
  whose radius is the largest distance from it, so the hull does too. The candidates
  are W's Voronoi vertices in D (Delaunay circumcentres, or all triples up to 16
  points), and G_W on the rim of D is bounded on arcs. When the best candidate's
  contacts surround it (so it lies in the hull) and the rim bound stays below its
  radius, it is the global optimum, found without building the hull.
* Over the hull (partial arcs, a centre on the chord of a gap, ties). The candidates
  are W's Voronoi vertices that lie in the hull and the best point on each hull edge
  long enough to matter (a walk through W's Voronoi cells along the edge).
"""

from __future__ import annotations

import functools
import itertools
import math

import numpy as np

from ..errors import DegenerateGeometryError
from ._circle_common import Plane, circle_result, dist, kasa_start
from ._minzone_core import origin_in_hull
from ._numerics import COMPILED_FROM, arc_coverage_about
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
    point inside that polygon cannot be a hull vertex. Compiled above COMPILED_FROM
    points (`_inscribed_kernels.star_filter`, the same rule in two passes).
    """
    if q.shape[0] > COMPILED_FROM and q.flags.c_contiguous:
        from . import _inscribed_kernels

        keep, applied = _inscribed_kernels.star_filter(q, float(s[0]), float(s[1]), k)
        return np.flatnonzero(keep) if applied else np.arange(q.shape[0])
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

def _refined_centre(q: np.ndarray, c: np.ndarray, tol: float,
                    band: float | None = None) -> np.ndarray:
    """The circumcentre of three well-spread contacts, when they surround c.

    On noise-free circles every point is a contact to rounding and the Delaunay
    triangle that won may be a sliver, whose circumcentre loses digits; three contacts
    about 120 degrees apart fix the same centre to the float64 limit.
    """
    d = dist(q, c)
    near = np.flatnonzero(d <= d.min() + (1e3 * tol if band is None else band))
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

def _surrounds(pts: np.ndarray, c: np.ndarray) -> bool:
    """Whether c lies strictly inside the convex hull of pts: every angular gap < pi."""
    if pts.shape[0] < 3:
        return False
    ang = np.sort(np.arctan2(pts[:, 1] - c[1], pts[:, 0] - c[0]))
    gaps = np.diff(ang, append=ang[0] + 2.0 * math.pi)
    return float(gaps.max()) < math.pi - 1e-9


def _near(x: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Distance from each row of x to its nearest row of w (a small dense pass)."""
    dx = x[:, 0, None] - w[None, :, 0]
    dy = x[:, 1, None] - w[None, :, 1]
    return np.sqrt((dx * dx + dy * dy).min(axis=1))


def _disc_candidates(w: np.ndarray, c0: np.ndarray, rho: float):
    """(centres, G_W there) of W's Voronoi vertices in the disc |x - c0| <= rho.

    Up to 16 points every circumcentre of three is tried (the Voronoi vertices are among
    them); above, the Delaunay triangles give the vertices. G_W is evaluated at each, not
    taken as the circumradius: a sliver's circumcentre loses digits.
    """
    m = w.shape[0]
    if m <= 16:
        tri = _triples(m)
    else:
        from scipy.spatial import Delaunay, QhullError

        try:
            tri = Delaunay(w).simplices
        except QhullError:
            return None
    a = w[tri[:, 0]]
    ba, ca = w[tri[:, 1]] - a, w[tri[:, 2]] - a
    bx, by, cx, cy = ba[:, 0], ba[:, 1], ca[:, 0], ca[:, 1]
    den = 2.0 * (bx * cy - by * cx)
    bb, cc = bx * bx + by * by, cx * cx + cy * cy
    with np.errstate(divide="ignore", invalid="ignore"):
        ox = (cy * bb - by * cc) / den
        oy = (bx * cc - cx * bb) / den
    ex, ey = a[:, 0] + ox - c0[0], a[:, 1] + oy - c0[1]
    keep = np.flatnonzero((np.abs(den) > 1e-14) & (ex * ex + ey * ey <= rho * rho))
    cen = np.column_stack([ex[keep] + c0[0], ey[keep] + c0[1]])
    return cen, _near(cen, w)


def _rim_arcs(k: int = 64) -> tuple[np.ndarray, float]:
    return (np.arange(k) + 0.5) * (2.0 * math.pi / k), math.pi / k


def _rim_open(w: np.ndarray, c0: np.ndarray, rho: float, level: float) -> bool:
    """Whether G_W reaches `level` at an arc midpoint of the rim |x - c0| = rho.

    Then no split of the arcs can bound the rim below it: the disc route cannot work
    (a wide gap in the profile), and the hull route is taken at once.
    """
    mid, _ = _rim_arcs()
    return bool((_near(c0 + rho * np.column_stack([np.cos(mid), np.sin(mid)]), w)
                 >= level).any())


def _rim_bounded(w: np.ndarray, c0: np.ndarray, rho: float, level: float) -> bool:
    """Whether G_W < level on the whole circle |x - c0| = rho, shown on arcs.

    G_W is 1-Lipschitz, so on an arc it is at most its value at the arc's midpoint
    plus the chord from that midpoint to an end; arcs whose bound fails are split.
    """
    mid, half = _rim_arcs()
    for _ in range(4):
        near = _near(c0 + rho * np.column_stack([np.cos(mid), np.sin(mid)]), w)
        if (near >= level).any():
            return False
        fail = near + 2.0 * rho * math.sin(0.5 * half) >= level
        if not fail.any():
            return True
        half /= 4.0
        mid = (mid[fail][:, None] + half * np.array([-3.0, -1.0, 1.0, 3.0])).ravel()
    return False


def _mic_interior(q: np.ndarray, tol: float, start: np.ndarray):
    """The MIC when it is centred inside the hull, proven without building the hull.

    Every point lies in the disc D about the start whose radius is the largest distance
    from it, so hull(P) is in D and max over hull(P) of G <= max over D of G_W for any
    subset W. The largest of W's Voronoi vertices in D, when no point lies inside its
    circle, its contacts surround it (so it is in the hull) and G_W stays below its
    radius on the rim of D, is therefore the global MIC. Returns None where any of this
    fails (a partial arc, a centre on the chord of a gap, a tie): the hull route decides.
    """
    n = q.shape[0]
    r0 = dist(q, start)
    rho = float(r0.max())
    if n <= 128:
        w_idx = np.arange(n)
    else:
        w_idx = np.unique(np.concatenate([np.argpartition(r0, 32)[:32],
                                          np.linspace(0, n - 1, 64).astype(np.intp)]))
    passes, settled = 0, False
    while not settled and passes < 40:
        passes += 1
        w = q[w_idx]
        found = _disc_candidates(w, start, rho)
        if found is None or not found[1].size:
            return None
        cen, val = found
        k = int(np.argmax(val))
        centre, rho_w = cen[k], float(val[k])
        # Near-cocircular W (a noise-free circle): three spread contacts fix the centre
        # to the float64 limit where the winning sliver's circumcentre is off by 1e-9.
        better = _refined_centre(w, centre, tol, band=max(1e3 * tol, 1e-6 * rho_w))
        if better is not centre:
            rho_b = float(_near(better[None, :], w)[0])
            if rho_b >= rho_w:
                centre, rho_w = better, rho_b
        if passes == 1 and _rim_open(w, start, rho, rho_w):
            return None
        d = dist(q, centre)
        inside = np.flatnonzero(d < rho_w - tol)
        settled = not inside.size
        if settled:
            continue
        if inside.size > 32:
            inside = inside[np.argpartition(d[inside], 32)[:32]]
        grown = np.union1d(w_idx, inside)
        if grown.size == w_idx.size:  # a W point inside: the triangulation is off
            return None
        w_idx = grown
    if not settled:
        return None
    close = cen[val >= rho_w - 8 * tol]
    if (np.linalg.norm(close - centre, axis=1) > 1e3 * tol).any():
        return None
    if not _rim_bounded(w, start, rho, rho_w - 8 * tol):
        return None
    refined = _refined_centre(q, centre, tol)
    for c in (refined, centre) if refined is not centre else (centre,):
        dc = d if c is centre else dist(q, c)
        contacts = np.flatnonzero(dc <= float(dc.min()) + 4 * tol)
        # Surrounded by its contacts, c lies in the hull; surrounding the start too, the
        # profile encloses the centre as the definition asks (the hull route agrees).
        if _surrounds(q[contacts], c) and _surrounds(q[contacts], start):
            return c, dc, contacts, passes
    return None


def _mic_in_hull(q: np.ndarray, tol: float, start: np.ndarray):
    """The MIC over the convex hull, built exactly: partial arcs and centres on a chord."""
    n = q.shape[0]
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
    return centre, d, contacts, passes, certified, notes


_MAX_TIES = 16


def _defining_contacts(q: np.ndarray, c: np.ndarray, contacts: np.ndarray):
    """Three contacts that surround the centre when many tie (a noise-free circle).

    Every point of a noise-free circle touches the MIC to rounding; listing them all
    would cost one Contact per point (seconds at 1e6) and say nothing more than three
    that surround the centre, which already prove the circle is the largest there.
    Returns (contacts, note); the contacts unchanged, and no note, otherwise.
    """
    if contacts.size <= _MAX_TIES:
        return contacts, ""
    ang = np.arctan2(q[contacts, 1] - c[1], q[contacts, 0] - c[0])
    order = np.argsort(ang)
    gaps = np.diff(ang[order], append=ang[order[0]] + 2.0 * math.pi)
    # Start after the largest angular gap, so an arc runs from one end to the other.
    seq = contacts[np.roll(order, -(int(np.argmax(gaps)) + 1))]
    m = seq.size - 1
    for picks in ((0, m // 3, (2 * m) // 3), (0, m // 2, m)):
        chosen = seq[list(picks)]
        if _surrounds(q[chosen], c):
            return chosen, (f"{contacts.size} points touch the circle to rounding; the "
                            "contacts listed are three of them that surround its centre")
    return contacts, ""


def circle_maximum_inscribed(points: np.ndarray) -> CircleFit:
    """The largest circle with no point inside, centred in the region the profile bounds."""
    plane = Plane(points)
    q, tol = plane.q, plane.tol
    start = kasa_start(q)
    found = _mic_interior(q, tol, start)
    if found is not None:
        (centre, d, contacts, passes), certified, notes = found, True, []
        algorithm = ("largest empty circle in a disc holding the points, on a working set "
                     "checked against all points")
    else:
        centre, d, contacts, passes, certified, notes = _mic_in_hull(q, tol, start)
        algorithm = ("largest empty circle in the hull, on a working set checked against "
                     "all points")
    contacts, tie_note = _defining_contacts(q, centre, contacts)
    if tie_note:
        notes = [*notes, tie_note]
    return circle_result(plane, centre, [(int(i), "inner") for i in contacts],
                         method="maximum_inscribed", kind="mic", algorithm=algorithm,
                         iterations=passes, certified=certified, notes=notes, dist=d)
