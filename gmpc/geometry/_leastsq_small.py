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

__all__ = ["SMALL", "tiered", "quick", "LANES"]

# Results built positionally, the fields every result shares fixed (`taking_ownership`:
# binding a dozen keywords costs more than a 5 us line fit's own Python).
_NONE = {"contacts": (), "notes": ()}
_RADIAL = ("n_points", "center", "radius", "inner_radius", "outer_radius", "form_error",
           "deviations", "rms", "covariance", "condition_number", "iterations",
           "certified")
_GN = {"method": "least_squares", "algorithm": "gauss-newton", **_NONE}
_CIRCLE = taking_ownership(
    CircleFit, read_only=True, order=(*_RADIAL, "arc_coverage"),
    fixed={**_GN, "normal": None, "parameter_names": ("center_x", "center_y", "radius")})
_SPHERE = taking_ownership(
    SphereFit, read_only=True, order=_RADIAL,
    fixed={**_GN, "parameter_names": ("center_x", "center_y", "center_z", "radius")})
_PLANE = taking_ownership(
    PlaneFit, read_only=True,
    order=("n_points", "point", "normal", "form_error", "deviations", "rms", "covariance",
           "condition_number", "certified"),
    fixed={"method": "least_squares",
           "algorithm": "principal axes (Gram matrix + Gauss-Newton correction)",
           "parameter_names": ("offset", "tilt_1", "tilt_2"), "iterations": 1, **_NONE})
_LINE = taking_ownership(
    LineFit, read_only=True,
    order=("n_points", "point", "direction", "normal", "form_error", "deviations", "rms",
           "covariance", "parameter_names", "condition_number", "certified"),
    fixed={"method": "least_squares",
           "algorithm": "principal axis (Gram matrix + Gauss-Newton correction)",
           "iterations": 1, **_NONE})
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


def _radial(points: np.ndarray, check: bool, sphere: bool):
    n, d = points.shape
    m = d + 1
    head = d + m * m + 9
    out = np.empty(head + n)
    if _kernels()[1].radial_fit(points, out, check):
        return None
    out.setflags(write=False)  # and with it every view the result holds
    radius, lo, hi, rms, cover, cond, iters, has_cov, certified = (
        out[d + m * m:head].tolist())
    args = (n, out[:d], radius, radius + lo, radius + hi, hi - lo, out[head:], rms,
            out[d:d + m * m].reshape(m, m) if has_cov else None, cond, int(iters),
            certified > 0.0)
    return _SPHERE(*args) if sphere else _CIRCLE(*args, cover)


def circle(points: np.ndarray, check: bool = False) -> CircleFit | None:
    """Least-squares circle of (n, 2) points on the compiled kernel."""
    return _radial(points, check, False)


def sphere(points: np.ndarray, check: bool = False) -> SphereFit | None:
    """Least-squares sphere on the compiled kernel."""
    return _radial(points, check, True)


def plane(points: np.ndarray, check: bool = False) -> PlaneFit | None:
    """Least-squares plane on the compiled kernel."""
    axis = _loaded[0] if _loaded else _kernels()[0]
    head = axis.PLANE_HEAD
    n = points.shape[0]
    out = np.empty(head + n)
    if axis.plane_fit(points, out, check):
        return None
    out.setflags(write=False)
    lo, hi, rms, cond, has_cov, certified = out[15:head].tolist()
    return _PLANE(n, out[0:3], out[3:6], hi - lo, out[head:], rms,
                  out[6:15].reshape(3, 3) if has_cov else None, cond, certified > 0.0)


_LINE_NAMES = {2: ("offset", "angle"), 3: ("offset_1", "offset_2", "angle_1", "angle_2")}


# The slices of `_axis_kernels.LINE_HEAD`'s layout, built once (a slice in an
# expression is built at every call).
_P2, _D2, _N2, _C2, _F2, _DEV2 = (slice(0, 2), slice(2, 4), slice(4, 6), slice(6, 10),
                                  slice(10, 15), slice(15, None))
_NAMES2 = _LINE_NAMES[2]


def _line2(points: np.ndarray, n: int, check: bool) -> LineFit | None:
    """The planar least-squares line on the compiled kernel (see `line`)."""
    out = np.empty(15 + n)
    if (_loaded[0] if _loaded else _kernels()[0]).line_fit(points, out, check):
        return None
    out.setflags(write=False)  # and with it every view the result holds
    form, rms, cond, has_cov, certified = out[_F2].tolist()
    return _LINE(n, out[_P2], out[_D2], out[_N2], form, out[_DEV2], rms,
                 out[_C2].reshape(2, 2) if has_cov else None, _NAMES2, cond,
                 certified > 0.0)


def line(points: np.ndarray, check: bool = False) -> LineFit | None:
    """Least-squares line of 2-D or 3-D points on the compiled kernel."""
    n, d = points.shape
    if d == 2:
        return _line2(points, n, check)
    axis = _loaded[0] if _loaded else _kernels()[0]
    out = np.empty(axis.LINE_HEAD[3] + n)
    if axis.line_fit(points, out, check):
        return None
    out.setflags(write=False)
    form, rms, cond, has_cov, certified = out[25:30].tolist()
    return _LINE(n, out[0:3], out[3:6], None, form, out[30:], rms,
                 out[9:25].reshape(4, 4) if has_cov else None, _LINE_NAMES[3], cond,
                 certified > 0.0)


def _lane(dims: tuple[int, ...], least: int, build):
    """The fast lane of one feature: its least-squares fit straight on the kernel.

    Only after the process has switched to the compiled tier, for a C-contiguous
    float64 array of a shape the fit accepts and at most SMALL rows; the kernel makes
    `as_points`'s checks itself. None means: take the full path. One closure per
    feature, since a lookup and a call level are a tenth of a 5 us fit.
    """
    def lane(points: object):
        if (_tiers._switched and type(points) is np.ndarray and points.dtype is _F64
                and points.ndim == 2 and points.flags.c_contiguous):
            n, d = points.shape
            if d in dims and least <= n <= SMALL:
                return build(points, True)
        return None

    return lane


def _line_lane(points: object):
    """The line's lane (see `_lane`), straight to the planar fit.

    The most frequent small fit, where one call level is 3 % of the time.
    """
    if (_tiers._switched and type(points) is np.ndarray and points.dtype is _F64
            and points.ndim == 2 and points.flags.c_contiguous):
        n, d = points.shape
        if d == 2 and 2 <= n <= SMALL:
            return _line2(points, n, True)
        if d == 3 and 2 <= n <= SMALL:
            return line(points, True)
    return None


# The lanes, with the dimensions and least number of points the registry accepts for
# method "least_squares".
LANES = {"line": _line_lane, "plane": _lane((3,), 3, plane),
         "circle": _lane((2,), 3, circle), "sphere": _lane((3,), 4, sphere)}


def quick(feature: str, points: object):
    """The least-squares fit of `points` straight on its kernel, or None (see `_lane`)."""
    return LANES[feature](points)
