"""Exact normal tolerance factors.

Reference values (coverage 0.95, confidence 0.95): n = 10, k2 = 3.3934, k1 = 2.9110;
n = 20, k2 = 2.7603, k1 = 2.3960, as tabulated in ISO 16269-6 (quoted in issue 4 and in
domain-notes §4). Each is also recomputed here by a second, independent numerical route:
the two-sided factor by integrating over the sample standard deviation instead of the
sample mean, the one-sided factor by integrating its defining probability directly.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from scipy import integrate, optimize, special
from scipy import stats as st

from gmpc.errors import InvalidInputError
from gmpc.stats import binomial_interval, tolerance_factor, tolerance_interval


def two_sided_by_chi(n: int, p: float, gamma: float) -> float:
    """Confidence of xbar +- k s as an integral over u = s/sigma (independent route).

    Given u, the interval covers at least p exactly when |Z|/sqrt(n) <= x*(k u), where
    Phi(x + c) - Phi(x - c) = p defines x*(c); x* exists only for c >= z((1+p)/2).
    """
    nu = n - 1
    c_min = special.ndtri((1 + p) / 2)

    def x_star(c):
        if c <= c_min:
            return 0.0
        return optimize.brentq(lambda x: special.ndtr(x + c) - special.ndtr(x - c) - p,
                               0.0, c + 10.0, xtol=1e-15)

    def confidence(k):
        f = lambda u: ((2 * special.ndtr(math.sqrt(n) * x_star(k * u)) - 1)  # noqa: E731
                       * st.chi.pdf(u * math.sqrt(nu), nu) * math.sqrt(nu))
        lo = c_min / k
        val, _ = integrate.quad(f, lo, lo + 40 / math.sqrt(nu), epsabs=1e-13, limit=200)
        return val

    return optimize.brentq(lambda k: confidence(k) - gamma, 1.0, 50.0, xtol=1e-12)


def one_sided_direct(n: int, p: float, gamma: float) -> float:
    """k with P(xbar + k s >= mu + z_p sigma) = gamma, integrating over u = s/sigma."""
    nu = n - 1
    zp = special.ndtri(p)

    def confidence(k):
        f = lambda u: (special.ndtr(math.sqrt(n) * (k * u - zp))  # noqa: E731
                       * st.chi.pdf(u * math.sqrt(nu), nu) * math.sqrt(nu))
        val, _ = integrate.quad(f, 0.0, 1 + 40 / math.sqrt(nu), epsabs=1e-13, limit=200)
        return val

    return optimize.brentq(lambda k: confidence(k) - gamma, 0.5, 50.0, xtol=1e-12)


@pytest.mark.parametrize("n,k2,k1", [(10, "3.3934", "2.9110"), (20, "2.7603", "2.3960")])
def test_reference_values(n, k2, k1):
    assert round(tolerance_factor(n), 4) == float(k2)
    assert round(tolerance_factor(n, side="upper"), 4) == float(k1)
    assert tolerance_factor(n, side="lower") == tolerance_factor(n, side="upper")


@pytest.mark.parametrize("n,p,g", [(2, 0.95, 0.95), (5, 0.9, 0.99), (10, 0.95, 0.95),
                                   (60, 0.99, 0.9)])
def test_two_sided_against_an_independent_integral(n, p, g):
    ours = tolerance_factor(n, coverage=p, confidence=g)
    assert ours == pytest.approx(two_sided_by_chi(n, p, g), rel=1e-8)


@pytest.mark.parametrize("n,p,g", [(3, 0.95, 0.95), (10, 0.95, 0.95), (100, 0.9, 0.99)])
def test_one_sided_against_a_direct_integral(n, p, g):
    ours = tolerance_factor(n, coverage=p, confidence=g, side="upper")
    assert ours == pytest.approx(one_sided_direct(n, p, g), rel=1e-8)


def test_exact_factor_exceeds_howes_approximation():
    # Howe's approximation gives 3.3819 at n = 10 (domain-notes §4), a little short of
    # the exact 3.3934; recompute it: k = sqrt(nu (1 + 1/n) z^2 / chi2(1 - g, nu)).
    n, nu = 10, 9
    howe = math.sqrt(nu * (1 + 1 / n) * special.ndtri(0.975) ** 2 / st.chi2.ppf(0.05, nu))
    assert round(howe, 4) == 3.3819
    assert tolerance_factor(10) > howe


def test_content_coverage_by_simulation():
    # 4000 samples of n = 10: the share of intervals covering at least 95% of N(0, 1)
    # must be consistent with the 0.95 confidence (binomial 99.9% interval).
    gen = np.random.default_rng(11)
    x = gen.standard_normal((4000, 10))
    k = tolerance_factor(10)
    m, s = x.mean(axis=1), x.std(axis=1, ddof=1)
    content = special.ndtr(m + k * s) - special.ndtr(m - k * s)
    ci = binomial_interval(int(np.sum(content >= 0.95)), 4000, confidence=0.999)
    assert ci.contains(0.95)


def test_tolerance_interval_from_data():
    x = [9.98, 10.01, 10.0, 10.02, 9.99, 10.0, 10.01, 9.97, 10.03, 10.0]
    ti = tolerance_interval(x)
    k = tolerance_factor(10)
    assert ti.k == k
    assert ti.low == pytest.approx(np.mean(x) - k * np.std(x, ddof=1), rel=1e-15)
    up = tolerance_interval(x, side="upper")
    assert up.low == -math.inf and up.high == pytest.approx(np.mean(x) + up.k * up.std)


def test_bad_input():
    with pytest.raises(InvalidInputError, match=re.escape("n must be at least 2, got 1.")):
        tolerance_factor(1)
    with pytest.raises(InvalidInputError, match=re.escape(
            "coverage must lie strictly between 0 and 1, got 1.")):
        tolerance_factor(10, coverage=1)
    with pytest.raises(InvalidInputError, match=re.escape(
            "confidence must lie strictly between 0 and 1, got 0.")):
        tolerance_factor(10, confidence=0)
    with pytest.raises(InvalidInputError, match="at least 2 values"):
        tolerance_interval([1.0])
