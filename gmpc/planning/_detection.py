"""Detection probabilities of a defect by a layout of hits.

Everything follows from the law of K, the number of hits that land on the defect when it
is dropped uniformly at random on the feature (wholly on the feature). With q the chance
that one hit on the defect clears the threshold, the defect is found with probability
1 - G(1 - q), where G(z) = E[z^K] is K's probability generating function; a purely
geometric defect has q = 1 and P = 1 - G(0) = P(K >= 1).

G is exact for every layout:

- circle, equal spacing (random phase): K is floor(t) or floor(t) + 1, t = N theta/360;
- independent uniform hits: K is binomial(N, f), f the defect's share of the feature;
- jittered (one uniform hit per cell): the cells' hits are independent, so G is the
  average over the defect's position of prod_j (1 - a_j + a_j z), a_j the share of cell
  j it covers; the integrand is a polynomial of degree <= 2 between breakpoints, so
  3-point Gauss-Legendre on each piece is exact;
- any fixed set of hits (inclusive arcs, lines, grids, Hammersley, Halton, user hits):
  the measure of defect positions covering exactly k hits, by an interval sweep on
  circles and lines and by a shapely arrangement on faces.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import shapely
from scipy import special

from .._validation import (
    as_points,
    as_sample,
    check_finite_real,
    check_nonnegative,
    check_option,
    check_positive,
)
from ..errors import InvalidInputError
from ._faces import as_face, defect_polygon, erode
from ._layouts import (
    ARC_LAYOUTS,
    FACE_LAYOUTS,
    LINE_LAYOUTS,
    face_points,
    grid_points,
    line_positions,
)

__all__ = [
    "FEATURES",
    "LAYOUTS",
    "Spec",
    "make_spec",
    "HitModel",
    "hit_model",
    "count_law",
    "detection_probability",
    "layout_hits",
]

FEATURES = ("circle", "line", "plane")
LAYOUTS = {
    "circle": ARC_LAYOUTS,
    "line": LINE_LAYOUTS,
    "plane": ("grid", *FACE_LAYOUTS),
}
DETERMINISTIC = {"circle": ("equal", "inclusive"), "line": ("equal", "inclusive"),
                 "plane": ("grid", "hammersley", "halton")}
MIN_POINTS = {"circle": 3, "line": 2, "plane": 3}
_GL3 = np.polynomial.legendre.leggauss(3)


@dataclass(frozen=True)
class Spec:
    """A feature with the smallest defect to detect (internal, validated)."""

    feature: str
    fraction: float  # the defect's share of the feature: theta/360, w/L or a/A
    cone_angle: float | None = None  # degrees
    defect_width: float | None = None
    length: float | None = None
    defect_area: float | None = None
    defect_shape: str | None = None
    face: Any = None
    defect: Any = None  # polygon centred on the origin
    placements: Any = None  # where the defect's centre can lie (face eroded by it)

    def describe(self) -> str:
        """The defect in words."""
        if self.feature == "circle":
            return f"a defect spanning {self.cone_angle:g} deg of the circle"
        if self.feature == "line":
            return f"a defect {self.defect_width:g} long on a line {self.length:g} long"
        return (f"a {self.defect_shape} defect of area {self.defect_area:g} on a face of "
                f"area {self.face.area:g}")


def _unused(feature: str, **given: Any) -> None:
    for name, value in given.items():
        if value is not None:
            raise InvalidInputError(f"{name} does not apply to a {feature}; got {value!r}.")


def make_spec(feature: str, *, cone_angle: float | None = None,
              defect_width: float | None = None, length: float | None = None,
              defect_area: float | None = None, face: Any = None,
              defect_shape: str = "disk") -> Spec:
    """Validate the feature and its smallest defect."""
    feature = check_option(feature, name="feature", choices=FEATURES)
    if feature != "plane" and defect_shape != "disk":
        raise InvalidInputError(f"defect_shape applies to planes, not to a {feature}; got "
                                f"{defect_shape!r}.")
    if feature == "circle":
        _unused("circle", defect_width=defect_width, length=length,
                defect_area=defect_area, face=face)
        if cone_angle is None:
            raise InvalidInputError("cone_angle (degrees) is required for a circle.")
        theta = check_finite_real(cone_angle, name="cone_angle")
        if not 0.0 < theta <= 360.0:
            raise InvalidInputError(
                f"cone_angle must lie in (0, 360] degrees, got {cone_angle!r}."
            )
        return Spec(feature=feature, fraction=theta / 360.0, cone_angle=theta)
    if feature == "line":
        _unused("line", cone_angle=cone_angle, defect_area=defect_area, face=face)
        if defect_width is None or length is None:
            raise InvalidInputError("defect_width and length are both required for a line.")
        w = check_positive(defect_width, name="defect_width")
        L = check_positive(length, name="length")
        if not w < L:
            raise InvalidInputError(
                f"defect_width ({defect_width!r}) must be less than length ({length!r})."
            )
        return Spec(feature=feature, fraction=w / L, defect_width=w, length=L)
    _unused("plane", cone_angle=cone_angle, defect_width=defect_width, length=length)
    if defect_area is None or face is None:
        raise InvalidInputError("defect_area and face are both required for a plane.")
    geom = as_face(face)
    poly = defect_polygon(defect_area, defect_shape)
    placements = erode(geom, poly)
    shapely.prepare(placements)  # it is intersected with every hit region
    if placements.is_empty or placements.area <= 0:
        raise InvalidInputError(
            f"a {defect_shape} defect of area {defect_area!r} does not fit on the face."
        )
    return Spec(feature=feature, fraction=float(defect_area) / geom.area,
                defect_area=float(defect_area),
                defect_shape=check_option(defect_shape, name="defect_shape",
                                          choices=("disk", "square")),
                face=geom, defect=poly, placements=placements)


@dataclass(frozen=True)
class HitModel:
    """What one hit reports: q on the defect, a false alarm p elsewhere."""

    on_defect: float  # q: a hit on the defect clears the threshold
    false_alarm: float  # a hit on a perfect surface clears it
    depth: float | None
    noise: float
    threshold: float | None


def hit_model(depth: float | None = None, noise: float | None = None,
              threshold: float | None = None) -> HitModel:
    """The per-hit probabilities for a defect of `depth` against probe noise `noise`.

    A hit reads deviation + e with e ~ N(0, noise^2) and flags when the reading exceeds
    `threshold` (default 3 noise): q = Phi((depth - threshold)/noise) on the defect and
    Phi(-threshold/noise) on a perfect surface. Without a depth the defect is
    geometric: every hit on it finds it.
    """
    if depth is None:
        if noise is not None or threshold is not None:
            raise InvalidInputError("noise and threshold need a defect depth; got no depth.")
        return HitModel(on_defect=1.0, false_alarm=0.0, depth=None, noise=0.0,
                        threshold=None)
    depth = check_positive(depth, name="depth")
    noise = 0.0 if noise is None else check_nonnegative(noise, name="noise")
    thr = 3.0 * noise if threshold is None else check_nonnegative(threshold,
                                                                  name="threshold")
    if noise == 0.0:
        q = 1.0 if depth > thr else 0.0
        fa = 0.0
    else:
        q = float(special.ndtr((depth - thr) / noise))
        fa = float(special.ndtr(-thr / noise))
    return HitModel(on_defect=q, false_alarm=fa, depth=depth, noise=noise, threshold=thr)


def _snap(t: float) -> float:
    """Round t to an integer when it is one up to rounding (N theta/360 = 1.0000000002)."""
    r = round(t)
    return float(r) if abs(t - r) <= 1e-12 * max(1.0, abs(t)) else t


# --- generating functions -------------------------------------------------------------

def _equal_pgf(t: float) -> Callable[[float], float]:
    t = _snap(t)
    m = math.floor(t)
    f = t - m
    return lambda z: (1.0 - f) * z**m + f * z ** (m + 1)


def _binomial_pgf(n: int, f: float) -> Callable[[float], float]:
    return lambda z: (1.0 - f * (1.0 - z)) ** n


def _stratified_pgf(t: float, cells: int, *, periodic: bool) -> Callable[[float], float]:
    """G for one uniform hit per unit cell, the defect covering [u, u + t) in cell units.

    Periodic (a circle of `cells` cells): u is uniform on [0, 1). Otherwise (a line of
    `cells` cells): u is uniform on [0, cells - t].
    """
    t = _snap(t)
    top = 1.0 if periodic else cells - t
    if top <= 0.0:  # the defect fills the line: every placement covers every cell
        return lambda z: z**cells
    # the integrand changes form where u or u + t crosses a cell boundary
    k = np.arange(0, math.ceil(top + t) + 2, dtype=np.float64)
    bps = np.unique(np.clip(np.concatenate([k, k - t, [0.0, top]]), 0.0, top))
    a, b = bps[:-1], bps[1:]
    x, w = _GL3
    nodes = ((a + b)[:, None] / 2 + (b - a)[:, None] / 2 * x[None]).ravel()
    weights = ((b - a)[:, None] / 2 * w[None]).ravel() / top
    c0 = np.floor(nodes)
    a0 = np.minimum(c0 + 1.0 - nodes, t)
    rest = t - a0
    m = np.floor(rest)
    a_last = rest - m
    wraps = np.zeros(nodes.shape, dtype=bool)
    if periodic:
        wraps = (1 + m + (a_last > 0)) > cells

    def pgf(z: float) -> float:
        one_minus = 1.0 - z
        vals = np.where(
            wraps,
            (1.0 - (a0 + a_last) * one_minus) * z**m,
            (1.0 - a0 * one_minus) * z**m * (1.0 - a_last * one_minus),
        )
        return float(np.sum(weights * vals))

    return pgf


def _sweep_law(starts: np.ndarray, ends: np.ndarray, lo: float, hi: float):
    """Lengths of [lo, hi] covered by exactly k of the intervals [starts, ends]."""
    s = np.clip(starts, lo, hi)
    e = np.clip(ends, lo, hi)
    keep = e > s
    s, e = np.sort(s[keep]), np.sort(e[keep])
    bps = np.unique(np.concatenate([[lo, hi], s, e]))
    mids = 0.5 * (bps[:-1] + bps[1:])
    counts = np.searchsorted(s, mids, side="right") - np.searchsorted(e, mids, side="right")
    return np.diff(bps), counts


def _discrete_pgf(measures: np.ndarray, counts: np.ndarray,
                  total: float) -> Callable[[float], float]:
    weights = measures / total
    return lambda z: float(np.sum(weights * np.power(z, counts)))


def _circle_hits_pgf(angles: np.ndarray, fraction: float) -> Callable[[float], float]:
    s = np.mod(angles / (2.0 * math.pi), 1.0)
    # hit s lies in the defect [u, u + f) exactly when u is in (s - f, s], modulo 1
    start = s - fraction
    wrapped = start < 0
    starts = np.concatenate([np.where(wrapped, start + 1.0, start), np.zeros(wrapped.sum())])
    ends = np.concatenate([np.where(wrapped, 1.0, s), s[wrapped]])
    lengths, counts = _sweep_law(starts, ends, 0.0, 1.0)
    return _discrete_pgf(lengths, counts, 1.0)


def _line_hits_pgf(x: np.ndarray, spec: Spec) -> Callable[[float], float]:
    top = spec.length - spec.defect_width
    # hit x lies in the defect [u, u + w] exactly when u is in [x - w, x]
    lengths, counts = _sweep_law(x - spec.defect_width, x, 0.0, top)
    return _discrete_pgf(lengths, counts, top)


def _plane_hits_pgf(pts: np.ndarray, spec: Spec) -> Callable[[float], float]:
    total = spec.placements.area
    if pts.shape[0] == 0:
        return lambda z: 1.0
    # hit x lies in the defect c + D exactly when c is in x - D = x + D (D is symmetric)
    polys = shapely.intersection(_translated(spec.defect, pts), spec.placements)
    polys = polys[~shapely.is_empty(polys)]
    if polys.size == 0:
        return lambda z: 1.0
    union_area = float(shapely.union_all(polys).area)
    cache: dict[str, Any] = {}

    def arrangement():
        if "law" not in cache:
            lines = shapely.union_all(shapely.boundary(polys))
            faces = np.asarray(shapely.get_parts(shapely.polygonize([lines])))
            faces = np.asarray(shapely.get_parts(faces))
            reps = shapely.point_on_surface(faces)
            tree = shapely.STRtree(polys)
            idx_face, _ = tree.query(reps, predicate="within")
            counts = np.bincount(idx_face, minlength=faces.size)
            cache["law"] = (shapely.area(faces), counts)
        return cache["law"]

    def pgf(z: float) -> float:
        if z == 0.0:
            return 1.0 - union_area / total
        areas, counts = arrangement()
        covered = np.sum(areas * (1.0 - np.power(z, counts)))
        return 1.0 - float(covered) / total

    return pgf


def _translated(poly, pts: np.ndarray) -> np.ndarray:
    ring = np.asarray(poly.exterior.coords)
    m = ring.shape[0]
    coords = (pts[:, None, :] + ring[None]).reshape(-1, 2)
    rings = shapely.linearrings(coords, indices=np.repeat(np.arange(pts.shape[0]), m))
    return shapely.polygons(rings)


def _grid_shape(geom, n: int) -> tuple[int, int]:
    x0, y0, x1, y1 = geom.bounds
    w, h = x1 - x0, y1 - y0
    nx = max(1, round(math.sqrt(n * w / h)))
    ny = max(1, round(n / nx))
    return nx, ny


def layout_hits(spec: Spec, layout: str, n: int, *, rng: Any = None) -> np.ndarray:
    """The hits of a layout on the spec's feature (angles, positions or (x, y))."""
    if spec.feature == "circle":
        from ._layouts import arc_angles

        return arc_angles(n, layout=layout, rng=rng)
    if spec.feature == "line":
        return line_positions(n, length=spec.length, layout=layout, rng=rng)
    if layout == "grid":
        return grid_points(spec.face, shape=_grid_shape(spec.face, n))
    return face_points(spec.face, n, layout=layout, rng=rng)


def count_law(spec: Spec, layout: str | None, n: int | None,
              hits: np.ndarray | None = None) -> tuple[Callable[[float], float], int]:
    """G(z) = E[z^K] and the number of hits, for a layout of n hits or for given hits."""
    if hits is not None:
        if spec.feature == "plane":
            return _plane_hits_pgf(hits, spec), hits.shape[0]
        if spec.feature == "line":
            return _line_hits_pgf(hits, spec), hits.size
        return _circle_hits_pgf(hits, spec.fraction), hits.size
    f = spec.fraction
    if layout == "random":
        return _binomial_pgf(n, f), n
    if spec.feature == "circle":
        if layout == "equal":
            return _equal_pgf(n * f), n
        if layout == "inclusive":
            # a 0-360 sweep repeats its first hit: N - 1 places, but two readings at 0
            from ._layouts import arc_angles

            return _circle_hits_pgf(arc_angles(n, layout="inclusive"), f), n
        return _stratified_pgf(n * f, n, periodic=True), n
    if spec.feature == "line":
        if layout == "jittered":
            h = spec.length / n
            return _stratified_pgf(spec.defect_width / h, n, periodic=False), n
        return _line_hits_pgf(line_positions(n, length=spec.length, layout=layout), spec), n
    pts = layout_hits(spec, layout, n)
    return _plane_hits_pgf(pts, spec), pts.shape[0]


def check_hits(spec: Spec, hits: Any) -> np.ndarray:
    """Validate explicit hit positions for the spec's feature."""
    if spec.feature == "plane":
        pts = as_points(hits, name="hits", dims=(2,), min_points=1)
        inside = shapely.intersects_xy(spec.face, pts[:, 0], pts[:, 1])
        if not inside.all():
            i = int(np.flatnonzero(~inside)[0])
            raise InvalidInputError(
                f"hits row {i} ({pts[i, 0]:g}, {pts[i, 1]:g}) lies outside the face."
            )
        return pts
    x = as_sample(hits, name="hits", min_size=1)
    if spec.feature == "line" and (x.min() < 0 or x.max() > spec.length):
        i = int(np.flatnonzero((x < 0) | (x > spec.length))[0])
        raise InvalidInputError(
            f"hits value {i} ({x[i]:g}) lies outside the line [0, {spec.length:g}]."
        )
    return x


def check_layout(spec: Spec, layout: str) -> str:
    """Validate a layout name for the spec's feature."""
    try:
        return check_option(layout, name="layout", choices=LAYOUTS[spec.feature])
    except InvalidInputError as exc:
        # "layout (...) must": the CLI rewords the parameter as its flag, --layout
        raise InvalidInputError(f"{str(exc)[:-1]} for a {spec.feature}.") from None


def detection_probability(feature: str, *, n_points: int | None = None,
                          layout: str | None = None, hits: Any = None,
                          cone_angle: float | None = None,
                          defect_width: float | None = None, length: float | None = None,
                          defect_area: float | None = None, face: Any = None,
                          defect_shape: str = "disk", depth: float | None = None,
                          noise: float | None = None,
                          threshold: float | None = None) -> float:
    """The probability that a layout of hits finds the smallest defect.

    Parameters
    ----------
    feature : {"circle", "line", "plane"}
        The feature inspected.
    n_points : int, optional
        Number of hits of `layout` (give this or `hits`).
    layout : str, optional
        Circle and line: ``"equal"`` (the default), ``"inclusive"``, ``"jittered"``,
        ``"random"``; plane: ``"grid"``, ``"hammersley"`` (the default), ``"halton"``,
        ``"random"``.
    hits : array_like, optional
        Explicit hit positions instead: angles in radians (circle), positions from 0 to
        `length` (line) or (x, y) points on the face (plane).
    cone_angle : float
        Circle: the defect's angular width Theta_min in degrees, 0 < Theta <= 360.
    defect_width, length : float
        Line: the defect's width w and the line's length L, 0 < w < L.
    defect_area : float
        Plane: the defect's area a.
    face : shapely Polygon, (width, height) or (n, 2) outline
        Plane: the face (holes allowed).
    defect_shape : {"disk", "square"}
        Plane: the defect's shape (an axis-aligned square, or a disk modelled as a
        regular 128-gon of the same area).
    depth, noise, threshold : float, optional
        A defect of this depth read through probe noise of this standard deviation is
        found by a hit on it with probability Phi((depth - threshold)/noise);
        threshold defaults to 3 noise.

    Returns
    -------
    float
        P(at least one hit on the defect clears the threshold), the defect being
        dropped uniformly on the feature (wholly on it).

    Examples
    --------
    >>> round(detection_probability("circle", cone_angle=5, n_points=36), 4)
    0.5
    >>> round(detection_probability("circle", cone_angle=5, n_points=36,
    ...                             layout="random"), 4)
    0.3961
    """
    spec = make_spec(feature, cone_angle=cone_angle, defect_width=defect_width,
                     length=length, defect_area=defect_area, face=face,
                     defect_shape=defect_shape)
    model = hit_model(depth, noise, threshold)
    if (hits is None) == (n_points is None):
        raise InvalidInputError("detection_probability needs exactly one of n_points and hits.")
    if hits is not None:
        if layout is not None:
            raise InvalidInputError("layout does not apply when hits are given.")
        law, _ = count_law(spec, None, None, check_hits(spec, hits))
    else:
        from .._validation import check_int

        layout = check_layout(spec, layout or default_layout(spec.feature))
        n = check_int(n_points, name="n_points", minimum=1)
        if layout == "inclusive" and n < 2:
            raise InvalidInputError(f"n_points must be at least 2 for the inclusive layout, "
                                    f"got {n}.")
        law, _ = count_law(spec, layout, n)
    return 1.0 - law(1.0 - model.on_defect)


def default_layout(feature: str) -> str:
    """The default layout of a feature."""
    return "hammersley" if feature == "plane" else "equal"
