"""``gmpc stats``."""

from __future__ import annotations

import json

from click.testing import CliRunner

from gmpc.cli import cli

from .._support import DATASETS

T32 = str(DATASETS / "thesis" / "table_3_2_rectangle_distance.csv")
T42 = str(DATASETS / "thesis" / "table_4_2_cast_results.csv")


def run(*args):
    return CliRunner().invoke(cli, list(args))


def test_json_keys_and_table_3_2():
    # Table 3.2 (thesis p. 49): 99% interval (6.180031, 6.182049), t = 4.032
    r = run("stats", T32, "--column", "R", "--confidence", "0.99", "--json")
    assert r.exit_code == 0, r.output
    d = json.loads(r.output)
    assert {"n", "mean", "std", "t", "low", "high"} <= set(d)
    assert d["n"] == 6 and round(d["t"], 3) == 4.032
    assert (round(d["low"], 6), round(d["high"], 6)) == (6.180031, 6.182049)


def test_upper_bound_table_4_2():
    # Table 4.2 (thesis p. 60): one-sided upper 95% with t(0.95, 17) = 1.740
    r = run("stats", T42, "--column", "R", "--side", "upper", "--json")
    d = json.loads(r.output)
    assert d["low"] is None and round(d["t"], 3) == 1.740
    assert abs(d["high"] - 1.5373768) < 1.2e-6  # the print rounds t to 1.740


def test_text_output():
    r = run("stats", T32, "--column", "R")
    assert r.exit_code == 0
    assert "95% two-sided     t(0.975, 5) = 2.5706" in r.output


def test_non_numeric_cell_reports_its_line(tmp_path):
    f = tmp_path / "runs.csv"
    f.write_text("# two runs\nrun,R\n1,6.18\n2,n/a\n")
    r = run("stats", str(f), "--column", "R")
    assert r.exit_code == 1
    assert r.output == f"Error: {f}, line 4: column 'R' holds 'n/a', which is not a number.\n"


def test_bad_input():
    r = run("stats", T32, "--column", "R", "--confidence", "1.5")
    assert r.output == "Error: --confidence must lie strictly between 0 and 1, got 1.5.\n"
    r = run("stats", T32, "--column", "Q")
    assert r.exit_code == 1 and "column 'Q' not found; the columns are 'times', 'R'." in r.output


def test_fewer_than_two_values(tmp_path):
    f = tmp_path / "one.csv"
    f.write_text("R\n6.18\n")
    r = run("stats", str(f), "--column", "R")
    assert r.exit_code == 1
    assert r.output == ("Error: data must hold at least 2 values to estimate a standard "
                        "deviation, got 1.\n")


# ---------------------------------------------------------------------------------
# Issue 15: units, and CLI commands for tolerance intervals and Cp/Cpk

T41 = str(DATASETS / "thesis" / "table_4_1_rectangle_results.csv")


def _diag1():
    import numpy as np

    from gmpc.io import read_table

    return np.asarray(read_table(T41).column("DIAG1"))


def test_stats_states_and_converts_the_unit():
    r = run("stats", T41, "-c", "DIAG1", "--unit", "in")
    assert r.exit_code == 0
    lines = r.output.splitlines()
    assert lines[0].endswith("column DIAG1: 20 values, in inches")
    assert lines[1] == "  mean              6.104095 in"
    # both ends with the same decimals
    assert lines[4] == ("  interval          6.103840271 to 6.104349729 in  (mean +- "
                        "0.000254729 in)")
    mm = json.loads(run("stats", T41, "-c", "DIAG1", "--unit", "in", "--output-unit", "mm",
                        "--json").stdout)
    assert mm["unit"] == "mm" and abs(mm["mean"] - 6.104095 * 25.4) < 1e-9
    none = run("stats", T41, "-c", "DIAG1")
    assert none.output.splitlines()[0].endswith("20 values, no unit given (--unit)")
    bad = run("stats", T41, "-c", "DIAG1", "--unit", "parsec", "--plot", "x.png")
    assert bad.exit_code == 1 and "'parsec' is neither a length unit" in bad.output


def test_tolerance_interval_command():
    # k = 2.7603 for n = 20, 95 % coverage, 95 % confidence (ISO 16269-6, as in
    # tests/stats/test_tolerance.py); mean and s recomputed here with numpy
    x = _diag1()
    r = run("tolerance-interval", T41, "-c", "DIAG1", "--unit", "in", "--json")
    assert r.exit_code == 0, r.output
    d = json.loads(r.stdout)
    assert round(d["k"], 4) == 2.7603 and d["unit"] == "in"
    assert abs(d["low"] - (x.mean() - d["k"] * x.std(ddof=1))) < 1e-12
    assert abs(d["high"] - (x.mean() + d["k"] * x.std(ddof=1))) < 1e-12
    text = run("tolerance-interval", T41, "-c", "DIAG1", "--unit", "in").output
    assert "k = 2.76035 (two-sided: 95% of the population, 95% confidence)" in text
    up = json.loads(run("tolerance-interval", T41, "-c", "DIAG1", "--side", "upper",
                        "--json").stdout)
    assert up["low"] is None and round(up["k"], 4) == 2.3960  # ISO 16269-6 one-sided


def test_capability_command():
    x = _diag1()
    r = run("capability", T41, "-c", "DIAG1", "--lower", "6.1", "--upper", "6.11", "--unit",
            "in", "--json")
    assert r.exit_code == 0, r.output
    d = json.loads(r.stdout)
    s = x.std(ddof=1)
    assert abs(d["cp"] - 0.01 / (6 * s)) < 1e-9
    assert abs(d["cpk"] - min(6.11 - x.mean(), x.mean() - 6.1) / (3 * s)) < 1e-9
    assert d["cp_low"] < d["cp"] < d["cp_high"]
    text = run("capability", T41, "-c", "DIAG1", "--lower", "6.1", "--upper", "6.11").output
    assert "Cp                3.062  (95% interval 2.097 to 4.027, exact)" in text
    assert "Cpk               2.508" in text
    r = run("capability", T41, "-c", "DIAG1")
    assert r.exit_code == 1 and "needs --lower, --upper or both" in r.output
    # limits in --unit, converted with the values
    mm = json.loads(run("capability", T41, "-c", "DIAG1", "--lower", "6.1", "--upper",
                        "6.11", "--unit", "in", "--output-unit", "mm", "--json").stdout)
    assert abs(mm["cp"] - d["cp"]) < 1e-9 and abs(mm["upper"] - 6.11 * 25.4) < 1e-9
