"""Angles, distances and intersections between points, lines and planes (thesis §3.6.3).

Angles are in radians. Lines are directed: the angle between two lines is the angle
between their directions, in [0, pi], and does not depend on the order of the
arguments. The angle between a line and a plane is the angle between the line and its
projection onto the plane, in [0, pi/2]; a line perpendicular to the plane gives pi/2.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .._validation import as_vector, check_nonnegative
from ..errors import DegenerateGeometryError, InvalidInputError
from ._results import LineFit, PlaneFit

__all__ = [
    "angle_between",
    "angle_between_vectors",
    "distance_point_point",
    "distance_point_line",
    "distance_point_plane",
    "distance_between_lines",
    "intersect_lines",
]


def _pad3(v: np.ndarray) -> np.ndarray:
    return np.concatenate([v, [0.0]]) if v.shape[0] == 2 else v


def _unit(v: np.ndarray, name: str) -> np.ndarray:
    norm = float(np.linalg.norm(v))
    if norm == 0.0:
        raise InvalidInputError(f"{name} must be a non-zero vector, got {v.tolist()}.")
    return v / norm


def angle_between_vectors(u: Any, v: Any) -> float:
    """Angle in [0, pi] between two 2-D or 3-D vectors, accurate near 0 and pi."""
    u3 = _unit(_pad3(as_vector(u, name="u", size=(2, 3))), "u")
    v3 = _unit(_pad3(as_vector(v, name="v", size=(2, 3))), "v")
    return math.atan2(float(np.linalg.norm(np.cross(u3, v3))), float(u3 @ v3))


def _as_line(obj: Any, name: str) -> tuple[np.ndarray, np.ndarray]:
    if isinstance(obj, LineFit):
        return obj.point, obj.direction
    if isinstance(obj, tuple | list) and len(obj) == 2:
        p = as_vector(obj[0], name=f"{name} point", size=(2, 3))
        d = _unit(as_vector(obj[1], name=f"{name} direction", size=p.shape[0]),
                  f"{name} direction")
        return p, d
    raise InvalidInputError(
        f"{name} must be a LineFit or a (point, direction) pair, got {type(obj).__name__}."
    )


def _feature(obj: Any, name: str) -> tuple[str, np.ndarray]:
    if isinstance(obj, LineFit):
        return "line", _pad3(obj.direction)
    if isinstance(obj, PlaneFit):
        return "plane", obj.normal
    raise InvalidInputError(
        f"{name} must be a LineFit or a PlaneFit, got {type(obj).__name__}; "
        "use angle_between_vectors for bare vectors."
    )


def angle_between(a: Any, b: Any, *, acute: bool = False) -> float:
    """Angle (radians) between two features: lines and/or planes.

    Parameters
    ----------
    a, b : LineFit or PlaneFit
        The features. The result does not depend on their order.
    acute : bool
        Fold the result into [0, pi/2], ignoring line directions and normal senses.

    Returns
    -------
    float
        Line-line: the angle between the directions, in [0, pi]. Plane-plane: the
        angle between the normals (thesis §3.6.3: cos(theta) = N1.N2 / |N1||N2|).
        Line-plane: the angle between the line and its projection onto the plane,
        in [0, pi/2].
    """
    ka, va = _feature(a, "a")
    kb, vb = _feature(b, "b")
    if ka != kb:
        d, n = (va, vb) if ka == "line" else (vb, va)
        s = abs(float(d @ n))
        c = float(np.linalg.norm(np.cross(d, n)))
        return math.atan2(s, c)
    theta = angle_between_vectors(va, vb)
    if acute:
        theta = min(theta, math.pi - theta)
    return theta


def distance_point_point(p: Any, q: Any) -> float:
    """Euclidean distance between two 2-D or 3-D points."""
    pv = as_vector(p, name="p", size=(2, 3))
    qv = as_vector(q, name="q", size=pv.shape[0])
    return float(np.linalg.norm(pv - qv))


def distance_point_line(p: Any, line: Any) -> float:
    """Orthogonal distance from a point to a line (LineFit or (point, direction))."""
    lp, ld = _as_line(line, "line")
    pv = as_vector(p, name="p", size=lp.shape[0])
    w = _pad3(pv - lp)
    return float(np.linalg.norm(np.cross(w, _pad3(ld))))


def distance_point_plane(p: Any, plane: PlaneFit) -> float:
    """Signed distance from a point to a plane, positive on the side of its normal."""
    if not isinstance(plane, PlaneFit):
        raise InvalidInputError(f"plane must be a PlaneFit, got {type(plane).__name__}.")
    pv = as_vector(p, name="p", size=3)
    return float((pv - plane.point) @ plane.normal)


def distance_between_lines(a: Any, b: Any, *,
                           parallel_tolerance: float = math.radians(1.0)) -> float:
    """Distance between two (nearly) parallel lines.

    It is the mean of the distance from each line's point to the other line, so it
    does not depend on the order of the arguments.

    Parameters
    ----------
    a, b : LineFit or (point, direction)
        The lines, in the same dimension.
    parallel_tolerance : float
        The largest angle (radians) between them that still counts as parallel.

    Raises
    ------
    InvalidInputError
        If the lines are further from parallel than `parallel_tolerance`.
    """
    tol = check_nonnegative(parallel_tolerance, name="parallel_tolerance")
    pa, da = _as_line(a, "a")
    pb, db = _as_line(b, "b")
    if pa.shape != pb.shape:
        raise InvalidInputError("a and b must have the same dimension.")
    theta = angle_between_vectors(da, db)
    theta = min(theta, math.pi - theta)
    if theta > tol:
        raise InvalidInputError(
            f"lines a and b are {math.degrees(theta):.6g} degrees from parallel, more than "
            f"parallel_tolerance ({math.degrees(tol):.6g} degrees); use distance_point_line."
        )
    return 0.5 * (distance_point_line(pb, (pa, da)) + distance_point_line(pa, (pb, db)))


def intersect_lines(a: Any, b: Any) -> np.ndarray:
    """Intersection of two lines.

    For 3-D lines it is the midpoint of their common perpendicular (the
    least-squares intersection).

    Raises
    ------
    DegenerateGeometryError
        If the lines are parallel.
    """
    pa, da = _as_line(a, "a")
    pb, db = _as_line(b, "b")
    if pa.shape != pb.shape:
        raise InvalidInputError("a and b must have the same dimension.")
    # Solve pa + s da = pb + t db in the least-squares sense.
    m = np.column_stack([da, -db])
    gram = m.T @ m
    det = float(np.linalg.det(gram))
    if det <= 1e-24:
        raise DegenerateGeometryError("lines a and b are parallel and do not intersect.")
    s, t = np.linalg.solve(gram, m.T @ (pb - pa))
    return 0.5 * ((pa + s * da) + (pb + t * db))
