"""Where to put the hits: arcs, lines, grids and low-discrepancy sets on faces.

Angles are radians. Equal arcs space n hits sweep/n apart from the start angle; inclusive
arcs run from the start angle to the end angle inclusive, like AVAIL's AUTO/CIR, so a
0-360 degree sweep repeats its first hit. Faces are shapely polygons and may have holes;
a margin keeps every hit that far inside the outline and away from the holes.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import shapely

from .._limits import current_budget
from .._validation import (
    as_vector,
    check_finite_real,
    check_int,
    check_nonnegative,
    check_option,
    check_positive,
)
from ..errors import DegenerateGeometryError, InvalidInputError
from ._faces import as_face

__all__ = [
    "ARC_LAYOUTS",
    "LINE_LAYOUTS",
    "FACE_LAYOUTS",
    "arc_angles",
    "circle_points",
    "line_positions",
    "line_points",
    "hammersley",
    "halton",
    "grid_points",
    "face_points",
]

ARC_LAYOUTS = ("equal", "inclusive", "jittered", "random")
LINE_LAYOUTS = ("equal", "inclusive", "jittered", "random")
FACE_LAYOUTS = ("hammersley", "halton", "random")


def _unit_layout(n: int, layout: str, rng: Any, *, centred: bool) -> np.ndarray:
    """Positions in [0, 1] of n hits for the one-dimensional layouts."""
    k = np.arange(n, dtype=np.float64)
    if layout == "equal":
        return (k + 0.5) / n if centred else k / n
    if layout == "inclusive":
        if n < 2:
            raise InvalidInputError(
                f"n must be at least 2 for the inclusive layout (it places hits at both "
                f"ends), got {n}."
            )
        return k / (n - 1)
    gen = np.random.default_rng(rng)
    if layout == "jittered":
        return (k + gen.random(n)) / n
    return gen.random(n)


def arc_angles(n: int, *, start: float = 0.0, end: float = 2 * math.pi,
               layout: str = "equal", rng: Any = None) -> np.ndarray:
    """Angles (radians) of n hits on an arc.

    Parameters
    ----------
    n : int
        Number of hits, >= 1.
    start, end : float
        The sweep, in radians; ``end`` may be less than ``start`` for a clockwise sweep.
    layout : {"equal", "inclusive", "jittered", "random"}
        ``"equal"``: start + k (end - start)/n, k = 0..n-1; ``"inclusive"``: start +
        k (end - start)/(n - 1), from start to end inclusive (AUTO/CIR); ``"jittered"``:
        one uniform hit in each of n equal cells; ``"random"``: n independent uniform
        hits.
    rng : int, numpy.random.Generator or None
        Randomness for the jittered and random layouts.

    Returns
    -------
    numpy.ndarray
        Shape (n,).
    """
    n = check_int(n, name="n", minimum=1)
    start = check_finite_real(start, name="start")
    end = check_finite_real(end, name="end")
    if start == end:
        raise InvalidInputError(f"end ({end!r}) must differ from start ({start!r}).")
    layout = check_option(layout, name="layout", choices=ARC_LAYOUTS)
    return start + (end - start) * _unit_layout(n, layout, rng, centred=False)


def _plane_basis(normal: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    n = normal / np.linalg.norm(normal)
    helper = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    u = np.cross(n, helper)
    u /= np.linalg.norm(u)
    return u, np.cross(n, u)


def circle_points(n: int, *, center: Any, radius: float, start: float = 0.0,
                  end: float = 2 * math.pi, layout: str = "equal",
                  normal: Any = None, rng: Any = None) -> np.ndarray:
    """Coordinates of n hits on a circle (see :func:`arc_angles` for the layouts).

    Parameters
    ----------
    n : int
        Number of hits.
    center : array_like
        (x, y) or (x, y, z).
    radius : float
        The circle's radius, > 0.
    start, end : float
        The sweep in radians, measured from +x (or, in 3-D, from the first in-plane
        axis) toward +y.
    layout : str
        As in :func:`arc_angles`.
    normal : array_like, optional
        The circle's plane normal for a 3-D centre; default (0, 0, 1). For the default
        the angle is measured from +x toward +y.
    rng : int, numpy.random.Generator or None
        Randomness for the jittered and random layouts.

    Returns
    -------
    numpy.ndarray
        Shape (n, 2) or (n, 3).
    """
    c = as_vector(center, name="center", size=(2, 3))
    radius = check_positive(radius, name="radius")
    theta = arc_angles(n, start=start, end=end, layout=layout, rng=rng)
    if c.size == 2:
        if normal is not None:
            raise InvalidInputError("normal applies to a 3-D center, got a 2-D center.")
        return c + radius * np.column_stack([np.cos(theta), np.sin(theta)])
    if normal is None:
        u, v = np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])
    else:
        nv = as_vector(normal, name="normal", size=3)
        if not np.linalg.norm(nv) > 0:
            raise InvalidInputError(f"normal must not be the zero vector, got {nv.tolist()}.")
        u, v = _plane_basis(nv)
    return c + radius * (np.cos(theta)[:, None] * u + np.sin(theta)[:, None] * v)


def line_positions(n: int, *, length: float, layout: str = "equal",
                   rng: Any = None) -> np.ndarray:
    """Positions (0 to length) of n hits along a line.

    ``"equal"`` puts them at cell centres (k + 1/2) length/n; ``"inclusive"`` at
    k length/(n - 1), both ends included; ``"jittered"`` one uniform hit per cell;
    ``"random"`` n independent uniform hits.
    """
    n = check_int(n, name="n", minimum=1)
    length = check_positive(length, name="length")
    layout = check_option(layout, name="layout", choices=LINE_LAYOUTS)
    return length * _unit_layout(n, layout, rng, centred=True)


def line_points(n: int, *, start: Any, end: Any, layout: str = "equal",
                rng: Any = None) -> np.ndarray:
    """Coordinates of n hits on the segment from `start` to `end` (2-D or 3-D).

    The layouts are those of :func:`line_positions`.
    """
    a = as_vector(start, name="start", size=(2, 3))
    b = as_vector(end, name="end", size=a.size)
    span = float(np.linalg.norm(b - a))
    if span == 0:
        raise DegenerateGeometryError("start and end coincide; a line needs two points.")
    s = line_positions(n, length=span, layout=layout, rng=rng) / span
    return a + s[:, None] * (b - a)


def _radical_inverse(i: np.ndarray, base: int) -> np.ndarray:
    out = np.zeros(i.shape, dtype=np.float64)
    f = 1.0 / base
    i = i.copy()
    while np.any(i > 0):
        out += f * (i % base)
        i //= base
        f /= base
    return out


def hammersley(n: int, *, centred: bool = False) -> np.ndarray:
    """The n-point Hammersley set in the unit square: ((k + 1/2)/n, phi_2(k)).

    phi_2 is the base-2 radical inverse (van der Corput). With ``centred=True`` the
    second coordinate moves up half its finest dyadic step, 2^-(b+1) with 2^b >= n,
    so that no point lies on the square's edge (as :func:`face_points` needs).
    """
    n = check_int(n, name="n", minimum=1)
    k = np.arange(n)
    y = _radical_inverse(k, 2)
    if centred:
        y = y + 0.5 ** (max(1, math.ceil(math.log2(n))) + 1)
    return np.column_stack([(k + 0.5) / n, y])


def halton(n: int, *, skip: int = 1) -> np.ndarray:
    """The first n points of the 2-D Halton sequence (bases 2 and 3), unscrambled.

    `skip` leading points are dropped; the default drops the corner point (0, 0).
    """
    n = check_int(n, name="n", minimum=1)
    skip = check_int(skip, name="skip", minimum=0)
    k = np.arange(skip, skip + n)
    return np.column_stack([_radical_inverse(k, 2), _radical_inverse(k, 3)])


def _usable(face: Any, margin: float):
    geom = as_face(face)
    if margin > 0:
        geom = geom.buffer(-margin)
        if geom.is_empty or geom.area <= 0:
            raise InvalidInputError(
                f"margin ({margin!r}) leaves no room on the face for any hit."
            )
    return geom


def _inside(geom, pts: np.ndarray) -> np.ndarray:
    return shapely.contains_xy(geom, pts[:, 0], pts[:, 1])


def grid_points(face: Any, *, spacing: float | None = None,
                shape: tuple[int, int] | None = None, margin: float = 0.0) -> np.ndarray:
    """Grid nodes on a face: cell centres of a grid over its bounding box, kept if inside.

    Parameters
    ----------
    face : shapely Polygon, (width, height) or (n, 2) outline
        The face (holes allowed).
    spacing : float, optional
        The grid pitch, the same in x and y.
    shape : (int, int), optional
        Numbers of columns and rows instead of a pitch.
    margin : float
        Keep every node at least this far inside the face (for example the probe
        radius plus a clearance).

    Returns
    -------
    numpy.ndarray
        Shape (k, 2), row by row from the lowest y.
    """
    margin = check_nonnegative(margin, name="margin")
    geom = _usable(face, margin)
    x0, y0, x1, y1 = geom.bounds
    if (spacing is None) == (shape is None):
        raise InvalidInputError("grid_points needs exactly one of spacing and shape.")
    if spacing is not None:
        spacing = check_positive(spacing, name="spacing")
        # the grid's size is known before it is made: refuse a grid over the budget
        wide, high = (x1 - x0) / spacing, (y1 - y0) / spacing
        current_budget().check_points(max(1.0, wide) * max(1.0, high),
                                      what=f"a grid of pitch {spacing:g} on a "
                                           f"{x1 - x0:g} x {y1 - y0:g} face")
        nx = max(1, round(wide))
        ny = max(1, round(high))
        xs = (x0 + x1) / 2 + spacing * (np.arange(nx) - (nx - 1) / 2)
        ys = (y0 + y1) / 2 + spacing * (np.arange(ny) - (ny - 1) / 2)
    else:
        if len(shape) != 2:
            raise InvalidInputError(f"shape must be (columns, rows), got {shape!r}.")
        nx = check_int(shape[0], name="shape columns", minimum=1)
        ny = check_int(shape[1], name="shape rows", minimum=1)
        xs = x0 + (x1 - x0) * (np.arange(nx) + 0.5) / nx
        ys = y0 + (y1 - y0) * (np.arange(ny) + 0.5) / ny
    gx, gy = np.meshgrid(xs, ys)
    pts = np.column_stack([gx.ravel(), gy.ravel()])
    return pts[_inside(geom, pts)]


def face_points(face: Any, n: int, *, layout: str = "hammersley", margin: float = 0.0,
                rng: Any = None) -> np.ndarray:
    """Hits spread over a face (holes allowed).

    Parameters
    ----------
    face : shapely Polygon, (width, height) or (n, 2) outline
        The face.
    n : int
        Number of hits, >= 1.
    layout : {"hammersley", "halton", "random"}
        ``"hammersley"``: the centred Hammersley set of the bounding box whose points
        on the face number n (the set size is searched for; on a rectangle it is n);
        ``"halton"``: the first n Halton points of the bounding box that fall on the
        face; ``"random"``: n independent uniform points on the face.
    margin : float
        Keep every hit at least this far inside the face.
    rng : int, numpy.random.Generator or None
        Randomness for the random layout.

    Returns
    -------
    numpy.ndarray
        Shape (n, 2).
    """
    n = check_int(n, name="n", minimum=1)
    layout = check_option(layout, name="layout", choices=FACE_LAYOUTS)
    margin = check_nonnegative(margin, name="margin")
    geom = _usable(face, margin)
    x0, y0, x1, y1 = geom.bounds
    lo = np.array([x0, y0])
    span = np.array([x1 - x0, y1 - y0])
    fill = geom.area / float(span[0] * span[1])
    if layout == "hammersley":
        return _hammersley_on(geom, n, lo, span, fill)
    if layout == "halton":
        out = np.empty((0, 2))
        skip = 1
        while out.shape[0] < n:
            batch = max(64, int(1.2 * (n - out.shape[0]) / fill) + 8)
            pts = lo + span * halton(batch, skip=skip)
            skip += batch
            out = np.vstack([out, pts[_inside(geom, pts)]])
        return out[:n]
    return random_face_points(geom, n, rng=np.random.default_rng(rng), lo=lo, span=span)


def _hammersley_on(geom, n: int, lo: np.ndarray, span: np.ndarray, fill: float) -> np.ndarray:
    guess = max(n, int(round(n / fill)))
    best = None
    # The count inside changes by small steps with the set size; search around the guess.
    for m in range(max(n, guess - 2 * int(math.sqrt(guess)) - 4), 4 * guess + 16):
        pts = lo + span * hammersley(m, centred=True)
        pts = pts[_inside(geom, pts)]
        if pts.shape[0] == n:
            return pts
        if pts.shape[0] > n and best is None:
            best = pts
        if best is not None and pts.shape[0] > n + 2 * math.sqrt(n) + 4:
            break
    # No set size gives exactly n on this face: thin the nearest larger set evenly.
    keep = np.round(np.linspace(0, best.shape[0] - 1, n)).astype(int)
    return best[keep]


def random_face_points(geom, n: int, *, rng: np.random.Generator,
                       lo: np.ndarray | None = None,
                       span: np.ndarray | None = None) -> np.ndarray:
    """Independent uniform points on a shapely face, by rejection from its box."""
    if lo is None or span is None:
        x0, y0, x1, y1 = geom.bounds
        lo, span = np.array([x0, y0]), np.array([x1 - x0, y1 - y0])
    fill = geom.area / float(span[0] * span[1])
    out = np.empty((0, 2))
    while out.shape[0] < n:
        batch = int(1.2 * (n - out.shape[0]) / fill) + 16
        pts = lo + span * rng.random((batch, 2))
        out = np.vstack([out, pts[_inside(geom, pts)]])
    return out[:n]
