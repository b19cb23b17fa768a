"""``gmpc run`` and ``gmpc check``: run a part program on the simulated CMM, or lint it."""

from __future__ import annotations

import contextlib
import json
import math
import sys
from pathlib import Path
from typing import Any

import click

from .._progress import Progress
from ._common import EXIT_NONCONFORMING, dumps, echo_json
from ._options import budget_options


def _parse_answer(ctx: click.Context, param: click.Parameter, values: tuple[str, ...]
                  ) -> dict[str, float]:
    out: dict[str, float] = {}
    for text in values:
        name, sep, value = text.partition("=")
        if not sep or not name.strip():
            raise click.BadParameter(f"expected NAME=VALUE such as WID.SC2=3.5, got {text!r}.")
        try:
            number = float(value)
        except ValueError:
            raise click.BadParameter(f"the value of {name.strip()} must be a number, got "
                                     f"{value!r}.") from None
        if not math.isfinite(number):
            raise click.BadParameter(f"the value of {name.strip()} must be finite, got "
                                     f"{value!r}.")
        out[name.strip().upper()] = number
    return out


def _render_error(exc: Any) -> str:
    """A program error with its position and caret, as ``gmpc check`` shows them."""
    from ..interpreter import Diagnostic
    from ..interpreter._source import Span

    diags = getattr(exc, "diagnostics", None)
    if diags:
        return "\n\n".join(d.render() for d in diags)
    if exc.line is None:
        return f"error: {exc}"
    span = getattr(exc, "span", None) or Span(exc.line, exc.column or 1,
                                              (exc.column or 1) + 1)
    d = Diagnostic("error", exc.code or "E0400", exc.message, span, exc.source_line or "",
                   exc.path)
    return d.render()


def _write(path: str, text: str) -> None:
    from .._files import write_text_atomic

    write_text_atomic(path, text)


def _part_file(program: str, part: str | None, dry_run: bool) -> Path | None:
    """The run file of the machine: --part, the sidecar, or None on the dry-run machine.

    --part is a file or a shipped part's name (``gmpc part list``).
    """
    if dry_run:
        return None
    if part:
        from ._options import resolve_part

        return resolve_part(part, option="--part")
    if not Path(program).is_file():  # say so before looking for its sidecar
        raise click.ClickException(f"{program}: no such program file.")
    path = Path(program).with_suffix(".toml")
    if not path.exists():
        raise click.ClickException(f"{path}: no such part file; the program has no sidecar "
                                   f"{path.name} beside it, so give --part FILE (or "
                                   "--dry-run).")
    return path


def _machine(part_file: Path | None, seed: int | None):
    """The machine, its answers and a description, from the part file or --dry-run."""
    if part_file is None:
        from ..machine import DryRunMachine

        return DryRunMachine(units="inch"), {}, "the dry-run machine (nominal hits)"
    try:
        from ..simulator import load_setup
    except ImportError:  # pragma: no cover - only before the simulator is installed
        raise click.ClickException("the simulated CMM (gmpc.simulator) is not available in "
                                   "this installation; use --dry-run.") from None
    setup = load_setup(part_file, seed=seed)
    where = f"{part_file}" + (f" (seed {seed})" if seed is not None else "")
    return setup.machine, dict(setup.answers), where


@click.command()
@click.argument("program", type=click.Path(dir_okay=False))
@click.option("--part", type=click.Path(dir_okay=False), default=None,
              help="The part and machine file (TOML); default: PROGRAM's sidecar .toml.")
@click.option("--answer", "answers", multiple=True, callback=_parse_answer,
              metavar="NAME=VALUE", help="Answer a TEXT/PROMPT, e.g. WID.SC2=3.5 "
                                         "(repeatable; overrides the part file).")
@click.option("--seed", type=int, default=None, help="Seed of the simulated machine.")
@click.option("--report", "report_path", type=click.Path(dir_okay=False), default=None,
              help="Write the report here instead of stdout.")
@click.option("--json", "json_path", type=click.Path(dir_okay=False), default=None,
              help="Write the printed values and final elements as JSON.")
@click.option("--table", "table_path", type=click.Path(dir_okay=False), default=None,
              help="Write one CSV row per main-loop iteration, one column per printed "
                   "name (for gmpc stats).")
@click.option("--trace", "trace_path", type=click.Path(dir_okay=False), default=None,
              help="Write a JSON-lines trace: statements, moves, hits, prompts, ...")
@click.option("--dmis-output", "dmis_path", type=click.Path(dir_okay=False), default=None,
              help="DMIS: write the program's output (OUTPUT records, TEXT/OUTFIL) here "
                   "in DMIS's output form, instead of to the files it opens with "
                   "DEVICE/STOR.")
@click.option("--allow-path", "allow", multiple=True, type=click.Path(file_okay=False),
              metavar="DIR", help="DMIS: a folder that DEVICE/STOR files may name besides "
                                  "the current one (repeatable).")
@click.option("--dry-run", is_flag=True,
              help="Run on the dry-run machine (every hit at its nominal point).")
@budget_options(steps=True)
def run(program: str, part: str | None, answers: dict[str, float], seed: int | None,
        report_path: str | None, json_path: str | None, table_path: str | None,
        trace_path: str | None, dmis_path: str | None, allow: tuple[str, ...],
        dry_run: bool) -> None:
    """Run the part PROGRAM on the simulated CMM.

    PROGRAM is AVAIL, or DMIS when its name ends in .dmi, .dms or .dmis. The part,
    where the simulated operator takes manual hits and the prompt answers come from
    PROGRAM's sidecar (the same name with .toml) unless --part is given. The report
    goes to stdout (or --report); operator messages go to stderr. Prompts with no
    answer are asked on a terminal and are an error otherwise. No output may name
    PROGRAM or the part file; each output replaces its file atomically. A DMIS run
    whose OUTPUT finds a tolerance out (OUTOL) exits with status 4.
    """
    from .._limits import current_budget
    from ..errors import ProgramError
    from ..interpreter import load_program, run_program
    from ._outputs import check_outputs

    outputs = {"--report": report_path, "--json": json_path, "--table": table_path,
               "--trace": trace_path, "--dmis-output": dmis_path}
    part_file = _part_file(program, part, dry_run)
    # Every output is the option's own (replaced atomically) and never an input.
    check_outputs(inputs=[program, part_file], reports=outputs)
    limits = current_budget()
    try:
        prog = load_program(program)
    except ProgramError as exc:
        click.echo(_render_error(exc), err=True)
        raise click.exceptions.Exit(1) from None
    if prog.dialect != "dmis" and (dmis_path or allow):
        option = "--dmis-output" if dmis_path else "--allow-path"
        raise click.UsageError(f"{option} applies to DMIS programs (.dmi, .dms, .dmis), "
                               f"and {program} is AVAIL.")
    dmis = {} if prog.dialect != "dmis" else {
        "output_dir": Path.cwd(), "allow_paths": tuple(Path(a) for a in allow),
        "protected": (program, part_file), "device_files": dmis_path is None}
    machine, script, where = _machine(part_file, seed)
    script.update(answers)

    ask = None
    if sys.stdin is not None and sys.stdin.isatty():
        def ask(name: str, text: str) -> float:
            click.echo(text, err=True)
            return click.prompt(name, type=float, err=True)

    lines: list[str] = []

    def on_print(line: str) -> None:
        if report_path:
            lines.append(line)
        else:
            click.echo(line)

    # Long runs show a step counter on a terminal; messages clear it first.
    bar = Progress(None, f"running {Path(program).name}: step")

    def on_message(text: str) -> None:
        bar.close()
        click.echo(text, err=True)

    def report(*last: str) -> None:
        for line in last:
            on_print(line)
        if report_path:
            _write(report_path, "\n".join(lines) + "\n")

    on_print(f"=== gmpc run {program} on {where} ===")
    with _trace_sink(trace_path) as trace:
        try:
            result = run_program(prog, machine, answers=script, ask=ask,
                                 max_steps=limits.max_steps, timeout=limits.timeout,
                                 trace=trace, on_print=on_print, on_message=on_message,
                                 progress=bar.update, **dmis)
        except ProgramError as exc:
            bar.close()
            partial = getattr(exc, "partial", None)
            report(f"=== RUN ABORTED at line {exc.line}: {exc.message} ===",
                   "=== THIS REPORT IS INCOMPLETE ===")
            if partial is not None and prog.dialect == "dmis":
                _dmis_files(partial, dmis_path,
                            f"$$ RUN ABORTED at line {exc.line}: THIS OUTPUT IS INCOMPLETE")
            if json_path and partial is not None:
                _write(json_path, dumps(partial.to_dict()) + "\n")
            if table_path:
                click.echo(f"note: {table_path} was not written because the run did not "
                           "complete.", err=True)
            click.echo(_render_error(exc), err=True)
            raise click.exceptions.Exit(1) from None
        except KeyboardInterrupt:
            bar.close()
            report("=== RUN INTERRUPTED: THIS REPORT IS INCOMPLETE ===")
            raise
        finally:
            bar.close()
    report(f"=== END OF PROGRAM: complete, {result.steps} steps ===")
    if prog.dialect == "dmis":
        _dmis_files(result, dmis_path)
    if json_path:
        _write(json_path, dumps(result.to_dict()) + "\n")
    if table_path:
        _write(table_path, result.table().to_csv())
    for note in result.notes:
        click.echo(f"note: {note}", err=True)
    outol = [o["label"] for o in result.outputs if o["values"].get("status") == "OUTOL"]
    if outol:
        # A script can act on DMIS's verdict: any tolerance out is a nonconforming run.
        shown = ", ".join(dict.fromkeys(outol))
        click.echo(f"note: out of tolerance (OUTOL): {shown}.", err=True)
        raise click.exceptions.Exit(EXIT_NONCONFORMING)


def _dmis_files(result: Any, dmis_path: str | None, last: str | None = None) -> None:
    """Write a DMIS run's output: to --dmis-output, or to its DEVICE/STOR files."""
    tail = f"{last}\n" if last else ""
    if dmis_path:
        _write(dmis_path, "\n".join(result.report) + "\n" + tail)
        return
    for path, text in result.devices.items():
        _write(path, text + tail)


@contextlib.contextmanager
def _trace_sink(path: str | None):
    """A trace callback writing JSON lines to a temporary file, renamed at the end.

    The trace of a run that stops on a program error is complete (it ends with that
    error's statement), so it is kept; on Ctrl-C or an internal error nothing is left.
    """
    if path is None:
        yield None
        return
    from .._files import atomic_path

    stopped = None
    with atomic_path(path) as tmp, open(tmp, "w", encoding="utf-8") as fh:
        def trace(event: dict) -> None:
            fh.write(dumps_line(event) + "\n")

        try:
            yield trace
        except click.exceptions.Exit as exc:  # a program error: the trace is complete
            stopped = exc
    if stopped is not None:
        raise stopped


def dumps_line(event: dict) -> str:
    """One compact JSON line of a trace event."""
    from .._results import to_jsonable

    return json.dumps(to_jsonable(event), separators=(",", ":"), allow_nan=False)


@click.command()
@click.argument("programs", nargs=-1, required=True, type=click.Path(dir_okay=False))
@click.option("--json", "as_json", is_flag=True, help="Print the diagnostics as JSON.")
def check(programs: tuple[str, ...], as_json: bool) -> None:
    """Parse and check part PROGRAMS without running them; report every error.

    Each program is AVAIL, or DMIS when its name ends in .dmi, .dms or .dmis.
    """
    from ..interpreter import check as check_program
    from ..interpreter import dialect_of, read_source

    out: dict[str, list[dict]] = {}
    failed = False
    for path in programs:
        diags = check_program(read_source(path), path=path, dialect=dialect_of(path))
        out[path] = [d.to_dict() for d in diags]
        errors = sum(d.severity == "error" for d in diags)
        warnings = len(diags) - errors
        failed |= errors > 0
        if not as_json:
            for d in diags:
                click.echo(d.render() + "\n", err=errors > 0)
            summary = "ok" if not diags else (
                f"{errors} error{'s' * (errors != 1)}, "
                f"{warnings} warning{'s' * (warnings != 1)}")
            click.echo(f"{path}: {summary}", err=errors > 0)
    if as_json:
        echo_json(out)
    if failed:
        sys.exit(1)
