"""The DMIS front end: a hand-written lexer and statement parser.

The grammar (one statement per line; a ``$`` at the end of a line continues it)::

    statement  := "(" NAME ")"                          a jump label
                | [target "="] WORD ["/" [args]]
    target     := label | WORD                           F(CIR1) = ..., X = ASSIGN/...
    args       := expr {"," expr}
    expr       := and {".OR." and}
    and        := not {".AND." not}
    not        := ".NOT." not | rel
    rel        := sum [(".EQ." | ".NE." | ".LT." | ".LE." | ".GT." | ".GE.") sum]
    sum        := product {("+" | "-") product}
    product    := unary {("*" | "/") unary}
    unary      := ("-" | "+") unary | power
    power      := atom ["**" unary]
    atom       := NUMBER | STRING | WORD | DIGITWORD | label | call | "(" expr ")"
    label      := KIND "(" NAME ")"                      F(CIR1), DAT(A), DID(OUT)
    call       := FUNCTION "(" expr {"," expr} ")"       SIN(A), SQRT(X)
    comment    := "$$" to the end of the line

Lexical choices: case is not significant outside strings; strings are in single quotes
and end on their line; words may start with digits (``TOL/POS,2D,...``) but ``1E5`` is a
number; ``.GT.`` and its kin are single tokens, so ``X.GT.3`` is a comparison; a signed
number is a unary sign on a number, folded into it. The first word after ``/`` is the
statement's minor word when the statement has minor words (``FEAT/CIRCLE``,
``TOL/DIAM``; see :mod:`._dmis_words`), so DMIS statements have the same shape as
AVAIL's: target, major, minor, arguments.
"""

from __future__ import annotations

import math
import re

from ._dmis_words import FUNCTIONS, MINORS, OPTIONAL_MINOR
from ._source import Diagnostic, SourceFile, Span
from ._syntax import Label, Num, Op, Ref, Statement, Text

__all__ = ["parse_dmis", "MAX_EXPRESSION_DEPTH", "LABEL_MAJOR"]

# The major word of a jump label ``(NAME)``: no word the lexer makes can be it.
LABEL_MAJOR = "(LABEL)"

# Brackets, signs and powers nest at most this deep in one expression: far beyond any
# real program, and well inside Python's recursion limit (about ten frames a level).
MAX_EXPRESSION_DEPTH = 40

_TOKEN = re.compile(
    r"""
    [ \t\f\v]*
    (?:(?P<NL>\n)
      |(?P<COMMENT>\$\$[^\n]*)
      |(?P<CONT>\$[ \t\f\v]*(?=\n|\Z))
      |(?P<RELOP>\.(?i:EQ|NE|LT|LE|GT|GE|AND|OR|NOT)\.)
      |(?P<NUMBER>(?:\d+(?:\.(?![A-Za-z])\d*)?|\.\d+)(?:[eE][+-]?\d+)?(?![A-Za-z0-9_]|\.\d))
      |(?P<DWORD>\d+[A-Za-z_][A-Za-z0-9_]*)
      |(?P<MALFORMED>\d[A-Za-z0-9_.]*)
      |(?P<WORD>[A-Za-z_][A-Za-z0-9_]*)
      |(?P<STRING>'[^'\n]*')
      |(?P<OPENSTR>')
      |(?P<POW>\*\*)
      |(?P<PUNCT>[=/,()+\-*\[\]])
      |(?P<BAD>.))
    """,
    re.X,
)

# Token tuples: (kind, value, line, column, end_column).
_KIND, _VALUE, _LINE, _COL, _END = range(5)


class _ParseError(Exception):
    def __init__(self, code: str, message: str, tok: tuple) -> None:
        super().__init__(message)
        self.code = code
        self.message = message
        self.line = tok[_LINE]
        self.col = tok[_COL]
        self.end = tok[_END]


def _describe(tok: tuple) -> str:
    kind, value = tok[_KIND], tok[_VALUE]
    if kind == "END":
        return "the end of the statement"
    if kind == "NUMBER":
        return f"the number {value}"
    if kind == "STRING":
        return "a string"
    if kind in ("WORD", "DWORD", "RELOP"):
        return value
    return f"'{value}'"


def _fail(message: str, tok: tuple, code: str = "E0004") -> None:
    raise _ParseError(code, message, tok)


def _span(a: tuple, b: tuple | None = None) -> Span:
    return Span(a[_LINE], a[_COL], (b or a)[_END] if (b or a)[_LINE] == a[_LINE]
                else a[_END])


class _Parser:
    """Recursive descent over one statement's tokens (which end with an END token)."""

    def __init__(self, toks: list[tuple]) -> None:
        self.toks = toks
        self.i = 0
        self.depth = 0

    def peek(self, k: int = 0) -> tuple:
        return self.toks[min(self.i + k, len(self.toks) - 1)]

    def take(self) -> tuple:
        tok = self.toks[self.i]
        self.i += 1
        return tok

    def expect(self, kind: str, what: str) -> tuple:
        tok = self.peek()
        if tok[_KIND] != kind:
            _fail(f"expected {what}, found {_describe(tok)}", tok)
        return self.take()

    # --- expressions -----------------------------------------------------------------

    def expr(self):
        self.depth += 1
        if self.depth > MAX_EXPRESSION_DEPTH:
            _fail(f"the expression nests more than {MAX_EXPRESSION_DEPTH} deep", self.peek(),
                  "E0005")
        node = self.and_()
        while self.peek()[_KIND] == "RELOP" and self.peek()[_VALUE] == "OR":
            self.take()
            node = self.binary("OR", node, self.and_())
        self.depth -= 1
        return node

    @staticmethod
    def binary(op: str, a, b):
        return Op(op, (a, b), Span(a.span.line, a.span.column,
                                   b.span.end_column if b.span.line == a.span.line
                                   else a.span.end_column))

    def and_(self):
        node = self.not_()
        while self.peek()[_KIND] == "RELOP" and self.peek()[_VALUE] == "AND":
            self.take()
            node = self.binary("AND", node, self.not_())
        return node

    def not_(self):
        tok = self.peek()
        if tok[_KIND] == "RELOP" and tok[_VALUE] == "NOT":
            self.take()
            self.nest()
            operand = self.not_()
            self.depth -= 1
            return Op("NOT", (operand,), _span(tok) if operand.span.line != tok[_LINE]
                      else Span(tok[_LINE], tok[_COL], operand.span.end_column))
        return self.rel()

    def nest(self) -> None:
        self.depth += 1
        if self.depth > MAX_EXPRESSION_DEPTH:
            _fail(f"the expression nests more than {MAX_EXPRESSION_DEPTH} deep", self.peek(),
                  "E0005")

    def rel(self):
        node = self.sum()
        tok = self.peek()
        if tok[_KIND] == "RELOP" and tok[_VALUE] not in ("AND", "OR", "NOT"):
            self.take()
            node = self.binary(tok[_VALUE], node, self.sum())
        return node

    def sum(self):
        node = self.product()
        while self.peek()[_KIND] in ("+", "-"):
            op = self.take()[_KIND]
            node = self.binary(op, node, self.product())
        return node

    def product(self):
        node = self.unary()
        while self.peek()[_KIND] in ("*", "/"):
            op = self.take()[_KIND]
            node = self.binary(op, node, self.unary())
        return node

    def unary(self):
        tok = self.peek()
        if tok[_KIND] in ("-", "+"):
            self.take()
            self.nest()
            operand = self.unary()
            self.depth -= 1
            span = Span(tok[_LINE], tok[_COL], operand.span.end_column
                        if operand.span.line == tok[_LINE] else tok[_END])
            if isinstance(operand, Num):  # a signed number: +15.000, -0.5
                return Num(-operand.value if tok[_KIND] == "-" else operand.value, span)
            return operand if tok[_KIND] == "+" else Op("NEG", (operand,), span)
        return self.power()

    def power(self):
        node = self.atom()
        if self.peek()[_KIND] == "POW":
            self.take()
            self.nest()
            node = self.binary("**", node, self.unary())
            self.depth -= 1
        return node

    def atom(self):
        tok = self.peek()
        kind = tok[_KIND]
        if kind == "NUMBER":
            self.take()
            value = float(tok[_VALUE])
            if value == math.inf:
                _fail(f"the number {tok[_VALUE]} is too large", tok, "E0002")
            return Num(value, _span(tok))
        if kind == "STRING":
            self.take()
            return Text(tok[_VALUE][1:-1], _span(tok))
        if kind == "DWORD":
            self.take()
            return Ref(tok[_VALUE], None, None, _span(tok))
        if kind == "WORD":
            self.take()
            if self.peek()[_KIND] == "(":
                return self.call_or_label(tok)
            if self.peek()[_KIND] == "[":
                _fail(f"arrays ({tok[_VALUE]}[...]) are outside gmpc's DMIS subset",
                      self.peek(), "E0105")
            return Ref(tok[_VALUE], None, None, _span(tok))
        if kind == "(":
            self.take()
            inner = self.expr()
            close = self.expect(")", "')' to close the '('")
            return Op("()", (inner,), _span(tok, close))
        what = "an argument" if kind != "END" else "an argument after ','"
        _fail(f"expected {what}, found {_describe(tok)}", tok)

    def call_or_label(self, word: tuple):
        name = word[_VALUE]
        self.take()  # "("
        if name in FUNCTIONS:
            args = [self.expr()]
            while self.peek()[_KIND] == ",":
                self.take()
                args.append(self.expr())
            close = self.expect(")", f"')' to close {name}(")
            return Op(name, tuple(args), _span(word, close))
        tok = self.peek()
        if tok[_KIND] not in ("WORD", "DWORD", "NUMBER"):
            _fail(f"expected a name inside {name}(...), found {_describe(tok)}", tok)
        self.take()
        close = self.expect(")", f"')' to close {name}({tok[_VALUE]}")
        label = tok[_VALUE] if tok[_KIND] != "NUMBER" else tok[_VALUE]
        return Label(name, label, _span(word, close))

    # --- statements --------------------------------------------------------------------

    def args(self) -> list:
        out = []
        if self.peek()[_KIND] == "END":
            return out
        while True:
            if self.peek()[_KIND] == ",":
                _fail("expected an argument before ','; DMIS has no empty arguments",
                      self.peek())
            out.append(self.expr())
            tok = self.peek()
            if tok[_KIND] == "END":
                return out
            if tok[_KIND] != ",":
                hint = ""
                if tok[_KIND] == "=":
                    hint = "; a statement has at most one '='"
                elif tok[_KIND] in ("WORD", "DWORD", "NUMBER", "STRING"):
                    hint = "; separate arguments with ','"
                _fail(f"expected ',' or the end of the statement, found {_describe(tok)}"
                      f"{hint}", tok)
            self.take()
            if self.peek()[_KIND] == "END":
                _fail("expected an argument after ','", self.peek())


def _statement(toks: list[tuple], source: SourceFile) -> Statement:
    p = _Parser(toks)
    first = toks[0]
    line = first[_LINE]
    end = max(len(source.line_text(line)) + 1, first[_COL] + 1)
    whole = Span(line, first[_COL], end)
    last_line = toks[-1][_LINE]
    if first[_KIND] == "(":
        p.take()
        name = p.peek()
        if name[_KIND] not in ("WORD", "DWORD", "NUMBER"):
            _fail(f"expected a label name after '(', found {_describe(name)}", name)
        p.take()
        p.expect(")", f"')' to close the label ({name[_VALUE]}")
        if p.peek()[_KIND] != "END":
            _fail(f"a label ({name[_VALUE]}) stands alone on its line, found "
                  f"{_describe(p.peek())}", p.peek())
        target = Ref(name[_VALUE], None, None, _span(name))
        return Statement(target, LABEL_MAJOR, "", (), whole, _span(first, toks[p.i - 1]),
                         last_line)
    if first[_KIND] != "WORD":
        _fail(f"a statement starts with a statement word such as FEAT or a label such as "
              f"F(name), found {_describe(first)}", first)
    target = None
    if p.peek(1)[_KIND] == "(" and p.peek(2)[_KIND] in ("WORD", "DWORD", "NUMBER") \
            and p.peek(3)[_KIND] == ")" and p.peek(4)[_KIND] == "=":
        p.take()
        target = p.call_or_label(first)
        p.take()
    elif p.peek(1)[_KIND] == "=":
        target = Ref(first[_VALUE], None, None, _span(first))
        p.take()
        p.take()
    word = p.peek()
    if word[_KIND] != "WORD":
        after = f"after '{target.text()} ='" if target is not None else "here"
        _fail(f"expected a statement word such as FEAT/ {after}, found {_describe(word)}",
              word)
    p.take()
    major = word[_VALUE]
    nxt = p.peek()
    if nxt[_KIND] == "END":
        return Statement(target, major, "", (), whole, _span(word), last_line)
    if nxt[_KIND] != "/":
        hint = "" if nxt[_KIND] != "(" else f"; {major}( is not a label kind here"
        _fail(f"expected '/' after the statement word {major}, found {_describe(nxt)}"
              f"{hint}", nxt)
    p.take()
    args = p.args()
    minor = ""
    command_end = nxt
    if major in MINORS and args and isinstance(args[0], Ref) and args[0].is_word:
        word0 = args[0].base
        if major not in OPTIONAL_MINOR or word0 in MINORS[major]:
            minor = word0
            command_end = (None, None, args[0].span.line, args[0].span.column,
                           args[0].span.end_column)
            args = args[1:]
    cspan = Span(word[_LINE], word[_COL], command_end[_END]
                 if command_end[_LINE] == word[_LINE] else word[_END])
    return Statement(target, major, minor, tuple(args), whole, cspan, last_line)


def parse_dmis(source: SourceFile) -> tuple[list[Statement], list[Diagnostic]]:
    """Split and parse a DMIS program.

    Every statement that fails to parse yields one diagnostic and is skipped, so one
    pass reports every syntax error.
    """
    text = source.text
    statements: list[Statement] = []
    diagnostics: list[Diagnostic] = []
    toks: list[tuple] = []
    line = 1
    line_start = 0
    continued = False

    def report(code: str, message: str, ln: int, col: int, end: int) -> None:
        diagnostics.append(Diagnostic("error", code, message, Span(ln, col, end),
                                      source.line_text(ln), source.path))

    def flush() -> None:
        last = toks[-1]
        toks.append(("END", "", last[_LINE], last[_END], last[_END] + 1))
        try:
            statements.append(_statement(toks, source))
        except _ParseError as exc:
            report(exc.code, exc.message, exc.line, exc.col, exc.end)

    bad_statement = False
    for m in _TOKEN.finditer(text):
        kind = m.lastgroup
        if kind is None or kind == "COMMENT":
            continue
        if kind == "NL":
            if not continued:
                if toks and not bad_statement:
                    flush()
                toks = []
                bad_statement = False
            continued = False
            line += 1
            line_start = m.end()
            continue
        start, stop = m.span(kind)
        value = text[start:stop]
        col = start - line_start + 1
        end = col + stop - start
        if kind == "CONT":
            continued = True
            continue
        if bad_statement:
            continue
        if kind == "OPENSTR":
            report("E0003", "a string opened with ' is never closed on its line", line, col,
                   col + 1)
            bad_statement = True
            continue
        if kind == "BAD":
            hint = ""
            if value == "$":
                hint = "; '$' continues a statement only at the end of a line"
            elif value == ";":
                hint = "; DMIS statements end at the end of the line"
            elif value == "{":
                hint = "; DMIS text is written in single quotes"
            report("E0001", f"unexpected character {value!r}{hint}", line, col, col + 1)
            bad_statement = True
            continue
        if kind == "MALFORMED":
            report("E0002", f"malformed number {value!r}", line, col, end)
            bad_statement = True
            continue
        if kind == "PUNCT":
            kind = value
        elif kind == "RELOP":
            value = value[1:-1].upper()
        elif kind in ("WORD", "DWORD"):
            value = value.upper()
        toks.append((kind, value, line, col, end))
    if toks and not bad_statement:
        flush()
    return statements, diagnostics
