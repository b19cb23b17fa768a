"""Readers for point files and tables: CSV, TSV, whitespace text and ``.npy``.

Text files may start with a header row and may carry ``#`` comments anywhere. Every
bad value is reported with its file and line number.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import InvalidInputError

__all__ = ["read_points", "read_table", "Table"]

_SPLIT_WS = re.compile(r"\s+")


def _split(line: str, delimiter: str | None) -> list[str]:
    if delimiter is None:
        if "," in line:
            delimiter = ","
        elif "\t" in line:
            delimiter = "\t"
    if delimiter is None:
        return [t for t in _SPLIT_WS.split(line.strip()) if t]
    return [t.strip() for t in line.split(delimiter)]


def _delimiter_for(path: Path) -> str | None:
    suffix = path.suffix.lower()
    if suffix == ".csv":
        return ","
    if suffix in (".tsv", ".tab"):
        return "\t"
    return None


def _is_number(token: str) -> bool:
    try:
        float(token)
    except ValueError:
        return False
    return True


def _lines(path: Path):
    try:
        text = path.read_text(encoding="utf-8-sig")
    except FileNotFoundError:
        raise InvalidInputError(f"{path}: no such file.") from None
    except IsADirectoryError:
        raise InvalidInputError(f"{path}: is a directory, not a data file.") from None
    except UnicodeDecodeError:
        raise InvalidInputError(f"{path}: is not a UTF-8 text file.") from None
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.split("#", 1)[0].strip()
        if line:
            yield number, line


@dataclass
class Table:
    """Columns of a text table, with the line number of every row for messages.

    Attributes
    ----------
    path : str
        The file it was read from.
    names : list of str
        Column names, from the header row (or ``col1``, ``col2``, ... without one).
    rows : list of list of str
        The raw cells.
    lines : list of int
        The 1-based file line of each row.
    """

    path: str
    names: list[str]
    rows: list[list[str]] = field(repr=False)
    lines: list[int] = field(repr=False)

    def __len__(self) -> int:
        return len(self.rows)

    def column(self, name: str) -> np.ndarray:
        """Return a column as floats, naming the line of any non-numeric cell."""
        if name not in self.names:
            lowered = {n.lower(): n for n in self.names}
            if name.lower() in lowered:
                name = lowered[name.lower()]
            else:
                listed = ", ".join(repr(n) for n in self.names)
                raise InvalidInputError(
                    f"{self.path}: column {name!r} not found; the columns are {listed}."
                )
        j = self.names.index(name)
        out = np.empty(len(self.rows))
        for i, (row, line) in enumerate(zip(self.rows, self.lines, strict=True)):
            cell = row[j] if j < len(row) else ""
            try:
                value = float(cell)
            except ValueError:
                raise InvalidInputError(
                    f"{self.path}, line {line}: column {name!r} holds {cell!r}, "
                    "which is not a number."
                ) from None
            if not np.isfinite(value):
                raise InvalidInputError(
                    f"{self.path}, line {line}: column {name!r} holds {cell!r}, "
                    "which is not finite."
                )
            out[i] = value
        return out

    def text_column(self, name: str) -> list[str]:
        """Return a column's raw cells."""
        if name not in self.names:
            raise InvalidInputError(f"{self.path}: column {name!r} not found.")
        j = self.names.index(name)
        return [row[j] if j < len(row) else "" for row in self.rows]


def read_table(path: str | os.PathLike[str], *, delimiter: str | None = None) -> Table:
    """Read a delimited text table with a header row.

    Parameters
    ----------
    path : path-like
        A ``.csv``, ``.tsv`` or whitespace-separated text file.
    delimiter : str, optional
        Override the delimiter implied by the file name.
    """
    p = Path(path)
    delim = delimiter if delimiter is not None else _delimiter_for(p)
    names: list[str] | None = None
    rows: list[list[str]] = []
    lines: list[int] = []
    width = None
    for number, line in _lines(p):
        cells = _split(line, delim)
        if names is None:
            if all(_is_number(c) for c in cells):
                names = [f"col{i + 1}" for i in range(len(cells))]
            else:
                names = cells
                width = len(cells)
                continue
        if width is None:
            width = len(names)
        if len(cells) != width:
            raise InvalidInputError(
                f"{p}, line {number}: expected {width} columns, got {len(cells)}."
            )
        rows.append(cells)
        lines.append(number)
    if names is None:
        raise InvalidInputError(f"{p}: the file holds no data.")
    return Table(path=str(p), names=names, rows=rows, lines=lines)


def read_points(path: str | os.PathLike[str], *, columns: tuple[int, ...] | None = None,
                delimiter: str | None = None) -> np.ndarray:
    """Read points, one per row, from a text file or a ``.npy`` array.

    Parameters
    ----------
    path : path-like
        CSV, TSV or whitespace text (optional header row, ``#`` comments), or
        ``.npy``.
    columns : tuple of int, optional
        Which columns hold the coordinates; default all of them.
    delimiter : str, optional
        Override the delimiter implied by the file name.

    Returns
    -------
    numpy.ndarray
        Shape (n, d).

    Raises
    ------
    InvalidInputError
        For a missing file, a row of the wrong width or a cell that is not a finite
        number; the message names the file and the line.
    """
    p = Path(path)
    if p.suffix.lower() == ".npy":
        try:
            arr = np.load(p, allow_pickle=False)
        except FileNotFoundError:
            raise InvalidInputError(f"{p}: no such file.") from None
        except (ValueError, OSError) as exc:
            raise InvalidInputError(f"{p}: not a readable .npy array ({exc}).") from None
        arr = np.asarray(arr, dtype=np.float64)
        if arr.ndim != 2:
            raise InvalidInputError(f"{p}: the array must be 2-D, got shape {arr.shape}.")
        return arr[:, list(columns)] if columns is not None else arr
    delim = delimiter if delimiter is not None else _delimiter_for(p)
    values: list[list[float]] = []
    width = None
    header_seen = False
    for number, line in _lines(p):
        cells = _split(line, delim)
        if columns is not None:
            if max(columns) >= len(cells):
                raise InvalidInputError(
                    f"{p}, line {number}: expected at least {max(columns) + 1} columns, "
                    f"got {len(cells)}."
                )
            cells = [cells[c] for c in columns]
        nums = []
        bad = None
        for c in cells:
            try:
                v = float(c)
            except ValueError:
                bad = c
                break
            if not np.isfinite(v):
                raise InvalidInputError(
                    f"{p}, line {number}: {c!r} is not a finite number."
                )
            nums.append(v)
        if bad is not None:
            if not values and not header_seen:
                header_seen = True  # the first row may be a header
                continue
            raise InvalidInputError(f"{p}, line {number}: {bad!r} is not a number.")
        if width is None:
            width = len(nums)
        elif len(nums) != width:
            raise InvalidInputError(
                f"{p}, line {number}: expected {width} columns, got {len(nums)}."
            )
        values.append(nums)
    if not values:
        raise InvalidInputError(f"{p}: the file holds no points.")
    return np.array(values, dtype=np.float64)
