"""The binder's dialect-neutral core: statements -> checked, lowered instructions.

It resolves every statement's command in the dialect's table, checks the nesting of
feature blocks, loops and IF blocks, the labels and the jumps, and collects every
finding instead of stopping at the first. A dialect subclass (:mod:`._avail_binder`,
:mod:`._dmis_binder`) adds its own checks of targets, arguments and names, and prepares
each statement's arguments. A program with no errors is lowered to a flat list of
:class:`~._vm.Instruction` with loops and IF blocks turned into jumps and labels
resolved to instruction indices.

Loop nesting costs memory linear in the program: each statement records only its
innermost loop, and a jump's legality is decided by walking the chain of enclosing
loops. The depth is limited to :data:`MAX_LOOP_DEPTH`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, ClassVar, NamedTuple

from ._source import Diagnostic, SourceFile, Span, did_you_mean
from ._syntax import Statement
from ._vm import Instruction

__all__ = ["Program", "Binder", "Words", "MAX_LOOP_DEPTH"]

# Real programs nest loops a few deep; the limit bounds the work of checking jumps
# (each walks at most this many enclosing loops) and the run-time loop stack.
MAX_LOOP_DEPTH = 1000


class Words(NamedTuple):
    """How a dialect spells its structure, for the binder's messages."""

    block: str       # a block opener in general: "GEOMETRIC/..."
    blocks: str      # the openers a close may close: "GEOMETRIC/ or AUTO/CIR"
    close: str       # "DONE/"
    loop: str        # "LOOP/TIMES"
    endloop: str     # "ENDOF/LOOP"
    end: str         # "ENDOF/PROGRAM"
    auto: str = ""   # a block that takes its own hits: "AUTO/CIR"


@dataclass
class Program:
    """A parsed, checked and lowered program, ready for :func:`run_program`.

    Attributes
    ----------
    source : SourceFile
        The text and its path.
    statements : list of Statement
        The parsed statements.
    code : list of Instruction
        The lowered instructions.
    diagnostics : tuple of Diagnostic
        Warnings (a Program is only built when there are no errors).
    prompts : tuple of str
        The ``NAME.SLOT`` every TEXT/PROMPT assigns (``P[].X`` for arrays).
    main_loop_line : int or None
        The loop whose iterations are the rows of ``--table``.
    dialect : str
        ``"avail"`` or ``"dmis"``.
    info : dict
        What the dialect's binder found for its run time (DMIS: declared variables,
        the program's name).
    """

    source: SourceFile
    statements: list[Statement]
    code: list[Instruction] = field(repr=False)
    diagnostics: tuple[Diagnostic, ...] = ()
    prompts: tuple[str, ...] = ()
    main_loop_line: int | None = None
    dialect: str = "avail"
    info: dict = field(default_factory=dict, repr=False)

    @property
    def path(self) -> str | None:
        """The program file, if it came from one."""
        return self.source.path

    def statement_name(self, st: Statement) -> str:
        """How messages name a statement: ``MAJOR/MINOR`` (DMIS: ``ENDMES``)."""
        if self.dialect == "dmis" and not st.minor:
            return st.major
        return st.command

    def __len__(self) -> int:
        return len(self.statements)


class _Ctx:
    """Per-statement context from the structure pass."""

    __slots__ = ("loop", "depth", "block", "cmd", "guessed")

    def __init__(self, loop: int | None, depth: int, block: int | None, cmd: Any,
                 guessed: bool = False):
        self.loop = loop      # the innermost enclosing loop (its statement index)
        self.depth = depth    # how many loops enclose the statement
        self.block = block
        self.cmd = cmd
        self.guessed = guessed


class Binder:
    """Structure checks and lowering shared by every dialect.

    Subclasses set :attr:`commands`, :attr:`handlers` and :attr:`words`, and override
    the hooks :meth:`check_statement`, :meth:`check_in_block`, :meth:`references` and
    :meth:`instruction`.
    """

    commands: ClassVar[dict] = {}
    handlers: ClassVar[dict] = {}
    words: ClassVar[Words]

    def __init__(self, source: SourceFile, statements: list[Statement]) -> None:
        self.source = source
        self.statements = statements
        self.diags: list[Diagnostic] = []
        self.ctx: list[_Ctx] = []
        self.labels: dict[str, int] = {}
        self.main_loop: int | None = None
        self.loop_end: dict[int, int] = {}
        self.loop_start: dict[int, int] = {}
        self.loop_parent: dict[int, int | None] = {}
        self.if_parts: dict[int, list[int]] = {}  # IF index -> [ELSE index?, ENDIF index]
        self.part_of_if: dict[int, int] = {}       # ELSE/ENDIF index -> its IF
        self.too_deep = False

    # --- diagnostics ---------------------------------------------------------------------

    def error(self, code: str, message: str, span: Span, note: str | None = None,
              severity: str = "error") -> None:
        """Record a diagnostic."""
        self.diags.append(Diagnostic(severity, code, message, span,
                                     self.source.line_text(span.line), self.source.path,
                                     note))

    def name(self, st: Statement) -> str:
        """How messages name a statement's command."""
        return st.command

    # --- hooks ---------------------------------------------------------------------------

    def resolve_command(self, st: Statement) -> tuple[Any, bool]:
        """The command of `st` and whether it was guessed from a misspelling."""
        raise NotImplementedError

    def check_statement(self, st: Statement, cmd: Any, guessed: bool) -> None:
        """Check a statement's target and arguments, and record what it defines."""

    def check_in_block(self, st: Statement, cmd: Any, block: int) -> None:
        """Check a statement that stands inside a feature block."""

    def references(self) -> None:
        """The second pass: names, labels and jumps."""

    def instruction(self, i: int, st: Statement, cmd: Any) -> Instruction | None:
        """The instruction of a statement (None: it lowers to nothing)."""
        raise NotImplementedError

    # --- pass 1: commands and structure --------------------------------------------------

    def describe_open(self, what: str, j: int) -> str:
        """How a message names an open block, loop or IF."""
        st = self.statements[j]
        if what == "loop":
            return f"the {self.words.loop} of line {st.line}"
        if what == "if":
            return f"the IF/ of line {st.line}"
        return f"the {self.name(st)} block of line {st.line}"

    def _close(self, stack: list, what: str, st: Statement, i: int, closer: str,
               none_code: str, none_message: str) -> int | None:
        """Close the innermost open `what`; the index of its opener, or None."""
        if stack and stack[-1][0] == what:
            return stack.pop()[1]
        inner = [e for e in stack if e[0] == what]
        if not inner:
            self.error(none_code, none_message, st.command_span)
            return None
        top = stack[-1]
        noun = {"loop": "the loop", "block": "the block", "if": "the IF/ block"}[top[0]]
        fix = {"loop": self.words.endloop, "block": self.words.close, "if": "ENDIF"}[top[0]]
        self.error("E0308", f"{closer} is inside {self.describe_open(top[0], top[1])}; "
                            f"close {noun} with {fix} first", st.command_span)
        # Close it anyway, so that one mistake gives one error.
        j = inner[-1][1]
        stack[:] = [e for e in stack if e[1] != j]
        return j

    def structure(self) -> None:
        """Resolve commands; check blocks, loops and IF blocks; collect labels."""
        stack: list[tuple[str, int]] = []  # (what, statement index)
        loop: int | None = None
        depth = 0
        blocks: list[int] = []
        w = self.words
        for i, st in enumerate(self.statements):
            block = blocks[-1] if blocks else None
            cmd, guessed = self.resolve_command(st)
            self.ctx.append(_Ctx(loop, depth, block, cmd, guessed))
            if cmd is None:
                continue
            self.check_statement(st, cmd, guessed)
            if cmd.target == "label" and st.target is not None:
                self.define_label(st.target, i)
            role = cmd.role
            if block is not None and role not in ("close", "hits", "open", "auto", "end"):
                self.check_in_block(st, cmd, block)
            if role in ("open", "auto"):
                if block is not None:
                    opened = self.statements[block]
                    self.error("E0306", f"{self.name(st)} opens a block inside the "
                                        f"{self.name(opened)} block of line {opened.line}; "
                                        f"close that one with {w.close} first",
                               st.command_span)
                stack.append(("block", i))
                blocks.append(i)
                self.ctx[i].block = i
            elif role == "hits":
                if block is None:
                    self.error("E0301", f"{self.name(st)} takes hits, so it must be inside "
                                        f"a {w.block} block (before its {w.close})",
                               st.command_span)
                elif self.ctx[block].cmd.role == "auto":
                    self.error("E0301", f"{self.name(st)} cannot be used inside {w.auto}, "
                                        "which takes its hits itself", st.command_span)
            elif role == "close":
                if block is not None:
                    j = self._close(stack, "block", st, i, w.close, "E0303", "")
                    blocks.remove(j)
                else:
                    self.error("E0303", f"{w.close} has no {w.blocks} block to close",
                               st.command_span)
            elif role == "loop":
                if depth >= MAX_LOOP_DEPTH:
                    if not self.too_deep:
                        self.error("E0309", f"loops nest more than {MAX_LOOP_DEPTH} deep "
                                            "here, the limit; no real program needs that "
                                            "many", st.command_span)
                    self.too_deep = True
                stack.append(("loop", i))
                self.loop_parent[i] = loop
                loop = i
                depth += 1
            elif role == "endloop":
                j = self._close(stack, "loop", st, i, w.endloop, "E0304",
                                f"{w.endloop} has no {w.loop} to close")
                if j is not None:
                    self.loop_end[j] = i
                    self.loop_start[i] = j
                    loop = self.loop_parent[j]
                    depth = self.ctx[j].depth
            elif role == "if":
                stack.append(("if", i))
                self.if_parts[i] = []
            elif role == "else":
                self.else_part(stack, st, i)
            elif role == "endif":
                j = self._close(stack, "if", st, i, self.name(st), "E0310",
                                f"{self.name(st)} has no IF/ to close")
                if j is not None:
                    self.if_parts[j].append(i)
                    self.part_of_if[i] = j
        for what, j in stack:
            st = self.statements[j]
            if what == "loop":
                self.error("E0305", f"this {w.loop} is never closed with {w.endloop}",
                           st.command_span)
            elif what == "if":
                self.error("E0305", "this IF/ is never closed with ENDIF", st.command_span)
            else:
                name = st.target.text() if st.target is not None else ""
                self.error("E0302", f"the {self.name(st)} block"
                                    f"{' for ' + name if name else ''} is never closed with "
                                    f"{w.close}", st.command_span)

    def else_part(self, stack: list, st: Statement, i: int) -> None:
        """Attach an ELSE to the innermost open IF."""
        if stack and stack[-1][0] == "if":
            j = stack[-1][1]
            if self.if_parts[j]:
                self.error("E0311", f"the IF/ of line {self.statements[j].line} already "
                                    "has an ELSE", st.command_span)
                return
            self.if_parts[j].append(i)
            self.part_of_if[i] = j
        elif any(e[0] == "if" for e in stack):
            top = stack[-1]
            self.error("E0308", f"{self.name(st)} is inside "
                                f"{self.describe_open(top[0], top[1])}; it must stand "
                                "directly in its IF/ block", st.command_span)
        else:
            self.error("E0310", f"{self.name(st)} has no IF/ to go with", st.command_span)

    def define_label(self, target: Any, i: int) -> None:
        """Record a label, once."""
        if target.base in self.labels:
            first = self.statements[self.labels[target.base]]
            self.error("E0203", f"label {target.base} is defined twice", target.span,
                       note=f"first defined at line {first.line}")
        else:
            self.labels[target.base] = i

    # --- pass 2: labels and jumps --------------------------------------------------------

    def check_label(self, ref: Any, i: int) -> None:
        """A jump from statement `i` to the label `ref` exists and is legal."""
        name = ref.base
        if name not in self.labels:
            hint = did_you_mean(name, self.labels)
            self.error("E0202", f"there is no label {name}{hint}", ref.span)
            return
        j = self.labels[name]
        src, dst = self.ctx[i], self.ctx[j]
        a = src.loop
        for _ in range(src.depth - dst.depth):
            a = self.loop_parent[a]
        if src.depth < dst.depth or a != dst.loop:
            opened = self.statements[dst.loop]
            self.error("E0307", f"the jump to {name} enters the {self.words.loop} of line "
                                f"{opened.line} from outside it", ref.span,
                       note=f"label {name} is at line {self.statements[j].line}")
        elif dst.block != src.block:
            opened = self.statements[dst.block if dst.block is not None else src.block]
            way = "into" if dst.block is not None else "out of"
            self.error("E0307", f"the jump to {name} goes {way} the {self.name(opened)} "
                                f"block of line {opened.line}", ref.span,
                       note=f"label {name} is at line {self.statements[j].line}")

    def unreachable(self) -> None:
        """Warn about statements after the end that no label reaches."""
        for i, ctx in enumerate(self.ctx):
            if ctx.cmd is not None and ctx.cmd.role == "end" and not ctx.depth:
                rest = self.statements[i + 1:]
                if rest and not any(j > i for j in self.labels.values()):
                    what = "statement" if len(rest) == 1 else f"{len(rest)} statements"
                    self.error("W0001", f"the {what} after {self.words.end} never run"
                                        f"{'s' if len(rest) == 1 else ''}", rest[0].span,
                               severity="warning")
                break

    # --- lowering --------------------------------------------------------------------------

    def choose_main_loop(self) -> None:
        """The outermost loop that encloses the most statements: the --table rows."""
        best = -1
        for i, ctx in enumerate(self.ctx):
            if ctx.cmd is not None and ctx.cmd.role == "loop" and not ctx.depth:
                size = self.loop_end.get(i, i) - i
                if size > best:
                    best, self.main_loop = size, i

    def lower(self) -> list[Instruction]:
        """The flat instruction list, with every jump resolved."""
        self.choose_main_loop()
        code: list[Instruction] = []
        label_pc: dict[str, int] = {}
        start_pc: dict[int, int] = {}  # loop or IF statement -> its instruction
        jumps: list[tuple[Instruction, str]] = []
        for i, st in enumerate(self.statements):
            cmd = self.ctx[i].cmd
            role = cmd.role
            if cmd.target == "label":
                label_pc[st.target.base] = len(code)
                continue
            ins = self.instruction(i, st, cmd)
            if ins is None:
                continue
            if role in ("loop", "if"):
                start_pc[i] = len(code)
            elif role == "endloop":
                start = self.loop_start[i]
                ins.jump = start_pc[start] + 1
                code[start_pc[start]].jump = len(code) + 1
            elif role == "else":
                # The IF's false branch starts after the ELSE; the ELSE skips to ENDIF.
                code[start_pc[self.part_of_if[i]]].jump = len(code) + 1
                start_pc[i] = len(code)
            elif role == "endif":
                j = self.part_of_if[i]
                parts = self.if_parts[j]
                target = len(code)
                if len(parts) == 2:
                    code[start_pc[parts[0]]].jump = target
                else:
                    code[start_pc[j]].jump = target
            elif role == "jump":
                label = self.jump_label(st).base
                j = self.labels[label]
                ins.data = (label, self.ctx[i].depth - self.ctx[j].depth)
                jumps.append((ins, label))
            code.append(ins)
        for ins, label in jumps:
            ins.jump = label_pc[label]
        return code

    def jump_label(self, st: Statement) -> Any:
        """The label a jump statement names."""
        return st.args[-1]

    def info(self) -> dict:
        """What the run time needs from the binder beyond the code."""
        return {"main_loop_line": (self.statements[self.main_loop].line
                                   if self.main_loop is not None else None)}

    def bind(self) -> tuple[list[Instruction] | None, list[Diagnostic], dict]:
        """Check and lower; (code or None on error, sorted diagnostics, info)."""
        self.structure()
        self.references()
        errors = any(d.severity == "error" for d in self.diags)
        code = None if errors else self.lower()
        diags = sorted(self.diags, key=lambda d: (d.line, d.column))
        return code, diags, self.info()
