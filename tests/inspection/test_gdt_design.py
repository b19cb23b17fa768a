"""GD&T callouts in design files: a bore's position to the block's sides."""

from __future__ import annotations

import copy
import functools
import re
import tomllib

import numpy as np
import pytest

from gmpc.errors import ConfigError
from gmpc.inspection import design_from_dict, inspect_lot, plan_inspection
from gmpc.inspection._process import draw_part

from ._designs import ROOT

POSITION = ROOT / "datasets" / "designs" / "cast_bore_position.toml"


@functools.cache
def _data(path) -> dict:
    return tomllib.loads(path.read_text())


def _design(edit=None, path=POSITION):
    d = copy.deepcopy(_data(path))
    if edit is not None:
        edit(d)
    return design_from_dict(d, path=path)


def test_true_position_follows_the_datum_faces():
    # Fixed offsets of the left (B) and front (C) faces move the frame: the bore, at its
    # design centre (3, 3), is then 0.002 and 0.0015 off its true position, which needs
    # a zone of 2 * hypot(0.002, 0.0015) = 0.005.
    def edit(d):
        d["process"]["surfaces"]["plate.left"] = {"offset": 0.002}
        d["process"]["surfaces"]["plate.front"] = {"offset": 0.0015}
    design = _design(edit)
    part = draw_part(design, np.random.default_rng(0), defect=False, mean=True)
    assert part.truth["BORE.position"] == pytest.approx(2 * np.hypot(0.002, 0.0015),
                                                        abs=1e-9)
    # A square, unmoved block puts the bore at its true position.
    def perfect(d):
        d["process"]["surfaces"]["plate.left"] = {"offset": 0.0}
        d["process"]["surfaces"]["plate.front"] = {"offset": 0.0}
    part = draw_part(_design(perfect), np.random.default_rng(0), defect=False, mean=True)
    assert part.truth["BORE.position"] == pytest.approx(0.0, abs=1e-9)


def test_plan_decides_position_with_its_uncertainty():
    plan = plan_inspection(_design(), runs=20)
    c = plan.characteristic("BORE.position")
    assert c.upper == pytest.approx(0.008)
    assert 0 < c.expanded_uncertainty < 0.004
    assert c.acceptance_high == pytest.approx(0.008 - c.expanded_uncertainty)
    assert plan.feature("BORE").n_points >= 3


@pytest.mark.parametrize("datums, message", [
    (["LEFT", "BORE"], "inspect[0].position.datums: names 'BORE', which is not an "
                       "inspected line (the lines: LEFT, FRONT)."),
    (["LEFT", "LEFT"], "inspect[0].position.datums: must name lines on two adjacent faces"),
    ("LEFT", "inspect[0].position.datums: must name the two inspected side-face lines"),
])
def test_bad_position_datums(datums, message):
    def edit(d):
        d["inspect"][0]["position"]["datums"] = datums
    with pytest.raises(ConfigError, match=re.escape(message)):
        _design(edit)


# The callouts design: the bore's position at MMC, LEFT perpendicular to FRONT and BACK
# parallel to it (datasets/designs/cast_bore_callouts.toml).
CALLOUTS = ROOT / "datasets" / "designs" / "cast_bore_callouts.toml"


def _callouts(edit=None):
    return _design(edit, CALLOUTS)


def _sides(**squareness):
    """Fixed side faces: each named face out of square by the given degrees."""
    def edit(d):
        for face in ("left", "front", "back"):
            d["process"]["surfaces"][f"plate.{face}"] = {
                "squareness": squareness.get(face, 0.0)}
    return edit


def _truth(design):
    return draw_part(design, np.random.default_rng(0), defect=False, mean=True).truth


def test_orientation_of_line_elements_on_constructed_sides():
    # The plate is 6 in square; a side line out of square by theta spans
    # 6 tan(theta) across its own nominal direction (the true profile runs the full
    # face). A datum line turned by phi turns the zone: a square side then spans
    # 6 sin(phi) along the datum's direction.
    t = _truth(_callouts(_sides(left=0.02, back=0.03)))
    assert t["LEFT.perpendicularity"] == pytest.approx(6 * np.tan(np.radians(0.02)),
                                                       abs=1e-9)
    assert t["BACK.parallelism"] == pytest.approx(6 * np.tan(np.radians(0.03)), abs=1e-9)
    # FRONT, the datum of both, turned by 0.01 degree; BACK turned with it.
    t = _truth(_callouts(_sides(front=0.01, back=0.01)))
    assert t["LEFT.perpendicularity"] == pytest.approx(6 * np.sin(np.radians(0.01)),
                                                       abs=1e-9)
    assert t["BACK.parallelism"] == pytest.approx(0.0, abs=1e-9)
    t = _truth(_callouts(_sides()))
    assert t["LEFT.perpendicularity"] == pytest.approx(0.0, abs=1e-9)


def _round_bore(delta, modifier):
    """A round bore (no lobes) of radius 1.5195 + delta; B and C moved as above."""
    def edit(d):
        _sides()(d)
        d["process"]["surfaces"]["plate.left"]["offset"] = 0.002
        d["process"]["surfaces"]["plate.front"]["offset"] = 0.0015
        d["process"]["surfaces"]["bore"] = {"radius": delta}
        d["inspect"][0]["position"]["modifier"] = modifier
    return edit


@pytest.mark.parametrize("delta, modifier, bonus", [
    (0.0, "RFS", 0.0),
    # MMC of a hole: its mating (inscribed) size 3.039 - 0.008 = 3.031 departs 0.002
    # from the MMC size 3.029 (the lower limit).
    (-0.004, "MMC", 0.002),
    # LMC: the upper limit 3.049 less its circumscribed size 3.031.
    (-0.004, "LMC", 0.018),
    # A bore bigger than its upper limit still earns its departure at MMC.
    (0.0075, "MMC", 0.025),
])
def test_position_bonus_from_the_circle_size(delta, modifier, bonus):
    # The bore sits 0.002 and 0.0015 off its true position (a zone of 0.005); the
    # value judged against the tolerance is the zone less the bonus.
    t = _truth(_callouts(_round_bore(delta, modifier)))
    assert t["BORE.position"] == pytest.approx(0.005 - bonus, abs=1e-9)


@functools.cache
def _callouts_plan():
    return plan_inspection(_callouts(), runs=20)


def test_plan_gives_the_callouts_uncertainty_and_limits():
    plan = _callouts_plan()
    uppers = {"LEFT.perpendicularity": 0.004, "BACK.parallelism": 0.004,
              "BORE.position": 0.008, "CBORE.concentricity": 0.008,
              "CBORE.symmetry": 0.006, "BACK.profile": 0.012}
    for name, upper in uppers.items():
        c = plan.characteristic(name)
        assert c.upper == pytest.approx(upper)
        assert 0 < c.expanded_uncertainty < 0.002
        assert c.acceptance_high == pytest.approx(c.upper - c.expanded_uncertainty)


def test_lot_decides_the_callouts():
    plan = _callouts_plan()
    lot = inspect_lot(plan, lot_size=6, seed=11)
    inspected = [p for p in lot.parts if p.inspected]
    assert inspected
    for p in inspected:
        for name in ("LEFT.perpendicularity", "BACK.parallelism", "BORE.position",
                     "CBORE.concentricity", "CBORE.symmetry", "BACK.profile"):
            c = plan.characteristic(name)
            # The measured value is within a few U of the truth (8 points per side).
            assert abs(p.values[name] - p.truth[name]) < 3 * c.expanded_uncertainty
            if p.values[name] > c.acceptance_high:
                assert not p.accepted
    # A left side 0.05 degree out of square to a square front on every part:
    # 6 tan(0.05 deg) = 0.0052 exceeds 0.004 by far more than U, so every inspected
    # part is rejected for it.
    def edit(d):
        d["process"]["surfaces"]["plate.left"]["squareness"] = 0.05
        d["process"]["surfaces"]["plate.front"]["squareness"] = 0.0
    bad = plan_inspection(_callouts(edit), runs=20)
    lot = inspect_lot(bad, lot_size=5, seed=2)
    inspected = [p for p in lot.parts if p.inspected]
    assert inspected
    for p in inspected:
        assert p.truth["LEFT.perpendicularity"] == pytest.approx(
            6 * np.tan(np.radians(0.05)), abs=1e-9)
        assert not p.accepted and "LEFT.perpendicularity" in p.failed
    assert lot.decision == "reject"


def test_lot_rejects_a_counterbore_off_centre_and_a_back_out_of_place():
    # On every part the back side is cut 0.012 outside its design place (profile
    # about 2 x 0.012 = 0.024, the front's offset changing it by about 0.003), which
    # moves the front/back median plane 0.006 back, and the counterbore is bored 0.008
    # towards the front (symmetry about 2 x 0.014 = 0.028): both far beyond their
    # tolerances, 0.006 and 0.012, and their U.
    def edit(d):
        d["process"]["surfaces"]["cbore"]["y"] = {"value": -0.008, "sigma": 0.0005}
        d["process"]["surfaces"]["plate.back"]["offset"] = {"value": 0.012,
                                                            "sigma": 0.0015}
    plan = plan_inspection(_callouts(edit), runs=20)
    lot = inspect_lot(plan, lot_size=5, seed=3)
    inspected = [p for p in lot.parts if p.inspected]
    assert inspected
    for p in inspected:
        for name in ("CBORE.symmetry", "BACK.profile"):
            c = plan.characteristic(name)
            assert p.truth[name] > c.upper + 2 * c.expanded_uncertainty
            assert name in p.failed
        assert not p.accepted
    assert lot.decision == "reject"


def _set(index, key, value):
    def edit(d):
        if value is None:
            del d["inspect"][index][key]
        else:
            d["inspect"][index][key] = value
    return edit


def _both(*edits):
    def edit(d):
        for e in edits:
            e(d)
    return edit


@pytest.mark.parametrize("edit, message", [
    (_set(2, "perpendicularity", {"tolerance": 0.004, "datum": "BORE"}),
     "inspect[2].perpendicularity.datum: names 'BORE', which is not an inspected line "
     "(the lines: LEFT, FRONT, BACK)."),
    (_set(2, "perpendicularity", {"tolerance": 0.004, "datum": "left"}),
     "inspect[2].perpendicularity.datum: names the toleranced line 'LEFT' itself"),
    (_set(2, "parallelism", {"tolerance": 0.004, "datum": "FRONT"}),
     "inspect[2].parallelism.datum: names 'FRONT' on the front face, which is "
     "perpendicular to the left face: the callout is perpendicularity."),
    (_both(_set(4, "parallelism", None),
           _set(4, "perpendicularity", {"tolerance": 0.004, "datum": "FRONT"})),
     "inspect[4].perpendicularity.datum: names 'FRONT' on the front face, which is "
     "parallel to the back face: the callout is parallelism."),
    (_set(2, "angularity", {"tolerance": 0.004, "datum": "FRONT", "angle": 30}),
     "inspect[2].angularity.angle: must be the design's angle between the left and "
     "front faces (90 degrees), got 30."),
    (_set(2, "perpendicularity", {"tolerance": 0.004, "datums": ["FRONT"]}),
     "inspect[2].perpendicularity.datum: is required but missing."),
    (_set(2, "perpendicularity", {"datum": "FRONT"}),
     "inspect[2].perpendicularity.tolerance: is required but missing."),
    (_set(0, "diameter", None),
     "inspect[0].position.modifier: MMC takes its bonus from the circle's size: give "
     "the circle a diameter tolerance with both limits."),
    (_set(0, "diameter", {"upper": 0.01}), "inspect[0].position.modifier: MMC"),
    (_set(1, "concentricity", {"tolerance": 0.006, "datum": "cbore"}),
     "inspect[1].concentricity.datum: names the toleranced circle 'CBORE' itself"),
    (_set(1, "concentricity", {"tolerance": 0.006, "datum": "LEFT"}),
     "inspect[1].concentricity.datum: names 'LEFT', which is not another inspected "
     "circle (the circles: BORE)."),
    (lambda d: d["features"][2].update(center=[3.0, 3.25]),
     "inspect[1].concentricity.datum: names 'BORE', centred at (3, 3), but 'CBORE' is "
     "centred at (3, 3.25): concentricity needs two circles on one axis."),
    (_set(1, "coaxiality", {"tolerance": 0.006, "datum": "BORE"}),
     "inspect[1].coaxiality: a circle is one cross-section, so its axis is not measured: "
     "give concentricity, the location of its centre (ISO 1101), or inspect the bore in "
     "several sections (kind = \"cylinder\", depths = [...])."),
    (_set(0, "perpendicularity", {"tolerance": 0.004, "datum": "FRONT"}),
     "inspect[0].perpendicularity: applies to a line, plane or cylinder, not to a circle "
     "(a circle takes "
     "roundness, diameter, position, concentricity or symmetry)."),
    (_set(2, "position", {"tolerance": 0.008, "datums": ["LEFT", "FRONT"]}),
     "inspect[2].position: applies to a circle, not to a line (a line takes "
     "straightness, parallelism, perpendicularity, angularity or profile)."),
    (_set(1, "symmetry", {"tolerance": 0.006, "datums": ["FRONT", "LEFT"]}),
     "inspect[1].symmetry.datums: must name lines on two opposite faces (front and back, "
     "or left and right), got FRONT on the front face and LEFT on the left face."),
    (_set(1, "symmetry", {"tolerance": 0.006, "datums": ["FRONT", "front"]}),
     "inspect[1].symmetry.datums: must name lines on two opposite faces (front and back, "
     "or left and right), got FRONT on the front face and FRONT on the front face."),
    (_set(1, "symmetry", {"tolerance": 0.006, "datums": ["FRONT", "BORE"]}),
     "inspect[1].symmetry.datums: names 'BORE', which is not an inspected line (the "
     "lines: LEFT, FRONT, BACK)."),
    (_set(1, "symmetry", {"tolerance": 0.006, "datums": "FRONT"}),
     "inspect[1].symmetry.datums: must name the two inspected lines on opposite side "
     "faces whose median plane is the datum, got 'FRONT'."),
    (_set(1, "symmetry", {"tolerance": 0.006, "datum": "FRONT"}),
     "inspect[1].symmetry.datums: is required but missing."),
    (_both(_set(1, "concentricity", None),
           lambda d: d["features"][2].update(center=[3.0, 3.25])),
     "inspect[1].symmetry.datums: names FRONT and BACK, whose median plane is at y = 3, "
     "but 'CBORE' is centred at y = 3.25: symmetry needs a circle the design centres on "
     "the median plane."),
    (_set(2, "symmetry", {"tolerance": 0.006, "datums": ["FRONT", "BACK"]}),
     "inspect[2].symmetry: applies to a circle, not to a line (a line takes "),
    (_set(4, "profile", {"tolerance": 0.012}),
     "inspect[4].profile: a profile without datums is the line's form alone: give "
     "straightness, or name the datum lines in datums."),
    (_set(4, "profile", {"tolerance": 0.012, "datums": ["LEFT"]}),
     "inspect[4].profile.datums: must name a line on the face opposite the back face, "
     "got LEFT on the left face: without it the line's location is free."),
    (_set(4, "profile", {"tolerance": 0.012, "datums": ["FRONT", "FRONT"]}),
     "inspect[4].profile.datums: names FRONT and FRONT, both on the opposite face; the "
     "second datum is a line on an adjacent face."),
    (_set(4, "profile", {"tolerance": 0.012, "datums": ["BACK"]}),
     "inspect[4].profile.datums: names the toleranced line 'BACK' itself"),
    (_set(4, "profile", {"tolerance": 0.012, "datums": ["FRONT", "CBORE"]}),
     "inspect[4].profile.datums: names 'CBORE', which is not an inspected line"),
    (_set(4, "profile", {"tolerance": 0.012, "datums": ["FRONT", "LEFT", "BORE"]}),
     "inspect[4].profile.datums: must name one or two inspected side-face lines (the "
     "secondary and tertiary datums), got ['FRONT', 'LEFT', 'BORE']."),
    (_set(1, "profile", {"tolerance": 0.012, "datums": ["FRONT"]}),
     "inspect[1].profile: applies to a line or plane, not to a circle (a circle "
     "takes "),
    (_set(0, "position", {"tolerance": 0.008, "datums": ["LEFT", "FRONT"],
                          "modifier": "MAX"}),
     "inspect[0].position.modifier: must be one of 'rfs', 'mmc', 'lmc', got 'MAX'."),
])
def test_bad_callout_keys(edit, message):
    with pytest.raises(ConfigError, match=re.escape(message)):
        _callouts(edit)


def test_a_bore_off_its_design_centre():
    # The process moves the bore 0.003 along x and -0.004 along y on square, unmoved
    # sides: its position needs a zone of 2 * 0.005 = 0.010; the sides' orientation is
    # untouched and its diameter too.
    def edit(d):
        _sides()(d)
        d["process"]["surfaces"]["bore"] = {"x": 0.003, "y": -0.004}
    # At MMC the bore, at its nominal size 3.039, earns 3.039 - 3.029 = 0.010 of bonus.
    assert _truth(_callouts(edit))["BORE.position"] == pytest.approx(0.010 - 0.010,
                                                                     abs=1e-9)

    def rfs(d):
        edit(d)
        del d["inspect"][0]["position"]["modifier"]
    part = draw_part(_callouts(rfs), np.random.default_rng(0), defect=False, mean=True)
    assert part.truth["BORE.position"] == pytest.approx(0.010, abs=1e-9)
    assert part.truth["BORE.diameter"] == pytest.approx(2 * 1.5195, abs=1e-9)
    # The counterbore stayed where it was drawn: 0.005 off the bore's axis.
    assert part.truth["CBORE.concentricity"] == pytest.approx(0.010, abs=1e-9)
    assert part.nonconforming == ("BORE.position", "CBORE.concentricity")
    # The run file the simulated CMM measures has the bore where the truth puts it.
    bore = next(f for f in part.data["features"] if f["name"] == "bore")
    assert bore["center"] == pytest.approx([3.003, 2.996], abs=1e-12)


def test_concentricity_of_a_counterbore_to_the_bore():
    # The counterbore lands 0.003 along x, the bore (the datum) -0.004 along y, both
    # round: the counterbore's centre is 0.005 from the datum axis, a zone of 0.010.
    def edit(d):
        _sides()(d)
        d["process"]["surfaces"]["bore"] = {"y": -0.004}
        d["process"]["surfaces"]["cbore"] = {"x": 0.003}
    assert _truth(_callouts(edit))["CBORE.concentricity"] == pytest.approx(0.010,
                                                                           abs=1e-9)
    # The bore's three lobes leave its inscribed circle centred (the lobes are
    # symmetric): the value does not change.
    def lobed(d):
        edit(d)
        d["process"]["surfaces"]["bore"]["lobes"] = [
            {"order": 3, "amplitude": 0.0005, "phase": 10.0}]
    assert _truth(_callouts(lobed))["CBORE.concentricity"] == pytest.approx(0.010,
                                                                            abs=1e-9)


@pytest.mark.parametrize("surfaces, value", [
    # The counterbore bored 0.01 off the mid-plane y = 3 of the square front and back.
    ({"cbore": {"y": 0.01}}, 0.02),
    # The front moved out by 0.002 moves the median plane to y = 2.999: 2 x 0.011.
    ({"cbore": {"y": 0.01}, "plate.front": {"offset": 0.002}}, 0.022),
    # Along x the counterbore may move freely: the datum is the front/back mid-plane.
    ({"cbore": {"x": 0.01}}, 0.0),
    # The front turned by 0.02 degree about its centre (3, 0), the back square: the
    # narrowest pair lies along the front and reaches the back's far corner, 6 cos +
    # 3 sin apart; the counterbore at (3, 3) is 3 cos from the front, so 1.5 sin off
    # the median plane: symmetry 3 sin(0.02 degree).
    ({"plate.front": {"squareness": 0.02}}, 3 * np.sin(np.radians(0.02))),
])
def test_symmetry_of_the_counterbore_about_front_and_back(surfaces, value):
    def edit(d):
        _sides()(d)
        d["process"]["surfaces"]["cbore"] = {}
        for k, v in surfaces.items():
            d["process"]["surfaces"][k].update(v)
    assert _truth(_callouts(edit))["CBORE.symmetry"] == pytest.approx(value, abs=1e-9)


_THETA = np.radians(0.02)


@pytest.mark.parametrize("surfaces, value", [
    # The back moved out by 0.005 on a square plate: 6.005 from the front (B), 0.005
    # off its design place everywhere: a zone of 0.010.
    ({"plate.back": {"offset": 0.005}}, 0.010),
    # Moved out along its own normal, then turned by 0.02 degree about its centre: the
    # face's ends (x = 0 and 6 in) are 0.005 / cos + 3 tan off the design plane.
    ({"plate.back": {"offset": 0.005, "squareness": 0.02}},
     2 * (0.005 / np.cos(_THETA) + 3 * np.tan(_THETA))),
    # The front (the datum) moved out by 0.002: the back is 6.002 from it.
    ({"plate.front": {"offset": 0.002}}, 0.004),
    # The front (B) turned by 0.02 degree about its centre (3, 0): the frame turns with
    # it. The square back's point at x is 6 cos - (x - 3) sin from the front's line,
    # so its ends are 6 (1 - cos) + 3 sin and 6 (1 - cos) - 3 sin inside the design
    # plane 6 from B: a zone of 2 (3 sin + 6 (1 - cos)).
    ({"plate.front": {"squareness": 0.02}},
     2 * (3 * np.sin(_THETA) + 6 * (1 - np.cos(_THETA)))),
    # A left side (C) moved out shifts the frame along the back: a straight line's
    # zone does not change.
    ({"plate.left": {"offset": 0.003}, "plate.back": {"offset": 0.005}}, 0.010),
])
def test_profile_of_the_back_to_front_and_left(surfaces, value):
    def edit(d):
        _sides()(d)
        for k, v in surfaces.items():
            d["process"]["surfaces"][k].update(v)
    assert _truth(_callouts(edit))["BACK.profile"] == pytest.approx(value, abs=1e-9)
