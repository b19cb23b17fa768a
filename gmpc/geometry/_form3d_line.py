"""Straightness of a line in space: the smallest cylinder holding every point.

The zone is the minimum circumscribed cylinder of the points, found by the local solver
of ``_form3d_local`` from the least-squares line and proved global over *every* axis:

* any axis at angle phi to the chord P_a P_b between the two points farthest apart along
  the least-squares line leaves one of them at least |P_a P_b| sin(phi) / 2 away, so only
  axes within asin(2 R / |P_a P_b|) of the chord can give a radius below R;
* inside that cone, the branch and bound over directions of ``_form3d_enclose`` settles
  the rest.

So no feasible region is needed: the result is the global minimum, certified, whenever
the points are longer than the zone is wide (the cone is narrower than 60 degrees).
"""

from __future__ import annotations

import math

import numpy as np

from .._validation import check_option
from ..errors import InvalidInputError
from ._form3d_charts import AxisChart, Cloud, axis_chart, rotate
from ._form3d_common import (
    REFERENCE_POINTS,
    contacts_of,
    restart_limit_error,
    roles,
    subsample,
    working_subset,
)
from ._form3d_enclose import direction_search
from ._form3d_local import solve_local
from ._minzone_core import rounding_tol
from ._numerics import centred_columns, column_condition, orient_along, principal_axes
from ._results import LineFit

__all__ = ["line_minimum_zone_3d", "line_minimum_zone_any"]

_CONE_LIMIT = math.radians(60.0)


def _result(points, centroid, scale, chart, sol, *, certified, notes, iterations,
            tol: float = 0.0):
    r = sol.r * scale
    n = r.shape[0]
    radius = float(r.max())
    direction = orient_along(chart.axis, points[-1] - points[0])
    o = chart.origin
    foot = o - float(o @ direction) * direction
    pairs = roles(sol, tol)
    idx = np.array([i for i, _ in pairs], dtype=int)
    if idx.size >= 5:
        _, g = chart.grads(idx)
        cond = column_condition(np.column_stack([g, -np.ones(idx.size)]))
    elif idx.size:
        # Fewer contacts than the 4 axis parameters and the radius (points in one
        # plane): rank deficient by construction, where rounding would print 1e8 or inf.
        cond = math.inf
    else:
        cond = 1.0
    return LineFit(
        method="minimum_zone",
        algorithm=("smallest enclosing cylinder: trust-region sequential LP, Newton on "
                   "the contacts' optimality conditions"),
        n_points=n, point=centroid + scale * foot, direction=direction, normal=None,
        form_error=2.0 * radius, deviations=r, rms=math.sqrt(float(r @ r) / n),
        covariance=None, parameter_names=("offset_1", "offset_2", "tilt_1", "tilt_2"),
        condition_number=float(cond), iterations=int(iterations),
        certified=bool(certified), contacts=contacts_of(pairs, r),
        notes=tuple(notes))


def line_minimum_zone_3d(points: np.ndarray) -> LineFit:
    """Straightness in space: the diameter of the smallest cylinder holding the points."""
    # Columns straight away: the passes over a million points are the cost here.
    centroid, scale, cols = centred_columns(points)
    tol = rounding_tol(max(float(np.abs(c).max()) for c in cols))
    cloud = Cloud(cols=cols)
    # Start from the principal axis of a subsample: the start only has to be close.
    sub = subsample(cloud.q) if points.shape[0] <= REFERENCE_POINTS else cloud[
        np.linspace(0, points.shape[0] - 1, REFERENCE_POINTS).astype(int)]
    _, vt = principal_axes(sub - sub.mean(axis=0))
    start = axis_chart(cloud, np.zeros(3), vt[0])
    x, y, t = rotate(cloud, start.origin, start.rot)
    r0 = np.sqrt(x * x + y * y)
    if points.shape[0] == 2 or float(r0.max()) <= 4 * tol:
        from ._form3d_local import LocalSolution

        far = np.array([int(np.argmax(r0))])
        sol = LocalSolution(chart=start, r=r0, outer=far, inner=np.zeros(0, int),
                            lam=np.ones(1), mu=np.zeros(0), r_out=float(r0.max()),
                            r_in=float(r0.min()), iterations=0, kkt_residual=0.0,
                            newton=True)
        return _result(points, centroid, scale, start, sol, certified=True,
                       notes=("the points are collinear to rounding: the zone has zero "
                              "width",), iterations=0)
    # Any chord gives the cone bound; the one between the extremes along the axis is long.
    chord = cloud[int(np.argmax(t))] - cloud[int(np.argmin(t))]
    chord_len = float(np.linalg.norm(chord))
    delta = 4.0 * float(r0.max())
    known = r0
    total = 0
    for _ in range(6):
        sol = solve_local(start, "mcc", tol=tol, delta=delta, r_all=known)
        known = None
        total += sol.iterations
        # The search's frame is the solution's (its stations do not matter there).
        ref = AxisChart(cloud, sol.chart.origin, sol.chart.rot, start.z_lo, start.z_hi)
        radius = sol.r_out
        ratio = 2.0 * radius / chord_len
        if ratio >= math.sin(_CONE_LIMIT):
            return _result(points, centroid, scale, sol.chart, sol, certified=False,
                           notes=("locally optimal: the points are not long enough "
                                  "against the zone's width to bound the axis direction",),
                           iterations=total)
        cos_off = abs(float(chord @ ref.axis)) / chord_len
        phi = math.asin(ratio) + math.acos(min(1.0, cos_off))
        if phi >= 0.5 * math.pi:
            return _result(points, centroid, scale, sol.chart, sol, certified=False,
                           notes=("locally optimal: the direction cone is too wide to "
                                  "search",), iterations=total)
        status, info, evals = direction_search(
            ref.local, working_subset(sol.r, sol, "mcc"),
            value=radius, tol=4 * tol,
            tau_max=math.tan(phi), axis_star=np.array([0.0, 0.0, 1.0]))
        if status == "global":
            return _result(points, centroid, scale, sol.chart, sol, certified=True,
                           notes=(f"global over every axis: only directions within "
                                  f"{math.degrees(phi):.3g} degrees of the points' chord "
                                  f"can do better, and a branch and bound over them "
                                  f"({evals} smallest-circle evaluations) found nothing "
                                  "better",), iterations=total)
        if status == "budget":
            return _result(points, centroid, scale, sol.chart, sol, certified=False,
                           notes=("locally optimal: the search over axis directions did "
                                  "not finish within its budget",), iterations=total)
        _, centre, frame = info
        origin = ref.origin + ref.rot.T @ (centre[0] * frame[0] + centre[1] * frame[1])
        from ._form3d_charts import _turn

        rot = _turn(ref.rot, ref.rot.T @ frame[2])
        start = AxisChart(cloud, origin, rot, ref.z_lo, ref.z_hi)
    raise restart_limit_error("straightness")


def line_minimum_zone_any(points: np.ndarray, *, algorithm: str | None = None) -> LineFit:
    """``fit_line(method="minimum_zone")``: 2-D straightness, or 3-D (cylindrical zone)."""
    if points.shape[1] == 2:
        from ._minzone_flat import line_minimum_zone

        return line_minimum_zone(points, algorithm="exchange" if algorithm is None
                                 else algorithm)
    if algorithm is not None:
        from ._minzone_flat import LINE_ALGORITHMS

        check_option(algorithm, name="algorithm", choices=LINE_ALGORITHMS)
        raise InvalidInputError(
            f"algorithm={algorithm!r} applies to straightness in a plane ((n, 2) points); "
            "3-D points have one algorithm, the smallest enclosing cylinder.")
    return line_minimum_zone_3d(points)
