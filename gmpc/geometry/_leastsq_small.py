"""Small least-squares fits on the compiled tier: one kernel call and one result.

`tiered` picks the path by the rule in `_tiers`; the builders here turn a kernel's
output into the same result the numpy path returns. The kernels are imported at the
first compiled call only, so ``import gmpc`` and the first small fits never load numba.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

from .._results import taking_ownership
from . import _tiers
from ._results import CircleFit, PlaneFit, SphereFit

__all__ = ["SMALL", "tiered"]

_CIRCLE = taking_ownership(CircleFit)
_SPHERE = taking_ownership(SphereFit)
_PLANE = taking_ownership(PlaneFit)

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


def _radial(points: np.ndarray, make, names: tuple[str, ...], **extra):
    from . import _leastsq_kernels

    status, centre, resid, cov, iters, (has_cov, certified), info = (
        _leastsq_kernels.radial_fit(points))
    if status:
        return None
    radius, lo, hi, rms, cover, cond = info.tolist()
    if "normal" in extra:
        extra["arc_coverage"] = cover
    return make(
        method="least_squares",
        algorithm="gauss-newton",
        n_points=points.shape[0],
        center=centre,
        radius=radius,
        inner_radius=radius + lo,
        outer_radius=radius + hi,
        form_error=hi - lo,
        deviations=resid,
        rms=rms,
        covariance=cov if has_cov else None,
        parameter_names=names,
        condition_number=cond,
        iterations=iters,
        certified=certified,
        **extra,
    )


def circle(points: np.ndarray) -> CircleFit | None:
    """Least-squares circle of (n, 2) points on the compiled kernel."""
    return _radial(points, _CIRCLE, ("center_x", "center_y", "radius"), normal=None)


def sphere(points: np.ndarray) -> SphereFit | None:
    """Least-squares sphere on the compiled kernel."""
    return _radial(points, _SPHERE, ("center_x", "center_y", "center_z", "radius"))


def plane(points: np.ndarray) -> PlaneFit | None:
    """Least-squares plane on the compiled kernel."""
    from . import _leastsq_kernels

    status, centroid, normal, dev, cov, (has_cov, certified), info = (
        _leastsq_kernels.plane_fit(points))
    if status:
        return None
    lo, hi, rms, cond = info.tolist()
    return _PLANE(
        method="least_squares",
        algorithm="principal axes (Gram matrix + Gauss-Newton correction)",
        n_points=points.shape[0],
        point=centroid,
        normal=normal,
        form_error=hi - lo,
        deviations=dev,
        rms=rms,
        covariance=cov if has_cov else None,
        parameter_names=("offset", "tilt_1", "tilt_2"),
        condition_number=cond,
        iterations=1,
        certified=certified,
    )
