"""A bore or boss whose axis is tilted (``tilt = [about x, about y]``, degrees)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import gmpc
import gmpc.simulator as sim
from gmpc.errors import ConfigError

from ._helpers import probe_circle, run_file

PLACEMENT = {"origin": [40.0, -25.0, 10.0], "rotation": 23.0}


def _axis(ax_deg, ay_deg):
    """The tilted axis: +z turned about x by ax, then about y by ay (right-handed)."""
    ax, ay = math.radians(ax_deg), math.radians(ay_deg)
    w = np.array([0.0, -math.sin(ax), math.cos(ax)])
    return np.array([math.cos(ay) * w[0] + math.sin(ay) * w[2], w[1],
                     -math.sin(ay) * w[0] + math.cos(ay) * w[2]])


@pytest.mark.parametrize(("inner", "tilt"), [(True, (0.4, -0.7)), (False, (-1.1, 0.3)),
                                             (True, (0.0, 2.0))])
def test_hits_lie_on_the_tilted_cylinder(inner, tilt):
    centre, top, radius = np.array([12.0, -7.0]), 0.0 if inner else 30.0, 15.0
    feat = ({"name": "b", "type": "bore", "center": centre.tolist(), "radius": radius,
             "depth": 30.0, "through": True, "tilt": list(tilt)} if inner else
            {"name": "b", "type": "boss", "center": centre.tolist(), "radius": radius,
             "height": 30.0, "tilt": list(tilt)})
    setup = sim.setup_from_dict(run_file(feat, placement=PLACEMENT))
    part = setup.part
    q = part.to_machine([centre[0], centre[1], top])
    w = part.dir_to_machine(_axis(*tilt))
    pts = []
    for depth in (8.0, 20.0):
        # A horizontal section of the tilted axis: its centre moves off (x, y).
        c = np.array([centre[0], centre[1], top]) - depth / _axis(*tilt)[2] * _axis(*tilt)
        hits = probe_circle(setup, c[:2], radius, 9, z=top - depth, inner=inner)
        for h in hits:
            assert h.feature == "b.wall"
            # The ball touches the tilted wall where its normal is square to the axis.
            # (The hit itself is compensated along the horizontal approach, off the
            # wall by the probe's cosine error.)
            contact = h.centre - 1.0 * h.normal
            rel = contact - q
            assert abs(np.linalg.norm(rel - (rel @ w) * w) - radius) <= 1e-10
            assert abs(float(h.normal @ w)) <= 1e-12
            pts.append(contact)
    fit = gmpc.fit_cylinder(np.array(pts))
    assert abs(fit.radius - radius) <= 1e-9
    assert abs(abs(float(np.asarray(fit.axis) @ w)) - 1.0) <= 1e-12


def test_no_tilt_keeps_the_upright_axis_exactly():
    bore = {"name": "b", "type": "bore", "center": [3.0, 4.0], "radius": 5.0, "depth": 9.0}
    a = sim.setup_from_dict(run_file(bore, placement=PLACEMENT))
    b = sim.setup_from_dict(run_file({**bore, "tilt": [0.0, 0.0]}, placement=PLACEMENT))
    ha = probe_circle(a, (3.0, 4.0), 5.0, 5, z=-4.0, inner=True)
    hb = probe_circle(b, (3.0, 4.0), 5.0, 5, z=-4.0, inner=True)
    assert all(np.array_equal(x.point, y.point) for x, y in zip(ha, hb, strict=True))


def test_a_tilted_blind_bore_has_a_floor_square_to_its_axis():
    bore = {"name": "b", "type": "bore", "center": [0.0, 0.0], "radius": 10.0,
            "depth": 20.0, "tilt": [0.0, 3.0]}
    setup = sim.setup_from_dict(run_file(bore))
    w = _axis(0.0, 3.0)
    floor = -20.0 * w
    hit = setup.machine.probe(setup.part.to_machine(floor + np.array([0.0, 2.0, 0.0])),
                              setup.part.dir_to_machine([0.0, 0.0, -1.0]), 5.0)
    assert hit.feature == "b.floor"
    assert abs(float((hit.centre - 1.0 * hit.normal - floor) @ w)) <= 1e-12
    np.testing.assert_allclose(hit.normal, w, atol=1e-12)


def test_tilt_out_of_range_is_refused():
    bore = {"name": "b", "type": "bore", "center": [0.0, 0.0], "radius": 10.0,
            "depth": 20.0, "tilt": [0.0, 25.0]}
    with pytest.raises(ConfigError, match="tilt"):
        sim.setup_from_dict(run_file(bore))
