"""Parts from the process: the written part is the part whose truth is reported."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gmpc.inspection import design_from_dict
from gmpc.inspection._process import draw_part
from gmpc.simulator import setup_from_dict

from ._designs import BLOCK, QUICK, quick_dict


def _flat_quick():
    d = quick_dict()
    d["process"]["surfaces"] = {}  # a perfect bore but for the defect
    return design_from_dict(d, path=QUICK)


def test_a_flat_pocket_on_a_perfect_bore_has_roundness_equal_to_its_depth():
    design = _flat_quick()
    part = draw_part(design, np.random.default_rng(1), defect=True)
    assert part.defect == "BORE" and not part.conforming
    # construction: concentric circles through the pocket's floor and the wall are the
    # minimum zone (the pocket's edges alternate), so the roundness is the depth, 0.2 mm
    assert part.truth["BORE.roundness"] == pytest.approx(0.2, rel=1e-6)
    assert part.nonconforming == ("BORE.roundness",)


def test_the_simulated_part_carries_the_drawn_defect():
    design = _flat_quick()
    part = draw_part(design, np.random.default_rng(2), defect=True)
    centre, half = part.surfaces["bore"].defect
    data = dict(part.data)
    data["probe"] = dict(data["probe"], noise=0.0)
    setup = setup_from_dict(data, seed=0)
    m, p = setup.machine, setup.part

    def radius_at(theta):
        e = np.array([math.cos(theta), math.sin(theta), 0.0])
        nominal = np.array([50.0, 40.0, -10.0]) + 20.0 * e
        hit = m.probe(p.to_machine(nominal), p.dir_to_machine(e), 1.0)
        return float(np.hypot(*(p.to_part(hit.point)[:2] - [50.0, 40.0])))

    assert radius_at(centre) == pytest.approx(20.2, abs=1e-9)  # on the pocket's floor
    assert radius_at(centre + 2 * half) == pytest.approx(20.0, abs=1e-9)  # beside it


def test_defect_free_parts_from_the_example_block_conform():
    design = design_from_dict(__import__("tomllib").loads(BLOCK.read_text()), path=BLOCK)
    rng = np.random.default_rng(3)
    parts = [draw_part(design, rng, defect=False) for _ in range(5)]
    assert all(p.conforming and p.defect is None for p in parts)
    # the right face is turned by about 0.01 deg: SEA moves by about as much
    seas = [p.truth["RECT.sea"] for p in parts]
    assert max(abs(s - 34.99202) for s in seas) < 0.05


def test_mean_part_uses_the_mean_deviations():
    design = _flat_quick()
    a = draw_part(design, np.random.default_rng(5), defect=False, mean=True)
    assert a.truth["BORE.roundness"] == pytest.approx(0.0, abs=1e-12)
    assert a.truth["BORE.diameter"] == pytest.approx(40.0, abs=1e-9)
