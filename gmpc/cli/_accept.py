"""``gmpc accept``: conformance decisions (ISO 14253-1) and the thesis's lot rule.

One VALUE prints one decision; many VALUES, or a whole column (``--file FILE
--column NAME``), print a table with one row per value. The exit status is the worst
verdict: 0 all conformance proven (lot rule: all accepted), 3 some not proven, 4 some
nonconformance proven (rejected).
"""

from __future__ import annotations

import csv
import io
import math

import click

from .._units import unit_label, unit_words
from ._common import echo_json, exit_with, verdict_status
from ._format import pair, verdict_counts
from ._options import delimiter_option, value_unit_options, value_units
from ._outputs import check_outputs, csv_option


def _u(unit: str | None) -> str:
    return "" if unit is None else f" {unit_label(unit)}"


def _zone(low: float, high: float, unit: str | None) -> str:
    if math.isinf(low):
        return f"up to {high:.10g}{_u(unit)}"
    if math.isinf(high):
        return f"from {low:.10g}{_u(unit)}"
    lo, hi = pair(low, high)
    return f"{lo} to {hi}{_u(unit)}"


def format_decision(d, unit: str | None = None) -> str:
    """Human-readable summary of a Decision."""
    lines = [f"{d.value:.10g}{_u(unit)}: {d.verdict} ({d.rule})"]

    def row(label: str, value: str) -> None:
        lines.append(f"  {label:<18}{value}")

    row("reason", d.reason)
    row("acceptance zone", _zone(d.acceptance_low, d.acceptance_high, unit))
    if d.uncertainty > 0:  # without an uncertainty the probability is just 0 or 1
        row("P(conforms)", f"{d.conformance_probability:.4g}")
    return "\n".join(lines)


def format_table(decisions, rows: list[int | None], unit: str | None) -> str:
    """One line per decision (value, its file line, P(conforms), verdict); then counts."""
    lines = [f"  {'#':>4}  {'line':>5}  {'value':>14}  {'P(conforms)':>11}  verdict"]
    for k, (d, line) in enumerate(zip(decisions, rows, strict=True), start=1):
        p = f"{d.conformance_probability:.4g}" if d.uncertainty > 0 else "-"
        lines.append(f"  {k:>4}  {'-' if line is None else line:>5}  {d.value:>14.10g}  "
                     f"{p:>11}  {d.verdict}")
    lines.append(f"  {verdict_counts(d.verdict for d in decisions)}")
    return "\n".join(lines)


def decisions_csv(decisions, rows: list[int | None], unit: str | None) -> str:
    """The decision table as CSV, lengths named with their unit."""
    suffix = "" if unit is None else f"_{unit}"
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["index", "line", f"value{suffix}", f"acceptance_low{suffix}",
                f"acceptance_high{suffix}", "p_conforms", "verdict"])
    for k, (d, line) in enumerate(zip(decisions, rows, strict=True), start=1):
        w.writerow([k, "" if line is None else line, repr(d.value),
                    "" if math.isinf(d.acceptance_low) else repr(d.acceptance_low),
                    "" if math.isinf(d.acceptance_high) else repr(d.acceptance_high),
                    repr(d.conformance_probability), d.verdict.value])
    return buf.getvalue()


# ignore_unknown_options lets negative VALUES such as -0.5 through as arguments
@click.command(context_settings={"ignore_unknown_options": True})
@click.argument("values", nargs=-1, type=float)
@click.option("--lower", type=float, help="Lower specification limit.")
@click.option("--upper", type=float, help="Upper specification limit.")
@click.option("--uncertainty", type=click.FloatRange(min=0), default=None,
              help="Expanded uncertainty U of the measurement (ISO 14253-1 guard band).")
@click.option("--coverage-factor", type=float, default=2.0, show_default=True,
              help="k with U = k u, for the conformance probability.")
@click.option("--guard-band", type=float, default=None,
              help="Guard band other than U (by agreement).")
@click.option("--file", "values_file", type=click.Path(dir_okay=False), metavar="FILE",
              help="Decide every value of --column in this table (any dialect), instead "
                   "of VALUES.")
@click.option("--column", "-c", help="With --file: the column of values; with --master: "
                                     "the master's column too, unless --master-column.")
@delimiter_option()
@click.option("--master", type=click.Path(dir_okay=False),
              help="Lot rule: a table of repeated measurements of the master part.")
@click.option("--master-column", default=None,
              help="Lot rule: the column of --master [default: --column].")
@click.option("--confidence", type=float, default=0.95, show_default=True,
              help="Lot rule: confidence of the reference interval.")
@click.option("--interval", type=click.Choice(("confidence", "prediction")),
              default="confidence", show_default=True,
              help="Lot rule: the thesis's interval for the mean, or a prediction interval.")
@click.option("--from-qif", "qif_file", type=click.Path(dir_okay=False), metavar="FILE",
              help="Decide the characteristic actuals of a QIF Results FILE against the "
                   "limits the file states (with --uncertainty).")
@click.option("--characteristic", "characteristics", multiple=True, metavar="NAME",
              help="With --from-qif: decide only this characteristic (repeatable).")
@value_unit_options("the values, limits and uncertainty")
@csv_option("one row per decision")
@click.option("--json", "as_json", is_flag=True, help="Print the decision(s) as JSON.")
def accept(values: tuple[float, ...], lower, upper, uncertainty, coverage_factor,
           guard_band, values_file, column, delimiter, master, master_column, confidence,
           interval, qif_file, characteristics, unit, output_unit, csv_file,
           as_json: bool) -> None:
    """Decide whether measured VALUES (or a whole --column of --file) conform.

    With --lower/--upper and --uncertainty: the ISO 14253-1 decision (conformance
    proven, nonconformance proven or neither) for each value. With --master FILE: the
    thesis's lot rule (section 3.5.2, step 5), accepting each value that lies inside the
    master's reference interval R +- t s/sqrt(n). With --from-qif FILE: the ISO 14253-1
    decision for every characteristic actual in a QIF Results file (or those named by
    --characteristic), against the limits the file gives. The exit status is the worst
    verdict: 0 conforming (accepted), 3 not proven, 4 nonconforming (rejected).
    """
    from ..errors import InvalidInputError
    from ..stats import conformance_decision, reference_interval

    check_outputs(inputs=[values_file, master, qif_file], csv_file=csv_file)
    factor, shown = value_units(unit, output_unit)
    if qif_file is not None:
        if values or values_file or lower is not None or upper is not None or \
                master is not None:
            raise InvalidInputError("--from-qif takes its values and limits from the file: "
                                    "give no VALUES, --file, --lower, --upper or --master.")
        if uncertainty is None:
            raise InvalidInputError("--uncertainty (the expanded uncertainty U) is required.")
        from ._qif_input import accept_qif

        click.get_current_context().exit(accept_qif(
            qif_file, names=characteristics, uncertainty=uncertainty,
            coverage_factor=coverage_factor, guard_band=guard_band, as_json=as_json))
    if characteristics:
        raise InvalidInputError("--characteristic applies to --from-qif.")
    values_list, rows = _values(values, values_file, column, delimiter)
    values_list = [v * factor for v in values_list]
    scale = {k: None if v is None else v * factor for k, v in (
        ("lower", lower), ("upper", upper), ("uncertainty", uncertainty),
        ("guard_band", guard_band))}
    many = values_file is not None or len(values_list) > 1

    if master is not None:
        if lower is not None or upper is not None or guard_band is not None:
            raise InvalidInputError("the lot rule (--master) takes no --lower, --upper or "
                                    "--guard-band; its limits are the reference interval.")
        name = master_column or column
        if name is None:
            raise InvalidInputError("--master needs --column (or --master-column), the "
                                    "column of the master's measurements.")
        from ..io import read_table

        ref = reference_interval(read_table(master, delimiter=delimiter).column(name)
                                 * factor, confidence=confidence, kind=interval)
        decisions = ref.decide_all(values_list, uncertainty=scale["uncertainty"] or 0.0,
                                   coverage_factor=coverage_factor)
        if as_json:
            echo_json({"reference": ref.to_dict(), "unit": shown,
                       "decisions": [d.to_dict() for d in decisions]})
        else:
            lo, hi = pair(ref.low, ref.high)
            click.echo(f"reference {master}, column {name}: n = {ref.n}, R = "
                       f"{ref.mean:.10g}{_u(shown)}, s = {ref.std:.6g}{_u(shown)}")
            click.echo(f"  interval          {lo} to {hi}{_u(shown)} ({100 * confidence:g}% "
                       f"{interval}, t = {ref.t:.4f})")
            click.echo(f"  false rejection   {ref.false_rejection_probability:.4g} for a part "
                       "like the master")
            _print(decisions, rows, shown, many)
        _finish(decisions, rows, shown, csv_file)
        return
    if master_column is not None:
        raise InvalidInputError("--master-column applies to --master.")
    if scale["uncertainty"] is None:
        raise InvalidInputError("--uncertainty (the expanded uncertainty U) is required.")
    if lower is None and upper is None:
        raise InvalidInputError("an ISO 14253-1 decision needs --lower, --upper or both: "
                                "the specification limits.")
    decisions = [conformance_decision(v, lower=scale["lower"], upper=scale["upper"],
                                      uncertainty=scale["uncertainty"],
                                      coverage_factor=coverage_factor,
                                      guard_band=scale["guard_band"]) for v in values_list]
    if as_json:
        echo_json(decisions[0].to_dict() | {"unit": shown} if not many else
                  {"unit": shown, "decisions": [d.to_dict() for d in decisions]})
    else:
        if many:
            d = decisions[0]
            where = "" if shown is None else f" in {unit_words(shown)}"
            click.echo(f"{len(decisions)} values{where} ({d.rule}): acceptance zone "
                       f"{_zone(d.acceptance_low, d.acceptance_high, shown)}")
        _print(decisions, rows, shown, many)
    _finish(decisions, rows, shown, csv_file)


def _values(values, values_file, column, delimiter) -> tuple[list[float], list[int | None]]:
    """The values to decide, and the file line of each (None for a command-line VALUE)."""
    from ..errors import InvalidInputError

    if values_file is not None:
        if values:
            raise InvalidInputError("give VALUES or --file, not both.")
        if column is None:
            raise InvalidInputError("--file needs --column, the column of values to "
                                    "decide.")
        from ..io import read_table

        table = read_table(values_file, delimiter=delimiter)
        return [float(v) for v in table.column(column)], list(table.lines)
    if not values:
        raise InvalidInputError("give the VALUES to decide, --file FILE --column NAME, or "
                                "a QIF file with --from-qif.")
    return list(values), [None] * len(values)


def _print(decisions, rows, unit, many: bool) -> None:
    if many:
        click.echo(format_table(decisions, rows, unit))
    else:
        click.echo(format_decision(decisions[0], unit))


def _finish(decisions, rows, unit, csv_file) -> None:
    if csv_file is not None:
        from .._files import write_text_atomic

        write_text_atomic(csv_file, decisions_csv(decisions, rows, unit), newline="")
    exit_with(verdict_status(d.verdict for d in decisions))
