"""Gaussian (least-squares, orthogonal-distance) fits, solved to the float64 limit.

Lines, planes, circles, spheres and cylinders. Every fit centres and scales the
data first, solves there, and maps back.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import DegenerateGeometryError
from . import _leastsq_small
from ._numerics import (
    arc_coverage_about,
    centre_and_scale,
    centred_columns,
    column_condition,
    combine,
    condition_normal,
    covariance,
    covariance_normal,
    gauss_newton,
    gram,
    is_stationary,
    is_thin,
    orient_along,
    orient_largest_positive,
    principal_axes,
    stationary_normal,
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


def _eigen_axes(g: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Eigenvalues (decreasing) and eigenvectors (rows) of a Gram matrix."""
    w, v = np.linalg.eigh(g)
    return w[::-1], v[:, ::-1].T.copy()


def _eigengap_condition(w: np.ndarray, k: int) -> float:
    """Sensitivity of the k-th principal direction: w0 / (w_k - w_{k+1})."""
    gap = w[k] - w[k + 1]
    return math.inf if gap <= 0 else float(w[0] / gap)


def _data_dot(cols: list[np.ndarray], vec: np.ndarray) -> np.ndarray:
    """q^T vec for the centred data q given as columns."""
    return np.array([float(c @ vec) for c in cols])


def line_least_squares(points: np.ndarray) -> LineFit:
    """Orthogonal least-squares line of 2-D or 3-D points (small sets may run compiled)."""
    if points.shape[0] <= _leastsq_small.SMALL:
        return _leastsq_small.tiered(_leastsq_small.line, _line_numpy, points)
    return _line_numpy(points)


def _line_numpy(points: np.ndarray) -> LineFit:
    """Orthogonal least-squares line through 2-D or 3-D points.

    The principal direction comes from the Gram matrix of the centred data and is then
    corrected by one Gauss-Newton step on residuals evaluated directly on the data,
    which restores the digits the Gram matrix loses (about eps * sqrt(n)).
    """
    n, d = points.shape
    centroid, _, cols = centred_columns(points, scaled=False)
    g = gram(cols)
    w, axes = _eigen_axes(g)
    direction = axes[0]
    along = combine(cols, direction)
    # Tilt the direction toward each perpendicular axis by (s . r_i) / (s . s).
    sq = _data_dot(cols, along)
    ss = float(along @ along)
    if ss > 0:
        direction = direction + sum((axes[i] @ sq) / ss * axes[i] for i in range(1, d))
        direction /= np.linalg.norm(direction)
        along = combine(cols, direction)
    direction = orient_along(direction, points[-1] - points[0])
    if float(direction @ axes[0]) < 0:
        along = -along
    scale = math.sqrt(float(np.trace(g)) / n) or 1.0
    if d == 2:
        normal = np.array([-direction[1], direction[0]])
        dev = combine(cols, normal)
        form = float(dev.max() - dev.min())
        a = np.array([[n, -float(along.sum())], [-float(along.sum()), ss]])
        grad = np.array([-float(dev.sum()), float(along @ dev)])
        names = ("offset", "angle")
        cov = covariance_normal(a, dev, 2)
        certified = stationary_normal(a, grad, dev, scale)
        rms = math.sqrt(float(dev @ dev) / n)
    else:
        normal = None
        e1 = np.cross(direction, axes[2])
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(direction, e1)
        r1, r2 = combine(cols, e1), combine(cols, e2)
        dev = np.sqrt(r1 * r1 + r2 * r2)
        form = 2.0 * float(dev.max())
        names = ("offset_1", "offset_2", "angle_1", "angle_2")
        # Two independent orthogonal residual components per point, each with the
        # Jacobian [-1, s] of a 2-D line.
        sa = float(along.sum())
        a = np.zeros((4, 4))
        a[0, 0] = a[1, 1] = n
        a[2, 2] = a[3, 3] = ss
        a[0, 2] = a[2, 0] = a[1, 3] = a[3, 1] = -sa
        grad = np.array([-float(r1.sum()), -float(r2.sum()), float(along @ r1),
                         float(along @ r2)])
        resid = np.concatenate([r1, r2])
        cov = covariance_normal(a, resid, 4)
        certified = stationary_normal(a, grad, resid, scale)
        rms = math.sqrt(float(dev @ dev) / n)
    return LineFit(
        method="least_squares",
        algorithm="principal axis (Gram matrix + Gauss-Newton correction)",
        n_points=n,
        point=centroid,
        direction=direction,
        normal=normal,
        form_error=form,
        deviations=dev,
        rms=rms,
        covariance=cov,
        parameter_names=names,
        condition_number=_eigengap_condition(w, 0),
        iterations=1,
        certified=certified,
    )


def _plane_axes(points: np.ndarray, *, feature: str = "plane"):
    """Centroid, columns, Gram eigenpairs and a normal accurate to the float64 limit."""
    centroid, _, cols = centred_columns(points, scaled=False)
    g = gram(cols)
    if is_thin(cols, 1, _FLAT, g):
        raise DegenerateGeometryError(
            f"points are collinear; a {feature} needs points that are not all on one line."
        )
    w, axes = _eigen_axes(g)
    normal = axes[2]
    dev = combine(cols, normal)
    # One Gauss-Newton step on the two tilts, with residuals evaluated on the data.
    qd = _data_dot(cols, dev)
    for i in (0, 1):
        uu = float(axes[i] @ g @ axes[i])
        if uu > 0:
            normal = normal - (axes[i] @ qd) / uu * axes[i]
    normal /= np.linalg.norm(normal)
    # Re-orthogonalise the in-plane axes against the corrected normal.
    e1 = axes[0] - (axes[0] @ normal) * normal
    # The eigenvector's sign is arbitrary: fix it, so that every path (and LAPACK
    # build) reports the same tilt parameters.
    e1 = orient_largest_positive(e1 / np.linalg.norm(e1))
    e2 = np.cross(normal, e1)
    return centroid, cols, g, w, normal, e1, e2


def plane_least_squares(points: np.ndarray) -> PlaneFit:
    """Orthogonal least-squares plane of 3-D points (small sets may run compiled)."""
    if points.shape[0] <= _leastsq_small.SMALL:
        return _leastsq_small.tiered(_leastsq_small.plane, _plane_numpy, points)
    return _plane_numpy(points)


def _plane_numpy(points: np.ndarray) -> PlaneFit:
    """Orthogonal least-squares plane of 3-D points.

    The normal is the Gram matrix's smallest eigenvector, corrected by one
    Gauss-Newton step on residuals evaluated directly on the data.
    """
    n = points.shape[0]
    centroid, cols, g, w, normal, e1, e2 = _plane_axes(points)
    normal = orient_largest_positive(normal)
    dev = combine(cols, normal)
    qd = _data_dot(cols, dev)
    sums = np.array([float(c.sum()) for c in cols])
    # J = [-1, u, v] with u, v the in-plane coordinates: J^T J and J^T r from sums.
    a = np.array([
        [n, -(e1 @ sums), -(e2 @ sums)],
        [-(e1 @ sums), e1 @ g @ e1, e1 @ g @ e2],
        [-(e2 @ sums), e1 @ g @ e2, e2 @ g @ e2],
    ])
    grad = np.array([-float(dev.sum()), e1 @ qd, e2 @ qd])
    scale = math.sqrt(float(np.trace(g)) / n) or 1.0
    return PlaneFit(
        method="least_squares",
        algorithm="principal axes (Gram matrix + Gauss-Newton correction)",
        n_points=n,
        point=centroid,
        normal=normal,
        form_error=float(dev.max() - dev.min()),
        deviations=dev,
        rms=math.sqrt(float(dev @ dev) / n),
        covariance=covariance_normal(a, dev, 3),
        parameter_names=("offset", "tilt_1", "tilt_2"),
        condition_number=_eigengap_condition(w, 1),
        iterations=1,
        certified=stationary_normal(a, grad, dev, scale),
    )


def _kasa(cols: list[np.ndarray]) -> np.ndarray:
    """Algebraic (Kasa) circle or sphere in centred, scaled coordinates: a start point.

    In these coordinates the normal equations are well conditioned, and forming them
    from sums costs one pass over the data.
    """
    n = cols[0].shape[0]
    d = len(cols)
    b = cols[0] * cols[0]
    for c in cols[1:]:
        b = b + c * c
    a = np.empty((d + 1, d + 1))
    rhs = np.empty(d + 1)
    for i in range(d):
        for j in range(i, d):
            a[i, j] = a[j, i] = float(cols[i] @ cols[j])
        a[i, d] = a[d, i] = float(cols[i].sum())
        rhs[i] = float(cols[i] @ b)
    a[d, d] = n
    rhs[d] = float(b.sum())
    try:
        sol = np.linalg.solve(a, rhs)
    except np.linalg.LinAlgError:
        sol = np.linalg.lstsq(a, rhs, rcond=None)[0]
    c = sol[:-1] / 2.0
    r2 = sol[-1] + float(c @ c)
    return np.concatenate([c, [math.sqrt(max(r2, 1e-300))]])


class _Radial:
    """Residuals rho_i - R of points about a centre, with their normal equations.

    The Jacobian is J = [-u, -1] with u the unit vectors from the centre; J^T J and
    J^T r are accumulated from dot products of contiguous columns.
    """

    def __init__(self, cols: list[np.ndarray]):
        self.cols = cols
        self.n = cols[0].shape[0]
        self.d = len(cols)

    def _units(self, x: np.ndarray):
        # In-place arithmetic: at 1e6 points, fresh temporaries (page faults) cost
        # more than the floating-point work.
        diffs = [c - x[k] for k, c in enumerate(self.cols)]
        rho = diffs[0] * diffs[0]
        tmp = np.empty_like(rho)
        for dk in diffs[1:]:
            np.multiply(dk, dk, out=tmp)
            rho += tmp
        np.sqrt(rho, out=rho)
        if rho.min() > 0:
            inv = np.divide(1.0, rho, out=tmp)
        else:
            inv = np.divide(1.0, rho, out=np.zeros_like(rho), where=rho > 0)
        for dk in diffs:
            dk *= inv
        rho -= x[-1]
        return rho, diffs

    def _normal(self, r: np.ndarray, u: list[np.ndarray]):
        """A = J^T J and g = J^T r for J = [-u, -1], from dot products of columns."""
        d = self.d
        a = np.empty((d + 1, d + 1))
        g = np.empty(d + 1)
        for i in range(d):
            for j in range(i, d):
                a[i, j] = a[j, i] = float(u[i] @ u[j])
            a[i, d] = a[d, i] = float(u[i].sum())
            g[i] = -float(u[i] @ r)
        a[d, d] = self.n
        g[d] = -float(r.sum())
        return a, g

    def __call__(self, x: np.ndarray):
        r, u = self._units(x)
        a, g = self._normal(r, u)
        return r, a, g

    def polish(self, x: np.ndarray):
        """One Gauss-Newton step from `x`, with residuals updated linearly.

        Used in the input's own units after the scaled solve: mapping the solution
        back rounds it once more, and this step (of rounding size) removes that.
        """
        r, u = self._units(x)
        a, g = self._normal(r, u)
        try:
            step = np.linalg.solve(a, -g)
        except np.linalg.LinAlgError:
            return x, r, a, g
        # r(x + step) = r - u . step_c - step_R to first order; the step is tiny.
        for i in range(self.d):
            r -= u[i] * step[i]
        r -= step[self.d]
        g = g + a @ step
        return x + step, r, a, g

    def jacobian(self, x: np.ndarray) -> np.ndarray:
        _, u = self._units(x)
        return np.column_stack([-uk for uk in u] + [-np.ones(self.n)])


def _radial_fit(centroid: np.ndarray, scale: float, cols: list[np.ndarray],
                points: np.ndarray, *, what: str):
    """Least-squares circle (2 columns) or sphere (3 columns) of centred, scaled data.

    Returns (centre, radius, residuals, A, g, iterations, scale, x) in input units,
    where A and g are J^T J and J^T r at the solution and x the scaled solution.
    """
    model = _Radial(cols)
    x, r, a, g, iters = gauss_newton(model, _kasa(cols), jac=model.jacobian, what=what)
    start = np.concatenate([centroid + scale * x[:-1], [scale * x[-1]]])
    raw = _Radial([np.ascontiguousarray(points[:, k]) for k in range(points.shape[1])])
    final, resid, a, g = raw.polish(start)
    return final[:-1], float(final[-1]), resid, a, g, iters, scale, x


def circle2d_core(uv: np.ndarray, *, what: str = "circle fit"):
    """Least-squares circle of 2-D points.

    Returns (centre, radius, residuals, A, g, iterations, scale, cover), with A = J^T J
    and g = J^T r in input units for the parameters (centre_1, centre_2, radius), and
    cover the arc the points span about the centre (radians).
    """
    centroid, scale, cols = centred_columns(uv)
    if is_thin(cols, 1, _FLAT):
        raise DegenerateGeometryError(
            "points are collinear; a circle needs points that are not all on one line."
        )
    centre, radius, resid, a, g, iters, scale, x = _radial_fit(centroid, scale, cols, uv,
                                                               what=what)
    cover = arc_coverage_about(cols[0], cols[1], x[0], x[1])
    return centre, radius, resid, a, g, iters, scale, cover


def project_to_plane(points: np.ndarray, *, feature: str = "circle"):
    """Coordinates of 3-D points in their least-squares plane, as NIST fits 3-D circles.

    Returns ``(uv, origin, e1, e2, normal)``: ``origin + u e1 + v e2`` is the projection
    of each point, and `normal` has its largest component positive.
    """
    pc, cols, _, _, normal, e1, _ = _plane_axes(points, feature=feature)
    normal = orient_largest_positive(normal)
    e2 = np.cross(normal, e1)
    uv = np.column_stack([combine(cols, e1), combine(cols, e2)])
    return uv, pc, e1, e2, normal


def circle_least_squares(points: np.ndarray) -> CircleFit:
    """Least-squares circle; 3-D points are fitted in their least-squares plane.

    Small 2-D sets may run on the compiled tier (`_leastsq_small`).
    """
    if points.shape[1] == 2 and points.shape[0] <= _leastsq_small.SMALL:
        return _leastsq_small.tiered(_leastsq_small.circle, _circle_numpy, points)
    return _circle_numpy(points)


def _circle_numpy(points: np.ndarray) -> CircleFit:
    n, d = points.shape
    if d == 2:
        uv = points
        normal = None
    else:
        uv, pc, e1, e2, normal = project_to_plane(points)
    centre2, radius, resid, a, g, iters, scale, cover = circle2d_core(uv)
    if d == 2:
        centre = centre2
    else:
        centre = pc + centre2[0] * e1 + centre2[1] * e2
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
        arc_coverage=cover,
        covariance=covariance_normal(a, resid, 3),
        parameter_names=names,
        condition_number=condition_normal(a),
        iterations=iters,
        certified=stationary_normal(a, g, resid, scale),
    )


def sphere_least_squares(points: np.ndarray) -> SphereFit:
    """Least-squares sphere (small sets may run on the compiled tier)."""
    if points.shape[0] <= _leastsq_small.SMALL:
        return _leastsq_small.tiered(_leastsq_small.sphere, _sphere_numpy, points)
    return _sphere_numpy(points)


def _sphere_numpy(points: np.ndarray) -> SphereFit:
    n = points.shape[0]
    centroid, scale, cols = centred_columns(points)
    if is_thin(cols, 1, _FLAT):
        raise DegenerateGeometryError(
            "points are collinear; a sphere needs points that do not all lie in one plane."
        )
    if is_thin(cols, 2, _FLAT):
        raise DegenerateGeometryError(
            "points are coplanar; a sphere needs points that do not all lie in one plane."
        )
    centre, radius, resid, a, g, iters, scale, _ = _radial_fit(centroid, scale, cols,
                                                               points, what="sphere fit")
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
        covariance=covariance_normal(a, resid, 4),
        parameter_names=("center_x", "center_y", "center_z", "radius"),
        condition_number=condition_normal(a),
        iterations=iters,
        certified=stationary_normal(a, g, resid, scale),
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


def _cylinder_frame_update(origin, rot, step):
    """Move the axis by a step (x0, y0, a, b) given in the current frame."""
    axis_local = np.array([step[2], step[3], 1.0])
    axis_local /= np.linalg.norm(axis_local)
    new_origin = origin + rot.T @ np.array([step[0], step[1], 0.0])
    return new_origin, _rotation_to_z(rot.T @ axis_local)


def _cylinder_from_axis(q: np.ndarray, axis: np.ndarray, max_rounds: int = 200):
    """Gauss-Newton on (x0, y0, a, b, R), re-aligning the frame after every step."""
    rot = _rotation_to_z(axis)
    origin = np.zeros(3)
    local = q @ rot.T
    radius = float(np.mean(np.hypot(local[:, 0], local[:, 1])))
    prev_local = math.inf
    rounds = 0
    while rounds < max_rounds:
        rounds += 1
        local = (q - origin) @ rot.T
        x = np.array([0.0, 0.0, 0.0, 0.0, radius])
        r, jac = _cylinder_resid(local, x)
        cost = float(r @ r)
        step = np.linalg.lstsq(jac, -r, rcond=None)[0]
        size = float(np.linalg.norm(step))
        if size <= 8e-16 * (1.0 + radius):
            break
        pred = -float((jac.T @ r) @ step)
        if pred <= 1e-6 * cost:
            # Inside the quadratic basin the cost cannot resolve the decrease, but the
            # step is exact: take it, until the steps stop halving (rounding floor).
            if size > 0.5 * prev_local:
                break
            prev_local = size
            origin, rot = _cylinder_frame_update(origin, rot, step)
            radius += step[4]
            continue
        t = 1.0
        while t >= 1e-10:
            o2, r2 = _cylinder_frame_update(origin, rot, t * step)
            loc2 = (q - o2) @ r2.T
            res2 = np.hypot(loc2[:, 0], loc2[:, 1]) - (radius + t * step[4])
            if float(res2 @ res2) < cost:
                break
            t /= 2.0
        if t < 1e-10:
            break
        origin, rot = o2, r2
        radius += t * step[4]
    local = (q - origin) @ rot.T
    r, jac = _cylinder_resid(local, np.array([0.0, 0.0, 0.0, 0.0, radius]))
    return origin, rot[2], radius, r, jac, rounds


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
