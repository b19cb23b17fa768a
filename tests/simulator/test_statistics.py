"""Random models against their sigma-based predictions, within statistical bounds.

Each check compares a sample variance with its prediction through the chi-square
distribution (two-sided 99.9 % bounds), or a detection rate with a probability through
the exact (Clopper-Pearson) binomial 99 % interval, so that a correct model fails
rarely, and the seeds are fixed.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats

import gmpc
import gmpc.planning
import gmpc.simulator as sim

from ._helpers import circle_targets, probe_circle, run_file

BORE = {"name": "b", "type": "bore", "center": [0.0, 0.0], "radius": 25.0, "depth": 20.0}


def _assert_variance(sample, sigma2, *, level=0.999):
    """sample's variance agrees with sigma2 within the chi-square interval."""
    n = len(sample)
    s2 = float(np.var(sample, ddof=1))
    lo, hi = stats.chi2.ppf([(1 - level) / 2, (1 + level) / 2], n - 1) / (n - 1)
    assert lo <= s2 / sigma2 <= hi, f"variance ratio {s2 / sigma2:.3f} not in [{lo:.3f}, {hi:.3f}]"


@pytest.mark.parametrize("n", [4, 12])
def test_noise_spreads_circle_fits_as_predicted(n):
    # N equally spaced points with independent radial noise sigma: the least-squares
    # radius has variance sigma^2 / N and each centre coordinate 2 sigma^2 / N.
    sigma = 0.002
    mc = sim.monte_carlo(
        lambda s: gmpc.fit_circle(np.array([h.point[:2] for h in probe_circle(
            s, (0.0, 0.0), 25.0, n, z=-10.0, inner=True)])),
        runs=400, rng=11, setup=run_file(BORE, probe={"noise": sigma}))
    _assert_variance(mc.samples["radius"], sigma**2 / n)
    _assert_variance(mc.samples["center"][:, 0], 2 * sigma**2 / n)
    _assert_variance(mc.samples["center"][:, 1], 2 * sigma**2 / n)
    assert abs(mc.mean("radius") - 25.0) < 4 * sigma / math.sqrt(n * 400)


def test_roughness_and_manual_scatter_add_in_quadrature():
    # Roughness (per contact) and probe noise are independent normal deviations along
    # the normal; manual hits add the operator's scatter. Flat plane, vertical hits.
    plane = {"name": "p", "type": "plane", "size": [200.0, 200.0], "roughness": 0.003}
    data = run_file(plane, probe={"noise": 0.004, "manual_scatter": 0.012},
                    operator={"PL": {"feature": "p"}})
    setup = sim.setup_from_dict(data, seed=5)
    m = setup.machine
    rng = np.random.default_rng(2)
    z = [m.probe([x, y, 0.0], [0, 0, -1], 1.0).point[2]
         for x, y in rng.uniform(-90, 90, (500, 2))]
    _assert_variance(np.array(z), 0.003**2 + 0.004**2)
    zm = [h.point[2] for _ in range(100) for h in m.manual_hits(5, "PL")]
    _assert_variance(np.array(zm), 0.003**2 + 0.004**2 + 0.012**2)


def test_distributed_values_are_drawn_per_setup():
    # radius = { value = 25, sigma = 0.01 }: each resampled set-up has its own bore.
    bore = {**BORE, "radius": {"value": 25.0, "sigma": 0.01}}
    mc = sim.monte_carlo(
        lambda s: gmpc.fit_circle(np.array([h.point for h in probe_circle(
            s, (0.0, 0.0), 25.0, 6, z=-10.0, inner=True)])).radius,
        runs=300, rng=4, setup=run_file(bore))
    _assert_variance(mc.samples["value"], 0.01**2)
    uniform = {**BORE, "radius": {"value": 25.0, "half_width": 0.02}}
    mc = sim.monte_carlo(lambda s: s.part.feature("b").radius, runs=300, rng=4,
                         setup=run_file(uniform))
    assert np.all(np.abs(mc.samples["value"] - 25.0) <= 0.02)
    _assert_variance(mc.samples["value"], 0.02**2 / 3)


def _detection_task(n, threshold):
    def task(setup):
        hits = probe_circle(setup, (0.0, 0.0), 25.0, n, z=-10.0, inner=True)
        dev = np.array([math.hypot(*h.point[:2]) for h in hits]) - 25.0
        return float(np.any(dev > threshold))
    return task


def _check_rate(mc, predicted):
    detected, runs = int(mc.samples["value"].sum()), mc.runs
    if predicted == 1.0:
        assert detected == runs
        return
    ci = stats.binomtest(detected, runs).proportion_ci(confidence_level=0.99)
    assert ci.low <= predicted <= ci.high, (detected / runs, predicted)


@pytest.mark.parametrize("theta,target", [(30.0, 0.3), (20.0, 0.6), (25.0, 0.9),
                                          (18.0, 1.0)])
def test_detection_rate_at_the_planned_n_agrees_with_the_planner(theta, target):
    # gmpc.planning (merged from its branch) plans N equally spaced points for a
    # defect of cone angle theta; thesis section 3.1.2 gives its P = min(1, N theta/360)
    # for a uniformly random defect position. The simulated bore carries such a defect
    # ("at" = "random", flat profile, depth 0.05); a run detects it when a hit reads
    # more than half the depth.
    plan = gmpc.planning.plan_points("circle", cone_angle=theta, target_probability=target)
    n = plan.n_points
    assert plan.detection_probability == pytest.approx(min(1.0, n * theta / 360.0),
                                                       rel=1e-12)
    bore = {**BORE, "defects": [{"angle": theta, "depth": 0.05, "profile": "flat",
                                 "at": "random"}]}
    runs = 400 if plan.detection_probability < 1.0 else 100
    mc = sim.monte_carlo(_detection_task(n, 0.025), runs=runs, rng=1000 + n,
                         setup=run_file(bore))
    _check_rate(mc, plan.detection_probability)


def test_detection_through_probe_noise_agrees_with_the_planner():
    # With probe noise sigma the planner's P = 1 - G(1 - q), q = Phi((depth -
    # threshold)/sigma), G the generating function of the number of hits on the
    # defect. Here depth = threshold = 4 sigma, so q = 1/2 and false alarms are rare
    # (the planner's own false-alarm probability, 7e-4, is far inside the interval).
    sigma, depth, threshold = 0.0125, 0.05, 0.05
    plan = gmpc.planning.plan_points("circle", cone_angle=25.0, target_probability=0.6,
                                     depth=depth, noise=sigma, threshold=threshold)
    bore = {**BORE, "defects": [{"angle": 25.0, "depth": depth, "profile": "flat",
                                 "at": "random"}]}
    mc = sim.monte_carlo(_detection_task(plan.n_points, threshold), runs=400, rng=77,
                         setup=run_file(bore, probe={"noise": sigma}))
    _check_rate(mc, plan.detection_probability)


def test_the_defect_escapes_between_points_when_narrower_than_the_spacing():
    # A defect centred halfway between two of 8 points and narrower than 45 degrees
    # is never seen; moved onto a point it always is.
    for at, seen in [(22.5, 0.0), (45.0, 1.0)]:
        bore = {**BORE, "defects": [{"angle": 30.0, "depth": 0.05, "at": at,
                                     "profile": "flat"}]}
        setup = sim.setup_from_dict(run_file(bore))
        assert _detection_task(8, 0.025)(setup) == seen


def test_targets_are_equally_spaced():
    setup = sim.setup_from_dict(run_file(BORE))
    pts = np.array([p for p, _ in circle_targets(setup.part, (0, 0), 25.0, 8, z=0.0,
                                                 inner=True)])
    gaps = np.linalg.norm(np.diff(np.vstack([pts, pts[:1]]), axis=0), axis=1)
    np.testing.assert_allclose(gaps, 2 * 25.0 * math.sin(math.pi / 8), rtol=1e-14)
