"""Mean intervals and binomial intervals against independent implementations."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from scipy import stats as st
from statsmodels.stats.weightstats import DescrStatsW

from gmpc.errors import InvalidInputError
from gmpc.stats import binomial_interval, mean_interval, mean_interval_from_summary


@pytest.mark.parametrize("confidence", [0.5, 0.9, 0.95, 0.99, 0.999])
@pytest.mark.parametrize("side,alternative", [("two_sided", "two-sided"),
                                              ("upper", "smaller"), ("lower", "larger")])
def test_matches_statsmodels(rng, confidence, side, alternative):
    # statsmodels' DescrStatsW.tconfint_mean is an independent implementation; its
    # "smaller" alternative is the upper bound (mu < high), "larger" the lower bound.
    x = rng.normal(50.0, 0.02, size=17)
    iv = mean_interval(x, confidence=confidence, side=side)
    low, high = DescrStatsW(x).tconfint_mean(alpha=1 - confidence, alternative=alternative)
    assert iv.low == pytest.approx(low, rel=1e-14) if side != "upper" else iv.low == -math.inf
    assert iv.high == pytest.approx(high, rel=1e-14) if side != "lower" \
        else iv.high == math.inf
    assert iv.df == 16
    assert iv.mean == pytest.approx(x.mean(), rel=1e-15)
    assert iv.std == pytest.approx(x.std(ddof=1), rel=1e-14)


def test_two_sided_interval_is_symmetric_and_contains_the_mean():
    iv = mean_interval([1.0, 2.0, 4.0])
    assert iv.high - iv.mean == pytest.approx(iv.mean - iv.low, rel=1e-15)
    assert iv.contains(iv.mean)
    assert not iv.contains(iv.high + 1e-9)


def test_known_small_case():
    # x = (1, 2, 3): mean 2, s = 1, t(0.975, 2) = 4.302653 (t tables); 2 +- 4.302653/sqrt(3)
    iv = mean_interval([1, 2, 3])
    assert iv.t == pytest.approx(4.302653, abs=5e-7)
    assert iv.half_width == pytest.approx(4.302653 / math.sqrt(3), abs=5e-7)


def test_coverage_by_simulation():
    # 4000 normal samples of size 8: the 90% two-sided interval must cover mu in a
    # proportion consistent with 0.9 (binomial 99.9% interval of 4000 trials).
    gen = np.random.default_rng(7)
    x = gen.normal(3.0, 2.0, size=(4000, 8))
    covered = sum(mean_interval(row, confidence=0.9).contains(3.0) for row in x)
    ci = binomial_interval(covered, 4000, confidence=0.999)
    assert ci.contains(0.9)


def test_zero_spread_gives_a_zero_width_interval():
    iv = mean_interval([5.0, 5.0, 5.0])
    assert iv.low == iv.high == 5.0


def test_formula_text_shows_the_quantile():
    iv = mean_interval([1, 2, 3], confidence=0.95, side="upper")
    assert iv.formula.startswith("t(0.95, 2) = 2.9200; mu < 2 + 2.9200 x 1/sqrt(3)")


def test_to_dict_has_the_cli_keys():
    d = mean_interval([1, 2, 3], side="lower").to_dict()
    assert {"n", "mean", "std", "t", "low", "high", "formula"} <= set(d)
    assert d["high"] is None  # +inf is null in JSON


@pytest.mark.parametrize("bad", [0, 1, 1.5, -0.1, float("nan")])
def test_confidence_outside_the_open_unit_interval(bad):
    with pytest.raises(InvalidInputError, match=r"confidence must (lie strictly between 0 "
                                                r"and 1|be finite), got"):
        mean_interval([1, 2, 3], confidence=bad)


def test_fewer_than_two_values():
    msg = "data must hold at least 2 values to estimate a standard deviation, got 1."
    with pytest.raises(InvalidInputError, match=re.escape(msg)):
        mean_interval([1.0])
    with pytest.raises(InvalidInputError, match=re.escape(msg.replace("got 1", "got 0"))):
        mean_interval([])
    with pytest.raises(InvalidInputError, match=re.escape("n must be at least 2, got 1.")):
        mean_interval_from_summary(1.0, 0.1, 1)


def test_bad_side_lists_the_choices():
    msg = "side ('both') must be one of 'two_sided', 'upper', 'lower'."
    with pytest.raises(InvalidInputError, match=re.escape(msg)):
        mean_interval([1, 2, 3], side="both")


def test_side_spelled_with_a_hyphen():
    assert mean_interval([1, 2, 3], side="two-sided").side == "two_sided"


def test_non_finite_data():
    with pytest.raises(InvalidInputError, match=re.escape("data must be finite, but value 1 "
                                                          "is nan.")):
        mean_interval([1.0, float("nan"), 2.0])


def test_negative_std():
    with pytest.raises(InvalidInputError, match=re.escape("std must be non-negative, got -1.")):
        mean_interval_from_summary(0.0, -1, 5)


# --- binomial intervals -------------------------------------------------------------------

@pytest.mark.parametrize("k,n", [(0, 50), (1, 50), (25, 50), (49, 50), (50, 50), (3712, 10000)])
def test_clopper_pearson_matches_scipy(k, n):
    # scipy.stats.binomtest(...).proportion_ci(method="exact") is Clopper-Pearson too.
    ours = binomial_interval(k, n, confidence=0.99)
    ref = st.binomtest(k, n).proportion_ci(confidence_level=0.99, method="exact")
    assert ours.low == pytest.approx(ref.low, abs=1e-12)
    assert ours.high == pytest.approx(ref.high, abs=1e-12)


def test_wilson_matches_scipy():
    ours = binomial_interval(37, 100, confidence=0.95, method="wilson")
    ref = st.binomtest(37, 100).proportion_ci(confidence_level=0.95, method="wilson")
    assert (ours.low, ours.high) == pytest.approx((ref.low, ref.high), abs=1e-12)


def test_binomial_bad_counts():
    with pytest.raises(InvalidInputError, match=re.escape("successes must be at most 10, "
                                                          "got 11.")):
        binomial_interval(11, 10)
    with pytest.raises(InvalidInputError, match=re.escape("trials must be at least 1, got 0.")):
        binomial_interval(0, 0)
