"""Cylindricity, and the maximum inscribed and minimum circumscribed cylinders.

The three criteria share one set-up:

* the reference axis is the least-squares axis (of at most 1024 points evenly taken
  from the input), and the **feasible region** is every axis that crosses both end
  planes (the planes normal to the reference axis through the first and the last point
  along it) within `max_offset` of the reference axis; by default 0.2 times the
  least-squares radius;
* the local solver (``_form3d_local``) runs from the reference axis to an exact optimum
  with its contacts and multipliers;
* the certificate (``_form3d_global``, ``_form3d_enclose``) proves it global in the
  region, or the result says "locally optimal" and is not certified.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import DegenerateGeometryError
from ._form3d_bounds import axis_terms, beta
from ._form3d_charts import AxisChart, Cloud, axis_chart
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
from ._form3d_enclose import direction_search
from ._form3d_global import box_search, uniqueness_radius
from ._form3d_local import RegionExit, solve_local
from ._minzone_core import fast_axes, rounding_tol
from ._numerics import arc_coverage, centre_and_scale, column_condition, orient_largest_positive
from ._results import CylinderFit

__all__ = [
    "cylinder_minimum_zone",
    "cylinder_maximum_inscribed",
    "cylinder_minimum_circumscribed",
    "AxisProblem",
]

_FLAT = 1e-10
_NAMES = {"mz": "minimum_zone", "mic": "maximum_inscribed", "mcc": "minimum_circumscribed"}


class AxisProblem:
    """Scaled points, the reference axis and its chart, the region and the tolerance."""

    def __init__(self, points: np.ndarray, *, reference, feature: str, scaled=None):
        self.points = points
        # `scaled`: (centroid, scale, q, singular values) when the caller has them.
        if scaled is None:
            self.centroid, self.scale, self.q = centre_and_scale(points)
            s, _ = fast_axes(self.q)
        else:
            self.centroid, self.scale, self.q, s = scaled
        if s[1] <= _FLAT * s[0]:
            raise DegenerateGeometryError(
                f"points are collinear; a {feature} needs points spread around an axis.")
        self.tol = rounding_tol(float(np.abs(self.q).max()))
        self.cloud = Cloud(self.q)
        point, axis = reference
        self.ref = axis_chart(self.cloud, (np.asarray(point) - self.centroid) / self.scale,
                              np.asarray(axis, dtype=np.float64))
        self._loc = None

    @property
    def loc(self) -> np.ndarray:
        """All points in the reference chart's frame (computed when first needed)."""
        if self._loc is None:
            self._loc = self.ref.local()
        return self._loc

    def rows(self, idx) -> np.ndarray:
        return self.ref.local(idx) if self._loc is None else self._loc[idx]

    def chart_at(self, x: np.ndarray) -> AxisChart:
        return self.ref.moved(x)

    def offsets(self, chart: AxisChart) -> np.ndarray:
        """Station coordinates of a chart's line in the reference chart."""
        return self.ref.stations_of(chart)

    def coverage_deg(self) -> float:
        return math.degrees(arc_coverage(np.arctan2(self.loc[:, 1], self.loc[:, 0])))


def _lines_terms(prob: AxisProblem):
    """terms(cells, idx) -> (distances, levers) of points idx from each cell's centre line.

    The branch and bound asks for the distances and then the levers of the same cells;
    both come from one computation, kept for the next call with the same two arrays
    (held, so that a new array can never be mistaken for them).
    """
    z_lo, z_hi = prob.ref.z_lo, prob.ref.z_hi
    last: list = [None, None, None]

    def terms(cells: np.ndarray, idx: np.ndarray):
        if last[0] is cells and last[1] is idx:
            return last[2]
        out = _terms(cells, idx)
        last[:] = [cells, idx, out]
        return out

    def _terms(cells: np.ndarray, idx: np.ndarray):
        loc = prob.rows(idx)
        a = np.column_stack([cells[:, 0], cells[:, 1], np.full(cells.shape[0], z_lo)])
        b = np.column_stack([cells[:, 2], cells[:, 3], np.full(cells.shape[0], z_hi)])
        d = b - a
        ld = np.sqrt(np.einsum("ij,ij->i", d, d))
        e = d / ld[:, None]
        rel = loc[None, :, :] - a[:, None, :]
        t = np.einsum("mkj,mj->mk", rel, e)
        v = rel - t[:, :, None] * e[:, None, :]
        r = np.sqrt(np.einsum("mkj,mkj->mk", v, v))
        sfrac = t / ld[:, None]
        return r, np.sqrt((1.0 - sfrac) ** 2 + sfrac * sfrac)

    return terms


def certify_axis(prob: AxisProblem, sol, kind: str, region: float):
    """Prove `sol` global in the region: returns (certified, note, better start or None)."""
    x_star = prob.offsets(sol.chart)
    length = prob.ref.length
    if kind == "mcc":
        subset = working_subset(sol.r, sol, kind)
        tau_max = 2.0 * region / length
        status, info, evals = direction_search(
            lambda idx=None: prob.loc if idx is None else prob.rows(idx), subset,
            value=sol.r_out, tol=4 * prob.tol, tau_max=tau_max,
            axis_star=prob.ref.rot @ sol.chart.axis)
        if status == "global":
            return True, (f"global in the feasible region: a branch and bound over axis "
                          f"directions ({evals} smallest-circle evaluations) found no "
                          "smaller enclosing cylinder"), None
        if status == "better":
            tau, centre, frame = info
            p_loc = centre[0] * frame[0] + centre[1] * frame[1]
            origin = prob.ref.origin + prob.ref.rot.T @ p_loc
            axis = prob.ref.rot.T @ frame[2]
            return False, "", (origin, axis)
        return False, ("locally optimal: the search over axis directions did not finish "
                       "within its budget"), None
    def terms_at(idx):
        t = axis_terms(prob.rows(idx), x_star, prob.ref.z_lo, prob.ref.z_hi)
        return t.r, t.g, t.c

    out, inn = candidates(sol, kind, terms_at, tol=4 * prob.tol)
    reach = float(np.linalg.norm(x_star)) + math.sqrt(2.0) * region
    nu_u, kappa = uniqueness_radius(kind, out, inn, tol=4 * prob.tol, length=length,
                                    nu_max=reach)
    if nu_u <= 0.0:
        return False, NOT_SHARP, None
    if nu_u >= reach:
        return True, covered_note(kappa, nu_u * prob.scale, "axes"), None
    terms = _lines_terms(prob)
    value = sol.r_out - sol.r_in if kind == "mz" else sol.r_in

    def full(x):
        return axis_terms(prob.loc, x, prob.ref.z_lo, prob.ref.z_hi).r

    cert = box_search(
        kind, lambda cells, idx: terms(cells, idx)[0], x_star=x_star, value=value,
        tol=4 * prob.tol, region=region, groups=2, nu_unique=nu_u,
        levers_fn=lambda cells, idx: terms(cells, idx)[1],
        beta_fn=lambda r, c, nu: beta(r, c, nu, length), full_fn=full,
        subset=working_subset(sol.r, sol, kind))
    if cert.better is not None:
        return False, "", prob.chart_at(cert.better)
    if cert.global_:
        return True, (f"global in the feasible region: the only optimum within "
                      f"{nu_u * prob.scale:.3g} (input units) of it (sharpness {kappa:.3g}), "
                      f"and a branch and bound over {cert.boxes} boxes of axes found "
                      "nothing better elsewhere"), None
    return False, f"locally optimal (a strict local optimum): {cert.note}", None


def _region_fits(prob: AxisProblem, chart: AxisChart, region: float) -> bool:
    x = prob.offsets(chart)
    return bool(np.hypot(x[0], x[1]) <= region and np.hypot(x[2], x[3]) <= region)


def solve_axis(prob: AxisProblem, kind: str, region: float, *, what: str):
    """Local solve from the reference, certification and restarts."""
    start = prob.ref
    delta = max(float(np.ptp(prob.ref.radii())), 1e-6)
    total = 0
    for _ in range(6):
        try:
            sol = solve_local(start, kind, tol=prob.tol, delta=delta,
                              inside=lambda ch: _region_fits(prob, ch, 1.5 * region))
        except RegionExit:
            raise _outside(prob, kind, region, what) from None
        total += sol.iterations
        if not _region_fits(prob, sol.chart, region):
            raise _outside(prob, kind, region, what)
        certified, note, better = certify_axis(prob, sol, kind, region)
        if better is None:
            return sol, certified, note, total
        if isinstance(better, AxisChart):
            start = better
        else:
            origin, axis = better
            start = AxisChart(prob.cloud, origin, _frame(axis, prob.ref), prob.ref.z_lo,
                              prob.ref.z_hi)
    raise restart_limit_error(what)


def _frame(axis, ref: AxisChart):
    from ._form3d_charts import _turn

    return _turn(ref.rot, axis)


def _outside(prob: AxisProblem, kind: str, region: float, what: str):
    d = region * prob.scale
    if kind == "mic":
        return DegenerateGeometryError(
            f"the points do not bound an inscribed cylinder: they cover "
            f"{prob.coverage_deg():.1f} degrees around the least-squares axis, and the "
            f"empty cylinder keeps growing towards the gap until its axis leaves the "
            f"feasible region (max_offset={d:.6g}).")
    return DegenerateGeometryError(
        f"the {what} axis lies more than max_offset={d:.6g} from the least-squares axis "
        "at an end of the points; give a larger max_offset if that axis is wanted.")


def axis_result(prob: AxisProblem, sol, kind: str, *, certified: bool, note: str,
                iterations: int, extra_notes=()) -> CylinderFit:
    chart = sol.chart
    scale = prob.scale
    r = sol.r * scale
    r_in, r_out = float(r.min()), float(r.max())
    radius = {"mz": 0.5 * (r_in + r_out), "mic": r_in, "mcc": r_out}[kind]
    dev = r - radius
    n = r.shape[0]
    axis = orient_largest_positive(chart.axis)
    # The axis point nearest the centroid (the origin of the scaled points).
    o = chart.origin
    foot = o - float(o @ axis) * axis
    pairs = roles(sol, 4 * prob.tol)
    idx = np.array([i for i, _ in pairs], dtype=int)
    _, g = chart.grads(idx)
    sign = np.array([1.0 if role == "outer" else -1.0 for _, role in pairs])
    basis = np.column_stack([g, np.where(sign > 0, -1.0, 1.0)]) if idx.size else np.ones((1, 1))
    notes = [note] if note else []
    notes.extend(extra_notes)
    return CylinderFit(
        method=_NAMES[kind],
        algorithm=("trust-region sequential LP on a working set, Newton on the contacts' "
                   "optimality conditions"),
        n_points=n, point=prob.centroid + scale * foot, axis=axis, radius=float(radius),
        inner_radius=r_in, outer_radius=r_out, form_error=r_out - r_in, deviations=dev,
        rms=math.sqrt(float(dev @ dev) / n), covariance=None,
        parameter_names=("offset_1", "offset_2", "tilt_1", "tilt_2", "radius"),
        condition_number=float(column_condition(basis)), iterations=int(iterations),
        certified=bool(certified), contacts=contacts_of(pairs, dev), notes=tuple(notes))


def _cylinder(points: np.ndarray, kind: str, axis_hint, max_offset) -> CylinderFit:
    from ._leastsq import cylinder_least_squares

    centroid, scale, q = centre_and_scale(points)
    s, _ = fast_axes(q)
    if s[2] <= _FLAT * s[0]:
        raise DegenerateGeometryError(
            "points lie in one plane; a cylinder needs points spread along its axis (for "
            "example two or more rings at different heights).")
    ls = cylinder_least_squares(subsample(points), axis_hint=axis_hint)
    region = region_radius(max_offset, ls.radius, "cylinder")
    prob = AxisProblem(points, reference=(ls.point, ls.axis), feature="cylinder",
                       scaled=(centroid, scale, q, s))
    what = {"mz": "minimum-zone", "mic": "maximum inscribed",
            "mcc": "minimum circumscribed"}[kind]
    sol, certified, note, iters = solve_axis(prob, kind, region / prob.scale, what=what)
    extra = []
    cover = prob.coverage_deg() if kind == "mcc" else 360.0
    if kind == "mcc" and cover < 180.0:
        extra.append(f"the points cover only {cover:.1f} degrees around the axis: the "
                     "circumscribed cylinder is set by the chord of the section, not by "
                     "its curvature")
    return axis_result(prob, sol, kind, certified=certified, note=note,
                       iterations=iters, extra_notes=extra)


def cylinder_minimum_zone(points: np.ndarray, *, axis_hint=None,
                          max_offset=None) -> CylinderFit:
    """Cylindricity: two coaxial cylinders of least radial separation."""
    return _cylinder(points, "mz", axis_hint, max_offset)


def cylinder_maximum_inscribed(points: np.ndarray, *, axis_hint=None,
                               max_offset=None) -> CylinderFit:
    """The largest cylinder with no point inside (the size GX of a hole)."""
    return _cylinder(points, "mic", axis_hint, max_offset)


def cylinder_minimum_circumscribed(points: np.ndarray, *, axis_hint=None,
                                   max_offset=None) -> CylinderFit:
    """The smallest cylinder holding every point (the size GN of a shaft)."""
    return _cylinder(points, "mcc", axis_hint, max_offset)
