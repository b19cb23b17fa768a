"""ISO 14253-1 decisions and the thesis's lot rule (§3.5.2, step 5)."""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest
from scipy import stats as st

from gmpc.errors import InvalidInputError
from gmpc.stats import (
    Verdict,
    binomial_interval,
    conformance_decision,
    reference_interval,
)

from .thesis_doc import column

# ISO 14253-1 (domain-notes §4): conformance proven when LSL + U <= y <= USL - U,
# nonconformance when y is outside the limits by more than U, neither in between.
LSL, USL, U = 9.99, 10.01, 0.003


@pytest.mark.parametrize("y,verdict", [
    # limits 9.75 and 10.25 with U = 0.125: every zone edge is exact in binary
    (10.0, Verdict.CONFORMANCE_PROVEN),
    (9.875, Verdict.CONFORMANCE_PROVEN),       # LSL + U: the acceptance zone is closed
    (10.125, Verdict.CONFORMANCE_PROVEN),      # USL - U
    (10.1251, Verdict.NOT_PROVEN),
    (10.25, Verdict.NOT_PROVEN),               # on the limit
    (10.375, Verdict.NOT_PROVEN),              # USL + U: not yet "more than U"
    (10.3751, Verdict.NONCONFORMANCE_PROVEN),
    (9.6249, Verdict.NONCONFORMANCE_PROVEN),
    (9.8749, Verdict.NOT_PROVEN),
])
def test_zones(y, verdict):
    d = conformance_decision(y, lower=9.75, upper=10.25, uncertainty=0.125)
    assert d.verdict is verdict
    assert d.rule == "ISO 14253-1"
    assert d.guard_band == 0.125


def test_zone_limits():
    d = conformance_decision(10.0, lower=LSL, upper=USL, uncertainty=U)
    assert (d.acceptance_low, d.acceptance_high) == pytest.approx((9.993, 10.007), abs=1e-15)
    assert (d.rejection_low, d.rejection_high) == pytest.approx((9.987, 10.013), abs=1e-15)


def test_conformance_probability_is_the_normal_mass_within_the_limits():
    # Y ~ N(y, (U/k)^2): P(LSL <= Y <= USL), computed independently with scipy.stats.norm
    y, k = 10.009, 2.0
    d = conformance_decision(y, lower=LSL, upper=USL, uncertainty=U, coverage_factor=k)
    u = U / k
    ref = st.norm.cdf(USL, y, u) - st.norm.cdf(LSL, y, u)
    assert d.conformance_probability == pytest.approx(ref, rel=1e-12)
    assert d.standard_uncertainty == u


def test_one_sided_specification():
    d = conformance_decision(0.004, upper=0.01, uncertainty=0.002)
    assert d.verdict is Verdict.CONFORMANCE_PROVEN
    assert d.lower == -math.inf and d.acceptance_low == -math.inf
    assert d.conformance_probability == pytest.approx(st.norm.cdf(0.01, 0.004, 0.001))
    assert conformance_decision(0.0125, upper=0.01, uncertainty=0.002).verdict \
        is Verdict.NONCONFORMANCE_PROVEN


def test_guard_band_other_than_u():
    d = conformance_decision(10.0085, lower=LSL, upper=USL, uncertainty=U, guard_band=0.001)
    assert d.verdict is Verdict.CONFORMANCE_PROVEN
    assert d.guard_band == 0.001
    # the probability depends on U, not on the agreed guard band
    same = conformance_decision(10.0085, lower=LSL, upper=USL, uncertainty=U)
    assert d.conformance_probability == same.conformance_probability
    assert same.verdict is Verdict.NOT_PROVEN


def test_uncertainty_too_large_for_any_acceptance():
    d = conformance_decision(10.0, lower=LSL, upper=USL, uncertainty=0.015)
    assert d.verdict is Verdict.NOT_PROVEN
    assert "leaves no acceptance zone" in d.reason


def test_zero_uncertainty_is_a_plain_limit_check():
    assert conformance_decision(10.01, lower=LSL, upper=USL, uncertainty=0).verdict \
        is Verdict.CONFORMANCE_PROVEN
    d = conformance_decision(10.0101, lower=LSL, upper=USL, uncertainty=0)
    assert d.verdict is Verdict.NONCONFORMANCE_PROVEN
    assert d.conformance_probability == 0.0


def test_decision_serialises_with_the_verdict_text():
    d = conformance_decision(10.0, lower=LSL, upper=USL, uncertainty=U)
    out = json.loads(json.dumps(d.to_dict()))
    assert out["verdict"] == "conformance_proven"
    assert out["standard_uncertainty"] == pytest.approx(0.0015)
    assert str(d.verdict) == "conformance proven"


def test_decision_errors():
    with pytest.raises(InvalidInputError, match=re.escape(
            "conformance_decision needs lower, upper or both limits, got neither.")):
        conformance_decision(1.0, uncertainty=0.1)
    with pytest.raises(InvalidInputError, match=re.escape(
            "lower (2.0) must be less than upper (1.0).")):
        conformance_decision(1.5, lower=2.0, upper=1.0, uncertainty=0.1)
    with pytest.raises(InvalidInputError, match=re.escape(
            "uncertainty must be non-negative, got -0.1.")):
        conformance_decision(1.0, upper=2.0, uncertainty=-0.1)
    with pytest.raises(InvalidInputError, match=re.escape("value must be finite, got nan.")):
        conformance_decision(float("nan"), upper=2.0, uncertainty=0.1)


# --- the lot rule ----------------------------------------------------------------------

def test_reference_interval_is_the_thesis_interval():
    # Table 3.2 (thesis p. 49): 99% reference interval (6.180031, 6.182049)
    ref = reference_interval(column("table_3_2_rectangle_distance.csv", "R"),
                             confidence=0.99)
    assert (round(ref.low, 6), round(ref.high, 6)) == (6.180031, 6.182049)
    assert ref.kind == "confidence"


def test_lot_rule_accepts_inside_and_rejects_outside_with_reasons():
    ref = reference_interval(column("table_3_2_rectangle_distance.csv", "R"),
                             confidence=0.99)
    inside, outside, low = ref.decide_all([6.1812, 6.1830, 6.1790])
    assert inside.verdict is Verdict.CONFORMANCE_PROVEN
    assert inside.reason.endswith("accept the part.")
    assert outside.verdict is low.verdict is Verdict.NONCONFORMANCE_PROVEN
    assert outside.reason.endswith("reject the part.")
    assert "6.180031 to 6.182049" in outside.reason
    assert inside.rule == "thesis §3.5.2 lot rule"


def test_lot_rule_with_part_uncertainty_has_a_third_outcome():
    ref = reference_interval(column("table_3_2_rectangle_distance.csv", "R"),
                             confidence=0.99)
    d = ref.decide(6.18204, uncertainty=0.00005)
    assert d.verdict is Verdict.NOT_PROVEN
    assert d.reason.endswith("remeasure or decide by agreement.")


@pytest.mark.parametrize("kind,confidence,expected", [
    ("confidence", 0.99, "0.188"),   # docs/thesis-statistics.md
    ("confidence", 0.95, "0.376"),
    ("prediction", 0.99, "0.010"),
    ("prediction", 0.95, "0.050"),
])
def test_false_rejection_rate_by_simulation(kind, confidence, expected):
    # Simulate the whole procedure: 6 master measurements, then one part like the
    # master; count rejections over 20000 repeats and compare with the formula.
    gen = np.random.default_rng(5)
    trials, n = 20000, 6
    masters = gen.normal(0.0, 1.0, size=(trials, n))
    parts = gen.normal(0.0, 1.0, size=trials)
    mean, s = masters.mean(axis=1), masters.std(axis=1, ddof=1)
    t = st.t.ppf((1 + confidence) / 2, n - 1)
    half = t * s * (1 / np.sqrt(n) if kind == "confidence" else np.sqrt(1 + 1 / n))
    rejected = int(np.sum(np.abs(parts - mean) > half))
    formula = reference_interval(masters[0], confidence=confidence,
                                 kind=kind).false_rejection_probability
    assert f"{formula:.3f}" == expected
    assert binomial_interval(rejected, trials, confidence=0.999).contains(formula)


def test_prediction_interval_is_wider():
    r = column("table_3_2_rectangle_distance.csv", "R")
    c = reference_interval(r, confidence=0.99)
    p = reference_interval(r, confidence=0.99, kind="prediction")
    assert p.half_width == pytest.approx(c.half_width * math.sqrt(r.size + 1), rel=1e-14)


def test_reference_interval_errors():
    with pytest.raises(InvalidInputError, match=re.escape(
            "master must hold at least 2 measurements to estimate a standard deviation, "
            "got 1.")):
        reference_interval([6.18])
    with pytest.raises(InvalidInputError, match=re.escape(
            "confidence must lie strictly between 0 and 1, got 1.")):
        reference_interval([6.18, 6.19], confidence=1)
    with pytest.raises(InvalidInputError, match="kind"):
        reference_interval([6.18, 6.19], kind="tolerance")
