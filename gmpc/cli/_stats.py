"""``gmpc stats``, ``gmpc tolerance-interval`` and ``gmpc capability``: one column of a table.

Each reads a column of a text table (any dialect, see :mod:`gmpc.io`), optionally in a
stated unit (``--unit``, converted with ``--output-unit``), and prints a report whose
every value carries that unit.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import click

from .._units import unit_label, unit_words
from ._common import echo_json
from ._format import pair
from ._options import delimiter_option, value_unit_options, value_units
from ._outputs import check_outputs, plot_option

_SIDES = ("two-sided", "upper", "lower")


def _end(x: float) -> str:
    return "-inf" if x == -math.inf else ("+inf" if x == math.inf else f"{x:.10g}")


def _u(unit: str | None) -> str:
    return "" if unit is None else f" {unit_label(unit)}"


def _head(path: str, column: str, n: int, unit: str | None) -> str:
    what = f"in {unit_words(unit)}" if unit else "no unit given (--unit)"
    return f"{path}, column {column}: {n} values, {what}"


def _report(path: str, column: str, result, unit: str | None):
    """The report's first lines (file, count, mean, s) and a function adding a row."""
    lines = [_head(path, column, result.n, unit)]

    def row(label: str, value: str) -> None:
        lines.append(f"  {label:<18}{value}")

    row("mean", f"{result.mean:.10g}{_u(unit)}")
    row("std (n - 1)", f"{result.std:.6g}{_u(unit)}")
    return lines, row


def column_input(func: Callable[..., Any]) -> Callable[..., Any]:
    """FILE, --column, --delimiter, --unit and --output-unit, shared by these commands."""
    func = value_unit_options("the column's values")(func)
    func = delimiter_option()(func)
    func = click.option("--column", "-c", required=True,
                        help="The column to use (its header, or col1, col2, ... without "
                             "one).")(func)
    return click.argument("file", type=click.Path(dir_okay=False))(func)


def read_column(file: str, column: str, delimiter: str | None, unit: str | None,
                output_unit: str | None):
    """(values converted to the shown unit, the table, the shown unit)."""
    from ..io import read_table

    factor, shown = value_units(unit, output_unit)
    table = read_table(file, delimiter=delimiter)
    return table.column(column) * factor, table, shown


def _interval_text(low: float, high: float, unit: str | None) -> str:
    if math.isinf(low) or math.isinf(high):
        return f"{_end(low)} to {_end(high)}{_u(unit)}"
    lo, hi = pair(low, high)
    return f"{lo} to {hi}{_u(unit)}"


def format_interval(path: str, column: str, iv, unit: str | None = None) -> str:
    """Human-readable summary of a MeanInterval."""
    side = {"two_sided": "two-sided", "upper": "upper bound", "lower": "lower bound"}[iv.side]
    lines, row = _report(path, column, iv, unit)
    row(f"{100 * iv.confidence:g}% {side}", f"t({iv.t_probability:g}, {iv.df}) = {iv.t:.4f}")
    if iv.side == "two_sided":
        row("interval", f"{_interval_text(iv.low, iv.high, unit)}  (mean +- "
                        f"{iv.half_width:.6g}{_u(unit)})")
    elif iv.side == "upper":
        row("bound", f"mu < {_end(iv.high)}{_u(unit)}")
    else:
        row("bound", f"mu > {_end(iv.low)}{_u(unit)}")
    return "\n".join(lines)


@click.command()
@column_input
@click.option("--confidence", type=float, default=0.95, show_default=True,
              help="Confidence level, strictly between 0 and 1.")
@click.option("--side", type=click.Choice(_SIDES), default="two-sided", show_default=True,
              help="A two-sided interval, or a one-sided upper or lower bound.")
@click.option("--json", "as_json", is_flag=True, help="Print the result as JSON.")
@plot_option("each value against its row (or --x-column), with the mean and its "
             "confidence band")
@click.option("--x-column", default=None, metavar="NAME",
              help="With --plot: the column for the horizontal axis [default: the row "
                   "number].")
@click.option("--lower", type=float, default=None,
              help="With --plot: the lower specification limit, drawn across the plot.")
@click.option("--upper", type=float, default=None,
              help="With --plot: the upper specification limit, drawn across the plot.")
@click.option("--lcl", type=float, default=None,
              help="With --plot: the lower control limit, drawn across the plot.")
@click.option("--ucl", type=float, default=None,
              help="With --plot: the upper control limit, drawn across the plot.")
def stats(file: str, column: str, delimiter: str | None, unit: str | None,
          output_unit: str | None, confidence: float, side: str, as_json: bool,
          plot_file: str | None, x_column: str | None, lower: float | None,
          upper: float | None, lcl: float | None, ucl: float | None) -> None:
    """Mean of COLUMN in FILE with its Student-t confidence interval (thesis §4.2).

    FILE is a comma-, semicolon-, tab- or space-separated table with a header row and
    optional # comments, such as the thesis's tables in datasets/thesis/.
    """
    from ..stats import mean_interval

    check_outputs(inputs=[file], plot_file=plot_file)
    limits = {"lower": lower, "upper": upper, "lcl": lcl, "ucl": ucl}
    _check_limits(plot_file, limits)
    values, table, shown = read_column(file, column, delimiter, unit, output_unit)
    factor, _ = value_units(unit, output_unit)  # the limits are in --unit too
    limits = {k: None if v is None else v * factor for k, v in limits.items()}
    x = None if x_column is None else table.column(x_column)
    iv = mean_interval(values, confidence=confidence, side=side)
    if as_json:
        echo_json({**iv.to_dict(), "file": file, "column": column, "unit": shown})
    else:
        click.echo(format_interval(file, column, iv, shown))
    if plot_file is not None:
        from ..reports import plot_repeated

        plot_repeated(values, x=x, confidence=confidence, side=side, name=column,
                      unit="" if shown is None else unit_label(shown),
                      x_label=x_column or "row (measurement number)", path=plot_file,
                      **limits)


def _check_limits(plot_file: str | None, limits: dict[str, float | None]) -> None:
    """The plot's limits, checked before any work."""
    from ..errors import InvalidInputError

    given = [k for k, v in limits.items() if v is not None]
    if plot_file is None and given:
        raise InvalidInputError(f"{', '.join('--' + k for k in given)}: the limits are drawn "
                                "on the plot; give --plot FILE.")
    for k in given:
        if not math.isfinite(limits[k]):
            raise InvalidInputError(f"--{k} must be a finite number, got {limits[k]}.")
    for a, b in (("lower", "upper"), ("lcl", "ucl")):
        if limits[a] is not None and limits[b] is not None and limits[a] >= limits[b]:
            raise InvalidInputError(f"--{a} ({limits[a]:g}) must be below --{b} "
                                    f"({limits[b]:g}).")


def format_tolerance(path: str, column: str, ti, unit: str | None = None) -> str:
    """Human-readable summary of a ToleranceInterval."""
    lines, row = _report(path, column, ti, unit)
    side = ti.side.replace("_", "-")
    row("tolerance factor", f"k = {ti.k:.5f} ({side}: {100 * ti.coverage:g}% of the "
                            f"population, {100 * ti.confidence:g}% confidence)")
    if ti.side == "two_sided":
        row("interval", f"{_interval_text(ti.low, ti.high, unit)}  (mean +- k s)")
    elif ti.side == "upper":
        row("bound", f"{100 * ti.coverage:g}% of values below {_end(ti.high)}{_u(unit)} "
                     "(mean + k s)")
    else:
        row("bound", f"{100 * ti.coverage:g}% of values above {_end(ti.low)}{_u(unit)} "
                     "(mean - k s)")
    return "\n".join(lines)


@click.command("tolerance-interval")
@column_input
@click.option("--coverage", type=float, default=0.95, show_default=True,
              help="The share of the population the interval covers, in (0, 1).")
@click.option("--confidence", type=float, default=0.95, show_default=True,
              help="The confidence that it does, in (0, 1).")
@click.option("--side", type=click.Choice(_SIDES), default="two-sided", show_default=True,
              help="A two-sided interval, or a one-sided upper or lower bound.")
@click.option("--json", "as_json", is_flag=True, help="Print the result as JSON.")
def tolerance_interval(file: str, column: str, delimiter: str | None, unit: str | None,
                       output_unit: str | None, coverage: float, confidence: float,
                       side: str, as_json: bool) -> None:
    """Normal tolerance interval of COLUMN in FILE: where a share of all values lies.

    Unlike the mean's confidence interval (gmpc stats), it bounds individual values:
    mean +- k s with the exact factor k for COVERAGE and CONFIDENCE.
    """
    from ..stats import tolerance_interval as interval

    values, _, shown = read_column(file, column, delimiter, unit, output_unit)
    ti = interval(values, coverage=coverage, confidence=confidence, side=side)
    if as_json:
        echo_json({**ti.to_dict(), "file": file, "column": column, "unit": shown})
    else:
        click.echo(format_tolerance(file, column, ti, shown))


def format_capability(path: str, column: str, cap, unit: str | None = None) -> str:
    """Human-readable summary of a Capability."""
    lines, row = _report(path, column, cap, unit)
    limits = [f"lower {cap.lower:.10g}{_u(unit)}" if cap.lower is not None else None,
              f"upper {cap.upper:.10g}{_u(unit)}" if cap.upper is not None else None]
    row("limits", ", ".join(v for v in limits if v))
    level = f"{100 * cap.confidence:g}%"
    if cap.cp is not None:
        lo, hi = pair(cap.cp_low, cap.cp_high, digits=4)
        row("Cp", f"{cap.cp:.4g}  ({level} interval {lo} to {hi}, exact)")
    for name, value in (("Cpu", cap.cpu), ("Cpl", cap.cpl)):
        if value is not None:
            row(name, f"{value:.4g}")
    lo, hi = pair(cap.cpk_low, cap.cpk_high, digits=4)
    how = {"bissell": "Bissell's approximation", "noncentral_t": "exact, noncentral t"}
    row("Cpk", f"{cap.cpk:.4g}  ({level} interval {lo} to {hi}, "
               f"{how.get(cap.cpk_method, cap.cpk_method)})")
    return "\n".join(lines)


@click.command("capability")
@column_input
@click.option("--lower", type=float, default=None, help="Lower specification limit.")
@click.option("--upper", type=float, default=None, help="Upper specification limit.")
@click.option("--confidence", type=float, default=0.95, show_default=True,
              help="Confidence level of the intervals, in (0, 1).")
@click.option("--json", "as_json", is_flag=True, help="Print the result as JSON.")
def capability(file: str, column: str, delimiter: str | None, unit: str | None,
               output_unit: str | None, lower: float | None, upper: float | None,
               confidence: float, as_json: bool) -> None:
    """Process capability Cp and Cpk of COLUMN in FILE, with confidence intervals.

    --lower and --upper are in --unit, like the column.
    """
    from ..errors import InvalidInputError
    from ..stats import capability as indices

    if lower is None and upper is None:
        raise InvalidInputError("capability needs --lower, --upper or both: the "
                                "specification limits.")
    values, _, shown = read_column(file, column, delimiter, unit, output_unit)
    factor, _ = value_units(unit, output_unit)
    cap = indices(values, lower=None if lower is None else lower * factor,
                  upper=None if upper is None else upper * factor, confidence=confidence)
    if as_json:
        echo_json({**cap.to_dict(), "file": file, "column": column, "unit": shown})
    else:
        click.echo(format_capability(file, column, cap, shown))
