"""Small least-squares fits on the compiled tier: one kernel call and one result.

`tiered` picks the path by the rule in `_tiers`; the builders here turn a kernel's
output into the same result the numpy path returns. `quick` is the public fits' fast
lane once the process has switched tiers: a float64 array of a valid shape goes
straight to the kernel, which also makes the input checks, and anything unusual takes
the full path (which names the error). The kernels are imported at the first compiled
call only, so ``import gmpc`` and the first small fits never load numba.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

from .._results import taking_ownership
from . import _tiers
from ._results import CircleFit, LineFit, PlaneFit, SphereFit

__all__ = ["SMALL", "tiered", "quick"]

_CIRCLE = taking_ownership(CircleFit, read_only=True)
_SPHERE = taking_ownership(SphereFit, read_only=True)
_PLANE = taking_ownership(PlaneFit, read_only=True)
_LINE = taking_ownership(LineFit, read_only=True)
_F64 = np.dtype(np.float64)

# Fits of at most this many points are "small": they may run on the compiled tier.
# Above it the numpy path's passes over the data cost more than its call overhead,
# and its pairwise sums keep their accuracy edge.
SMALL = 4096


def tiered(compiled: Callable[[np.ndarray], object | None],
           numpy_fit: Callable[[np.ndarray], object], points: np.ndarray):
    """Run a small fit on the compiled tier when the rule says so, else on numpy.

    A compiled builder returns None for inputs that need a branch only the numpy path
    has (near-degenerate data, a poorly conditioned solve); numpy then decides.
    """
    if _tiers.use_compiled():
        out = compiled(np.ascontiguousarray(points))
        return numpy_fit(points) if out is None else out
    t0 = time.perf_counter()
    try:
        return numpy_fit(points)
    finally:
        _tiers.charge(time.perf_counter() - t0)


_loaded: list = []


def _kernels():
    """(_axis_kernels, _leastsq_kernels), imported at the first compiled call."""
    if not _loaded:
        from . import _axis_kernels, _leastsq_kernels

        _loaded.extend((_axis_kernels, _leastsq_kernels))
    return _loaded


def _radial(points: np.ndarray, check: bool, make, names: tuple[str, ...], **extra):
    n, d = points.shape
    m = d + 1
    head = d + m * m + 9
    out = np.empty(head + n)
    if _kernels()[1].radial_fit(points, out, check):
        return None
    out.setflags(write=False)  # and with it every view the result holds
    radius, lo, hi, rms, cover, cond, iters, has_cov, certified = (
        out[d + m * m:head].tolist())
    if "normal" in extra:
        extra["arc_coverage"] = cover
    return make(
        method="least_squares",
        algorithm="gauss-newton",
        n_points=n,
        center=out[:d],
        radius=radius,
        inner_radius=radius + lo,
        outer_radius=radius + hi,
        form_error=hi - lo,
        deviations=out[head:],
        rms=rms,
        covariance=out[d:d + m * m].reshape(m, m) if has_cov else None,
        parameter_names=names,
        condition_number=cond,
        iterations=int(iters),
        certified=bool(certified),
        **extra,
    )


def circle(points: np.ndarray, check: bool = False) -> CircleFit | None:
    """Least-squares circle of (n, 2) points on the compiled kernel."""
    return _radial(points, check, _CIRCLE, ("center_x", "center_y", "radius"),
                   normal=None)


def sphere(points: np.ndarray, check: bool = False) -> SphereFit | None:
    """Least-squares sphere on the compiled kernel."""
    return _radial(points, check, _SPHERE, ("center_x", "center_y", "center_z", "radius"))


def plane(points: np.ndarray, check: bool = False) -> PlaneFit | None:
    """Least-squares plane on the compiled kernel."""
    axis = _kernels()[0]
    head = axis.PLANE_HEAD
    out = np.empty(head + points.shape[0])
    if axis.plane_fit(points, out, check):
        return None
    out.setflags(write=False)
    lo, hi, rms, cond, has_cov, certified = out[15:head].tolist()
    return _PLANE(
        method="least_squares",
        algorithm="principal axes (Gram matrix + Gauss-Newton correction)",
        n_points=points.shape[0],
        point=out[0:3],
        normal=out[3:6],
        form_error=hi - lo,
        deviations=out[head:],
        rms=rms,
        covariance=out[6:15].reshape(3, 3) if has_cov else None,
        parameter_names=("offset", "tilt_1", "tilt_2"),
        condition_number=cond,
        iterations=1,
        certified=bool(certified),
    )


_LINE_NAMES = {2: ("offset", "angle"), 3: ("offset_1", "offset_2", "angle_1", "angle_2")}


def line(points: np.ndarray, check: bool = False) -> LineFit | None:
    """Least-squares line of 2-D or 3-D points on the compiled kernel."""
    axis = _kernels()[0]
    n, d = points.shape
    head = axis.LINE_HEAD[d]
    out = np.empty(head + n)
    if axis.line_fit(points, out, check):
        return None
    out.setflags(write=False)
    m = 2 if d == 2 else 4
    tail = 3 * d + m * m
    form, rms, cond, has_cov, certified = out[tail:head].tolist()
    return _LINE(
        method="least_squares",
        algorithm="principal axis (Gram matrix + Gauss-Newton correction)",
        n_points=n,
        point=out[0:d],
        direction=out[d:2 * d],
        normal=out[4:6] if d == 2 else None,
        form_error=form,
        deviations=out[head:],
        rms=rms,
        covariance=out[3 * d:tail].reshape(m, m) if has_cov else None,
        parameter_names=_LINE_NAMES[d],
        condition_number=cond,
        iterations=1,
        certified=bool(certified),
    )


# The fast lane: (dimensions, least number of points, builder) per feature, as the
# registry validates them for method "least_squares".
_QUICK = {"line": ((2, 3), 2, line), "plane": ((3,), 3, plane),
          "circle": ((2,), 3, circle), "sphere": ((3,), 4, sphere)}


def quick(feature: str, points: object):
    """The least-squares fit of `points` straight on its kernel, or None.

    Only after the process has switched to the compiled tier, for a C-contiguous
    float64 array of a shape the fit accepts and at most SMALL rows; the kernel makes
    `as_points`'s checks itself. None means: take the full path.
    """
    if not _tiers._switched or type(points) is not np.ndarray:
        return None
    if points.dtype is not _F64 or points.ndim != 2 or not points.flags.c_contiguous:
        return None
    dims, least, build = _QUICK[feature]
    n, d = points.shape
    if d not in dims or not least <= n <= SMALL:
        return None
    return build(points, True)
