"""Bores inspected in several sections: ``kind = "cylinder"`` and its axis's callouts.

The closed forms are derived in the comments: a perfect bore whose axis leans by theta
from the top's normal, inspected from depth d1 to dn, has its section centres on that
axis, so the smallest cylinder square to the top holding them has the diameter of
their spread across it, (dn - d1) tan(theta).
"""

from __future__ import annotations

import copy
import functools
import math
import re
import tomllib

import numpy as np
import pytest

from gmpc.errors import ConfigError
from gmpc.inspection import design_from_dict, inspect_lot, plan_inspection
from gmpc.inspection._dmis_program import dmis_program_text
from gmpc.inspection._measure import MeasurementSession
from gmpc.inspection._process import draw_part
from gmpc.interpreter import check

from ._designs import ROOT
from .test_gdt_design import _both, _set

CYLINDERS = ROOT / "datasets" / "designs" / "cast_bore_cylinders.toml"
L = 1.1 - 0.6  # BORE's inspected length: its last depth less its first
QUANTITIES = ("BORE.cylindricity", "BORE.diameter", "BORE.perpendicularity",
              "CBORE.diameter", "CBORE.coaxiality")


@functools.cache
def _data() -> dict:
    return tomllib.loads(CYLINDERS.read_text())


def _design(edit=None):
    d = copy.deepcopy(_data())
    if edit is not None:
        edit(d)
    return design_from_dict(d, path=CYLINDERS)


def _perfect(bore=None, cbore=None, taper=0.0, also=None):
    """The plate with a perfect (upright, round, untapered unless asked) bore.

    Its cylindricity is least squares: the certified minimum-zone cylinder of exactly
    round sections (no form to pin the zone) did not converge in our runs (a perfect
    leaning bore), or took 281 s (a perfect tapered one), while a lobed bore's takes
    about 1 s.
    """
    def edit(d):
        d["features"][1]["taper"] = taper
        d["inspect"][1]["criterion"] = "least_squares"
        d["process"]["surfaces"] = {"bore": dict(bore or {}), "cbore": dict(cbore or {})}
        d["probe"]["noise"] = 0.0
        d["probe"]["manual_scatter"] = 0.0
        if also is not None:
            also(d)
    return _design(edit)


def _truth(design):
    return draw_part(design, np.random.default_rng(0), defect=False, mean=True)


def _lean(ax_deg, ay_deg):
    """tan of the angle from +z of the axis turned about x by ax, then about y by ay."""
    ax, ay = math.radians(ax_deg), math.radians(ay_deg)
    w = (math.sin(ay) * math.cos(ax), -math.sin(ax), math.cos(ay) * math.cos(ax))
    return math.hypot(w[0], w[1]) / w[2]


@pytest.mark.parametrize(("tilt", "expected"), [
    ((0.0, 0.0), 0.0),
    ((0.1, 0.0), L * math.tan(math.radians(0.1))),
    ((0.0, -0.25), L * math.tan(math.radians(0.25))),
    ((0.1, -0.07), L * _lean(0.1, -0.07)),
])
def test_perpendicularity_of_a_leaning_bore(tilt, expected):
    design = _perfect(bore={"tilt_x": tilt[0], "tilt_y": tilt[1]})
    truth = _truth(design).truth
    assert truth["BORE.perpendicularity"] == pytest.approx(expected, abs=1e-9)
    # A leaning perfect cylinder is still a perfect cylinder, of its design size.
    assert truth["BORE.cylindricity"] == pytest.approx(0.0, abs=1e-9)
    assert truth["BORE.diameter"] == pytest.approx(2 * 1.5195, abs=1e-9)
    # A leaning bore turns the datum axis away from the upright counterbore, so its
    # coaxiality grows with the lean; the upright case's closed form is 0.
    if tilt == (0.0, 0.0):
        assert truth["CBORE.coaxiality"] == pytest.approx(0.0, abs=1e-9)


def test_the_simulated_cmm_measures_the_leaning_bore():
    # Noise-free probing: the measured value differs from the true one only by the
    # probe's cosine error (the hits are compensated along the horizontal approach,
    # while the wall's normal leans by theta: about r theta^2 / 2 = 3.8e-7 in at 0.2
    # degree; the diameter read 5.1e-7 small, the cylindricity 3.0e-7 large).
    design = _perfect(bore={"tilt_x": 0.2})
    part = _truth(design)
    plan = plan_inspection(design, runs=2)
    values = MeasurementSession(design, plan.program).measure(part.data, 0).values
    assert part.truth["BORE.perpendicularity"] == pytest.approx(
        L * math.tan(math.radians(0.2)), abs=1e-9)
    for name in QUANTITIES:
        assert values[name] == pytest.approx(part.truth[name], abs=1e-6), name


def test_a_tapered_bore_reads_its_taper_as_cylindricity():
    # rho = r0 - tan(tau) d: the sections' radii fall linearly over L, and by symmetry
    # the least-squares cylinder is coaxial, so the residuals span the first and last
    # sections' radii, L tan(tau) apart; the axis stays square (perpendicularity 0),
    # and the least-squares diameter is the one at the middle depth, the nominal.
    design = _perfect(taper=0.02)
    truth = _truth(design).truth
    tau = math.radians(0.02)
    assert truth["BORE.cylindricity"] == pytest.approx(L * math.tan(tau), abs=1e-9)
    assert truth["BORE.perpendicularity"] == pytest.approx(0.0, abs=1e-9)
    nominal = 2 * (1.5195 - math.tan(tau) * 0.85)
    assert truth["BORE.diameter"] == pytest.approx(nominal, abs=1e-9)
    assert design.feature("BORE").characteristics[1].nominal == pytest.approx(nominal)


@pytest.mark.parametrize(("shift", "value"), [((0.003, 0.0), 0.006),
                                              ((0.003, -0.004), 0.010)])
def test_coaxiality_of_a_counterbore_off_its_bore(shift, value):
    # Both walls perfect and upright: the counterbore's section centres are e =
    # hypot(dx, dy) from the bore's axis, and coaxiality is the zone's diameter, 2e.
    design = _perfect(cbore={"x": shift[0], "y": shift[1]})
    assert _truth(design).truth["CBORE.coaxiality"] == pytest.approx(value, abs=1e-9)
    # The bore moved with it changes nothing.
    design = _perfect(bore={"x": shift[0], "y": shift[1]},
                      cbore={"x": 2 * shift[0], "y": 2 * shift[1]})
    assert _truth(design).truth["CBORE.coaxiality"] == pytest.approx(value, abs=1e-9)


def test_a_leaning_counterbore_to_an_upright_bore():
    # The counterbore leans by theta about its mouth's centre, which is on the bore's
    # axis: its section centres at depths 0.12 and 0.33 lie d tan(theta) off that
    # axis. Parallelism (the zone parallel to the datum axis) holds their spread,
    # (0.33 - 0.12) tan(theta); coaxiality (the zone about the datum axis) their
    # farthest, 2 x 0.33 tan(theta).
    theta = math.radians(0.3)

    design = _perfect(cbore={"tilt_y": 0.3},
                      also=_set(2, "parallelism", {"tolerance": 0.004, "datum": "BORE"}))
    truth = _truth(design).truth
    assert truth["CBORE.parallelism"] == pytest.approx((0.33 - 0.12) * math.tan(theta),
                                                       abs=1e-9)
    assert truth["CBORE.coaxiality"] == pytest.approx(2 * 0.33 * math.tan(theta), abs=1e-9)


@functools.cache
def _plan():
    return plan_inspection(_design(), runs=12)


def test_the_program_probes_every_section():
    plan = _plan()
    text = plan.program
    assert [d for d in check(text) if d.severity == "error"] == []
    for name, sections, n in (("BORE", 3, 10), ("CBORE", 2, 8)):
        for i in range(1, sections + 1):
            assert f"{name}_S{i} = GEOMETRIC/CIRCLE; TOP" in text
            assert f"{name}_P{i} = BUFFER/DUMP;" in text
        assert plan.feature(name).n_points == sections * n
    depths = {round(-p[2], 9) for p in plan.feature("BORE").points}
    assert depths == {0.6, 0.85, 1.1}


def test_plan_gives_the_cylinder_callouts_their_uncertainty():
    plan = _plan()
    uppers = {"BORE.cylindricity": 0.008, "BORE.perpendicularity": 0.003,
              "CBORE.coaxiality": 0.008}
    for name, upper in uppers.items():
        c = plan.characteristic(name)
        assert c.upper == pytest.approx(upper)
        assert 0 < c.expanded_uncertainty < 0.002
        assert c.acceptance_high == pytest.approx(c.upper - c.expanded_uncertainty)


def test_dmis_program_measures_what_the_avail_program_measures():
    plan = _plan()
    design = plan.design_obj
    text = dmis_program_text(design, plan.features, source=plan.design)
    assert check(text, dialect="dmis") == ()
    for name in ("BORE_S1", "BORE_S3", "CBORE_S2"):
        assert f"MEAS/CIRCLE,F({name})," in text
    avail = MeasurementSession(design, plan.program)
    dmis = MeasurementSession(design, text, dialect="dmis")
    rng = np.random.default_rng(5)
    for k in range(3):
        part = draw_part(design, rng)
        a = avail.measure(part.data, np.random.SeedSequence([9, k])).values
        b = dmis.measure(part.data, np.random.SeedSequence([9, k])).values
        assert a.keys() == b.keys()
        for name in QUANTITIES:
            assert abs(a[name] - b[name]) < 1e-9, name


def test_lot_decides_the_cylinder_callouts():
    plan = _plan()
    lot = inspect_lot(plan, lot_size=5, seed=11)
    inspected = [p for p in lot.parts if p.inspected]
    assert inspected
    for p in inspected:
        for name in QUANTITIES:
            c = plan.characteristic(name)
            assert abs(p.values[name] - p.truth[name]) < 3 * c.expanded_uncertainty, name
            if c.upper is not None and p.values[name] > c.acceptance_high:
                assert not p.accepted


def test_lot_rejects_a_leaning_bore():
    # Every part's bore leans 0.5 degree about x (+-0.01): L tan(0.5 deg) = 0.00436,
    # beyond the 0.003 tolerance by far more than U.
    def edit(d):
        d["process"]["surfaces"]["bore"]["tilt_x"] = {"value": 0.5, "sigma": 0.01}
    plan = plan_inspection(_design(edit), runs=12)
    lot = inspect_lot(plan, lot_size=5, seed=2)
    inspected = [p for p in lot.parts if p.inspected]
    assert inspected
    c = plan.characteristic("BORE.perpendicularity")
    for p in inspected:
        assert p.truth["BORE.perpendicularity"] > c.upper + 2 * c.expanded_uncertainty
        assert not p.accepted and "BORE.perpendicularity" in p.failed
    assert lot.decision == "reject"


def _add_line(d):
    d["inspect"].append({"name": "FRONT", "kind": "line", "surface": "plate.front",
                         "points": 6, "straightness": 0.002})


def _bore_as_circle(d):
    d["inspect"][1] = {"name": "BORE", "kind": "circle", "surface": "bore", "depth": 0.8,
                       "points": 10, "roundness": 0.006}


@pytest.mark.parametrize(("edit", "message"), [
    (_set(1, "depths", [0.6]), "inspect[1].depths: must list 2 to 9 sections, got 1: one "
                               "section measures no axis"),
    (_set(1, "depths", [0.6, 1.2]), "inspect[1].depths: must each lie between the probe "
                                    "radius (0.0625) and the wall's length less it "
                                    "(1.1875), got 1.2."),
    (_set(1, "depths", [0.03, 0.6]), "inspect[1].depths: must each lie between the probe "
                                     "radius (0.0625)"),
    (_set(1, "depths", [0.9, 0.6]), "inspect[1].depths: must increase"),
    (_set(1, "depths", "0.6, 0.9"), "inspect[1].depths: must be a list of section depths"),
    (_set(1, "depth", 0.6), "inspect[1].depth: is one section's depth; a cylinder takes "
                            "depths"),
    (_set(1, "depths", None), "inspect[1].depths: is required but missing."),
    (_set(1, "points", None), "inspect[1].points: is required"),
    (_set(1, "perpendicularity", {"tolerance": 0.003, "datum": "CBORE"}),
     "inspect[1].perpendicularity.datum: names 'CBORE', which is not the inspected top "
     "plane"),
    (_both(_add_line, _set(1, "perpendicularity", {"tolerance": 0.003, "datum": "FRONT"})),
     "inspect[1].perpendicularity.datum: names 'FRONT', which is not the inspected top "
     "plane (datum A, square to the axis; the planes: TOPF)."),
    (_set(1, "perpendicularity", {"tolerance": 0.003, "datum": "BORE"}),
     "inspect[1].perpendicularity.datum: names the toleranced cylinder 'BORE' itself"),
    (_set(2, "parallelism", {"tolerance": 0.008, "datum": "TOPF"}),
     "inspect[2].parallelism.datum: names 'TOPF', which is not another inspected "
     "cylinder (the cylinders: BORE)."),
    (_set(2, "coaxiality", {"tolerance": 0.008, "datum": "TOPF"}),
     "inspect[2].coaxiality.datum: names 'TOPF', which is not another inspected cylinder "
     "(the cylinders: BORE)."),
    (_both(_bore_as_circle),
     "inspect[2].coaxiality.datum: names 'BORE', which is not another inspected cylinder "
     "(the cylinders: none): a circle is one section and has no measured axis; inspect "
     "it as kind = \"cylinder\"."),
    (lambda d: d["features"][2].update(center=[3.2, 3.0]),
     "inspect[2].coaxiality.datum: names 'BORE', centred at (3, 3), but 'CBORE' is "
     "centred at (3.2, 3): coaxiality needs two cylinders on one design axis."),
    (_both(_bore_as_circle, _set(2, "coaxiality", None),
           _set(1, "coaxiality", {"tolerance": 0.01, "datum": "CBORE"})),
     "inspect[1].coaxiality: a circle is one cross-section, so its axis is not measured: "
     "give concentricity, the location of its centre (ISO 1101), or inspect the bore in "
     "several sections (kind = \"cylinder\", depths = [...])."),
    (_both(_bore_as_circle, _set(1, "cylindricity", 0.01)),
     "inspect[1].cylindricity: applies to a cylinder, not to a circle"),
    (_set(1, "roundness", 0.01), "inspect[1].roundness: applies to a circle, not to a "
                                 "cylinder"),
    (_set(1, "angularity", {"tolerance": 0.01, "datum": "TOPF", "angle": 90}),
     "inspect[1].angularity: applies to a line or plane, not to a cylinder"),
    (_both(_bore_as_circle, _set(2, "coaxiality", None)),
     "process.surfaces.bore.tilt_x: tilts the axis of 'BORE', which is inspected as a "
     "circle"),
    (lambda d: d["process"]["surfaces"]["bore"].update(tilt_y=25.0),
     "process.surfaces.bore.tilt_y: must stay within +-20 degrees"),
    (lambda d: d["features"][1].update(tilt=[0.1, 0.0]),
     "features[1].tilt: an inspected surface takes its form errors from [process]"),
    (lambda d: d["process"].update(defect_rate=0.05, defects=[
        {"inspect": "BORE", "angle": 15.0, "depth": 0.012}]),
     "process.defects[0].inspect: defects are planned on circles, lines and planes"),
])
def test_bad_cylinder_keys(edit, message):
    with pytest.raises(ConfigError, match=re.escape(message)):
        _design(edit)
