"""Lot sampling plans: attributes (ISO 2859-1 style) and variables (ISO 3951-1 style).

The plans are computed from their operating characteristic (OC), never read from the
standards' tables:

- attributes: a sample of n parts is accepted when it holds at most c rejected parts.
  P_a(p) = P(X <= c) with X binomial(n, p) for parts from a running process (type B),
  or hypergeometric(N, D = round(p N), n) for one isolated lot of N parts (type A);
- variables, the s-method for one specification limit: accept when
  Q = (U - mean)/s >= k (or (mean - L)/s >= k). For a normal characteristic with a
  fraction p beyond the limit, sqrt(n) Q has the noncentral t law with n - 1 degrees of
  freedom and noncentrality sqrt(n) z_(1-p), so P_a(p) is exact.

Given an AQL (p1, producer's risk alpha) and an LTPD (p2, consumer's risk beta), the
plan is the smallest n (then the smallest c, or a k) with P_a(p1) >= 1 - alpha and
P_a(p2) <= beta. Given an AQL and a sample size only, c is the smallest acceptance
number that meets the producer's risk.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .._results import Result, result
from .._validation import check_int, check_open_unit, check_option
from ..errors import InvalidInputError

__all__ = ["SamplingPlan", "attributes_plan", "variables_plan", "oc_probability"]

_MAX_N = 10_000


@result
class SamplingPlan(Result):
    """A lot sampling plan and its operating characteristic.

    Attributes
    ----------
    method : str
        ``"attributes"`` or ``"variables"``.
    sample_size : int
        n, the parts inspected from each lot.
    acceptance_number : int or None
        c (attributes): the lot is accepted with at most c rejected parts.
    k : float or None
        The acceptability constant (variables): accept when Q >= k.
    oc : str
        ``"binomial"`` (type B, parts from a process), ``"hypergeometric"`` (type A,
        one lot of `lot_size` parts) or ``"noncentral_t"`` (variables).
    lot_size : int or None
        N, for the hypergeometric OC.
    aql, ltpd : float or None
        The fractions nonconforming p1 and p2 the plan was designed for.
    producer_risk, consumer_risk : float or None
        alpha and beta of the design.
    producer_risk_actual, consumer_risk_actual : float or None
        1 - P_a(aql) and P_a(ltpd) of the plan as computed.
    curve_p, curve_pa : numpy.ndarray
        The OC curve: lot fractions nonconforming and their acceptance probabilities.
    formula : str
        The acceptance rule and the OC in words.
    """

    method: str
    sample_size: int
    acceptance_number: int | None
    k: float | None
    oc: str
    lot_size: int | None
    aql: float | None
    ltpd: float | None
    producer_risk: float | None
    consumer_risk: float | None
    producer_risk_actual: float | None
    consumer_risk_actual: float | None
    curve_p: np.ndarray
    curve_pa: np.ndarray
    formula: str

    def probability(self, p: Any) -> Any:
        """P_a(p): the probability that a lot with fraction nonconforming p is accepted."""
        return oc_probability(self, p)


def _attr_pa(p: np.ndarray, n: int, c: int, oc: str, lot: int | None) -> np.ndarray:
    from scipy import stats

    p = np.asarray(p, dtype=float)
    if oc == "binomial":
        return stats.binom.cdf(c, n, p)
    defectives = np.rint(p * lot).astype(int)
    return stats.hypergeom.cdf(c, lot, defectives, n)


def _var_pa(p: np.ndarray, n: int, k: float) -> np.ndarray:
    from scipy import special, stats

    p = np.asarray(p, dtype=float)
    out = np.empty(p.shape)
    out[p <= 0.0] = 1.0
    out[p >= 1.0] = 0.0
    mid = (p > 0.0) & (p < 1.0)
    z = -special.ndtri(p[mid])  # z_(1-p)
    out[mid] = stats.nct.sf(k * math.sqrt(n), n - 1, math.sqrt(n) * z)
    return out


def oc_probability(plan: SamplingPlan, p: Any) -> Any:
    """The acceptance probability P_a(p) of `plan` at lot fraction(s) nonconforming `p`."""
    arr = np.asarray(p, dtype=float)
    if not np.isfinite(arr).all() or np.any((arr < 0) | (arr > 1)):
        raise InvalidInputError(f"p must lie in [0, 1], got {p!r}.")
    if plan.method == "attributes":
        out = _attr_pa(arr, plan.sample_size, plan.acceptance_number, plan.oc,
                       plan.lot_size)
    else:
        out = _var_pa(arr, plan.sample_size, plan.k)
    return float(out) if out.ndim == 0 else out


def _curve(top: float) -> np.ndarray:
    return np.linspace(0.0, min(1.0, max(top, 0.01)), 41)


def _risks(aql: Any, ltpd: Any, producer_risk: Any, consumer_risk: Any):
    p1 = check_open_unit(aql, name="aql")
    p2 = None if ltpd is None else check_open_unit(ltpd, name="ltpd")
    a = check_open_unit(producer_risk, name="producer_risk")
    b = None if p2 is None else check_open_unit(consumer_risk, name="consumer_risk")
    if p2 is not None and not p2 > p1:
        raise InvalidInputError(f"ltpd ({ltpd!r}) must exceed aql ({aql!r}): the plan must "
                                "tell a good lot from a bad one.")
    if b is not None and a + b >= 1.0:
        raise InvalidInputError(f"producer_risk ({producer_risk!r}) and consumer_risk "
                                f"({consumer_risk!r}) must add up to less than 1.")
    return p1, p2, a, b


def attributes_plan(*, aql: float, ltpd: float | None = None, producer_risk: float = 0.05,
                    consumer_risk: float = 0.10, sample_size: int | None = None,
                    lot_size: int | None = None, oc: str = "binomial") -> SamplingPlan:
    """A single sampling plan by attributes (n, c) from its OC (ISO 2859-1 style).

    Parameters
    ----------
    aql : float
        p1, the acceptable quality level as a fraction nonconforming (0.01 is 1 %).
    ltpd : float, optional
        p2 > p1, the lot tolerance fraction nonconforming (limiting quality). With it,
        n and c are chosen so that both risks hold.
    producer_risk, consumer_risk : float
        alpha, the largest chance of rejecting a lot at the AQL, and beta, the largest
        chance of accepting one at the LTPD.
    sample_size : int, optional
        n, when no LTPD is given: c is then the smallest acceptance number with
        P_a(aql) >= 1 - alpha.
    lot_size : int, optional
        N, needed for the hypergeometric OC.
    oc : {"binomial", "hypergeometric"}
        Binomial (parts from a process, type B) or hypergeometric (one lot of N, type A).

    Returns
    -------
    SamplingPlan

    Examples
    --------
    >>> plan = attributes_plan(aql=0.01, ltpd=0.08)
    >>> plan.sample_size, plan.acceptance_number
    (65, 2)
    """
    oc = check_option(oc, name="oc", choices=("binomial", "hypergeometric"))
    p1, p2, a, b = _risks(aql, ltpd, producer_risk, consumer_risk)
    lot = None if lot_size is None else check_int(lot_size, name="lot_size", minimum=1)
    if oc == "hypergeometric" and lot is None:
        raise InvalidInputError("lot_size is required for the hypergeometric OC.")
    cap = _MAX_N if lot is None else lot
    if p2 is None:
        if sample_size is None:
            raise InvalidInputError("give ltpd, or sample_size beside aql (the standard's "
                                    "sample size for the lot), to fix the plan.")
        n = check_int(sample_size, name="sample_size", minimum=1, maximum=cap)
        c = next(c for c in range(n + 1)
                 if float(_attr_pa(np.array(p1), n, c, oc, lot)) >= 1.0 - a)
        formula = (f"accept the lot when at most c = {c} of n = {n} parts are rejected; c is "
                   f"the smallest with P_a({p1:g}) >= {1 - a:g}")
    else:
        if sample_size is not None:
            raise InvalidInputError("give either ltpd or sample_size, not both: with both "
                                    "risks the plan chooses n itself.")
        found = None
        for c in range(0, cap + 1):
            # P_a falls with n: the consumer's risk needs n large, the producer's n small.
            n_lo = next((n for n in range(c + 1, cap + 1)
                         if float(_attr_pa(np.array(p2), n, c, oc, lot)) <= b), None)
            if n_lo is None:
                break
            if float(_attr_pa(np.array(p1), n_lo, c, oc, lot)) >= 1.0 - a:
                found = (n_lo, c)
                break
        if found is None:
            raise InvalidInputError(
                f"no attributes plan with n <= {cap} meets aql {p1:g} (risk {a:g}) and ltpd "
                f"{p2:g} (risk {b:g}); widen the gap between them or relax a risk.")
        n, c = found
        formula = (f"accept the lot when at most c = {c} of n = {n} parts are rejected; the "
                   f"smallest n (then c) with P_a({p1:g}) >= {1 - a:g} and P_a({p2:g}) <= "
                   f"{b:g}")
    law = ("binomial(n, p)" if oc == "binomial" else
           f"hypergeometric(N = {lot}, D = round(p N), n)")
    formula += f"; P_a(p) = P(X <= c), X ~ {law}"
    pa1 = float(_attr_pa(np.array(p1), n, c, oc, lot))
    pa2 = None if p2 is None else float(_attr_pa(np.array(p2), n, c, oc, lot))
    cp = _curve(3.0 * (p2 or 4.0 * p1))
    return SamplingPlan(method="attributes", sample_size=n, acceptance_number=c, k=None,
                        oc=oc, lot_size=lot, aql=p1, ltpd=p2, producer_risk=a,
                        consumer_risk=b, producer_risk_actual=1.0 - pa1,
                        consumer_risk_actual=pa2, curve_p=cp,
                        curve_pa=_attr_pa(cp, n, c, oc, lot), formula=formula)


def variables_plan(*, aql: float, ltpd: float, producer_risk: float = 0.05,
                   consumer_risk: float = 0.10) -> SamplingPlan:
    """A variables plan (n, k) by the s-method for one limit (ISO 3951-1 style).

    A lot is accepted when Q = (U - mean)/s >= k for an upper limit U (or
    (mean - L)/s >= k for a lower one), mean and s being those of the n measured values.
    For a normal characteristic, sqrt(n) Q follows the noncentral t law with n - 1
    degrees of freedom and noncentrality sqrt(n) z_(1-p), p the fraction beyond the
    limit; n is the smallest for which a k meets both risks, and k is the middle of the
    interval of k that do.

    Parameters
    ----------
    aql, ltpd : float
        p1 < p2, fractions beyond the limit.
    producer_risk, consumer_risk : float
        alpha and beta.

    Returns
    -------
    SamplingPlan

    Examples
    --------
    >>> plan = variables_plan(aql=0.01, ltpd=0.08)
    >>> plan.sample_size, round(plan.k, 3)
    (28, 1.821)
    """
    from scipy import special, stats

    p1, p2, a, b = _risks(aql, ltpd, producer_risk, consumer_risk)
    z1, z2 = -float(special.ndtri(p1)), -float(special.ndtri(p2))
    for n in range(3, _MAX_N + 1):
        r = math.sqrt(n)
        # P_a(p1) >= 1 - a  <=>  k sqrt(n) <= nct.ppf(a; z1); P_a(p2) <= b likewise.
        k_high = float(stats.nct.ppf(a, n - 1, r * z1)) / r
        k_low = float(stats.nct.ppf(1.0 - b, n - 1, r * z2)) / r
        if k_low <= k_high:
            k = 0.5 * (k_low + k_high)
            break
    else:  # pragma: no cover - p1 < p2 always separates before 10 000
        raise InvalidInputError("no variables plan found with n <= 10000.")
    cp = _curve(3.0 * p2)
    pa = _var_pa(cp, n, k)
    return SamplingPlan(
        method="variables", sample_size=n, acceptance_number=None, k=k, oc="noncentral_t",
        lot_size=None, aql=p1, ltpd=p2, producer_risk=a, consumer_risk=b,
        producer_risk_actual=1.0 - float(_var_pa(np.array(p1), n, k)),
        consumer_risk_actual=float(_var_pa(np.array(p2), n, k)), curve_p=cp, curve_pa=pa,
        formula=(f"accept the lot when Q = (U - mean)/s >= k = {k:.4f} for the n = {n} "
                 f"measured values (or (mean - L)/s for a lower limit); P_a(p) = P(T >= k "
                 f"sqrt(n)), T noncentral t with n - 1 df and noncentrality sqrt(n) "
                 f"z_(1-p)"))
