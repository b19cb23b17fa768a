"""Sphericity (minimum zone) and the maximum inscribed sphere.

The reference is the least-squares centre (of at most 4096 points evenly taken from the
input); the **feasible region** is every centre within `max_offset` of it, by default
0.2 times the least-squares radius. The local solver of ``_form3d_local`` finds the
exact optimum with its contacts; ``_form3d_global`` proves it global in the region (a
uniqueness ball from the contacts' sharpness, and a branch and bound over boxes of
centres elsewhere), or the result says "locally optimal".

The maximum inscribed sphere exists only when the points surround its centre: on a cap
smaller than a hemisphere an empty sphere can always grow away from the cap, and gmpc
raises ``DegenerateGeometryError`` instead of returning the edge of the region.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import DegenerateGeometryError
from ._form3d_charts import CentreChart, Cloud
from ._form3d_common import (
    NOT_SHARP,
    candidates,
    contacts_of,
    covered_note,
    region_radius,
    restart_limit_error,
    roles,
    subsample,
    working_subset,
)
from ._form3d_global import box_search, uniqueness_radius
from ._form3d_local import LocalSolution, RegionExit, solve_local
from ._minzone_core import rounding_tol
from ._numerics import centre_and_scale, column_condition
from ._results import SphereFit

__all__ = ["sphere_minimum_zone", "sphere_maximum_inscribed"]

_NAMES = {"mz": "minimum_zone", "mic": "maximum_inscribed"}


def _cap_half_angle(q: np.ndarray, centre: np.ndarray) -> float:
    """Half-angle (degrees) of the smallest cap about the mean direction holding the points."""
    d = q - centre
    u = d / np.linalg.norm(d, axis=1)[:, None]
    m = u.sum(axis=0)
    if float(np.linalg.norm(m)) <= 1e-9 * u.shape[0]:
        return 180.0
    m /= np.linalg.norm(m)
    return math.degrees(math.acos(float(np.clip((u @ m).min(), -1.0, 1.0))))


def _certify(q, c_ref, sol: LocalSolution, kind: str, region: float, tol: float,
             scale: float):
    x_star = sol.chart.centre - c_ref
    def terms_at(idx):
        r, g = sol.chart.grads(idx)
        return r, g, np.ones_like(r)

    out, inn = candidates(sol, kind, terms_at, tol=4 * tol)
    reach = float(np.linalg.norm(x_star)) + region
    nu_u, kappa = uniqueness_radius(kind, out, inn, tol=4 * tol, length=None,
                                    nu_max=reach)
    if nu_u <= 0.0:
        return False, NOT_SHARP, None
    if nu_u >= reach:
        return True, covered_note(kappa, nu_u * scale, "centres"), None

    def dist(cells, idx):
        d = q[idx][None, :, :] - (c_ref + cells)[:, None, :]
        return np.sqrt(np.einsum("mkj,mkj->mk", d, d))

    value = sol.r_out - sol.r_in if kind == "mz" else sol.r_in
    cert = box_search(
        kind, dist, x_star=x_star, value=value, tol=4 * tol, region=region, groups=1,
        nu_unique=nu_u, levers_fn=lambda cells, idx: np.ones((cells.shape[0], len(idx))),
        beta_fn=lambda r, c, nu: np.zeros_like(r),
        full_fn=lambda x: np.linalg.norm(q - (c_ref + x), axis=1),
        subset=working_subset(sol.r, sol, kind))
    if cert.better is not None:
        return False, "", c_ref + cert.better
    if cert.global_:
        return True, (f"global in the feasible region: the only optimum within "
                      f"{nu_u * scale:.3g} (input units) of the centre (sharpness "
                      f"{kappa:.3g}), and a branch and bound "
                      f"over {cert.boxes} boxes of centres found nothing better "
                      "elsewhere"), None
    return False, f"locally optimal (a strict local optimum): {cert.note}", None


def _sphere(points: np.ndarray, kind: str, max_offset) -> SphereFit:
    from ._leastsq import sphere_least_squares

    centroid, scale, q = centre_and_scale(points)
    tol = rounding_tol(float(np.abs(q).max()))
    ls = sphere_least_squares(subsample(points))
    region_in = region_radius(max_offset, ls.radius, "sphere")
    region = region_in / scale
    c_ref = (ls.center - centroid) / scale
    n = q.shape[0]
    if kind == "mz" and n == 4:
        return _circumsphere(points, centroid, scale, q)

    def inside(ch):
        return float(np.linalg.norm(ch.centre - c_ref)) <= 1.5 * region

    cloud = Cloud(q)
    start = CentreChart(cloud, c_ref)
    delta = max(float(np.ptp(start.radii())), 1e-6)
    total = 0
    for _ in range(6):
        try:
            sol = solve_local(start, kind, tol=tol, delta=delta, inside=inside)
        except RegionExit:
            raise _outside(q, c_ref, kind, region_in) from None
        total += sol.iterations
        if float(np.linalg.norm(sol.chart.centre - c_ref)) > region:
            raise _outside(q, c_ref, kind, region_in)
        certified, note, better = _certify(q, c_ref, sol, kind, region, tol, scale)
        if better is None:
            break
        start = CentreChart(cloud, better)
    else:
        raise restart_limit_error("sphere")
    return _result(centroid, scale, sol, kind, certified=certified, notes=[note] if note
                   else [], iterations=total, tol=4 * tol)


def _outside(q, c_ref, kind: str, region: float):
    if kind == "mic":
        cap = _cap_half_angle(q, c_ref)
        if cap > 90.0:
            return DegenerateGeometryError(
                f"the points do not bound an inscribed sphere in the feasible region: "
                f"they surround the least-squares centre (a cap of {cap:.1f} degrees "
                f"half-angle), but too sparsely or too narrowly: an empty sphere keeps "
                f"growing until its centre is more than max_offset={region:.6g} from it; "
                "give more points, more of the sphere, or a larger max_offset.")
        return DegenerateGeometryError(
            f"the points do not bound an inscribed sphere: they cover a cap of "
            f"{cap:.1f} degrees half-angle about the least-squares centre, and an empty "
            f"sphere keeps growing away from the cap until its centre leaves the "
            f"feasible region (max_offset={region:.6g}); the points must surround the "
            "centre (more than a hemisphere).")
    return DegenerateGeometryError(
        f"the minimum-zone centre lies more than max_offset={region:.6g} from the "
        "least-squares centre; give a larger max_offset if that centre is wanted.")


def _result(centroid, scale, sol: LocalSolution, kind: str, *, certified, notes,
            iterations, tol: float = 0.0) -> SphereFit:
    r = sol.r * scale
    r_in, r_out = float(r.min()), float(r.max())
    radius = 0.5 * (r_in + r_out) if kind == "mz" else r_in
    dev = r - radius
    n = r.shape[0]
    pairs = roles(sol, tol)
    idx = np.array([i for i, _ in pairs], dtype=int)
    _, g = sol.chart.grads(idx)
    sign = np.array([1.0 if role == "outer" else -1.0 for _, role in pairs])
    basis = np.column_stack([g, -sign])
    return SphereFit(
        method=_NAMES[kind],
        algorithm=("trust-region sequential LP on a working set, Newton on the contacts' "
                   "optimality conditions"),
        n_points=n, center=centroid + scale * sol.chart.centre, radius=float(radius),
        inner_radius=r_in, outer_radius=r_out, form_error=r_out - r_in, deviations=dev,
        rms=math.sqrt(float(dev @ dev) / n), covariance=None,
        parameter_names=("center_x", "center_y", "center_z", "radius"),
        condition_number=float(column_condition(basis)), iterations=int(iterations),
        certified=bool(certified), contacts=contacts_of(pairs, dev), notes=tuple(notes))


def _circumsphere(points, centroid, scale, q) -> SphereFit:
    a = q[1:] - q[0]
    rhs = 0.5 * np.einsum("ij,ij->i", a, a)
    try:
        off = np.linalg.solve(a, rhs)
    except np.linalg.LinAlgError:
        raise DegenerateGeometryError(
            "points are coplanar; a sphere needs points that do not all lie in one "
            "plane.") from None
    centre = q[0] + off
    chart = CentreChart(q, centre)
    r = chart.radii()
    sol = LocalSolution(chart=chart, r=r, outer=np.arange(4), inner=np.zeros(0, int),
                        lam=np.full(4, 0.25), mu=np.zeros(0), r_out=float(r.max()),
                        r_in=float(r.min()), iterations=0, kkt_residual=0.0, newton=True)
    return _result(centroid, scale, sol, "mz", certified=True,
                   notes=["with 4 points a sphere passes through all of them: the "
                          "sphericity is 0"], iterations=0)


def sphere_minimum_zone(points: np.ndarray, *, max_offset=None) -> SphereFit:
    """Sphericity: two concentric spheres of least radial separation."""
    return _sphere(points, "mz", max_offset)


def sphere_maximum_inscribed(points: np.ndarray, *, max_offset=None) -> SphereFit:
    """The largest sphere with no point inside, its centre surrounded by the points."""
    return _sphere(points, "mic", max_offset)
