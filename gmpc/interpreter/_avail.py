"""The AVAIL front end: a hand-written lexer and statement parser.

The grammar (one statement per line; text in braces may span lines)::

    statement := [target "="] WORD "/" [WORD | DIGITWORD] ";" [args]
    target    := ref
    args      := [arg] {"," [arg]}              (empty positions are allowed)
    arg       := ["-"] (NUMBER | ref) | DIGITWORD | TEXT
    ref       := WORD ["[" [NUMBER] "]"] ["." WORD]
    comment   := a line whose first non-blank character is "!"

Lexical choices, each forced by the thesis's programs: major words, minor words,
names and keywords are one WORD token, and the parser's position decides which is
which (``VERSION/NUMBER``, a variable called ``TEXT``); words may start with a digit
(``GEOMETRIC/2D_LINE``, ``DISTANCE/2D``) but an exponent is a number (``1E5``);
numbers are never signed, so ``-PROBE.SC1`` and ``-2`` are unary minus; the dot of
``WID.SC2`` is its own token. Case is not significant outside braces.
"""

from __future__ import annotations

import re

from ._source import Diagnostic, SourceFile, Span
from ._syntax import LOOP_INDEX, Arg, Neg, Num, Ref, Statement, Text

__all__ = ["parse_avail"]

_TOKEN = re.compile(
    r"""
     (?P<COMMENT>^[ \t]*![^\n]*)
    |(?P<NL>\n)
    |(?P<WS>[ \t\r\f\v]+)
    |(?P<TEXT>\{[^}]*\})
    |(?P<OPEN>\{)
    |(?P<NUMBER>(?:\d+\.\d*|\.\d+|\d+)(?:[eE][+-]?\d+)?(?![A-Za-z0-9_.]))
    |(?P<DWORD>\d+[A-Za-z_][A-Za-z0-9_]*)
    |(?P<MALFORMED>\d[A-Za-z0-9_.]*)
    |(?P<WORD>[A-Za-z_][A-Za-z0-9_]*)
    |(?P<PUNCT>[=/;,.\-\[\]])
    |(?P<BAD>.)
    """,
    re.M | re.X,
)

# Token tuples: (kind, value, line, column, end_column).
_KIND, _VALUE, _LINE, _COL, _END = range(5)


class _ParseError(Exception):
    def __init__(self, code: str, message: str, line: int, col: int, end: int) -> None:
        super().__init__(message)
        self.code = code
        self.message = message
        self.line = line
        self.col = col
        self.end = end


def _describe(tok: tuple | None) -> str:
    if tok is None:
        return "the end of the statement"
    kind, value = tok[_KIND], tok[_VALUE]
    if kind == "PUNCT":
        return f"'{value}'"
    if kind == "NUMBER":
        return f"the number {value}"
    if kind == "TEXT":
        return "text in braces"
    return value


def _text_value(raw: str) -> str:
    lines = raw[1:-1].split("\n")
    if len(lines) == 1:
        return lines[0].strip()
    if not lines[0].strip():
        lines = lines[1:]
    if lines and not lines[-1].strip():
        lines = lines[:-1]
    return "\n".join(ln.rstrip() for ln in lines)


class _Parser:
    __slots__ = ("toks", "i", "n", "source")

    def __init__(self, toks: list[tuple], source: SourceFile) -> None:
        self.source = source
        self.toks = toks
        self.i = 0
        self.n = len(toks)

    def peek(self) -> tuple | None:
        return self.toks[self.i] if self.i < self.n else None

    def fail(self, message: str, tok: tuple | None = None, code: str = "E0004") -> None:
        tok = tok if tok is not None else self.peek()
        if tok is None:
            last = self.toks[-1]
            raise _ParseError(code, message, last[_LINE], last[_END], last[_END] + 1)
        if tok[_KIND] == "BAD":
            ch = tok[_VALUE]
            hint = ""
            if ch == "!":
                hint = "; a comment must start its own line"
            elif ch == "}":
                hint = "; there is no '{' for it to close"
            elif ch in "*+()":
                hint = "; arithmetic is written with CALCULATION/ statements"
            raise _ParseError("E0001", f"unexpected character {ch!r}{hint}",
                              tok[_LINE], tok[_COL], tok[_END])
        if tok[_KIND] == "MALFORMED":
            raise _ParseError("E0002", f"malformed number {tok[_VALUE]!r}",
                              tok[_LINE], tok[_COL], tok[_END])
        raise _ParseError(code, message, tok[_LINE], tok[_COL], tok[_END])

    def expect_punct(self, ch: str, after: str) -> tuple:
        tok = self.peek()
        if tok is None or tok[_KIND] != "PUNCT" or tok[_VALUE] != ch:
            self.fail(f"expected '{ch}' after {after}, found {_describe(tok)}")
        self.i += 1
        return tok

    def is_punct(self, ch: str) -> bool:
        tok = self.peek()
        return tok is not None and tok[_KIND] == "PUNCT" and tok[_VALUE] == ch

    def ref(self) -> Ref:
        first = self.toks[self.i]
        self.i += 1
        last = first
        index = None
        field = None
        if self.is_punct("["):
            self.i += 1
            tok = self.peek()
            if tok is not None and tok[_KIND] == "NUMBER":
                value = float(tok[_VALUE])
                if not value.is_integer() or value < 1:
                    self.fail(f"an array index must be a positive whole number, got "
                              f"{tok[_VALUE]}", tok)
                index = int(value)
                self.i += 1
            else:
                index = LOOP_INDEX
            last = self.expect_punct("]", f"{first[_VALUE]}[")
        if self.is_punct("."):
            self.i += 1
            tok = self.peek()
            if tok is None or tok[_KIND] != "WORD":
                self.fail(f"expected a slot or component such as SC1 or X after "
                          f"'{first[_VALUE]}.', found {_describe(tok)}", tok)
            field = tok[_VALUE].upper()
            last = tok
            self.i += 1
        return Ref(first[_VALUE].upper(), index, field,
                   Span(first[_LINE], first[_COL], last[_END]))

    def operand(self, minus: tuple | None) -> Arg:
        tok = self.peek()
        kind = tok[_KIND] if tok is not None else None
        if kind == "NUMBER":
            self.i += 1
            node: Arg = Num(float(tok[_VALUE]), Span(tok[_LINE], tok[_COL], tok[_END]))
        elif kind == "WORD":
            node = self.ref()
        elif kind == "DWORD" and minus is None:
            self.i += 1
            return Ref(tok[_VALUE].upper(), None, None, Span(tok[_LINE], tok[_COL], tok[_END]))
        elif kind == "TEXT" and minus is None:
            self.i += 1
            return Text(_text_value(tok[_VALUE]), Span(tok[_LINE], tok[_COL], tok[_END]))
        else:
            what = "a number or a name after '-'" if minus else "an argument"
            self.fail(f"expected {what}, found {_describe(tok)}", tok)
        if minus is not None:
            return Neg(node, Span(minus[_LINE], minus[_COL], node.span.end_column))
        return node

    def args(self) -> tuple[Arg | None, ...]:
        out: list[Arg | None] = []
        expect_arg = True
        while self.i < self.n:
            tok = self.toks[self.i]
            if tok[_KIND] == "PUNCT" and tok[_VALUE] == ",":
                if expect_arg:
                    out.append(None)
                expect_arg = True
                self.i += 1
                continue
            if not expect_arg:
                prev = self.toks[self.i - 1]
                hint = ""
                if tok[_KIND] == "WORD" and prev[_KIND] == "WORD":
                    hint = "; a name cannot contain a space"
                self.fail(f"expected ',' between arguments, found {_describe(tok)}{hint}",
                          tok)
            minus = None
            if tok[_KIND] == "PUNCT" and tok[_VALUE] == "-":
                minus = tok
                self.i += 1
            out.append(self.operand(minus))
            expect_arg = False
        if expect_arg and out:
            out.append(None)
        return tuple(out)

    def statement(self) -> Statement:
        first = self.toks[0]
        if first[_KIND] != "WORD":
            self.fail("a statement must start with a name or a command word, found "
                      f"{_describe(first)}", first)
        target = None
        nxt = self.toks[1] if self.n > 1 else None
        if nxt is not None and nxt[_KIND] == "PUNCT" and nxt[_VALUE] in "=.[":
            target = self.ref()
            self.expect_punct("=", target.text())
        tok = self.peek()
        if tok is None or tok[_KIND] != "WORD":
            self.fail(f"expected a command such as CALCULATION/COPY after '=', found "
                      f"{_describe(tok)}", tok)
        major = tok[_VALUE].upper()
        self.i += 1
        nxt = self.peek()
        if nxt is None or nxt[_KIND] != "PUNCT" or nxt[_VALUE] != "/":
            if target is None and (nxt is None or nxt[_KIND] in ("WORD", "DWORD", "NUMBER")):
                self.fail(f"expected '/' or '=' after {major}, found {_describe(nxt)}", nxt)
            self.fail(f"expected '/' after the command word {major}, found {_describe(nxt)}",
                      nxt)
        self.i += 1
        minor = ""
        end_tok = nxt
        mt = self.peek()
        if mt is not None and mt[_KIND] in ("WORD", "DWORD"):
            minor = mt[_VALUE].upper()
            end_tok = mt
            self.i += 1
        self.expect_punct(";", f"{major}/{minor}")
        args = self.args()
        last_line = self.toks[-1][_LINE]
        end = max(len(self.source.line_text(first[_LINE])) + 1, first[_COL] + 1)
        return Statement(
            target, major, minor, args,
            Span(first[_LINE], first[_COL], end),
            Span(tok[_LINE], tok[_COL], end_tok[_END]),
            last_line,
        )


def parse_avail(source: SourceFile) -> tuple[list[Statement], list[Diagnostic]]:
    """Split and parse an AVAIL program.

    Every statement that fails to parse yields one diagnostic and is skipped, so one
    pass reports every syntax error.
    """
    text = source.text
    statements: list[Statement] = []
    diagnostics: list[Diagnostic] = []
    toks: list[tuple] = []
    line = 1
    line_start = 0

    def flush() -> None:
        try:
            stmt = _Parser(toks, source).statement()
        except _ParseError as exc:
            diagnostics.append(Diagnostic(
                "error", exc.code, exc.message, Span(exc.line, exc.col, exc.end),
                source.line_text(exc.line), source.path))
            return
        statements.append(stmt)

    for m in _TOKEN.finditer(text):
        kind = m.lastgroup
        if kind == "WS" or kind == "COMMENT":
            continue
        if kind == "NL":
            if toks:
                flush()
                toks = []
            line += 1
            line_start = m.end()
            continue
        start = m.start()
        value = m.group()
        col = start - line_start + 1
        if kind == "TEXT":
            nl = value.count("\n")
            end = col + len(value) if not nl else col + 1
            toks.append(("TEXT", value, line, col, end))
            if nl:
                line += nl
                line_start = start + value.rfind("\n") + 1
            continue
        if kind == "OPEN":
            diagnostics.append(Diagnostic(
                "error", "E0003", "text opened with '{' is never closed with '}'",
                Span(line, col, col + 1), source.line_text(line), source.path))
            toks = []
            break
        toks.append((kind, value, line, col, col + len(value)))
    if toks:
        flush()
    return statements, diagnostics
