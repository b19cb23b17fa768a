"""Exact normal tolerance factors and tolerance intervals.

A tolerance interval mean +- k s covers at least a proportion `coverage` of a normal
population with probability `confidence`. The one-sided factor is a noncentral-t
quantile; the two-sided factor is the root of the exact integral over the sample
mean (see Krishnamoorthy and Mathew, *Statistical Tolerance Regions*, Wiley 2009),
evaluated by Gauss-Legendre quadrature. Both reproduce the ISO 16269-6 tables.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from scipy import optimize, special
from scipy import stats as _st

from .._results import Result, result
from .._validation import check_int, check_open_unit, check_option
from ._intervals import SIDES, sample_for_std

__all__ = ["tolerance_factor", "tolerance_interval", "ToleranceInterval"]

# 64 Gauss-Legendre nodes on [0, 9/sqrt(n)] reproduce the factor to 1e-13 for n >= 2.
_NODES, _WEIGHTS = np.polynomial.legendre.leggauss(64)


def _half_width_for_content(x: np.ndarray, coverage: float) -> np.ndarray:
    """r(x) with Phi(x + r) - Phi(x - r) = coverage, by vectorised bisection."""
    lo = np.zeros_like(x)
    hi = x + 10.0 + special.ndtri((1.0 + coverage) / 2.0)
    for _ in range(80):  # 80 halvings take the bracket below float64 resolution
        mid = 0.5 * (lo + hi)
        short = special.ndtr(x + mid) - special.ndtr(x - mid) < coverage
        lo = np.where(short, mid, lo)
        hi = np.where(short, hi, mid)
    return 0.5 * (lo + hi)


def _two_sided_factor(n: int, coverage: float, confidence: float) -> float:
    # confidence(k) = sqrt(2n/pi) int_0^inf P(chi2_nu > nu r(x)^2 / k^2) exp(-n x^2/2) dx
    nu = n - 1
    b = 9.0 / math.sqrt(n)  # exp(-n x^2/2) < 3e-18 beyond
    x = (_NODES + 1.0) * (b / 2.0)
    w = _WEIGHTS * (b / 2.0) * np.exp(-n * x * x / 2.0) * math.sqrt(2.0 * n / math.pi)
    r2 = _half_width_for_content(x, coverage) ** 2

    def excess(k: float) -> float:
        return float(np.sum(w * _st.chi2.sf(nu * r2 / (k * k), nu))) - confidence

    return float(optimize.brentq(excess, 1e-6, 1e6, xtol=1e-14, rtol=1e-15))


def _one_sided_factor(n: int, coverage: float, confidence: float) -> float:
    nc = float(special.ndtri(coverage)) * math.sqrt(n)
    return float(_st.nct.ppf(confidence, n - 1, nc)) / math.sqrt(n)


def tolerance_factor(n: int, *, coverage: float = 0.95, confidence: float = 0.95,
                     side: str = "two_sided") -> float:
    """The exact normal tolerance factor k.

    Parameters
    ----------
    n : int
        Sample size, >= 2.
    coverage : float
        The proportion of the population to cover, strictly between 0 and 1.
    confidence : float
        The confidence level, strictly between 0 and 1.
    side : {"two_sided", "upper", "lower"}
        ``"two_sided"``: mean +- k s; ``"upper"``/``"lower"``: mean + k s or mean - k s
        (the one-sided factor is the same for both).

    Returns
    -------
    float

    Examples
    --------
    >>> round(tolerance_factor(10), 4), round(tolerance_factor(10, side="upper"), 4)
    (3.3934, 2.911)
    """
    n = check_int(n, name="n", minimum=2)
    coverage = check_open_unit(coverage, name="coverage")
    confidence = check_open_unit(confidence, name="confidence")
    side = check_option(side, name="side", choices=SIDES)
    if side == "two_sided":
        return _two_sided_factor(n, coverage, confidence)
    return _one_sided_factor(n, coverage, confidence)


@result
class ToleranceInterval(Result):
    """A normal tolerance interval mean +- k s.

    Attributes
    ----------
    n : int
        Number of observations.
    mean, std : float
        Sample mean and standard deviation (divisor n - 1).
    coverage, confidence : float
        The population proportion covered and the confidence level.
    side : str
        ``"two_sided"``, ``"upper"`` (high = mean + k s, low = -inf) or ``"lower"``.
    k : float
        The exact tolerance factor.
    low, high : float
        The interval; an open end is -inf or +inf (null in JSON).
    """

    n: int
    mean: float
    std: float
    coverage: float
    confidence: float
    side: str
    k: float
    low: float
    high: float


def tolerance_interval(data: Any, *, coverage: float = 0.95, confidence: float = 0.95,
                       side: str = "two_sided") -> ToleranceInterval:
    """A normal tolerance interval from data, with the exact factor.

    Parameters
    ----------
    data : array_like
        One-dimensional observations; at least two.
    coverage, confidence : float
        As in :func:`tolerance_factor`.
    side : {"two_sided", "upper", "lower"}
        As in :func:`tolerance_factor`.

    Returns
    -------
    ToleranceInterval
    """
    x = sample_for_std(data)
    side = check_option(side, name="side", choices=SIDES)
    k = tolerance_factor(x.size, coverage=coverage, confidence=confidence, side=side)
    mean = float(np.mean(x))
    std = float(np.std(x, ddof=1))
    low = mean - k * std if side in ("two_sided", "lower") else -math.inf
    high = mean + k * std if side in ("two_sided", "upper") else math.inf
    return ToleranceInterval(n=x.size, mean=mean, std=std, coverage=coverage,
                             confidence=confidence, side=side, k=k, low=low, high=high)
