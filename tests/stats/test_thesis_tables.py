"""The thesis's statistics (Tables 3.2, 4.1, 4.2, 4.3), reproduced from its printed rows.

Source of every printed number: Kim (1993), M.S. thesis, NJIT, §3.5.2 (Table 3.2, p. 49)
and §4.2 (Tables 4.1-4.3, pp. 56-62), also quoted in the '# printed statistics:' lines
of datasets/thesis/*.csv. Tolerances are half a unit in the last printed digit, plus,
where the thesis rounded t to three decimals, the effect of that rounding.
"""

from __future__ import annotations

import math

import pytest
from scipy import stats as st

from gmpc.stats import mean_interval, mean_interval_from_summary

from . import thesis_doc
from .thesis_doc import PRINTED_4_1, PRINTED_UPPER, agrees, column


def half_ulp(printed: str) -> float:
    return 0.5 * 10.0 ** -len(printed.split(".")[1]) * (1 + 1e-9)


# --- Table 3.2 --------------------------------------------------------------------------

def test_table_3_2_mean_and_std():
    iv = mean_interval(column("table_3_2_rectangle_distance.csv", "R"), confidence=0.99)
    assert iv.n == 6
    assert agrees(iv.mean, "6.18104")
    assert agrees(iv.std, "0.000613")


def test_table_3_2_99_percent_interval():
    # printed: t(0.005, 5) = 4.032, 6.18104 +- 0.001009 = (6.180031, 6.182049)
    iv = mean_interval(column("table_3_2_rectangle_distance.csv", "R"), confidence=0.99)
    assert round(iv.t, 3) == 4.032
    assert iv.t_probability == 0.995
    assert agrees(iv.half_width, "0.001009")
    assert agrees(iv.low, "6.180031")
    assert agrees(iv.high, "6.182049")


def test_table_3_2_95_percent_line_is_the_one_sided_quantile():
    # printed: "95%" with 2.015, (6.18054, 6.18154). 2.015 is t(0.95, 5), the one-sided
    # quantile; used on both sides it gives the two-sided 90% interval.
    r = column("table_3_2_rectangle_distance.csv", "R")
    upper = mean_interval(r, confidence=0.95, side="upper")
    assert round(upper.t, 3) == 2.015
    assert upper.t_probability == 0.95
    assert agrees(upper.mean - upper.half_width, "6.18054")
    assert agrees(upper.mean + upper.half_width, "6.18154")
    ninety = mean_interval(r, confidence=0.90)
    assert ninety.t == pytest.approx(upper.t, rel=1e-15)
    assert ninety.low == pytest.approx(upper.mean - upper.half_width, rel=1e-15)


def test_table_3_2_true_two_sided_95_percent_interval():
    # t(0.975, 5) = 2.571 (standard t tables); 2.571 x 0.000613/sqrt(6) = 0.000643
    iv = mean_interval(column("table_3_2_rectangle_distance.csv", "R"), confidence=0.95)
    assert round(iv.t, 3) == 2.571
    assert agrees(iv.half_width, "0.000643")
    assert iv.low < 6.18054 and iv.high > 6.18154  # wider than the thesis's "95%"


# --- Table 4.1 --------------------------------------------------------------------------

# Recomputed from the printed rows by the planners (domain-notes §1, and the
# '# discrepancy:' lines of table_4_1_rectangle_results.csv).
FROM_ROWS_4_1 = {
    "DIAG1": ("6.104095", "0.0005443"),
    "DIAG2": ("6.0906735", "0.0001606"),
    "SEA": ("35.003827", "0.0021784"),
    "SWA": ("34.7745245", "0.0073111"),
}


@pytest.mark.parametrize("name", sorted(FROM_ROWS_4_1))
def test_table_4_1_statistics_from_the_rows(name):
    iv = mean_interval(column("table_4_1_rectangle_results.csv", name), confidence=0.95)
    mean, std = FROM_ROWS_4_1[name]
    assert iv.n == 20
    assert agrees(iv.mean, mean)
    assert agrees(iv.std, std)
    assert round(iv.t, 3) == 2.093  # printed t(0.025, 19) = 2.093


@pytest.mark.parametrize("name", sorted(PRINTED_4_1))
def test_table_4_1_printed_interval_from_the_printed_mean_and_std(name):
    # The printed intervals follow from the printed mean and s with t = 2.093; our exact
    # t(0.975, 19) = 2.0930241 moves the ends by |t - 2.093| s/sqrt(20) at most.
    p = PRINTED_4_1[name]
    iv = mean_interval_from_summary(float(p["mean"]), float(p["std"]), 20, confidence=0.95)
    slack = abs(iv.t - 2.093) * float(p["std"]) / math.sqrt(20)
    assert abs(iv.low - float(p["low"])) <= half_ulp(p["low"]) + slack
    assert abs(iv.high - float(p["high"])) <= half_ulp(p["high"]) + slack


def test_table_4_1_where_rows_and_printed_statistics_differ():
    # DIAG1 and the SEA mean agree with the print; DIAG2's s, SEA's s and SWA's mean and s
    # do not (the printed rows do not give the printed values).
    differs = {}
    for name, p in PRINTED_4_1.items():
        iv = mean_interval(column("table_4_1_rectangle_results.csv", name))
        differs[name] = (not agrees(iv.mean, p["mean"]), not agrees(iv.std, p["std"]))
    assert differs == {"DIAG1": (False, False), "DIAG2": (False, True),
                       "SEA": (False, True), "SWA": (True, True)}


# --- Tables 4.2 and 4.3 -------------------------------------------------------------------

@pytest.mark.parametrize("file", sorted(PRINTED_UPPER))
def test_tables_4_2_4_3_one_sided_upper_bound(file):
    # printed: mu < mean + t(0.05, 17) s/sqrt(18) with t = 1.740:
    # 1.5373768 (cast) and 1.3064214 (tube)
    p = PRINTED_UPPER[file]
    iv = mean_interval(column(file, "R"), confidence=0.95, side="upper")
    assert iv.n == 18 and iv.df == 17
    assert round(iv.t, 3) == 1.740
    assert agrees(iv.mean, str(p["mean"]))
    assert agrees(iv.std, str(p["std"]))
    assert iv.low == -math.inf
    # the printed arithmetic, with the printed mean and s and t rounded to 1.740
    printed_way = p["mean"] + round(iv.t, 3) * p["std"] / math.sqrt(iv.n)
    assert agrees(printed_way, p["bound"])
    # the exact bound differs from the print by the rounding of t (and of mean and s)
    slack = (abs(iv.t - 1.740) * iv.standard_error + 5e-7
             + 1.740 * 5e-7 / math.sqrt(iv.n))
    assert abs(iv.high - float(p["bound"])) <= half_ulp(p["bound"]) + slack
    assert iv.high < float(p["bound"])  # t = 1.7396 < 1.740


def test_t_quantiles_against_scipy_directly():
    # An independent route to the quantiles the thesis prints (4.032, 2.015, 2.093, 1.740).
    for conf, side, n, printed in [(0.99, "two_sided", 6, 4.032), (0.95, "upper", 6, 2.015),
                                   (0.95, "two_sided", 20, 2.093), (0.95, "upper", 18, 1.740)]:
        iv = mean_interval_from_summary(0.0, 1.0, n, confidence=conf, side=side)
        q = (1 + conf) / 2 if side == "two_sided" else conf
        assert iv.t == pytest.approx(st.t.ppf(q, n - 1), rel=1e-14)
        assert round(iv.t, 3) == printed


# --- the docs page --------------------------------------------------------------------------

@pytest.mark.parametrize("name", sorted(thesis_doc.BLOCKS))
def test_docs_page_tables_are_what_gmpc_computes(name):
    text = thesis_doc.PAGE.read_text()
    m = thesis_doc.block_pattern(name).search(text)
    assert m, f"docs/thesis-statistics.md lacks the generated block {name}"
    assert m.group(1) == thesis_doc.BLOCKS[name]() + "\n", (
        "regenerate with: PYTHONPATH=. python -m tests.stats.thesis_doc")
