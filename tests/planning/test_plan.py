"""The planner: the thesis's rule (§3.1.2), its generalisations and the filter rule."""

from __future__ import annotations

import math
import re
from fractions import Fraction

import pytest

from gmpc.errors import InvalidInputError
from gmpc.planning import detection_probability, filter_rule_points, plan_points


def test_thesis_example():
    # N = ceil((360/5)(1 - 0.01/0.05)) = ceil(57.6) = 58 (issue 4, thesis §3.1.2);
    # P = 58 x 5/360 = 0.805556; escape rate = 0.05 (1 - P) = 0.009722
    plan = plan_points("circle", cone_angle=5, accept_rate=0.01, defect_rate=0.05)
    assert plan.n_points == 58
    assert plan.detection_probability == pytest.approx(58 * 5 / 360, abs=1e-15)
    assert plan.escape_rate == pytest.approx(0.05 * (1 - 58 * 5 / 360), abs=1e-15)
    assert plan.escape_rate <= 0.01
    assert plan.target_probability == pytest.approx(0.8)
    assert "ceil(57.6) = 58" in plan.formula


@pytest.mark.parametrize("theta", ["1", "2.5", "5", "7", "12", "45", "100"])
@pytest.mark.parametrize("alpha,beta", [("0.01", "0.05"), ("0.001", "0.02"), ("0", "0.1"),
                                        ("0.01", "0.04"), ("0.02", "0.03")])
def test_thesis_formula_against_exact_rational_arithmetic(theta, alpha, beta):
    # ceil((360/theta)(1 - alpha/beta)) in exact fractions: an independent computation
    exact = Fraction(360) / Fraction(theta) * (1 - Fraction(alpha) / Fraction(beta))
    expected = max(3, math.ceil(exact))
    plan = plan_points("circle", cone_angle=float(theta), accept_rate=float(alpha),
                       defect_rate=float(beta))
    assert plan.n_points == expected


@pytest.mark.parametrize("theta,n", [(5, 72), (7, 52), (1, 360), (0.7, 515), (120, 3)])
def test_certain_detection(theta, n):
    # without alpha and beta: N >= 360/theta (thesis §3.1.2)
    plan = plan_points("circle", cone_angle=theta)
    assert plan.n_points == n
    assert plan.detection_probability == 1.0
    assert plan.target_probability == 1.0


def test_raised_to_the_fewest_points_of_a_circle():
    plan = plan_points("circle", cone_angle=200)
    assert plan.n_points == 3
    assert plan.notes == ("the rule gives N = 2; raised to 3, the fewest hits that define "
                          "a circle.",)
    assert plan_points("circle", cone_angle=200, min_points=1).n_points == 2


@pytest.mark.parametrize("layout", ["equal", "inclusive", "jittered", "random"])
@pytest.mark.parametrize("target", [0.5, 0.8, 0.95])
def test_smallest_n_for_a_target(layout, target):
    plan = plan_points("circle", cone_angle=5, target_probability=target, layout=layout)
    n = plan.n_points

    def p(k):
        return detection_probability("circle", cone_angle=5, n_points=k, layout=layout)

    # "reaches" means up to rounding (1e-12): the inclusive sweep sums interval lengths
    assert p(n) >= target - 1e-12 and p(n - 1) < target - 1e-12
    assert plan.detection_probability == p(n)


def test_random_layout_closed_form():
    # N = ceil(log(1 - P)/log(1 - theta/360))
    plan = plan_points("circle", cone_angle=5, target_probability=0.8, layout="random")
    assert plan.n_points == math.ceil(math.log(0.2) / math.log(1 - 5 / 360))


def test_inclusive_needs_one_more_point_than_equal():
    eq = plan_points("circle", cone_angle=5, accept_rate=0.01, defect_rate=0.05)
    inc = plan_points("circle", cone_angle=5, accept_rate=0.01, defect_rate=0.05,
                      layout="inclusive")
    assert inc.n_points == eq.n_points + 1


def test_depth_against_noise():
    plan = plan_points("circle", cone_angle=5, depth=0.01, noise=0.002,
                       target_probability=0.95)
    n = plan.n_points
    kw = dict(cone_angle=5, depth=0.01, noise=0.002)
    assert detection_probability("circle", n_points=n, **kw) >= 0.95
    assert detection_probability("circle", n_points=n - 1, **kw) < 0.95
    # per-hit false alarm Phi(-3) = 0.0013499 (normal tables); over N hits 1 - (1 - p)^N
    assert plan.false_alarm_probability == pytest.approx(1 - (1 - 0.0013499) ** n, rel=1e-4)
    assert plan.threshold == pytest.approx(0.006)
    assert plan.hit_detection_probability == pytest.approx(0.97725, abs=5e-6)


def test_evaluation_mode_and_shortfall_note():
    plan = plan_points("circle", cone_angle=5, n_points=36, defect_rate=0.05)
    assert plan.detection_probability == 0.5
    assert plan.escape_rate == pytest.approx(0.025)
    assert plan.target_probability is None
    short = plan_points("circle", cone_angle=5, n_points=36, target_probability=0.9)
    assert short.notes == ("P = 0.5 falls short of the target 0.9.",)


def test_line_and_plane_plans_reach_their_targets():
    line = plan_points("line", defect_width=2, length=100, target_probability=0.9)
    assert detection_probability("line", defect_width=2, length=100,
                                 n_points=line.n_points) >= 0.9
    assert detection_probability("line", defect_width=2, length=100,
                                 n_points=line.n_points - 1) < 0.9
    plane = plan_points("plane", defect_area=20, face=(100, 60), target_probability=0.9)
    assert plane.layout == "hammersley"
    assert plane.detection_probability >= 0.9
    assert detection_probability("plane", defect_area=20, face=(100, 60),
                                 n_points=plane.n_points) == plane.detection_probability


def test_plane_grid_reports_its_node_count():
    plan = plan_points("plane", defect_area=20, face=(100, 60), target_probability=0.9,
                       layout="grid")
    assert plan.detection_probability >= 0.9
    assert plan.notes[-1] == f"the grid has {plan.n_points} nodes on the face."


def test_json_ready():
    d = plan_points("circle", cone_angle=5).to_dict()
    assert d["n_points"] == 72 and d["detection_probability"] == 1.0
    assert d["miss_probability"] == 0.0


@pytest.mark.parametrize("kwargs,msg", [
    (dict(cone_angle=-5), "cone_angle must lie in (0, 360] degrees, got -5."),
    (dict(cone_angle=361), "cone_angle must lie in (0, 360] degrees, got 361."),
    (dict(cone_angle=5, accept_rate=0.1, defect_rate=0.05),
     "accept_rate (0.1) must not exceed defect_rate (0.05): inspection cannot leave more "
     "defective parts than production makes."),
    (dict(cone_angle=5, accept_rate=0.01),
     "accept_rate (0.01) needs defect_rate, the expected rate of defective parts, beside it."),
    (dict(cone_angle=5, accept_rate=0, defect_rate=0), "defect_rate must be positive, got 0."),
    (dict(cone_angle=5, defect_rate=1.5), "defect_rate must lie in [0, 1], got 1.5."),
    (dict(cone_angle=5, target_probability=0), "target_probability must lie in (0, 1], got 0."),
    (dict(cone_angle=5, target_probability=0.9, accept_rate=0.01, defect_rate=0.05),
     "give either target_probability or accept_rate with defect_rate, not both."),
    (dict(cone_angle=5, layout="random"),
     "detection cannot be certain with independent random hits; give target_probability, "
     "or accept_rate with defect_rate."),
    (dict(cone_angle=5, depth=0.01, noise=0.002),
     "detection cannot be certain with a hit on the defect finds it only with probability"),
    (dict(cone_angle=5, depth=0.01, noise=0, threshold=0.02, target_probability=0.5),
     "a defect of depth 0.01 never clears the threshold 0.02 without probe noise, so no "
     "number of points finds it."),
    (dict(cone_angle=5, layout="hammersley"),
     "layout ('hammersley') must be one of 'equal', 'inclusive', 'jittered', 'random' "
     "for a circle."),
])
def test_errors(kwargs, msg):
    with pytest.raises(InvalidInputError, match=re.escape(msg)):
        plan_points("circle", **kwargs)


def test_unreachable_plane_target():
    with pytest.raises(InvalidInputError, match=re.escape(
            "no hammersley layout of up to 20000 points reaches detection probability 1")):
        plan_points("plane", defect_area=1e-6, face=(100, 60))


# --- the filter rule --------------------------------------------------------------------

def test_filter_rule_for_roundness():
    # ISO 12181-2: at least 7 points per cut-off undulation; 50 UPR -> 350 (issue 4)
    plan = filter_rule_points("circle", upr=50)
    assert plan.n_points == 350
    assert plan.spacing == pytest.approx(360 / 350)
    assert "ISO 12181-2" in plan.standard
    assert filter_rule_points("circle", upr=15).n_points == 105


def test_filter_rule_for_straightness():
    # spacing <= lambda_c/7: L = 50, lambda_c = 0.8: ceil(50/(0.8/7)) = ceil(437.5) = 438
    # intervals, 439 points, spacing 50/438
    plan = filter_rule_points("line", cutoff=0.8, length=50)
    assert plan.n_points == 439
    assert plan.spacing == pytest.approx(50 / 438) and plan.spacing <= 0.8 / 7
    # exact multiple: L = 8, lambda_c = 8: 7 intervals, 8 points
    assert filter_rule_points("line", cutoff=8, length=8).n_points == 8


def test_filter_rule_for_flatness():
    plan = filter_rule_points("plane", cutoff=7, face=(20, 10))
    # pitch 1 on a 20 x 10 face: 20 x 10 cell-centred nodes
    assert plan.spacing == 1.0 and plan.n_points == 200


@pytest.mark.parametrize("kwargs,msg", [
    (dict(feature="circle"), "upr (undulations per revolution) is required for a circle."),
    (dict(feature="circle", upr=50, cutoff=0.8),
     "a circle's filter rule takes upr, not cutoff, length or face."),
    (dict(feature="line", cutoff=0.8), "length is required for a line."),
    (dict(feature="line", upr=50), "upr applies to circles; a line takes cutoff."),
    (dict(feature="plane", cutoff=0.8), "face is required for a plane."),
    (dict(feature="circle", upr=-1), "upr must be positive, got -1."),
])
def test_filter_rule_errors(kwargs, msg):
    with pytest.raises(InvalidInputError, match=re.escape(msg)):
        filter_rule_points(**kwargs)


def test_meaningless_plans_warn_and_huge_ones_are_refused():
    # issue 15, sections 4 and 7 (Python side: messages name the parameters)
    import re

    import gmpc
    from gmpc.errors import ResourceLimitError, UnreliableResultWarning
    from gmpc.planning import filter_rule_points, plan_points

    face = (100.0, 50.0)
    with pytest.warns(UnreliableResultWarning, match=re.escape(
            "n_points (7) cannot be kept by the grid layout on this face: it places 8")):
        plan = plan_points("plane", defect_area=100, face=face, n_points=7, layout="grid")
    assert plan.n_points == 8
    with pytest.warns(UnreliableResultWarning, match="rejects a perfect part with "
                                                     "probability 1"):
        plan = plan_points("plane", defect_area=100, face=face, depth=0.01, noise=0.004,
                           threshold=0.001, target_probability=0.9)
    assert plan.false_alarm_probability > 0.9999
    with pytest.raises(ResourceLimitError, match=re.escape(
            "raise it with gmpc.budget(max_points=...)")):
        filter_rule_points("plane", cutoff=1e-6, face=face)
    with gmpc.budget(max_points=10**8):
        assert filter_rule_points("circle", upr=1e7).n_points == 7 * 10**7
