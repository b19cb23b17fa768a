"""The executor: a program counter over the lowered instruction list.

Each instruction carries a handler from :data:`HANDLERS` and its arguments, already
checked and prepared by the binder (numbers are small getter functions; element
arguments are references resolved when the instruction runs). The executor owns the
run-time state: the elements, the current alignment, the loop stack, the open block,
the print options, and the sinks for the report, operator messages and the trace. It
talks to the CMM only through the :class:`~gmpc.machine.Machine` protocol.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from ..errors import GmpcError, MachineError, ProgramRuntimeError
from ..geometry import fit_plane
from ._elements import (
    Alignment,
    Angle,
    Buffer,
    Circle,
    Distance,
    Element,
    Form,
    HitSet,
    Line,
    Plane,
    Point,
    Variable,
    angle_between_elements,
    cross,
    distance_2d,
    fit_circle_in_plane,
    fit_line_in_plane,
    fit_plane_element,
    intersect,
    plane_basis,
    position_of,
    project,
)
from ._registry import (
    BUILTINS,
    DERIVED_SLOTS,
    DIRECTION_KINDS,
    FREE_SLOT_KINDS,
    FREE_SLOTS,
    KIND_OF_CODE,
    POSITION_KINDS,
    TYPE_CODES,
    VALUE_AXIS_SLOT,
)
from ._source import Span
from ._syntax import LOOP_INDEX, Ref

__all__ = ["VM", "HANDLERS", "Instruction", "Fail", "MM_PER_INCH", "DEFAULT_SEARCH_MM"]

MM_PER_INCH = 25.4
# The search distance used until SETUP/PARAMETERS sets one: 0.5 in. Appendix B's
# off-centre circles need at least twice the offset the operator enters (about 0.4 in
# for the thesis's Table 4.2), and its own SETUP/PARAMETERS lines are commented out.
DEFAULT_SEARCH_MM = 12.7
_DEFAULT_TIP = "1"
_UNIT_MM = {"inch": MM_PER_INCH, "mm": 1.0}
_COMPONENTS = {"X": 0, "Y": 1, "Z": 2}
_DIRECTIONS = {"I": 0, "J": 1, "K": 2}
_AXIS_INDEX = {"XAXIS": 0, "YAXIS": 1, "ZAXIS": 2}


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
                 target: Ref | None, stmt: Any, data: Any = None) -> None:
        self.fn = fn
        self.args = args
        self.target = target
        self.jump = -1
        self.stmt = stmt
        self.data = data


def _finite(value: float, what: str) -> float:
    if not math.isfinite(value):
        raise Fail("E0402", f"{what} is not a finite number ({value!r}).")
    return value


def _whole(value: float, what: str, minimum: int = 1) -> int:
    if not float(value).is_integer() or value < minimum:
        raise Fail("E0411", f"{what} must be a whole number of at least {minimum}, got "
                            f"{value:g}.")
    return int(value)


def _fmt(v: float) -> str:
    text = f"{v:.6f}"
    return "0.000000" if text == "-0.000000" else text


class VM:
    """The run-time state of one program run."""

    def __init__(self, program: Any, machine: Any, *, answers: Mapping[str, float],
                 ask: Callable[[str, str], float] | None, max_steps: int,
                 trace: Callable[[dict], None] | None,
                 on_print: Callable[[str], None] | None,
                 on_message: Callable[[str], None] | None) -> None:
        self.program = program
        self.machine = machine
        self.answers = {k.upper(): float(v) for k, v in answers.items()}
        self.used_answers: set[str] = set()
        self.ask = ask
        self.max_steps = max_steps
        self.trace = trace
        self.on_print = on_print
        self.on_message = on_message
        self.env: dict[str, Element] = {}
        self.align = Alignment()
        self.saved: dict[str, Alignment] = {}
        self.loops: list[list] = []
        self.axes = ""
        self.format = "NONE"
        self.block: list | None = None
        self.last_hits: HitSet | None = None
        mu = getattr(machine, "units", "mm")
        if mu not in _UNIT_MM:
            raise MachineError(f"machine.units must be 'inch' or 'mm', got {mu!r}.")
        self.machine_units = mu
        self.units = mu
        self.k = 1.0  # machine units per program unit
        self.search = DEFAULT_SEARCH_MM / _UNIT_MM[mu]
        self.approach: float | None = None
        self.tool = None
        self.printed: list[dict] = []
        self.report: list[str] = []
        self.messages: list[str] = []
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

    # --- running -----------------------------------------------------------------------

    def run(self) -> None:
        """Execute until the end or ENDOF/PROGRAM; raise ProgramRuntimeError on failure."""
        code = self.program.code
        n = len(code)
        pc = 0
        trace = self.trace
        progress = self.progress
        try:
            while pc < n:
                ins = code[pc]
                self.ins = ins
                self.steps += 1
                if self.steps > self.max_steps:
                    self.step_limit()
                if progress is not None and not self.steps & 255:
                    progress(self.steps)
                if trace is not None:
                    trace({"event": "stmt", "line": ins.stmt.line,
                           "text": self.program.source.line_text(ins.stmt.line).strip()})
                nxt = ins.fn(self, ins)
                pc = pc + 1 if nxt is None else nxt
        except Fail as f:
            raise self.error(f.code, f.message, f.span) from None
        except MachineError as exc:
            raise self.error("E0403", _sentence(exc)) from None
        except GmpcError as exc:
            raise self.error("E0408", _sentence(exc)) from None
        self.ins = None

    def step_limit(self) -> None:
        """Stop a runaway program."""
        raise Fail("E0405", f"the program stopped after {self.max_steps} steps, the step "
                            "limit; a loop or a jump may never end (raise the limit with "
                            "max_steps, or gmpc run --max-steps).")

    def spend(self, n: int) -> None:
        """Count `n` hits against the step limit."""
        self.steps += n
        if self.steps > self.max_steps:
            self.step_limit()

    def error(self, code: str, message: str, span: Span | None = None) -> ProgramRuntimeError:
        """A ProgramRuntimeError located at `span` (default: the current statement)."""
        src = self.program.source
        ins = self.ins
        if span is None and ins is not None:
            span = ins.stmt.span
        line = span.line if span else None
        col = span.column if span else None
        stmt = f"{ins.stmt.command}: " if ins is not None else ""
        # Like the binder's diagnostics, the message carries no final period.
        message = message[:-1] if message.endswith(".") else message
        err = ProgramRuntimeError(f"{stmt}{message}", line=line, column=col,
                                  source_line=src.line_text(line) if line else None,
                                  path=src.path, code=code)
        err.span = span  # type: ignore[attr-defined]
        return err

    # --- names ---------------------------------------------------------------------------

    def name_of(self, ref: Ref) -> str:
        """The element name a reference means now (``EL[]`` -> ``EL[3]``)."""
        idx = ref.index
        if idx is None:
            return ref.base
        if idx == LOOP_INDEX:
            if not self.loops:
                raise Fail("E0410", f"{ref.base}[] is indexed by the loop counter, but no "
                                    "loop is running.", ref.span)
            c = self.counter()
            if not c.is_integer():
                raise Fail("E0410", f"{ref.base}[] needs a whole-number loop counter, got "
                                    f"{c:g}.", ref.span)
            return f"{ref.base}[{int(c)}]"
        return f"{ref.base}[{idx}]"

    def counter(self) -> float:
        """LOOP.SC1: the counter of the innermost loop."""
        f = self.loops[-1]
        return f[0] + f[4] * f[2]

    def builtin(self, base: str) -> Element:
        """ORIGIN, XAXIS, YAXIS, ZAXIS in the current alignment."""
        a = self.align
        if base == "ORIGIN":
            return Point(a.origin.copy(), None)
        i = _AXIS_INDEX[base]
        plane = a.rot[:, 2] if i < 2 else a.rot[:, 0]
        return Line(a.origin.copy(), a.rot[:, i].copy(), plane.copy())

    def element(self, ref: Ref) -> Element:
        """The element a reference names."""
        base = ref.base
        if ref.index is None and base in BUILTINS:
            if base in ("PROBE", "LOOP"):
                raise Fail("E0409", f"{base} holds only slots; it is not a feature.",
                           ref.span)
            return self.builtin(base)
        name = self.name_of(ref)
        el = self.env.get(name)
        if el is None:
            raise Fail("E0406", f"{name} has no value yet: no statement has defined it "
                                "so far in this run.", ref.span)
        return el

    def feature(self, ref: Ref, kinds: tuple[str, ...], what: str) -> Element:
        """An element of one of `kinds`."""
        el = self.element(ref)
        if kinds and el.kind not in kinds:
            want = " or ".join(kinds)
            raise Fail("E0409", f"the {what} must be a {want}, but "
                                f"{self.name_of(ref)} is a {el.kind}.", ref.span)
        return el

    # --- reading values ------------------------------------------------------------------

    def read(self, ref: Ref) -> float:
        """The number a ``NAME.FIELD`` reference reads."""
        base = ref.base
        field = ref.field
        if ref.index is None:
            if base == "LOOP":
                if not self.loops:
                    raise Fail("E0410", f"LOOP.{field} is read while no loop is running.",
                               ref.span)
                return self.counter() if field == "SC1" else float(self.loops[-1][1])
            if base == "PROBE":
                r = self.tip_radius() / self.k
                if field == "TYP":
                    raise Fail("E0407", "PROBE has no type code.", ref.span)
                return r if field == "SC1" else 2.0 * r
            if base in BUILTINS:
                # Built-in geometry is the current alignment itself.
                if field in _COMPONENTS:
                    return 0.0
                if field == "TYP":
                    return float(TYPE_CODES["POINT" if base == "ORIGIN" else "LINE"])
                if base == "ORIGIN":
                    raise Fail("E0407", f"ORIGIN has no {field} component; it is a point.",
                               ref.span)
                return 1.0 if _DIRECTIONS[field] == _AXIS_INDEX[base] else 0.0
        el = self.element(ref)
        if field[0] == "S":
            return self.read_slot(el, ref)
        if field == "TYP":
            return float(TYPE_CODES[el.kind])
        i = _COMPONENTS.get(field)
        if i is not None:
            return float(self.position(el, ref)[i]) / self.k
        return float(self.direction(el, ref)[_DIRECTIONS[field]])

    def read_slot(self, el: Element, ref: Ref) -> float:
        """A scalar slot of an element."""
        field = ref.field
        derived = DERIVED_SLOTS.get(el.kind)
        if derived is not None and field in derived:
            return self.derived(el, field)
        if el.kind in FREE_SLOT_KINDS and field in FREE_SLOTS:
            v = el.slots.get(field)
            if v is None:
                raise Fail("E0407", f"{self.name_of(ref)}.{field} has never been assigned.",
                           ref.span)
            return v
        raise Fail("E0407", f"{self.name_of(ref)} is a {el.kind} and has no slot {field}"
                            f"{_slot_hint(el.kind)}.", ref.span)

    def derived(self, el: Element, field: str) -> float:
        """A slot computed from an element's geometry, in program units."""
        if isinstance(el, Circle):
            return el.radius / self.k if field == "SC1" else 2.0 * el.radius / self.k
        if isinstance(el, Distance | Form):
            return el.value / self.k
        return el.value  # angle, degrees

    def position(self, el: Element, ref: Ref | None = None) -> np.ndarray:
        """X, Y, Z of an element in the current alignment (machine units)."""
        a = self.align
        if isinstance(el, Point):
            return a.to_part(el.pos)
        if isinstance(el, Circle):
            return a.to_part(el.center)
        if isinstance(el, Line):
            # The foot of the perpendicular from the current origin.
            w = a.origin - el.point
            return a.to_part(el.point + float(w @ el.direction) * el.direction)
        if isinstance(el, Plane):
            return a.to_part(a.origin - float((a.origin - el.point) @ el.normal) * el.normal)
        if isinstance(el, Distance):
            return a.dir_to_part(el.vector)
        name = self.name_of(ref) if ref is not None else "it"
        raise Fail("E0407", f"{name} is a {el.kind} and has no X, Y, Z position.",
                   ref.span if ref is not None else None)

    def direction(self, el: Element, ref: Ref) -> np.ndarray:
        """I, J, K of an element in the current alignment."""
        d = None
        if isinstance(el, Point):
            d = el.dir
        elif isinstance(el, Line):
            d = el.direction
        elif isinstance(el, Plane | Circle):
            d = el.normal
        if d is None:
            raise Fail("E0407", f"{self.name_of(ref)} is a {el.kind} without a direction, so "
                                "it has no I, J, K components.", ref.span)
        return self.align.dir_to_part(d)

    def tip_radius(self) -> float:
        """The active tip's radius in machine units."""
        if self.tool is None:
            self.tool = self.machine.select_tool(_DEFAULT_TIP)
        return float(self.tool.radius)

    # --- writing values ------------------------------------------------------------------

    def assign(self, target: Ref, value: float) -> None:
        """Store a number in ``NAME.FIELD`` (creating the name if needed), then print."""
        field = target.field
        base = target.base
        if target.index is None and base in BUILTINS:
            raise Fail("E0205", f"{base} is built in and cannot be assigned.", target.span)
        name = self.name_of(target)
        el = self.env.get(name)
        if field[0] == "S":
            if el is None:
                el = Variable()
                self.env[name] = el
            derived = DERIVED_SLOTS.get(el.kind)
            if derived is not None and field in derived:
                self.set_derived(el, field, value)
            elif el.kind in FREE_SLOT_KINDS and field in FREE_SLOTS:
                el.slots[field] = value
            else:
                raise Fail("E0407", f"{name} is a {el.kind} and has no slot {field}"
                                    f"{_slot_hint(el.kind)}.", target.span)
        elif field == "TYP":
            code = value
            kind = KIND_OF_CODE.get(int(code)) if float(code).is_integer() else None
            current = el.kind if el is not None else None
            if kind is None or (kind != current and not (kind == "POINT" and current in (
                    None, "VARIABLE"))):
                raise Fail("E0407", f"{name}.TYP can only be set to its own type code "
                                    f"({TYPE_CODES.get(current, 1) if current else 1}), "
                                    f"got {value:g}.", target.span)
            if kind == "POINT" and current != "POINT":
                el = self.as_point(name, el)
        else:
            el = self.set_component(name, el, field, value, target)
        if self.trace is not None:
            self.emit("assign", name=f"{name}.{field}", value=value)
        if self.axes:
            self.print_record(name, el, field, value)

    def set_derived(self, el: Element, field: str, value: float) -> None:
        """Write a geometry-derived slot."""
        if isinstance(el, Circle):
            r = value * self.k if field == "SC1" else 0.5 * value * self.k
            if r <= 0:
                raise Fail("E0411", f"a circle's {'radius' if field == 'SC1' else 'diameter'}"
                                    f" must be positive, got {value:g}.")
            el.radius = r
        elif isinstance(el, Distance | Form):
            el.value = value * self.k
        else:
            el.value = value

    def as_point(self, name: str, el: Element | None) -> Point:
        """The point `name` becomes when a component is written to it."""
        p = Point(self.align.origin.copy(), None)
        if el is not None:
            p.slots = el.slots
        self.env[name] = p
        return p

    def set_component(self, name: str, el: Element | None, field: str, value: float,
                      target: Ref) -> Element:
        """Write X/Y/Z or I/J/K in the current alignment."""
        if el is None or el.kind == "VARIABLE":
            el = self.as_point(name, el)
        a = self.align
        i = _COMPONENTS.get(field)
        if i is not None:
            if el.kind not in POSITION_KINDS or isinstance(el, Distance):
                raise Fail("E0407", f"{name} is a {el.kind}; its {field} cannot be set.",
                           target.span)
            q = self.position(el)
            q[i] = value * self.k
            p = a.to_machine(q)
            if isinstance(el, Point):
                el.pos = p
            elif isinstance(el, Circle):
                el.center = p
            else:
                el.point = p
            return el
        if el.kind not in DIRECTION_KINDS:
            raise Fail("E0407", f"{name} is a {el.kind}; its {field} cannot be set.",
                       target.span)
        current = {"POINT": "dir", "LINE": "direction"}.get(el.kind, "normal")
        d = getattr(el, current)
        q = np.zeros(3) if d is None else a.dir_to_part(d)
        q[_DIRECTIONS[field]] = value
        setattr(el, current, a.dir_to_machine(q))
        return el

    def define(self, target: Ref, el: Element) -> None:
        """Give an element a name, then print it."""
        if target.index is None and target.base in BUILTINS:
            raise Fail("E0205", f"{target.base} is built in and cannot be redefined.",
                       target.span)
        self.define_name(self.name_of(target), el)

    def define_name(self, name: str, el: Element) -> None:
        """Store an element under a resolved name, then print it."""
        self.env[name] = el
        if self.trace is not None:
            self.emit("define", name=name, kind=el.kind)
        if self.axes:
            self.print_record(name, el, None, None)

    # --- printing ------------------------------------------------------------------------

    def table_row(self) -> int | None:
        """The --table row of a record printed now (None outside the main loop)."""
        if self.loops and not self.loops[0][5]:
            return None
        return self.row

    def print_record(self, name: str, el: Element, field: str | None,
                     assigned: float | None) -> None:
        """Print `el` with the selected axes, as a CMM report does."""
        values: dict[str, float] = {}
        value_axes = [ax for ax in self.axes if ax in VALUE_AXIS_SLOT]
        home = None
        if field is not None and field[0] == "S" and value_axes:
            # A slot assignment prints its result under the axis of that slot, or else
            # under the first value axis selected.
            by_slot = {VALUE_AXIS_SLOT[ax]: ax for ax in value_axes}
            home = by_slot.get(field, value_axes[0])
        derived = DERIVED_SLOTS.get(el.kind, {})
        for ax in self.axes:
            if ax in _COMPONENTS:
                if el.kind in POSITION_KINDS:
                    values[ax] = float(self.position(el)[_COMPONENTS[ax]]) / self.k
            elif ax == home:
                values[ax] = float(assigned)
            elif VALUE_AXIS_SLOT[ax] in derived:
                values[ax] = self.derived(el, VALUE_AXIS_SLOT[ax])
        if not values:
            self.emit("print", name=name, values={}, note="no selected axis applies")
            return
        rec = {"line": self.ins.stmt.line if self.ins else None, "name": name,
               "kind": el.kind, "values": values, "row": self.table_row()}
        self.printed.append(rec)
        if self.trace is not None:
            self.emit("print", name=name, values=values)
        if self.format == "USER":
            text = f"{name:<12}" + "".join(f"{_fmt(v):>14}" for v in values.values())
        else:
            text = f"{name:<12}{el.kind:<10}" + "".join(
                f"  {ax} {_fmt(v):>13}" for ax, v in values.items())
        self.print_line(text.rstrip())

    # --- geometry helpers ----------------------------------------------------------------

    def to_machine(self, x: float, y: float, z: float) -> np.ndarray:
        """A part point (program units) in machine coordinates and units."""
        k = self.k
        return self.align.to_machine(np.array([x * k, y * k, z * k]))

    def hits_from(self, hits: list) -> HitSet:
        """Stack collected hits."""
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


def _sentence(exc: Exception) -> str:
    text = str(exc).strip()
    return text[:-1] if text.endswith(".") else text


def _slot_hint(kind: str) -> str:
    derived = DERIVED_SLOTS.get(kind)
    if derived:
        listed = ", ".join(f"{s} ({m})" for s, m in derived.items())
        return f"; its slots are {listed}"
    if kind in FREE_SLOT_KINDS:
        return "; use SC1 to SC9"
    return "; it has no slots"


# --- handlers --------------------------------------------------------------------------
# Each takes (vm, instruction) and returns the next pc, or None for the next one.

def h_nop(vm: VM, ins: Instruction) -> None:
    """Record a setting that has no effect on the simulated run."""
    vals = [a(vm) if callable(a) else a for a in ins.args]
    vm.settings[ins.stmt.command] = vals
    vm.emit("setting", command=ins.stmt.command, values=vals)


def h_units(vm: VM, ins: Instruction) -> None:
    """UNITS/ENGLISH and UNITS/METRIC."""
    units = "inch" if ins.stmt.minor == "ENGLISH" else "mm"
    vm.units = units
    vm.k = _UNIT_MM[units] / _UNIT_MM[vm.machine_units]
    vm.emit("units", units=units)


def h_old_tip(vm: VM, ins: Instruction) -> None:
    """QUALIFY/OLD_TIP; tip."""
    tip = ins.args[0]
    name = f"{tip(vm):g}" if callable(tip) else str(tip)
    vm.tool = vm.machine.select_tool(name)
    vm.emit("tool", name=name, radius=float(vm.tool.radius) / vm.k)


def h_setup(vm: VM, ins: Instruction) -> None:
    """SETUP/PARAMETERS: the 4th value is the approach, the 5th the search distance."""
    vals = [a(vm) if a is not None else None for a in ins.args]
    for i, v in enumerate(vals):
        if v is not None:
            _finite(v, f"parameter {i + 1}")
    if len(vals) > 3 and vals[3] is not None:
        if vals[3] < 0:
            raise Fail("E0411", f"the approach distance must not be negative, got "
                                f"{vals[3]:g}.")
        vm.approach = vals[3] * vm.k
    if len(vals) > 4 and vals[4] is not None:
        if vals[4] <= 0:
            raise Fail("E0411", f"the search distance must be positive, got {vals[4]:g}.")
        vm.search = vals[4] * vm.k
    vm.settings["SETUP/PARAMETERS"] = vals
    vm.emit("setting", command="SETUP/PARAMETERS", values=vals)


def _calc(op: Callable[[float, float], float]):
    def handler(vm: VM, ins: Instruction) -> None:
        a, b = ins.args
        vm.assign(ins.target, _finite(op(a(vm), b(vm)), "the result"))
    return handler


def _div(a: float, b: float) -> float:
    if b == 0:
        raise Fail("E0401", f"division by zero ({a:g} / 0).")
    return a / b


def _pow(a: float, b: float) -> float:
    if a == 0 and b < 0:
        raise Fail("E0401", f"division by zero (0 to the power {b:g}).")
    if a < 0 and not float(b).is_integer():
        raise Fail("E0402", f"{a:g} to the power {b:g} is not a real number.")
    try:
        return math.pow(a, b)
    except OverflowError:
        raise Fail("E0402", f"{a:g} to the power {b:g} is too large.") from None


def h_copy(vm: VM, ins: Instruction) -> None:
    """CALCULATION/COPY."""
    vm.assign(ins.target, ins.args[0](vm))


def _func(fn: Callable[[float], float], name: str, *, degrees: bool = True):
    def handler(vm: VM, ins: Instruction) -> None:
        x = ins.args[0](vm)
        if degrees:
            x = math.radians(x)
        vm.assign(ins.target, _finite(fn(x), f"{name}({ins.args[0](vm):g})"))
    return handler


def h_sqrt(vm: VM, ins: Instruction) -> None:
    """FUNCTION/SQRT."""
    x = ins.args[0](vm)
    if x < 0:
        raise Fail("E0402", f"the square root of {x:g} is not a real number.")
    vm.assign(ins.target, math.sqrt(x))


def h_arctan(vm: VM, ins: Instruction) -> None:
    """FUNCTION/ARCTAN; y[,x], in degrees."""
    y = ins.args[0](vm)
    xg = ins.args[1]
    value = math.atan(y) if xg is None else math.atan2(y, xg(vm))
    vm.assign(ins.target, math.degrees(value))


def h_display(vm: VM, ins: Instruction) -> None:
    """TEXT/DISPLAY."""
    vm.tell(ins.args[0])
    vm.emit("display", text=ins.args[0])


def h_printer(vm: VM, ins: Instruction) -> None:
    """TEXT/PRINTER."""
    vm.print_line(ins.args[0])


def h_report(vm: VM, ins: Instruction) -> None:
    """TEXT/REPORT; values..., text: shown to the operator."""
    values, text = ins.args
    shown = [_fmt(g(vm)) for g in values if g is not None]
    msg = "  ".join(shown)
    if text:
        msg = f"{msg}\n{text}" if msg else text
    vm.tell(msg)
    vm.emit("report", values=shown, text=text)


def h_prompt(vm: VM, ins: Instruction) -> None:
    """TEXT/PROMPT: an answer from the script, or from the operator."""
    target = ins.target
    key = f"{vm.name_of(target)}.{target.field}"
    text = ins.args[0]
    if key in vm.answers:
        value, source = vm.answers[key], "scripted"
        vm.used_answers.add(key)
    elif vm.ask is not None:
        value, source = float(vm.ask(key, text)), "interactive"
    else:
        raise Fail("E0404", f"the prompt for {key} has no answer; give one (gmpc run "
                            f"--answer {key}=VALUE, or [answers] in the part file).")
    _finite(value, f"the answer for {key}")
    vm.emit("prompt", name=key, answer=value, source=source, text=text)
    if source == "scripted":
        vm.tell(f"{text}\n> {key} = {value:g}")
    vm.assign(target, value)


def h_pause(vm: VM, ins: Instruction) -> None:
    """PAUSE/: the simulated machine does not wait."""
    vm.tell("PAUSE (the program continues)")
    vm.emit("pause")


# --- feature blocks -------------------------------------------------------------------

def h_begin(vm: VM, ins: Instruction) -> None:
    """GEOMETRIC/...: open a hit-collecting block."""
    kind = ins.data
    plane = None
    option = None
    if kind in ("LINE", "CIRCLE"):
        plane = vm.feature(ins.args[0], ("PLANE",), "projection plane")
    elif kind == "POINT":
        option = ins.args[0]
    vm.block = [kind, vm.name_of(ins.target), plane, option, [], ins.target.base]


def h_manual(vm: VM, ins: Instruction) -> None:
    """MANUAL/; n."""
    n = _whole(ins.args[0](vm), "the number of manual hits")
    vm.spend(n)
    target = vm.block[5]
    hits = vm.machine.manual_hits(n, target)
    if len(hits) != n:
        raise Fail("E0403", f"the machine returned {len(hits)} manual hits for {target}, "
                            f"not {n}.")
    for h in hits:
        p = np.asarray(h.point, dtype=float)
        vm.block[4].append((p, np.asarray(h.centre, dtype=float),
                            np.asarray(h.normal, dtype=float)))
        vm.emit("hit", manual=True, point=(p / vm.k).tolist())


def h_measure(vm: VM, ins: Instruction) -> None:
    """MEASURE/; x,y,z,i,j,k."""
    x, y, z, i, j, k = (g(vm) for g in ins.args)
    d = np.array([i, j, k])
    norm = math.sqrt(float(d @ d))
    if not norm > 0 or not math.isfinite(norm):
        raise Fail("E0411", f"the approach vector must be non-zero and finite, got "
                            f"({i:g}, {j:g}, {k:g}).")
    for v, what in ((x, "x"), (y, "y"), (z, "z")):
        _finite(v, what)
    nominal = vm.to_machine(x, y, z)
    vm.block[4].append(vm.probe(nominal, vm.align.dir_to_machine(d / norm)))


def h_recall(vm: VM, ins: Instruction) -> None:
    """RECALL/; element, or RECALL/; buffer[,first[,count]]."""
    ref, first_g, count_g = ins.args
    el = vm.element(ref)
    hits = vm.block[4]
    if isinstance(el, Buffer):
        n = len(el.hits)
        if first_g is None:
            first, count = 1, n
        else:
            first = _whole(first_g(vm), "the first hit")
            count = _whole(count_g(vm), "the hit count") if count_g is not None else 1
        if first + count - 1 > n:
            raise Fail("E0411", f"{vm.name_of(ref)} holds {n} hits, so hits {first} to "
                                f"{first + count - 1} do not exist.")
        for i in range(first - 1, first - 1 + count):
            hits.append((el.hits.points[i], el.hits.centres[i], el.hits.normals[i]))
        return
    if first_g is not None:
        raise Fail("E0411", f"hit numbers apply to buffers, but {vm.name_of(ref)} is a "
                            f"{el.kind}.")
    if isinstance(el, Point | Circle):
        p = position_of(el)
        d = el.dir if isinstance(el, Point) and el.dir is not None else np.zeros(3)
        hits.append((p, p, d))
        return
    raise Fail("E0409", f"RECALL/ takes points, circles and buffers, but "
                        f"{vm.name_of(ref)} is a {el.kind}.", ref.span)


def _need(hits: HitSet, n: int, what: str) -> None:
    if len(hits) < n:
        raise Fail("E0411", f"{what} needs at least {n} hits, got {len(hits)}.")


def h_end(vm: VM, ins: Instruction) -> None:
    """DONE/ of a GEOMETRIC block: evaluate the feature."""
    kind, name, plane, option, collected, _ = vm.block
    vm.block = None
    hits = vm.hits_from(collected)
    x_hint = vm.align.rot[:, 0]
    if kind == "POINT":
        if len(hits) != 1:
            raise Fail("E0411", f"a POINT takes exactly one hit, got {len(hits)}.")
        pts = hits.points if option == "YES" else hits.centres
        n = hits.normals[0]
        el: Element = Point(pts[0].copy(), n.copy() if float(n @ n) > 0 else None)
    elif kind == "PLANE":
        _need(hits, 3, "a PLANE")
        el = fit_plane_element(hits)
    elif kind == "LINE":
        _need(hits, 2, "a 2D_LINE")
        el, _ = fit_line_in_plane(hits, plane, x_hint)
    else:
        _need(hits, 3, "a CIRCLE")
        el, _ = fit_circle_in_plane(hits, plane, x_hint)
    vm.last_hits = hits
    vm.define(ins.target, el)


def h_auto_cir(vm: VM, ins: Instruction) -> None:
    """AUTO/CIR: hits from the start to the end angle inclusive."""
    plane_ref, side, n_g, x_g, y_g, z_g, d_g, a0_g, a1_g = ins.args
    plane = vm.feature(plane_ref, ("PLANE",), "plane")
    n = _whole(n_g(vm), "the number of hits")
    dia = d_g(vm)
    if not dia > 0:
        raise Fail("E0411", f"the diameter must be positive, got {dia:g}.")
    a0, a1 = _finite(a0_g(vm), "the start angle"), _finite(a1_g(vm), "the end angle")
    centre = vm.to_machine(_finite(x_g(vm), "x"), _finite(y_g(vm), "y"),
                           _finite(z_g(vm), "z"))
    u, v = plane_basis(plane.normal, vm.align.rot[:, 0])
    r = 0.5 * dia * vm.k
    sign = 1.0 if side == "IC" else -1.0
    step = (a1 - a0) / (n - 1) if n > 1 else 0.0
    collected = []
    for i in range(n):
        t = math.radians(a0 + i * step)
        radial = math.cos(t) * u + math.sin(t) * v
        collected.append(vm.probe(centre + r * radial, sign * radial))
    vm.block = ["AUTO", vm.name_of(ins.target), plane, side, collected, ins.target.base]


def h_end_auto(vm: VM, ins: Instruction) -> None:
    """DONE/ of AUTO/CIR: fit the circle in the plane."""
    _, name, plane, _, collected, _ = vm.block
    vm.block = None
    hits = vm.hits_from(collected)
    _need(hits, 3, "an AUTO/CIR circle")
    el, _ = fit_circle_in_plane(hits, plane, vm.align.rot[:, 0])
    vm.last_hits = hits
    vm.define(ins.target, el)


def h_buffer_dump(vm: VM, ins: Instruction) -> None:
    """BUFFER/DUMP: keep the last feature's hits."""
    if vm.last_hits is None:
        raise Fail("E0411", "there are no hits to keep: no feature has been measured yet.")
    if ins.target is not None:
        vm.define(ins.target, Buffer(vm.last_hits))
    else:
        vm.define_name(ins.args[0], Buffer(vm.last_hits))


# --- constructions and evaluations ------------------------------------------------------

def h_intersect(vm: VM, ins: Instruction) -> None:
    """INTERSECT/POINT; a,b."""
    a = vm.feature(ins.args[0], ("LINE", "PLANE"), "first feature")
    b = vm.feature(ins.args[1], ("LINE", "PLANE"), "second feature")
    vm.define(ins.target, Point(intersect(a, b), None))


def h_projection(vm: VM, ins: Instruction) -> None:
    """PROJECTION/POINT; point,plane|line."""
    p = vm.feature(ins.args[0], ("POINT", "CIRCLE"), "point")
    onto = vm.feature(ins.args[1], ("PLANE", "LINE"), "plane or line")
    vm.define(ins.target, Point(project(p, onto), None))


def h_distance(vm: VM, ins: Instruction) -> None:
    """DISTANCE/2D; a,b[,plane]."""
    kinds = ("POINT", "CIRCLE", "LINE")
    a = vm.feature(ins.args[0], kinds, "first feature")
    b = vm.feature(ins.args[1], kinds, "second feature")
    if ins.args[2] is not None:
        normal = vm.feature(ins.args[2], ("PLANE",), "projection plane").normal
    else:
        normal = vm.align.rot[:, 2]
    value, vector = distance_2d(a, b, normal)
    vm.define(ins.target, Distance(value, vector))


def h_angle(vm: VM, ins: Instruction) -> None:
    """ANGLE/BETWEEN; a,b."""
    a = vm.feature(ins.args[0], ("LINE", "PLANE"), "first feature")
    b = vm.feature(ins.args[1], ("LINE", "PLANE"), "second feature")
    vm.define(ins.target, Angle(angle_between_elements(a, b)))


def h_form(vm: VM, ins: Instruction) -> None:
    """FORM/STRAIGHTNESS, FLATNESS, ROUNDNESS."""
    kind = ins.data
    ref, criterion = ins.args
    el = vm.feature(ref, (kind,), "feature")
    hits = getattr(el, "hits", None)
    name = vm.name_of(ref)
    if hits is None:
        raise Fail("E0409", f"{name} was not measured (it has no hits), so it has no form.",
                   ref.span)
    method = "minimum_zone" if criterion == "MINZONE" else "least_squares"
    if kind == "LINE":
        if el.plane is None:
            raise Fail("E0409", f"{name} is not a 2D_LINE, so its straightness is not "
                                "defined.", ref.span)
        _need(hits, 2, "straightness")
        _, fit = fit_line_in_plane(hits, Plane(el.point, el.plane), el.direction,
                                   method=method)
    elif kind == "PLANE":
        _need(hits, 3, "flatness")
        fit = fit_plane(hits.points, method=method)
    else:
        _need(hits, 3, "roundness")
        _, fit = fit_circle_in_plane(hits, Plane(el.center, el.normal),
                                     vm.align.rot[:, 0], method=method)
    vm.define(ins.target, Form(float(fit.form_error), method, name, fit))


# --- alignment and motion ----------------------------------------------------------------

def h_align_part(vm: VM, ins: Instruction) -> None:
    """ALIGNMENT/PART; plane,line,point[,axes]: a 3-2-1 alignment."""
    plane = vm.feature(ins.args[0], ("PLANE",), "primary plane")
    line = vm.feature(ins.args[1], ("LINE",), "secondary line")
    datum = vm.feature(ins.args[2], ("POINT", "CIRCLE"), "origin")
    axes = ins.args[3]
    z = plane.normal / np.linalg.norm(plane.normal)
    x = line.direction - float(line.direction @ z) * z
    nx = float(np.linalg.norm(x))
    if nx < 1e-9:
        raise Fail("E0408", "the secondary line is perpendicular to the primary plane, so "
                            "it cannot give the x axis.")
    x = x / nx
    y = cross(z, x)
    rot = np.column_stack([x, y, z])
    p = position_of(datum)
    prev = vm.align.origin
    origin = np.zeros(3)
    for letter, e in zip("XYZ", (x, y, z), strict=True):
        src = p if letter in axes else prev
        origin += float(src @ e) * e
    vm.align = Alignment(rot, origin)
    vm.emit("align", **vm.align.to_dict())


def h_align_save(vm: VM, ins: Instruction) -> None:
    """ALIGNMENT/SAVE; name[,tag]."""
    vm.saved[ins.args[0]] = vm.align
    vm.emit("align_save", name=ins.args[0], tag=ins.args[1])


def h_align_recall(vm: VM, ins: Instruction) -> None:
    """ALIGNMENT/RECALL; name."""
    name = ins.args[0]
    if name not in vm.saved:
        raise Fail("E0406", f"no alignment has been saved as {name} so far in this run.")
    vm.align = vm.saved[name]
    vm.emit("align", **vm.align.to_dict())


def h_move_to(vm: VM, ins: Instruction) -> None:
    """MOVE/TO; x,y,z in the current alignment."""
    x, y, z = (_finite(g(vm), w) for g, w in zip(ins.args, "xyz", strict=True))
    p = vm.to_machine(x, y, z)
    vm.machine.move_to(p)
    if vm.trace is not None:
        vm.emit("move", to=[x, y, z])


def h_move_by(vm: VM, ins: Instruction) -> None:
    """MOVE/BY; dx,dy,dz along the alignment's axes."""
    d = np.array([_finite(g(vm), w) for g, w in zip(ins.args, ("dx", "dy", "dz"),
                                                      strict=True)])
    p = np.asarray(vm.machine.position(), dtype=float) + vm.align.dir_to_machine(d * vm.k)
    vm.machine.move_to(p)
    if vm.trace is not None:
        vm.emit("move", to=(vm.align.to_part(p) / vm.k).tolist())


# --- printing and control -----------------------------------------------------------------

def h_axes(vm: VM, ins: Instruction) -> None:
    """PRINT_OPTION/AXES."""
    vm.axes = ins.args[0]


def h_format(vm: VM, ins: Instruction) -> None:
    """PRINT_OPTION/FORMAT."""
    vm.format = ins.args[0]


def h_loop(vm: VM, ins: Instruction) -> int | None:
    """LOOP/TIMES; last,start,step: counter from start to last (bounds read once)."""
    last = _finite(ins.args[0](vm), "the loop's last value")
    start = _finite(ins.args[1](vm), "the loop's start")
    step = _finite(ins.args[2](vm), "the loop's step")
    if step == 0:
        raise Fail("E0410", "the loop's step must not be zero.")
    if (step > 0 and start > last) or (step < 0 and start < last):
        return ins.jump
    main = ins.data and not vm.loops
    # frame: start, last, step, body pc, iteration, is the --table main loop
    vm.loops.append([start, last, step, 0, 0, main])
    if main:
        vm.row += 1
    return None


def h_endloop(vm: VM, ins: Instruction) -> int | None:
    """ENDOF/LOOP."""
    f = vm.loops[-1]
    f[4] += 1
    c = f[0] + f[4] * f[2]
    if (f[2] > 0 and c <= f[1]) or (f[2] < 0 and c >= f[1]):
        if f[5]:
            vm.row += 1
        return ins.jump
    vm.loops.pop()
    if f[5]:
        vm.row += 1
    return None


_RELATIONS = {
    "EQ": lambda a, b: a == b, "NE": lambda a, b: a != b, "GT": lambda a, b: a > b,
    "LT": lambda a, b: a < b, "GE": lambda a, b: a >= b, "LE": lambda a, b: a <= b,
}


def _jump(vm: VM, ins: Instruction) -> int:
    pops = ins.data[1]
    for _ in range(pops):
        f = vm.loops.pop()
        if f[5]:
            vm.row += 1
    vm.emit("jump", label=ins.data[0])
    return ins.jump


def h_iftest(vm: VM, ins: Instruction) -> int | None:
    """IFTEST/rel; a,b,label."""
    rel = _RELATIONS[ins.stmt.minor]
    if rel(ins.args[0](vm), ins.args[1](vm)):
        return _jump(vm, ins)
    return None


def h_goto(vm: VM, ins: Instruction) -> int:
    """GOTO/LABEL; label."""
    return _jump(vm, ins)


def h_halt(vm: VM, ins: Instruction) -> int:
    """ENDOF/PROGRAM."""
    vm.emit("end")
    return len(vm.program.code)


HANDLERS: dict[tuple[str, str], Callable[[VM, Instruction], int | None]] = {
    ("VERSION", "NUMBER"): h_nop,
    ("UNITS", "ENGLISH"): h_units,
    ("UNITS", "METRIC"): h_units,
    ("OUTPUT", "DEVICE"): h_nop,
    ("OUTPUT", "USER_FORM"): h_nop,
    ("RESET", "OUTPUT"): h_nop,
    ("QUALIFY", "RECALL"): h_nop,
    ("QUALIFY", "OLD_TIP"): h_old_tip,
    ("SETUP", "PARAMETERS"): h_setup,
    ("CALCULATION", "COPY"): h_copy,
    ("CALCULATION", "ADD"): _calc(lambda a, b: a + b),
    ("CALCULATION", "SUB"): _calc(lambda a, b: a - b),
    ("CALCULATION", "MULTIPLY"): _calc(lambda a, b: a * b),
    ("CALCULATION", "DIVIDE"): _calc(_div),
    ("CALCULATION", "POWEROF"): _calc(_pow),
    ("FUNCTION", "SINE"): _func(math.sin, "SINE"),
    ("FUNCTION", "COSINE"): _func(math.cos, "COSINE"),
    ("FUNCTION", "TANGENT"): _func(math.tan, "TANGENT"),
    ("FUNCTION", "ARCTAN"): h_arctan,
    ("FUNCTION", "SQRT"): h_sqrt,
    ("TEXT", "DISPLAY"): h_display,
    ("TEXT", "PROMPT"): h_prompt,
    ("TEXT", "PRINTER"): h_printer,
    ("TEXT", "REPORT"): h_report,
    ("GEOMETRIC", "PLANE"): h_begin,
    ("GEOMETRIC", "2D_LINE"): h_begin,
    ("GEOMETRIC", "POINT"): h_begin,
    ("GEOMETRIC", "CIRCLE"): h_begin,
    ("MANUAL", ""): h_manual,
    ("MEASURE", ""): h_measure,
    ("RECALL", ""): h_recall,
    ("DONE", ""): h_end,
    ("INTERSECT", "POINT"): h_intersect,
    ("PROJECTION", "POINT"): h_projection,
    ("ALIGNMENT", "PART"): h_align_part,
    ("ALIGNMENT", "SAVE"): h_align_save,
    ("ALIGNMENT", "RECALL"): h_align_recall,
    ("MOVE", "TO"): h_move_to,
    ("MOVE", "BY"): h_move_by,
    ("DISTANCE", "2D"): h_distance,
    ("ANGLE", "BETWEEN"): h_angle,
    ("AUTO", "CIR"): h_auto_cir,
    ("BUFFER", "DUMP"): h_buffer_dump,
    ("FORM", "STRAIGHTNESS"): h_form,
    ("FORM", "FLATNESS"): h_form,
    ("FORM", "ROUNDNESS"): h_form,
    ("PRINT_OPTION", "AXES"): h_axes,
    ("PRINT_OPTION", "FORMAT"): h_format,
    ("LOOP", "TIMES"): h_loop,
    ("ENDOF", "LOOP"): h_endloop,
    **{("IFTEST", rel): h_iftest for rel in _RELATIONS},
    ("GOTO", "LABEL"): h_goto,
    ("PAUSE", ""): h_pause,
    ("ENDOF", "PROGRAM"): h_halt,
}
