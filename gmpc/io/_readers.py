"""Readers for point files and tables: delimited text in any common dialect, ``.npy``.

The dialect (delimiter, decimal mark, header, preamble) is found from the content, by
the rules of :mod:`gmpc.io._dialect`. Every bad value is reported with its file and
line, the line itself and what was expected there.
"""

from __future__ import annotations

import io
import os
import warnings
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from ..errors import InvalidInputError
from ._dialect import SAMPLE_LINES, Dialect, parse_delimiter, sniff, split, to_float

__all__ = ["read_points", "read_table", "Table"]

PathLike = str | os.PathLike[str]
Columns = Sequence[int | str] | None


@contextmanager
def _opening(path: Path) -> Iterator[None]:
    """Turn a missing file or a folder into a one-line error naming the file."""
    try:
        yield
    except FileNotFoundError:
        raise InvalidInputError(f"{path}: no such file.") from None
    except IsADirectoryError:
        raise InvalidInputError(f"{path}: is a directory, not a data file.") from None


def _text(path: Path) -> str:
    with _opening(path):
        try:
            text = path.read_text(encoding="utf-8-sig")
        except UnicodeDecodeError:
            raise InvalidInputError(f"{path}: is not a UTF-8 text file.") from None
    # CR LF (Windows) and a lone CR (old Mac exports) both end a line
    if "\r" in text:
        text = text.replace("\r\n", "\n").replace("\r", "\n")
    return text


def _lines(text: str) -> Iterator[tuple[int, str]]:
    """(1-based line number, text without its comment) of every non-blank line."""
    # StringIO yields the lines one at a time: sampling a large file splits little of it
    for number, raw in enumerate(io.StringIO(text), start=1):
        line = raw.split("#", 1)[0].strip()
        if line:
            yield number, line


def _sample(text: str) -> list[tuple[int, str]]:
    out = []
    for item in _lines(text):
        out.append(item)
        if len(out) >= SAMPLE_LINES:
            break
    return out


def _head(path: Path) -> str:
    """The file's first lines, enough for the sniffer (its first 200 lines with data)."""
    kept, found = [], 0
    with _opening(path):
        try:
            with open(path, encoding="utf-8-sig", newline=None) as fh:
                for raw in fh:
                    kept.append(raw)
                    if raw.split("#", 1)[0].strip():
                        found += 1
                        if found >= SAMPLE_LINES:
                            break
        except UnicodeDecodeError:
            raise InvalidInputError(f"{path}: is not a UTF-8 text file.") from None
    return "".join(kept)


def _short(line: str, limit: int = 60) -> str:
    return line if len(line) <= limit else line[:limit - 3] + "..."


def _where(path: Path, number: int, line: str) -> str:
    return f"{path}, line {number} ({_short(line)!r})"


class Table:
    """Columns of a text table, with the line number of every row for messages.

    Attributes
    ----------
    path : str
        The file it was read from.
    names : list of str
        Column names, from the header row (or ``col1``, ``col2``, ... without one).
    rows : list of list of str
        The raw cells (built on first use when the table was read column-wise).
    lines : list of int
        The 1-based file line of each row.
    dialect : Dialect
        How the file is written (delimiter, decimal mark, header).
    """

    __slots__ = ("path", "names", "dialect", "_rows", "_lines", "_columns", "_text")

    def __init__(self, path: str, names: list[str], rows: list[list[str]] | None = None,
                 lines: Sequence[int] | None = None, dialect: Dialect | None = None, *,
                 columns: list[np.ndarray] | None = None, text: str | None = None) -> None:
        if (rows is None) == (columns is None):
            raise TypeError("Table needs exactly one of rows and columns")
        self.path = path
        self.names = names
        self.dialect = dialect
        self._rows = rows
        # column-wise: float64 arrays for the columns of numbers, stripped text for the
        # rest; the file's text is kept to give a number column's cells as written
        self._columns = columns
        self._text = text
        n = len(rows) if rows is not None else len(columns[0]) if columns else 0
        self._lines = list(range(1, n + 1)) if lines is None else lines

    def __repr__(self) -> str:
        return f"Table(path={self.path!r}, names={self.names!r})"

    @property
    def rows(self) -> list[list[str]]:
        if self._rows is None:
            cells = (self._cells(j) for j in range(len(self.names)))
            self._rows = [list(r) for r in zip(*cells, strict=True)]
        return self._rows

    @property
    def lines(self) -> list[int]:
        if not isinstance(self._lines, list):
            self._lines = list(self._lines)
        return self._lines

    def __len__(self) -> int:
        return len(self._rows) if self._rows is not None else len(self._lines)

    def index(self, name: str) -> int:
        """The position of column `name` (exact, else ignoring case)."""
        if name in self.names:
            return self.names.index(name)
        lowered = [n.lower() for n in self.names]
        if name.lower() in lowered:
            return lowered.index(name.lower())
        listed = ", ".join(repr(n) for n in self.names)
        raise InvalidInputError(f"{self.path}: column {name!r} not found; the columns are "
                                f"{listed}.")

    def column(self, name: str) -> np.ndarray:
        """Return a column as floats, naming the line of any non-numeric cell."""
        j = self.index(name)
        name = self.names[j]
        decimal = self.dialect.decimal if self.dialect is not None else "."
        if self._columns is not None:
            col = self._columns[j]
            fast = (col.copy() if np.isfinite(col).all() else None) if col.dtype.kind == "f" \
                else _numeric(col, decimal)
            if fast is not None:
                return fast
        out = np.empty(len(self))
        for i, (cell, line) in enumerate(zip(self.text_column(name), self.lines,
                                             strict=True)):
            value = to_float(cell, decimal)
            if value is None:
                raise InvalidInputError(
                    f"{self.path}, line {line}: column {name!r} holds {cell!r}, "
                    "which is not a number."
                )
            if not np.isfinite(value):
                raise InvalidInputError(
                    f"{self.path}, line {line}: column {name!r} holds {cell!r}, "
                    "which is not finite."
                )
            out[i] = value
        return out

    def text_column(self, name: str) -> list[str]:
        """Return a column's raw cells."""
        return self._cells(self.index(name))

    def _cells(self, j: int) -> list[str]:
        if self._columns is not None:
            col = self._columns[j]
            if col.dtype.kind == "f":
                col = np.char.strip(_c_read(self._text, self.dialect, dtype=str,
                                            usecols=[j])[j].to_numpy(dtype=str))
            return col.tolist()
        return [row[j] if j < len(row) else "" for row in self._rows]


def _numeric(cells: np.ndarray, decimal: str) -> np.ndarray | None:
    """The cells as finite floats in one vectorised pass, or None to look cell by cell.

    None whenever a cell might be read differently from :func:`to_float` (underscores,
    a doubtful decimal comma) or is bad, so that the slow path names its line.
    """
    if cells.size == 0 or np.char.find(cells, "_").max() >= 0:
        return None
    if decimal == ",":
        commas = np.char.count(cells, ",")
        if commas.max() > 1 or (np.char.endswith(cells, ",") & (commas > 0)).any() or (
                (commas > 0) & (np.char.find(cells, ".") >= 0)).any():
            return None
        cells = np.char.replace(cells, ",", ".")
    try:
        values = cells.astype(np.float64)
    except ValueError:
        return None
    return values if np.isfinite(values).all() else None


def _rows(path: Path, text: str, d: Dialect) -> tuple[list[list[str]], list[int]]:
    rows: list[list[str]] = []
    numbers: list[int] = []
    if d.data_line is None:
        return rows, numbers
    for number, line in _lines(text):
        if number < d.data_line:
            continue
        cells = split(line, d.delimiter)
        if len(cells) != d.width:
            raise InvalidInputError(
                f"{_where(path, number, line)}: {len(cells)} fields, expected {d.width} "
                f"{d.describe()} (as on line {d.data_line})."
            )
        rows.append(cells)
        numbers.append(number)
    return rows, numbers


def read_table(path: PathLike, *, delimiter: str | None = None) -> Table:
    """Read a delimited text table, its dialect found from the content.

    Parameters
    ----------
    path : path-like
        Comma-, semicolon-, tab- or space-separated text, with an optional header
        row, preamble lines and ``#`` comments (see :mod:`gmpc.io`).
    delimiter : str, optional
        ``","``, ``";"``, ``"tab"``, ``"space"`` or another single character, instead
        of sniffing it.
    """
    p = Path(path)
    delim = parse_delimiter(delimiter)
    text = _text(p)
    d = sniff(_sample(text), delimiter=delim, path=str(p))
    names = list(d.names) if d.names is not None else [f"col{i + 1}"
                                                       for i in range(d.width)]
    columns = _fast_columns(text, d) if len(text) >= C_PARSER_BYTES else None
    if columns is not None:
        return Table(path=str(p), names=names, lines=_data_lines(text, d, len(columns[0])),
                     dialect=d, columns=columns, text=text)
    rows, numbers = _rows(p, text, d)
    if not rows:
        raise InvalidInputError(f"{p}: the file holds no data rows (only a header, "
                                "preamble or comments).")
    return Table(path=str(p), names=names, rows=rows, lines=numbers, dialect=d)


def _fast_columns(text: str, d: Dialect) -> list[np.ndarray] | None:
    """Every column by pandas' C parser, or None to go line by line.

    The columns that are numbers in the sniffed sample are parsed to float64 exactly;
    the others are kept as stripped text. Only a table that the line-by-line reader
    would take as it is comes back: a later cell that is not a number, or a row with
    too many fields, makes pandas fail; one with too few fields shows as an empty last
    cell. Either sends the whole file the slow way, where the line is named.
    """
    if d.data_line is None:
        return None
    sample = [split(line, d.delimiter) for number, line in _sample(text)
              if number >= d.data_line]
    numeric = [all(to_float(row[k], d.decimal) is not None for row in sample
                   if k < len(row)) for k in range(d.width)]
    frame = _c_read(text, d, dtype={k: np.float64 if numeric[k] else str
                                    for k in range(d.width)})
    if frame is None or len(frame) == 0 or frame.shape[1] != d.width:
        return None
    columns = [frame[k].to_numpy(dtype=np.float64) if numeric[k]
               else np.char.strip(frame[k].to_numpy(dtype=str)) for k in range(d.width)]
    last = columns[-1]
    if last.dtype.kind == "U" and (last == "").any():
        return None
    # a double quote the C parser kept (inside a field) is the slow path's job
    if any(c.dtype.kind == "U" and np.char.startswith(c, '"').any() for c in columns):
        return None
    return columns


def _c_read(text: str, d: Dialect, *, dtype, usecols=None):
    """The data rows of `text` by pandas' C parser (None where it fails)."""
    import pandas as pd

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            return pd.read_csv(
                io.StringIO(text), sep=r"\s+" if d.delimiter is None else d.delimiter,
                engine="c", header=None, names=list(range(d.width)), index_col=False,
                skiprows=d.data_line - 1, comment="#", quotechar='"', dtype=dtype,
                na_filter=False, skip_blank_lines=True, decimal=d.decimal,
                usecols=usecols, **_c_parser_options())
    except (ValueError, OverflowError):  # pandas' ParserError is a ValueError
        return None


def _data_lines(text: str, d: Dialect, n: int) -> Sequence[int]:
    """The file line of each of the n data rows."""
    first = d.data_line
    body = text.count("\n", _offset_of_line(text, first)) + (not text.endswith("\n"))
    if body == n:  # no blank or comment lines among the data
        return range(first, first + n)
    return [number for number, _ in _lines(text) if number >= first]


def _offset_of_line(text: str, number: int) -> int:
    at = 0
    for _ in range(number - 1):
        at = text.index("\n", at) + 1
    return at


def _select(columns: Columns, names: Sequence[str] | None, width: int, path: Path
            ) -> list[int] | None:
    """Column positions from indices or header names."""
    if columns is None:
        return None
    if isinstance(columns, str | bytes) or not isinstance(columns, Sequence) or \
            len(columns) == 0:
        raise InvalidInputError(f"columns must be a non-empty sequence of column numbers "
                                f"or names, got {columns!r}.")
    out = []
    lowered = [n.lower() for n in names] if names is not None else None
    for c in columns:
        if isinstance(c, bool) or not isinstance(c, int | np.integer | str):
            raise InvalidInputError(f"columns must hold column numbers or names, got "
                                    f"{c!r}.")
        if isinstance(c, str):
            if lowered is None or c.lower() not in lowered:
                have = ("the columns are " + ", ".join(repr(n) for n in names)
                        if names is not None else "the file has no header row")
                raise InvalidInputError(f"columns ({c!r}): {path} has no column named "
                                        f"{c!r}; {have}.")
            out.append(lowered.index(c.lower()))
            continue
        c = int(c)
        if not 0 <= c < width:
            raise InvalidInputError(f"columns ({tuple(columns)!r}): column {c} does not "
                                    f"exist; {path} has {width} column"
                                    f"{'s' * (width != 1)}, numbered 0 to {width - 1}.")
        out.append(c)
    return out


def _npy(p: Path, columns: Columns) -> np.ndarray:
    with _opening(p):
        try:
            arr = np.load(p, allow_pickle=False)
        except EOFError:
            raise InvalidInputError(f"{p}: the file is empty, not a .npy array.") from None
        except (FileNotFoundError, IsADirectoryError):
            raise
        except (ValueError, OSError) as exc:
            raise InvalidInputError(f"{p}: not a readable .npy array ({exc}).") from None
    if not isinstance(arr, np.ndarray):
        raise InvalidInputError(f"{p}: holds an archive of arrays, not one array.")
    names = None
    if arr.dtype.names is not None:  # a structured array: one field per coordinate
        names = list(arr.dtype.names)
        bad = [n for n in names if arr.dtype[n].shape != () or
               arr.dtype[n].kind not in "iuf"]
        if bad or arr.ndim != 1:
            raise InvalidInputError(
                f"{p}: a structured array must be 1-D with one real number per field; "
                f"field(s) {', '.join(map(repr, bad)) or 'all'} are not, shape "
                f"{arr.shape}.")
        arr = np.column_stack([arr[n].astype(np.float64) for n in names]) if len(arr) \
            else np.empty((0, len(names)))
    elif arr.dtype.kind not in "iuf":
        raise InvalidInputError(f"{p}: the array must hold real numbers, got dtype "
                                f"{arr.dtype}.")
    arr = np.asarray(arr, dtype=np.float64)
    if arr.ndim != 2:
        raise InvalidInputError(f"{p}: the array must be 2-D (one point per row), got "
                                f"shape {arr.shape}.")
    if arr.shape[0] == 0:
        raise InvalidInputError(f"{p}: the array holds no points (shape {arr.shape}).")
    bad_rows = np.flatnonzero(~np.isfinite(arr).all(axis=1))
    if bad_rows.size:
        raise InvalidInputError(f"{p}: row {bad_rows[0]} holds a value that is not "
                                "finite.")
    cols = _select(columns, names, arr.shape[1], p)
    return arr[:, cols] if cols is not None else arr


# Below this size the line-by-line reader is quick and spares the C parser's import.
C_PARSER_BYTES = 1 << 20


def _c_parser_options() -> dict:
    """The options that make pandas read float64 values exactly (round trip)."""
    import pandas as pd

    major, minor = (int(part) for part in pd.__version__.split(".")[:2])
    # pandas 3.1 parses every float correctly rounded and deprecates the option
    return {} if (major, minor) >= (3, 1) else {"float_precision": "round_trip"}


def _fast(p: Path, d: Dialect) -> np.ndarray | None:
    """All data rows by pandas' C parser, or None if any row needs a closer look.

    The sniffed dialect is handed over whole: the delimiter, the decimal mark, the
    lines to skip (preamble and header) and the number of fields. A ragged row, a cell
    that is not a number or one that is not finite makes it give up; the line-by-line
    reader then names the line.
    """
    import pandas as pd

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            frame = pd.read_csv(
                p, sep=r"\s+" if d.delimiter is None else d.delimiter, engine="c",
                header=None, names=list(range(d.width)), index_col=False,
                skiprows=d.data_line - 1, comment="#", decimal=d.decimal, quotechar='"',
                dtype=np.float64, encoding="utf-8-sig", skip_blank_lines=True,
                **_c_parser_options())
    except (ValueError, OverflowError):  # pandas' ParserError is a ValueError
        return None
    arr = frame.to_numpy(dtype=np.float64)
    if arr.ndim != 2 or arr.shape[1] != d.width or not np.isfinite(arr).all():
        return None
    return arr


def _slow(p: Path, text: str, d: Dialect, cols: list[int] | None) -> np.ndarray:
    """Row by row, naming the first bad line."""
    rows, numbers = _rows(p, text, d)
    out = np.empty((len(rows), d.width if cols is None else len(cols)))
    use = range(d.width) if cols is None else cols
    for i, (cells, number) in enumerate(zip(rows, numbers, strict=True)):
        for k, j in enumerate(use):
            value = to_float(cells[j], d.decimal)
            if value is None or not np.isfinite(value):
                line = dict(_lines(text))[number]
                what = "not a number" if value is None else "not a finite number"
                raise InvalidInputError(
                    f"{_where(p, number, line)}: field {j + 1} ({cells[j]!r}) is {what}; "
                    f"expected {d.width} numbers {d.describe()}.")
            out[i, k] = value
    return out


def read_points(path: PathLike, *, columns: Columns = None,
                delimiter: str | None = None) -> np.ndarray:
    """Read points, one per row, from a text file or a ``.npy`` array.

    Parameters
    ----------
    path : path-like
        Comma-, semicolon-, tab- or space-separated text (decimal commas with
        semicolons, tabs or spaces; an optional header, preamble lines and ``#``
        comments, see :mod:`gmpc.io`), or ``.npy`` (a 2-D array of reals, or a
        structured array with one real field per coordinate).
    columns : sequence of int or str, optional
        Which columns hold the coordinates: 0-based numbers, or names from the
        header (or the fields of a structured array); default all of them.
    delimiter : str, optional
        ``","``, ``";"``, ``"tab"``, ``"space"`` or another single character, instead
        of sniffing it.

    Returns
    -------
    numpy.ndarray
        Shape (n, d), float64.

    Raises
    ------
    InvalidInputError
        For a missing file, a row of the wrong width or a cell that is not a finite
        number; the message names the file and the line and quotes the line.
    """
    p = Path(path)
    if p.suffix.lower() == ".npy":
        if delimiter is not None:
            raise InvalidInputError(f"delimiter ({delimiter!r}) applies to text files, "
                                    f"not to the .npy array {p}.")
        return _npy(p, columns)
    delim = parse_delimiter(delimiter)
    d = sniff(_sample(_head(p)), delimiter=delim, path=str(p))
    if d.data_line is None:
        raise InvalidInputError(f"{p}: the file holds no points; no line "
                                f"{d.describe()} holds a number.")
    cols = _select(columns, d.names, d.width, p)
    arr = _fast(p, d) if p.stat().st_size >= C_PARSER_BYTES else None
    if arr is None:  # read it line by line to name the line at fault
        arr = _slow(p, _text(p), d, cols)
    elif cols is not None:
        arr = arr[:, cols]
    return np.ascontiguousarray(arr)
