"""Cp and Cpk with confidence intervals."""

from __future__ import annotations

import re

import numpy as np
import pytest
from scipy import stats as st

from gmpc.errors import InvalidInputError
from gmpc.stats import binomial_interval, capability


def standardized(n: int, mean: float, std: float, seed: int = 3) -> np.ndarray:
    """Data whose sample mean and standard deviation are exactly `mean` and `std`."""
    z = np.random.default_rng(seed).standard_normal(n)
    z = (z - z.mean()) / z.std(ddof=1)
    return mean + std * z


def test_indices_by_construction():
    # mean 10, s 0.01, limits 9.96 and 10.05: Cp = 0.09/0.06 = 1.5,
    # Cpu = 0.05/0.03 = 5/3, Cpl = 0.04/0.03 = 4/3, Cpk = 4/3.
    c = capability(standardized(40, 10.0, 0.01), lower=9.96, upper=10.05)
    assert c.cp == pytest.approx(1.5, rel=1e-12)
    assert c.cpu == pytest.approx(5 / 3, rel=1e-12)
    assert c.cpl == pytest.approx(4 / 3, rel=1e-12)
    assert c.cpk == pytest.approx(4 / 3, rel=1e-12)
    assert c.cpk_method == "bissell"


def test_cp_interval_is_the_chi_square_interval():
    c = capability(standardized(25, 5.0, 0.2), lower=4.0, upper=6.0, confidence=0.9)
    df = 24
    assert c.cp_low == pytest.approx(c.cp * np.sqrt(st.chi2.ppf(0.05, df) / df), rel=1e-14)
    assert c.cp_high == pytest.approx(c.cp * np.sqrt(st.chi2.ppf(0.95, df) / df), rel=1e-14)


def test_bissell_interval_formula():
    # Bissell (1990): Cpk +- z sqrt(1/(9n) + Cpk^2/(2(n - 1)))
    c = capability(standardized(50, 0.0, 1.0), lower=-3.0, upper=4.5, confidence=0.95)
    half = st.norm.ppf(0.975) * np.sqrt(1 / 450 + 1.0 / 98)
    assert c.cpk == pytest.approx(1.0, rel=1e-12)
    assert (c.cpk_low, c.cpk_high) == pytest.approx((1 - half, 1 + half), rel=1e-12)


def test_one_limit_uses_the_exact_noncentral_t_interval():
    # 3 sqrt(n) Cpu_hat is noncentral t(n - 1, 3 sqrt(n) Cpu): the interval's ends are
    # the Cpu values at which the observed Cpu_hat sits at the 97.5% and 2.5% points.
    n = 30
    c = capability(standardized(n, 0.0, 1.0), upper=4.0)
    t_obs = 3 * np.sqrt(n) * c.cpk
    assert c.cp is None and c.cpl is None and c.cpk_method == "noncentral_t"
    assert st.nct.cdf(t_obs, n - 1, 3 * np.sqrt(n) * c.cpk_low) == pytest.approx(0.975,
                                                                               abs=1e-9)
    assert st.nct.cdf(t_obs, n - 1, 3 * np.sqrt(n) * c.cpk_high) == pytest.approx(0.025,
                                                                                abs=1e-9)


def _coverage(trials, n, lower, upper, true_index, attr, seed):
    gen = np.random.default_rng(seed)
    hits = 0
    for _ in range(trials):
        c = capability(gen.standard_normal(n), lower=lower, upper=upper, confidence=0.9)
        low, high = getattr(c, f"{attr}_low"), getattr(c, f"{attr}_high")
        hits += low <= true_index <= high
    return hits


def test_exact_intervals_cover_at_their_level():
    # N(0, 1) with upper limit 4: true Cpu = 4/3; limits -3, 3: true Cp = 1.
    ci = binomial_interval(_coverage(800, 12, None, 4.0, 4 / 3, "cpk", 1), 800,
                           confidence=0.999)
    assert ci.contains(0.9)
    ci = binomial_interval(_coverage(1500, 12, -3.0, 3.0, 1.0, "cp", 2), 1500,
                           confidence=0.999)
    assert ci.contains(0.9)


def test_bissell_coverage_is_close_to_nominal():
    # Bissell's interval is an approximation: at n = 50 its coverage of the true
    # Cpk = 1 (limits -3 and 3.6) is within 2 points of 0.9.
    hits = _coverage(1500, 50, -3.0, 3.6, 1.0, "cpk", 3)
    assert abs(hits / 1500 - 0.9) < 0.02


def test_errors():
    x = [1.0, 1.1, 0.9]
    with pytest.raises(InvalidInputError, match=re.escape(
            "capability needs lower, upper or both limits, got neither.")):
        capability(x)
    with pytest.raises(InvalidInputError, match=re.escape(
            "lower (2.0) must be less than upper (1.0).")):
        capability(x, lower=2.0, upper=1.0)
    with pytest.raises(InvalidInputError, match="must not all be equal"):
        capability([1.0, 1.0, 1.0], upper=2.0)
    with pytest.raises(InvalidInputError, match="at least 2 values"):
        capability([1.0], upper=2.0)
