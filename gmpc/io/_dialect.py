"""How a text table is written: its delimiter, decimal mark, header and preamble.

CMMs and spreadsheets write point files in many dialects: comma-, semicolon-, tab- or
space-separated, with a decimal comma in European exports, with or without a header,
often after a few lines of preamble (part name, date, unit). The dialect is found from
the content, never from the file name:

1. ``#`` starts a comment, to the end of the line; blank lines are skipped.
2. The delimiter is the one of tab, semicolon, comma and white space that splits the
   lines holding numbers (among the first 200) most consistently into one number of
   fields, two or more, with the most numbers among them (ties go to that order).
   The data's number of fields is the most common one of those lines.
3. With a semicolon, tab or white space, numbers may be written with a decimal comma
   (``9,510565``).
4. The data start at the first line with that number of fields that holds a number.
   The line just before it is the header if it has as many fields and none of them is
   a number. Every line before that is preamble, and is skipped.
5. From the first data line on, every line is data: a line with another number of
   fields is an error, quoted with its line number.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from ..errors import InvalidInputError

__all__ = ["Dialect", "sniff", "split", "parse_delimiter", "to_float", "delimiter_name",
           "SAMPLE_LINES"]

SAMPLE_LINES = 200
_CANDIDATES: tuple[str | None, ...] = ("\t", ";", ",", None)  # None: white space
_WS = re.compile(r"\s+")
_DECIMAL_COMMA = re.compile(r"[+-]?\d*,\d+(?:[eE][+-]?\d+)?")
_NAMES = {"\t": "tabs", ";": "semicolons", ",": "commas", None: "white space"}
_SPELLINGS = {"tab": "\t", "\\t": "\t", "\t": "\t", "semicolon": ";", ";": ";",
              "comma": ",", ",": ",", "space": None, "whitespace": None, " ": None,
              "auto": "auto"}


@dataclass(frozen=True, slots=True)
class Dialect:
    """The dialect found by :func:`sniff`.

    Attributes
    ----------
    delimiter : str or None
        The field separator; None for runs of white space.
    decimal : {".", ","}
        The decimal mark of the numbers.
    width : int
        The number of fields of a data line.
    names : tuple of str or None
        The header's fields, or None without a header.
    header_line, data_line : int or None
        The 1-based file lines of the header and of the first data line.
    """

    delimiter: str | None
    decimal: str
    width: int
    names: tuple[str, ...] | None
    header_line: int | None
    data_line: int | None

    def describe(self) -> str:
        """``numbers separated by semicolons, with a decimal comma``."""
        mark = ", with a decimal comma" if self.decimal == "," else ""
        return f"separated by {delimiter_name(self.delimiter)}{mark}"


def delimiter_name(delimiter: str | None) -> str:
    """How messages name a delimiter (``commas``, ``tabs``, ``'|'``)."""
    return _NAMES.get(delimiter, repr(delimiter))


def parse_delimiter(text: str | None, *, name: str = "delimiter") -> str | None | object:
    """A delimiter option: ``,``, ``;``, ``tab``, ``space`` or one other character.

    Returns the delimiter (None for white space), or the string ``"auto"`` for
    sniffing; the input None also means sniffing.
    """
    if text is None:
        return "auto"
    key = text.lower() if len(text) > 1 else text
    if key in _SPELLINGS:
        return _SPELLINGS[key]
    if len(text) == 1 and text not in "#\"'.0123456789+-eE\n\r":
        return text
    raise InvalidInputError(f"{name} ({text!r}) must be ',', ';', 'tab', 'space' or one "
                            "other character that cannot appear in a number.")


def split(line: str, delimiter: str | None) -> list[str]:
    """The fields of a line (stripped, a pair of surrounding double quotes removed)."""
    if delimiter is None:
        cells = _WS.split(line.strip())
    else:
        cells = [c.strip() for c in line.split(delimiter)]
    return [c[1:-1].strip() if len(c) >= 2 and c[0] == c[-1] == '"' else c for c in cells]


def to_float(cell: str, decimal: str) -> float | None:
    """The number in a cell, or None; with ``decimal=","`` a decimal comma is read."""
    if "_" in cell:  # Python reads "1_000" as 1000; no CMM or spreadsheet writes it
        return None
    if decimal == "," and "," in cell:
        if not _DECIMAL_COMMA.fullmatch(cell):
            return None
        cell = cell.replace(",", ".")
    try:
        return float(cell)
    except ValueError:
        return None


def _score(lines: list[tuple[int, str]], delimiter: str | None):
    """(width, score, decimal) of splitting the sample with `delimiter`."""
    rows = [split(t, delimiter) for _, t in lines]
    decimal = "."
    if delimiter != ",":
        cells = [c for r in rows for c in r]
        if any(_DECIMAL_COMMA.fullmatch(c) for c in cells) and not any(
                "." in c and to_float(c, ".") is not None for c in cells):
            decimal = ","
    numeric = [r for r in rows if any(to_float(c, decimal) is not None for c in r)]
    pool = numeric or rows
    widths = [len(r) for r in pool]
    # the most common width of the lines that hold numbers; a tie goes to the first
    width = max(dict.fromkeys(widths), key=widths.count)
    same = [r for r in pool if len(r) == width]
    cells = sum(len(r) for r in same)
    share = sum(to_float(c, decimal) is not None for r in same for c in r) / max(1, cells)
    return width, (width >= 2, bool(numeric), len(same) / len(pool), share), decimal


def sniff(lines: list[tuple[int, str]], *, delimiter: str | None | object = "auto",
          path: str = "the file") -> Dialect:
    """Find the dialect of a sample of (line number, text) pairs, comments removed.

    Parameters
    ----------
    lines : list of (int, str)
        The first lines of the file that hold anything but a comment.
    delimiter : str, None or "auto"
        A delimiter given by the user (None: white space), or "auto" to sniff it.
    path : str
        The file, for messages.
    """
    if not lines:
        raise InvalidInputError(f"{path}: the file holds no data.")
    candidates = _CANDIDATES if delimiter == "auto" else (delimiter,)
    best = None
    for cand in candidates:
        width, score, decimal = _score(lines, cand)  # type: ignore[arg-type]
        if best is None or score > best[2]:
            best = (cand, width, score, decimal)
    cand, width, _, decimal = best
    header_line = data_line = None
    names = None
    previous: tuple[int, list[str]] | None = None
    for number, text in lines:
        cells = split(text, cand)
        if len(cells) == width and any(to_float(c, decimal) is not None for c in cells):
            data_line = number
            break
        previous = (number, cells) if len(cells) == width else None
    if previous is not None and data_line is not None:
        header_line, names = previous[0], tuple(previous[1])
    return Dialect(delimiter=cand, decimal=decimal, width=width, names=names,
                   header_line=header_line, data_line=data_line)
