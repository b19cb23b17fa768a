"""The median plane of a width datum feature: two opposite faces of a tab (ISO 5459).

An external width feature (a tab, a block between two opposite sides) is associated with
the pair of parallel planes, outside the material, at the least separation that holds
both faces' points; its datum is their median plane. Held perpendicular to a primary
datum plane, the pair's normal turns in one plane: seen along the primary's normal, the
separation along n(theta) is w(theta) = max p.n - min p.n over the points of both faces.
Between the directions normal to the edges of their convex hull the pair of extreme
points is fixed, so w is |p - q| cos(theta - phi), concave there: its least value over a
window of directions is at an edge normal or at an end of the window. Every such
direction is evaluated, so the result is exact and global over the window (the
directions within 45 degrees of the stated outward normal: the faces' pair, not one
across their ends).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .._results import Contact
from .._validation import as_points
from ..errors import DegenerateGeometryError, InvalidInputError
from ._common import as_datum, unit
from ._results import Datum
from ._zones import basis_for

__all__ = ["width_datum"]

# The pair's normal may turn this far (degrees) from the stated outward normal.
_WINDOW_DEG = 45.0


def _hull_normals(q: np.ndarray) -> np.ndarray:
    """The angles of the unit normals (both senses) of the 2-D convex hull's edges."""
    from scipy.spatial import ConvexHull, QhullError

    try:
        hull = ConvexHull(q)
    except QhullError as exc:
        raise DegenerateGeometryError(
            "the two faces' points lie on one line seen along the primary datum's "
            "normal; a width feature needs two faces apart.") from exc
    v = q[hull.vertices]
    e = np.roll(v, -1, axis=0) - v
    theta = np.arctan2(e[:, 0], -e[:, 1])  # the normal (-e_y, e_x) of each edge
    return np.concatenate([theta, theta + math.pi])


def width_datum(first: Any, second: Any, *, label: str, primary: Any,
                outward: Any) -> Datum:
    """The median plane of a tab's two opposite faces, perpendicular to a primary datum.

    The faces are associated with the two parallel planes perpendicular to `primary`,
    outside the material, at the least separation that holds every point of both
    (ISO 5459's association of an external width feature); the datum is the plane
    midway between them.

    Parameters
    ----------
    first, second : (n, 3) array_like
        The points measured on the two opposite faces.
    label : str
        The datum letter (the median plane is, for example, datum B in A|B).
    primary : Datum
        The primary datum plane (``frame.A``); the pair is held perpendicular to it.
    outward : (3,) array_like
        The first face's nominal outward normal (away from the material); the second
        face faces the other way.

    Returns
    -------
    Datum
        ``kind="plane"``, ``feature="width"``: `point` on the median plane, `direction`
        its unit normal towards the first face, `size` the separation of the pair,
        `deviations` each point's signed distance from its own face's plane (the first
        face's points, then the second's; 0 at the contacts, negative into the
        material), and `contacts` the points that touch the planes. ``certified`` when
        the least separation is at an edge of the points' hull with the opposite contact
        across it (a checked minimum); one at the end of the search window is not.
    """
    if not isinstance(label, str) or not label.isalnum():
        raise InvalidInputError(f"label must be a datum letter such as 'B', got {label!r}.")
    a = as_points(first, name="first", dims=(3,), min_points=2)
    b = as_points(second, name="second", dims=(3,), min_points=2)
    primary = as_datum(primary, name="primary")
    if primary.kind != "plane":
        raise InvalidInputError(f"primary must be a datum plane; datum {primary.label} is "
                                f"a{'n' if primary.kind[0] in 'aeiou' else ''} "
                                f"{primary.kind}.")
    d = np.asarray(primary.direction, dtype=float)
    u, v = basis_for(d)
    o = unit(outward, name="outward")
    o2 = np.array([o @ u, o @ v])
    if float(np.hypot(*o2)) < math.sin(math.radians(90.0 - _WINDOW_DEG)):
        raise InvalidInputError(
            f"outward {np.round(o, 6).tolist()} is more than {_WINDOW_DEG:g} degrees out "
            f"of the plane of the primary datum {primary.label}; give the first face's "
            "outward normal, perpendicular to the primary's.")
    pts = np.vstack([a, b])
    c = pts.mean(axis=0)
    q = np.column_stack([(pts - c) @ u, (pts - c) @ v])
    theta0 = math.atan2(o2[1], o2[0])
    window = math.radians(_WINDOW_DEG)
    cand = _hull_normals(q)
    off = np.angle(np.exp(1j * (cand - theta0)))
    inside = cand[np.abs(off) <= window]
    ends = np.array([theta0 - window, theta0 + window])
    thetas = np.concatenate([inside, ends])
    normals = np.column_stack([np.cos(thetas), np.sin(thetas)])
    f = q @ normals.T
    widths = f.max(axis=0) - f.min(axis=0)
    k = int(np.argmin(widths))
    n2 = normals[k]
    proj = q @ n2
    upper, lower = float(proj.max()), float(proj.min())
    na = a.shape[0]
    top_a, bottom_b = float(proj[:na].max()), float(proj[na:].min())
    scale = max(1.0, float(np.abs(q).max()))
    tol = 64 * np.finfo(float).eps * scale
    if top_a < upper - tol or bottom_b > lower + tol or \
            float(proj[:na].min()) <= float(proj[na:].max()):
        raise DegenerateGeometryError(
            f"datum {label}: the faces' points overlap across the pair's normal "
            f"{np.round(n2[0] * u + n2[1] * v, 6).tolist()}; first must lie on the "
            "outward side of second, the two faces of one tab.")
    dev = np.concatenate([proj[:na] - upper, lower - proj[na:]])
    hits = np.flatnonzero(np.abs(dev) <= tol)
    contacts = tuple(Contact(index=int(i), role="high", deviation=float(dev[i]))
                     for i in hits)
    certified, notes = _check_minimum(q, n2, proj, upper, lower, tol, k >= inside.size)
    normal = n2[0] * u + n2[1] * v
    normal /= np.linalg.norm(normal)
    point = c + 0.5 * (upper + lower) * normal
    return Datum(label=label, kind="plane", feature="width", method="minimum_separation",
                 precedence="", constraint=f"perpendicular to {primary.label}",
                 point=point, direction=normal, size=upper - lower,
                 form_error=float(-dev.min()), deviations=dev, contacts=contacts,
                 n_points=int(pts.shape[0]), certified=certified,
                 algorithm="median of the parallel pair of least separation holding both "
                           "faces (convex-hull edge normals), perpendicular to the "
                           "primary", notes=notes)


def _check_minimum(q, n2, proj, upper, lower, tol, at_end) -> tuple[bool, tuple[str, ...]]:
    """The least separation's condition: two contacts on one plane, one across between."""
    if at_end:
        return False, ("the least separation is at the end of the search window, "
                       f"{_WINDOW_DEG:g} degrees from the outward normal",)
    t = q @ np.array([-n2[1], n2[0]])
    for side, other in ((proj >= upper - tol, proj <= lower + tol),
                        (proj <= lower + tol, proj >= upper - tol)):
        if side.sum() >= 2 and other.any():
            span = t[side]
            if np.any((t[other] >= span.min() - tol) & (t[other] <= span.max() + tol)):
                return True, ()
    return False, ("no contact of one plane lies between two of the other's",)
