"""Data with known Chebyshev optima, and brute-force references for small sets.

The brute-force functions enumerate every candidate zone the theory allows and take the
best, independently of the library's algorithms:

* straightness: the narrowest zone has one line through two points (a hull edge);
* flatness: one plane through three points (facet-vertex), or both planes parallel to
  two point-pair directions (edge-edge);
* minimum-zone roundness: a centre equidistant from two pairs of points, or the
  circumcentre of three points;
* minimum circumscribed circle or sphere: the centre of the smallest ball through 2, 3
  (or 4) points that contains every point;
* maximum inscribed circle: a circumcentre of three points inside the hull with no point
  strictly inside the circle (brute_mic), or also a point of a hull edge where it crosses
  the bisector of two points or an end of the edge (brute_mic_closed).
"""

from __future__ import annotations

import itertools

import numpy as np

from .._support import DATASETS, load_csv


def rotation2(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s], [s, c]])


def rotation3(rng: np.random.Generator) -> np.ndarray:
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q *= np.sign(np.diag(r))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    return q


def rel(a: float, b: float) -> float:
    return abs(a - b) / max(abs(a), abs(b))


# --- brute-force references ---------------------------------------------------------

def brute_straightness(p: np.ndarray) -> float:
    best = np.inf
    for i, j in itertools.combinations(range(p.shape[0]), 2):
        d = p[j] - p[i]
        nrm = np.array([-d[1], d[0]]) / np.hypot(*d)
        z = p @ nrm
        best = min(best, z.max() - z.min())
    return float(best)


def brute_flatness(p: np.ndarray) -> float:
    n = p.shape[0]
    normals = []
    for i, j, k in itertools.combinations(range(n), 3):
        normals.append(np.cross(p[j] - p[i], p[k] - p[i]))
    pairs = list(itertools.combinations(range(n), 2))
    dirs = np.array([p[j] - p[i] for i, j in pairs])
    a, b = np.triu_indices(len(pairs), 1)
    normals = np.vstack([np.array(normals), np.cross(dirs[a], dirs[b])])
    norm = np.linalg.norm(normals, axis=1)
    normals = normals[norm > 1e-12] / norm[norm > 1e-12, None]
    z = p @ normals.T
    return float((z.max(axis=0) - z.min(axis=0)).min())


def _circumcentres(p: np.ndarray, triples: np.ndarray) -> np.ndarray:
    a, b, c = p[triples[:, 0]], p[triples[:, 1]], p[triples[:, 2]]
    ba, ca = b - a, c - a
    den = 2 * (ba[:, 0] * ca[:, 1] - ba[:, 1] * ca[:, 0])
    bb, cc = (ba ** 2).sum(1), (ca ** 2).sum(1)
    ok = np.abs(den) > 1e-12
    ux = (ca[:, 1] * bb - ba[:, 1] * cc) / np.where(ok, den, 1)
    uy = (ba[:, 0] * cc - ca[:, 0] * bb) / np.where(ok, den, 1)
    return (a + np.column_stack([ux, uy]))[ok]


def _radii(p: np.ndarray, centres: np.ndarray) -> np.ndarray:
    return np.linalg.norm(p[None, :, :] - centres[:, None, :], axis=2)


def brute_roundness(p: np.ndarray) -> float:
    n = p.shape[0]
    triples = np.array(list(itertools.combinations(range(n), 3)))
    centres = [_circumcentres(p, triples)]
    pairs = np.array(list(itertools.combinations(range(n), 2)))
    a, b = np.triu_indices(pairs.shape[0], 1)
    pa, pb = pairs[a], pairs[b]
    disjoint = np.all(pa[:, :, None] != pb[:, None, :], axis=(1, 2))
    pa, pb = pa[disjoint], pb[disjoint]
    m = 2 * np.stack([p[pa[:, 1]] - p[pa[:, 0]], p[pb[:, 1]] - p[pb[:, 0]]], axis=1)
    rhs = np.stack([(p[pa[:, 1]] ** 2).sum(1) - (p[pa[:, 0]] ** 2).sum(1),
                    (p[pb[:, 1]] ** 2).sum(1) - (p[pb[:, 0]] ** 2).sum(1)], axis=1)
    det = m[:, 0, 0] * m[:, 1, 1] - m[:, 0, 1] * m[:, 1, 0]
    ok = np.abs(det) > 1e-12
    centres.append(np.linalg.solve(m[ok], rhs[ok][:, :, None])[:, :, 0])
    c = np.vstack(centres)
    best = np.inf
    for i in range(0, c.shape[0], 4096):
        r = _radii(p, c[i:i + 4096])
        best = min(best, float((r.max(1) - r.min(1)).min()))
    return best


def brute_mcc(p: np.ndarray) -> float:
    n, d = p.shape
    cands = []
    for i, j in itertools.combinations(range(n), 2):
        cands.append(0.5 * (p[i] + p[j]))
    for k in range(3, d + 2):
        for sub in itertools.combinations(range(n), k):
            q = p[list(sub)]
            a = q[1:] - q[0]
            try:
                lam = np.linalg.solve(2 * a @ a.T, (a ** 2).sum(1))
            except np.linalg.LinAlgError:
                continue
            cands.append(q[0] + lam @ a)
    return float(_radii(p, np.array(cands)).max(axis=1).min())


def brute_mic(p: np.ndarray) -> float:
    from scipy.spatial import Delaunay

    triples = np.array(list(itertools.combinations(range(p.shape[0]), 3)))
    c = _circumcentres(p, triples)
    inside = Delaunay(p).find_simplex(c) >= 0  # in the convex hull
    r = _radii(p, c[inside])
    return float(r.min(axis=1).max())


def brute_mic_closed(pts):
    """The best interior centre (as brute_mic) or centre on a hull edge, by enumeration.

    Along an edge the clearance is largest at an end or where the edge crosses the
    bisector of two points; every such crossing is tried.
    """
    from scipy.spatial import ConvexHull, Delaunay

    triples = np.array(list(itertools.combinations(range(pts.shape[0]), 3)))
    c = _circumcentres(pts, triples)
    c = c[Delaunay(pts).find_simplex(c) >= 0]  # those in the convex hull
    best = float(_radii(pts, c).min(axis=1).max()) if c.shape[0] else 0.0
    v = pts[ConvexHull(pts).vertices]
    pairs = np.array(list(itertools.combinations(range(pts.shape[0]), 2)))
    pi, pj = pts[pairs[:, 0]], pts[pairs[:, 1]]
    for a, b in zip(v, np.roll(v, -1, axis=0), strict=True):
        e = b - a
        # |a + t e - p_i|^2 = |a + t e - p_j|^2 is linear in t.
        num = (np.einsum("ij,ij->i", pj, pj) - np.einsum("ij,ij->i", pi, pi)
               - 2 * (pj - pi) @ a)
        den = 2 * (pj - pi) @ e
        with np.errstate(divide="ignore", invalid="ignore"):
            t = num / den
        t = np.concatenate([t[np.isfinite(t) & (t >= 0) & (t <= 1)], [0.0, 1.0]])
        x = a + t[:, None] * e
        d = np.linalg.norm(x[:, None, :] - pts[None, :, :], axis=2).min(axis=1)
        best = max(best, float(d.max()))
    return best


# --- constructions with a known optimum -------------------------------------------

def straightness_known(rng, n=40, w=0.05, length=10.0):
    """Lower pair at u = -L/2, +L/2 (v = 0), upper single at u ~ 0 (v = w); rest inside."""
    u = rng.uniform(-length / 2, length / 2, n)
    v = rng.uniform(0.1 * w, 0.9 * w, n)
    u[:3] = [-length / 2, length / 2, 0.3]
    v[:3] = [0.0, 0.0, w]
    return np.column_stack([u, v]), w, {0: "lower", 1: "lower", 2: "upper"}


def flatness_facet_vertex(rng, n=60, w=0.02):
    xy = rng.uniform(-5, 5, (n, 2))
    z = rng.uniform(0.1 * w, 0.9 * w, n)
    xy[:4] = [[-5, -5], [5, -4], [0, 6], [0.2, 0.1]]
    z[:4] = [0, 0, 0, w]
    return np.column_stack([xy, z]), w, {0: "lower", 1: "lower", 2: "lower", 3: "upper"}


def flatness_edge_edge(rng, n=60, w=0.02):
    xy = rng.uniform(-5, 5, (n, 2))
    z = rng.uniform(0.1 * w, 0.9 * w, n)
    xy[:4] = [[-5, 0.5], [5, -0.5], [0.3, -5], [-0.2, 5]]
    z[:4] = [0, 0, w, w]
    return np.column_stack([xy, z]), w, {0: "lower", 1: "lower", 2: "upper", 3: "upper"}


def roundness_known(rng, n=60, radius=10.0, w=0.05):
    """Outer at 10 and 190 degrees, inner at 100 and 280; every other point inside."""
    th = rng.uniform(0, 2 * np.pi, n)
    r = rng.uniform(radius - w + 0.1 * w, radius - 0.1 * w, n)
    th[:4] = np.radians([10.0, 100.0, 190.0, 280.0])
    r[:4] = [radius, radius - w, radius, radius - w]
    pts = np.column_stack([r * np.cos(th), r * np.sin(th)])
    return pts, w, {0: "outer", 1: "inner", 2: "outer", 3: "inner"}


def ring(rng, n, radius=10.0, noise=0.01, lobes=3, amp=0.03, arc=2 * np.pi,
         spread=False):
    """A lobed, noisy profile; `spread` puts one point in each of n equal sectors."""
    if spread:
        th = arc * (np.arange(n) + rng.uniform(0.2, 0.8, n)) / n
    else:
        th = rng.uniform(0, arc, n)
    r = radius + amp * np.cos(lobes * th) + noise * rng.normal(size=n)
    return np.column_stack([r * np.cos(th), r * np.sin(th)])


def nist_circles() -> list[tuple[str, np.ndarray]]:
    out = []
    for path in sorted((DATASETS / "nist").glob("nist_l2_circle2d_*.csv")):
        _, pts = load_csv(path)
        keep = [i for i in range(3) if np.ptp(pts[:, i]) > 0]
        out.append((path.stem, pts[:, keep]))
    return out
