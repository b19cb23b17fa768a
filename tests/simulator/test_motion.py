"""Axis speeds, accelerations and limits, and the cycle time they imply."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

import gmpc.simulator as sim
from gmpc.errors import InvalidInputError, MachineError

from ._helpers import circle_targets, run_file

BORE = {"name": "b", "type": "bore", "center": [0.0, 0.0], "radius": 25.0, "depth": 20.0}
MACHINE = {"speed": [100.0, 100.0, 50.0], "acceleration": 500.0, "probing_speed": 2.0,
           "approach_distance": 3.0, "retract_distance": 4.0, "dwell": 0.25}


def _machine(**extra):
    return sim.setup_from_dict(run_file(BORE, radius=1.0, machine={**MACHINE, **extra})).machine


def test_trapezoidal_and_triangular_profiles():
    m = _machine()
    mo = m.motion
    # 300 along x at 100 mm/s, 500 mm/s^2: accelerating takes 0.2 s and 10 mm each
    # way, so 300 mm takes 0.2 + 0.2 + 280/100 = 3.2 s.
    assert mo.move_time([0, 0, 0], [300, 0, 0]) == pytest.approx(3.2, rel=1e-15)
    # 10 mm never reaches full speed: 2 sqrt(10 / 500) s.
    assert mo.move_time([0, 0, 0], [10, 0, 0]) == pytest.approx(2 * math.sqrt(0.02), rel=1e-15)
    # diagonal (0.6, 0.8): the path may go 100/0.8 = 125 mm/s and 500/0.8 = 625 mm/s^2
    assert mo.move_time([0, 0, 0], [300, 400, 0]) == pytest.approx(500 / 125 + 125 / 625,
                                                                   rel=1e-15)
    # z is slower
    assert mo.move_time([0, 0, 0], [0, 0, -300]) == pytest.approx(300 / 50 + 50 / 500,
                                                                  rel=1e-15)


def test_probe_time_is_the_sum_of_its_moves():
    m = _machine()
    m.move_to([0.0, 0.0, -10.0])
    m.reset_clock()
    m.probe([25.0, 0.0, -10.0], [1, 0, 0], 2.0)
    t = m.time
    mo = m.motion
    # traverse 0 -> approach point (25 - 1 - 3), probe 3 mm at 2 mm/s, dwell, retract 4
    moving = mo.move_time([0, 0, -10], [21, 0, -10]) + mo.move_time([24, 0, -10], [20, 0, -10])
    assert t.moving == pytest.approx(moving, rel=1e-14)
    assert t.probing == pytest.approx(3.0 / 2.0 + 0.25, rel=1e-14)
    assert t.points == 1 and t.total == pytest.approx(moving + 1.75, rel=1e-14)
    np.testing.assert_allclose(m.position(), [20.0, 0.0, -10.0], atol=1e-13)


def test_plan_time_matches_the_simulated_run():
    m = _machine()
    targets = circle_targets(m.part, (0.0, 0.0), 25.0, 12, z=-8.0, inner=True)
    start = np.array([0.0, 0.0, 30.0])
    m.move_to(start)
    m.reset_clock()
    for p, a in targets:
        m.probe(p, a, 1.0)
    plan = m.motion.plan_time([p for p, _ in targets], [a for _, a in targets],
                              radius=m.select_tool("1").radius, start=start)
    assert plan.total == pytest.approx(m.time.total, rel=1e-13)
    assert plan.points == 12
    with pytest.raises(InvalidInputError, match="one row per nominal point"):
        m.motion.plan_time([p for p, _ in targets], [[1, 0, 0]], radius=1.0)


def test_axis_limits():
    m = _machine(limits={"x": [-30.0, 30.0], "z": [-40.0, 50.0]})
    m.move_to([29.0, 1e6, 0.0])  # y is unlimited
    with pytest.raises(MachineError, match=re.escape(
            "the target of the move [0.0, 0.0, -41.0] is outside the Z travel [-40, 50] of "
            "the machine.")):
        m.move_to([0.0, 0.0, -41.0])
    # the search would end at x = 25 - 1 - 3 + (3 + 7) = 31, past the X limit
    with pytest.raises(MachineError, match=r"the end of the search .* is outside the X "
                       r"travel \[-30, 30\]"):
        m.probe([25.0, 0.0, -10.0], [1, 0, 0], 7.0)


def test_manual_hits_take_operator_time():
    data = run_file(BORE, radius=1.0, machine={"manual_time": 4.5},
                    operator={"C": {"feature": "b"}})
    m = sim.setup_from_dict(data).machine
    m.manual_hits(3, "C")
    assert m.time.manual == pytest.approx(13.5) and m.time.manual_points == 3



@pytest.mark.parametrize("field,value", [("speed", [100.0, 0.0, 50.0]),
                                         ("acceleration", [0.0, 0.0, 0.0]),
                                         ("probing_speed", 0.0), ("dwell", -1.0),
                                         ("speed", [100.0, np.inf, 50.0])])
def test_zero_speeds_are_refused_when_the_motion_is_made(field, value):
    # issue 15, section 7: a zero speed reached move_time and raised ZeroDivisionError
    import dataclasses

    good = _machine().motion
    with pytest.raises(InvalidInputError, match=re.escape(f"{field} must be")):
        dataclasses.replace(good, **{field: np.asarray(value) if isinstance(value, list)
                                     else value})
