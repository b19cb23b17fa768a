"""Sampling plans against their OC, brute force and classical references."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from scipy import special, stats

from gmpc.errors import InvalidInputError
from gmpc.inspection import attributes_plan, variables_plan
from gmpc.stats import binomial_interval


def _meets(n, c, p1, p2, a, b):
    return stats.binom.cdf(c, n, p1) >= 1 - a and stats.binom.cdf(c, n, p2) <= b


def test_attributes_plan_meets_both_risks_with_the_fewest_parts():
    plan = attributes_plan(aql=0.01, ltpd=0.08, producer_risk=0.05, consumer_risk=0.10)
    n, c = plan.sample_size, plan.acceptance_number
    assert _meets(n, c, 0.01, 0.08, 0.05, 0.10)
    # brute force: no smaller sample meets both risks with any acceptance number
    assert not any(_meets(m, k, 0.01, 0.08, 0.05, 0.10) for m in range(1, n)
                   for k in range(m + 1))
    assert plan.producer_risk_actual == pytest.approx(1 - stats.binom.cdf(c, n, 0.01))


def test_attributes_plan_agrees_with_camerons_poisson_factors():
    # Cameron (1952): for c = 2, P(X <= 2) = 0.95 at np = 0.818 and 0.10 at np = 5.322;
    # p2/p1 = 8 lies between the ratios for c = 2 (6.51) and c = 1 (10.96), so c = 2 and
    # n near 5.322/0.08 = 66.5 (Poisson); the exact binomial plan is at most 2 parts off.
    assert stats.poisson.ppf(0.05, 0.818) <= 2
    plan = attributes_plan(aql=0.01, ltpd=0.08)
    assert plan.acceptance_number == 2
    assert abs(plan.sample_size - 66.5) <= 2


def test_hypergeometric_plan_for_a_finite_lot():
    plan = attributes_plan(aql=0.01, ltpd=0.08, lot_size=200, oc="hypergeometric")
    n, c = plan.sample_size, plan.acceptance_number
    ok = stats.hypergeom.cdf(c, 200, 2, n) >= 0.95 and stats.hypergeom.cdf(c, 200, 16, n) <= 0.1
    assert ok
    assert not any(stats.hypergeom.cdf(k, 200, 2, m) >= 0.95 and
                   stats.hypergeom.cdf(k, 200, 16, m) <= 0.1
                   for m in range(1, n) for k in range(m + 1))
    assert plan.probability(0.08) == pytest.approx(stats.hypergeom.cdf(c, 200, 16, n))


def test_aql_with_a_given_sample_size_takes_the_smallest_c():
    plan = attributes_plan(aql=0.01, sample_size=50)
    c = plan.acceptance_number
    assert stats.binom.cdf(c, 50, 0.01) >= 0.95 > stats.binom.cdf(c - 1, 50, 0.01)


def test_variables_plan_matches_the_wallis_approximation():
    plan = variables_plan(aql=0.01, ltpd=0.08)
    za, zb = special.ndtri(0.95), special.ndtri(0.90)
    z1, z2 = -special.ndtri(0.01), -special.ndtri(0.08)
    k = (z1 * zb + z2 * za) / (za + zb)
    n = (1 + k**2 / 2) * ((za + zb) / (z1 - z2)) ** 2
    assert abs(plan.k - k) < 0.05
    assert abs(plan.sample_size - n) <= 3
    assert plan.producer_risk_actual <= 0.05 and plan.consumer_risk_actual <= 0.10


def test_variables_oc_by_simulation(rng):
    # independent check: normal lots with a share p beyond U, accepted when (U - mean)/s >= k
    plan = variables_plan(aql=0.02, ltpd=0.12)
    n, k = plan.sample_size, plan.k
    for p in (0.02, 0.12):
        x = rng.standard_normal((4000, n)) + special.ndtri(p)  # U = 0
        q = -x.mean(axis=1) / x.std(axis=1, ddof=1)
        accepted = int(np.sum(q >= k))
        iv = binomial_interval(accepted, 4000, confidence=0.99)
        assert iv.contains(plan.probability(p)), (p, iv, plan.probability(p))


def test_bad_plans_are_refused():
    with pytest.raises(InvalidInputError, match=re.escape("ltpd (0.01) must exceed aql (0.02)")):
        attributes_plan(aql=0.02, ltpd=0.01)
    with pytest.raises(InvalidInputError, match="give either ltpd or sample_size"):
        attributes_plan(aql=0.01, ltpd=0.05, sample_size=20)
    with pytest.raises(InvalidInputError, match="lot_size is required"):
        attributes_plan(aql=0.01, ltpd=0.05, oc="hypergeometric")
    with pytest.raises(InvalidInputError, match=re.escape("p must lie in [0, 1]")):
        attributes_plan(aql=0.01, ltpd=0.05).probability(1.5)
    assert math.isclose(attributes_plan(aql=0.01, ltpd=0.05).probability(0.0), 1.0)
