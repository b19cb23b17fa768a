"""Probe, machine and form-error models, each against an answer known by construction."""

from __future__ import annotations

import math

import numpy as np
import pytest

import gmpc
import gmpc.simulator as sim

from ._helpers import probe_circle, run_file

BLOCK = {"name": "blk", "type": "block", "length": 100.0, "width": 60.0, "height": 20.0}


def _probe_x_faces(m, *, y=30.0, z=-10.0):
    """Probe the left (x = 0) and right (x = 100) faces; return the two points."""
    left = m.probe([0.0, y, z], [1, 0, 0], 1.0).point
    right = m.probe([100.0, y, z], [-1, 0, 0], 1.0).point
    return left, right


# -- probe -------------------------------------------------------------------------

def test_pretravel_is_absorbed_by_the_effective_radius_for_horizontal_hits():
    # pre-travel p moves the trigger p further along the approach; the default
    # effective radius r - p then makes horizontal hits exact, and vertical hits
    # come out (p_z - p) too deep.
    probe = {"pretravel": 0.004, "pretravel_z": 0.010}
    m = sim.setup_from_dict(run_file(BLOCK, radius=1.5, probe=probe)).machine
    assert m.select_tool("1").radius == pytest.approx(1.5 - 0.004, rel=1e-15)
    left, right = _probe_x_faces(m)
    np.testing.assert_allclose([left[0], right[0]], [0.0, 100.0], atol=1e-13)
    top = m.probe([50.0, 30.0, 0.0], [0, 0, -1], 1.0).point
    np.testing.assert_allclose(top[2], -(0.010 - 0.004), atol=1e-14)


def test_lobing_follows_the_cosine_of_the_azimuth():
    # Tri-lobe pre-travel amp*cos(3 theta + phase): a bore probed radially at
    # angle theta reads its radius too large by that amount (mean absorbed in r_eff).
    amp, phase = 0.0008, math.radians(25.0)
    probe = {"pretravel": 0.002, "lobing": {"order": 3, "amplitude": amp, "phase": 25.0}}
    bore = {"name": "b", "type": "bore", "center": [0, 0], "radius": 20.0, "depth": 10.0}
    setup = sim.setup_from_dict(run_file(bore, radius=1.0, probe=probe))
    hits = probe_circle(setup, (0, 0), 20.0, 24, z=-5.0, inner=True)
    theta = np.arange(24) * 2 * math.pi / 24
    radii = np.array([math.hypot(*h.point[:2]) for h in hits])
    np.testing.assert_allclose(radii - 20.0, amp * np.cos(3 * theta + phase), atol=1e-13)


# -- thermal ------------------------------------------------------------------------

def test_part_expansion_scales_lengths_about_the_part_origin():
    thermal = {"part_temperature": 26.0, "part_expansion": 11.5e-6}
    m = sim.setup_from_dict(run_file(BLOCK, thermal=thermal)).machine
    left, right = _probe_x_faces(m, y=30.0 * (1 + 6 * 11.5e-6), z=-10.0)
    k = 1.0 + 11.5e-6 * 6.0
    np.testing.assert_allclose(right[0] - left[0], 100.0 * k, rtol=1e-14)


def _scaled_faces(m, k, r=1.0):
    # Ball centres (x = -r and 100 + r) are read short by the factor k; the tip
    # radius is then added back unscaled.
    left, right = _probe_x_faces(m)
    np.testing.assert_allclose(left[0], -r / k + r, atol=1e-13)
    np.testing.assert_allclose(right[0], (100.0 + r) / k - r, atol=1e-12)


def test_scale_expansion_shortens_readings():
    # A scale at 23 degC with alpha 8e-6 is longer, so it reads lengths short by k.
    thermal = {"scale_temperature": 23.0, "scale_expansion": 8e-6}
    m = sim.setup_from_dict(run_file(BLOCK, thermal=thermal)).machine
    _scaled_faces(m, 1 + 3 * 8e-6)


# -- 21-parameter model ------------------------------------------------------------

def _with_errors(errors, stylus=(0.0, 0.0, 0.0), **extra):
    return sim.setup_from_dict(run_file(
        BLOCK, probe={"stylus": list(stylus)}, machine={"errors": errors}, **extra)).machine


def test_positioning_error_scales_x_readings():
    # EXX(x) = c1 x: the ball is at x (1 + c1) when the scale reads x.
    _scaled_faces(_with_errors({"EXX": [0.0, 5e-6]}), 1 + 5e-6)


def test_pitch_gives_an_abbe_error_through_the_stylus_and_ram():
    # EBX = beta (rotation of the X carriage about Y) turns the ram and stylus below
    # it: with the reported ball centre at height w, the ball is really w sin(beta)
    # further along +x, so a face at x = X is reported at X - w sin(beta).
    beta = 2e-5
    m = _with_errors({"EBX": [beta]}, stylus=(0.0, 0.0, -150.0))
    for z in (-5.0, -15.0):
        left, right = _probe_x_faces(m, z=z)
        w = left[2]
        np.testing.assert_allclose(left[0], -w * math.sin(beta), atol=1e-12)
        np.testing.assert_allclose(right[0], 100.0 - w * math.sin(beta), atol=1e-12)


def test_squareness_tilts_a_line_along_y():
    # squareness_xy = g: the Y axis leans towards +X, so moving y by dy moves the ball
    # dy sin(g) along x; the left face x = 0 is reported at x = -y sin(g).
    g = 3e-5
    m = _with_errors({"squareness_xy": g})
    for y in (10.0, 50.0):
        p = m.probe([0.0, y, -10.0], [1, 0, 0], 1.0).point
        np.testing.assert_allclose(p[0], -p[1] * math.sin(g), atol=1e-12)


def test_error_map_inverse():
    m = _with_errors({"EXX": [1e-3, 2e-6, -1e-9], "EYZ": [0, 3e-6], "ECY": [0, 1e-7],
                      "EAZ": [2e-6], "squareness_yz": 1e-5}, stylus=(5.0, -3.0, -120.0))
    rng = np.random.default_rng(7)
    for q in rng.uniform(-400, 400, (20, 3)):
        np.testing.assert_allclose(m.errors.reported(m.errors.actual(q)), q, atol=1e-12)


# -- form errors --------------------------------------------------------------------

def test_bore_lobes_and_taper():
    # r(theta) = R + a2 cos(2 theta + p2) + a5 cos(5 theta + p5) at every depth, minus
    # h tan(taper) below the top. Radial hits on a tapered wall come out
    # r (1/cos(taper) - 1) small (the ball touches the cone above the hit point).
    R, r, taper = 25.0, 1.0, math.radians(2.0)
    bore = {"name": "b", "type": "bore", "center": [0, 0], "radius": R, "depth": 30.0,
            "taper": 2.0, "lobes": [{"order": 2, "amplitude": 0.01, "phase": 30.0},
                                    {"order": 5, "amplitude": -0.002, "phase": 0.0}]}
    setup = sim.setup_from_dict(run_file(bore, radius=r, probe={"compensation": "normal"}))
    hits = probe_circle(setup, (0, 0), R, 36, z=-12.0, inner=True)
    theta = np.arange(36) * 2 * math.pi / 36
    lobes = 0.01 * np.cos(2 * theta + math.radians(30)) - 0.002 * np.cos(5 * theta)
    # Normal compensation puts each point on the (lobed) cone at its own height.
    for h, dev in zip(hits, lobes, strict=True):
        rho, z = math.hypot(*h.point[:2]), h.point[2]
        np.testing.assert_allclose(rho, R + z * math.tan(taper) + dev / math.cos(taper),
                                   atol=1e-11)
    nominal = sim.setup_from_dict(run_file({**bore, "lobes": []}, radius=r))
    hits = probe_circle(nominal, (0, 0), R, 12, z=-12.0, inner=True)
    radii = [math.hypot(*h.point[:2]) for h in hits]
    centre_h = hits[0].centre[2]
    expect = R + centre_h * math.tan(taper) - r * (1 / math.cos(taper) - 1)
    np.testing.assert_allclose(radii, expect, rtol=1e-13)


@pytest.mark.parametrize("profile,frac", [("flat", 1.0), ("triangle", 0.5),
                                          ("cosine", 0.5)])
def test_defect_profiles_on_a_boss(profile, frac):
    # A 20 degree defect of depth 0.05 centred at 90 degrees: at its centre the full
    # depth, a quarter cone angle away (x = 0.5) the profile value, outside nothing.
    boss = {"name": "c", "type": "boss", "center": [0, 0], "radius": 40.0, "height": 10.0,
            "defects": [{"angle": 20.0, "depth": 0.05, "at": 90.0, "profile": profile}]}
    setup = sim.setup_from_dict(run_file(boss, radius=1.0))
    m = setup.machine
    for deg, expect in [(90.0, 0.05), (95.0, 0.05 * frac), (101.0, 0.0), (0.0, 0.0)]:
        e = np.array([math.cos(math.radians(deg)), math.sin(math.radians(deg)), 0.0])
        p = m.probe(40.0 * e + [0, 0, 5.0], -e, 1.0).point
        np.testing.assert_allclose(40.0 - math.hypot(*p[:2]), expect, atol=1e-12)


def test_face_lobes_and_defect_on_a_block_top():
    # Top face: h(x) = a cos(2 pi k x / L) along the length, and a 10 mm wide flat
    # dent of 0.02 at (u, v) = (70, 30).
    blk = {**BLOCK, "faces": {"top": {
        "lobes": [{"order": 3, "amplitude": 0.004}],
        "defects": [{"width": 10.0, "depth": 0.02, "at": [70.0, 30.0], "profile": "flat"}]}}}
    m = sim.setup_from_dict(run_file(blk)).machine
    for x in (10.0, 25.0, 40.0):
        z = m.probe([x, 10.0, 0.0], [0, 0, -1], 1.0).point[2]
        np.testing.assert_allclose(z, 0.004 * math.cos(2 * math.pi * 3 * x / 100.0),
                                   atol=1e-12)
    z = m.probe([72.0, 31.0, 0.0], [0, 0, -1], 1.0).point[2]
    np.testing.assert_allclose(z, 0.004 * math.cos(2 * math.pi * 3 * 72 / 100) - 0.02,
                               atol=1e-12)


def test_sphere_defect_is_a_cone_about_its_direction():
    s = {"name": "s", "type": "sphere", "center": [0, 0, 0], "radius": 10.0,
         "defects": [{"angle": 30.0, "depth": 0.01, "at": [0.0, 45.0], "profile": "flat"}]}
    m = sim.setup_from_dict(run_file(s, radius=1.0)).machine

    def radius_at(az, el):
        e = np.array([math.cos(math.radians(el)) * math.cos(math.radians(az)),
                      math.cos(math.radians(el)) * math.sin(math.radians(az)),
                      math.sin(math.radians(el))])
        return np.linalg.norm(m.probe(10.0 * e, -e, 1.0).point)

    np.testing.assert_allclose(radius_at(0.0, 45.0 + 14.0), 10.0 - 0.01, atol=1e-12)
    np.testing.assert_allclose(radius_at(0.0, 45.0 + 16.0), 10.0, atol=1e-12)


def test_block_squareness_offset_and_taper():
    # The right face turned by -0.4 deg about the vertical through its centre and
    # moved out by 0.05; the front face tapered 1 deg (wider at the bottom).
    blk = {**BLOCK, "faces": {"right": {"squareness": -0.4, "offset": 0.05},
                              "front": {"taper": 1.0}}}
    m = sim.setup_from_dict(run_file(blk, probe={"compensation": "normal"})).machine
    pts = np.array([m.probe([100.0, y, -10.0], [-1, 0, 0], 1.0).point[:2]
                    for y in (10.0, 30.0, 50.0)])
    line = gmpc.fit_line(pts)
    angle = math.degrees(math.atan2(line.direction[0], line.direction[1]))
    # the normal turned clockwise: the face line leans towards +x as y grows
    np.testing.assert_allclose(angle, 0.4, atol=1e-10)
    # the ball centre on y = 30 stops at x = 100 + (r + 0.05) / cos(s); the contact
    # point is r back along the turned normal n = (cos s, sin s)
    sq = math.radians(-0.4)
    cx = 100.0 + (1.0 + 0.05) / math.cos(sq)
    np.testing.assert_allclose(pts[1], [cx - math.cos(sq), 30.0 - math.sin(sq)], atol=1e-12)
    # the tapered front face lies on y = z tan(t); the contact is r sin(t) below the
    # ball centre, so at depth d it is at y = -(d + r sin t) tan t
    tau = math.radians(1.0)
    for depth in (5.0, 15.0):
        p = m.probe([50.0, 0.0, -depth], [0, 1, 0], 1.0).point
        np.testing.assert_allclose(p[1:], [-(depth + math.sin(tau)) * math.tan(tau),
                                           -depth - math.sin(tau)], atol=1e-12)


# -- mesh --------------------------------------------------------------------------

def test_mesh_box_touches_like_the_block(tmp_path):
    # The same box as an STL mesh and as a block: every ray, including ones that end
    # on edges and corners, touches both at the same ball centre.
    import trimesh

    box = trimesh.creation.box(extents=[100.0, 60.0, 20.0])
    box.apply_translation([50.0, 30.0, -10.0])
    path = tmp_path / "box.stl"
    box.export(path)
    mesh = {"name": "m", "type": "mesh", "file": str(path)}
    mesh_m = sim.setup_from_dict(run_file(mesh, radius=2.0),
                                 path=tmp_path / "run.toml").machine
    block_m = sim.setup_from_dict(run_file(BLOCK, radius=2.0)).machine
    rng = np.random.default_rng(3)
    compared = 0
    for _ in range(60):
        target = rng.uniform([-3, -3, -23], [103, 63, 3])
        d = rng.normal(size=3)
        d /= np.linalg.norm(d)
        start = target - 150.0 * d  # outside the box: its diagonal is 118
        outcome = []
        for m in (mesh_m, block_m):
            try:
                outcome.append(m.probe(start + 5.0 * d, d, 160.0).centre)
            except gmpc.errors.SurfaceNotFoundError:
                outcome.append(None)
        if outcome[0] is None or outcome[1] is None:
            assert outcome[0] is None and outcome[1] is None
            continue
        compared += 1
        np.testing.assert_allclose(outcome[0], outcome[1], atol=1e-9)
    assert compared > 20


def test_mesh_files_are_confined_to_the_run_files_folder(tmp_path):
    # issue 15, section 7b: absolute paths and '..' reached any file, and the two
    # messages ("does not exist", "could not be read") told whether a file was there
    import trimesh

    part = tmp_path / "part"
    part.mkdir()
    outside = tmp_path / "box.stl"
    trimesh.creation.box(extents=[10.0, 10.0, 10.0]).export(outside)
    messages = set()
    for file in (str(outside), "../box.stl", str(tmp_path / "missing.stl"), "/etc/passwd",
                 "../missing.stl"):
        mesh = {"name": "m", "type": "mesh", "file": file}
        with pytest.raises(gmpc.InvalidInputError) as info:
            sim.setup_from_dict(run_file(mesh, radius=1.0), path=part / "run.toml")
        messages.add(str(info.value).replace(repr(file), "FILE"))
    assert len(messages) == 1  # the same words whether or not a file is there
    assert "must name a mesh file in the run file's folder" in messages.pop()
    (part / "link.stl").symlink_to(outside)  # a link out of the folder is outside too
    with pytest.raises(gmpc.InvalidInputError, match="must name a mesh file in the run file"):
        sim.setup_from_dict(run_file({"name": "m", "type": "mesh", "file": "link.stl"},
                                     radius=1.0), path=part / "run.toml")
    # a folder the caller allows
    setup = sim.setup_from_dict(run_file({"name": "m", "type": "mesh", "file": "../box.stl"},
                                         radius=1.0), path=part / "run.toml",
                                mesh_dirs=[tmp_path])
    assert setup.part.features[0].name == "m"
