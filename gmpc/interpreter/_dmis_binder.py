"""The DMIS binder: statement shapes, labels, variables and the program's frame.

Each statement is read against its command's *shape* (a function in
:mod:`._dmis_registry` that walks the arguments with a :class:`Reader`), which reports
what is wrong where and prepares the handler's arguments. Labels are checked in the
order of the text: a feature, tolerance, datum, sensor, device or coordinate system is
defined before the first statement that uses it, as DMIS requires, and a variable is
declared (``DECL``) before it is used. The structure of blocks, loops, IF blocks and
jumps is the core's (:mod:`._binder`).
"""

from __future__ import annotations

from typing import Any

from ._binder import Binder, Words
from ._dmis import LABEL_MAJOR
from ._dmis_expr import ExprCompiler, Getter
from ._dmis_registry import COMMANDS, DCommand
from ._dmis_words import DMIS_MAJORS, LABEL_KINDS, MINORS, OUTSIDE_LABEL_KINDS, OUTSIDE_MINORS
from ._source import Span, did_you_mean
from ._syntax import Label, Num, Op, Ref, Statement, Text
from ._vm import Instruction

__all__ = ["DmisBinder", "Reader", "Stop"]

_TARGET_WHAT = {"F": "a feature label, as in F(name)=", "T": "a tolerance label, as in "
                "T(name)=", "D": "a coordinate system label, as in D(name)=", "S": "a "
                "sensor label, as in S(name)=", "DID": "a device label, as in DID(name)=",
                "variable": "a variable, as in X="}


# What may stand inside a MEAS ... ENDMES block besides PTMEAS.
_IN_BLOCK = frozenset({"GOTO", "ASSIGN", "DO", "ENDDO", "IF", "ELSE", "ENDIF", "JUMPTO",
                       LABEL_MAJOR, "SNSET", "TEXT"})


class Stop(Exception):
    """A statement's shape is wrong; its diagnostic is recorded."""


class Reader:
    """Walks one statement's arguments for its shape function."""

    def __init__(self, b: DmisBinder, st: Statement, cmd: DCommand) -> None:
        self.b = b
        self.st = st
        self.cmd = cmd
        self.args = st.args
        self.i = 0

    # --- position ----------------------------------------------------------------------

    @property
    def name(self) -> str:
        """The statement's name for messages."""
        return self.cmd.name

    def more(self) -> bool:
        """Whether arguments are left."""
        return self.i < len(self.args)

    def peek(self) -> Any:
        """The next argument (None at the end)."""
        return self.args[self.i] if self.more() else None

    def span(self) -> Span:
        """Where the next argument is, or the statement's command at the end."""
        a = self.peek()
        return a.span if a is not None else self.st.command_span

    def fail(self, message: str, span: Span | None = None, code: str = "E0103") -> None:
        """Record an error and stop reading this statement."""
        self.b.error(code, message, span or self.span())
        raise Stop

    def missing(self, what: str) -> None:
        """The statement ends before `what`."""
        self.fail(f"{self.name} needs {what} (argument {self.i + 1})", self.st.command_span,
                  "E0102")

    def done(self) -> None:
        """No argument may be left."""
        if self.more():
            self.fail(f"{self.name} takes {self.i} argument{'s' if self.i != 1 else ''}, "
                      f"got {len(self.args)}", self.span(), "E0102")

    # --- words -------------------------------------------------------------------------

    def peek_word(self) -> str | None:
        """The next argument if it is a bare word."""
        a = self.peek()
        return a.base if isinstance(a, Ref) and a.is_word else None

    def word(self, choices: tuple[str, ...], what: str) -> str:
        """One of `choices`."""
        if not self.more():
            self.missing(what)
        w = self.peek_word()
        if w not in choices:
            got = w if w is not None else _what(self.peek())
            hint = did_you_mean(w, choices) if w else ""
            want = choices[0] if len(choices) == 1 else "one of " + ", ".join(choices)
            self.fail(f"{what} of {self.name} must be {want}, got {got}{hint}")
        self.i += 1
        return w

    def peek_signed_word(self) -> str | None:
        """The next argument if it is a word or a minus sign on one (``-YDIR``)."""
        a = self.peek()
        if isinstance(a, Op) and a.op == "NEG" and isinstance(a.args[0], Ref) \
                and a.args[0].is_word:
            return "-" + a.args[0].base
        return self.peek_word()

    def signed_word(self, choices: tuple[str, ...], what: str) -> str:
        """One of `choices`, each also allowed with a minus sign."""
        w = self.peek_signed_word()
        if w is not None and w.lstrip("-") in choices:
            self.i += 1
            return w
        return self.word(choices, what)

    def opt_word(self, choices: tuple[str, ...]) -> str | None:
        """One of `choices` if the next argument is one, else None (nothing taken)."""
        w = self.peek_word()
        if w in choices:
            self.i += 1
            return w
        return None

    # --- values --------------------------------------------------------------------------

    def value(self, what: str) -> Getter:
        """Any expression."""
        if not self.more():
            self.missing(what)
        a = self.args[self.i]
        self.i += 1
        return self.b.exprs.compile(a, what)

    def number(self, what: str, plural: bool = False) -> Getter:
        """An expression that must give a number (not text, not a label)."""
        a = self.peek()
        if isinstance(a, Text):
            self.fail(f"{what} of {self.name} must be {'numbers' if plural else 'a number'}"
                      ", not text")
        if isinstance(a, Ref) and a.is_word and a.base not in self.b.variables:
            self.fail(f"{what} of {self.name} must be a number, got {a.base}"
                      + (" (declare it with DECL/ if it is a variable)"
                         if a.base.isidentifier() else ""))
        return self.value(what)

    def numbers(self, n: int, what: str) -> list[Getter]:
        """`n` numbers."""
        out = []
        for _ in range(n):
            if not self.more():
                self.fail(f"{self.name} needs {n} numbers for {what}, got {len(out)}",
                          self.st.command_span, "E0102")
            out.append(self.number(what, plural=True))
        return out

    def text(self, what: str) -> Getter:
        """An expression that gives text: a quoted string, a variable or CONCAT(...)."""
        a = self.peek()
        if isinstance(a, Num):
            self.fail(f"{what} of {self.name} must be text in single quotes, got a number")
        return self.value(what)

    # --- labels ---------------------------------------------------------------------------

    def label(self, kinds: tuple[str, ...], what: str) -> Label:
        """A label of one of `kinds` (checked to be defined by the caller)."""
        if not self.more():
            self.missing(what)
        a = self.peek()
        if isinstance(a, Label) and not self.b.check_label_kind(a):
            raise Stop
        if not isinstance(a, Label) or a.kind not in kinds:
            want = " or ".join(f"{k}()" for k in kinds)
            got = a.text() if isinstance(a, Label) else _what(a)
            self.fail(f"{what} of {self.name} must be a {want} label, got {got}")
        self.i += 1
        return a

    def defined(self, lab: Label, table: dict | set, what: str) -> str:
        """`lab`'s name, after checking that an earlier statement defined it."""
        if lab.name not in table:
            hint = did_you_mean(lab.name, table)
            hint = f"; did you mean {lab.kind}({hint[len('; did you mean '):-1]})?" if hint \
                else ""
            self.b.error("E0201", f"{lab.text()} is not defined before this statement; "
                                  f"{what}{hint}", lab.span)
        return lab.name


def _what(a: Any) -> str:
    if a is None:
        return "nothing"
    if isinstance(a, Num):
        return "a number"
    if isinstance(a, Text):
        return "text"
    if isinstance(a, Label):
        return a.text()
    if isinstance(a, Ref):
        return a.base
    return "an expression"


class DmisBinder(Binder):
    """Checks and lowering of DMIS programs."""

    commands = COMMANDS
    words = Words(block="MEAS/", blocks="MEAS/ or RMEAS/", close="ENDMES", loop="DO/",
                  endloop="ENDDO", end="ENDFIL")

    def __init__(self, source, statements) -> None:
        super().__init__(source, statements)
        self.variables: dict[str, str] = {}
        self.exprs = ExprCompiler(self.error, self.variables)
        self.features: dict[str, str] = {}   # F name -> feature type
        self.measured: set[str] = set()      # names with an actual FA()
        self.tols: dict[str, str] = {}       # T name -> tolerance type
        self.csys: set[str] = {"MCS"}
        self.datums: set[str] = set()
        self.datum_uses: list[Label] = []   # datums named by tolerances
        self.sensors: set[str] = set()
        self.devices: set[str] = set()
        self.prepared: dict[int, tuple] = {}

    def name(self, st: Statement) -> str:
        """``FEAT/CIRCLE``, ``ENDMES``."""
        return st.command if st.minor or st.args else st.major

    # --- commands ---------------------------------------------------------------------

    def resolve_command(self, st: Statement) -> tuple[DCommand | None, bool]:
        """The command of a statement, or a diagnostic that names what is wrong."""
        cmd = self.commands.get((st.major, st.minor))
        if cmd is not None:
            return cmd, False
        major = st.major
        if major in MINORS:
            minors = MINORS[major]
            if st.minor in OUTSIDE_MINORS.get(major, ()):
                self.error("E0105", f"{major}/{st.minor} is a DMIS statement outside gmpc's "
                                    f"subset; the {major} forms it reads are "
                                    f"{', '.join(minors)} (docs/dmis.md)", st.command_span)
            elif st.minor:
                hint = did_you_mean(st.minor, minors, cutoff=0.7)
                if hint:
                    guess = hint[len('; did you mean '):-1]
                    self.error("E0101", f"{major}/{st.minor} is not a {major} form of gmpc's "
                                        f"DMIS subset; did you mean {major}/{guess}?",
                               st.command_span)
                    # Keep what the misspelt statement defines and opens, so that one
                    # mistake gives one error.
                    return self.commands.get((major, guess)), True
                else:
                    self.error("E0101", f"{major}/ needs its form first, one of "
                                        f"{', '.join(minors)}; got {st.minor}",
                               st.command_span)
            elif (major, "") not in self.commands:
                self.error("E0102", f"{major} needs its form first, one of "
                                    f"{', '.join(minors)}", st.command_span)
            else:
                return self.commands[(major, "")], False
            return None, True
        if any(m == major for m, _ in self.commands):
            return None, True
        if major in DMIS_MAJORS:
            self.error("E0105", f"{major} is a DMIS statement outside gmpc's subset "
                                "(docs/dmis.md lists the statements it reads)",
                       st.command_span)
        else:
            majors = {m for m, _ in self.commands if m != LABEL_MAJOR}
            self.error("E0101", f"unknown statement {major}"
                                f"{did_you_mean(major, majors)}", st.command_span)
        return None, True

    def check_label_kind(self, lab: Label) -> bool:
        """Whether a label's kind is in the subset; one outside it is named as such."""
        if lab.kind in LABEL_KINDS:
            return True
        if lab.kind in OUTSIDE_LABEL_KINDS:
            self.error("E0105", f"{lab.kind}() labels are outside gmpc's DMIS subset",
                       lab.span)
        else:
            self.error("E0103", f"{lab.kind}( is not a label kind or a function"
                                f"{did_you_mean(lab.kind, LABEL_KINDS)}", lab.span)
        return False

    # --- pass 1 ------------------------------------------------------------------------

    def check_statement(self, st: Statement, cmd: DCommand, guessed: bool) -> None:
        """Target and shape of one statement; records what it defines."""
        i = len(self.ctx) - 1
        if i == 0 and cmd.major not in ("DMISMN", "DMISMD"):
            self.error("E0106", "a DMIS program starts with DMISMN/'name',version (or "
                                "DMISMD/ for a module)", st.command_span)
        if guessed:
            self.define_guessed(st, cmd)
            return
        if not self.check_target(st, cmd):
            return
        r = Reader(self, st, cmd)
        try:
            prepared = cmd.shape(r, st) if cmd.shape is not None else ()
            if cmd.shape is not None:
                r.done()
        except Stop:
            return
        self.prepared[i] = prepared

    def define_guessed(self, st: Statement, cmd: DCommand) -> None:
        """Record the labels a misspelt statement would define."""
        t = st.target
        if isinstance(t, Label):
            table = {"F": self.features, "T": self.tols}.get(t.kind)
            if isinstance(table, dict):
                table[t.name] = cmd.minor
        first = st.args[0] if st.args else None
        if cmd.major in ("MEAS", "RMEAS") and isinstance(first, Label) and first.kind == "F":
            self.measured.add(first.name)

    def check_target(self, st: Statement, cmd: DCommand) -> bool:
        """The target's form: a label of the right kind, a variable, or none."""
        t = st.target
        form = cmd.target
        if cmd.major == LABEL_MAJOR:
            return True
        if t is None:
            if form not in ("none",) and not form.endswith("?"):
                self.error("E0104", f"{cmd.name} needs {_TARGET_WHAT[form]}{cmd.name}",
                           st.command_span)
                return False
            return True
        if form == "none":
            self.error("E0104", f"{cmd.name} does not define anything, so it takes no "
                                f"'{t.text()} ='", t.span)
            return False
        kind = form.rstrip("?")
        if kind == "variable":
            if not isinstance(t, Ref):
                self.error("E0104", f"{cmd.name} assigns a variable, so its target is a "
                                    f"name, not {t.text() if isinstance(t, Label) else 'that'}",
                           t.span)
                return False
            return True
        if not isinstance(t, Label) or t.kind != kind:
            got = t.text() if isinstance(t, Label | Ref) else "that"
            self.error("E0104", f"{cmd.name} defines {_TARGET_WHAT[kind][:-1].rstrip(',')}"
                                f", not {got}", t.span)
            return False
        return True

    def check_in_block(self, st: Statement, cmd: DCommand, block: int) -> None:
        """Inside MEAS ... ENDMES stand PTMEAS, GOTO and the statements that steer them."""
        if cmd.major not in _IN_BLOCK:
            opened = self.statements[block]
            self.error("E0306", f"{self.name(st)} cannot stand inside the "
                                f"{self.name(opened)} block of line {opened.line}; only "
                                "PTMEAS, GOTO, ASSIGN, DO, IF, JUMPTO, SNSET and TEXT can, "
                                "before its ENDMES", st.command_span)

    # --- pass 2 ------------------------------------------------------------------------

    def references(self) -> None:
        """Jump labels, and the statement that must end the program."""
        for i, ctx in enumerate(self.ctx):
            cmd = ctx.cmd
            if cmd is not None and cmd.role == "jump" and i in self.prepared:
                self.check_label(self.prepared[i][0], i)
        for lab in self.datum_uses:
            if lab.name not in self.datums:
                hint = did_you_mean(lab.name, self.datums)
                hint = f"; did you mean DAT({hint[len('; did you mean '):-1]})?" if hint else ""
                self.error("E0201", f"{lab.text()} is never defined; define it with "
                                    f"DATDEF/FA(name),{lab.text()}{hint}", lab.span)
        ends = [i for i, c in enumerate(self.ctx) if c.cmd is not None and c.cmd.role == "end"]
        if self.statements and not ends:
            last = self.statements[-1]
            self.error("E0106", "a DMIS program ends with ENDFIL (ENDMDL for a module); "
                                "there is none", last.command_span)
        self.unreachable()

    def jump_label(self, st: Statement) -> Any:
        """The label of a JUMPTO/(label)."""
        a = st.args[0]
        return a.args[0] if isinstance(a, Op) else a

    # --- lowering ------------------------------------------------------------------------

    def instruction(self, i: int, st: Statement, cmd: DCommand) -> Instruction | None:
        """The instruction of one statement."""
        if cmd.handler is None:
            return None
        data = None
        if cmd.role == "loop":
            data = i == self.main_loop
        return Instruction(cmd.handler, self.prepared.get(i, ()), st.target, st, data)

    def info(self) -> dict:
        """The main loop's line and the variables' types."""
        return {**super().info(), "variables": dict(self.variables)}
