"""``gmpc plan``."""

from __future__ import annotations

import json

from click.testing import CliRunner

from gmpc.cli import cli


def run(*args):
    return CliRunner().invoke(cli, list(args))


def test_thesis_rule_json():
    # N = ceil((360/5)(1 - 0.01/0.05)) = 58 (thesis §3.1.2, issue 4)
    r = run("plan", "circle", "--cone-angle", "5", "--accept-rate", "0.01",
            "--defect-rate", "0.05", "--json")
    assert r.exit_code == 0, r.output
    d = json.loads(r.output)
    assert d["n_points"] == 58
    assert abs(d["detection_probability"] - 58 * 5 / 360) < 1e-15
    assert abs(d["escape_rate"] - 0.05 * (1 - 58 * 5 / 360)) < 1e-15


def test_certain_detection_text():
    r = run("plan", "circle", "--cone-angle", "5")
    assert r.exit_code == 0
    assert r.output.splitlines()[0] == "circle plan: 72 points, equal layout"
    assert "(target 1: certain detection)" in r.output


def test_layouts():
    for layout, n in [("jittered", 68), ("random", 116), ("inclusive", 59)]:
        r = run("plan", "circle", "--cone-angle", "5", "--accept-rate", "0.01",
                "--defect-rate", "0.05", "--layout", layout, "--json")
        assert r.exit_code == 0
        assert json.loads(r.output)["n_points"] == n


def test_line_plane_and_filter_rule():
    r = run("plan", "line", "--defect-width", "2", "--length", "100",
            "--target-probability", "0.9", "--json")
    assert r.exit_code == 0 and json.loads(r.output)["detection_probability"] >= 0.9
    r = run("plan", "plane", "--defect-area", "20", "--face-width", "100", "--face-height",
            "60", "--points", "40", "--layout", "random", "--json")
    assert abs(json.loads(r.output)["detection_probability"]
               - (1 - (1 - 20 / 6000) ** 40)) < 1e-14
    r = run("plan", "circle", "--upr", "50", "--json")
    assert r.exit_code == 0 and json.loads(r.output)["n_points"] == 350


def test_depth_and_noise():
    r = run("plan", "circle", "--cone-angle", "5", "--depth", "0.01", "--noise", "0.002",
            "--target-probability", "0.95")
    assert r.exit_code == 0
    assert "false alarm" in r.output and "per-hit q" in r.output


def test_bad_input_is_one_line():
    cases = [
        (["--cone-angle", "-5"], "Error: --cone-angle must lie in (0, 360] degrees, got -5.0.\n"),
        (["--cone-angle", "361"], "Error: --cone-angle must lie in (0, 360] degrees, got 361.0.\n"),
        (["--cone-angle", "5", "--accept-rate", "0.1", "--defect-rate", "0.05"],
         "Error: --accept-rate (0.1) must not exceed --defect-rate (0.05): inspection cannot "
         "leave more defective parts than production makes.\n"),
        (["--upr", "50", "--cone-angle", "5"],
         "Error: the filter rule (--upr/--cutoff) takes no --cone-angle.\n"),
    ]
    for args, message in cases:
        r = run("plan", "circle", *args)
        assert r.exit_code == 1
        assert r.output == message
    r = run("plan", "plane", "--defect-area", "2", "--face-width", "10")
    assert r.exit_code == 1
    assert r.output == "Error: --face-width and --face-height go together.\n"


# ---------------------------------------------------------------------------------
# Issue 15: bounds checked up front, loud warnings, units


def test_huge_plans_are_refused_before_any_work():
    import time

    t0 = time.perf_counter()
    # the filter rule's grid of pitch 1e-6/7 on a 100 x 50 face: 2.45e17 nodes (it tried
    # to allocate 1.7 EiB after 93 s before the fix)
    r = run("plan", "plane", "--cutoff", "1e-6", "--face-width", "100", "--face-height", "50")
    assert r.exit_code == 1
    assert r.output == ("Error: a grid of pitch 1.42857e-07 on a 100 x 50 face needs "
                        "2.45e+17 points, more than the budget of 10,000,000; raise it with "
                        "--max-points if the work is intended.\n")
    r = run("plan", "circle", "--upr", "1e12")
    assert r.exit_code == 1
    assert r.output == ("Error: the filter rule for --upr (1e+12) needs 7e+12 points, more "
                        "than the budget of 10,000,000; raise it with --max-points if the "
                        "work is intended.\n")
    r = run("plan", "line", "--cutoff", "1e-9", "--length", "100")
    assert r.exit_code == 1 and "needs 7e+11 points" in r.output
    r = run("plan", "circle", "--cone-angle", "5", "--points", "20000000")
    assert r.exit_code == 1 and "a plan of --points (20000000) needs" in r.output
    assert time.perf_counter() - t0 < 5


def test_the_budget_can_be_raised():
    r = run("plan", "circle", "--upr", "1500", "--max-points", "100")
    assert r.exit_code == 1 and "budget of 100;" in r.output
    r = run("plan", "circle", "--upr", "1500", "--max-points", "2e4", "--json")
    assert r.exit_code == 0 and json.loads(r.stdout)["n_points"] == 10500


def test_a_grid_that_cannot_keep_the_asked_count_warns():
    r = run("plan", "plane", "--defect-area", "100", "--face-width", "100",
            "--face-height", "50", "--points", "7", "--layout", "grid")
    assert r.exit_code == 0
    assert r.stdout.splitlines()[0] == "plane plan: 8 points, grid layout; lengths in mm"
    assert r.stderr == ("Warning: --points (7) cannot be kept by the grid layout on this "
                        "face: it places 8 points, and the plan is for those.\n")
    ok = run("plan", "plane", "--defect-area", "100", "--face-width", "100",
             "--face-height", "50", "--points", "8", "--layout", "grid")
    assert ok.stderr == ""


def test_a_plan_that_rejects_perfect_parts_warns():
    # threshold 1 um under noise 4 um: each hit alarms with P = Phi(-0.25) = 0.4013
    r = run("plan", "plane", "--defect-area", "100", "--face-width", "100",
            "--face-height", "50", "--depth", "0.01", "--noise", "0.004", "--threshold",
            "0.001", "--target-probability", "0.9")
    assert r.exit_code == 0
    assert r.stderr.startswith("Warning: the plan rejects a perfect part with probability 1 "
                               "(each of its 57 hits reads more than --threshold (0.001) "
                               "from noise alone with probability 0.401294)")
    quiet = run("plan", "plane", "--defect-area", "100", "--face-width", "100",
                "--face-height", "50", "--depth", "0.03", "--noise", "0.002",
                "--target-probability", "0.9")
    assert quiet.exit_code == 0 and quiet.stderr == ""


def test_units_and_output_unit():
    mm = json.loads(run("plan", "line", "--defect-width", "5", "--length", "100",
                        "--target-probability", "0.9", "--json").stdout)
    um = run("plan", "line", "--defect-width", "5", "--length", "100",
             "--target-probability", "0.9", "--output-unit", "um")
    assert um.exit_code == 0
    assert um.stdout.splitlines()[0] == "line plan: 18 points, equal layout; lengths in \u00b5m"
    assert "a defect 5000 long on a line 100000 long" in um.stdout
    assert mm["unit"] == "mm" and mm["n_points"] == 18
    # the inputs are converted, the probability is not changed by the unit
    umj = json.loads(run("plan", "line", "--defect-width", "5", "--length", "100",
                         "--target-probability", "0.9", "--output-unit", "um",
                         "--json").stdout)
    assert umj["unit"] == "um"
    assert umj["detection_probability"] == mm["detection_probability"]
    r = run("plan", "line", "--defect-width", "5", "--length", "100", "--unit", "parsec",
            "--plot", "p.png")
    assert r.exit_code == 1 and "'parsec' is not a length unit" in r.output


def test_zero_to_rounding_prints_zero_in_the_plan_report():
    # issue 15, section 8: "escape rate 2.22045e-16" is rounding, printed as 0
    import dataclasses

    from gmpc.cli._plan import format_plan
    from gmpc.planning import plan_points

    plan = plan_points("circle", cone_angle=30, accept_rate=0.001, defect_rate=0.1)
    fuzzy = dataclasses.replace(plan, escape_rate=2.220446049250313e-16,
                                detection_probability=1 - 2.220446049250313e-16)
    text = format_plan(fuzzy)
    assert "escape rate       0 (beta" in text and "e-16" not in text
    assert "detection P       1 (target" in text


def test_a_layout_the_feature_cannot_use_names_the_flag():
    # issue 15, section 4: the library's `layout` is the CLI's --layout
    r = run("plan", "circle", "--cone-angle", "10", "--layout", "grid")
    assert r.exit_code == 1
    assert r.output == ("Error: --layout ('grid') must be one of 'equal', 'inclusive', "
                        "'jittered', 'random' for a circle.\n")
