"""Dialect-neutral syntax: what every front end produces and the binder consumes.

A front end (AVAIL today, a DMIS subset later) turns text into a list of
:class:`Statement` nodes. A statement is ``[target =] MAJOR/MINOR; args``; the binder
looks the command up in the registry and decides what each argument means, so the
grammar stays tiny and knows no command.
"""

from __future__ import annotations

from typing import NamedTuple

from ._source import Span

__all__ = ["Ref", "Num", "Neg", "Text", "Label", "Op", "Arg", "Statement", "LOOP_INDEX"]

# Marker for ``NAME[]``: the index is the counter of the innermost loop.
LOOP_INDEX = -1

# The nodes are named tuples: a program of 10 000 statements builds some 50 000 of
# them, and tuples are several times cheaper to make than frozen dataclasses.


class Ref(NamedTuple):
    """A word with an optional index and field: ``TOP``, ``EL[]``, ``WID.SC2``, ``P[].X``.

    Attributes
    ----------
    base : str
        The word, upper-cased.
    index : int or None
        None for a plain name, :data:`LOOP_INDEX` for ``[]``, else the literal index.
    field : str or None
        The slot or component after the dot, upper-cased.
    span : Span
        The whole reference.
    """

    base: str
    index: int | None
    field: str | None
    span: Span

    @property
    def is_word(self) -> bool:
        """A bare word: a name, a keyword or a label."""
        return self.index is None and self.field is None

    def text(self) -> str:
        """The reference as written (canonical case)."""
        out = self.base
        if self.index is not None:
            out += "[]" if self.index == LOOP_INDEX else f"[{self.index}]"
        if self.field is not None:
            out += "." + self.field
        return out


class Num(NamedTuple):
    """A numeric literal."""

    value: float
    span: Span


class Neg(NamedTuple):
    """Unary minus on a number or a reference."""

    operand: Num | Ref
    span: Span


class Text(NamedTuple):
    """Free text in braces (it may span lines)."""

    value: str
    span: Span


class Label(NamedTuple):
    """A DMIS label: ``F(CIR1)``, ``FA(CIR1)``, ``T(T1)``, ``DAT(A)``, ``DID(OUT)``, ...

    Attributes
    ----------
    kind : str
        The label's kind, upper-cased: ``F``, ``FA``, ``T``, ``TA``, ``D``, ``DA``, ``S``,
        ``SA``, ``DID``, ``DAT``, ``V``, ...
    name : str
        What is in the brackets, upper-cased.
    span : Span
        The whole label.
    """

    kind: str
    name: str
    span: Span

    @property
    def base(self) -> str:
        """The label's name (what a jump or a label statement keys on)."""
        return self.name

    def text(self) -> str:
        """The label as written (canonical case)."""
        return f"{self.kind}({self.name})"


class Op(NamedTuple):
    """A DMIS expression: an operator or a function applied to operands.

    Attributes
    ----------
    op : str
        ``+ - * / **``, ``NEG``, a relation (``EQ NE LT LE GT GE``), a logical operator
        (``AND OR NOT``), ``()`` for brackets, or a function name (``SIN``, ``SQRT``...).
    args : tuple
        The operands.
    span : Span
        The whole expression.
    """

    op: str
    args: tuple
    span: Span


Arg = Ref | Num | Neg | Text | Label | Op


class Statement(NamedTuple):
    """One statement.

    Attributes
    ----------
    target : Ref or None
        What is left of ``=``.
    major, minor : str
        The command words, upper-cased (`minor` may be ``""``).
    args : tuple
        The arguments; an empty position (``LOOP/TIMES; 60,,``) is None.
    span : Span
        The first line of the statement, from its first character to the end of the line.
    command_span : Span
        ``MAJOR/MINOR``.
    last_line : int
        The last line it occupies (text in braces may span lines).
    """

    target: Ref | None
    major: str
    minor: str
    args: tuple[Arg | None, ...]
    span: Span
    command_span: Span
    last_line: int

    @property
    def command(self) -> str:
        """``MAJOR/MINOR``."""
        return f"{self.major}/{self.minor}"

    @property
    def line(self) -> int:
        """The first line."""
        return self.span.line
