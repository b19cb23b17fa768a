"""Benchmark: parse and run a 10 000-statement AVAIL program on the dry-run machine.

Goal (issue 6): at least 20 000 statements per second, parse and run together.

Baselines measured in the same run:

* a lark LALR parser (contextual lexer, positions on) for the same statement grammar,
  parsing the same text: the parser library the design notes suggested, against the
  hand-written front end gmpc uses;
* the machine floor: the same number of ``DryRunMachine.probe`` and ``move_to`` calls
  made directly, with no interpreter.

Run: ``PYTHONPATH=$PWD python tests/benchmarks/bench_interpreter.py``
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from gmpc.interpreter import parse, run_program  # noqa: E402
from gmpc.machine import DryRunMachine  # noqa: E402
from tests.benchmarks._report import (  # noqa: E402
    machine_line,
    markdown_table,
    median_time,
    write_section,
)

N_STATEMENTS = 10_000

# Ten statements per group: arithmetic, a move, a measured point, a distance (printed)
# and a jump-free test, the mix of the thesis's programs without operator hits.
_GROUP = """\
X{i}.SC2 = CALCULATION/ADD; BASE.SC2,{i}
Y{i}.SC2 = CALCULATION/MULTIPLY; X{i}.SC2,0.01
Z{i}.SC2 = FUNCTION/SINE; Y{i}.SC2
MOVE/TO; Y{i}.SC2,1,2
P{i} = GEOMETRIC/POINT; YES
  MEASURE/; Y{i}.SC2,Z{i}.SC2,0,0,0,-1
  DONE/;
D{i} = DISTANCE/2D; ORIGIN,P{i}
IFTEST/GT; D{i}.SC2,1000,SKIP{i}
SKIP{i} = LABEL/;
"""


def make_program(n: int = N_STATEMENTS) -> str:
    """An n-statement program (n a multiple of 10) plus its two setup statements."""
    head = "BASE.SC2 = CALCULATION/COPY; 0\nPRINT_OPTION/AXES; D\n"
    return head + "".join(_GROUP.format(i=i) for i in range(n // 10))


_LARK_GRAMMAR = r"""
start: (stmt? _NL)* stmt?
stmt: (ref "=")? WORD "/" minor? ";" args?
minor: WORD | DWORD
args: arg tail* | tail+
tail: "," arg?
arg: "-" operand | operand | DWORD | TEXT
operand: NUMBER | ref
ref: WORD ("[" NUMBER? "]")? ("." WORD)?
TEXT: /\{[^}]*\}/
NUMBER: /(\d+\.\d*|\.\d+|\d+)([eE][+-]?\d+)?/
DWORD.2: /\d+(?![eE][+-]?\d)[A-Za-z_][A-Za-z0-9_]*/
WORD: /[A-Za-z_][A-Za-z0-9_]*/
COMMENT: /^[ \t]*![^\n]*/m
_NL: /\r?\n/
%ignore /[ \t]+/
%ignore COMMENT
"""


def machine_floor(n_points: int, machine: DryRunMachine) -> None:
    """The probe and move calls the program makes, without an interpreter."""
    approach = np.array([0.0, 0.0, -1.0])
    for i in range(n_points):
        y = 0.01 * i
        machine.move_to(np.array([y, 1.0, 2.0]))
        machine.probe(np.array([y, np.sin(y), 0.0]), approach, 0.5)


def main() -> None:
    from lark import Lark

    text = make_program()
    n_groups = N_STATEMENTS // 10
    program = parse(text)
    n = len(program)
    lark_parser = Lark(_LARK_GRAMMAR, parser="lalr", lexer="contextual",
                       propagate_positions=True)
    lark_parser.parse(text)  # check that the baseline grammar accepts the program

    t_parse = median_time(lambda: parse(text), repeat=5, min_time=0.5)
    t_run = median_time(lambda: run_program(program, DryRunMachine(units="inch")),
                        repeat=5, min_time=0.5)
    t_total = median_time(lambda: run_program(parse(text), DryRunMachine(units="inch")),
                          repeat=5, min_time=0.5)
    t_lark = median_time(lambda: lark_parser.parse(text), repeat=5, min_time=0.5)
    t_floor = median_time(lambda: machine_floor(n_groups, DryRunMachine(units="inch")),
                          repeat=5, min_time=0.5)
    rate = n / t_total
    rows = [
        ["parse + check + lower (gmpc front end)", f"{t_parse * 1e3:.1f}",
         f"{n / t_parse:,.0f}", ""],
        ["parse only (lark LALR, same grammar): baseline", f"{t_lark * 1e3:.1f}",
         f"{n / t_lark:,.0f}", f"gmpc front end {t_lark / t_parse:.1f}x faster"],
        ["run on DryRunMachine", f"{t_run * 1e3:.1f}", f"{n / t_run:,.0f}", ""],
        ["machine calls alone (1000 moves + 1000 probes): floor", f"{t_floor * 1e3:.1f}",
         "", f"{t_floor / t_run:.0%} of the run time"],
        ["**parse and run, total**", f"**{t_total * 1e3:.1f}**", f"**{rate:,.0f}**",
         f"goal 20,000/s: {'met' if rate >= 20_000 else 'NOT met'} "
         f"({rate / 20_000:.1f}x)"],
    ]
    body = "\n".join([
        "## Interpreter: a 10 000-statement program on the dry-run machine",
        "",
        f"`tests/benchmarks/bench_interpreter.py`. The program has {n:,} statements in "
        "groups of ten (arithmetic, a move, a measured point, a printed distance, a "
        "test and a label); every statement runs once. Medians of 5 samples; the machine "
        "is shared with other jobs, so the absolute times are noisy.",
        "",
        markdown_table(["stage", "median time (ms)", "statements / s", "comparison"], rows),
        "",
        f"Measured on {machine_line()}.",
    ])
    print(body)
    write_section("interpreter", body)


if __name__ == "__main__":
    main()
