"""The geometry behind DMIS statements: fitted actuals, constructions, coordinate systems.

Everything here works on elements in machine coordinates and machine units (the VM
converts to and from the program's coordinate system). Fits go through
:mod:`gmpc.geometry` with the method the program's ``GEOALG`` selects; the one fit
``gmpc.geometry`` does not have, the least-squares cone, is here.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import DegenerateGeometryError
from ..geometry import (
    angle_between_vectors,
    distance_between_lines,
    fit_circle,
    fit_cylinder,
    fit_line,
    fit_plane,
    fit_sphere,
)
from ._elements import (
    Alignment,
    Circle,
    Cone,
    Cylinder,
    Element,
    Line,
    Plane,
    Point,
    Sphere,
    cross,
    fit_plane_points,
    plane_basis,
)

__all__ = ["unit", "orient", "fit_feature", "location", "vector_of", "construct",
           "distance_between", "angle_between", "datum_frame", "translate", "rotate",
           "MIN_POINTS", "fit_cone"]

# The fewest points each feature type can be fitted to.
MIN_POINTS = {"POINT": 1, "LINE": 2, "PLANE": 3, "CIRCLE": 3, "ARC": 3, "CYLNDR": 5,
              "SPHERE": 4, "CONE": 6}
_AXES = {"X": 0, "Y": 1, "Z": 2}


def unit(v: np.ndarray, what: str = "the vector") -> np.ndarray:
    """`v` scaled to length 1 (a degenerate-geometry error for a zero vector)."""
    n = math.sqrt(float(v @ v))
    if not n > 1e-300 or not math.isfinite(n):
        raise DegenerateGeometryError(f"{what} has no direction (zero length).")
    return v / n


def orient(v: np.ndarray, ref: np.ndarray | None) -> np.ndarray:
    """`v`, flipped if needed to point within 90 degrees of `ref`."""
    if ref is not None and float(v @ ref) < 0:
        return -v
    return v


# --- fits ------------------------------------------------------------------------------

def _in_plane(points: np.ndarray, normal: np.ndarray, origin: np.ndarray,
              x_hint: np.ndarray):
    u, v = plane_basis(normal, x_hint)
    rel = points - origin
    return np.column_stack([rel @ u, rel @ v]), u, v


def fit_feature(ftype: str, points: np.ndarray, normals: np.ndarray, nominal: dict,
                method: str, frame: np.ndarray) -> tuple[Element, object, dict]:
    """Fit the actual of a measured feature.

    Parameters
    ----------
    ftype : str
        The DMIS feature type.
    points, normals : (n, 3) arrays
        The measured points and the surface normals at them (machine coordinates).
    nominal : dict
        The nominal's geometry in machine coordinates: ``vec`` (normal, axis or
        direction), ``pn`` (a line's plane normal), ``pos``, ``angle`` (a cone's half
        angle, radians).
    method : str
        A :mod:`gmpc.geometry` method name.
    frame : (3, 3) array
        The current coordinate system's axes (columns): x gives in-plane angles, and z
        is the plane normal of a line whose nominal has none (the XY working plane).

    Returns
    -------
    element, fit, extra
        `extra` holds what the output needs beyond the element: a line's ends, a
        cylinder's length, an arc's angles.
    """
    n = len(points)
    if n < MIN_POINTS[ftype]:
        raise DegenerateGeometryError(f"a {ftype} needs at least {MIN_POINTS[ftype]} "
                                      f"points, got {n}.")
    vec = nominal.get("vec")
    x_hint = frame[:, 0]
    centroid = points.mean(axis=0)
    if ftype == "POINT":
        nrm = normals[0]
        return Point(points[0].copy(), unit(nrm) if float(nrm @ nrm) > 0 else vec), None, {}
    if ftype == "PLANE":
        fit = fit_plane_points(points, method)
        normal = orient(np.asarray(fit.normal, dtype=float), vec)
        foot = centroid - float((centroid - fit.point) @ normal) * normal
        return Plane(foot, normal, None, fit), fit, {}
    if ftype == "LINE":
        pn = nominal.get("pn", frame[:, 2])
        uv, u, v = _in_plane(points, pn, centroid, x_hint)
        fit = fit_line(uv, method=method)
        d = orient(unit(fit.direction[0] * u + fit.direction[1] * v), vec)
        p = centroid + fit.point[0] * u + fit.point[1] * v
        t = (points - p) @ d
        ends = (p + float(t.min()) * d, p + float(t.max()) * d)
        return Line(p, d, pn.copy(), None, fit), fit, {"ends": ends}
    if ftype in ("CIRCLE", "ARC"):
        normal = vec if vec is not None else frame[:, 2]
        uv, u, v = _in_plane(points, normal, centroid, x_hint)
        fit = fit_circle(uv, method=method)
        c = centroid + fit.center[0] * u + fit.center[1] * v
        el = Circle(c, normal.copy(), float(fit.radius), None, fit)
        extra = {}
        if ftype == "ARC":
            rel = uv - np.asarray(fit.center)
            a = np.degrees(np.arctan2(rel[:, 1], rel[:, 0]))
            extra["angles"] = _arc_span(a)
        return el, fit, extra
    if ftype == "CYLNDR":
        fit = fit_cylinder(points, method=method, axis_hint=vec)
        axis = orient(unit(np.asarray(fit.axis, dtype=float)), vec)
        t = (points - fit.point) @ axis
        p = np.asarray(fit.point, dtype=float) + float(t.mean()) * axis
        return (Cylinder(p, axis, float(fit.radius), None, fit), fit,
                {"length": float(t.max() - t.min())})
    if ftype == "SPHERE":
        fit = fit_sphere(points, method=method)
        return Sphere(np.asarray(fit.center, dtype=float), float(fit.radius), None, fit), \
            fit, {}
    return fit_cone(points, nominal)


def _arc_span(angles_deg: np.ndarray) -> tuple[float, float]:
    """The start and end angles (degrees) of the smallest arc holding every angle."""
    a = np.sort(np.mod(angles_deg, 360.0))
    gaps = np.diff(np.concatenate([a, [a[0] + 360.0]]))
    k = int(np.argmax(gaps))
    start = a[(k + 1) % len(a)]
    end = start + 360.0 - float(gaps[k])
    return float(start), float(end)


class ConeFit:
    """The least-squares cone: orthogonal residuals and how the fit went."""

    method = "least_squares"

    def __init__(self, deviations: np.ndarray, iterations: int, certified: bool,
                 notes: str) -> None:
        self.deviations = deviations
        self.form_error = float(deviations.max() - deviations.min())
        self.iterations = iterations
        self.certified = certified
        self.notes = notes
        self.algorithm = "levenberg-marquardt"


def _cone_residuals(points: np.ndarray, apex: np.ndarray, axis: np.ndarray,
                    half: float) -> np.ndarray:
    w = points - apex
    h = w @ axis
    r = np.sqrt(np.maximum(np.einsum("ij,ij->i", w, w) - h * h, 0.0))
    return r * math.cos(half) - h * math.sin(half)


def fit_cone(points: np.ndarray, nominal: dict) -> tuple[Cone, ConeFit, dict]:
    """The least-squares cone through `points`, started from the nominal.

    The residual of a point is its orthogonal distance to the cone's surface,
    ``r cos(a) - h sin(a)`` for a point at height ``h`` along the axis and ``r`` from it.
    Levenberg-Marquardt (scipy) minimises their sum of squares over the apex, two axis
    angles and the half-angle, from the nominal cone.
    """
    from scipy.optimize import least_squares

    axis0 = unit(nominal["vec"])
    apex0 = nominal["pos"]
    half0 = nominal["angle"]
    u, v = plane_basis(axis0, np.array([1.0, 0.0, 0.0]))
    centre = points.mean(axis=0)
    scale = float(np.sqrt(((points - centre) ** 2).sum(axis=1).mean())) or 1.0

    def unpack(x: np.ndarray):
        axis = unit(axis0 + x[3] * u + x[4] * v)
        return centre + scale * x[:3], axis, x[5]

    def fun(x: np.ndarray) -> np.ndarray:
        apex, axis, half = unpack(x)
        return _cone_residuals(points, apex, axis, half) / scale

    x0 = np.concatenate([(apex0 - centre) / scale, [0.0, 0.0, half0]])
    sol = least_squares(fun, x0, method="lm", xtol=1e-15, ftol=1e-15, gtol=1e-15,
                        max_nfev=2000)
    apex, axis, half = unpack(sol.x)
    if not 0 < half < math.pi / 2:
        raise DegenerateGeometryError("the points do not lie on a cone (the fitted "
                                      "half-angle is not between 0 and 90 degrees).")
    dev = _cone_residuals(points, apex, axis, half)
    ok = bool(sol.success)
    fit = ConeFit(dev, int(sol.nfev), ok, "least squares from the nominal cone; "
                  f"{sol.message}")
    return Cone(apex, axis, float(half), None, fit), fit, {}


# --- locations, vectors, constructions ---------------------------------------------------

def location(el: Element) -> np.ndarray:
    """The point a feature stands for: a centre, a point, a plane's or an axis's point."""
    if isinstance(el, Point):
        return el.pos
    if isinstance(el, Circle | Sphere):
        return el.center
    if isinstance(el, Line | Plane | Cylinder):
        return el.point
    if isinstance(el, Cone):
        return el.apex
    raise DegenerateGeometryError(f"a {el.kind} has no location.")


def vector_of(el: Element) -> np.ndarray | None:
    """A feature's direction: a plane's normal, a line's direction, an axis; or None."""
    if isinstance(el, Plane | Circle):
        return el.normal
    if isinstance(el, Line):
        return el.direction
    if isinstance(el, Cylinder | Cone):
        return el.axis
    if isinstance(el, Point):
        return el.dir
    return None


def _as_line(el: Element) -> tuple[np.ndarray, np.ndarray] | None:
    if isinstance(el, Line):
        return el.point, el.direction
    if isinstance(el, Cylinder):
        return el.point, el.axis
    if isinstance(el, Cone):
        return el.apex, el.axis
    return None


def _point_like(el: Element) -> bool:
    return isinstance(el, Point | Circle | Sphere)


def _closest_points(p1, d1, p2, d2) -> tuple[np.ndarray, np.ndarray, float]:
    """The closest points of two lines and the sine of the angle between them."""
    w = p1 - p2
    b = float(d1 @ d2)
    den = 1.0 - b * b
    if den < 1e-18:
        raise DegenerateGeometryError("the two lines are parallel and do not intersect.")
    d, e = float(d1 @ w), float(d2 @ w)
    s = (b * e - d) / den
    t = (e - b * d) / den
    return p1 + s * d1, p2 + t * d2, math.sqrt(den)


def construct(ctype: str, how: str, els: list[Element], x_hint: np.ndarray) -> Element:
    """A constructed feature.

    Parameters
    ----------
    ctype : str
        ``POINT``, ``LINE``, ``PLANE`` or ``CIRCLE``.
    how : str
        ``BF`` (best fit through the features' locations), ``INTOF`` (intersection),
        ``PROJCT`` (projection of the first onto the second), ``MIDPT``, ``MIDLI``,
        ``MIDPL`` (mid-point, mid-line, mid-plane of two features).
    els : list of Element
        The features, in machine coordinates.
    """
    if how == "BF":
        pts = np.array([location(e) for e in els], dtype=float)
        return _best_fit(ctype, pts, els, x_hint)
    a, b = els
    if how == "INTOF":
        return _intersection(ctype, a, b)
    if how == "PROJCT":
        return _projection(ctype, a, b)
    if how == "MIDPT":
        return Point(0.5 * (location(a) + location(b)), None)
    if how == "MIDLI":
        la, lb = _as_line(a), _as_line(b)
        d = unit(la[1] + orient(lb[1], la[1]), "the mid-line's direction")
        foot = lb[0] + float((la[0] - lb[0]) @ lb[1]) * lb[1]
        return Line(0.5 * (la[0] + foot), d, None)
    # MIDPL
    n = unit(a.normal + orient(b.normal, a.normal), "the mid-plane's normal")
    foot = a.point - float((a.point - b.point) @ b.normal) * b.normal
    return Plane(0.5 * (a.point + foot), n)


def _best_fit(ctype: str, pts: np.ndarray, els: list[Element], x_hint) -> Element:
    need = {"POINT": 1, "LINE": 2, "PLANE": 3, "CIRCLE": 3}[ctype]
    if len(pts) < need:
        raise DegenerateGeometryError(f"a best-fit {ctype} needs at least {need} "
                                      f"features, got {len(pts)}.")
    ref = next((v for v in (vector_of(e) for e in els) if v is not None), None)
    if ctype == "POINT":
        return Point(pts.mean(axis=0), None)
    if ctype == "LINE":
        if len(pts) == 2:
            return Line(pts[0].copy(), unit(pts[1] - pts[0], "the line"), None)
        fit = fit_line(pts)
        return Line(np.asarray(fit.point, dtype=float),
                    orient(unit(np.asarray(fit.direction, dtype=float)), pts[-1] - pts[0]),
                    None, None, fit)
    if ctype == "PLANE":
        fit = fit_plane(pts)
        return Plane(np.asarray(fit.point, dtype=float),
                     orient(np.asarray(fit.normal, dtype=float), ref), None, fit)
    if len(pts) == 3:
        normal = unit(cross(pts[1] - pts[0], pts[2] - pts[0]), "the circle's plane")
    else:
        normal = np.asarray(fit_plane(pts).normal, dtype=float)
    normal = orient(normal, ref)
    centroid = pts.mean(axis=0)
    uv, u, v = _in_plane(pts, normal, centroid, x_hint)
    fit = fit_circle(uv)
    return Circle(centroid + fit.center[0] * u + fit.center[1] * v, normal,
                  float(fit.radius), None, fit)


def _intersection(ctype: str, a: Element, b: Element) -> Element:
    if ctype == "LINE":
        if not (isinstance(a, Plane) and isinstance(b, Plane)):
            raise DegenerateGeometryError("an intersection line is made from two planes.")
        d = cross(a.normal, b.normal)
        if float(d @ d) < 1e-18:
            raise DegenerateGeometryError("the two planes are parallel and do not meet.")
        d = unit(d)
        # The point of the line nearest to the first plane's point.
        m = np.array([a.normal, b.normal, d])
        rhs = np.array([a.normal @ a.point, b.normal @ b.point, d @ a.point])
        return Line(np.linalg.solve(m, rhs), d, None)
    if isinstance(a, Plane) and _as_line(b) is not None:
        a, b = b, a
    la = _as_line(a)
    if la is not None and isinstance(b, Plane):
        den = float(la[1] @ b.normal)
        if abs(den) < 1e-12:
            raise DegenerateGeometryError("the line is parallel to the plane and does not "
                                          "meet it.")
        t = float((b.point - la[0]) @ b.normal) / den
        return Point(la[0] + t * la[1], None)
    lb = _as_line(b)
    if la is None or lb is None:
        raise DegenerateGeometryError(f"an intersection point is made from two lines or a "
                                      f"line and a plane, not a {a.kind} and a {b.kind}.")
    qa, qb, _ = _closest_points(la[0], la[1], lb[0], lb[1])
    return Point(0.5 * (qa + qb), None)


def _projection(ctype: str, a: Element, onto: Element) -> Element:
    if ctype == "LINE":
        la = _as_line(a)
        if la is None or not isinstance(onto, Plane):
            raise DegenerateGeometryError("a projected line is a line projected onto a "
                                          "plane.")
        n = onto.normal
        d = la[1] - float(la[1] @ n) * n
        p = la[0] - float((la[0] - onto.point) @ n) * n
        return Line(p, unit(d, "the projected line (perpendicular to the plane)"), n.copy())
    p = location(a)
    if isinstance(onto, Plane):
        return Point(p - float((p - onto.point) @ onto.normal) * onto.normal, None)
    lo = _as_line(onto)
    if lo is None:
        raise DegenerateGeometryError(f"a point is projected onto a plane or a line, not a "
                                      f"{onto.kind}.")
    return Point(lo[0] + float((p - lo[0]) @ lo[1]) * lo[1], None)


# --- distances and angles ------------------------------------------------------------------

def _radius(el: Element) -> float:
    return float(getattr(el, "radius", 0.0) or 0.0)


def distance_between(a: Element, b: Element, mode: str = "AVG") -> float:
    """The distance between two features (3-D); MIN and MAX take off or add the radii."""
    if isinstance(b, Plane) and not isinstance(a, Plane):
        a, b = b, a
    if isinstance(a, Plane):
        if isinstance(b, Plane):
            d = abs(float((b.point - a.point) @ a.normal))
        else:
            d = abs(float((location(b) - a.point) @ a.normal))
    else:
        la, lb = _as_line(a), _as_line(b)
        if la is not None and lb is not None:
            theta = float(angle_between_vectors(la[1], lb[1]))
            if min(theta, math.pi - theta) <= math.radians(1.0):
                # Nearly parallel: the mean distance of each line's point to the other.
                d = float(distance_between_lines(la, lb))
            else:
                d = abs(float((lb[0] - la[0]) @ unit(cross(la[1], lb[1]))))
        elif la is not None or lb is not None:
            (p0, dl), other = (la, b) if la is not None else (lb, a)
            w = location(other) - p0
            w = w - float(w @ dl) * dl
            d = math.sqrt(float(w @ w))
        else:
            w = location(b) - location(a)
            d = math.sqrt(float(w @ w))
    radii = _radius(a) + _radius(b)
    if mode == "MIN":
        return d - radii
    if mode == "MAX":
        return d + radii
    return d


def angle_between(a: Element, b: Element) -> float:
    """The angle between two features' directions, radians (0 to pi)."""
    va, vb = vector_of(a), vector_of(b)
    if va is None or vb is None:
        bad = a if va is None else b
        raise DegenerateGeometryError(f"a {bad.kind} has no direction for an angle.")
    return float(angle_between_vectors(va, vb))


# --- coordinate systems ----------------------------------------------------------------------

def as_datum(el: Element, label: str):
    """A DATDEF'd feature as an established datum: the feature as the program fitted it.

    DMIS associates a datum by the feature's own GEOALG (that is its semantics), so the
    fitted element is the datum: a plane by its point and normal, a line, cylinder or
    cone by its axis, a point, circle or sphere by its centre (with the direction it
    carries, for XDIR-like words).
    """
    from ..gdt import Datum

    if isinstance(el, Plane):
        return Datum.from_geometry("plane", el.point, el.normal, label=label,
                                   feature=el.kind)
    line = _as_line(el)
    if line is not None:
        kind = "line" if isinstance(el, Line) else "axis"
        return Datum.from_geometry(kind, line[0], line[1], label=label, feature=el.kind)
    return Datum.from_geometry("point", location(el), vector_of(el), label=label,
                               feature=el.kind)


def datum_frame(current: Alignment, specs: list[tuple[Element, list[str]]],
                labels: list[str] | None = None) -> Alignment:
    """The coordinate system that datums fix (``DATSET``), by ``gmpc.gdt.frame_from_datums``.

    Parameters
    ----------
    current : Alignment
        The coordinate system in force; it gives what the datums leave free.
    specs : list of (Element, list of str)
        Each datum with its words: ``XDIR``, ``-YDIR``, ... (the first sets that axis
        along the datum's direction, the second sets its axis from the datum's
        direction made perpendicular to the first) and ``XORIG``, ``YORIG``, ``ZORIG``
        (the origin along that axis is where the datum lies).
    labels : list of str, optional
        The datum letters, for messages.
    """
    from ..gdt import frame_from_datums

    datums, directions, origins = [], [], []
    for k, (el, words) in enumerate(specs):
        d = as_datum(el, labels[k] if labels else str(k + 1))
        dirs = [w[:-3].lower() for w in words if w.endswith("DIR")]
        origins.append("".join(w[0].lower() for w in words if w.endswith("ORIG")))
        datums.append(d)
        directions.append(dirs[0] if dirs else None)
        for extra in dirs[1:]:  # a second DIR word on the same datum
            datums.append(d)
            directions.append(extra)
            origins.append("")
    frame = frame_from_datums(datums, directions=directions, origins=origins,
                              start=(current.origin, current.rot.T))
    return Alignment(frame.rotation.T, frame.origin)


def translate(current: Alignment, axis: str, to: np.ndarray) -> Alignment:
    """The system with its origin moved along `axis` to the machine point `to`."""
    e = current.rot[:, _AXES[axis]]
    o = current.origin + float((to - current.origin) @ e) * e
    return Alignment(current.rot, o)


def rotate(current: Alignment, axis: str, angle: float) -> Alignment:
    """The system turned by `angle` (radians, right-handed) about its own `axis`."""
    i = _AXES[axis]
    j, k = (i + 1) % 3, (i + 2) % 3
    c, s = math.cos(angle), math.sin(angle)
    r = current.rot.copy()
    ej, ek = r[:, j].copy(), r[:, k].copy()
    r[:, j] = c * ej + s * ek
    r[:, k] = -s * ej + c * ek
    return Alignment(r, current.origin)
