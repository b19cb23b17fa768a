"""The public fitting functions, one per feature, each with a `method` option."""

from __future__ import annotations

from typing import Any

from . import _circumscribed, _leastsq, _thesis
from ._leastsq_small import LANES
from ._registry import dispatch, register
from ._results import CircleFit, CylinderFit, LineFit, PlaneFit, SphereFit

__all__ = ["fit_line", "fit_plane", "fit_circle", "fit_sphere", "fit_cylinder"]

_LINE_LANE, _PLANE_LANE = LANES["line"], LANES["plane"]
_CIRCLE_LANE, _SPHERE_LANE = LANES["circle"], LANES["sphere"]
_CIRCLE_MCC, _SPHERE_MCC = _circumscribed.circle_lane, _circumscribed.sphere_lane

register("line", "least_squares", dims=(2, 3), min_points=2)(_leastsq.line_least_squares)
register("plane", "least_squares", dims=(3,), min_points=3)(_leastsq.plane_least_squares)
register("plane", "vertical_least_squares", dims=(3,), min_points=3)(
    _thesis.plane_vertical_least_squares)
register("circle", "least_squares", dims=(2, 3), min_points=3)(
    _leastsq.circle_least_squares)
register("circle", "limacon", dims=(2,), min_points=3)(_thesis.circle_limacon)
register("sphere", "least_squares", dims=(3,), min_points=4)(
    _leastsq.sphere_least_squares)
register("cylinder", "least_squares", dims=(3,), min_points=5)(
    _leastsq.cylinder_least_squares)
from . import _form3d, _minzone  # noqa: E402, F401  (the Chebyshev-type methods, 2-D, 3-D)


def _fit(feature: str, points: Any, method: str, options: dict[str, Any]):
    """The registry's fit, which validates the input and names every error.

    Each public fit tries its fast lanes (least squares, minimum circumscribed) itself
    first: a 5 us line fit notices even one call level.
    """
    return dispatch(feature, points, method, options)


def fit_line(points: Any, *, method: str = "least_squares", **options: Any) -> LineFit:
    """Fit a straight line to 2-D or 3-D points.

    Parameters
    ----------
    points : (n, 2) or (n, 3) array_like
        The measured points, n >= 2.
    method : str
        ``"least_squares"`` (Gaussian, orthogonal distances) or ``"minimum_zone"``.
        For 2-D points the minimum zone is the narrowest pair of parallel lines (option
        ``algorithm=`` ``"exchange"`` (default), ``"rotating_calipers"``, ``"hull"`` or
        ``"lp"``); for 3-D points it is the smallest cylinder holding every point
        (straightness of a line in space, a diameter zone), proved global over every
        axis. See docs/form-evaluation.md.
    **options
        Method-specific keyword options.

    Returns
    -------
    LineFit
        For 2-D points the deviations are signed along `normal` and `form_error`
        is their peak-to-valley (straightness). For 3-D points they are distances
        from the line and `form_error` is the diameter of the coaxial cylinder
        that holds every point.

    Examples
    --------
    >>> import gmpc
    >>> fit = gmpc.fit_line([[0, 0], [1, 0.1], [2, 0], [3, 0.1]])
    >>> round(fit.form_error, 6)
    0.120008
    """
    if method == "least_squares" and not options:
        fit = _LINE_LANE(points)
        if fit is not None:
            return fit
    return _fit("line", points, method, options)


def fit_plane(points: Any, *, method: str = "least_squares", **options: Any) -> PlaneFit:
    """Fit a plane to 3-D points.

    Parameters
    ----------
    points : (n, 3) array_like
        The measured points, n >= 3, not all on one line.
    method : str
        ``"least_squares"`` (orthogonal), ``"vertical_least_squares"`` (the
        thesis's z = a x + b y + c, §3.6.1) or ``"minimum_zone"`` (the narrowest pair
        of parallel planes; ``algorithm="exchange"`` (default) or ``"lp"``).

    Returns
    -------
    PlaneFit
        `form_error` is the flatness: the peak-to-valley of the signed deviations.
    """
    if method == "least_squares" and not options:
        fit = _PLANE_LANE(points)
        if fit is not None:
            return fit
    return _fit("plane", points, method, options)


def fit_circle(points: Any, *, method: str = "least_squares", **options: Any) -> CircleFit:
    """Fit a circle to 2-D points, or to 3-D points lying in a plane.

    3-D points are first fitted by a least-squares plane and projected onto it, as
    NIST's reference software does; the result then carries the plane `normal`.

    Parameters
    ----------
    points : (n, 2) or (n, 3) array_like
        The measured points, n >= 3, not all on one line.
    method : str
        ``"least_squares"`` (orthogonal, Gauss-Newton to the float64 limit) or
        ``"limacon"`` (the thesis's formula a = 2 sum(x)/n, b = 2 sum(y)/n,
        R = sum(r)/n for equally spaced radii about the origin; option
        ``radii=`` gives the polar ordinates read from a chart),
        ``"minimum_zone"`` (concentric circles of least R - r; ``algorithm=``
        ``"exchange"`` (default), ``"voronoi"`` or ``"lp"``), ``"maximum_inscribed"``
        or ``"minimum_circumscribed"``.

    Returns
    -------
    CircleFit
        `form_error` is the roundness: outer minus inner radius of the concentric
        circles through the extreme points.

    Examples
    --------
    >>> import gmpc
    >>> fit = gmpc.fit_circle([[1, 0], [0, 1], [-1, 0], [0, -1]])
    >>> round(fit.radius, 12), fit.center.round(12).tolist()
    (1.0, [0.0, 0.0])
    """
    if not options:
        if method == "least_squares":
            fit = _CIRCLE_LANE(points)
        elif method == "minimum_circumscribed":
            fit = _CIRCLE_MCC(points)
        else:
            fit = None
        if fit is not None:
            return fit
    return _fit("circle", points, method, options)


def fit_sphere(points: Any, *, method: str = "least_squares", **options: Any) -> SphereFit:
    """Fit a sphere to 3-D points (n >= 4, not coplanar).

    Parameters
    ----------
    points : (n, 3) array_like
        The measured points.
    method : str
        ``"least_squares"``, ``"minimum_circumscribed"`` (the smallest sphere that
        contains every point), ``"minimum_zone"`` (sphericity: two concentric spheres of
        least radial separation) or ``"maximum_inscribed"`` (the largest sphere with no
        point inside; the points must surround its centre).
    max_offset : float, optional
        For ``"minimum_zone"`` and ``"maximum_inscribed"``: the feasible region, every
        centre within this distance of the least-squares centre (default 0.2 times the
        least-squares radius). Optimality is proved inside it (``certified``).

    Returns
    -------
    SphereFit
        `form_error` is the sphericity about the fitted centre; Chebyshev-type fits
        carry `contacts`, `certified` and `notes`.
    """
    if not options:
        if method == "least_squares":
            fit = _SPHERE_LANE(points)
        elif method == "minimum_circumscribed":
            fit = _SPHERE_MCC(points)
        else:
            fit = None
        if fit is not None:
            return fit
    return _fit("sphere", points, method, options)


def fit_cylinder(points: Any, *, method: str = "least_squares",
                 **options: Any) -> CylinderFit:
    """Fit a cylinder to 3-D points (n >= 5).

    Parameters
    ----------
    points : (n, 3) array_like
        The measured points (n >= 6 for the Chebyshev-type methods).
    method : str
        ``"least_squares"``, ``"minimum_zone"`` (cylindricity: two coaxial cylinders of
        least radial separation), ``"maximum_inscribed"`` (the largest cylinder with no
        point inside: the size GX of a hole) or ``"minimum_circumscribed"`` (the
        smallest cylinder holding every point: the size GN of a shaft).
    axis_hint : array_like, optional
        A rough axis direction. Without it, each principal direction of the data is
        tried and the best converged least-squares fit is kept.
    max_offset : float, optional
        For the Chebyshev-type methods: the feasible region, every axis that crosses
        both end planes (normal to the least-squares axis, through the first and last
        point along it) within this distance of the least-squares axis; default 0.2
        times the least-squares radius. Optimality is proved inside it (``certified``).

    Returns
    -------
    CylinderFit
        `form_error` is the cylindricity about the fitted axis.

    Examples
    --------
    >>> import numpy as np, gmpc
    >>> phi = np.radians(np.arange(0, 360, 30))
    >>> ring = np.column_stack([np.cos(phi), np.sin(phi)])
    >>> r = 10 + 0.01 * np.cos(3 * phi)
    >>> pts = np.vstack([np.column_stack([r[:, None] * ring, np.full(12, z)])
    ...                  for z in (0.0, 10.0, 20.0)])
    >>> fit = gmpc.fit_cylinder(pts, method="minimum_zone")
    >>> round(fit.form_error, 9), fit.certified
    (0.02, True)
    """
    return dispatch("cylinder", points, method, options)
