"""The design file: the examples read, and every bad key is named."""

from __future__ import annotations

import re

import pytest

from gmpc.errors import ConfigError
from gmpc.inspection import design_from_dict, plan_inspection, read_design

from ._designs import BLOCK, CAST, QUICK, quick_dict


def test_the_example_designs_read():
    cast = read_design(CAST)
    assert [c.name for c in cast.characteristics] == ["BORE.roundness", "BORE.diameter"]
    dia = cast.characteristics[1]
    assert dia.nominal == pytest.approx(2 * 1.5195)
    assert (dia.lower, dia.upper) == pytest.approx((3.029, 3.049))
    assert cast.characteristics[0].criterion == "minimum_zone"  # ISO 1101's default
    block = read_design(BLOCK)
    names = [c.name for c in block.characteristics]
    assert names == ["RECT.diagonal_1", "RECT.diagonal_2", "RECT.sea", "RECT.swa",
                     "TOPF.flatness", "FRONT.straightness"]
    sea = block.characteristics[2]
    # the nominal angle of a 5.0 x 3.5 rectangle's diagonal, atan(3.5/5) in degrees
    assert sea.nominal == pytest.approx(34.99202019855866)
    assert [d.share for d in block.defects] == [0.5, 0.5]


def _error(data, match_key, match_text=""):
    with pytest.raises(ConfigError) as info:
        design_from_dict(data, path=QUICK)
    assert info.value.key == match_key, str(info.value)
    assert match_text in str(info.value)
    assert str(info.value).startswith(f"{QUICK}: {match_key}: ")
    return str(info.value)


def test_a_missing_tolerance_is_named():
    d = quick_dict()
    del d["inspect"][0]["roundness"], d["inspect"][0]["diameter"]
    _error(d, "inspect[0]", "a circle needs a tolerance: give roundness, diameter, "
           "position, concentricity or symmetry.")


def test_a_defect_needs_the_form_tolerance_it_spoils():
    d = quick_dict()
    del d["inspect"][0]["roundness"]
    _error(d, "inspect[0]", "needs a roundness tolerance")


def test_alpha_above_beta_is_refused():
    d = quick_dict()
    d["reliability"]["accept_rate"] = 0.5
    msg = _error(d, "reliability.accept_rate", "must not exceed process.defect_rate (0.3)")
    assert "(0.5)" in msg


def test_an_impossible_reliability_is_refused():
    d = quick_dict()
    d["reliability"] = {"detection_probability": 1.5}
    _error(d, "reliability.detection_probability", "must lie in (0, 1], got 1.5.")
    # certain detection is impossible through probe noise: the planner names the key
    d["reliability"] = {"detection_probability": 1.0}
    d["probe"]["noise"] = 0.05  # a hit on the 0.2 deep pocket then misses with P 0.0013
    design = design_from_dict(d, path=QUICK)
    with pytest.raises(ConfigError, match=re.escape(
            "reliability.detection_probability: cannot be met for BORE: through the probe "
            "noise a hit on its smallest defect rejects the part only with probability "
            "0.9987, so detection cannot be certain")):
        plan_inspection(design, runs=2)


def test_a_defect_within_tolerance_is_refused():
    d = quick_dict()
    d["process"]["defects"][0]["depth"] = 0.04
    _error(d, "process.defects[0].depth", "must exceed the roundness tolerance of BORE (0.05)")


def test_unknown_keys_and_misplaced_form_errors_are_named():
    d = quick_dict()
    d["lot"]["aqll"] = 0.1
    _error(d, "lot.aqll", "did you mean 'aql'?")
    d = quick_dict()
    d["features"][1]["lobes"] = [{"order": 2, "amplitude": 0.01}]
    _error(d, "features[1].lobes", "move 'lobes' to [process.surfaces.bore]")
    d = quick_dict()
    d["process"]["surfaces"]["plate.top"] = {"lobes": []}
    _error(d, "process.surfaces.plate.top", "is not an inspected surface")
    d = quick_dict()
    d["probe"]["radious"] = 1.0  # the run-file part is checked by the simulator's reader
    _error(d, "probe.radious", "did you mean 'radius'?")


def test_other_bad_values():
    d = quick_dict()
    d["inspect"][0]["name"] = "TOP"
    _error(d, "inspect[0].name", "must be a part-program name")
    d = quick_dict()
    d["inspect"][0]["depth"] = 40.0
    _error(d, "inspect[0].depth", "must lie between the probe radius")
    d = quick_dict()
    d["lot"] = {"aql": 0.05}
    _error(d, "lot", "needs exactly one of ltpd")
    d = quick_dict()
    d["lot"] = {"plan": "variables", "aql": 0.01, "ltpd": 0.1,
                "characteristic": "BORE.diameter"}
    _error(d, "lot.limit", "is required: BORE.diameter has two limits")
    d = quick_dict()
    d["process"]["defects"][0]["share"] = 0.5
    _error(d, "process.defects", "the shares must be positive and add up to 1")
