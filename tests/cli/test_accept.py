"""``gmpc accept``."""

from __future__ import annotations

import json

import pytest
from click.testing import CliRunner

from gmpc.cli import cli

from .._support import DATASETS

T32 = str(DATASETS / "thesis" / "table_3_2_rectangle_distance.csv")


def run(*args):
    return CliRunner().invoke(cli, list(args))


def test_three_verdicts():
    # ISO 14253-1 with limits 9.99, 10.01 and U = 0.003: acceptance zone 9.993 to 10.007
    # the exit status is the verdict: 0 conforms, 3 not proven, 4 does not conform
    for value, verdict, status in [("10.004", "conformance_proven", 0),
                                   ("10.009", "not_proven", 3),
                                   ("10.014", "nonconformance_proven", 4),
                                   ("-0", "nonconformance_proven", 4)]:
        r = run("accept", value, "--lower", "9.99", "--upper", "10.01", "--uncertainty",
                "0.003", "--json")
        assert r.exit_code == status, r.output
        assert json.loads(r.output)["verdict"] == verdict


def test_negative_values_are_values():
    r = run("accept", "-0.5", "--lower", "-1", "--upper", "1", "--uncertainty", "0.1")
    assert r.exit_code == 0
    assert r.output.startswith("-0.5: conformance proven (ISO 14253-1)")


def test_lot_rule_on_table_3_2():
    r = run("accept", "6.1812", "6.1830", "--master", T32, "--column", "R",
            "--confidence", "0.99", "--json")
    assert r.exit_code == 4, r.output  # the second part is rejected
    d = json.loads(r.output)
    assert (round(d["reference"]["low"], 6), round(d["reference"]["high"], 6)) == \
        (6.180031, 6.182049)
    assert [x["verdict"] for x in d["decisions"]] == ["conformance_proven",
                                                     "nonconformance_proven"]
    assert d["decisions"][1]["reason"].endswith("reject the part.")


def test_lot_rule_prediction_interval_text():
    r = run("accept", "6.1830", "--master", T32, "--column", "R", "--confidence", "0.99",
            "--interval", "prediction")
    assert r.exit_code == 0
    assert "false rejection   0.01 for a part like the master" in r.output
    assert "conformance proven" in r.output


def test_bad_input():
    cases = [
        (["10", "--lower", "9", "--upper", "11"],
         "Error: --uncertainty (the expanded uncertainty U) is required.\n"),
        (["10", "--uncertainty", "0.1"],
         "Error: an ISO 14253-1 decision needs --lower, --upper or both: the specification "
         "limits.\n"),
        (["10", "--master", T32],
         "Error: --master needs --column (or --master-column), the column of the master's "
         "measurements.\n"),
        (["10", "--file", T32, "-c", "R", "--uncertainty", "0.1", "--upper", "7"],
         "Error: give VALUES or --file, not both.\n"),
        (["--file", T32, "--uncertainty", "0.1", "--upper", "7"],
         "Error: --file needs --column, the column of values to decide.\n"),
        (["--upper", "7", "--uncertainty", "0.1"],
         "Error: give the VALUES to decide, --file FILE --column NAME, or a QIF file with "
         "--from-qif.\n"),
        (["10", "--upper", "11", "--uncertainty", "0.1", "--output-unit", "um"],
         "Error: --output-unit converts from --unit; give --unit too.\n"),
        (["10", "--lower", "11", "--upper", "9", "--uncertainty", "0.1"],
         "Error: --lower (11.0) must be less than --upper (9.0).\n"),
    ]
    for args, message in cases:
        r = run("accept", *args)
        assert r.exit_code == 1, (args, r.output)
        assert r.output == message


def test_many_values_give_a_table_and_the_worst_verdict():
    r = run("accept", "10.004", "10.009", "--lower", "9.99", "--upper", "10.01",
            "--uncertainty", "0.003", "--unit", "mm")
    assert r.exit_code == 3  # one not proven, none nonconforming
    lines = r.output.splitlines()
    assert lines[0] == ("2 values in mm (ISO 14253-1): acceptance zone 9.993 to 10.007 mm")
    assert lines[2].split()[:3] == ["1", "-", "10.004"] and lines[2].endswith(
        "conformance proven")
    assert lines[3].endswith("not proven")
    assert lines[-1] == "  1 conformance proven, 1 not proven, 0 nonconformance proven"


def test_a_whole_column_with_its_lines_and_csv(tmp_path):
    parts = tmp_path / "parts.csv"
    parts.write_text("# diameters of five parts\npart;D\n1;10,004\n2;10,002\n3;9,998\n"
                     "4;10,006\n5;10,000\n")
    out = tmp_path / "decisions.csv"
    r = run("accept", "--file", str(parts), "-c", "D", "--lower", "9.99", "--upper",
            "10.01", "--uncertainty", "0.003", "--unit", "mm", "--csv", str(out))
    assert r.exit_code == 0, r.output  # all five lie within 9.993 to 10.007
    assert [ln.split()[1] for ln in r.output.splitlines()[2:7]] == ["3", "4", "5", "6", "7"]
    rows = out.read_text().splitlines()
    assert rows[0] == ("index,line,value_mm,acceptance_low_mm,acceptance_high_mm,"
                       "p_conforms,verdict")
    index, line, value, low, high, p, verdict = rows[1].split(",")
    assert (index, line, value, verdict) == ("1", "3", "10.004", "conformance_proven")
    assert float(low) == pytest.approx(9.993, abs=1e-12)
    assert float(high) == pytest.approx(10.007, abs=1e-12)
    assert 0.99 < float(p) <= 1 and len(rows) == 6
    r = run("accept", "--file", str(parts), "-c", "D", "--upper", "10.005",
            "--uncertainty", "0", "--json")
    data = json.loads(r.stdout)
    assert r.exit_code == 4 and len(data["decisions"]) == 5
    assert [d["verdict"] for d in data["decisions"]].count("nonconformance_proven") == 1


def test_units_convert_values_limits_and_uncertainty():
    r = run("accept", "0.0098", "--upper", "0.01", "--uncertainty", "0.0005", "--unit", "mm",
            "--output-unit", "um", "--json")
    d = json.loads(r.stdout)
    assert d["unit"] == "um" and r.exit_code == 3
    assert d["value"] == pytest.approx(9.8, rel=1e-15)
    assert d["upper"] == 10.0 and d["uncertainty"] == 0.5
    r = run("accept", "0.0098", "--upper", "0.01", "--uncertainty", "0.0005", "--unit",
            "furlong")
    assert r.exit_code == 1 and "'furlong' is neither a length unit" in r.output


def test_lot_rule_on_a_column_of_parts():
    # every Table 4.1 diagonal (about 6.104 in) lies far outside the Table 3.2 master's
    # interval around 6.181 in: all rejected, exit 4
    t41 = str(DATASETS / "thesis" / "table_4_1_rectangle_results.csv")
    r = run("accept", "--file", t41, "-c", "DIAG1", "--master", T32, "--master-column", "R",
            "--unit", "in")
    assert r.exit_code == 4
    assert r.output.splitlines()[-1] == ("  0 conformance proven, 0 not proven, 20 "
                                         "nonconformance proven")
