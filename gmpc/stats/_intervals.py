"""Confidence intervals for a mean (thesis §4.2) and for a binomial proportion."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from scipy import stats as _st

from .._numbers import pair
from .._results import Result, result
from .._validation import (
    as_sample,
    check_finite_real,
    check_int,
    check_nonnegative,
    check_open_unit,
    check_option,
)
from ..errors import InvalidInputError

__all__ = [
    "MeanInterval",
    "mean_interval",
    "mean_interval_from_summary",
    "ProportionInterval",
    "binomial_interval",
    "SIDES",
]

SIDES = ("two_sided", "upper", "lower")


def sample_for_std(values: Any, *, name: str = "data", what: str = "values") -> np.ndarray:
    """A 1-D finite sample of at least two values, enough for a standard deviation."""
    x = as_sample(values, name=name, min_size=0)
    if x.size < 2:
        raise InvalidInputError(
            f"{name} must hold at least 2 {what} to estimate a standard deviation, "
            f"got {x.size}."
        )
    return x


def t_quantile_probability(confidence: float, side: str) -> float:
    """The cumulative probability of the t quantile used for a given side."""
    return (1.0 + confidence) / 2.0 if side == "two_sided" else confidence


def _g(x: float) -> str:
    return f"{x:.7g}"


@result
class MeanInterval(Result):
    """A Student-t confidence interval (or one-sided bound) for a normal mean.

    Attributes
    ----------
    n : int
        Number of observations.
    mean, std : float
        Sample mean and sample standard deviation (divisor n - 1).
    confidence : float
        The confidence level, e.g. 0.95.
    side : str
        ``"two_sided"``: low < mu < high; ``"upper"``: an upper bound, mu < high
        (low is -inf); ``"lower"``: a lower bound, mu > low (high is +inf).
    df : int
        Degrees of freedom, n - 1.
    t : float
        The t quantile used, t(t_probability, df).
    t_probability : float
        Its cumulative probability: (1 + confidence)/2 two-sided, confidence one-sided.
    standard_error : float
        std / sqrt(n).
    half_width : float
        t * standard_error.
    low, high : float
        The interval; an open end is -inf or +inf (null in JSON).
    """

    n: int
    mean: float
    std: float
    confidence: float
    side: str
    df: int
    t: float
    t_probability: float
    standard_error: float
    half_width: float
    low: float
    high: float

    _extra_dict = ("formula",)

    @property
    def formula(self) -> str:
        """The interval as the thesis writes it, with the numbers filled in."""
        tq = f"t({_g(self.t_probability)}, {self.df}) = {self.t:.4f}"
        core = f"{_g(self.mean)} {{op}} {self.t:.4f} x {_g(self.std)}/sqrt({self.n})"
        if self.side == "two_sided":
            low, high = pair(self.low, self.high, digits=7)  # equal decimals
            return f"{tq}; mu in {core.format(op='+-')} = ({low}, {high})"
        if self.side == "upper":
            return f"{tq}; mu < {core.format(op='+')} = {_g(self.high)}"
        return f"{tq}; mu > {core.format(op='-')} = {_g(self.low)}"

    def contains(self, value: float) -> bool:
        """Whether `value` lies inside the interval (ends included)."""
        return bool(self.low <= value <= self.high)


def _check_side(side: Any) -> str:
    return check_option(side, name="side", choices=SIDES)


def mean_interval_from_summary(mean: float, std: float, n: int, *, confidence: float = 0.95,
                               side: str = "two_sided") -> MeanInterval:
    """A t interval for the mean from summary statistics.

    Parameters
    ----------
    mean : float
        The sample mean.
    std : float
        The sample standard deviation (divisor n - 1), >= 0.
    n : int
        The number of observations, >= 2.
    confidence : float
        The confidence level, strictly between 0 and 1.
    side : {"two_sided", "upper", "lower"}
        A two-sided interval, an upper bound or a lower bound.

    Returns
    -------
    MeanInterval
    """
    mean = check_finite_real(mean, name="mean")
    std = check_nonnegative(std, name="std")
    n = check_int(n, name="n", minimum=2)
    confidence = check_open_unit(confidence, name="confidence")
    side = _check_side(side)
    df = n - 1
    prob = t_quantile_probability(confidence, side)
    t = float(_st.t.ppf(prob, df))
    se = std / math.sqrt(n)
    half = t * se
    low = mean - half if side in ("two_sided", "lower") else -math.inf
    high = mean + half if side in ("two_sided", "upper") else math.inf
    return MeanInterval(n=n, mean=mean, std=std, confidence=confidence, side=side, df=df,
                        t=t, t_probability=prob, standard_error=se, half_width=half,
                        low=low, high=high)


def mean_interval(data: Any, *, confidence: float = 0.95,
                  side: str = "two_sided") -> MeanInterval:
    """A Student-t confidence interval for the mean of normal data (thesis §4.2).

    Parameters
    ----------
    data : array_like
        One-dimensional observations; at least two.
    confidence : float
        The confidence level, strictly between 0 and 1.
    side : {"two_sided", "upper", "lower"}
        ``"two_sided"`` gives mean +- t((1+c)/2, n-1) s/sqrt(n); ``"upper"`` the bound
        mu < mean + t(c, n-1) s/sqrt(n) (the thesis's Tables 4.2 and 4.3); ``"lower"``
        the bound mu > mean - t(c, n-1) s/sqrt(n).

    Returns
    -------
    MeanInterval

    Examples
    --------
    >>> iv = mean_interval([6.18151, 6.18124, 6.17984, 6.18098, 6.18132, 6.18135],
    ...                    confidence=0.99)
    >>> round(iv.t, 3), round(iv.low, 6), round(iv.high, 6)
    (4.032, 6.180031, 6.182049)
    """
    x = sample_for_std(data)
    return mean_interval_from_summary(float(np.mean(x)), float(np.std(x, ddof=1)), x.size,
                                      confidence=confidence, side=side)


@result
class ProportionInterval(Result):
    """A confidence interval for a binomial proportion.

    Attributes
    ----------
    successes, trials : int
        The counts.
    proportion : float
        successes / trials.
    confidence : float
        The confidence level.
    method : str
        ``"clopper_pearson"`` (exact, conservative) or ``"wilson"``.
    low, high : float
        The interval.
    """

    successes: int
    trials: int
    proportion: float
    confidence: float
    method: str
    low: float
    high: float

    def contains(self, value: float) -> bool:
        """Whether `value` lies inside the interval (ends included)."""
        return bool(self.low <= value <= self.high)


def binomial_interval(successes: int, trials: int, *, confidence: float = 0.99,
                      method: str = "clopper_pearson") -> ProportionInterval:
    """A confidence interval for a proportion from `successes` out of `trials`.

    Parameters
    ----------
    successes : int
        Number of successes, 0 <= successes <= trials.
    trials : int
        Number of independent trials, >= 1.
    confidence : float
        The confidence level, strictly between 0 and 1.
    method : {"clopper_pearson", "wilson"}
        Clopper-Pearson is exact (its coverage is at least `confidence`); Wilson is
        shorter and close to nominal on average.

    Returns
    -------
    ProportionInterval
    """
    from statsmodels.stats.proportion import proportion_confint

    trials = check_int(trials, name="trials", minimum=1)
    successes = check_int(successes, name="successes", minimum=0, maximum=trials)
    confidence = check_open_unit(confidence, name="confidence")
    method = check_option(method, name="method", choices=("clopper_pearson", "wilson"))
    sm_method = {"clopper_pearson": "beta", "wilson": "wilson"}[method]
    low, high = proportion_confint(successes, trials, alpha=1.0 - confidence,
                                   method=sm_method)
    # statsmodels returns NaN-free but float-noisy ends at 0 and n; clamp them exactly.
    low = 0.0 if successes == 0 else float(low)
    high = 1.0 if successes == trials else float(high)
    return ProportionInterval(successes=successes, trials=trials,
                              proportion=successes / trials, confidence=confidence,
                              method=method, low=low, high=high)
