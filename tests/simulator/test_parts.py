"""The shipped thesis parts, and where the simulated operator puts manual hits."""

from __future__ import annotations

import math

import numpy as np
import pytest

import gmpc.simulator as sim
from tests._support import DATASETS, load_csv

from ._appendix_a import appendix_a, appendix_a_table
from ._appendix_b import appendix_b
from ._helpers import run_file, shipped


def test_shipped_parts_are_listed_and_load_by_name():
    assert sim.example_parts() == ("thesis-block", "thesis-cast", "thesis-tube")
    for name in sim.example_parts():
        setup = sim.load_setup(name)
        assert setup.units == "inch"
        assert setup.path == sim.example_path(name)
        assert setup.description


def test_thesis_block_reproduces_the_means_of_table_4_1():
    # Table 4.1's column means, recomputed from its printed rows (domain notes §1):
    # DIAG1 6.104095, DIAG2 6.0906735, SEA 35.003827, SWA 34.7745245. The face values
    # in thesis-block.toml are rounded to 1e-6 degree and 1e-6 in, and the right face
    # is probed 0.41 degree off its normal, so agreement is to ~2e-6 in and 1e-5 deg.
    setup = sim.setup_from_dict(shipped("thesis-block", noise=0.0, manual_scatter=0.0))
    got = appendix_a(setup.machine)
    assert got["DIAG1"] == pytest.approx(6.104095, abs=3e-6)
    assert got["DIAG2"] == pytest.approx(6.0906735, abs=3e-6)
    assert got["SEA"] == pytest.approx(35.003827, abs=1e-5)
    assert got["SWA"] == pytest.approx(34.7745245, abs=1e-5)


def test_thesis_block_loop_scatters_like_table_4_1():
    # docs/simulator.md quotes these ratios of the simulated to the printed standard
    # deviations over Table 4.1's 20 rows (median of 20 seeds). DIAG2 and SEA come
    # out close to the thesis; DIAG1 and SWA, which hang on the far corner, scatter
    # less than the thesis's (see the docs).
    _, table = load_csv(DATASETS / "thesis" / "table_4_1_rectangle_results.csv")
    thesis = dict(zip(["DIAG1", "DIAG2", "SEA", "SWA"], table[:, 1:].std(axis=0, ddof=1),
                      strict=True))
    ratios = {k: [] for k in thesis}
    for seed in range(20):
        rows = appendix_a_table(sim.load_setup("thesis-block", seed=seed).machine)
        for k in thesis:
            ratios[k].append(np.std([r[k] for r in rows], ddof=1) / thesis[k])
    med = {k: float(np.median(v)) for k, v in ratios.items()}
    assert 0.7 <= med["DIAG2"] <= 1.5 and 0.4 <= med["SEA"] <= 1.5
    assert med["DIAG1"] < 0.6 and med["SWA"] < 0.4


@pytest.mark.parametrize("name,table", [("thesis-cast", "table_4_2_cast_results.csv"),
                                        ("thesis-tube", "table_4_3_tube_results.csv")])
def test_cast_and_tube_reproduce_tables_4_2_and_4_3(name, table):
    # Appendix B's A, B, R for N = 4..20 against the printed tables. The shipped
    # radii come from a least-squares fit of that hit model to the tables (largest
    # residual 0.010 in); manual alignment, form error and noise add a little.
    _, t = load_csv(DATASETS / "thesis" / table)
    rows = appendix_b(sim.load_setup(name))
    for n, a, b, r in t[t[:, 0] >= 4]:
        got = rows[int(n)]
        assert abs(got[0] - a) < 0.02 and abs(got[1] - b) < 0.01 and abs(got[2] - r) < 0.005


BLOCK = {"name": "blk", "type": "block", "length": 100.0, "width": 60.0, "height": 20.0,
         "origin": [10.0, 20.0, 0.0], "rotation": 25.0}


def _targets(**specs):
    base = {"TOP": {"feature": "blk", "face": "top"},
            "FORX": {"feature": "blk", "face": "front"},
            "FORY": {"feature": "blk", "face": "left"}}
    base.update(specs)
    return base


def _local(setup, hits):
    blk = setup.part.feature("blk")
    return np.array([blk._to_local(setup.part.to_part(h.point)) for h in hits])


def test_manual_hit_order_follows_the_thesis_wording():
    # Appendix A: "the edge along the front with hits taken from left to right", "the
    # left edge with hits taken from front to back". TOP goes counter-clockwise.
    setup = sim.setup_from_dict(run_file(BLOCK, operator=_targets(),
                                         placement={"rotation": 40.0}), seed=3)
    m = setup.machine
    for _ in range(10):
        front = _local(setup, m.manual_hits(4, "FORX"))
        np.testing.assert_allclose(front[:, 1], 0.0, atol=1e-12)
        assert np.all(np.diff(front[:, 0]) > 0)
        left = _local(setup, m.manual_hits(4, "FORY"))
        np.testing.assert_allclose(left[:, 0], 0.0, atol=1e-12)
        assert np.all(np.diff(left[:, 1]) > 0)
        top = _local(setup, m.manual_hits(5, "TOP"))
        ang = np.unwrap(np.arctan2(top[:, 1] - 30.0, top[:, 0] - 50.0))
        assert np.all(np.diff(ang) > 0)
        # spread over the face, clear of its ends by the default 10 % margin
        assert 10.0 <= front[0, 0] < 50.0 < front[-1, 0] <= 90.0


def test_manual_hit_order_and_depth_can_be_overridden():
    ops = _targets(FORX={"feature": "blk", "face": "front", "order": "right-to-left",
                         "depth": 4.0},
                   FORY={"feature": "blk", "face": "left", "order": "back-to-front",
                         "depth": [2.0, 3.0]},
                   TOP={"feature": "blk", "face": "top", "order": "cw"})
    setup = sim.setup_from_dict(run_file(BLOCK, operator=ops), seed=8)
    m = setup.machine
    front = _local(setup, m.manual_hits(3, "FORX"))
    assert np.all(np.diff(front[:, 0]) < 0)
    np.testing.assert_allclose(front[:, 2], -4.0, atol=1e-12)
    left = _local(setup, m.manual_hits(3, "FORY"))
    assert np.all(np.diff(left[:, 1]) < 0)
    assert np.all((left[:, 2] <= -2.0) & (left[:, 2] >= -3.0))
    top = _local(setup, m.manual_hits(4, "TOP"))
    ang = np.unwrap(np.arctan2(top[:, 1] - 30.0, top[:, 0] - 50.0))
    assert np.all(np.diff(ang) < 0)


def test_manual_hits_on_round_features_avoid_holes():
    # The tube's top is an annulus round the bore: every hit lands on it; the bore's
    # hits go counter-clockwise round its axis at the requested depth.
    setup = sim.load_setup("thesis-tube", seed=2)
    m = setup.machine
    for _ in range(5):
        top = [setup.part.to_part(h.point) for h in m.manual_hits(3, "TOP")]
        for p in top:
            assert 1.2926 < math.hypot(p[0], p[1]) < 1.5426
        wall = np.array([setup.part.to_part(h.point) for h in m.manual_hits(4, "FORO")])
        assert np.all(np.diff(np.unwrap(np.arctan2(wall[:, 1], wall[:, 0]))) > 0)
        assert np.all((wall[:, 2] <= -0.1 + 1e-9) & (wall[:, 2] >= -0.3 - 1e-3))


def test_manual_hits_on_every_feature_type(tmp_path):
    import trimesh

    trimesh.creation.icosphere(radius=5.0).export(tmp_path / "ball.stl")
    feats = [
        {"name": "s", "type": "sphere", "center": [0.0, 0.0, 50.0], "radius": 12.0},
        {"name": "p", "type": "plane", "point": [100.0, 0.0, 0.0], "normal": [0, 0, 1],
         "size": [40.0, 20.0]},
        {"name": "c", "type": "boss", "center": [-60.0, 0.0], "radius": 8.0, "height": 15.0},
        {"name": "m", "type": "mesh", "file": "ball.stl", "origin": [0.0, 80.0, 0.0]},
    ]
    ops = {"S": {"feature": "s", "elevation": [20.0, 40.0]}, "P": {"feature": "p"},
           "C": {"feature": "c", "depth": 5.0}, "CT": {"feature": "c", "face": "top"},
           "M": {"feature": "m", "points": [[0.0, 80.0, 5.0]], "approach": [0, 0, -1]}}
    setup = sim.setup_from_dict(run_file(*feats, operator=ops), path=tmp_path / "run.toml")
    m = setup.machine
    for h in m.manual_hits(4, "S"):
        rel = h.point - [0.0, 0.0, 50.0]
        el = math.degrees(math.asin(rel[2] / np.linalg.norm(rel)))
        assert h.feature == "s.surface" and 20.0 - 1e-9 <= el <= 40.0 + 1e-9
        np.testing.assert_allclose(np.linalg.norm(rel), 12.0, rtol=1e-13)
    assert {h.feature for h in m.manual_hits(3, "P")} == {"p.face"}
    wall = m.manual_hits(3, "C")
    assert {h.feature for h in wall} == {"c.wall"}
    np.testing.assert_allclose([h.point[2] for h in wall], 10.0, atol=1e-12)
    assert {h.feature for h in m.manual_hits(3, "CT")} == {"c.top"}
    (hit,) = m.manual_hits(1, "M")
    assert hit.feature == "m.surface"
    assert 4.8 < hit.point[2] <= 5.0 + 1e-12  # the icosphere's top vertex is at 5
