"""Process capability indices Cp and Cpk with confidence intervals."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from scipy import optimize, special
from scipy import stats as _st

from .._results import Result, result
from .._validation import check_finite_real, check_open_unit
from ..errors import InvalidInputError
from ._intervals import sample_for_std

__all__ = ["Capability", "capability"]


@result
class Capability(Result):
    """Capability indices of a normal process against its specification limits.

    Attributes
    ----------
    n : int
        Number of observations.
    mean, std : float
        Sample mean and standard deviation (divisor n - 1).
    lower, upper : float or None
        The specification limits (one may be None).
    confidence : float
        The confidence level of the intervals.
    cp : float or None
        (upper - lower) / (6 s); None without both limits.
    cp_low, cp_high : float or None
        Exact chi-square interval for Cp.
    cpu, cpl : float or None
        (upper - mean) / (3 s) and (mean - lower) / (3 s).
    cpk : float
        min(cpu, cpl) of the limits given.
    cpk_low, cpk_high : float
        Interval for Cpk.
    cpk_method : str
        ``"noncentral_t"`` (exact, one limit given) or ``"bissell"`` (Bissell's 1990
        normal approximation, both limits given).
    """

    n: int
    mean: float
    std: float
    lower: float | None
    upper: float | None
    confidence: float
    cp: float | None
    cp_low: float | None
    cp_high: float | None
    cpu: float | None
    cpl: float | None
    cpk: float
    cpk_low: float
    cpk_high: float
    cpk_method: str


def _one_sided_interval(index: float, n: int, confidence: float) -> tuple[float, float]:
    """Exact interval for Cpu (or Cpl) by inverting the noncentral t distribution.

    3 sqrt(n) Cpu_hat = sqrt(n)(USL - xbar)/s is noncentral t with n - 1 degrees of
    freedom and noncentrality 3 sqrt(n) Cpu.
    """
    df = n - 1
    t_obs = 3.0 * math.sqrt(n) * index
    a = (1.0 - confidence) / 2.0

    def cdf(nc: float) -> float:
        value = float(_st.nct.cdf(t_obs, df, nc))
        if not math.isfinite(value):  # scipy's cdf fails far in its upper tail
            value = 1.0 - float(_st.nct.sf(t_obs, df, nc))
        return value

    def nc_for(prob: float) -> float:
        f = lambda nc: cdf(nc) - prob  # noqa: E731
        # the noncentral t's spread is about sqrt(1 + t^2/(2 df)); bracket by a few
        span = 4.0 * math.sqrt(1.0 + t_obs * t_obs / (2.0 * df)) + 1.0
        lo, hi = t_obs - span, t_obs + span
        for _ in range(60):
            if f(lo) >= 0:
                break
            lo -= span
        for _ in range(60):
            if f(hi) <= 0:
                break
            hi += span
        return float(optimize.brentq(f, lo, hi, xtol=1e-12))

    scale = 3.0 * math.sqrt(n)
    return nc_for(1.0 - a) / scale, nc_for(a) / scale


def capability(data: Any, *, lower: float | None = None, upper: float | None = None,
               confidence: float = 0.95) -> Capability:
    """Cp and Cpk of normal data, with two-sided confidence intervals.

    Parameters
    ----------
    data : array_like
        One-dimensional observations; at least two, not all equal.
    lower, upper : float, optional
        The specification limits; at least one, and lower < upper when both.
    confidence : float
        The confidence level of the intervals, strictly between 0 and 1.

    Returns
    -------
    Capability

    Notes
    -----
    The Cp interval is exact: Cp_hat sqrt(chi2(a/2, n-1)/(n-1)) to
    Cp_hat sqrt(chi2(1-a/2, n-1)/(n-1)). With one limit Cpk is Cpu or Cpl and its
    interval is exact (noncentral t). With both limits the Cpk interval is Bissell's
    approximation Cpk +- z sqrt(1/(9n) + Cpk^2/(2(n-1))).
    """
    x = sample_for_std(data)
    confidence = check_open_unit(confidence, name="confidence")
    if lower is None and upper is None:
        raise InvalidInputError("capability needs lower, upper or both limits, got neither.")
    lower = None if lower is None else check_finite_real(lower, name="lower")
    upper = None if upper is None else check_finite_real(upper, name="upper")
    if lower is not None and upper is not None and not lower < upper:
        raise InvalidInputError(f"lower ({lower!r}) must be less than upper ({upper!r}).")
    n = x.size
    mean = float(np.mean(x))
    std = float(np.std(x, ddof=1))
    if std == 0.0:
        raise InvalidInputError(
            f"data must not all be equal (all {n} values are {x[0]!r}); capability "
            "indices need a non-zero standard deviation."
        )
    df = n - 1
    a = 1.0 - confidence
    cpu = None if upper is None else (upper - mean) / (3.0 * std)
    cpl = None if lower is None else (mean - lower) / (3.0 * std)
    cp = cp_low = cp_high = None
    if cpu is not None and cpl is not None:
        cp = (upper - lower) / (6.0 * std)
        cp_low = cp * math.sqrt(_st.chi2.ppf(a / 2.0, df) / df)
        cp_high = cp * math.sqrt(_st.chi2.ppf(1.0 - a / 2.0, df) / df)
        cpk = min(cpu, cpl)
        z = float(special.ndtri(1.0 - a / 2.0))
        half = z * math.sqrt(1.0 / (9.0 * n) + cpk * cpk / (2.0 * df))
        cpk_low, cpk_high, method = cpk - half, cpk + half, "bissell"
    else:
        cpk = cpu if cpu is not None else cpl
        cpk_low, cpk_high = _one_sided_interval(cpk, n, confidence)
        method = "noncentral_t"
    return Capability(n=n, mean=mean, std=std, lower=lower, upper=upper,
                      confidence=confidence, cp=cp, cp_low=cp_low, cp_high=cp_high,
                      cpu=cpu, cpl=cpl, cpk=cpk, cpk_low=cpk_low, cpk_high=cpk_high,
                      cpk_method=method)
