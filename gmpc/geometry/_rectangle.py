"""Rectangle evaluation from four measured edge lines (thesis §3.5 and Appendix A)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .._results import Result, result
from .._validation import as_points
from ..errors import InvalidInputError
from ._leastsq import line_least_squares
from ._relations import (
    angle_between_vectors,
    distance_between_lines,
    distance_point_point,
    intersect_lines,
)
from ._results import LineFit

__all__ = ["RectangleResult", "evaluate_rectangle"]


@result
class RectangleResult(Result):
    """Corners, diagonals, sides and angles of a measured rectangle.

    The names follow the thesis's Appendix A, with the part aligned so that the front
    edge is the X axis and the front-left corner is the origin (south-west).

    Attributes
    ----------
    origin, sec, nec, nwc : numpy.ndarray
        Corners: south-west (ORIGIN = front x left), south-east (front x right),
        north-east (back x right) and north-west (back x left).
    diagonal_1 : float
        DIAG1, the distance ORIGIN-NEC (Table 3.2's R).
    diagonal_2 : float
        DIAG2, the distance NWC-SEC.
    width : float
        Distance between the front and back edges (Y).
    length : float
        Distance between the left and right edges (X).
    sea : float
        South-east angle, 180 deg - angle(L2, X) with L2 directed SEC -> NWC (radians).
    swa : float
        South-west angle, angle(L1, X) with L1 directed ORIGIN -> NEC (radians).
    squareness : numpy.ndarray
        Interior angle minus 90 deg at ORIGIN, SEC, NEC and NWC (radians); they sum to 0.
    x_axis : numpy.ndarray
        The unit X axis used for the angles.
    """

    origin: np.ndarray
    sec: np.ndarray
    nec: np.ndarray
    nwc: np.ndarray
    diagonal_1: float
    diagonal_2: float
    width: float
    length: float
    sea: float
    swa: float
    squareness: np.ndarray
    x_axis: np.ndarray

    _extra_dict = ("sea_deg", "swa_deg", "squareness_deg")

    @property
    def sea_deg(self) -> float:
        """`sea` in degrees."""
        return math.degrees(self.sea)

    @property
    def swa_deg(self) -> float:
        """`swa` in degrees."""
        return math.degrees(self.swa)

    @property
    def squareness_deg(self) -> np.ndarray:
        """`squareness` in degrees."""
        return np.degrees(self.squareness)


def _edge(obj: Any, name: str) -> LineFit:
    if isinstance(obj, LineFit):
        if obj.point.shape[0] != 2:
            raise InvalidInputError(f"{name} must be a 2-D line, got a 3-D LineFit.")
        return obj
    pts = as_points(obj, name=name, dims=(2,), min_points=2, feature="line")
    return line_least_squares(pts)


def evaluate_rectangle(front: Any, left: Any, back: Any, right: Any, *,
                       x_axis: Any = None) -> RectangleResult:
    """Evaluate a rectangle from its four edges, measured in one plane.

    Parameters
    ----------
    front, left, back, right : LineFit or (n, 2) array
        The edges (Appendix A's FORX, FORY, P_X and P_Y). Point arrays are fitted by
        least squares.
    x_axis : array_like, optional
        The X axis for SEA and SWA. Defaults to the front edge's direction, oriented
        from the left edge toward the right edge (Appendix A's part alignment).

    Returns
    -------
    RectangleResult
    """
    f, lft, b, r = (_edge(front, "front"), _edge(left, "left"),
                    _edge(back, "back"), _edge(right, "right"))
    origin = intersect_lines(f, lft)
    sec = intersect_lines(f, r)
    nec = intersect_lines(b, r)
    nwc = intersect_lines(b, lft)
    if x_axis is None:
        x = f.direction if float((sec - origin) @ f.direction) >= 0 else -f.direction
    else:
        x = np.asarray(x_axis, dtype=float)
        x = x / np.linalg.norm(x)
    l1 = nec - origin
    l2 = nwc - sec
    corners = [origin, sec, nec, nwc]
    square = []
    for i, c in enumerate(corners):
        prev_c, next_c = corners[i - 1], corners[(i + 1) % 4]
        square.append(angle_between_vectors(next_c - c, prev_c - c) - math.pi / 2)
    return RectangleResult(
        origin=origin,
        sec=sec,
        nec=nec,
        nwc=nwc,
        diagonal_1=distance_point_point(origin, nec),
        diagonal_2=distance_point_point(nwc, sec),
        width=distance_between_lines(f, b, parallel_tolerance=math.radians(10)),
        length=distance_between_lines(lft, r, parallel_tolerance=math.radians(10)),
        sea=math.pi - angle_between_vectors(l2, x),
        swa=angle_between_vectors(l1, x),
        squareness=np.array(square),
        x_axis=x,
    )
