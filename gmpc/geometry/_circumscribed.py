"""Minimum circumscribed circle and sphere: the smallest one that holds every point."""

from __future__ import annotations

import math

import numpy as np

from .._results import Contact, taking_ownership
from ..errors import ConvergenceError, DegenerateGeometryError
from ._circle_common import FLAT, Plane, circle_result, kasa_start
from ._minzone_core import fast_axes, rounding_tol
from ._numerics import arc_coverage_about, centre_and_scale
from ._results import CircleFit, SphereFit

__all__ = ["circle_minimum_circumscribed", "sphere_minimum_circumscribed", "min_ball",
           "smallest_ball"]


# Constructors that take ownership of freshly computed arrays: a call of 1000 points
# spends microseconds, and the dataclass constructors cost about 6 us per result.
_SPHERE = taking_ownership(SphereFit)
_CONTACT = taking_ownership(Contact)
_OUTER = taking_ownership(Contact, order=("index", "deviation"), fixed={"role": "outer"})
_ALGORITHM = "Welzl on a working set checked against all points"
# The fused kernels' results, built positionally (see `taking_ownership`).
_FIXED = {"method": "minimum_circumscribed", "algorithm": _ALGORITHM, "covariance": None,
          "condition_number": 1.0}
_CIRCLE_AT = taking_ownership(
    CircleFit, read_only=True,
    order=("n_points", "center", "inner_radius", "outer_radius", "radius", "form_error",
           "deviations", "rms", "arc_coverage", "iterations", "certified", "contacts",
           "notes"),
    fixed={**_FIXED, "normal": None, "parameter_names": ("center_x", "center_y", "radius")})
_SPHERE_AT = taking_ownership(
    SphereFit, read_only=True,
    order=("n_points", "center", "inner_radius", "outer_radius", "radius", "form_error",
           "deviations", "rms", "iterations", "certified", "contacts", "notes"),
    fixed={**_FIXED, "parameter_names": ("center_x", "center_y", "center_z", "radius")})
_F64 = np.dtype(np.float64)
# The fused kernels' layouts (`_mcc_kernels.CIRCLE_HEAD`, `SPHERE_HEAD`; a test checks
# they agree) and rounding allowance, here so that a call looks nothing up.
_CIRCLE_HEAD = 15
_SPHERE_HEAD = 16
_TOL = rounding_tol(1.0)


def _kernels():
    from . import _ball_kernels

    return _ball_kernels


_loaded: list = []


def _mcc():
    """The fused kernels, imported at the first call (an import statement costs 0.8 us)."""
    if not _loaded:
        from . import _mcc_kernels

        _loaded.append(_mcc_kernels)
    return _loaded[0]


def _enclose(pts: np.ndarray, origin: np.ndarray, tol: float):
    c, r, support, passes = _kernels().enclose(pts, origin, tol, 200)
    if passes < 0:
        raise ConvergenceError("the minimum circumscribed ball did not converge.")
    return c, float(r), support, int(passes)


def smallest_ball(pts: np.ndarray, tol: float):
    """Smallest enclosing ball of a set: ``(centre, radius, support indices)``."""
    origin = pts.mean(axis=0)
    c, r, support, _ = _enclose(np.ascontiguousarray(pts, dtype=np.float64), origin, tol)
    return origin + c, r, support


def min_ball(q: np.ndarray, tol: float):
    """Smallest enclosing ball of centred points `q` (as `centre_and_scale` leaves them).

    Compiled: the exact ball of a working set (iterative Welzl), checked against every
    point in one pass, the farthest violators joining until none is left. Returns
    ``(centre, radius, support indices, passes)``.
    """
    q = np.ascontiguousarray(q, dtype=np.float64)
    return _enclose(q, np.zeros(q.shape[1]), tol)


def _certified(e: np.ndarray, c: np.ndarray, r: float) -> bool:
    """Whether the centre lies in the hull of its contacts: the optimality condition."""
    if r <= 0.0:
        return False
    return bool(_kernels().hull_certificate((e - c) / r))


def _circle_2d(points: np.ndarray, check: bool = False) -> CircleFit | None:
    """The compiled path for 2-D input, or None (the full path then decides).

    None when the data are nearly collinear or, with `check`, fail the input checks.
    """
    k = _loaded[0] if _loaded else _mcc()
    n = points.shape[0]
    out = np.empty(_CIRCLE_HEAD + n)
    status = k.mcc_circle(points, out, check, _TOL)
    if status:
        if status == 3:
            raise ConvergenceError("the minimum circumscribed ball did not converge.")
        return None
    out.setflags(write=False)
    (cx, cy, r_in, r_out, rms, cover, chord, passes, certified, i0, i1, i2, e0, e1,
     e2) = out[:_CIRCLE_HEAD].tolist()
    if i2 >= 0:
        contacts = (_OUTER(int(i0), e0), _OUTER(int(i1), e1), _OUTER(int(i2), e2))
    else:  # two points on a diameter
        contacts = (_OUTER(int(i0), e0), _OUTER(int(i1), e1))
    notes = () if chord < 0 else (_ARC_NOTE.format(math.degrees(chord)),)
    return _CIRCLE_AT(n, out[:2], r_in, r_out, r_out, r_out - r_in, out[_CIRCLE_HEAD:],
                      rms, cover, int(passes), certified > 0.0, contacts,
                      notes if certified else (*notes, _UNPROVEN))


def circle_lane(points: object) -> CircleFit | None:
    """The fast lane of ``fit_circle(method="minimum_circumscribed")``, or None.

    A C-contiguous float64 array of 2-D points goes straight to the fused kernel,
    which makes `as_points`'s checks itself; None means: take the full path (other
    input, a check failing, data that may be degenerate).
    """
    if (type(points) is np.ndarray and points.dtype is _F64 and points.ndim == 2
            and points.flags.c_contiguous and points.shape[1] == 2
            and points.shape[0] >= 2):
        return _circle_2d(points, True)
    return None


def sphere_lane(points: object) -> SphereFit | None:
    """The fast lane of ``fit_sphere(method="minimum_circumscribed")`` (as `circle_lane`)."""
    if (type(points) is np.ndarray and points.dtype is _F64 and points.ndim == 2
            and points.flags.c_contiguous and points.shape[1] == 3
            and points.shape[0] >= 2):
        return _sphere_compiled(points, True)
    return None


def quick(feature: str, points: object) -> CircleFit | SphereFit | None:
    """`circle_lane` or `sphere_lane` by feature name; None for other features."""
    if feature == "circle":
        return circle_lane(points)
    if feature == "sphere":
        return sphere_lane(points)
    return None


_UNPROVEN = ("not certified: the centre could not be shown to lie in the hull of the "
             "contacts (weights >= -1e-9, residual <= 1e-9), so the ball may not be the "
             "smallest")


def _notes(certified, notes) -> tuple[str, ...]:
    return tuple(notes) if certified else (*notes, _UNPROVEN)


_ARC_NOTE = ("the points span only {:.1f} degrees of the circle through them: the "
             "circumscribed circle is set by the chord of the arc, not by its curvature")


def circle_minimum_circumscribed(points: np.ndarray) -> CircleFit:
    """The smallest circle containing every point (Welzl on a working set)."""
    if points.shape[1] == 2:
        fit = _circle_2d(points)
        if fit is not None:
            return fit
    plane = Plane(points)
    c, r, support, passes = min_ball(plane.q, plane.tol)
    certified = _certified(plane.q[support], c, r)
    notes = []
    # Coverage about the circle through the points (algebraic fit), not about the
    # circumscribed centre, which always sees an arc's chord as a diameter.
    k = kasa_start(plane.q)
    cover = arc_coverage_about(plane.q[:, 0], plane.q[:, 1], k[0], k[1])
    if cover < math.pi:
        notes.append(_ARC_NOTE.format(math.degrees(cover)))
    return circle_result(plane, c, [(i, "outer") for i in support],
                          method="minimum_circumscribed", kind="mcc",
                          algorithm=_ALGORITHM, iterations=passes, certified=certified,
                          notes=_notes(certified, notes))


def _sphere_compiled(points: np.ndarray, check: bool = False) -> SphereFit | None:
    """The fused kernel's sphere; None for data that may be collinear or coplanar."""
    k = _loaded[0] if _loaded else _mcc()
    n = points.shape[0]
    out = np.empty(_SPHERE_HEAD + n)
    status = k.mcc_sphere(points, out, check, _TOL)
    if status:
        if status == 3:
            raise ConvergenceError("the minimum circumscribed ball did not converge.")
        return None
    out.setflags(write=False)  # and with it the views the result holds
    (x, y, z, r_in, r_out, rms, passes, certified, i0, i1, i2, i3, e0, e1, e2,
     e3) = out[:_SPHERE_HEAD].tolist()
    if i3 >= 0:
        contacts = (_OUTER(int(i0), e0), _OUTER(int(i1), e1), _OUTER(int(i2), e2),
                    _OUTER(int(i3), e3))
    else:  # two or three contacts
        contacts = tuple([_OUTER(int(i), e) for i, e in ((i0, e0), (i1, e1), (i2, e2))
                          if i >= 0])
    return _SPHERE_AT(n, out[:3], r_in, r_out, r_out, r_out - r_in, out[_SPHERE_HEAD:],
                      rms, int(passes), certified > 0.0, contacts,
                      () if certified else (_UNPROVEN,))


def sphere_minimum_circumscribed(points: np.ndarray) -> SphereFit:
    """The smallest sphere containing every point (Welzl on a working set)."""
    fit = _sphere_compiled(points)
    if fit is not None:
        return fit
    # Possibly collinear or coplanar: decide on centred, scaled data with the careful
    # singular values.
    centroid, scale, q = centre_and_scale(points)
    s, _ = fast_axes(q)
    if s[1] <= FLAT * s[0]:
        raise DegenerateGeometryError(
            "points are collinear; a sphere needs points that are not all on one line."
        )
    c, r, support, passes = min_ball(q, rounding_tol(float(np.abs(q).max())))
    certified = _certified(q[support], c, r)
    notes = []
    if s[2] <= FLAT * s[0]:
        notes.append("the points are coplanar: the sphere is the smallest one through "
                     "their circumscribed circle")
    rr = _kernels().radii(q, np.zeros(3), c)[0] * scale
    r_in, r_out = float(rr.min()), float(rr.max())
    rms = _kernels().deviations_into(rr, r_out)
    return _sphere_result(centroid + scale * c, rr, rms, r_in, r_out, support.tolist(),
                          passes, certified, notes)


def _sphere_result(centre, dev, rms, r_in, r_out, support, passes, certified, notes):
    n = dev.shape[0]
    return _SPHERE(
        method="minimum_circumscribed", algorithm=_ALGORITHM, n_points=n,
        center=centre, radius=r_out, inner_radius=r_in, outer_radius=r_out,
        form_error=r_out - r_in, deviations=dev, rms=rms, covariance=None,
        parameter_names=("center_x", "center_y", "center_z", "radius"),
        condition_number=1.0, iterations=int(passes), certified=bool(certified),
        contacts=tuple(_CONTACT(index=int(i), role="outer", deviation=float(dev[i]))
                       for i in support),
        notes=_notes(certified, notes))
