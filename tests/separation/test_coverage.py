"""Acceptance: with the seed's noise, the reported 95 % ("2 sigma") band holds the truth.

The seed's configuration (23 positions, 5 forward + 5 backward runs, 12-bit A/D over
600 um, robot error 100-140 um) and workflow: k_B is calibrated on a granite straightedge
whose profile is known from a reversal to +-1.0 um (2 sigma, the seed's figure), then
each artefact is measured. Reading noise 0.3 um: with it the simulated bands have the
widths the seed reports (a few um to about 10 um).

The seeds of the trials were fixed before the test was first run.
"""

from __future__ import annotations

import numpy as np
import pytest

from gmpc.separation import AdmsysRig, calibrate_kb, separate, simulate_admsys

TRIALS = 250
REFERENCE_STD = 0.5  # um: the seed's reversal result, 1.5 +- 1.0 um (2 sigma)


def _coverage(artefact, base):
    rig = AdmsysRig()
    hits = 0
    for trial in range(TRIALS):
        seed = base + trial
        ref = simulate_admsys("granite", rig=rig, rng=seed)
        known = ref.profile + np.random.default_rng(seed).normal(0, REFERENCE_STD,
                                                                   ref.profile.shape)
        cal = calibrate_kb(ref.readings, known, reference_std=REFERENCE_STD)
        sim = simulate_admsys(artefact, rig=rig, rng=seed + 50_000)
        res = separate(sim.readings, spacing=rig.spacing, kb=cal, draws=400, mz_draws=0,
                       rng=seed)
        lo, hi = res.straightness.least_squares_interval
        hits += lo <= sim.straightness <= hi
    return hits / TRIALS


@pytest.mark.slow
def test_least_squares_band_covers_the_truth():
    cover = {name: _coverage(name, 100_000 + 1000 * k)
             for k, name in enumerate(("granite", "artefact1", "artefact2"))}
    pooled = float(np.mean(list(cover.values())))
    # Measured when last run: granite 0.980, artefact No. 1 0.940, No. 2 0.948 (pooled
    # 0.956). The acceptance bar, on the pooled 750 trials:
    assert pooled >= 0.95, cover
    # and no artefact far below it (3 binomial standard errors at 250 trials).
    assert min(cover.values()) >= 0.95 - 3 * np.sqrt(0.95 * 0.05 / TRIALS), cover
