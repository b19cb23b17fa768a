"""What docs/index.md says exists, exists (issue 15, section 8: docs promise what is)."""

from __future__ import annotations

import re

from gmpc import geometry

from ._support import DOCS

_COLUMNS = ("least_squares", "minimum_zone", "maximum_inscribed", "minimum_circumscribed")


def test_index_methods_table_matches_the_registry():
    text = (DOCS / "index.md").read_text()
    block = text.split("<!-- methods:", 1)[1].split("\n\n", 1)[0]
    rows = [r for r in block.splitlines() if re.match(r"\| (line|plane|circle|sphere|"
                                                      r"cylinder) \|", r)]
    assert len(rows) == 5
    for row in rows:
        cells = [c.strip() for c in row.strip("|").split("|")]
        feature, marks, thesis = cells[0], cells[1:5], cells[5]
        claimed = {m for m, mark in zip(_COLUMNS, marks, strict=True) if mark == "yes"}
        claimed |= {t.strip("`") for t in thesis.split(",") if t.strip()}
        assert claimed == set(geometry.methods(feature)), feature
