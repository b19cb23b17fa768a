"""The formulas against the Monte Carlo check, across a grid of theta, N and layout.

Each cell compares a formula with a simulated rate through a Clopper-Pearson interval.
With m comparisons at 99% each, about m/100 fail by chance, so the grid is judged as a
family: every cell must lie inside its family-wise interval (level 1 - 0.01/m,
Bonferroni), and the number of cells outside their own 99% interval must be no more
than chance allows (at most the 99.9th percentile of binomial(m, 0.01)).
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from scipy import stats as st

from gmpc.errors import InvalidInputError
from gmpc.planning import (
    compare_with_simulation,
    detection_probability,
    per_trial,
    simulate_detection,
)

from .montecarlo_grid import run_grid


@pytest.fixture(scope="module")
def grid():
    return run_grid(confidence=0.99)


def _comparisons(grid):
    out = []
    for cell, check in grid:
        out.append((cell, check.detection))
        if "depth" in cell:  # without noise, flagging is the same count as detection
            out.append((cell, check.flagging))
    return out


def test_grid_is_large_and_not_trivial(grid):
    comps = _comparisons(grid)
    assert len(comps) >= 130  # 120 geometric cells + 9 depth cells, two comparisons each
    undecided = [c for _, c in comps if 0.01 < c.predicted < 0.99]
    assert len(undecided) >= 100  # most cells test a probability well inside (0, 1)


def test_every_cell_inside_its_family_wise_interval(grid):
    comps = _comparisons(grid)
    level = 1 - 0.01 / len(comps)
    bad = [(cell, c.predicted, c.observed) for cell, c in comps
           if not compare_with_simulation(c.predicted, c.successes, c.trials,
                                          confidence=level).consistent]
    assert bad == []


def test_misses_of_the_99_percent_intervals_are_chance_level(grid):
    comps = _comparisons(grid)
    misses = sum(not c.consistent for _, c in comps)
    assert misses <= st.binom.ppf(0.999, len(comps), 0.01)


def test_deterministic_extremes_are_exact(grid):
    # where the formula says certain (or impossible), the simulation must agree exactly
    for _, c in _comparisons(grid):
        if c.predicted == 1.0:
            assert c.successes == c.trials
        if c.predicted == 0.0:
            assert c.successes == 0


# --- pluggable pieces ---------------------------------------------------------------------

def test_per_trial_measure_reproduces_the_ideal_check():
    # a one-part-at-a-time measure (the shape a simulated CMM has) with the same model
    def probe(hits, defect, rng):
        return 0.01 * defect.contains(hits) + 0.004 * rng.standard_normal(hits.shape)

    check = simulate_detection("circle", cone_angle=12, n_points=10, depth=0.01,
                               noise=0.004, threshold=0.008, trials=3000, rng=1,
                               measure=per_trial(probe))
    assert check.consistent


def test_custom_sampler_with_a_random_phase():
    # the thesis's setting: equal spacing, the phase random per part
    def sampler(rng, trials):
        phase = rng.random((trials, 1)) * 2 * math.pi
        return phase + np.arange(10) * 2 * math.pi / 10

    check = simulate_detection("circle", cone_angle=12, n_points=10, trials=20000, rng=2,
                               sampler=sampler)
    assert check.detection.predicted == pytest.approx(10 * 12 / 360)
    assert check.consistent


def test_the_check_detects_a_wrong_model():
    # a measure that reads nothing in the first half of each defect: the simulated rate
    # drops well below the formula and the check must say so
    def half_blind(hits, defects, rng):
        inside = defects.contains(hits)
        loc = defects.location[:, None]
        first_half = np.mod(hits - loc, 2 * math.pi) < defects.size / 2
        return (inside & ~first_half).astype(float)

    check = simulate_detection("circle", cone_angle=12, n_points=10, trials=20000, rng=3,
                               measure=half_blind)
    assert not check.detection.consistent
    assert check.detection.observed == pytest.approx(0.5 * 10 * 12 / 360, abs=0.02)


def test_given_hits_are_simulated_as_given():
    hits = [0.0, 0.1, 0.2, 3.0]
    check = simulate_detection("circle", cone_angle=10, hits=hits, trials=20000, rng=4)
    assert check.layout == "hits"
    assert check.detection.predicted == detection_probability("circle", cone_angle=10,
                                                              hits=hits)
    assert check.consistent


def test_comparison_function():
    c = compare_with_simulation(0.5, 480, 1000)
    assert c.consistent and c.confidence == 0.99
    assert not compare_with_simulation(0.5, 400, 1000).consistent
    assert compare_with_simulation(1.0, 1000, 1000).consistent


def test_check_errors():
    with pytest.raises(InvalidInputError, match=re.escape(
            "sampler must return hits of shape (5, 3), got (5, 4).")):
        simulate_detection("circle", cone_angle=10, n_points=3, trials=5,
                           sampler=lambda rng, t: np.zeros((t, 4)))
    with pytest.raises(InvalidInputError, match=re.escape(
            "measure must return deviations of shape (5, 3), got (5,).")):
        simulate_detection("circle", cone_angle=10, n_points=3, trials=5,
                           measure=lambda h, d, rng: np.zeros(5))
    with pytest.raises(InvalidInputError, match=re.escape(
            "measure returned deviations that are not finite.")):
        simulate_detection("circle", cone_angle=10, n_points=3, trials=5,
                           measure=lambda h, d, rng: np.full((5, 3), np.nan))
    with pytest.raises(InvalidInputError, match=re.escape(
            "predicted must lie in [0, 1], got 1.2.")):
        compare_with_simulation(1.2, 1, 2)
