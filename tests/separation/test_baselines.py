"""Baselines: the S3P parabola law, two-probe line behaviour, reversal.

References: the laws in domain-notes.md section 3 (|alpha| n^2 / 8 for a zero difference
alpha; noise growing as about 0.1 sigma N^1.5), and constructions with known answers.
"""

from __future__ import annotations

import numpy as np
import pytest

from gmpc.errors import InvalidInputError
from gmpc.separation import model_readings, reversal_profile, s3p_profile, two_probe_profile

from ._cases import SPACING, bowed_profile, line_free


def _runs(profile, rng, *, kb=0.0, pitch=0.0, runs=3):
    n = profile.shape[0] - 2
    return np.stack([model_readings(profile, 500 * rng.standard_normal(n),
                                    pitch * rng.standard_normal(n), kb)
                     for _ in range(runs)])


def test_s3p_is_exact_when_kb_is_known(rng):
    profile = bowed_profile(23)
    res = s3p_profile(_runs(profile, rng, kb=2.5, pitch=1.0), spacing=SPACING, kb=2.5)
    np.testing.assert_allclose(res.profile, line_free(profile), rtol=0, atol=1e-9)


@pytest.mark.parametrize("n_positions", [23, 99])  # n = N + 1 = 24, 100 steps (even)
@pytest.mark.parametrize("kb", [0.05, -0.4])
def test_s3p_parabola_law(rng, n_positions, kb):
    # An uncorrected k_B is a zero difference alpha = S_A0 - 2 S_B0 + S_C0 = -2 k_B.
    # Integrated twice over n = N + 1 steps it leaves a parabola whose peak-to-valley
    # about its chord is |alpha| n^2 / 8 (exact for even n: the vertex is a grid point).
    profile = bowed_profile(n_positions)
    res = s3p_profile(_runs(profile, rng, kb=kb), spacing=SPACING, kb=0.0)
    error = res.profile - line_free(profile)
    m = np.arange(n_positions + 2.0)
    chord = error[0] + (error[-1] - error[0]) * m / m[-1]
    alpha, n = -2.0 * kb, n_positions + 1
    assert np.ptp(error - chord) == pytest.approx(abs(alpha) * n ** 2 / 8, rel=1e-9)


def test_s3p_noise_grows_as_n_to_the_1_5():
    # Domain notes: RMS profile error about 0.1 sigma N^1.5 (sigma: one reading's noise).
    gen = np.random.default_rng(3)
    means = {}
    for n in (50, 400):
        rms = [np.sqrt(np.mean(s3p_profile(gen.standard_normal((1, n, 3)),
                                           spacing=1.0).profile ** 2))
               for _ in range(300)]
        means[n] = np.mean(rms)
    slope = np.log(means[400] / means[50]) / np.log(8)
    assert 1.4 < slope < 1.6
    assert 0.09 < means[400] / 400 ** 1.5 < 0.12


def test_two_probe_zero_difference_is_only_a_line(rng):
    # Without pitch, a zero difference between A and B tilts the profile: removed with
    # the least-squares line, so the straightness is exact.
    profile = bowed_profile(23)
    res = two_probe_profile(_runs(profile, rng, kb=7.0), spacing=SPACING)
    np.testing.assert_allclose(res.profile, line_free(profile[:-1]), rtol=0, atol=1e-9)


def test_two_probe_integrates_the_pitch(rng):
    # With pitch the error is the running sum of the pitch displacements: the weakness
    # the three-probe method removes.
    profile = bowed_profile(23)
    n = 23
    delta = 0.8 * rng.standard_normal(n)
    runs = np.stack([model_readings(profile, 500 * rng.standard_normal(n), delta, 1.0)])
    res = two_probe_profile(runs, spacing=SPACING)
    expect = line_free(profile[:-1] + np.concatenate([[0.0], np.cumsum(delta)]))
    np.testing.assert_allclose(res.profile, expect, rtol=0, atol=1e-9)


def test_reversal_exact_when_the_machine_repeats(rng):
    profile = bowed_profile(23)
    machine = 40 * rng.standard_normal(25)
    res = reversal_profile(machine + profile, machine - profile, spacing=SPACING)
    np.testing.assert_allclose(res.profile, line_free(profile), rtol=0, atol=1e-12)
    np.testing.assert_allclose(res.machine, machine, rtol=0, atol=1e-12)


def test_reversal_takes_half_the_machine_difference(rng):
    profile = bowed_profile(23)
    a, b = 40 * rng.standard_normal(25), 40 * rng.standard_normal(25)
    res = reversal_profile(a + profile, b - profile, spacing=SPACING)
    np.testing.assert_allclose(res.profile, line_free(profile + (a - b) / 2), atol=1e-12)


def test_baseline_errors():
    with pytest.raises(InvalidInputError, match="same length"):
        reversal_profile([1.0, 2.0], [1.0], spacing=1.0)
    with pytest.raises(InvalidInputError, match="sensors"):
        two_probe_profile(np.zeros((1, 4, 3)), spacing=1.0, sensors="AC")
