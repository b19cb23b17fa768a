"""Faces (shapely polygons, possibly with holes) and the defect shapes placed on them."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import shapely
from shapely.geometry import MultiPolygon, Polygon, box

from .._validation import check_option, check_positive
from ..errors import InvalidInputError

__all__ = ["as_face", "defect_polygon", "erode", "DEFECT_SHAPES", "DISK_VERTICES"]

DEFECT_SHAPES = ("disk", "square")

# A disk defect is a regular polygon with this many vertices and the disk's area.
DISK_VERTICES = 128


def as_face(face: Any, *, name: str = "face") -> Polygon | MultiPolygon:
    """A face as a valid shapely polygon.

    Accepts a shapely ``Polygon``/``MultiPolygon`` (outline and holes), a pair
    ``(width, height)`` meaning the rectangle [0, width] x [0, height], or an (n, 2)
    array of outline vertices.
    """
    if isinstance(face, Polygon | MultiPolygon):
        geom = face
    else:
        try:
            arr = np.asarray(face, dtype=np.float64)
        except (TypeError, ValueError):
            arr = None
        if arr is not None and arr.shape == (2,):
            w = check_positive(float(arr[0]), name=f"{name} width")
            h = check_positive(float(arr[1]), name=f"{name} height")
            geom = box(0.0, 0.0, w, h)
        elif arr is not None and arr.ndim == 2 and arr.shape[1] == 2 and arr.shape[0] >= 3:
            if not np.isfinite(arr).all():
                raise InvalidInputError(f"{name} outline must be finite numbers.")
            geom = Polygon(arr)
        else:
            raise InvalidInputError(
                f"{name} must be a shapely Polygon, a (width, height) pair or an (n, 2) "
                f"array of outline vertices, got {type(face).__name__}."
            )
    if geom.is_empty or not geom.is_valid or geom.area <= 0:
        why = shapely.is_valid_reason(geom) if not geom.is_empty else "empty"
        raise InvalidInputError(f"{name} must be a valid polygon of positive area ({why}).")
    return geom


def defect_polygon(area: float, shape: str) -> Polygon:
    """The defect as a polygon centred on the origin, of exactly `area`."""
    area = check_positive(area, name="defect_area")
    shape = check_option(shape, name="defect_shape", choices=DEFECT_SHAPES)
    if shape == "square":
        h = math.sqrt(area) / 2.0
        return box(-h, -h, h, h)
    n = DISK_VERTICES
    # circumradius of the regular n-gon whose area is `area`
    radius = math.sqrt(2.0 * area / (n * math.sin(2.0 * math.pi / n)))
    angles = np.arange(n) * (2.0 * math.pi / n)
    return Polygon(np.column_stack([radius * np.cos(angles), radius * np.sin(angles)]))


def _rings(face: Polygon | MultiPolygon):
    parts = face.geoms if isinstance(face, MultiPolygon) else (face,)
    for part in parts:
        yield part.exterior
        yield from part.interiors


def erode(face: Polygon | MultiPolygon, defect: Polygon) -> Polygon | MultiPolygon:
    """Where the defect's centre can lie with the whole defect on the face.

    For a convex defect D symmetric about its centre, c + D lies inside F exactly when
    c is in F and c + D meets no boundary segment s of F, that is c is outside every
    hull(s + D). The result is exact for polygonal F and D.
    """
    verts = np.asarray(defect.exterior.coords)[:-1]
    m = verts.shape[0]
    hulls = []
    for ring in _rings(face):
        c = np.asarray(ring.coords)
        a, b = c[:-1], c[1:]
        pts = np.concatenate([a[:, None, :] + verts[None], b[:, None, :] + verts[None]], axis=1)
        k = pts.shape[0]
        multi = shapely.multipoints(pts.reshape(-1, 2), indices=np.repeat(np.arange(k), 2 * m))
        hulls.append(shapely.convex_hull(multi))
    swept = shapely.union_all(np.concatenate(hulls))
    return face.difference(swept)
