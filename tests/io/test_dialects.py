"""Point files as CMMs and spreadsheets write them (issue 15, section 2).

The dialect comes from the content, never from the file name: each case below is
written under a misleading name (.csv for tab- or space-separated text).
"""

from __future__ import annotations

import re

import numpy as np
import pytest

from gmpc.errors import InvalidInputError
from gmpc.io import read_points, read_table

# The issue's own example: 2-D points on a circle of radius 10, tab-separated, no header.
TAB_NO_HEADER = "9.510565\t3.090170\n8.090170\t5.877853\n5.877853\t8.090170\n"
EXPECTED = [[9.510565, 3.090170], [8.090170, 5.877853], [5.877853, 8.090170]]


def _write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


DIALECTS = [
    TAB_NO_HEADER,
    TAB_NO_HEADER.replace("\t", " "),
    TAB_NO_HEADER.replace("\t", "   "),
    TAB_NO_HEADER.replace("\t", ";"),
    TAB_NO_HEADER.replace("\t", ","),
    TAB_NO_HEADER.replace("\t", ", "),
    # decimal commas, as European exports write them, with semicolons and with tabs
    TAB_NO_HEADER.replace(".", ",").replace("\t", ";"),
    TAB_NO_HEADER.replace(".", ","),
    # Windows and old-Mac line endings
    TAB_NO_HEADER.replace("\n", "\r\n"),
    TAB_NO_HEADER.replace("\n", "\r"),
    # quoted cells, as spreadsheets write them
    '"9,510565";"3,090170"\n"8,090170";"5,877853"\n"5,877853";"8,090170"\n',
]
DIALECT_IDS = ["tab", "space", "spaces", "semicolon", "comma", "comma-space",
               "semicolon-decimal-comma", "tab-decimal-comma", "crlf", "cr", "quoted"]


@pytest.mark.parametrize("text", DIALECTS, ids=DIALECT_IDS)
def test_every_dialect_reads_the_same_points(tmp_path, text):
    p = _write(tmp_path, "points.csv", text)
    np.testing.assert_array_equal(read_points(p), EXPECTED)


def test_header_detected_by_content_not_position(tmp_path):
    with_header = _write(tmp_path, "a.csv", "X;Y\n" + TAB_NO_HEADER.replace("\t", ";"))
    np.testing.assert_array_equal(read_points(with_header), EXPECTED)
    assert read_table(with_header).names == ["X", "Y"]
    # a headerless first row is data: the error lands on the line that is wrong
    bad = _write(tmp_path, "b.csv", "1.0\t2.0\n3.0\tfour\n")
    msg = (f"{bad}, line 2 ('3.0\\tfour'): field 2 ('four') is not a number; expected 2 "
           "numbers separated by tabs.")
    with pytest.raises(InvalidInputError, match=re.escape(msg)):
        read_points(bad)
    # a first row with a number in it is data too, not a header
    first = _write(tmp_path, "c.csv", "1.0,two\n3.0,4.0\n")
    with pytest.raises(InvalidInputError, match=re.escape(f"{first}, line 1 ('1.0,two')")):
        read_points(first)


def test_preamble_rule(tmp_path):
    # Lines before the data that are not the header are skipped: a part name, a date,
    # a unit line. The header is the line just before the data.
    text = ("Part: bracket 7\nOperator: K. Kim\nUnits: mm\nPt;X;Y;Z\n"
            "1;1,5;2,5;3,5\n2;4;5;6\n")
    p = _write(tmp_path, "export.txt", text)
    table = read_table(p)
    assert table.names == ["Pt", "X", "Y", "Z"] and table.lines == [5, 6]
    assert table.dialect.delimiter == ";" and table.dialect.decimal == ","
    np.testing.assert_array_equal(read_points(p, columns=("x", "y", "z")),
                                  [[1.5, 2.5, 3.5], [4, 5, 6]])
    # a preamble line that looks like data (a number in as many fields) is data
    looks = _write(tmp_path, "temp.txt", "Temperature 20.1\n1 2\n3 4\n")
    with pytest.raises(InvalidInputError, match=re.escape("line 1 ('Temperature 20.1')")):
        read_points(looks)


def test_explicit_delimiter(tmp_path):
    p = _write(tmp_path, "p.txt", "1|2\n3|4\n")
    np.testing.assert_array_equal(read_points(p, delimiter="|"), [[1, 2], [3, 4]])
    q = _write(tmp_path, "q.csv", TAB_NO_HEADER)
    np.testing.assert_array_equal(read_points(q, delimiter="tab"), EXPECTED)
    with pytest.raises(InvalidInputError, match=re.escape("the file holds no points; no "
                                                          "line separated by commas "
                                                          "holds a number.")):
        read_points(_write(tmp_path, "r.csv", "1;2\n3;4\n"), delimiter=",")
    with pytest.raises(InvalidInputError, match=re.escape("delimiter ('.') must be")):
        read_points(q, delimiter=".")


def test_columns_by_name_and_index(tmp_path):
    p = _write(tmp_path, "p.csv", "id,x,y,z\n1,10,20,30\n2,11,21,31\n")
    np.testing.assert_array_equal(read_points(p, columns=("x", "z")), [[10, 30], [11, 31]])
    np.testing.assert_array_equal(read_points(p, columns=(1, 3)), [[10, 30], [11, 31]])
    np.testing.assert_array_equal(read_points(p, columns=("X", 2)), [[10, 20], [11, 21]])
    msg = (f"columns ('w'): {p} has no column named 'w'; the columns are 'id', 'x', 'y', "
           "'z'.")
    with pytest.raises(InvalidInputError, match=re.escape(msg)):
        read_points(p, columns=("x", "w"))
    headerless = _write(tmp_path, "h.csv", "1,2\n3,4\n")
    with pytest.raises(InvalidInputError, match="the file has no header row"):
        read_points(headerless, columns=("x",))


def test_columns_out_of_range_is_a_clean_error(tmp_path):
    # issue 15, section 7: --columns 0,7 on a 2-column file raised IndexError
    p = _write(tmp_path, "two.csv", "1,2\n3,4\n")
    msg = f"columns ((0, 7)): column 7 does not exist; {p} has 2 columns, numbered 0 to 1."
    with pytest.raises(InvalidInputError, match=re.escape(msg)):
        read_points(p, columns=(0, 7))
    np.save(tmp_path / "two.npy", np.ones((3, 2)))
    with pytest.raises(InvalidInputError, match="column 7 does not exist"):
        read_points(tmp_path / "two.npy", columns=(0, 7))


def test_a_text_column_that_is_not_used_is_fine(tmp_path):
    p = _write(tmp_path, "p.csv", "name,x,y\nP1,1,2\nP2,3,4\n")
    np.testing.assert_array_equal(read_points(p, columns=("x", "y")), [[1, 2], [3, 4]])
    with pytest.raises(InvalidInputError, match=re.escape("field 1 ('P1') is not a number")):
        read_points(p)


def test_npy_edge_cases(tmp_path):
    # an empty file: EOFError before the fix
    (tmp_path / "empty.npy").write_bytes(b"")
    with pytest.raises(InvalidInputError, match="the file is empty, not a .npy array"):
        read_points(tmp_path / "empty.npy")
    # an empty array
    np.save(tmp_path / "none.npy", np.empty((0, 3)))
    with pytest.raises(InvalidInputError, match=re.escape("holds no points (shape (0, 3))")):
        read_points(tmp_path / "none.npy")
    # a structured array of real fields: its fields are the columns (TypeError before)
    rec = np.zeros(3, dtype=[("x", "f8"), ("y", "f4"), ("n", "i4")])
    rec["x"], rec["y"], rec["n"] = [1, 2, 3], [4, 5, 6], [7, 8, 9]
    np.save(tmp_path / "rec.npy", rec)
    np.testing.assert_array_equal(read_points(tmp_path / "rec.npy", columns=("x", "y")),
                                  [[1, 4], [2, 5], [3, 6]])
    bad = np.zeros(2, dtype=[("x", "f8"), ("label", "U4")])
    np.save(tmp_path / "bad.npy", bad)
    with pytest.raises(InvalidInputError, match=re.escape("field(s) 'label' are not")):
        read_points(tmp_path / "bad.npy")
    np.save(tmp_path / "flags.npy", np.ones((3, 2), dtype=bool))
    with pytest.raises(InvalidInputError, match="must hold real numbers, got dtype bool"):
        read_points(tmp_path / "flags.npy")
    np.save(tmp_path / "flat.npy", np.arange(3.0))
    with pytest.raises(InvalidInputError, match=re.escape("must be 2-D (one point per row), "
                                                          "got shape (3,)")):
        read_points(tmp_path / "flat.npy")
    np.save(tmp_path / "obj.npy", np.array([[1, None]], dtype=object), allow_pickle=True)
    with pytest.raises(InvalidInputError, match="not a readable .npy array"):
        read_points(tmp_path / "obj.npy")
    np.save(tmp_path / "inf.npy", np.array([[1.0, 2.0], [np.inf, 0.0]]))
    with pytest.raises(InvalidInputError, match="row 1 holds a value that is not finite"):
        read_points(tmp_path / "inf.npy")


def test_fast_and_careful_paths_agree(tmp_path, rng):
    # pandas' C parser reads clean files; the line-by-line reader finds the bad line. On
    # a clean file both must give the same float64 values, bit for bit.
    from gmpc.io._dialect import sniff
    from gmpc.io._readers import _fast, _lines, _sample, _slow, _text

    pts = rng.normal(size=(500, 3)) * 100
    lines = ["# CMM export", "Units: mm", "x;y;z"]
    lines += [";".join(f"{v:.9f}".replace(".", ",") for v in row) for row in pts]
    p = _write(tmp_path, "p.txt", "\n".join(lines) + "\n")
    text = _text(p)
    d = sniff(_sample(text))
    fast = _fast(p, d)
    slow = _slow(p, text, d, None)
    assert fast is not None
    np.testing.assert_array_equal(fast, slow)
    np.testing.assert_allclose(fast, pts, rtol=0, atol=5e-10)
    assert len(list(_lines(text))) == 502  # the comment line holds nothing


@pytest.fixture
def c_parser_always(monkeypatch):
    """Send every file, however small, through the C parser."""
    import gmpc.io._readers as readers

    monkeypatch.setattr(readers, "C_PARSER_BYTES", 0)
    return readers


@pytest.mark.parametrize("text", DIALECTS, ids=DIALECT_IDS)
def test_c_parser_reads_every_dialect(tmp_path, text, c_parser_always):
    from gmpc.io._dialect import sniff

    p = _write(tmp_path, "points.csv", "Part: ring 4\n# probe A0B0\n" + text)
    d = sniff(c_parser_always._sample(c_parser_always._text(p)))
    assert c_parser_always._fast(p, d) is not None  # the C parser did read it
    np.testing.assert_array_equal(read_points(p), EXPECTED)


@pytest.mark.parametrize(("text", "line"), [
    ("1,2\n3,4,5\n", "line 2 ('3,4,5'): 3 fields, expected 2"),
    ("1,2\n3,4\n5\n", "line 3 ('5'): 1 fields, expected 2"),
    ("1,2\n3,\n", "line 2 ('3,'): field 2 ('') is not a number"),
    ("1,2\n3,1_0\n", "line 2 ('3,1_0'): field 2 ('1_0') is not a number"),
    ("1,2\n3,inf\n", "line 2 ('3,inf'): field 2 ('inf') is not a finite number"),
    ("1;2,5\n3;4\n5;x\n", "line 3 ('5;x'): field 2 ('x') is not a number"),
    ("1 2\n3 4 # ok\n5 NA\n", "line 3 ('5 NA'): field 2 ('NA') is not a number"),
])
def test_c_parser_gives_the_bad_line_to_the_careful_reader(tmp_path, text, line,
                                                          c_parser_always):
    p = _write(tmp_path, "bad.csv", text)
    with pytest.raises(InvalidInputError, match=re.escape(f"{p}, {line}")):
        read_points(p)


def test_c_parser_reads_doubles_exactly(tmp_path, rng, c_parser_always):
    # 17 significant digits over the whole exponent range: each value read back is the
    # double written (Python's repr round-trips, so the text names one double exactly)
    pts = rng.standard_normal((3000, 3)) * 10.0 ** rng.integers(-300, 300, (3000, 3))
    body = "\n".join(",".join(repr(v) for v in row) for row in pts.tolist())
    p = _write(tmp_path, "exact.csv", "x,y,z\n" + body + "\n")
    np.testing.assert_array_equal(read_points(p), pts)


def test_a_large_file_takes_the_c_parser_and_still_names_its_bad_line(tmp_path,
                                                                     monkeypatch):
    import gmpc.io._readers as readers

    calls = []
    fast = readers._fast
    monkeypatch.setattr(readers, "_fast", lambda p, d: calls.append(fast(p, d)) or calls[-1])
    rows = [f"{i},125;{-i},5;{2 * i}" for i in range(60_000)]
    p = _write(tmp_path, "big.csv", "X;Y;Z\n" + "\n".join(rows) + "\n")
    assert p.stat().st_size > readers.C_PARSER_BYTES
    got = read_points(p)
    assert len(calls) == 1 and calls[0] is not None and got.shape == (60_000, 3)
    np.testing.assert_array_equal(got[-1], [59_999.125, -59_999.5, 119_998])
    rows[54_321] = "54321;oops;1"
    _write(tmp_path, "big.csv", "X;Y;Z\n" + "\n".join(rows) + "\n")
    with pytest.raises(InvalidInputError, match=re.escape("line 54323 ('54321;oops;1')")):
        read_points(p)


def test_sample_is_bounded_and_long_files_read(tmp_path):
    # the sniffer reads the first 200 lines; a bad line far below is still found
    rows = [f"{i},{2 * i}" for i in range(5000)]
    rows[4321] = "4321,oops"
    p = _write(tmp_path, "long.csv", "\n".join(rows) + "\n")
    with pytest.raises(InvalidInputError, match=re.escape("line 4322 ('4321,oops')")):
        read_points(p)
