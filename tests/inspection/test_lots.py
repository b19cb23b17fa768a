"""Acceptance: across seeded lots, escapes and lot acceptance match the plan.

The quick bore design plans N = (360/30)(1 - 0.15/0.30) = 6 points (thesis §3.1.2),
so P = 6 x 30/360 = 0.5 and the escape rate is beta (1 - P) = 0.15 per inspected part.
Its lot plan inspects 5 parts and accepts at most c = 1 rejected one. 80 lots of 5
(400 inspected parts) give 99 % Clopper-Pearson intervals about +-0.05 wide for the
escape rate and about +-0.12 for the lot acceptance; both predictions must fall inside.
"""

from __future__ import annotations

import pytest
from scipy import stats

from gmpc.inspection import inspect_lot, simulate_lots

from ._designs import quick_plan


def test_the_plan_follows_the_thesis_rule():
    plan = quick_plan()
    f = plan.features[0]
    assert f.n_points == 6
    assert f.detection_probability == pytest.approx(0.5)
    assert f.escape_rate == pytest.approx(0.3 * 0.5)
    assert (plan.lot.sample_size, plan.lot.acceptance_number) == (5, 1)
    # no defect-free part of the study was rejected, so P(reject) = beta P
    assert plan.predictions["p_reject"] == pytest.approx(0.15)
    assert plan.predictions["p_lot_accept"] == pytest.approx(stats.binom.cdf(1, 5, 0.15))


def test_escapes_and_lot_acceptance_match_the_plan():
    sim = simulate_lots(quick_plan(), lots=80, seed=2024)
    assert sim.counts["false_reject"] == 0
    for key in ("escape", "reject", "lot_accept"):
        row = sim.comparison[key]
        assert row["consistent"], (key, row)
        assert row["high"] - row["low"] < 0.3  # the interval says something
    assert sim.comparison["escape"]["trials"] == 400
    assert sim.consistent


def test_one_lot_counts_add_up():
    lot = inspect_lot(quick_plan(), lot_size=12, seed=7)
    c = lot.counts
    assert c["inspected"] == lot.sample_size == 5
    assert sum(c[k] for k in ("true_accept", "false_accept", "true_reject",
                              "false_reject")) == 5
    parts = lot.parts
    assert len(parts) == 12 and sum(p.inspected for p in parts) == 5
    assert c["defective"] == sum(p.defect is not None for p in parts)
    # every defective part of this design is nonconforming (depth 0.2 > tolerance 0.05)
    assert all(not p.conforming for p in parts if p.defect is not None)
    for p in parts:
        if p.inspected and p.outcome == "false_accept":
            assert p.defect == "BORE" and p.values["BORE.roundness"] < 0.05
    rejected = c["true_reject"] + c["false_reject"]
    assert lot.decision == ("accept" if rejected <= 1 else "reject")
    assert len(lot.table()) == 5
