"""Gaussian (least-squares, orthogonal-distance) fits, solved to the float64 limit.

Lines, planes, circles, spheres and cylinders. Every fit centres and scales the
data first, solves there, and maps back.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import DegenerateGeometryError
from ._numerics import (
    arc_coverage,
    centre_and_scale,
    column_condition,
    covariance,
    gauss_newton,
    is_stationary,
    orient_along,
    orient_largest_positive,
    principal_axes,
)
from ._results import CircleFit, CylinderFit, LineFit, PlaneFit, SphereFit

__all__ = [
    "line_least_squares",
    "plane_least_squares",
    "circle_least_squares",
    "sphere_least_squares",
    "cylinder_least_squares",
    "circle2d_core",
    "project_to_plane",
]

# Relative thickness below which points count as exactly collinear or coplanar.
_FLAT = 1e-10


def _eigengap_condition(s: np.ndarray, k: int) -> float:
    """Sensitivity of the k-th principal direction: s0^2 / (s_k^2 - s_{k+1}^2)."""
    gap = s[k] ** 2 - s[k + 1] ** 2
    return math.inf if gap <= 0 else float(s[0] ** 2 / gap)


def line_least_squares(points: np.ndarray) -> LineFit:
    """Orthogonal least-squares line through 2-D or 3-D points (SVD of centred data)."""
    n, d = points.shape
    centroid, scale, q = centre_and_scale(points)
    s, vt = principal_axes(q)
    direction = orient_along(vt[0], points[-1] - points[0])
    qs = q * scale
    along = qs @ direction
    if d == 2:
        normal = np.array([-direction[1], direction[0]])
        dev = qs @ normal
        form = float(dev.max() - dev.min())
        jac = np.column_stack([-np.ones(n), along])
        names = ("offset", "angle")
        cov = covariance(jac, dev, 2)
        certified = is_stationary(jac, dev, scale)
        rms = math.sqrt(float(dev @ dev) / n)
    else:
        normal = None
        perp = qs - np.outer(along, direction)
        dev = np.sqrt(np.einsum("ij,ij->i", perp, perp))
        form = 2.0 * float(dev.max())
        e1, e2 = vt[1], vt[2]
        names = ("offset_1", "offset_2", "angle_1", "angle_2")
        # Two independent orthogonal residual components per point.
        r1, r2 = qs @ e1, qs @ e2
        resid = np.concatenate([r1, r2])
        zeros = np.zeros(n)
        jac = np.vstack([
            np.column_stack([-np.ones(n), zeros, along, zeros]),
            np.column_stack([zeros, -np.ones(n), zeros, along]),
        ])
        cov = covariance(jac, resid, 4)
        certified = is_stationary(jac, resid, scale)
        rms = math.sqrt(float(dev @ dev) / n)
    return LineFit(
        method="least_squares",
        algorithm="svd",
        n_points=n,
        point=centroid,
        direction=direction,
        normal=normal,
        form_error=form,
        deviations=dev,
        rms=rms,
        covariance=cov,
        parameter_names=names,
        condition_number=_eigengap_condition(s, 0),
        iterations=0,
        certified=certified,
    )


def _plane_frame(points: np.ndarray, *, feature: str = "plane"):
    centroid, scale, q = centre_and_scale(points)
    s, vt = principal_axes(q)
    if s[1] <= _FLAT * s[0]:
        raise DegenerateGeometryError(
            f"points are collinear; a {feature} needs points that are not all on one line."
        )
    return centroid, scale, q, s, vt


def plane_least_squares(points: np.ndarray) -> PlaneFit:
    """Orthogonal least-squares plane (SVD of centred data)."""
    n = points.shape[0]
    centroid, scale, q, s, vt = _plane_frame(points)
    normal = orient_largest_positive(vt[2])
    qs = q * scale
    dev = qs @ normal
    u, v = qs @ vt[0], qs @ vt[1]
    jac = np.column_stack([-np.ones(n), u, v])
    return PlaneFit(
        method="least_squares",
        algorithm="svd",
        n_points=n,
        point=centroid,
        normal=normal,
        form_error=float(dev.max() - dev.min()),
        deviations=dev,
        rms=math.sqrt(float(dev @ dev) / n),
        covariance=covariance(jac, dev, 3),
        parameter_names=("offset", "tilt_1", "tilt_2"),
        condition_number=_eigengap_condition(s, 1),
        iterations=0,
        certified=is_stationary(jac, dev, scale),
    )


def _kasa(q: np.ndarray) -> np.ndarray:
    """Algebraic (Kasa) circle or sphere in scaled coordinates, as a starting point."""
    a = np.column_stack([q, np.ones(q.shape[0])])
    b = np.einsum("ij,ij->i", q, q)
    sol = np.linalg.lstsq(a, b, rcond=None)[0]
    c = sol[:-1] / 2.0
    r2 = sol[-1] + float(c @ c)
    return np.concatenate([c, [math.sqrt(max(r2, 1e-300))]])


def _radial(q: np.ndarray, x: np.ndarray):
    diff = q - x[:-1]
    rho = np.sqrt(np.einsum("ij,ij->i", diff, diff))
    safe = np.where(rho == 0, 1.0, rho)
    jac = np.empty((q.shape[0], x.shape[0]))
    jac[:, :-1] = -diff / safe[:, None]
    jac[:, -1] = -1.0
    return rho - x[-1], jac


def circle2d_core(uv: np.ndarray, *, what: str = "circle fit"):
    """Least-squares circle of 2-D points; returns (centre, radius, residuals, J, iters).

    J is in the input units with columns (centre_1, centre_2, radius).
    """
    centroid, scale, q = centre_and_scale(uv)
    s, _ = principal_axes(q)
    if s[1] <= _FLAT * s[0]:
        raise DegenerateGeometryError(
            "points are collinear; a circle needs points that are not all on one line."
        )
    x0 = _kasa(q)
    x, _, _, iters = gauss_newton(lambda x: _radial(q, x), x0, what=what)
    centre = centroid + scale * x[:2]
    radius = scale * x[2]
    resid, jac = _radial(uv - centroid, np.concatenate([scale * x[:2], [radius]]))
    return centre, radius, resid, jac, iters, scale


def project_to_plane(points: np.ndarray, *, feature: str = "circle"):
    """Coordinates of 3-D points in their least-squares plane, as NIST fits 3-D circles.

    Returns ``(uv, origin, e1, e2, normal)``: ``origin + u e1 + v e2`` is the projection
    of each point, and `normal` has its largest component positive.
    """
    pc, _, _, _, vt = _plane_frame(points, feature=feature)
    normal = orient_largest_positive(vt[2])
    e1 = vt[0]
    e2 = np.cross(normal, e1)
    uv = np.column_stack([(points - pc) @ e1, (points - pc) @ e2])
    return uv, pc, e1, e2, normal


def circle_least_squares(points: np.ndarray) -> CircleFit:
    """Least-squares circle; 3-D points are fitted in their least-squares plane."""
    n, d = points.shape
    if d == 2:
        uv = points
        normal = None
    else:
        uv, pc, e1, e2, normal = project_to_plane(points)
    centre2, radius, resid, jac, iters, scale = circle2d_core(uv)
    if d == 2:
        centre = centre2
    else:
        centre = pc + centre2[0] * e1 + centre2[1] * e2
    diff = uv - centre2
    angles = np.arctan2(diff[:, 1], diff[:, 0])
    names = ("center_x", "center_y", "radius") if d == 2 else (
        "center_u", "center_v", "radius")
    return CircleFit(
        method="least_squares",
        algorithm="gauss-newton",
        n_points=n,
        center=centre,
        radius=float(radius),
        inner_radius=float(radius + resid.min()),
        outer_radius=float(radius + resid.max()),
        normal=normal,
        form_error=float(resid.max() - resid.min()),
        deviations=resid,
        rms=math.sqrt(float(resid @ resid) / n),
        arc_coverage=arc_coverage(angles),
        covariance=covariance(jac, resid, 3),
        parameter_names=names,
        condition_number=column_condition(jac),
        iterations=iters,
        certified=is_stationary(jac, resid, scale),
    )


def sphere_least_squares(points: np.ndarray) -> SphereFit:
    """Least-squares sphere."""
    n = points.shape[0]
    centroid, scale, q = centre_and_scale(points)
    s, _ = principal_axes(q)
    if s[1] <= _FLAT * s[0]:
        raise DegenerateGeometryError(
            "points are collinear; a sphere needs points that do not all lie in one plane."
        )
    if s[2] <= _FLAT * s[0]:
        raise DegenerateGeometryError(
            "points are coplanar; a sphere needs points that do not all lie in one plane."
        )
    x0 = _kasa(q)
    x, _, _, iters = gauss_newton(lambda x: _radial(q, x), x0, what="sphere fit")
    centre = centroid + scale * x[:3]
    radius = float(scale * x[3])
    resid, jac = _radial(points - centroid, np.concatenate([scale * x[:3], [radius]]))
    return SphereFit(
        method="least_squares",
        algorithm="gauss-newton",
        n_points=n,
        center=centre,
        radius=radius,
        inner_radius=float(radius + resid.min()),
        outer_radius=float(radius + resid.max()),
        form_error=float(resid.max() - resid.min()),
        deviations=resid,
        rms=math.sqrt(float(resid @ resid) / n),
        covariance=covariance(jac, resid, 4),
        parameter_names=("center_x", "center_y", "center_z", "radius"),
        condition_number=column_condition(jac),
        iterations=iters,
        certified=is_stationary(jac, resid, scale),
    )


# --- cylinder -----------------------------------------------------------------------

def _rotation_to_z(axis: np.ndarray) -> np.ndarray:
    """A rotation matrix whose third row is `axis` (so R @ axis = e_z)."""
    axis = axis / np.linalg.norm(axis)
    helper = np.eye(3)[int(np.argmin(np.abs(axis)))]
    e1 = np.cross(helper, axis)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(axis, e1)
    return np.vstack([e1, e2, axis])


def _cylinder_resid(q: np.ndarray, x: np.ndarray):
    # Axis through (x0, y0, 0) with direction (a, b, 1) in the current frame.
    x0, y0, a, b, r = x
    px = q[:, 0] - x0 - a * q[:, 2]
    py = q[:, 1] - y0 - b * q[:, 2]
    rho = np.hypot(px, py)
    safe = np.where(rho == 0, 1.0, rho)
    ux, uy = px / safe, py / safe
    z = q[:, 2]
    jac = np.column_stack([-ux, -uy, -ux * z, -uy * z, -np.ones(q.shape[0])])
    # Second-order terms of the direction are dropped: the frame is re-aligned after
    # every step, so the model is exact at a = b = 0, where J is evaluated.
    return rho - r, jac


def _cylinder_from_axis(q: np.ndarray, axis: np.ndarray, max_rounds: int = 100):
    rot = _rotation_to_z(axis)
    origin = np.zeros(3)
    total_iters = 0
    r0 = None
    for _ in range(max_rounds):
        local = (q - origin) @ rot.T
        if r0 is None:
            r0 = float(np.mean(np.hypot(local[:, 0], local[:, 1])))
            x = np.array([0.0, 0.0, 0.0, 0.0, r0])
        else:
            x = np.array([0.0, 0.0, 0.0, 0.0, x[4]])
        r, jac = _cylinder_resid(local, x)
        g = jac.T @ r
        a = jac.T @ jac
        try:
            step = np.linalg.solve(a, -g)
        except np.linalg.LinAlgError:
            step = np.linalg.lstsq(jac, -r, rcond=None)[0]
        # Step halving keeps each re-alignment a descent step.
        cost = float(r @ r)
        t = 1.0
        while True:
            trial = x + t * step
            new_axis_local = np.array([trial[2], trial[3], 1.0])
            new_axis_local /= np.linalg.norm(new_axis_local)
            new_origin = origin + rot.T @ np.array([trial[0], trial[1], 0.0])
            new_rot = _rotation_to_z(rot.T @ new_axis_local)
            loc2 = (q - new_origin) @ new_rot.T
            res2 = np.hypot(loc2[:, 0], loc2[:, 1]) - trial[4]
            if float(res2 @ res2) <= cost * (1 + 4e-16) + 1e-300 or t < 1e-8:
                break
            t /= 2.0
        total_iters += 1
        small = np.linalg.norm(t * step) <= 8e-16 * (1.0 + abs(x[4]))
        origin, rot, x = new_origin, new_rot, trial
        if small or t < 1e-8:
            break
    local = (q - origin) @ rot.T
    x = np.array([0.0, 0.0, 0.0, 0.0, x[4]])
    r, jac = _cylinder_resid(local, x)
    return origin, rot[2], x[4], r, jac, total_iters


def cylinder_least_squares(points: np.ndarray, *, axis_hint=None) -> CylinderFit:
    """Least-squares cylinder (Forbes' re-aligned Gauss-Newton).

    The axis is started from each principal direction of the data (and from
    `axis_hint` when given), and the best converged fit is kept.
    """
    n = points.shape[0]
    centroid, scale, q = centre_and_scale(points)
    s, vt = principal_axes(q)
    if s[1] <= _FLAT * s[0]:
        raise DegenerateGeometryError(
            "points are collinear; a cylinder needs points spread around an axis."
        )
    starts = [vt[0], vt[1], vt[2]] if axis_hint is None else [np.asarray(axis_hint, float)]
    best = None
    for axis in starts:
        origin, ax, radius, r, jac, iters = _cylinder_from_axis(q, axis)
        cost = float(r @ r)
        if best is None or cost < best[0]:
            best = (cost, origin, ax, radius, r, jac, iters)
    _, origin, ax, radius, r, jac, iters = best
    ax = orient_largest_positive(ax)
    # Axis point nearest the centroid (the origin of q).
    foot = origin - float(origin @ ax) * ax
    point = centroid + scale * foot
    radius_u = float(scale * radius)
    resid = scale * r
    jac_u = jac.copy()
    jac_u[:, 2:4] *= scale  # angle columns carry a length factor
    return CylinderFit(
        method="least_squares",
        algorithm="gauss-newton (re-aligned frame)",
        n_points=n,
        point=point,
        axis=ax,
        radius=radius_u,
        inner_radius=float(radius_u + resid.min()),
        outer_radius=float(radius_u + resid.max()),
        form_error=float(resid.max() - resid.min()),
        deviations=resid,
        rms=math.sqrt(float(resid @ resid) / n),
        covariance=covariance(jac_u, resid, 5),
        parameter_names=("offset_1", "offset_2", "tilt_1", "tilt_2", "radius"),
        condition_number=column_condition(jac_u),
        iterations=iters,
        certified=is_stationary(jac_u, resid, scale),
    )
