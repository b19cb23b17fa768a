"""The dialect-neutral core of the executor: a program counter over instructions.

Each instruction carries a handler and its arguments, already checked and prepared by
the binder. :class:`VM` owns what every dialect shares: the machine and its units, the
step and wall-time limits, the loop stack, the report, the operator messages, the trace
and the printed records. A dialect subclasses it with its own state (AVAIL's named
elements and slots, DMIS's nominals, actuals and tolerances) and supplies the handlers.
The VM talks to the CMM only through the :class:`~gmpc.machine.Machine` protocol.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from ..errors import GmpcError, MachineError, ProgramRuntimeError
from ._elements import Alignment, HitSet
from ._source import Span

__all__ = ["VM", "Instruction", "Fail", "MM_PER_INCH", "DEFAULT_SEARCH_MM", "UNIT_MM",
           "finite", "whole", "sentence", "divide", "power", "next_iteration",
           "TIME_CHECK_EVERY"]

MM_PER_INCH = 25.4
UNIT_MM = {"inch": MM_PER_INCH, "mm": 1.0}
# The search distance used until the program sets one: 0.5 in. Appendix B's off-centre
# circles need at least twice the offset the operator enters (about 0.4 in for the
# thesis's Table 4.2), and its own SETUP/PARAMETERS lines are commented out.
DEFAULT_SEARCH_MM = 12.7
# The wall clock is read every this many steps (and before every hit): often enough that
# a runaway loop stops within milliseconds of its time limit, rarely enough to cost
# nothing measurable.
TIME_CHECK_EVERY = 64


class Fail(Exception):
    """A run-time error in the statement being executed (converted by the executor)."""

    def __init__(self, code: str, message: str, span: Span | None = None) -> None:
        super().__init__(message)
        self.code = code
        self.message = message
        self.span = span


class Instruction:
    """One lowered statement: handler, prepared arguments, target, jump and source."""

    __slots__ = ("fn", "args", "target", "jump", "stmt", "data")

    def __init__(self, fn: Callable[[VM, Instruction], int | None], args: tuple,
                 target: Any, stmt: Any, data: Any = None) -> None:
        self.fn = fn
        self.args = args
        self.target = target
        self.jump = -1
        self.stmt = stmt
        self.data = data


def finite(value: float, what: str) -> float:
    """`value`, or a run-time error naming `what` when it is not finite."""
    if not math.isfinite(value):
        raise Fail("E0402", f"{what} is not a finite number ({value!r}).")
    return value


def whole(value: float, what: str, minimum: int = 1) -> int:
    """`value` as an int, or a run-time error unless it is a whole number >= minimum."""
    if not math.isfinite(value) or not float(value).is_integer() or value < minimum:
        raise Fail("E0411", f"{what} must be a whole number of at least {minimum}, got "
                            f"{value:g}.")
    return int(value)


def divide(a: float, b: float) -> float:
    """A / b, or a run-time error for a division by zero."""
    if b == 0:
        raise Fail("E0401", f"division by zero ({a:g} / 0).")
    return a / b


def power(a: float, b: float) -> float:
    """A ** b, or a run-time error when it is not a finite real number."""
    if a == 0 and b < 0:
        raise Fail("E0401", f"division by zero (0 to the power {b:g}).")
    if a < 0 and not float(b).is_integer():
        raise Fail("E0402", f"{a:g} to the power {b:g} is not a real number.")
    try:
        return math.pow(a, b)
    except OverflowError:
        raise Fail("E0402", f"{a:g} to the power {b:g} is too large.") from None


def next_iteration(vm: VM, frame: list) -> float | None:
    """Advance a loop frame: the counter's next value, or None when the loop is done.

    A frame is ``[start, last, step, slot, iteration, is the --table main loop]``.
    """
    frame[4] += 1
    value = frame[0] + frame[4] * frame[2]
    more = (frame[2] > 0 and value <= frame[1]) or (frame[2] < 0 and value >= frame[1])
    if not more:
        vm.loops.pop()
    if frame[5]:
        vm.row += 1
    return value if more else None


def sentence(exc: Exception) -> str:
    """An exception's message without its final period."""
    text = str(exc).strip()
    return text[:-1] if text.endswith(".") else text


class VM:
    """The run-time state every dialect shares.

    Parameters
    ----------
    program : Program
        The lowered program.
    machine : Machine
        The CMM.
    max_steps : int
        The most statements plus hits the run may execute.
    timeout : float or None
        The most wall-clock seconds the run may take.
    trace, on_print, on_message : callable or None
        Sinks for trace events, report lines and operator messages.
    """

    def __init__(self, program: Any, machine: Any, *, max_steps: int,
                 timeout: float | None, trace: Callable[[dict], None] | None,
                 on_print: Callable[[str], None] | None,
                 on_message: Callable[[str], None] | None) -> None:
        self.program = program
        self.machine = machine
        self.max_steps = max_steps
        self.timeout = timeout
        self.deadline = math.inf
        self.trace = trace
        self.on_print = on_print
        self.on_message = on_message
        self.align = Alignment()
        self.loops: list[list] = []
        mu = getattr(machine, "units", "mm")
        if mu not in UNIT_MM:
            raise MachineError(f"machine.units must be 'inch' or 'mm', got {mu!r}.")
        self.machine_units = mu
        self.units = mu
        self.k = 1.0  # machine units per program unit
        self.search = DEFAULT_SEARCH_MM / UNIT_MM[mu]
        self.approach: float | None = None
        self.tool = None
        self.printed: list[dict] = []
        self.report: list[str] = []
        self.messages: list[str] = []
        self.notes: list[str] = []
        self.steps = 0
        self.progress = None
        self.row = 0
        self.ins: Instruction | None = None
        self.settings: dict[str, Any] = {}

    # --- sinks -------------------------------------------------------------------------

    def emit(self, event: str, **data: Any) -> None:
        """Send a trace event."""
        if self.trace is not None:
            data["event"] = event
            if self.ins is not None:
                data.setdefault("line", self.ins.stmt.line)
            self.trace(data)

    def print_line(self, text: str) -> None:
        """Write to the report."""
        for line in text.split("\n"):
            self.report.append(line)
            if self.on_print is not None:
                self.on_print(line)

    def tell(self, text: str) -> None:
        """Tell the operator."""
        self.messages.append(text)
        if self.on_message is not None:
            self.on_message(text)

    def set_units(self, units: str) -> None:
        """Program lengths are `units` (``"inch"`` or ``"mm"``) from now on."""
        self.units = units
        self.k = UNIT_MM[units] / UNIT_MM[self.machine_units]
        self.emit("units", units=units)

    # --- running -----------------------------------------------------------------------

    def run(self) -> None:
        """Execute until the end; raise ProgramRuntimeError on failure."""
        code = self.program.code
        n = len(code)
        pc = 0
        trace = self.trace
        progress = self.progress
        lines = self.program.source.line_text
        if self.timeout is not None:
            self.deadline = time.monotonic() + self.timeout
        try:
            while pc < n:
                ins = code[pc]
                self.ins = ins
                self.steps += 1
                if not self.steps % TIME_CHECK_EVERY:
                    self.check_limits()
                    if progress is not None and not self.steps & 255:
                        progress(self.steps)
                elif self.steps > self.max_steps:
                    self.step_limit()
                if trace is not None:
                    trace({"event": "stmt", "line": ins.stmt.line,
                           "text": lines(ins.stmt.line).strip()})
                nxt = ins.fn(self, ins)
                pc = pc + 1 if nxt is None else nxt
        except Fail as f:
            raise self.error(f.code, f.message, f.span) from None
        except MachineError as exc:
            raise self.error("E0403", sentence(exc)) from None
        except GmpcError as exc:
            raise self.error("E0408", sentence(exc)) from None
        self.ins = None

    def check_limits(self) -> None:
        """Stop the run if it is over its step or time limit."""
        if self.steps > self.max_steps:
            self.step_limit()
        if time.monotonic() > self.deadline:
            raise Fail("E0412", f"the program stopped after {self.timeout:g} s, the time "
                                f"limit, at step {self.steps}; a loop or a jump may never "
                                "end (raise the limit with timeout, or gmpc run "
                                "--timeout).")

    def step_limit(self) -> None:
        """Stop a runaway program."""
        raise Fail("E0405", f"the program stopped after {self.max_steps} steps, the step "
                            "limit; a loop or a jump may never end (raise the limit with "
                            "max_steps, or gmpc run --max-steps).")

    def reserve(self, n: int, what: str) -> None:
        """Refuse up front `n` hits that would take the run over its step limit."""
        left = self.max_steps - self.steps
        if n > left:
            raise Fail("E0405", f"{what} asks for {n:g} hits, more than the {max(left, 0)} "
                                f"steps left of the step limit ({self.max_steps}); lower "
                                "the count or raise the limit (max_steps, or gmpc run "
                                "--max-steps).")

    def spend(self, n: int) -> None:
        """Count `n` hits against the step and time limits."""
        self.steps += n
        self.check_limits()

    def error(self, code: str, message: str, span: Span | None = None) -> ProgramRuntimeError:
        """A ProgramRuntimeError located at `span` (default: the current statement)."""
        src = self.program.source
        ins = self.ins
        if span is None and ins is not None:
            span = ins.stmt.span
        line = span.line if span else None
        col = span.column if span else None
        stmt = f"{self.program.statement_name(ins.stmt)}: " if ins is not None else ""
        # Like the binder's diagnostics, the message carries no final period.
        message = message[:-1] if message.endswith(".") else message
        err = ProgramRuntimeError(f"{stmt}{message}", line=line, column=col,
                                  source_line=src.line_text(line) if line else None,
                                  path=src.path, code=code)
        err.span = span  # type: ignore[attr-defined]
        return err

    # --- printed records -----------------------------------------------------------------

    def table_row(self) -> int | None:
        """The --table row of a record printed now (None outside the main loop)."""
        if self.loops and not self.loops[0][5]:
            return None
        return self.row

    def record(self, name: str, kind: str, values: dict[str, float]) -> None:
        """Keep a printed record (the report line is the caller's)."""
        self.printed.append({"line": self.ins.stmt.line if self.ins else None,
                             "name": name, "kind": kind, "values": values,
                             "row": self.table_row()})
        if self.trace is not None:
            self.emit("print", name=name, values=values)

    # --- the machine -----------------------------------------------------------------------

    def tip_radius(self) -> float:
        """The active tip's radius in machine units."""
        if self.tool is None:
            self.tool = self.machine.select_tool(self.default_tip())
        return float(self.tool.radius)

    def default_tip(self) -> str:
        """The tip used when the program selects none."""
        return "1"

    def to_machine(self, x: float, y: float, z: float) -> np.ndarray:
        """A point in the current alignment (program units) in machine coordinates."""
        k = self.k
        return self.align.to_machine(np.array([x * k, y * k, z * k]))

    def hits_from(self, hits: list) -> HitSet:
        """Stack collected (point, centre, normal) hits."""
        if len(hits) == 1:
            p, c, n = hits[0]
            return HitSet(p.reshape(1, 3), c.reshape(1, 3), n.reshape(1, 3))
        pts = np.array([h[0] for h in hits], dtype=float).reshape(-1, 3)
        ctr = np.array([h[1] for h in hits], dtype=float).reshape(-1, 3)
        nrm = np.array([h[2] for h in hits], dtype=float).reshape(-1, 3)
        return HitSet(pts, ctr, nrm)

    def probe(self, nominal: np.ndarray, approach: np.ndarray) -> tuple:
        """One DCC hit, in machine units; returns (point, centre, normal)."""
        self.spend(1)
        hit = self.machine.probe(nominal, approach, self.search)
        p = np.asarray(hit.point, dtype=float)
        c = np.asarray(hit.centre, dtype=float)
        n = np.asarray(hit.normal, dtype=float)
        if self.trace is not None:
            self.emit("hit", nominal=(nominal / self.k).tolist(), approach=approach.tolist(),
                      point=(p / self.k).tolist())
        return p, c, n

    def manual(self, n: int, target: str) -> list[tuple]:
        """`n` operator hits on `target`, in machine units."""
        self.reserve(n, "the manual measurement")
        self.spend(n)
        hits = self.machine.manual_hits(n, target)
        if len(hits) != n:
            raise Fail("E0403", f"the machine returned {len(hits)} manual hits for {target}, "
                                f"not {n}.")
        out = []
        for h in hits:
            p = np.asarray(h.point, dtype=float)
            out.append((p, np.asarray(h.centre, dtype=float),
                        np.asarray(h.normal, dtype=float)))
            self.emit("hit", manual=True, point=(p / self.k).tolist())
        return out

    def move(self, p: np.ndarray) -> None:
        """Move the probe to machine point `p`."""
        self.machine.move_to(p)
        if self.trace is not None:
            self.emit("move", to=(self.align.to_part(p) / self.k).tolist())

    # --- loops ---------------------------------------------------------------------------

    def end_frames(self, pops: int) -> None:
        """Leave `pops` loops (a jump out of them)."""
        for _ in range(pops):
            f = self.loops.pop()
            if f[5]:
                self.row += 1

    def halt(self) -> int:
        """The pc past the end of the program."""
        self.emit("end")
        return len(self.program.code)
