"""The part-program interpreter: AVAIL and a DMIS subset.

Programs written in AVAIL, the language of the thesis's Brown & Sharpe CMM (its
Appendices A and B), and in DMIS, the language of today's CMM software, run on any
:class:`~gmpc.machine.Machine`: the simulated CMM, the dry-run machine, or an adapter to
a real one. The pipeline is

    source -> dialect front end (AVAIL or DMIS) -> statements -> binder (registry,
    static checks) -> flat instruction list -> executor -> Machine

The front end, the command table, the binder's checks and the handlers are per dialect;
the binder's core and the executor's are shared. See ``docs/avail.md`` and
``docs/dmis.md``.

Examples
--------
>>> from gmpc.interpreter import parse, run_program
>>> from gmpc.machine import DryRunMachine
>>> prog = parse('''
... A.SC2 = CALCULATION/COPY; 2
... PRINT_OPTION/AXES; D
... B.SC2 = CALCULATION/POWEROF; A.SC2,10
... ''')
>>> run_program(prog, DryRunMachine()).values("B")
[1024.0]
"""

from ._binder import Program
from ._literals import program_literal
from ._registry import COMMANDS, Command
from ._run import (
    DEFAULT_MAX_STEPS,
    Printed,
    ProgramResult,
    RunTable,
    check,
    dialect_of,
    load_program,
    parse,
    read_source,
    run_program,
)
from ._source import Diagnostic, render_diagnostics

__all__ = [
    "parse",
    "check",
    "dialect_of",
    "load_program",
    "read_source",
    "run_program",
    "Program",
    "ProgramResult",
    "Printed",
    "RunTable",
    "Diagnostic",
    "render_diagnostics",
    "COMMANDS",
    "Command",
    "program_literal",
    "DEFAULT_MAX_STEPS",
]
