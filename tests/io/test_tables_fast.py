"""Tables read column-wise by the C parser give what the line-by-line reader gives.

Every case is read twice, once the fast way (forced for small files) and once line by
line, and everything a caller can see is compared: names, rows, lines, text cells,
numeric columns and, for bad cells, the message naming the line.
"""

import re

import numpy as np
import pytest

import gmpc.io._readers as readers
from gmpc.errors import InvalidInputError
from gmpc.io import read_table

from .test_dialects import DIALECT_IDS, DIALECTS

TABLES = [
    "run,direction,x,y\n1,forward,0.5,1.25\n1,forward,1.5,2.5\n2,backward,3,4e-3\n",
    # comments and blank lines among the data: the lines are not consecutive
    "x;y\n# first\n1,5;2\n\n3,25;4  # trailing\n5;6\n",
    "Part: ring\nUnit: mm\nX\tY\tNOTE\n1\t2\tok\n3\t4\t\"a b\"\n",
    "a b c\n1 2 3\n  4   5   6\n",
    "x,x,y\n1,a,2\n3,b,4\n",  # a repeated name
    # cells that must not be read the fast way, and bad cells
    "x,y\n1,2\n3,1_0\n",
    "x;y\n1,5;2\n3,25,5;4\n",
    "x;y\n1,5;2\n3.5;4\n",
    "x,y\n1,2\n3,inf\n",
    "x,y\n1,2\n3,abc\n",
    "x,y\n1,2\n3,\n",
    "x,y\n1,2\n3\n",
    "x,y\n1,2\n3,4,5\n",
]


def _both(tmp_path, monkeypatch, text):
    p = tmp_path / "t.csv"
    p.write_text(text, encoding="utf-8")
    monkeypatch.setattr(readers, "C_PARSER_BYTES", 0)
    fast = _read(p)
    monkeypatch.setattr(readers, "_fast_columns", lambda text, d: None)
    slow = _read(p)
    return fast, slow


def _read(p):
    try:
        return read_table(p)
    except InvalidInputError as exc:
        return str(exc)


def _view(table):
    if isinstance(table, str):
        return table
    out = {"names": table.names, "len": len(table), "lines": table.lines,
           "rows": table.rows}
    for name in table.names:
        out["text " + name] = table.text_column(name)
        try:
            out["num " + name] = table.column(name).tolist()
        except InvalidInputError as exc:
            out["num " + name] = str(exc)
    return out


@pytest.mark.parametrize("text", DIALECTS + TABLES,
                         ids=DIALECT_IDS + [f"table{i}" for i in range(len(TABLES))])
def test_column_wise_and_line_by_line_tables_agree(tmp_path, monkeypatch, text):
    fast, slow = _both(tmp_path, monkeypatch, text)
    assert _view(fast) == _view(slow)
    if text in DIALECTS or text in TABLES[:4]:  # these the C parser reads itself
        assert fast._columns is not None and slow._columns is None


def test_a_large_table_is_read_column_wise_and_names_a_bad_cell(tmp_path):
    rows = [f"{i};forward;{i},125;{-i},5" for i in range(60_000)]
    p = tmp_path / "big.csv"
    p.write_text("RUN;DIRECTION;X;Y\n" + "\n".join(rows) + "\n", encoding="utf-8")
    assert p.stat().st_size > readers.C_PARSER_BYTES
    table = read_table(p)
    assert table._columns is not None  # the C parser read it
    assert table.text_column("direction")[-1] == "forward"
    np.testing.assert_array_equal(table.column("x")[[0, -1]], [0.125, 59_999.125])
    assert table.lines[-1] == 60_001
    rows[54_321] = "54321;forward;oops;1"
    p.write_text("RUN;DIRECTION;X;Y\n" + "\n".join(rows) + "\n", encoding="utf-8")
    with pytest.raises(InvalidInputError,
                       match=re.escape("line 54323: column 'X' holds 'oops'")):
        read_table(p).column("X")
