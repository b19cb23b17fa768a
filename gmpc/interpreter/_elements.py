"""Elements (the values a program names), alignments, and the geometry between them.

Every element keeps its geometry in machine coordinates and machine units. A program
reads it through the alignment that is current when it reads it, and in the
program's units; the executor does that conversion, so nothing here knows about
alignments beyond the :class:`Alignment` transform itself.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import DegenerateGeometryError
from ..geometry import (
    angle_between_vectors,
    distance_between_lines,
    fit_circle,
    fit_line,
    fit_plane,
    intersect_lines,
)

__all__ = [
    "Alignment",
    "HitSet",
    "Element",
    "Variable",
    "Point",
    "Line",
    "Plane",
    "Circle",
    "Cylinder",
    "Sphere",
    "Cone",
    "Distance",
    "Angle",
    "Form",
    "Buffer",
    "plane_basis",
    "fit_plane_element",
    "fit_plane_points",
    "fit_line_in_plane",
    "fit_circle_in_plane",
    "intersect",
    "project",
    "distance_2d",
    "angle_between_elements",
]


class Alignment:
    """A rigid part frame: ``machine = origin + rot @ part``.

    The columns of `rot` are the part's x, y and z axes in machine coordinates.
    """

    __slots__ = ("rot", "origin", "rot_t")

    def __init__(self, rot: np.ndarray | None = None, origin: np.ndarray | None = None):
        self.rot = np.eye(3) if rot is None else np.array(rot, dtype=float)
        self.origin = np.zeros(3) if origin is None else np.array(origin, dtype=float)
        self.rot_t = self.rot.T.copy()

    def to_part(self, p: np.ndarray) -> np.ndarray:
        """Machine point -> part coordinates."""
        return self.rot_t @ (p - self.origin)

    def to_machine(self, q: np.ndarray) -> np.ndarray:
        """Part point -> machine coordinates."""
        return self.origin + self.rot @ q

    def dir_to_part(self, d: np.ndarray) -> np.ndarray:
        """Machine direction -> part direction."""
        return self.rot_t @ d

    def dir_to_machine(self, d: np.ndarray) -> np.ndarray:
        """Part direction -> machine direction."""
        return self.rot @ d

    def to_dict(self) -> dict[str, list[float]]:
        """The axes and origin in machine coordinates."""
        return {"origin": self.origin.tolist(), "x_axis": self.rot[:, 0].tolist(),
                "y_axis": self.rot[:, 1].tolist(), "z_axis": self.rot[:, 2].tolist()}


class HitSet:
    """Hits in machine coordinates: reported points, ball centres, surface normals."""

    __slots__ = ("points", "centres", "normals")

    def __init__(self, points: np.ndarray, centres: np.ndarray, normals: np.ndarray):
        self.points = points
        self.centres = centres
        self.normals = normals

    def __len__(self) -> int:
        return self.points.shape[0]


class Element:
    """Base of everything a name can hold; `slots` holds the program's own numbers."""

    __slots__ = ("kind", "slots")

    def __init__(self, kind: str) -> None:
        self.kind = kind
        self.slots: dict[str, float] = {}


class Variable(Element):
    """A name that holds only scalar slots (``COUNT.SC2``)."""

    __slots__ = ()

    def __init__(self) -> None:
        super().__init__("VARIABLE")


class Point(Element):
    """A point, with an optional direction (the surface normal of a measured point)."""

    __slots__ = ("pos", "dir")

    def __init__(self, pos: np.ndarray, direction: np.ndarray | None = None) -> None:
        super().__init__("POINT")
        self.pos = pos
        self.dir = direction


class Line(Element):
    """A directed line; `plane` is the normal of the plane it was measured in, if any."""

    __slots__ = ("point", "direction", "plane", "hits", "fit")

    def __init__(self, point: np.ndarray, direction: np.ndarray,
                 plane: np.ndarray | None = None, hits: HitSet | None = None,
                 fit: object = None) -> None:
        super().__init__("LINE")
        self.point = point
        self.direction = direction
        self.plane = plane
        self.hits = hits
        self.fit = fit


class Plane(Element):
    """A plane; its normal points out of the material when the hits say which way."""

    __slots__ = ("point", "normal", "hits", "fit")

    def __init__(self, point: np.ndarray, normal: np.ndarray, hits: HitSet | None = None,
                 fit: object = None) -> None:
        super().__init__("PLANE")
        self.point = point
        self.normal = normal
        self.hits = hits
        self.fit = fit


class Circle(Element):
    """A circle in a plane."""

    __slots__ = ("center", "normal", "radius", "hits", "fit")

    def __init__(self, center: np.ndarray, normal: np.ndarray, radius: float,
                 hits: HitSet | None = None, fit: object = None) -> None:
        super().__init__("CIRCLE")
        self.center = center
        self.normal = normal
        self.radius = radius
        self.hits = hits
        self.fit = fit


class Cylinder(Element):
    """A cylinder: a point on its axis, the axis direction, the radius."""

    __slots__ = ("point", "axis", "radius", "hits", "fit")

    def __init__(self, point: np.ndarray, axis: np.ndarray, radius: float,
                 hits: HitSet | None = None, fit: object = None) -> None:
        super().__init__("CYLNDR")
        self.point = point
        self.axis = axis
        self.radius = radius
        self.hits = hits
        self.fit = fit


class Sphere(Element):
    """A sphere: its centre and radius."""

    __slots__ = ("center", "radius", "hits", "fit")

    def __init__(self, center: np.ndarray, radius: float, hits: HitSet | None = None,
                 fit: object = None) -> None:
        super().__init__("SPHERE")
        self.center = center
        self.radius = radius
        self.hits = hits
        self.fit = fit


class Cone(Element):
    """A cone: its apex, the axis direction (from the apex into the cone), half-angle."""

    __slots__ = ("apex", "axis", "half_angle", "hits", "fit")

    def __init__(self, apex: np.ndarray, axis: np.ndarray, half_angle: float,
                 hits: HitSet | None = None, fit: object = None) -> None:
        super().__init__("CONE")
        self.apex = apex
        self.axis = axis
        self.half_angle = half_angle
        self.hits = hits
        self.fit = fit


class Distance(Element):
    """A distance and the separation vector it was measured along."""

    __slots__ = ("value", "vector")

    def __init__(self, value: float, vector: np.ndarray) -> None:
        super().__init__("DISTANCE")
        self.value = value
        self.vector = vector


class Angle(Element):
    """An angle, in degrees."""

    __slots__ = ("value",)

    def __init__(self, value: float) -> None:
        super().__init__("ANGLE")
        self.value = value


class Form(Element):
    """A form error (zone width) of a feature's hits."""

    __slots__ = ("value", "criterion", "feature", "fit")

    def __init__(self, value: float, criterion: str, feature: str, fit: object) -> None:
        super().__init__("FORM")
        self.value = value
        self.criterion = criterion
        self.feature = feature
        self.fit = fit


class Buffer(Element):
    """The hits of a measured feature, kept by BUFFER/DUMP."""

    __slots__ = ("hits",)

    def __init__(self, hits: HitSet) -> None:
        super().__init__("BUFFER")
        self.hits = hits


# --- geometry -------------------------------------------------------------------------

def _unit(v: np.ndarray) -> np.ndarray:
    return v / math.sqrt(float(v @ v))


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Cross product of two 3-vectors (np.cross costs ten times more at this size)."""
    a0, a1, a2 = a.tolist()
    b0, b1, b2 = b.tolist()
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


def plane_basis(normal: np.ndarray, x_hint: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Orthonormal (u, v) spanning the plane, with u as close to `x_hint` as possible."""
    u = x_hint - (x_hint @ normal) * normal
    if float(u @ u) < 1e-12:
        alt = np.array([0.0, 1.0, 0.0]) if abs(normal[1]) < 0.9 else np.array([1.0, 0, 0])
        u = alt - (alt @ normal) * normal
    u = _unit(u)
    return u, cross(normal, u)


def _orient(normal: np.ndarray, hits: HitSet) -> np.ndarray:
    # Make the normal point out of the material, as the hits' normals do.
    s = float(np.sum(hits.normals @ normal))
    return -normal if s < 0 else normal


def fit_plane_points(points: np.ndarray, method: str = "least_squares"):
    """A plane fit by `method`; a minimum zone that is not unique is found by the LP.

    A face whose form varies along one direction only (waves, no defect), sampled
    symmetrically, has a family of minimum zones of one width: the exact solver reports
    the degeneracy, and the LP (``algorithm="lp"``) finds that width.
    """
    try:
        return fit_plane(points, method=method)
    except DegenerateGeometryError:
        if method != "minimum_zone":
            raise
        return fit_plane(points, method=method, algorithm="lp")


def fit_plane_element(hits: HitSet) -> Plane:
    """Least-squares plane through the hits, normal out of the material."""
    fit = fit_plane(hits.points)
    return Plane(np.array(fit.point), _orient(np.array(fit.normal), hits), hits, fit)


def _in_plane(points: np.ndarray, plane: Plane, x_hint: np.ndarray):
    u, v = plane_basis(plane.normal, x_hint)
    rel = points - plane.point
    return np.column_stack([rel @ u, rel @ v]), u, v


def fit_line_in_plane(hits: HitSet, plane: Plane, x_hint: np.ndarray, *,
                      method: str = "least_squares"):
    """Line through the hits projected onto the plane; direction from first to last hit."""
    uv, u, v = _in_plane(hits.points, plane, x_hint)
    fit = fit_line(uv, method=method)
    p = plane.point + fit.point[0] * u + fit.point[1] * v
    d = fit.direction[0] * u + fit.direction[1] * v
    return Line(p, _unit(d), plane.normal.copy(), hits, fit), fit


def fit_circle_in_plane(hits: HitSet, plane: Plane, x_hint: np.ndarray, *,
                        method: str = "least_squares"):
    """Circle through the hits projected onto the plane; its centre lies in the plane."""
    uv, u, v = _in_plane(hits.points, plane, x_hint)
    fit = fit_circle(uv, method=method)
    c = plane.point + fit.center[0] * u + fit.center[1] * v
    return Circle(c, plane.normal.copy(), float(fit.radius), hits, fit), fit


def intersect(a: Element, b: Element) -> np.ndarray:
    """Intersection point of two lines, or of a line and a plane."""
    if isinstance(a, Plane) and isinstance(b, Line):
        a, b = b, a
    if isinstance(a, Line) and isinstance(b, Line):
        return np.asarray(intersect_lines((a.point, a.direction), (b.point, b.direction)))
    if isinstance(a, Line) and isinstance(b, Plane):
        den = float(a.direction @ b.normal)
        if abs(den) < 1e-12:
            raise DegenerateGeometryError("the line is parallel to the plane and does not "
                                          "meet it.")
        t = float((b.point - a.point) @ b.normal) / den
        return a.point + t * a.direction
    raise DegenerateGeometryError("two planes meet in a line, not a point.")


def position_of(el: Element) -> np.ndarray:
    """The point a point-like element stands for (a circle's centre)."""
    if isinstance(el, Point):
        return el.pos
    if isinstance(el, Circle):
        return el.center
    raise TypeError(el.kind)


def project(el: Element, onto: Element) -> np.ndarray:
    """Project a point-like element onto a plane or a line."""
    p = position_of(el)
    if isinstance(onto, Plane):
        return p - float((p - onto.point) @ onto.normal) * onto.normal
    return onto.point + float((p - onto.point) @ onto.direction) * onto.direction


def distance_2d(a: Element, b: Element, normal: np.ndarray) -> tuple[float, np.ndarray]:
    """Distance between points and lines seen along `normal`, and the separation vector.

    Everything is projected onto the plane through the origin perpendicular to
    `normal`. The vector runs from `a` to `b`: point to point, point to its foot on a
    line, or line to line across their (mean) common perpendicular.
    """
    def flat(v: np.ndarray) -> np.ndarray:
        return v - float(v @ normal) * normal

    a_line, b_line = isinstance(a, Line), isinstance(b, Line)
    if not a_line and not b_line:
        w = flat(position_of(b) - position_of(a))
        return math.sqrt(float(w @ w)), w
    if a_line and b_line:
        da, db = flat(a.direction), flat(b.direction)
        if min(float(da @ da), float(db @ db)) < 1e-24:
            raise DegenerateGeometryError("a line is perpendicular to the projection plane.")
        pa, qa = flat(a.point), flat(b.point)
        dist = distance_between_lines((pa, da), (qa, db))
        da = _unit(da)
        w = qa - pa
        w = w - float(w @ da) * da
        norm = math.sqrt(float(w @ w))
        w = w * (dist / norm) if norm > 0 else w
        return float(dist), w
    line, point, sign = (a, b, 1.0) if a_line else (b, a, -1.0)
    d = flat(line.direction)
    if float(d @ d) < 1e-24:
        raise DegenerateGeometryError("the line is perpendicular to the projection plane.")
    d = _unit(d)
    w = flat(position_of(point) - line.point)
    w = w - float(w @ d) * d
    return math.sqrt(float(w @ w)), sign * w


def angle_between_elements(a: Element, b: Element) -> float:
    """Angle in degrees: directed lines 0-180, planes by their normals, line-plane 0-90."""
    def vec(e: Element) -> np.ndarray:
        return e.direction if isinstance(e, Line) else e.normal

    theta = angle_between_vectors(vec(a), vec(b))
    if isinstance(a, Line) == isinstance(b, Line):
        return math.degrees(theta)
    # A line meets a plane at 90 degrees minus its acute angle to the normal.
    return math.degrees(0.5 * math.pi - min(theta, math.pi - theta))
