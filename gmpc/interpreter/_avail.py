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

import math
import re

from ._source import Diagnostic, SourceFile, Span
from ._syntax import LOOP_INDEX, Arg, Neg, Num, Ref, Statement, Text

__all__ = ["parse_avail"]

# Leading blanks are folded into each token, so they cost no match of their own.
_TOKEN = re.compile(
    r"""
     (?P<COMMENT>^[ \t]*![^\n]*)
    |[ \t\r\f\v]*
     (?:(?P<NL>\n)
       |(?P<WORD>[A-Za-z_][A-Za-z0-9_]*)
       |(?P<PUNCT>[=/;,\-\[\]]|\.(?!\d))
       |(?P<NUMBER>(?:\d+\.\d*|\.\d+|\d+)(?:[eE][+-]?\d+)?(?![A-Za-z0-9_.]))
       |(?P<DWORD>\d+[A-Za-z_][A-Za-z0-9_]*)
       |(?P<MALFORMED>\d[A-Za-z0-9_.]*)
       |(?P<TEXT>\{[^}]*\})
       |(?P<OPEN>\{)
       |(?P<BAD>.))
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


def _describe(tok: tuple) -> str:
    kind, value = tok[_KIND], tok[_VALUE]
    if kind == "END":
        return "the end of the statement"
    if kind == "NUMBER":
        return f"the number {value}"
    if kind == "TEXT":
        return "text in braces"
    if kind in ("WORD", "DWORD", "BAD", "MALFORMED"):
        return value
    return f"'{value}'"


def _text_value(raw: str) -> str:
    lines = raw[1:-1].split("\n")
    if len(lines) == 1:
        return lines[0].strip()
    if not lines[0].strip():
        lines = lines[1:]
    if lines and not lines[-1].strip():
        lines = lines[:-1]
    return "\n".join(ln.rstrip() for ln in lines)


def _fail(message: str, tok: tuple, code: str = "E0004") -> None:
    kind = tok[_KIND]
    if kind == "BAD":
        ch = tok[_VALUE]
        hint = ""
        if ch == "!":
            hint = "; a comment must start its own line"
        elif ch == "}":
            hint = "; there is no '{' for it to close"
        elif ch in "*+()":
            hint = "; arithmetic is written with CALCULATION/ statements"
        message, code = f"unexpected character {ch!r}{hint}", "E0001"
    elif kind == "MALFORMED":
        message, code = f"malformed number {tok[_VALUE]!r}", "E0002"
    raise _ParseError(code, message, tok[_LINE], tok[_COL], tok[_END])


def _span(tok: tuple) -> Span:
    return Span(tok[_LINE], tok[_COL], tok[_END])


# The parser works on one statement's tokens, which end with an END token, so it never
# needs a bounds check. Punctuation tokens have the character itself as their kind.

def _ref(toks: list[tuple], i: int) -> tuple[Ref, int]:
    first = toks[i]
    i += 1
    last = first
    index = None
    field = None
    tok = toks[i]
    if tok[_KIND] == "[":
        i += 1
        tok = toks[i]
        if tok[_KIND] == "NUMBER":
            value = float(tok[_VALUE])
            if not value.is_integer() or value < 1:
                _fail(f"an array index must be a positive whole number, got {tok[_VALUE]}",
                      tok)
            index = int(value)
            i += 1
            tok = toks[i]
        else:
            index = LOOP_INDEX
        if tok[_KIND] != "]":
            _fail(f"expected ']' after {first[_VALUE]}[, found {_describe(tok)}", tok)
        last = tok
        i += 1
        tok = toks[i]
    if tok[_KIND] == ".":
        i += 1
        tok = toks[i]
        if tok[_KIND] != "WORD":
            _fail(f"expected a slot or component such as SC1 or X after "
                  f"'{first[_VALUE]}.', found {_describe(tok)}", tok)
        field = tok[_VALUE]
        last = tok
        i += 1
    return Ref(first[_VALUE], index, field, Span(first[_LINE], first[_COL], last[_END])), i


def _operand(toks: list[tuple], i: int, minus: tuple | None) -> tuple[Arg, int]:
    tok = toks[i]
    kind = tok[_KIND]
    if kind == "NUMBER":
        value = float(tok[_VALUE])
        if value == math.inf:
            raise _ParseError("E0002", f"the number {tok[_VALUE]} is too large",
                              tok[_LINE], tok[_COL], tok[_END])
        node: Arg = Num(value, _span(tok))
        i += 1
    elif kind == "WORD":
        node, i = _ref(toks, i)
    elif kind == "DWORD" and minus is None:
        return Ref(tok[_VALUE], None, None, _span(tok)), i + 1
    elif kind == "TEXT" and minus is None:
        return Text(_text_value(tok[_VALUE]), _span(tok)), i + 1
    else:
        what = "a number or a name after '-'" if minus else "an argument"
        _fail(f"expected {what}, found {_describe(tok)}", tok)
    if minus is not None:
        return Neg(node, Span(minus[_LINE], minus[_COL], node.span.end_column)), i
    return node, i


def _args(toks: list[tuple], i: int) -> tuple[Arg | None, ...]:
    out: list[Arg | None] = []
    expect_arg = True
    while True:
        tok = toks[i]
        kind = tok[_KIND]
        if kind == "END":
            break
        if kind == ",":
            if expect_arg:
                out.append(None)
            expect_arg = True
            i += 1
            continue
        if not expect_arg:
            hint = ""
            if kind == "WORD" and toks[i - 1][_KIND] == "WORD":
                hint = "; a name cannot contain a space"
            _fail(f"expected ',' between arguments, found {_describe(tok)}{hint}", tok)
        minus = None
        if kind == "-":
            minus = tok
            i += 1
        arg, i = _operand(toks, i, minus)
        out.append(arg)
        expect_arg = False
    if expect_arg and out:
        out.append(None)
    return tuple(out)


def _statement(toks: list[tuple], source: SourceFile) -> Statement:
    first = toks[0]
    if first[_KIND] != "WORD":
        _fail("a statement must start with a name or a command word, found "
              f"{_describe(first)}", first)
    target = None
    i = 0
    if toks[1][_KIND] in ("=", ".", "["):
        target, i = _ref(toks, 0)
        if toks[i][_KIND] != "=":
            _fail(f"expected '=' after {target.text()}, found {_describe(toks[i])}", toks[i])
        i += 1
    tok = toks[i]
    if tok[_KIND] != "WORD":
        _fail(f"expected a command such as CALCULATION/COPY after '=', found "
              f"{_describe(tok)}", tok)
    major = tok[_VALUE]
    nxt = toks[i + 1]
    if nxt[_KIND] != "/":
        if target is None and nxt[_KIND] in ("WORD", "DWORD", "NUMBER", "END"):
            _fail(f"expected '/' or '=' after {major}, found {_describe(nxt)}", nxt)
        _fail(f"expected '/' after the command word {major}, found {_describe(nxt)}", nxt)
    i += 2
    minor = ""
    end_tok = nxt
    mt = toks[i]
    if mt[_KIND] == "WORD" or mt[_KIND] == "DWORD":
        minor = mt[_VALUE]
        end_tok = mt
        i += 1
    if toks[i][_KIND] != ";":
        _fail(f"expected ';' after {major}/{minor}, found {_describe(toks[i])}", toks[i])
    args = _args(toks, i + 1)
    line = first[_LINE]
    end = max(len(source.line_text(line)) + 1, first[_COL] + 1)
    return Statement(target, major, minor, args, Span(line, first[_COL], end),
                     Span(tok[_LINE], tok[_COL], end_tok[_END]), toks[-1][_LINE])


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
        last = toks[-1]
        # The END token sits after the last token, on the statement's last line.
        toks.append(("END", "", line, last[_END], last[_END] + 1))
        try:
            stmt = _statement(toks, source)
        except _ParseError as exc:
            diagnostics.append(Diagnostic(
                "error", exc.code, exc.message, Span(exc.line, exc.col, exc.end),
                source.line_text(exc.line), source.path))
            return
        statements.append(stmt)

    for m in _TOKEN.finditer(text):
        kind = m.lastgroup
        if kind is None or kind == "COMMENT":
            continue
        if kind == "NL":
            if toks:
                flush()
                toks = []
            line += 1
            line_start = m.end()
            continue
        start, stop = m.span(kind)
        value = text[start:stop]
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
        if kind == "PUNCT":
            kind = value
        elif kind == "WORD" or kind == "DWORD":
            value = value.upper()
        toks.append((kind, value, line, col, col + stop - start))
    if toks:
        flush()
    return statements, diagnostics
