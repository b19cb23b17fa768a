"""Exact probing: with perfect geometry and no noise, hits lie on the nominal surface.

Reference values are constructions with a known answer: points on a plane, circle or
sphere; the ball-centre geometry of a touch; the cosine error of compensating along
an oblique approach vector.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import gmpc
import gmpc.simulator as sim
from gmpc.errors import MachineError, SurfaceNotFoundError
from gmpc.machine import Machine

from ._helpers import circle_targets, probe_circle, run_file

placements = st.fixed_dictionaries({
    "origin": st.lists(st.floats(-500, 500), min_size=3, max_size=3),
    "rotation": st.floats(-180, 180),
    "tilt": st.lists(st.floats(-30, 30), min_size=2, max_size=2),
})

BLOCK = {"name": "blk", "type": "block", "length": 120.0, "width": 80.0, "height": 30.0,
         "origin": [5.0, -3.0, 0.0], "rotation": 17.0}


def test_simulated_cmm_implements_the_machine_protocol():
    setup = sim.setup_from_dict(run_file(BLOCK))
    assert isinstance(setup.machine, Machine)
    assert setup.machine.units == "mm"


@given(placement=placements, radius=st.floats(5.0, 200.0), n=st.integers(3, 24),
       phase=st.floats(0.0, 2 * math.pi), probe_r=st.floats(0.25, 4.0))
def test_bore_fit_returns_nominal_radius_for_any_placement(placement, radius, n, phase,
                                                           probe_r):
    bore = {"name": "b", "type": "bore", "center": [12.0, -7.0], "radius": radius,
            "depth": 20.0}
    setup = sim.setup_from_dict(run_file(bore, radius=probe_r, placement=placement))
    hits = probe_circle(setup, (12.0, -7.0), radius, n, z=-10.0, inner=True, phase=phase)
    fit = gmpc.fit_circle(np.array([h.point for h in hits]))
    assert abs(fit.radius - radius) <= 1e-10
    centre = setup.part.to_machine([12.0, -7.0, -10.0])
    np.testing.assert_allclose(fit.center, centre, atol=1e-9)


@given(placement=placements)
def test_block_faces_probed_on_the_nominal_surface(placement):
    setup = sim.setup_from_dict(run_file(BLOCK, placement=placement))
    m, part, blk = setup.machine, setup.part, setup.part.feature("blk")
    for face, (_p, n) in blk.planes.items():
        # aim at the face centre, travelling against the outward normal
        centre_local = {"top": [60, 40, 0], "bottom": [60, 40, -30], "front": [60, 0, -15],
                        "back": [60, 80, -15], "left": [0, 40, -15],
                        "right": [120, 40, -15]}[face]
        rot = blk._r
        nominal = part.to_machine(blk.origin + rot @ np.array(centre_local, float))
        approach = part.dir_to_machine(-(rot @ n))
        hit = m.probe(nominal, approach, 2.0)
        assert hit.feature == f"blk.{face}"
        assert np.linalg.norm(hit.point - nominal) <= 1e-12
        np.testing.assert_allclose(hit.normal, -approach, atol=1e-14)
        np.testing.assert_allclose(np.linalg.norm(hit.centre - hit.point), 1.0, rtol=1e-13)


@given(placement=placements, el=st.floats(-80, 80), az=st.floats(-180, 180))
def test_sphere_and_boss_probed_on_the_surface(placement, el, az):
    feats = [{"name": "s", "type": "sphere", "center": [100.0, 50.0, 40.0], "radius": 12.5},
             {"name": "post", "type": "boss", "center": [-80.0, 10.0], "radius": 9.0,
              "height": 25.0}]
    setup = sim.setup_from_dict(run_file(*feats, placement=placement))
    part, m = setup.part, setup.machine
    e = np.array([math.cos(math.radians(el)) * math.cos(math.radians(az)),
                  math.cos(math.radians(el)) * math.sin(math.radians(az)),
                  math.sin(math.radians(el))])
    nominal = part.to_machine(np.array([100.0, 50.0, 40.0]) + 12.5 * e)
    hit = m.probe(nominal, part.dir_to_machine(-e), 1.0)
    assert hit.feature == "s.surface"
    centre = part.to_machine([100.0, 50.0, 40.0])
    assert abs(np.linalg.norm(hit.point - centre) - 12.5) <= 1e-12
    for hit in probe_circle(setup, (-80.0, 10.0), 9.0, 7, z=12.0, inner=False):
        axis_pt = part.to_machine([-80.0, 10.0, 0.0])
        axis = part.dir_to_machine([0, 0, 1])
        rel = hit.point - axis_pt
        rho = np.linalg.norm(rel - (rel @ axis) * axis)
        assert abs(rho - 9.0) <= 1e-12


def _plane_setup(compensation, tilt=(0.0, 0.0)):
    plane = {"name": "p", "type": "plane", "point": [0.0, 0.0, 0.0], "normal": [0, 0, 1],
             "size": [100.0, 100.0]}
    return sim.setup_from_dict(run_file(plane, radius=2.0,
                                        probe={"compensation": compensation},
                                        placement={"tilt": list(tilt)}))


@pytest.mark.parametrize("alpha_deg", [0.0, 5.0, 20.0, 45.0, 60.0])
def test_cosine_error_of_compensating_along_an_oblique_approach(alpha_deg):
    # Ball radius r touching a plane with the approach at alpha to the normal: the
    # centre is r above the plane, and the compensated point c + r a lies
    # r (1 - cos alpha) above the surface and r sin alpha along the approach's
    # tangential direction from the true contact (directly below the centre).
    r, alpha = 2.0, math.radians(alpha_deg)
    approach = np.array([math.sin(alpha), 0.0, -math.cos(alpha)])
    hit = _plane_setup("approach").machine.probe([3.0, 4.0, 0.0], approach, 5.0)
    contact = hit.centre - r * hit.normal
    np.testing.assert_allclose(contact[2], 0.0, atol=1e-14)
    np.testing.assert_allclose(hit.centre[2], r, rtol=1e-14)
    np.testing.assert_allclose(hit.point[2], r * (1 - math.cos(alpha)), atol=1e-14)
    np.testing.assert_allclose(hit.point[0] - contact[0], r * math.sin(alpha), atol=1e-13)
    # compensating along the true normal removes the error
    hit = _plane_setup("normal").machine.probe([3.0, 4.0, 0.0], approach, 5.0)
    np.testing.assert_allclose(hit.point[2], 0.0, atol=1e-14)
    # no compensation reports the ball centre
    hit = _plane_setup("none").machine.probe([3.0, 4.0, 0.0], approach, 5.0)
    assert not hit.compensated
    np.testing.assert_allclose(hit.point, hit.centre, atol=0)
    np.testing.assert_allclose(hit.point[2], r, rtol=1e-14)


@pytest.mark.parametrize("inner", [True, False])
def test_compensation_inner_and_outer_circles(inner):
    # Uncompensated centres lie on a circle of R - r (bore) or R + r (boss);
    # compensated points on R. An off-axis approach parallel to the radial
    # direction at a point gives the cosine error r (1 - cos alpha) inward for both,
    # with sin(alpha) = offset / (R -+ r) from the centre circle.
    R, r = 30.0, 2.5
    kind = {"name": "c", "type": "bore" if inner else "boss", "center": [0.0, 0.0],
            "radius": R, ("depth" if inner else "height"): 10.0}
    for mode, expect in [("none", R - r if inner else R + r), ("approach", R)]:
        setup = sim.setup_from_dict(run_file(kind, radius=r, probe={"compensation": mode}))
        z = -5.0 if inner else 5.0
        hits = probe_circle(setup, (0.0, 0.0), R, 9, z=z, inner=inner)
        radii = [math.hypot(h.point[0], h.point[1]) for h in hits]
        np.testing.assert_allclose(radii, expect, rtol=1e-14)
    setup = sim.setup_from_dict(run_file(kind, radius=r))
    off = 6.0
    a = np.array([1.0, 0.0, 0.0]) if inner else np.array([-1.0, 0.0, 0.0])
    centre_circle = R - r if inner else R + r
    x_c = math.sqrt(centre_circle**2 - off**2)
    nominal = np.array([math.sqrt(R**2 - off**2), off, z])
    hit = setup.machine.probe(nominal, a, 1.0)
    np.testing.assert_allclose(hit.centre[:2], [x_c, off], rtol=1e-13)
    # The compensated point c + r a misses the surface: with alpha the angle between
    # the approach and the normal, |c + r a|^2 = R^2 -+ 2 r (R -+ r) (1 - cos alpha),
    # inside the bore's air for a bore, outside the boss for a boss (the cosine error).
    alpha = math.asin(off / centre_circle)
    sign = -1.0 if inner else 1.0
    predicted = math.sqrt(R**2 + sign * 2 * r * centre_circle * (1 - math.cos(alpha)))
    np.testing.assert_allclose(math.hypot(*hit.point[:2]), predicted, rtol=1e-14)
    assert sign * (predicted - R) > 0.01


def test_block_edge_is_a_rounded_contact():
    # Probing straight down half a ball radius outside the left face: the ball
    # touches the top-left edge, its centre sqrt(r^2 - (r/2)^2) above the top.
    blk = {"name": "blk", "type": "block", "length": 50.0, "width": 30.0, "height": 10.0}
    setup = sim.setup_from_dict(run_file(blk, radius=2.0))
    hit = setup.machine.probe([-1.0, 15.0, 0.0], [0, 0, -1], 3.0)
    assert hit.feature == "blk.edge"
    np.testing.assert_allclose(hit.centre, [-1.0, 15.0, math.sqrt(4.0 - 1.0)], atol=1e-14)
    np.testing.assert_allclose(hit.normal, [-0.5, 0.0, math.sqrt(3.0) / 2], atol=1e-14)
    # past the corner on both sides: a vertex contact at distance r from (0, 0, 0)
    hit = setup.machine.probe([-1.0, -1.0, 0.0], [0, 0, -1], 3.0)
    np.testing.assert_allclose(np.linalg.norm(hit.centre), 2.0, rtol=1e-14)


def test_search_distance_and_surface_not_found():
    plane = {"name": "p", "type": "plane", "size": [40.0, 40.0]}
    setup = sim.setup_from_dict(run_file(plane, radius=1.0))
    m = setup.machine
    # surface 0.3 below the nominal point: found with search 0.31, not with 0.29
    hit = m.probe([0.0, 0.0, 0.3], [0, 0, -1], 0.31)
    np.testing.assert_allclose(hit.point, [0.0, 0.0, 0.0], atol=1e-15)
    before = m.time
    with pytest.raises(SurfaceNotFoundError, match=r"surface not found: nothing within "
                       r"search_distance 0\.29 past the nominal point"):
        m.probe([0.0, 0.0, 0.3], [0, 0, -1], 0.29)
    assert m.time.points == before.points  # nothing recorded
    np.testing.assert_allclose(m.position(), [0.0, 0.0, 0.3 + 1.0 + 2.0])
    # off the patch: nothing to touch
    with pytest.raises(SurfaceNotFoundError):
        m.probe([30.0, 0.0, 0.0], [0, 0, -1], 5.0)


def test_holes_remove_the_top_face_and_floors_stop_the_ball():
    blk = {"name": "blk", "type": "block", "length": 60.0, "width": 60.0, "height": 20.0}
    blind = {"name": "blind", "type": "bore", "center": [15.0, 30.0], "radius": 6.0,
             "depth": 8.0}
    through = {"name": "thru", "type": "bore", "center": [45.0, 30.0], "radius": 6.0,
               "depth": 20.0, "through": True}
    m = sim.setup_from_dict(run_file(blk, blind, through)).machine
    assert m.probe([15.0, 30.0, 0.0], [0, 0, -1], 10.0).feature == "blind.floor"
    np.testing.assert_allclose(m.probe([15.0, 30.0, 0.0], [0, 0, -1], 10.0).point,
                               [15.0, 30.0, -8.0], atol=1e-14)
    with pytest.raises(SurfaceNotFoundError):
        m.probe([45.0, 30.0, 0.0], [0, 0, -1], 10.0)
    assert m.probe([30.0, 30.0, 0.0], [0, 0, -1], 1.0).feature == "blk.top"


def test_machine_errors_for_bad_commands():
    setup = sim.setup_from_dict(run_file(BLOCK, machine={"limits": {"x": [-50, 400]}}))
    m = setup.machine
    with pytest.raises(MachineError, match=r"approach must be a non-zero vector"):
        m.probe([0, 0, 0], [0, 0, 0], 1.0)
    with pytest.raises(MachineError, match=r"outside the X travel \[-50, 400\]"):
        m.move_to([500.0, 0.0, 0.0])
    with pytest.raises(MachineError, match=r"the machine has no tool 'T9'; its only tip "
                       r"is '1' \(\[probe\]\.name in the run data\)"):
        m.select_tool("T9")
    assert m.select_tool("1").radius == 1.0


def test_targets_helper_matches_part_frame():
    setup = sim.setup_from_dict(run_file(
        {"name": "b", "type": "bore", "center": [0, 0], "radius": 10.0, "depth": 5.0},
        placement={"origin": [1, 2, 3], "rotation": 30.0}))
    (p, a), = circle_targets(setup.part, (0, 0), 10.0, 1, z=-1.0, inner=True)
    np.testing.assert_allclose(setup.part.to_part(p), [10.0, 0.0, -1.0], atol=1e-13)
