"""Benchmark: parse and run 10 000-statement AVAIL and DMIS programs on the dry-run machine.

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

import os
import statistics
import sys
import time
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


def cpu_median(func, repeat: int = 5) -> float:
    """Median CPU time of this process for one call (immune to other jobs' load)."""
    func()
    samples = []
    for _ in range(repeat):
        t0 = time.process_time()
        func()
        samples.append(time.process_time() - t0)
    return statistics.median(samples)


def main() -> None:
    from lark import Lark

    text = make_program()
    n_groups = N_STATEMENTS // 10
    program = parse(text)
    n = len(program)
    lark_parser = Lark(_LARK_GRAMMAR, parser="lalr", lexer="contextual",
                       propagate_positions=True)
    lark_parser.parse(text)  # check that the baseline grammar accepts the program

    def parse_only():
        return parse(text)

    def run_only():
        return run_program(program, DryRunMachine(units="inch"))

    def both():
        return run_program(parse(text), DryRunMachine(units="inch"))

    def lark_only():
        return lark_parser.parse(text)

    def floor():
        return machine_floor(n_groups, DryRunMachine(units="inch"))

    stages = [("parse + check + lower (gmpc front end)", parse_only),
              ("parse only (lark LALR, same grammar): baseline", lark_only),
              ("run on DryRunMachine", run_only),
              ("machine calls alone (1000 moves + 1000 probes): floor", floor),
              ("parse and run, total", both)]
    wall = {name: median_time(f, repeat=5, min_time=0.5) for name, f in stages}
    cpu = {name: cpu_median(f) for name, f in stages}
    names = [name for name, _ in stages]
    rows = []
    for name in names:
        w, c = wall[name], cpu[name]
        rate_w = f"{n / w:,.0f}" if "floor" not in name else ""
        rate_c = f"{n / c:,.0f}" if "floor" not in name else ""
        rows.append([name, f"{w * 1e3:.1f}", rate_w, f"{c * 1e3:.1f}", rate_c])
    rows[-1] = [f"**{cell}**" if cell else cell for cell in rows[-1]]
    total_c, total_w = cpu[names[-1]], wall[names[-1]]
    verdict = (f"Parse and run together: {n / total_c:,.0f} statements per second of CPU time "
               f"({n / total_c / 20_000:.1f} times the goal of 20 000), "
               f"{n / total_w:,.0f} per second of wall time on the loaded machine. The gmpc "
               f"front end parses, checks and lowers {cpu[names[1]] / cpu[names[0]]:.1f} "
               "times faster (CPU time) than lark merely parses the same text; the machine "
               "calls take "
               f"{cpu[names[3]] / cpu[names[2]]:.0%} of the run.")
    body = "\n".join([
        "## Interpreter: a 10 000-statement program on the dry-run machine",
        "",
        f"`tests/benchmarks/bench_interpreter.py`. The program has {n:,} statements in "
        "groups of ten (arithmetic, a move, a measured point, a printed distance, a "
        "test and a label); every statement runs once. Each time is the median of 5 "
        "samples, of wall time and of this process's CPU time. The machine is shared with "
        f"other jobs (load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores when "
        "this was measured), so wall times read high and vary from run to run; CPU times "
        "measure gmpc's own work.",
        "",
        markdown_table(["stage", "wall time (ms)", "statements / s (wall)",
                        "CPU time (ms)", "statements / s (CPU)"], rows),
        "",
        verdict,
        "",
        f"Measured on {machine_line()}.",
    ])
    print(body)
    write_section("interpreter", body)


# --- DMIS ------------------------------------------------------------------------------------

# Ten statements per group, the same mix in DMIS: arithmetic, a move, a measured point
# (MEAS, PTMEAS, ENDMES), a test with its text, and a jump label.
_DMIS_GROUP = """\
X=ASSIGN/BASE+{i}
Y=ASSIGN/X*0.01
Z=ASSIGN/SIN(Y)
GOTO/Y,1,2
MEAS/POINT,F(P),1
  PTMEAS/CART,Y,Z,0,0,0,1
ENDMES
IF/(Y.GT.1000)
  TEXT/OUTFIL,'BIG'
ENDIF
"""

_DMIS_LARK = r"""
start: _NL* (stmt _NL+)* stmt?
stmt: "(" NAME ")" -> jump_label
    | (target "=")? WORD ("/" args)?
target: label | WORD
label: WORD "(" NAME ")"
args: expr ("," expr)*
?expr: and_ (OR and_)*
?and_: not_ (AND not_)*
?not_: NOT not_ | rel
?rel: sum (RELOP sum)?
?sum: product (("+" | "-") product)*
?product: unary (("*" | "/") unary)*
?unary: ("-" | "+") unary | power
?power: atom ("**" unary)?
?atom: NUMBER | STRING | DWORD | WORD "(" expr ("," expr)* ")" -> call | WORD
     | "(" expr ")"
NAME: /[A-Za-z0-9_]+/
RELOP: /\.(EQ|NE|LT|LE|GT|GE)\./i
AND: /\.AND\./i
OR: /\.OR\./i
NOT: /\.NOT\./i
NUMBER: /(\d+(\.(?![A-Za-z])\d*)?|\.\d+)([eE][+-]?\d+)?/
DWORD.2: /\d+(?![eE][+-]?\d)[A-Za-z_][A-Za-z0-9_]*/
WORD: /[A-Za-z_][A-Za-z0-9_]*/
STRING: /'[^'\n]*'/
COMMENT: /\$\$[^\n]*/
_NL: /\n/
%ignore /[ \t]+/
%ignore /\$[ \t]*\n/
%ignore COMMENT
"""


def make_dmis_program(n: int = N_STATEMENTS) -> str:
    """An n-statement DMIS program (n a multiple of 10) and its six framing statements."""
    head = ("DMISMN/'BENCH',05.3\nUNITS/MM,ANGDEC\nDECL/LOCAL,DOUBLE,BASE,X,Y,Z\n"
            "F(P)=FEAT/POINT,CART,0,0,0,0,0,1\n")
    return head + "".join(_DMIS_GROUP.format(i=i) for i in range(n // 10)) + "ENDFIL\n"


def main_dmis() -> None:
    from lark import Lark

    text = make_dmis_program()
    program = parse(text, dialect="dmis")
    n = len(program)
    lark_parser = Lark(_DMIS_LARK, parser="lalr", lexer="contextual",
                       propagate_positions=True)
    lark_parser.parse(text)  # check that the baseline grammar accepts the program

    def parse_only():
        return parse(text, dialect="dmis")

    def run_only():
        return run_program(program, DryRunMachine())

    def both():
        return run_program(parse(text, dialect="dmis"), DryRunMachine())

    def lark_only():
        return lark_parser.parse(text)

    stages = [("parse + check + lower (gmpc DMIS front end)", parse_only),
              ("parse only (lark LALR, same grammar): baseline", lark_only),
              ("run on DryRunMachine", run_only),
              ("parse and run, total", both)]
    wall = {name: median_time(f, repeat=5, min_time=0.5) for name, f in stages}
    cpu = {name: cpu_median(f) for name, f in stages}
    names = [name for name, _ in stages]
    rows = []
    for name in names:
        w, c = wall[name], cpu[name]
        rows.append([name, f"{w * 1e3:.1f}", f"{n / w:,.0f}", f"{c * 1e3:.1f}",
                     f"{n / c:,.0f}"])
    rows[-1] = [f"**{cell}**" for cell in rows[-1]]
    res = both()
    # The work was done: DMISMN, UNITS and ENDFIL echoed, every point measured, and one
    # step per statement (the test's text is skipped, the hit counts instead).
    assert res.complete and len(res.report) == 3
    assert res.steps == n and len(res.elements["FA(P)"]["points"]) == 1
    total_c = cpu[names[-1]]
    verdict = (f"Parse and run together: {n / total_c:,.0f} statements per second of CPU "
               f"time. The gmpc DMIS front end parses, checks and lowers "
               f"{cpu[names[1]] / cpu[names[0]]:.1f} times faster (CPU time) than lark "
               "merely parses the same text, so it stays hand-written, like AVAIL's.")
    body = "\n".join([
        "## Interpreter: a 10 000-statement DMIS program on the dry-run machine",
        "",
        f"`tests/benchmarks/bench_interpreter.py`. The program has {n:,} statements in "
        "groups of ten (three assignments, a move, a measured point, a test and its text); "
        "every statement is checked, and all but the test's text run. Each time is the "
        "median of 5 samples, of wall time and of this process's CPU time (load average "
        f"{os.getloadavg()[0]:.1f} on {os.cpu_count()} cores when this was measured).",
        "",
        markdown_table(["stage", "wall time (ms)", "statements / s (wall)",
                        "CPU time (ms)", "statements / s (CPU)"], rows),
        "",
        verdict,
        "",
        f"Measured on {machine_line()}.",
    ])
    print(body)
    write_section("interpreter-dmis", body)


if __name__ == "__main__":
    main()
    main_dmis()
