"""DMIS expressions compiled to small closures, with their static checks.

A value is a float, a str or a bool. Arithmetic takes numbers, ``CONCAT`` and ``STR``
make text, relations compare two numbers or two texts, and ``.AND.``, ``.OR.`` and
``.NOT.`` take truth values. Trigonometric functions read and return angles in the
program's angle unit (``UNITS/...,ANGDEC`` or ``ANGRAD``). Nothing is evaluated as Python:
each node becomes a closure over its operands' closures.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

from ._dmis_words import FUNCTIONS
from ._syntax import Label, Num, Op, Ref, Text
from ._vm import Fail, divide, power

__all__ = ["ExprCompiler", "Getter", "number_of", "text_of", "truth_of", "format_value"]

Getter = Callable[[Any], Any]


def _kind(v: Any) -> str:
    if isinstance(v, bool):
        return "a truth value"
    if isinstance(v, str):
        return "text"
    return "a number"


def number_of(v: Any, what: str) -> float:
    """`v` as a finite number, or a run-time error naming `what`."""
    if isinstance(v, bool) or not isinstance(v, int | float):
        raise Fail("E0413", f"{what} must be a number, but it is {_kind(v)} ({v!r}).")
    if not math.isfinite(v):
        raise Fail("E0402", f"{what} is not a finite number ({v!r}).")
    return float(v)


def text_of(v: Any, what: str) -> str:
    """`v` as text, or a run-time error."""
    if not isinstance(v, str):
        raise Fail("E0413", f"{what} must be text, but it is {_kind(v)} ({v!r}).")
    return v


def truth_of(v: Any, what: str) -> bool:
    """`v` as a truth value (a number is true when it is not zero)."""
    if isinstance(v, bool):
        return v
    if isinstance(v, str):
        raise Fail("E0413", f"{what} must be a truth value, but it is text ({v!r}).")
    return v != 0


def format_value(v: Any) -> str:
    """A value as WRITE and STR show it: text as is, numbers with up to 10 digits."""
    if isinstance(v, bool):
        return ".TRUE." if v else ".FALSE."
    if isinstance(v, str):
        return v
    if float(v).is_integer() and abs(v) < 1e15:
        return str(int(v))
    return f"{v:.10g}"


def _checked(value: float, what: str) -> float:
    if not math.isfinite(value):
        raise Fail("E0402", f"{what} is not a finite number.")
    return value


_ARITH = {"+": lambda a, b: a + b, "-": lambda a, b: a - b, "*": lambda a, b: a * b,
          "/": divide, "**": power}
_REL = {"EQ": lambda a, b: a == b, "NE": lambda a, b: a != b, "LT": lambda a, b: a < b,
        "LE": lambda a, b: a <= b, "GT": lambda a, b: a > b, "GE": lambda a, b: a >= b}


def _domain(name: str, x: float, ok: bool) -> None:
    if not ok:
        raise Fail("E0402", f"{name}({format_value(x)}) is not a real number.")


def _unary(vm: Any, name: str, x: float) -> float:
    if name in ("SIN", "COS", "TAN"):
        return getattr(math, name.lower())(vm.to_radians(x))
    if name in ("ASIN", "ACOS"):
        _domain(name, x, -1.0 <= x <= 1.0)
        return vm.from_radians(getattr(math, name.lower())(x))
    if name == "ATAN":
        return vm.from_radians(math.atan(x))
    if name == "SQRT":
        _domain(name, x, x >= 0)
        return math.sqrt(x)
    if name in ("LN", "LOG"):
        _domain(name, x, x > 0)
        return math.log(x) if name == "LN" else math.log10(x)
    if name == "EXP":
        try:
            return math.exp(x)
        except OverflowError:
            raise Fail("E0402", f"EXP({format_value(x)}) is too large.") from None
    if name == "ABS":
        return abs(x)
    if name == "INT":
        return float(math.trunc(x))
    if name == "NINT":
        return float(math.floor(x + 0.5))
    if name == "DTOR":
        return math.radians(x)
    if name == "RTOD":
        return math.degrees(x)
    return x  # REAL, DBLE


class ExprCompiler:
    """Compiles expression nodes; reports unknown variables and misplaced labels.

    Parameters
    ----------
    error : callable
        ``error(code, message, span)``, the binder's diagnostic sink.
    variables : dict
        The declared variables so far: name -> type.
    """

    def __init__(self, error: Callable[..., None], variables: dict[str, str]) -> None:
        self.error = error
        self.variables = variables

    def compile(self, node: Any, what: str) -> Getter:
        """A getter for `node`'s value; `what` names it in messages."""
        if isinstance(node, Num):
            value = node.value
            return lambda vm: value
        if isinstance(node, Text):
            text = node.value
            return lambda vm: text
        if isinstance(node, Ref):
            return self.variable(node)
        if isinstance(node, Label):
            self.error("E0103", f"{what} must be a value, but {node.text()} is a label; "
                                "reading values of features (VALUE/) is outside gmpc's "
                                "DMIS subset", node.span)
            return lambda vm: 0.0
        return self.op(node, what)

    def variable(self, ref: Ref) -> Getter:
        """A getter for a declared variable."""
        name = ref.base
        if name not in self.variables:
            from ._source import did_you_mean

            hint = did_you_mean(name, self.variables)
            fix = hint or f"; declare it first, as in DECL/LOCAL,DOUBLE,{name}"
            self.error("E0201", f"{name} is not a declared variable{fix}", ref.span)
            return lambda vm: 0.0
        return lambda vm: vm.get_var(name)

    def op(self, node: Op, what: str) -> Getter:
        """A getter for an operator or a function call."""
        op, span = node.op, node.span
        args = [self.compile(a, what) for a in node.args]
        if op == "()":
            return args[0]
        if op in _ARITH:
            fn = _ARITH[op]
            a, b = args

            def arith(vm: Any) -> float:
                x = number_of(a(vm), f"the left side of {op}")
                y = number_of(b(vm), f"the right side of {op}")
                return _checked(fn(x, y), f"the result of {op}")
            return arith
        if op == "NEG":
            (a,) = args
            return lambda vm: -number_of(a(vm), "the operand of '-'")
        if op in _REL:
            rel = _REL[op]
            a, b = args

            def compare(vm: Any) -> bool:
                x, y = a(vm), b(vm)
                if isinstance(x, str) != isinstance(y, str):
                    raise Fail("E0413", f".{op}. compares {_kind(x)} with {_kind(y)}.")
                return rel(x, y)
            return compare
        if op in ("AND", "OR"):
            a, b = args
            if op == "AND":
                return lambda vm: truth_of(a(vm), ".AND.") and truth_of(b(vm), ".AND.")
            return lambda vm: truth_of(a(vm), ".OR.") or truth_of(b(vm), ".OR.")
        if op == "NOT":
            (a,) = args
            return lambda vm: not truth_of(a(vm), ".NOT.")
        return self.call(op, args, span)

    def call(self, name: str, args: list[Getter], span: Any) -> Getter:
        """A getter for a function call, its argument count checked now."""
        lo, hi = FUNCTIONS[name]
        if not lo <= len(args) <= hi:
            want = f"{lo}" if lo == hi else f"{lo} to {hi}"
            self.error("E0102", f"{name}() takes {want} argument{'s' if hi > 1 else ''}, "
                                f"got {len(args)}", span)
            return lambda vm: 0.0
        if name == "STR":
            (a,) = args
            return lambda vm: format_value(a(vm))
        if name == "CONCAT":
            return lambda vm: "".join(text_of(g(vm), "an argument of CONCAT")
                                      for g in args)
        if name == "LEN":
            (a,) = args
            return lambda vm: float(len(text_of(a(vm), "the argument of LEN")))
        if len(args) == 1:
            (a,) = args
            return lambda vm: _checked(_unary(vm, name, number_of(a(vm), f"the argument "
                                                                   f"of {name}")), name)
        return self.numeric_n(name, args)

    @staticmethod
    def numeric_n(name: str, args: list[Getter]) -> Getter:
        """Functions of two or more numbers: ATAN2, MOD, SIGN, MN, MX."""
        def values(vm: Any) -> list[float]:
            return [number_of(g(vm), f"an argument of {name}") for g in args]

        if name == "ATAN2":
            return lambda vm: vm.from_radians(math.atan2(*values(vm)))
        if name == "MOD":
            def mod(vm: Any) -> float:
                a, b = values(vm)
                if b == 0:
                    raise Fail("E0401", f"MOD({format_value(a)},0) divides by zero.")
                return math.fmod(a, b)
            return mod
        if name == "SIGN":
            return lambda vm: math.copysign(abs(values(vm)[0]), values(vm)[1])
        if name == "MN":
            return lambda vm: min(values(vm))
        return lambda vm: max(values(vm))
