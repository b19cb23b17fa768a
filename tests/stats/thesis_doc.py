"""The tables of docs/thesis-statistics.md, computed by gmpc from datasets/thesis/.

Run ``PYTHONPATH=. python -m tests.stats.thesis_doc`` to rewrite the generated blocks of
the page; tests/stats/test_thesis_tables.py checks that the page matches this output.
"""

from __future__ import annotations

import re

import numpy as np

from gmpc.io import read_table
from gmpc.stats import mean_interval, mean_interval_from_summary

from .._support import DATASETS, DOCS

PAGE = DOCS / "thesis-statistics.md"
THESIS = DATASETS / "thesis"

# Printed in the thesis (Tables 3.2, 4.1, 4.2, 4.3); the same numbers are quoted in the
# "# printed statistics:" lines of the dataset files.
PRINTED_4_1 = {
    "DIAG1": dict(mean="6.104095", std="0.000544", low="6.10384", high="6.10435"),
    "DIAG2": dict(mean="6.0906735", std="0.0001593", low="6.0905989", high="6.0907481"),
    "SEA": dict(mean="35.003827", std="0.0021728", low="35.0028101", high="35.0048439"),
    "SWA": dict(mean="34.7745095", std="0.00730717", low="34.77108968", high="34.77792932"),
}


def agrees(value: float, printed: str) -> bool:
    """Whether `value` rounds to `printed` at the printed number of decimals."""
    decimals = len(printed.split(".")[1])
    return abs(value - float(printed)) <= 0.5 * 10.0 ** -decimals * (1 + 1e-9)
PRINTED_UPPER = {
    "table_4_2_cast_results.csv": dict(mean=1.533007, std=0.010655, bound="1.5373768"),
    "table_4_3_tube_results.csv": dict(mean=1.303179, std=0.007906, bound="1.3064214"),
}


def column(file: str, name: str):
    """A column of a thesis table, read by gmpc's own reader."""
    return read_table(THESIS / file).column(name)


def _row(cells) -> str:
    return "| " + " | ".join(str(c) for c in cells) + " |"


def _table(header, rows) -> str:
    return "\n".join([_row(header), "|" + "---|" * len(header), *(_row(r) for r in rows)])


def table_3_2() -> str:
    r = column("table_3_2_rectangle_distance.csv", "R")
    two99 = mean_interval(r, confidence=0.99)
    one95 = mean_interval(r, confidence=0.95, side="upper")
    two95 = mean_interval(r, confidence=0.95)
    two90 = mean_interval(r, confidence=0.90)
    rows = [
        ["thesis \"99%\"", "t(0.995, 5)", f"{two99.t:.4f}", f"{two99.half_width:.7f}",
         f"{two99.low:.6f}", f"{two99.high:.6f}", "(6.180031, 6.182049), +-0.001009"],
        ["thesis \"95%\"", "t(0.95, 5), one-sided", f"{one95.t:.4f}",
         f"{one95.half_width:.7f}", f"{two99.mean - one95.half_width:.6f}",
         f"{two99.mean + one95.half_width:.6f}", "(6.18054, 6.18154), t = 2.015"],
        ["the same, read correctly", "two-sided 90%", f"{two90.t:.4f}",
         f"{two90.half_width:.7f}", f"{two90.low:.6f}", f"{two90.high:.6f}", ""],
        ["true two-sided 95%", "t(0.975, 5)", f"{two95.t:.4f}", f"{two95.half_width:.7f}",
         f"{two95.low:.6f}", f"{two95.high:.6f}", "not printed"],
    ]
    head = (f"n = {two99.n}, mean = {two99.mean:.6f} (printed 6.18104), "
            f"s = {two99.std:.7f} (printed 0.000613)\n\n")
    return head + _table(["interval", "quantile", "t", "half-width", "low", "high",
                          "printed"], rows)


def table_4_1() -> str:
    rows = []
    for name, p in PRINTED_4_1.items():
        x = column("table_4_1_rectangle_results.csv", name)
        ours = mean_interval(x, confidence=0.95)
        theirs = mean_interval_from_summary(float(p["mean"]), float(p["std"]), x.size,
                                            confidence=0.95)
        rows.append([
            name,
            f"{ours.mean:.7f}" + ("" if agrees(ours.mean, p["mean"])
                                  else f" (printed {p['mean']})"),
            f"{ours.std:.7f}" + ("" if agrees(ours.std, p["std"])
                                 else f" (printed {p['std']})"),
            f"{ours.low:.7f} to {ours.high:.7f}",
            f"{p['low']} to {p['high']}",
            f"{theirs.low:.7f} to {theirs.high:.7f}",
        ])
    t = mean_interval(column("table_4_1_rectangle_results.csv", "DIAG1")).t
    head = f"n = 20, t(0.975, 19) = {t:.4f} (printed 2.093)\n\n"
    return head + _table(["column", "mean from the rows", "s from the rows",
                          "95% interval from the rows", "printed interval",
                          "from the printed mean and s"], rows)


def tables_4_2_4_3() -> str:
    rows = []
    for file, p in PRINTED_UPPER.items():
        x = column(file, "R")
        ours = mean_interval(x, confidence=0.95, side="upper")
        rounded_t = p["mean"] + round(ours.t, 3) * p["std"] / ours.n ** 0.5
        rows.append([
            "4.2 (cast)" if "cast" in file else "4.3 (tube)",
            f"{ours.mean:.7f}", f"{ours.std:.7f}", f"{ours.t:.4f}", f"{ours.high:.7f}",
            f"{rounded_t:.7f}", p["bound"],
            f"{int(np.sum(np.diff(x[1:]) < 0))} of {x.size - 2}",
        ])
    return _table(["table", "mean R", "s", "t(0.95, 17)", "upper bound (exact t)",
                   "with t = 1.740 and the printed mean, s", "printed",
                   "steps down in R from N = 4 to 20"], rows)


BLOCKS = {"table-3-2": table_3_2, "table-4-1": table_4_1, "tables-4-2-4-3": tables_4_2_4_3}


def block_pattern(name: str) -> re.Pattern:
    """The generated block `name` of the page, with its markers."""
    return re.compile(rf"<!-- generated:{name} -->\n(.*?)<!-- /generated:{name} -->", re.S)


def main() -> None:
    text = PAGE.read_text()
    for name, make in BLOCKS.items():
        body = make()
        pattern = block_pattern(name)
        if not pattern.search(text):
            raise SystemExit(f"{PAGE} has no block {name}")
        text = pattern.sub(lambda _m, b=body, n=name:
                           f"<!-- generated:{n} -->\n{b}\n<!-- /generated:{n} -->", text)
    PAGE.write_text(text)


if __name__ == "__main__":
    main()
