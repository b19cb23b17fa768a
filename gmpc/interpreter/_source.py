"""Source files, positions and diagnostics, shared by every dialect and stage."""

from __future__ import annotations

import difflib
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import NamedTuple

from ..errors import ProgramRuntimeError, ProgramSyntaxError

__all__ = ["SourceFile", "Span", "Diagnostic", "did_you_mean", "render_diagnostics"]


class Span(NamedTuple):
    """A region of a source file: 1-based line and column; `end_column` is exclusive."""

    line: int
    column: int
    end_column: int


@dataclass(slots=True)
class SourceFile:
    """The text of a program and the name it is reported under."""

    text: str
    path: str | None = None
    lines: list[str] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        # Lines end at LF only, as the front ends count them (str.splitlines would also
        # break at form feeds and Unicode separators, and shift every later line).
        self.lines = self.text.split("\n")

    def line_text(self, line: int) -> str:
        """The text of a 1-based line, or '' past the end."""
        if 1 <= line <= len(self.lines):
            return self.lines[line - 1]
        return ""

    @property
    def name(self) -> str:
        """The path, or ``<program>`` for text given directly."""
        return self.path or "<program>"


@dataclass(frozen=True, slots=True)
class Diagnostic:
    """One finding about a program, with its position.

    Attributes
    ----------
    severity : str
        ``"error"`` or ``"warning"``.
    code : str
        A stable code: E00xx lexical and syntax, E01xx commands and arguments,
        E02xx names, slots and labels, E03xx blocks, loops and jumps, E04xx
        run-time; W0xxx warnings.
    message : str
        One sentence.
    span : Span
        Where it is.
    source_line : str
        The text of that line.
    path : str or None
        The program file.
    note : str or None
        A second line, for example where a block was opened.
    """

    severity: str
    code: str
    message: str
    span: Span
    source_line: str
    path: str | None = None
    note: str | None = None

    @property
    def line(self) -> int:
        """1-based line."""
        return self.span.line

    @property
    def column(self) -> int:
        """1-based column."""
        return self.span.column

    def render(self) -> str:
        """The diagnostic with its source line and a caret underline."""
        where = f"{self.path or '<program>'}:{self.line}:{self.column}"
        gutter = str(self.line)
        pad = " " * len(gutter)
        width = max(1, self.span.end_column - self.span.column)
        text = self.source_line.expandtabs(1)
        out = [
            f"{where}: {self.severity}[{self.code}]: {self.message}",
            f"{pad} |",
            f"{gutter} | {text}",
            f"{pad} | {' ' * (self.column - 1)}{'^' * width}",
        ]
        if self.note:
            out.append(f"{pad} = note: {self.note}")
        return "\n".join(out)

    def to_dict(self) -> dict[str, object]:
        """Plain data, for ``--json``."""
        return {"severity": self.severity, "code": self.code, "message": self.message,
                "path": self.path, "line": self.line, "column": self.column,
                "end_column": self.span.end_column, "note": self.note}

    def to_error(self, *, runtime: bool = False) -> ProgramSyntaxError | ProgramRuntimeError:
        """The exception that carries this diagnostic."""
        cls = ProgramRuntimeError if runtime else ProgramSyntaxError
        err = cls(self.message, line=self.line, column=self.column,
                  source_line=self.source_line, path=self.path, code=self.code)
        err.diagnostic = self  # type: ignore[attr-defined]
        return err


def render_diagnostics(diagnostics: Iterable[Diagnostic]) -> str:
    """Render several diagnostics, separated by blank lines."""
    return "\n\n".join(d.render() for d in diagnostics)


def did_you_mean(word: str, candidates: Iterable[str], cutoff: float = 0.6) -> str:
    """``"; did you mean X?"`` for the closest candidate, or ``""``."""
    match = difflib.get_close_matches(word, list(candidates), n=1, cutoff=cutoff)
    return f"; did you mean {match[0]}?" if match else ""
