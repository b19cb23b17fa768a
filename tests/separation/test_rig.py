"""The simulated ADMsys rig: the seed's configuration and artefacts."""

from __future__ import annotations

import numpy as np
import pytest

from gmpc.errors import InvalidInputError
from gmpc.separation import AdmsysRig, artefact_profile, separate, simulate_admsys


@pytest.mark.parametrize(("name", "straightness"),
                         [("granite", 1.5), ("artefact1", 37.1), ("artefact2", 115.9)])
def test_artefacts_have_the_seeds_straightness(name, straightness):
    # The seed's reversal results: 1.5, 37.1 and 115.9 um.
    p = artefact_profile(name, 23)
    assert p.shape == (25,)
    assert np.ptp(p) == pytest.approx(straightness, rel=1e-12)
    m = np.arange(25.0)
    assert abs(np.polyfit(m, p, 1)[0]) < 1e-12


def test_default_rig_is_the_seeds():
    rig = AdmsysRig()
    assert rig.n_positions == 23 and rig.spacing_mm == 18.0
    assert (rig.forward_runs, rig.backward_runs) == (5, 5)
    assert rig.adc_step == pytest.approx(600 / 4096)  # 0.146 um: "about 0.15"


def test_simulation_is_seeded_quantized_and_varies_per_run():
    a = simulate_admsys("artefact2", rng=4)
    b = simulate_admsys("artefact2", rng=4)
    np.testing.assert_array_equal(a.readings.values, b.readings.values)
    step = AdmsysRig().adc_step
    levels = a.readings.values / step
    np.testing.assert_allclose(levels, np.round(levels), atol=1e-9)
    robot_pv = np.ptp(a.robot, axis=1)
    assert robot_pv.min() > 90 and robot_pv.max() < 150
    assert np.ptp(robot_pv) > 1.0  # different on every run
    assert a.readings.direction == ("forward",) * 5 + ("backward",) * 5
    np.testing.assert_allclose(a.kb_effective, -7.5 - (12.0 + 4.0) / 2)


def test_noise_free_rig_is_recovered_exactly():
    rig = AdmsysRig(noise=0.0, adc_bits=None)
    sim = simulate_admsys("artefact1", rig=rig, rng=2)
    res = separate(sim.readings, spacing=rig.spacing, kb=float(sim.kb_effective[0]),
                   draws=0)
    np.testing.assert_allclose(res.profile, sim.profile, rtol=0, atol=1e-9)


def test_saturation_is_an_error():
    with pytest.raises(InvalidInputError, match="outside the A/D range of \\+-300 um"):
        simulate_admsys("artefact2", rig=AdmsysRig(robot_error=(500.0, 600.0)), rng=1)


def test_rig_validation():
    with pytest.raises(InvalidInputError, match="at least one run"):
        AdmsysRig(forward_runs=0, backward_runs=0)
    with pytest.raises(InvalidInputError, match="artefact \\('steel'\\) must be one of"):
        simulate_admsys("steel")
