"""Planes on the datum block's side faces: flatness and orientation callouts.

The design is datasets/designs/block_faces.toml: a 4 x 3 x 1.5 in block (length L
along x, width W along y, height H), the top inspected as TOPF (datum A), the front,
left and back faces as planes. Every closed form below is derived in the test's
comment from the face model of the simulator (``block_planes``): a side face turned by
sigma about the vertical through its centre, then by tau about its top edge, offset
along its normal.
"""

from __future__ import annotations

import copy
import functools
import re
import tomllib

import numpy as np
import pytest

from gmpc.errors import ConfigError
from gmpc.inspection import design_from_dict, inspect_lot, plan_inspection
from gmpc.inspection._measure import MeasurementSession
from gmpc.inspection._process import draw_part

from ._designs import ROOT

FACES = ROOT / "datasets" / "designs" / "block_faces.toml"
L, W, H = 4.0, 3.0, 1.5


@functools.cache
def _data() -> dict:
    return tomllib.loads(FACES.read_text())


def _design(edit=None):
    d = copy.deepcopy(_data())
    if edit is not None:
        edit(d)
    return design_from_dict(d, path=FACES)


def _faces(**faces):
    """Fixed faces: each named face gets the given squareness/taper (deg) or offset."""
    def edit(d):
        surfaces = d["process"]["surfaces"]
        surfaces["block.top"] = {}
        for face in ("front", "left", "back"):
            surfaces[f"block.{face}"] = dict(faces.get(face, {}))
    return edit


def _truth(design):
    return draw_part(design, np.random.default_rng(0), defect=False, mean=True).truth


def tan(deg):
    return np.tan(np.radians(deg))


def test_perpendicularity_to_the_top_reads_the_taper_over_the_height():
    # The front plane is y = x tan(sigma) - z tan(tau) / cos(sigma) + c (z = -depth).
    # A zone square to A may turn about z: along (-tan sigma, 1, 0) normalised it
    # removes the x term and leaves the depth term, H tan(tau) / (cos sigma *
    # sqrt(1 + tan^2 sigma)) = H tan(tau), whatever sigma and the offset.
    for front in ({"taper": 0.03}, {"taper": 0.03, "squareness": 0.02, "offset": 0.002},
                  {"taper": -0.05}):
        t = _truth(_design(_faces(front=front)))
        assert t["FRONTF.perpendicularity"] == pytest.approx(H * tan(abs(front["taper"])),
                                                             abs=1e-9)
        assert t["FRONTF.flatness"] == pytest.approx(0.0, abs=1e-9)
    # Turned about z only, the front stays square to A.
    t = _truth(_design(_faces(front={"squareness": 0.05})))
    assert t["FRONTF.perpendicularity"] == pytest.approx(0.0, abs=1e-9)


def test_perpendicularity_to_an_adjacent_plane():
    # The left plane to the front (datum B): the zone's normal is square to B's, free
    # to turn about it. A left face turned sigma about z (x = y tan sigma + c) spans
    # W tan(sigma) along x; its taper (x = depth tan tau + c) is taken up by the turn.
    t = _truth(_design(_faces(left={"squareness": 0.02})))
    assert t["LEFTF.perpendicularity"] == pytest.approx(W * tan(0.02), abs=1e-9)
    t = _truth(_design(_faces(left={"taper": 0.04})))
    assert t["LEFTF.perpendicularity"] == pytest.approx(0.0, abs=1e-9)
    # The datum front turned phi: B's normal is (sin phi, -cos phi, 0), the zone's
    # (cos phi, sin phi, 0), along which the square left face spans W sin(phi).
    t = _truth(_design(_faces(front={"squareness": 0.01})))
    assert t["LEFTF.perpendicularity"] == pytest.approx(W * np.sin(np.radians(0.01)),
                                                        abs=1e-9)


def test_parallelism_to_the_opposite_plane():
    # The back plane is y = W + x tan(sigma) + depth tan(tau) / cos(sigma) + c; the
    # zone's normal is the square front's, y, along which it spans
    # L |tan sigma| + H |tan tau| / cos(sigma).
    t = _truth(_design(_faces(back={"squareness": 0.03, "taper": -0.02})))
    expected = L * tan(0.03) + H * tan(0.02) / np.cos(np.radians(0.03))
    assert t["BACKF.parallelism"] == pytest.approx(expected, abs=1e-9)
    # An offset back face, and a front and back turned together, stay parallel.
    t = _truth(_design(_faces(back={"offset": 0.004})))
    assert t["BACKF.parallelism"] == pytest.approx(0.0, abs=1e-9)
    t = _truth(_design(_faces(front={"squareness": 0.02}, back={"squareness": 0.02})))
    assert t["BACKF.parallelism"] == pytest.approx(0.0, abs=1e-9)


def test_angularity_at_the_basic_angle_is_the_same_zone():
    def edit(d):
        _faces(left={"squareness": 0.02}, back={"taper": 0.03})(d)
        d["inspect"][2]["angularity"] = {"tolerance": 0.004, "datum": "FRONTF",
                                         "angle": 90.0}
        del d["inspect"][2]["perpendicularity"]
        d["inspect"][3]["angularity"] = {"tolerance": 0.006, "datum": "FRONTF",
                                         "angle": 0.0}
        del d["inspect"][3]["parallelism"]
    t = _truth(_design(edit))
    assert t["LEFTF.angularity"] == pytest.approx(W * tan(0.02), abs=1e-9)
    assert t["BACKF.angularity"] == pytest.approx(H * tan(0.03), abs=1e-9)


def test_a_side_line_as_datum():
    # A line on the front face is datum B through the plane square to A that holds it:
    # the left plane turned sigma reads W tan(sigma) again, its taper 0.
    def edit(d):
        _faces(left={"squareness": 0.02, "taper": 0.04})(d)
        d["inspect"][1] = {"name": "FRONT", "kind": "line", "surface": "block.front",
                           "depth": 0.75, "points": 8, "straightness": 0.002}
        d["inspect"][2]["perpendicularity"]["datum"] = "FRONT"
        del d["inspect"][3]["parallelism"]
        del d["inspect"][3]["profile"]
    t = _truth(_design(edit))
    assert t["LEFTF.perpendicularity"] == pytest.approx(W * tan(0.02), abs=1e-9)


def _turning_width(points, e1, e2):
    """The narrowest width of `points` along cos(phi) e1 + sin(phi) e2, phi near 0.

    An independent check of a zone free to turn: a fine scan of phi, then a
    golden-section search on the bracket (the width is convex in phi there).
    """
    def width(phi):
        d = points @ (np.cos(phi) * e1 + np.sin(phi) * e2)
        return d.max() - d.min()
    grid = np.linspace(-0.05, 0.05, 20001)
    k = int(np.argmin([width(p) for p in grid]))
    lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, grid.size - 1)]
    g = (np.sqrt(5) - 1) / 2
    for _ in range(200):
        a, b = hi - g * (hi - lo), lo + g * (hi - lo)
        lo, hi = (lo, b) if width(a) < width(b) else (a, hi)
    return width(0.5 * (lo + hi))


def _noise_free(**faces):
    """The plan and the measured values of one noise-free part with the given faces."""
    def edit(d):
        _faces(**faces)(d)
        d["probe"]["noise"] = 0.0
        d["probe"]["manual_scatter"] = 0.0
    design = _design(edit)
    plan = plan_inspection(design, runs=2)
    part = draw_part(design, np.random.default_rng(0), defect=False, mean=True)
    return plan, MeasurementSession(design, plan.program).measure(part.data, 0).values


def test_the_program_measures_a_tapered_front_noise_free():
    # No probe noise, no operator scatter: the hits lie on the known face planes, so
    # each measured value is the zone of the hits on that plane.
    plan, values = _noise_free(front={"taper": 0.03})
    assert "FRONTF = GEOMETRIC/PLANE;" in plan.program
    front = plan.feature("FRONTF")
    hits = np.asarray(front.points)
    assert 0.2 <= -hits[:, 2].max() < -hits[:, 2].min() <= 1.3  # inside the band
    assert np.allclose(np.asarray(front.approaches), [0.0, 1.0, 0.0])  # from outside
    # The front, y = z tan(0.03 deg) (z = -depth), to A: the zone turns about z, and
    # over 10 scattered hits the narrowest turned zone is below the depth span times
    # tan(tau), which the full face gives. (The operator's two front hits at two depths
    # turn the program's frame about z; a zone free to turn about z does not see it.)
    q = hits.copy()
    q[:, 1] = q[:, 2] * tan(0.03)
    expected = _turning_width(q, np.array([0.0, 1.0, 0.0]), np.array([1.0, 0.0, 0.0]))
    assert values["FRONTF.perpendicularity"] == pytest.approx(expected, abs=1e-9)
    assert expected < np.ptp(hits[:, 2]) * tan(0.03)
    # The square left face to the tapered front: a zone along x holds it exactly.
    assert values["LEFTF.perpendicularity"] == pytest.approx(0.0, abs=1e-9)
    for name in ("TOPF", "FRONTF", "LEFTF", "BACKF"):
        assert values[f"{name}.flatness"] == pytest.approx(0.0, abs=1e-9)


def test_the_program_measures_turned_sides_noise_free():
    plan, values = _noise_free(left={"squareness": 0.02}, back={"squareness": 0.03})
    # The back plane y = W + x tan(0.03 deg), to the square front: a fixed zone along
    # y, so its width is the hits' x range times tan(0.03 deg).
    back = np.asarray(plan.feature("BACKF").points)[:, 0]
    assert values["BACKF.parallelism"] == pytest.approx(np.ptp(back) * tan(0.03),
                                                        abs=1e-9)
    # The left, x = y tan(0.02 deg), to the square front: the zone turns about y.
    q = np.asarray(plan.feature("LEFTF").points).copy()
    q[:, 0] = q[:, 1] * tan(0.02)
    expected = _turning_width(q, np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0]))
    assert values["LEFTF.perpendicularity"] == pytest.approx(expected, abs=1e-9)
    assert values["FRONTF.perpendicularity"] == pytest.approx(0.0, abs=1e-9)
    # The back's profile in TOPF|FRONTF|LEFTF: each hit's deviation from the design
    # plane y = W is (x - L/2) tan(0.03 deg) at the part's x of the hit. The program's
    # origin is where its front and left lines cross, W/2 tan(0.02 deg) along x from
    # the corner on the turned left face, so the hits land that far along x. Probe
    # compensation along the approach, not the face's normal, leaves every point
    # r (1/cos(0.03 deg) - 1) outside the face: the cosine error, 1.7e-8 in the value.
    x = back + W / 2 * tan(0.02)
    cosine = 0.0625 * (1 / np.cos(np.radians(0.03)) - 1)
    assert values["BACKF.profile"] == pytest.approx(
        2 * (np.abs(x - L / 2).max() * tan(0.03) + cosine), abs=1e-9)


@pytest.mark.parametrize("faces, value", [
    # The back plane's deviation from its design place y = W, in the frame of the top,
    # the front and the left: moved out by d, 2d; turned sigma about the vertical
    # through its centre, (x - L/2) tan(sigma), so 2 (L/2) tan(sigma); turned tau about
    # its top edge, depth tan(tau), so 2 H tan(tau).
    ({"back": {"offset": 0.003}}, 2 * 0.003),
    ({"back": {"squareness": 0.03}}, L * tan(0.03)),
    ({"back": {"taper": 0.02}}, 2 * H * tan(0.02)),
    # The front (B) moved out by 0.002 moves the frame: the back is then 0.002 too far.
    ({"front": {"offset": 0.002}}, 2 * 0.002),
    # C only fixes the translation along x, along which a plane does not change.
    ({"left": {"offset": 0.002, "squareness": 0.05}}, 0.0),
])
def test_profile_of_the_back_face_in_its_frame(faces, value):
    assert _truth(_design(_faces(**faces)))["BACKF.profile"] == pytest.approx(value,
                                                                              abs=1e-9)


def test_profile_to_the_nominal_top_and_a_side_line():
    # Without TOPF in datums, A is the nominal top (as a line's profile has it). B is
    # held square to A, so on a front tapered 0.04 deg it touches the front's bottom
    # edge, H tan(0.04 deg) out: the back, 0.003 out itself, is that much further.
    def edit(d):
        _faces(back={"offset": 0.003}, front={"taper": 0.04})(d)
        d["inspect"][3]["profile"]["datums"] = ["FRONTF"]
    assert _truth(_design(edit))["BACKF.profile"] == pytest.approx(
        2 * (0.003 + H * tan(0.04)), abs=1e-9)

    # B a line on the front (one depth, so its face takes no taper).
    def line(d):
        edit(d)
        d["process"]["surfaces"]["block.front"] = {"offset": 0.001}
        d["inspect"][1] = {"name": "FRONT", "kind": "line", "surface": "block.front",
                           "depth": 0.75, "points": 8, "straightness": 0.002}
        d["inspect"][2]["perpendicularity"]["datum"] = "FRONT"
        del d["inspect"][3]["parallelism"]
        d["inspect"][3]["profile"]["datums"] = ["FRONT", "LEFTF"]
    # The back 0.003 out, the front line's face 0.001 out: 2 (0.003 + 0.001).
    assert _truth(_design(line))["BACKF.profile"] == pytest.approx(0.008, abs=1e-9)


@functools.cache
def _plan():
    return plan_inspection(_design(), runs=20)


def test_plan_gives_each_callout_its_uncertainty():
    plan = _plan()
    for name, upper in (("FRONTF.perpendicularity", 0.003),
                        ("LEFTF.perpendicularity", 0.004), ("BACKF.parallelism", 0.006),
                        ("BACKF.profile", 0.012)):
        c = plan.characteristic(name)
        assert c.upper == pytest.approx(upper)
        assert 0 < c.expanded_uncertainty < upper / 2
        assert c.acceptance_high == pytest.approx(c.upper - c.expanded_uncertainty)


def test_lot_decides_the_plane_callouts():
    plan = _plan()
    lot = inspect_lot(plan, lot_size=6, seed=5)
    inspected = [p for p in lot.parts if p.inspected]
    assert inspected
    for p in inspected:
        for name in ("FRONTF.perpendicularity", "LEFTF.perpendicularity",
                     "BACKF.parallelism", "BACKF.profile"):
            c = plan.characteristic(name)
            assert abs(p.values[name] - p.truth[name]) < 3 * c.expanded_uncertainty
            if p.values[name] > c.acceptance_high:
                assert not p.accepted
    # The left face 0.1 degree out of square to a square front on every part:
    # W tan(0.1 deg) = 0.0052 is beyond 0.004 by more than U, so every inspected part
    # is rejected for it.
    def edit(d):
        d["process"]["surfaces"]["block.left"]["squareness"] = 0.1
        d["process"]["surfaces"]["block.front"]["squareness"] = 0.0
        d["process"]["surfaces"]["block.left"]["taper"] = 0.0
    bad = plan_inspection(_design(edit), runs=20)
    lot = inspect_lot(bad, lot_size=5, seed=2)
    inspected = [p for p in lot.parts if p.inspected]
    assert inspected
    for p in inspected:
        assert p.truth["LEFTF.perpendicularity"] == pytest.approx(W * tan(0.1), abs=1e-9)
        assert not p.accepted and "LEFTF.perpendicularity" in p.failed
    assert lot.decision == "reject"


def _front_defect(d):
    # A pit 0.3 across and 0.01 deep on 5 % of the parts, on the front face; its
    # number of points is planned (detection probability 0.95, the design's).
    _faces()(d)
    d["process"]["defect_rate"] = 0.05
    d["process"]["defects"] = [{"inspect": "FRONTF", "width": 0.3, "depth": 0.01}]
    del d["inspect"][1]["points"]
    del d["inspect"][1]["band"]  # the default: the face less its margins


def test_a_side_plane_s_points_are_planned_for_its_defect():
    design = _design(_front_defect)
    plan = plan_inspection(design, runs=4)
    front = plan.feature("FRONTF")
    assert front.detection_probability >= 0.95
    assert front.n_points > 10
    hits = np.asarray(front.points)
    margin = design.feature("FRONTF").margin
    assert margin <= -hits[:, 2].max() and -hits[:, 2].min() <= H - margin
    # The true face of a part with the pit: a perfect plane with a flat pit, whose
    # minimum zone is the pit's depth; elsewhere on the part nothing changes.
    part = draw_part(design, np.random.default_rng(3), defect=True, mean=True)
    assert part.defect == "FRONTF"
    assert part.truth["FRONTF.flatness"] == pytest.approx(0.01, abs=1e-9)
    assert part.truth["FRONTF.perpendicularity"] == pytest.approx(0.01, abs=1e-9)
    assert part.truth["LEFTF.perpendicularity"] == pytest.approx(0.0, abs=1e-9)


def _set(index, key, value):
    def edit(d):
        d["inspect"][index][key] = value
    return edit


def _bore(d):
    d["features"].append({"name": "hole", "type": "bore", "center": [2.0, 1.5],
                          "radius": 0.5, "depth": 1.5, "through": True})
    d["inspect"].append({"name": "HOLE", "kind": "circle", "surface": "hole",
                         "points": 8, "roundness": 0.002})


def _circle_datum(d):
    _bore(d)
    d["inspect"][2]["perpendicularity"]["datum"] = "HOLE"


def _no_datum(d):
    del d["inspect"][2]["perpendicularity"]["datum"]


def _line_on_left(d):
    d["inspect"].append({"name": "LEFT", "kind": "line", "surface": "block.left",
                         "points": 6, "straightness": 0.002})


def _top_callout(d):
    d["inspect"][0]["perpendicularity"] = {"tolerance": 0.01, "datum": "FRONTF"}


def _taper_on_a_line(d):
    d["inspect"][2] = {"name": "LEFT", "kind": "line", "surface": "block.left",
                       "points": 6, "straightness": 0.002}
    d["inspect"][3]["profile"]["datums"] = ["FRONTF"]


def _profile(datums):
    def edit(d):
        if datums is None:
            d["inspect"][3]["profile"] = {"tolerance": 0.01}
        else:
            d["inspect"][3]["profile"]["datums"] = datums
    return edit


def _profile_to_a_circle(d):
    _bore(d)
    d["inspect"][3]["profile"]["datums"] = ["TOPF", "HOLE"]


@pytest.mark.parametrize("edit, message", [
    (_profile(None), "inspect[3].profile: a profile without datums is the plane's form "
                     "alone: give flatness"),
    (_profile(["LEFTF"]), "inspect[3].profile.datums: must name a plane or line on the "
                          "face opposite the back face first (B), got LEFTF on the left "
                          "face: without it the face's location is free."),
    (_profile(["TOPF"]), "inspect[3].profile.datums: names the top plane 'TOPF' alone"),
    (_profile(["FRONTF", "TOPF"]), "inspect[3].profile.datums: names the top plane "
                                   "'TOPF' after FRONTF: the top is datum A, named first."),
    (_profile(["BACKF", "LEFTF"]), "inspect[3].profile.datums: names the toleranced plane "
                                   "'BACKF' itself"),
    (_profile(["FRONTF", "FRONTF"]), "inspect[3].profile.datums: names FRONTF and FRONTF, "
                                     "both on the opposite face"),
    (_profile_to_a_circle, "inspect[3].profile.datums: names 'HOLE', which is a circle"),
    (_profile("FRONTF"), "inspect[3].profile.datums: must name one to three inspected "
                         "features"),

    (_set(3, "perpendicularity", {"tolerance": 0.004, "datum": "FRONTF"}),
     "inspect[3].perpendicularity.datum: names 'FRONTF' on the front face, which is "
     "parallel to the back face: the callout is parallelism."),
    (_set(3, "parallelism", {"tolerance": 0.004, "datum": "LEFTF"}),
     "inspect[3].parallelism.datum: names 'LEFTF' on the left face, which is "
     "perpendicular to the back face: the callout is perpendicularity."),
    (_set(1, "perpendicularity", {"tolerance": 0.004, "datum": "FRONTF"}),
     "inspect[1].perpendicularity.datum: names the toleranced plane 'FRONTF' itself"),
    (_circle_datum, "inspect[2].perpendicularity.datum: names 'HOLE', which is a circle; "
                    "the datum is the inspected top plane (A) or a plane or line on another "
                    "side face (the planes and lines: TOPF, FRONTF, LEFTF, BACKF)."),
    (_set(2, "perpendicularity", {"tolerance": 0.004, "datum": "A"}),
     "inspect[2].perpendicularity.datum: names 'A', which is not inspected"),
    (_no_datum, "inspect[2].perpendicularity.datum"),
    (_set(2, "angularity", {"tolerance": 0.004, "datum": "FRONTF", "angle": 30.0}),
     "inspect[2].angularity.angle: must be the design's angle between the left face and "
     "the front face (90 degrees), got 30."),
    (_set(1, "parallelism", {"tolerance": 0.004, "datum": "TOPF"}),
     "inspect[1].parallelism.datum: names 'TOPF' on the top, which is perpendicular"),
    (_top_callout, "inspect[0].perpendicularity: perpendicularity is for planes on the "
                   "block's side faces; the top is datum A's face."),
    (_set(1, "band", [0.1, 1.3]), "inspect[1].band: must be depths with margin"),
    (_set(1, "band", [1.0, 0.5]), "inspect[1].band: must be depths with margin"),
    (_set(1, "band", 0.5), "inspect[1].band: must be [from, to]"),
    (_set(1, "surface", "block.bottom"), "inspect[1].surface: must name a face of the "
                                         "block for a plane"),
    (_taper_on_a_line, "process.surfaces.block.left.taper: turns a side face"),
])
def test_bad_plane_keys(edit, message):
    with pytest.raises(ConfigError, match=re.escape(message)):
        _design(edit)


def test_line_and_plane_on_one_face_is_refused():
    with pytest.raises(ConfigError, match="already inspected by 'LEFTF'"):
        _design(_line_on_left)
