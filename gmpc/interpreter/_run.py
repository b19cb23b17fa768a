"""The public entry points: parse, check, load and run programs; the run's result."""

from __future__ import annotations

import contextlib
import csv
import dataclasses
import gc
import io
import math
import numbers
import os
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any, NamedTuple

from .._limits import DEFAULT_MAX_STEPS, current_budget
from .._results import Result, result
from .._validation import check_int, check_option, check_positive
from ..errors import InvalidInputError, ProgramRuntimeError, ProgramSyntaxError
from ..machine import Machine
from ._avail import parse_avail
from ._avail_binder import AvailBinder
from ._avail_vm import AvailVM
from ._binder import Binder, Program
from ._dmis import parse_dmis
from ._dmis_binder import DmisBinder
from ._dmis_vm import DmisVM
from ._source import Diagnostic, SourceFile
from ._syntax import Statement

__all__ = ["parse", "check", "load_program", "run_program", "ProgramResult", "Printed",
           "RunTable", "DIALECTS", "DEFAULT_MAX_STEPS", "dialect_of", "normalise_newlines"]



class Dialect(NamedTuple):
    """A part-program language: its front end, binder, run-time state and file names."""

    name: str
    parse: Callable[[SourceFile], tuple[list[Statement], list[Diagnostic]]]
    binder: type[Binder]
    vm: type
    extensions: tuple[str, ...]


DIALECTS: dict[str, Dialect] = {
    "avail": Dialect("avail", parse_avail, AvailBinder, AvailVM, (".avail",)),
    "dmis": Dialect("dmis", parse_dmis, DmisBinder, DmisVM, (".dmi", ".dms", ".dmis")),
}


def dialect_of(path: str | os.PathLike[str]) -> str:
    """The dialect a program file is written in, by its extension (default AVAIL)."""
    suffix = Path(path).suffix.lower()
    for d in DIALECTS.values():
        if suffix in d.extensions:
            return d.name
    return "avail"


def normalise_newlines(text: str) -> str:
    """CR LF and lone CR line endings as LF, so that every front end sees lines."""
    if "\r" in text:
        text = text.replace("\r\n", "\n").replace("\r", "\n")
    return text


@contextlib.contextmanager
def _collector_paused():
    # The front end builds some ten small objects per statement that all stay alive
    # until it returns, so the cyclic collector would only rescan them: for a
    # 10 000-statement program it took 45% of parse(). They are collected as usual later.
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_enabled:
            gc.enable()


def _front_end(text: str, path: str | None, dialect: str):
    with _collector_paused():
        return _front_end_unpaused(text, path, dialect)


def _front_end_unpaused(text: str, path: str | None, dialect: str):
    if not isinstance(text, str):
        raise InvalidInputError(f"text must be the program's source as a str, got "
                                f"{type(text).__name__}.")
    name = check_option(dialect, name="dialect", choices=tuple(DIALECTS))
    d = DIALECTS[name]
    source = SourceFile(normalise_newlines(text), path)
    statements, diags = d.parse(source)
    code, more, info = d.binder(source, statements).bind()
    diags = sorted(diags + more, key=lambda d: (d.line, d.column))
    return source, statements, code, diags, info, name


def check(text: str, *, path: str | None = None, dialect: str = "avail"
          ) -> tuple[Diagnostic, ...]:
    """Parse and bind a program without running it; return every diagnostic.

    Parameters
    ----------
    text : str
        The program's source.
    path : str, optional
        The file name shown in diagnostics.
    dialect : str
        ``"avail"``.

    Returns
    -------
    tuple of Diagnostic
        Errors and warnings in source order; empty for a clean program.
    """
    return tuple(_front_end(text, path, dialect)[3])


def parse(text: str, *, path: str | None = None, dialect: str = "avail") -> Program:
    """Parse, check and lower a program.

    Raises
    ------
    ProgramSyntaxError
        For the first error; its ``diagnostics`` attribute holds all of them.
    """
    source, statements, code, diags, info, name = _front_end(text, path, dialect)
    errors = [d for d in diags if d.severity == "error"]
    if errors:
        err = errors[0].to_error()
        if len(errors) > 1:
            more = len(errors) - 1
            err = ProgramSyntaxError(
                f"{errors[0].message} (and {more} more error{'s' if more > 1 else ''})",
                line=err.line, column=err.column, source_line=err.source_line,
                path=err.path, code=err.code)
        err.diagnostics = tuple(errors)
        raise err
    return Program(source, statements, code, tuple(diags), info.get("prompts", ()),
                   info["main_loop_line"], name, info)


def read_source(path: str | os.PathLike[str]) -> str:
    """The text of a program file, with a one-sentence error naming the file."""
    p = Path(path)
    try:
        return p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InvalidInputError(f"{p}: no such program file.") from None
    except IsADirectoryError:
        raise InvalidInputError(f"{p}: is a directory, not a program file.") from None
    except UnicodeDecodeError:
        raise InvalidInputError(f"{p}: is not a UTF-8 text file.") from None


def load_program(path: str | os.PathLike[str], *, dialect: str | None = None) -> Program:
    """Read and :func:`parse` a program file.

    The dialect is chosen by the file's extension unless given: ``.dmi``, ``.dms`` and
    ``.dmis`` are DMIS, anything else AVAIL.
    """
    return parse(read_source(path), path=str(path),
                 dialect=dialect if dialect is not None else dialect_of(path))


@result
class Printed(Result):
    """One element printed while PRINT_OPTION/AXES was not empty.

    Attributes
    ----------
    line : int
        The statement that printed it.
    name : str
        The element, with its index (``P[3]``).
    kind : str
        ``POINT``, ``DISTANCE``, ...
    values : dict
        Axis letter -> value, in program units (angles in degrees), in axis order.
    row : int or None
        Its ``--table`` row, or None when it was printed in a loop other than the main
        loop.
    """

    line: int
    name: str
    kind: str
    values: dict
    row: int | None = None

    def __post_init__(self) -> None:
        # No array fields: skip the base class's copying (runs print thousands).
        pass


@result
class RunTable(Result):
    """The ``--table`` view of a run: one row per iteration of the main loop.

    Attributes
    ----------
    columns : tuple of str
        ``NAME`` for a name printed with one axis, ``NAME.AXIS`` otherwise; a second
        print of a name in the same row gets ``NAME(2)``.
    rows : tuple of dict
        Column -> value; a missing cell is absent.
    excluded : int
        Printed values that are not in the table (printed inside other loops).
    note : str or None
        Says what was left out, when anything was.
    """

    columns: tuple[str, ...]
    rows: tuple[dict, ...]
    excluded: int = 0
    note: str | None = None

    def to_csv(self) -> str:
        """The table as CSV text (full float precision, empty cells for missing)."""
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(self.columns)
        for row in self.rows:
            w.writerow([repr(row[c]) if c in row else "" for c in self.columns])
        return buf.getvalue()


@result
class ProgramResult(Result):
    """What a program run produced.

    Attributes
    ----------
    program : str
        The program file (or ``<program>``).
    complete : bool
        False for a run that stopped on an error (attached to the error as
        ``partial``); never mistake such a result for a finished inspection.
    steps : int
        Statements executed plus hits taken.
    units : str
        The program's units at the end, ``"inch"`` or ``"mm"``.
    printed : tuple of Printed
        Every printed element, in order.
    elements : dict
        Every named element at the end, read in the final alignment.
    report : tuple of str
        The report (printer output), line by line.
    messages : tuple of str
        The operator messages.
    notes : tuple of str
        Warnings about the run (unused answers, values left out of the table).
    error : dict or None
        For an incomplete run: code, message, line, column.
    main_loop_line : int or None
        The loop whose iterations are the table's rows.
    dialect : str
        ``"avail"`` or ``"dmis"``.
    outputs : tuple of dict
        DMIS: every ``OUTPUT`` record in order, ``{"label": "FA(CIR1)", "kind":
        "FEAT/CIRCLE", "values": {...}, "line": 12}``; nominals (``F()``) and actuals
        (``FA()``) are separate records.
    devices : dict
        DMIS: the text each ``DEVICE/STOR`` file received, by its resolved path. The
        library writes no file; ``gmpc run`` writes these.
    """

    program: str
    complete: bool
    steps: int
    units: str
    printed: tuple[Printed, ...]
    elements: dict
    report: tuple[str, ...]
    messages: tuple[str, ...]
    notes: tuple[str, ...] = ()
    error: dict | None = None
    main_loop_line: int | None = None
    dialect: str = "avail"
    outputs: tuple[dict, ...] = ()
    devices: dict = dataclasses.field(default_factory=dict)

    def values(self, name: str, axis: str | None = None) -> list[float]:
        """Every printed value of `name` (on `axis`, required when it has several)."""
        out = []
        for p in self.printed:
            if p.name == name:
                if axis is None:
                    if len(p.values) != 1:
                        raise InvalidInputError(
                            f"{name} is printed with axes {''.join(p.values)}; give axis=.")
                    out.append(next(iter(p.values.values())))
                elif axis.upper() in p.values:
                    out.append(p.values[axis.upper()])
        return out

    def table(self) -> RunTable:
        """One row per main-loop iteration (the rows of the thesis's Table 4.1)."""
        axes: dict[str, list[str]] = {}
        excluded = []
        for p in self.printed:
            if p.row is None:
                excluded.append(p)
                continue
            seen = axes.setdefault(p.name, [])
            for ax in p.values:
                if ax not in seen:
                    seen.append(ax)
        columns: dict[str, None] = {}
        rows: dict[int, dict] = {}
        counts: dict[tuple[int, str], int] = {}
        for p in self.printed:
            if p.row is None:
                continue
            k = counts[(p.row, p.name)] = counts.get((p.row, p.name), 0) + 1
            suffix = f"({k})" if k > 1 else ""
            row = rows.setdefault(p.row, {})
            for ax, v in p.values.items():
                col = p.name if len(axes[p.name]) == 1 else f"{p.name}.{ax}"
                col += suffix
                columns[col] = None
                row[col] = v
        return RunTable(columns=tuple(columns), rows=tuple(rows[k] for k in sorted(rows)),
                        excluded=sum(len(p.values) for p in excluded),
                        note=_excluded_note(excluded))


def _excluded_note(excluded: list[Printed]) -> str | None:
    if not excluded:
        return None
    n = sum(len(p.values) for p in excluded)
    lines = sorted({p.line for p in excluded})
    where = f"line {lines[0]}" if len(lines) == 1 else f"lines {lines[0]}-{lines[-1]}"
    return (f"{n} values printed inside loops other than the main loop ({where}) are not "
            "in the table; they are in the report and --json.")


def _result(vm: Any, *, complete: bool, error: ProgramRuntimeError | None) -> ProgramResult:
    notes = list(vm.run_notes(complete))
    printed = tuple(Printed(line=p["line"], name=p["name"], kind=p["kind"],
                            values=p["values"], row=p["row"]) for p in vm.printed)
    elements = vm.element_dicts()
    err = None
    if error is not None:
        err = {"code": error.code, "message": error.message, "line": error.line,
               "column": error.column}
    res = ProgramResult(program=vm.program.source.name, complete=complete, steps=vm.steps,
                        units=vm.units, printed=printed, elements=elements,
                        report=tuple(vm.report), messages=tuple(vm.messages),
                        notes=tuple(notes), error=err, main_loop_line=vm.program.main_loop_line,
                        dialect=vm.program.dialect,
                        outputs=tuple(getattr(vm, "outputs", ())),
                        devices=vm.device_texts() if hasattr(vm, "device_texts") else {})
    tnote = _excluded_note([p for p in printed if p.row is None])
    if tnote:
        object.__setattr__(res, "notes", res.notes + (tnote,))
    return res


def run_program(program: Program, machine: Machine, *,
                answers: Mapping[str, float] | None = None,
                ask: Callable[[str, str], float] | None = None,
                max_steps: int | None = None,
                timeout: float | None = None,
                trace: Callable[[dict], None] | None = None,
                on_print: Callable[[str], None] | None = None,
                on_message: Callable[[str], None] | None = None,
                progress: Callable[[int], None] | None = None,
                output_dir: str | os.PathLike[str] | None = None,
                allow_paths: tuple = (),
                protected: tuple = (),
                device_files: bool = True) -> ProgramResult:
    """Run a program on a machine.

    Parameters
    ----------
    program : Program
        From :func:`parse` or :func:`load_program`.
    machine : Machine
        Any object with the :class:`~gmpc.machine.Machine` methods: the simulated CMM,
        :class:`~gmpc.machine.DryRunMachine`, or an adapter to a real one.
    answers : mapping of str to float, optional
        TEXT/PROMPT answers keyed by the receiving ``NAME.SLOT`` (``"WID.SC2"``).
    ask : callable, optional
        ``ask(name, text) -> float`` for prompts without a scripted answer. Without
        it such a prompt stops the run with an error that names it.
    max_steps : int, optional
        The most statements (and hits) a run may execute; default the budget's
        (``gmpc.budget``, 100 000 unless changed).
    timeout : float, optional
        The most seconds of wall-clock time a run may take, default the budget's (no
        limit unless changed); a run over it stops with error E0412 within
        milliseconds.
    trace : callable, optional
        Receives one dict per event: ``stmt``, ``assign``, ``define``, ``move``,
        ``hit``, ``prompt``, ``print``, ``align``, ``jump``, ...
    on_print, on_message : callable, optional
        Receive each report line and each operator message as it is produced.
    progress : callable, optional
        Called with the number of steps done, every 256 steps (for a progress bar).
    output_dir : path, optional
        DMIS: the run's folder, against which ``DEVICE/STOR`` files are resolved and to
        which they are confined (default: the current directory).
    allow_paths : sequence of path
        DMIS: more folders that ``DEVICE/STOR`` files may name.
    protected : sequence of path
        DMIS: files no device may name (the run's inputs; the program always is one).
    device_files : bool
        DMIS: False when the output goes elsewhere (``gmpc run --dmis-output``): then
        ``DEVICE/STOR`` names are recorded but neither resolved nor confined.

    Returns
    -------
    ProgramResult

    Raises
    ------
    ProgramRuntimeError
        With the line of the failing statement; ``partial`` holds the incomplete
        :class:`ProgramResult`.
    """
    if not isinstance(program, Program):
        raise InvalidInputError(f"program must be a Program from parse() or "
                                f"load_program(), got {type(program).__name__}.")
    if not isinstance(machine, Machine):
        raise InvalidInputError(f"machine must implement the Machine protocol (units, "
                                f"move_to, probe, manual_hits, select_tool, position), got "
                                f"{type(machine).__name__}.")
    limits = current_budget()
    steps = check_int(limits.max_steps if max_steps is None else max_steps,
                      name="max_steps", minimum=1)
    timeout = limits.timeout if timeout is None else timeout
    limit = None if timeout is None else check_positive(timeout, name="timeout")
    clean: dict[str, float] = {}
    for key, value in (answers or {}).items():
        if not isinstance(key, str):
            raise InvalidInputError(f"answers keys must be names such as 'WID.SC2', got "
                                    f"{key!r}.")
        if isinstance(value, bool) or not isinstance(value, numbers.Real) or not \
                math.isfinite(float(value)):
            raise InvalidInputError(f"answers[{key!r}] must be a finite number, got "
                                    f"{value!r}.")
        clean[key] = float(value)
    extra: dict[str, Any] = {}
    if program.dialect == "dmis":
        extra = {"output_dir": output_dir, "allow_paths": tuple(allow_paths),
                 "protected": tuple(protected), "device_files": bool(device_files)}
    vm = DIALECTS[program.dialect].vm(
        program, machine, answers=clean, ask=ask, max_steps=steps, timeout=limit,
        trace=trace, on_print=on_print, on_message=on_message, **extra)
    vm.progress = progress
    try:
        vm.run()
    except ProgramRuntimeError as err:
        err.partial = _result(vm, complete=False, error=err)
        raise
    return _result(vm, complete=True, error=None)
