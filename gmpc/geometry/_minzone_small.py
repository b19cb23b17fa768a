"""Small minimum-zone fits on the compiled tier (`_minzone_kernels`), by `_tiers`' rule.

The compiled route returns None whenever its kernel hands the decision back (see
`_minzone_kernels`); the numpy path then fits the points from the start, so errors,
notes and the full global search live in one place.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

from .._results import Contact, taking_ownership
from . import _tiers
from ._circle_common import Plane, circle_result, kasa_start
from ._leastsq_small import SMALL
from ._numerics import column_condition
from ._results import CircleFit

__all__ = ["KERNELS", "COLD_FLAT", "SMALL", "EXCHANGE_NAME", "tiered_zone", "circle_zone_compiled"]

KERNELS = "_minzone_kernels"
# Compiling the roundness kernels on a fresh install took 35 s on the 2-core
# development machine (load 2.4) and 167 s at low priority under load 6-7; the
# straightness and flatness kernels took 223 s beside that second figure, so about
# 45 s at the first one's load. The switch waits that long while their cache is cold.
COLD_CIRCLE = 35.0
COLD_FLAT = 45.0
EXCHANGE_NAME = "exchange (dual simplex on the linearised zone, exact 2+2 centre)"
_CIRCLE = taking_ownership(CircleFit)


def tiered_zone(compiled: Callable[[np.ndarray], object | None],
                numpy_fit: Callable[[np.ndarray], object], points: np.ndarray, *,
                kernels: str = KERNELS, cold: float | None = None):
    """Run a small minimum-zone fit compiled when the rule says so, else on numpy.

    `kernels` names the kernel module, whose disk cache the rule looks for, and
    `cold` its compile cost in seconds (default COLD_CIRCLE, read at the call).
    """
    if _tiers.use_compiled(kernels, cold=COLD_CIRCLE if cold is None else cold):
        out = compiled(np.ascontiguousarray(points, dtype=np.float64))
        return numpy_fit(points) if out is None else out
    t0 = time.perf_counter()
    try:
        return numpy_fit(points)
    finally:
        _tiers.charge(time.perf_counter() - t0)


def circle_zone_compiled(points: np.ndarray):
    """Minimum-zone roundness on the compiled kernels, or None to let numpy decide."""
    from . import _minzone_kernels

    if points.shape[1] == 2:
        from . import _minzone_circle_kernels as frame

        status, centroid, scale, q, c0, tol = frame.circle_frame(points)
        if status:
            return None
        status, c, idx, sgn, r, iters, _ = _minzone_kernels.circle_zone(q, c0, tol)
        if status:
            return None
        centre, dev, info = frame.circle_summary(q, c, r, idx, sgn, centroid, scale)
        radius, lo, hi, rms, cover, cond = info.tolist()
        return _CIRCLE(
            method="minimum_zone", algorithm=EXCHANGE_NAME, n_points=points.shape[0],
            center=centre, radius=radius, inner_radius=lo, outer_radius=hi, normal=None,
            form_error=hi - lo, deviations=dev, rms=rms, arc_coverage=cover,
            covariance=None, parameter_names=("center_x", "center_y", "radius"),
            condition_number=cond, iterations=int(iters), certified=True,
            contacts=tuple(Contact(index=int(i), role="outer" if s > 0 else "inner",
                                   deviation=float(dev[i]))
                           for i, s in sorted(zip(idx.tolist(), sgn.tolist(), strict=True))),
            notes=())
    plane = Plane(points)
    q, tol = plane.q, plane.tol
    if q.shape[0] == 3:
        return None
    q = np.ascontiguousarray(q)
    status, c, idx, sgn, r, iters, _ = _minzone_kernels.circle_zone(q, kasa_start(q), tol)
    if status:
        return None
    d = q[idx] - c
    u = d / r[idx][:, None]
    ones = np.ones(4)
    g = np.column_stack([sgn[:, None] * np.column_stack([ones, -u]), ones])
    roles = [(int(i), "outer" if s > 0 else "inner") for i, s in zip(idx, sgn, strict=True)]
    return circle_result(plane, c, roles, method="minimum_zone", kind="mz",
                         algorithm=EXCHANGE_NAME, iterations=iters, certified=True,
                         notes=(), condition=column_condition(g), dist=r)
