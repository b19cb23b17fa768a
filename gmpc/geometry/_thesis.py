"""The two least-squares variants of the GMP/C thesis, kept beside the true fits.

* The vertical least-squares plane z = a x + b y + c (thesis §3.6.1), which minimises
  vertical, not orthogonal, residuals.
* The least-squares-centre formula a = 2 sum(x)/n, b = 2 sum(y)/n, R = sum(r)/n
  (thesis §3.2.1, Table 3.1): the small-eccentricity ("limacon") approximation for n
  radii at equal angles about the chart centre.
"""

from __future__ import annotations

import math
import warnings

import numpy as np

from .._results import Result, result
from .._validation import as_vector, check_int
from ..errors import DegenerateGeometryError, InvalidInputError, UnreliableResultWarning
from ._numerics import arc_coverage, centre_and_scale, covariance, is_stationary
from ._results import CircleFit, PlaneFit

__all__ = ["plane_vertical_least_squares", "circle_limacon", "limacon_from_sums",
           "LimaconSums"]


def plane_vertical_least_squares(points: np.ndarray) -> PlaneFit:
    """The thesis's plane z = a x + b y + c, deviations d = (z - a x - b y - c)/sqrt(1+a^2+b^2)."""
    n = points.shape[0]
    centroid, scale, q = centre_and_scale(points)
    design = np.column_stack([q[:, 0], q[:, 1], np.ones(n)])
    sol, _, rank, sv = np.linalg.lstsq(design, q[:, 2], rcond=None)
    if rank < 3 or sv[-1] <= 1e-10 * sv[0]:
        raise DegenerateGeometryError(
            "points are collinear in x-y; a plane z = a x + b y + c needs points that "
            "are not all on one line when seen from above."
        )
    a, b, c = sol
    norm = math.sqrt(1.0 + a * a + b * b)
    qs = q * scale
    vertical = qs[:, 2] - a * qs[:, 0] - b * qs[:, 1] - c * scale
    dev = vertical / norm
    normal = np.array([-a, -b, 1.0]) / norm
    point = centroid + np.array([0.0, 0.0, c * scale])
    jac = np.column_stack([-np.ones(n), -qs[:, 0], -qs[:, 1]])
    return PlaneFit(
        method="vertical_least_squares",
        algorithm="qr (thesis §3.6.1: z = a x + b y + c)",
        n_points=n,
        point=point,
        normal=normal,
        form_error=float(dev.max() - dev.min()),
        deviations=dev,
        rms=math.sqrt(float(dev @ dev) / n),
        covariance=covariance(jac, vertical, 3),
        parameter_names=("c", "a", "b"),
        condition_number=float(sv[0] / sv[-1]),
        iterations=0,
        certified=is_stationary(jac, vertical, scale),
    )


@result
class LimaconSums(Result):
    """The thesis's least-squares centre and radius from printed sums.

    Attributes
    ----------
    a, b : float
        Centre: a = 2 sum(x) / n, b = 2 sum(y) / n.
    radius : float
        R = sum(r) / n.
    n : int
        The number of equally spaced radii.
    """

    a: float
    b: float
    radius: float
    n: int


def limacon_from_sums(*, sum_x: float, sum_y: float, sum_r: float, n: int) -> LimaconSums:
    """Apply the thesis's formula (§3.2.1) to column totals, as Table 3.1 does."""
    n = check_int(n, name="n", minimum=3)
    return LimaconSums(a=2.0 * sum_x / n, b=2.0 * sum_y / n, radius=sum_r / n, n=n)


def _check_limacon_premise(theta: np.ndarray, r: np.ndarray, centre: np.ndarray) -> None:
    """Warn when the closed form's premise fails and its centre is meaningless.

    a = 2 sum(x)/n is the least-squares limacon only for radii at equal angles about
    the origin. Points spread evenly about their own centre, away from the origin, give
    twice that centre instead. The check compares the closed form with the limacon
    fitted by least squares on the points' actual angles; the thesis's Table 3.1 data
    (measured, not exactly equiangular) differ by 12% of the eccentricity, points evenly
    spread about a centre off the origin by 100%.
    """
    design = np.column_stack([np.ones_like(theta), np.cos(theta), np.sin(theta)])
    sol, *_ = np.linalg.lstsq(design, r, rcond=None)
    fitted = sol[1:]
    e, radius = float(np.hypot(*fitted)), float(abs(sol[0]))
    gap = float(np.hypot(*(centre - fitted)))
    if (gap > 0.5 * e and gap > 1e-9 * radius) or e > 0.5 * radius:
        def show(v: np.ndarray) -> str:
            return ", ".join(f"{0.0 if abs(x) < 1e-12 * radius else x:.6g}" for x in v)

        warnings.warn(
            f"the limacon result is meaningless here: it puts the centre at "
            f"({show(centre)}), but fitted on the points' actual angles the limacon puts "
            f"it at ({show(fitted)}), because the formula assumes radii at equal angles "
            "about an origin near the circle's centre; use least squares.",
            UnreliableResultWarning, stacklevel=5)


def circle_limacon(points: np.ndarray, *, radii=None) -> CircleFit:
    """The thesis's least-squares-centre formula for points on equally spaced radii.

    Parameters
    ----------
    points : (n, 2) array
        The intersections of n equally spaced radii with the profile, in coordinates
        centred on the chart (rotation) centre O.
    radii : array_like, optional
        The polar ordinates r_i as read from the chart. By default the distances of
        the points from O.

    Notes
    -----
    Deviations are the limacon residuals e_i = r_i - R - c cos(theta_i - alpha), which
    the formula minimises; they differ from exact radial distances by O(c^2 / R).
    """
    n = points.shape[0]
    if points.shape[1] != 2:
        raise InvalidInputError(
            f"points must have shape (n, 2) for the limacon method, got {points.shape}."
        )
    r = np.hypot(points[:, 0], points[:, 1])
    if radii is not None:
        r = as_vector(radii, name="radii", size=n)
    if np.any(r <= 0):
        raise DegenerateGeometryError(
            "points must not lie on the chart centre for the limacon method."
        )
    a = 2.0 * float(points[:, 0].sum()) / n
    b = 2.0 * float(points[:, 1].sum()) / n
    radius = float(r.sum()) / n
    theta = np.arctan2(points[:, 1], points[:, 0])
    _check_limacon_premise(theta, r, np.array([a, b]))
    dev = r - radius - (a * np.cos(theta) + b * np.sin(theta))
    return CircleFit(
        method="limacon",
        algorithm="closed form (thesis §3.2.1: a = 2Σx/n, b = 2Σy/n, R = Σr/n)",
        n_points=n,
        center=np.array([a, b]),
        radius=radius,
        inner_radius=radius + float(dev.min()),
        outer_radius=radius + float(dev.max()),
        normal=None,
        form_error=float(dev.max() - dev.min()),
        deviations=dev,
        rms=math.sqrt(float(dev @ dev) / n),
        arc_coverage=arc_coverage(theta),
        covariance=None,
        parameter_names=("center_x", "center_y", "radius"),
        condition_number=1.0,
        iterations=0,
        certified=False,
        notes=("small-eccentricity approximation: valid for n equally spaced radii about a "
               "centre near the circle's; see docs/least-squares.md",),
    )
