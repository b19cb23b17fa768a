"""Where a moving ball first touches a surface: exact formulas for the primitives.

The ball centre travels along ``c(t) = c0 + t a`` (``a`` a unit vector, ``t`` a
distance). A ball of radius ``r`` touches a surface where its centre meets the surface
offset by ``r``: a plane offset along its normal, a sphere or a cylinder of radius
``R + r`` (outer) or ``R - r`` (inner), a cone of the same half-angle, a capsule around
an edge. Each function returns the distance at which the centre *enters* the offset
region from free space, or ``None`` (and, where the caller needs it, where it leaves).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = [
    "plane_band",
    "sphere_band",
    "cone_band",
    "swept_triangles",
]

_INF = math.inf


def _quadratic(a2: float, b: float, c: float) -> tuple[float, float] | None:
    """Real roots (ascending) of a2 t^2 + 2 b t + c = 0, or None."""
    if abs(a2) < 1e-300:
        if abs(b) < 1e-300:
            return None
        t = -c / (2.0 * b)
        return (t, t)
    disc = b * b - a2 * c
    if disc < 0.0:
        return None
    sq = math.sqrt(disc)
    # Stable form: avoid cancellation between -b and sq.
    q = -(b + math.copysign(sq, b))
    if q == 0.0:
        return (0.0, 0.0)
    t1, t2 = q / a2, c / q
    return (t1, t2) if t1 <= t2 else (t2, t1)


def plane_band(c0: np.ndarray, a: np.ndarray, p: np.ndarray, n: np.ndarray,
               dist: float) -> tuple[float | None, float]:
    """Enter the half-space within `dist` of the plane (p, n) on its normal side."""
    an = float(a @ n)
    if an >= -1e-15:
        return None, _INF
    return (float((c0 - p) @ n) - dist) / -an, _INF


def sphere_band(c0: np.ndarray, a: np.ndarray, s: np.ndarray, radius: float, *,
                inner: bool = False) -> tuple[float | None, float]:
    """Enter the sphere of `radius` about `s` (outer), or leave it (inner)."""
    if radius <= 0.0:
        return None, _INF
    w = c0 - s
    roots = _quadratic(1.0, float(a @ w), float(w @ w) - radius * radius)
    if roots is None:
        return None, _INF
    if inner:
        return roots[1], _INF
    return roots[0], roots[1]


def cone_band(c0: np.ndarray, a: np.ndarray, q: np.ndarray, w: np.ndarray, r0: float,
              k: float, *, inner: bool) -> tuple[float | None, float]:
    """Meet the surface of revolution rho = r0 + k h about the axis (q, w).

    ``h`` is the coordinate along `w` from `q`. For ``inner=False`` the material is
    inside (a boss) and the free side outside; for ``inner=True`` (a bore) the reverse.
    Returns the distance where the centre crosses into the material side and, for an
    outer surface, where it crosses back out.
    """
    u = c0 - q
    h0, h1 = float(u @ w), float(a @ w)
    up = u - h0 * w
    ap = a - h1 * w
    rr = r0 + k * h0
    a2 = float(ap @ ap) - k * k * h1 * h1
    b = float(up @ ap) - k * rr * h1
    c = float(up @ up) - rr * rr
    roots = _quadratic(a2, b, c)
    if roots is None:
        return None, _INF
    entering = []
    for t in sorted(set(roots)):
        rad = r0 + k * (h0 + t * h1)
        if rad <= 0.0:
            continue
        pt = up + t * ap
        rho = float(math.sqrt(pt @ pt))
        if rho == 0.0:
            continue
        grad = pt / rho - k * w  # gradient of rho - (r0 + k h)
        slope = float(grad @ a)
        if inner:
            slope = -slope
        entering.append((t, slope < 0.0))
    enter = next((t for t, e in entering if e), None)
    if enter is None:
        return None, _INF
    if inner:
        return enter, _INF
    leave = next((t for t, e in entering if not e and t > enter), _INF)
    return enter, leave


def swept_triangles(c0: np.ndarray, a: np.ndarray, r: float, t_max: float,
                    tri: np.ndarray, normals: np.ndarray, edges: np.ndarray,
                    verts: np.ndarray) -> tuple[float, np.ndarray] | None:
    """First contact of the swept ball with a triangle soup, exactly.

    The ball's r-neighbourhood of a triangle is the union of the face slab, three
    edge cylinders and three vertex spheres; the first contact is the earliest entry
    into any of them. Triangles are two-sided.

    Parameters
    ----------
    tri : (T, 3, 3) array
        Triangle vertices.
    normals : (T, 3) array
        Unit face normals.
    edges : (E, 2, 3) array
        Unique edges.
    verts : (V, 3) array
        Unique vertices.

    Returns
    -------
    (t, foot) or None
        The travel distance and the touched point of the mesh.
    """
    best_t, best_foot = _INF, None
    # Face slabs.
    if len(tri):
        v0 = tri[:, 0]
        side = np.sign(np.einsum("ij,ij->i", c0 - v0, normals))
        side[side == 0.0] = 1.0
        n = normals * side[:, None]
        an = n @ a
        ok = an < -1e-15
        if ok.any():
            n, v0, an, trio = n[ok], v0[ok], an[ok], tri[ok]
            t = (np.einsum("ij,ij->i", c0 - v0, n) - r) / -an
            ok2 = (t >= 0.0) & (t <= t_max)
            if ok2.any():
                t, n, trio = t[ok2], n[ok2], trio[ok2]
                foot = c0 + t[:, None] * a - r * n
                inside = _in_triangles(foot, trio)
                if inside.any():
                    i = int(np.argmin(np.where(inside, t, _INF)))
                    best_t, best_foot = float(t[i]), foot[i]
    # Edge cylinders.
    if len(edges):
        e0 = edges[:, 0]
        ev = edges[:, 1] - e0
        elen = np.linalg.norm(ev, axis=1)
        ew = ev / elen[:, None]
        u = c0 - e0
        h0 = np.einsum("ij,ij->i", u, ew)
        h1 = ew @ a
        up = u - h0[:, None] * ew
        ap = a[None, :] - h1[:, None] * ew
        a2 = np.einsum("ij,ij->i", ap, ap)
        b = np.einsum("ij,ij->i", up, ap)
        c = np.einsum("ij,ij->i", up, up) - r * r
        disc = b * b - a2 * c
        ok = (a2 > 1e-30) & (disc >= 0.0)
        if ok.any():
            t = np.full(len(edges), _INF)
            t[ok] = (-b[ok] - np.sqrt(disc[ok])) / a2[ok]
            h = h0 + np.where(ok, t, 0.0) * h1
            valid = ok & (t >= 0.0) & (t <= t_max) & (h >= 0.0) & (h <= elen)
            if valid.any():
                i = int(np.argmin(np.where(valid, t, _INF)))
                if t[i] < best_t:
                    best_t, best_foot = float(t[i]), e0[i] + h[i] * ew[i]
    # Vertex spheres.
    if len(verts):
        w = c0 - verts
        b = w @ a
        c = np.einsum("ij,ij->i", w, w) - r * r
        disc = b * b - c
        ok = disc >= 0.0
        if ok.any():
            t = np.full(len(verts), _INF)
            t[ok] = -b[ok] - np.sqrt(disc[ok])
            valid = ok & (t >= 0.0) & (t <= t_max)
            if valid.any():
                i = int(np.argmin(np.where(valid, t, _INF)))
                if t[i] < best_t:
                    best_t, best_foot = float(t[i]), verts[i].copy()
    if best_foot is None:
        return None
    return best_t, best_foot


def _in_triangles(p: np.ndarray, tri: np.ndarray) -> np.ndarray:
    """Whether each point p[i] (on the plane of tri[i]) lies inside it."""
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    v0, v1, v2 = b - a, c - a, p - a
    d00 = np.einsum("ij,ij->i", v0, v0)
    d01 = np.einsum("ij,ij->i", v0, v1)
    d11 = np.einsum("ij,ij->i", v1, v1)
    d20 = np.einsum("ij,ij->i", v2, v0)
    d21 = np.einsum("ij,ij->i", v2, v1)
    den = d00 * d11 - d01 * d01
    good = den > 0.0
    den = np.where(good, den, 1.0)
    v = (d11 * d20 - d01 * d21) / den
    w = (d00 * d21 - d01 * d20) / den
    eps = -1e-12
    return good & (v >= eps) & (w >= eps) & (v + w <= 1.0 - eps)
