"""Three-valued conformance decisions (ISO 14253-1) and the thesis's lot rule (§3.5.2)."""

from __future__ import annotations

import dataclasses
import enum
import math
from typing import Any

from scipy import special

from .._results import Result, result
from .._validation import (
    as_sample,
    check_finite_real,
    check_nonnegative,
    check_open_unit,
    check_option,
    check_positive,
)
from ..errors import InvalidInputError
from ._intervals import mean_interval, sample_for_std

__all__ = [
    "Verdict",
    "Decision",
    "conformance_decision",
    "ReferenceInterval",
    "reference_interval",
]


class Verdict(enum.StrEnum):
    """The three outcomes of a conformance decision."""

    CONFORMANCE_PROVEN = "conformance_proven"
    NONCONFORMANCE_PROVEN = "nonconformance_proven"
    NOT_PROVEN = "not_proven"

    def __str__(self) -> str:
        return self.value.replace("_", " ")


@result
class Decision(Result):
    """A conformance decision for one measured value.

    Attributes
    ----------
    verdict : Verdict
        Conformance proven (the value lies in the acceptance zone), nonconformance
        proven (it lies outside the limits by more than the guard band), or neither.
    value : float
        The measured value y.
    lower, upper : float
        The limits; an absent limit is -inf or +inf (null in JSON).
    uncertainty : float
        The expanded uncertainty U of the value.
    coverage_factor : float
        k, with U = k u.
    guard_band : float
        The distance g by which the acceptance zone lies inside the limits and the
        rejection zone outside them (ISO 14253-1: g = U).
    acceptance_low, acceptance_high : float
        The acceptance (conformance) zone [lower + g, upper - g].
    rejection_low, rejection_high : float
        Nonconformance is proven below rejection_low = lower - g or above
        rejection_high = upper + g.
    conformance_probability : float
        P(lower <= Y <= upper) for the true value Y ~ N(y, u^2), u = U / k.
    rule : str
        The decision rule applied.
    reason : str
        One sentence explaining the verdict.
    """

    verdict: Verdict
    value: float
    lower: float
    upper: float
    uncertainty: float
    coverage_factor: float
    guard_band: float
    acceptance_low: float
    acceptance_high: float
    rejection_low: float
    rejection_high: float
    conformance_probability: float
    rule: str
    reason: str

    _extra_dict = ("standard_uncertainty",)

    @property
    def standard_uncertainty(self) -> float:
        """The standard uncertainty U / k."""
        return self.uncertainty / self.coverage_factor


def _fmt(x: float) -> str:
    return f"{x:.7g}"


def _zone(low: float, high: float) -> str:
    if math.isinf(low):
        return f"up to {_fmt(high)}"
    if math.isinf(high):
        return f"from {_fmt(low)} up"
    return f"{_fmt(low)} to {_fmt(high)}"


def _conformance_probability(y: float, low: float, high: float, u: float) -> float:
    if u == 0.0:
        return 1.0 if low <= y <= high else 0.0
    p_high = 1.0 if math.isinf(high) else float(special.ndtr((high - y) / u))
    p_low = 0.0 if math.isinf(low) else float(special.ndtr((low - y) / u))
    return max(0.0, p_high - p_low)


def _spec_text(lower: float, upper: float, limits_name: str) -> tuple[str, str]:
    """The limits in words, whole and as 'a limit of ...'."""
    if math.isinf(lower):
        whole = f"the upper limit {_fmt(upper)}"
        return whole, whole
    if math.isinf(upper):
        whole = f"the lower limit {_fmt(lower)}"
        return whole, whole
    whole = f"the {limits_name} {_fmt(lower)} to {_fmt(upper)}"
    return whole, f"a limit of {whole}"


def _decide(value: float, lower: float, upper: float, uncertainty: float,
            coverage_factor: float, guard_band: float, *, rule: str,
            limits_name: str) -> Decision:
    acc_low, acc_high = lower + guard_band, upper - guard_band
    rej_low, rej_high = lower - guard_band, upper + guard_band
    y = _fmt(value)
    spec, a_limit = _spec_text(lower, upper, limits_name)
    g = _fmt(guard_band)
    if acc_low <= value <= acc_high:
        verdict = Verdict.CONFORMANCE_PROVEN
        if guard_band > 0:
            reason = (f"{y} lies in the acceptance zone {_zone(acc_low, acc_high)} "
                      f"({spec} narrowed by the guard band {g}).")
        else:
            reason = f"{y} lies within {spec}."
    elif value < rej_low or value > rej_high:
        verdict = Verdict.NONCONFORMANCE_PROVEN
        if guard_band > 0:
            reason = f"{y} lies outside {spec} by more than the guard band {g}."
        else:
            reason = f"{y} lies outside {spec}."
    else:
        verdict = Verdict.NOT_PROVEN
        if acc_low > acc_high:
            reason = (f"the guard band {g} leaves no acceptance zone inside {spec}, and "
                      f"{y} is not outside it by more than the guard band, so neither "
                      "conformance nor nonconformance is proven.")
        else:
            reason = (f"{y} lies within the guard band {g} of {a_limit}, so neither "
                      "conformance nor nonconformance is proven.")
    prob = _conformance_probability(value, lower, upper, uncertainty / coverage_factor)
    return Decision(verdict=verdict, value=value, lower=lower, upper=upper,
                    uncertainty=uncertainty, coverage_factor=coverage_factor,
                    guard_band=guard_band, acceptance_low=acc_low, acceptance_high=acc_high,
                    rejection_low=rej_low, rejection_high=rej_high,
                    conformance_probability=prob, rule=rule, reason=reason)


def conformance_decision(value: float, *, lower: float | None = None,
                         upper: float | None = None, uncertainty: float,
                         coverage_factor: float = 2.0,
                         guard_band: float | None = None) -> Decision:
    """Decide conformance of a measured value with its uncertainty (ISO 14253-1).

    Conformance is proven when lower + g <= value <= upper - g, nonconformance when
    value < lower - g or value > upper + g, and neither in between. ISO 14253-1 sets
    the guard band g to the expanded uncertainty U.

    Parameters
    ----------
    value : float
        The measured value.
    lower, upper : float, optional
        The specification limits; at least one, and lower < upper when both.
    uncertainty : float
        The expanded uncertainty U of the measurement, >= 0.
    coverage_factor : float
        k with U = k u, used for the conformance probability; 2 by default
        (about 95 % coverage).
    guard_band : float, optional
        g; defaults to U. A different g (a stricter or more lenient rule agreed
        between supplier and customer) changes the zones, not the probability.

    Returns
    -------
    Decision

    Examples
    --------
    >>> d = conformance_decision(10.004, lower=9.99, upper=10.01, uncertainty=0.003)
    >>> str(d.verdict), round(d.conformance_probability, 4)
    ('conformance proven', 1.0)
    >>> str(conformance_decision(10.009, lower=9.99, upper=10.01, uncertainty=0.003).verdict)
    'not proven'
    """
    value = check_finite_real(value, name="value")
    if lower is None and upper is None:
        raise InvalidInputError(
            "conformance_decision needs lower, upper or both limits, got neither."
        )
    low = -math.inf if lower is None else check_finite_real(lower, name="lower")
    high = math.inf if upper is None else check_finite_real(upper, name="upper")
    if not low < high:
        raise InvalidInputError(f"lower ({lower!r}) must be less than upper ({upper!r}).")
    uncertainty = check_nonnegative(uncertainty, name="uncertainty")
    coverage_factor = check_positive(coverage_factor, name="coverage_factor")
    g = uncertainty if guard_band is None else check_nonnegative(guard_band,
                                                                 name="guard_band")
    return _decide(value, low, high, uncertainty, coverage_factor, g,
                   rule="ISO 14253-1", limits_name="specification")


_KINDS = ("confidence", "prediction")


@result
class ReferenceInterval(Result):
    """The thesis's reference interval from repeated measurements of a master part.

    Attributes
    ----------
    n : int
        Number of master measurements.
    mean, std : float
        Their mean R and standard deviation s.
    confidence : float
        The confidence level.
    kind : str
        ``"confidence"``: R +- t s/sqrt(n), the thesis's rule (§3.5.2, step 5), an
        interval for the master's mean; ``"prediction"``: R +- t s sqrt(1 + 1/n), an
        interval for one new measurement of a part like the master.
    t : float
        t((1 + confidence)/2, n - 1).
    half_width : float
        The half-width of the interval.
    low, high : float
        The interval.
    """

    n: int
    mean: float
    std: float
    confidence: float
    kind: str
    t: float
    half_width: float
    low: float
    high: float

    _extra_dict = ("false_rejection_probability",)

    @property
    def false_rejection_probability(self) -> float:
        """Chance that one measurement of a part like the master falls outside.

        R' - R is normal with variance sigma^2 (1 + 1/n), so (R' - R)/(s sqrt(1 + 1/n))
        is t with n - 1 degrees of freedom. For the prediction interval this is
        1 - confidence; for the thesis's confidence interval it is
        P(|t| > t_q / sqrt(n + 1)), much larger.
        """
        from scipy import stats as _st

        cut = self.t if self.kind == "prediction" else self.t / math.sqrt(self.n + 1.0)
        return float(2.0 * _st.t.sf(cut, self.n - 1))

    def decide(self, value: float, *, uncertainty: float = 0.0,
               coverage_factor: float = 2.0) -> Decision:
        """Accept or reject one later part's measurement R'.

        Parameters
        ----------
        value : float
            The part's measurement R'.
        uncertainty : float
            The expanded uncertainty of R', used as a guard band; 0 reproduces the
            thesis's two-way rule (inside: accept, outside: reject).
        coverage_factor : float
            k with U = k u.

        Returns
        -------
        Decision
            With rule ``"thesis §3.5.2 lot rule"``.
        """
        value = check_finite_real(value, name="value")
        uncertainty = check_nonnegative(uncertainty, name="uncertainty")
        coverage_factor = check_positive(coverage_factor, name="coverage_factor")
        form = "R +- t s/sqrt(n)" if self.kind == "confidence" else \
            "R +- t s sqrt(1 + 1/n)"
        name = f"{100 * self.confidence:.4g}% reference interval ({form}, t = {self.t:.4g})"
        decision = _decide(value, self.low, self.high, uncertainty, coverage_factor,
                           uncertainty, rule="thesis §3.5.2 lot rule", limits_name=name)
        action = {Verdict.CONFORMANCE_PROVEN: "accept the part",
                  Verdict.NONCONFORMANCE_PROVEN: "reject the part",
                  Verdict.NOT_PROVEN: "remeasure or decide by agreement"}[decision.verdict]
        return dataclasses.replace(decision, reason=f"{decision.reason[:-1]}: {action}.")

    def decide_all(self, values: Any, *, uncertainty: float = 0.0,
                   coverage_factor: float = 2.0) -> tuple[Decision, ...]:
        """:meth:`decide` for each of `values`."""
        arr = as_sample(values, name="values", min_size=1)
        return tuple(self.decide(float(v), uncertainty=uncertainty,
                                 coverage_factor=coverage_factor) for v in arr)


def reference_interval(master: Any, *, confidence: float = 0.95,
                       kind: str = "confidence") -> ReferenceInterval:
    """The reference interval of the thesis's lot rule (§3.5.2, step 5).

    Parameters
    ----------
    master : array_like
        Repeated measurements R of the master part; at least two.
    confidence : float
        The confidence level, strictly between 0 and 1 (the thesis uses 0.95 and
        0.99).
    kind : {"confidence", "prediction"}
        ``"confidence"`` is the thesis's R +- t s/sqrt(n). It bounds the master's
        mean, not a new part's measurement, so it rejects good parts far more often
        than 1 - confidence (see :attr:`ReferenceInterval.false_rejection_probability`);
        ``"prediction"`` uses R +- t s sqrt(1 + 1/n), which rejects a part like the
        master with probability exactly 1 - confidence.

    Returns
    -------
    ReferenceInterval
        Call :meth:`ReferenceInterval.decide` on each later part's R'.
    """
    confidence = check_open_unit(confidence, name="confidence")
    kind = check_option(kind, name="kind", choices=_KINDS)
    x = sample_for_std(master, name="master", what="measurements")
    iv = mean_interval(x, confidence=confidence, side="two_sided")
    half = iv.half_width if kind == "confidence" else iv.t * iv.std * math.sqrt(1 + 1 / iv.n)
    return ReferenceInterval(n=iv.n, mean=iv.mean, std=iv.std, confidence=confidence,
                             kind=kind, t=iv.t, half_width=half, low=iv.mean - half,
                             high=iv.mean + half)
