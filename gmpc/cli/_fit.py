"""``gmpc fit``: fit a feature to the points in a file, and decide it against a tolerance."""

from __future__ import annotations

import math

import click
import numpy as np

from .. import geometry
from .._units import unit_label, unit_words
from ..errors import DegenerateGeometryError, InvalidInputError
from ._common import echo_json, exit_with, verdict_status
from ._format import length, number, rounding_floor, vector
from ._options import output_unit_option, unit_option
from ._outputs import check_outputs, csv_option, plot_option

_FEATURES = ("line", "plane", "circle", "sphere", "cylinder", "rectangle")
_EDGES = ("front", "left", "back", "right")
_FORM = {"line": "straightness", "plane": "flatness", "circle": "roundness",
         "sphere": "sphericity", "cylinder": "cylindricity"}
# parameters of the fits that are angles or slopes, not lengths
_ANGLES = ("angle", "tilt")
_SLOPES = ("a", "b")


def _dash(name: str) -> str:
    return name.replace("_", "-")


def methods_help() -> str:
    """Each feature's methods and each method's algorithms, from the registry."""
    lines = []
    for feature in _FEATURES[:-1]:
        parts = []
        for m in geometry.methods(feature):
            algos = geometry.algorithms(feature, m)
            parts.append(_dash(m) + (f" ({', '.join(map(_dash, algos))})" if algos else ""))
        lines.append(f"{feature}: {', '.join(parts)}")
    return "; ".join(lines)


def _check_method(feature: str, method: str, algorithm: str | None
                  ) -> tuple[str, str | None]:
    """The method and algorithm in the library's spelling, or an error naming the flags."""
    from .._validation import normalize_option
    from ..errors import InvalidInputError

    if feature == "rectangle":
        return method, algorithm
    known = geometry.methods(feature)
    m = normalize_option(method)
    if m not in known:
        raise InvalidInputError(f"--method {method!r} does not apply to a {feature}; "
                                f"choose {', '.join(map(_dash, known))}.")
    algos = geometry.algorithms(feature, m)
    if algorithm is None:
        return m, None
    if not algos:
        raise InvalidInputError(f"--algorithm applies to methods with several algorithms; "
                                f"{feature} {_dash(m)} has one.")
    a = normalize_option(algorithm)
    if a not in algos:
        raise InvalidInputError(f"--algorithm {algorithm!r} does not apply to {feature} "
                                f"{_dash(m)}; choose {', '.join(map(_dash, algos))}.")
    return m, a


def _parse_columns(text: str | None) -> tuple[int | str, ...] | None:
    if text is None:
        return None
    cells = [t.strip() for t in text.split(",")]
    if any(not c for c in cells):
        raise click.BadParameter(f"expected comma-separated column numbers or names such "
                                 f"as 0,1 or x,y, got {text!r}.", param_hint="--columns")
    cols: list[int | str] = []
    for c in cells:
        if c.lstrip("-").isdigit():
            if int(c) < 0:
                raise click.BadParameter("column numbers start at 0.",
                                         param_hint="--columns")
            cols.append(int(c))
        else:
            cols.append(c)
    return tuple(cols)


def _check_name(name: str | None) -> None:
    from ..errors import InvalidInputError

    if name is None:
        return
    bad = [c for c in name if not c.isprintable() or c.isspace()]
    if not name or bad:
        what = f"a control character (U+{ord(bad[0]):04X})" if bad and not \
            bad[0].isspace() else "white space"
        raise InvalidInputError(f"--name ({name!r}) holds {what if name else 'nothing'}; "
                                "give a word of printable characters, e.g. BORE1.")


def _unit_of(param: str) -> str | None:
    """The unit of a fit parameter: the length unit, rad, or none (a slope)."""
    if param in _SLOPES:
        return None
    if param.startswith(_ANGLES):
        return "rad"
    return ""


def format_fit(feature: str, fit, *, unit: str | None = None, floor: float = 0.0) -> str:
    """Human-readable summary of a fit; lengths in `unit`, 0 below `floor`."""
    method = fit.method.replace("_", " ")
    head = f"{feature} fit: {method}, {fit.n_points} points ({fit.algorithm})"
    lines = [head + (f"; lengths in {unit_words(unit)}" if unit else "")]

    def row(label: str, value: str) -> None:
        lines.append(f"  {label:<18}{value}")

    def ln(x: float, spec: str = ".10g") -> str:
        return length(x, unit, spec, floor=floor)

    if feature in ("circle", "sphere"):
        row("center", vector(fit.center, unit))
        row("radius", ln(fit.radius, ".10f"))
        row("diameter", ln(fit.diameter, ".10f"))
    if feature == "circle" and fit.normal is not None:
        row("plane normal", vector(fit.normal))
    if feature == "line":
        row("point", vector(fit.point, unit))
        row("direction", vector(fit.direction))
    if feature == "plane":
        row("point", vector(fit.point, unit))
        row("normal", vector(fit.normal))
    if feature == "cylinder":
        row("axis point", vector(fit.point, unit))
        row("axis", vector(fit.axis))
        row("radius", ln(fit.radius, ".10f"))
    row(_FORM[feature], ln(fit.form_error))
    row("rms residual", ln(fit.rms, ".6g"))
    if feature == "circle":
        row("arc coverage", f"{math.degrees(fit.arc_coverage):.2f} deg")
    # the property, not to_dict(): that converts every residual to a list
    errs = getattr(fit, "std_errors", None)
    if errs:
        parts = []
        for k, v in errs.items():
            u = _unit_of(k)
            parts.append(f"{k} " + (length(v, unit, ".3g") if u == "" else
                                    length(v, u, ".3g")))
        row("std. uncertainty", ", ".join(parts))
    cond = fit.condition_number
    # inf is a true first-order answer (fewer contacts than parameters, as for points
    # in one plane), not a failure: say so rather than print a bare "inf".
    row("condition", f"{cond:.3g}" if math.isfinite(cond) else
        "inf (the contacts fix some parameters only to second order)")
    certified = "yes" if fit.certified else "no"
    row("certified", certified + ("" if not fit.contacts else
                                  f" ({len(fit.contacts)} contacts)"))
    shown = fit.contacts[:8]
    for c in shown:
        dev = number(c.deviation, "+.6g", floor=floor)
        row("contact", f"point {c.index} ({c.role}), deviation {dev}"
                       + (f" {unit_label(unit)}" if unit else ""))
    if len(fit.contacts) > len(shown):
        row("contact", f"... and {len(fit.contacts) - len(shown)} more (see --json)")
    for note in getattr(fit, "notes", ()):
        row("note", note)
    return "\n".join(lines)


def _rectangle(file: str, *, delimiter: str | None, factor: float):
    from ..errors import InvalidInputError
    from ..geometry import evaluate_rectangle
    from ..io import read_table

    table = read_table(file, delimiter=delimiter)
    for col in ("edge", "x", "y"):
        if col not in table.names:
            raise InvalidInputError(
                f"{file}: a rectangle file needs the columns edge, x, y; "
                f"got {', '.join(table.names)}."
            )
    edges = [e.strip().lower() for e in table.text_column("edge")]
    x, y = table.column("x") * factor, table.column("y") * factor
    for edge, line in zip(edges, table.lines, strict=True):
        if edge not in _EDGES:
            raise InvalidInputError(
                f"{file}, line {line}: edge {edge!r} must be one of "
                f"{', '.join(_EDGES)}."
            )
    pts = {e: np.column_stack([x, y])[[k == e for k in edges]] for e in _EDGES}
    for e, p in pts.items():
        if len(p) < 2:
            raise InvalidInputError(
                f"{file}: the {e} edge needs at least 2 points, got {len(p)}."
            )
    return evaluate_rectangle(pts["front"], pts["left"], pts["back"], pts["right"])


def format_rectangle(res, *, unit: str | None = None) -> str:
    """Human-readable summary of a rectangle evaluation."""
    lines = ["rectangle (thesis Appendix A names; front edge = X axis)"
             + (f"; lengths in {unit_words(unit)}" if unit else "")]
    for name in ("origin", "sec", "nec", "nwc"):
        lines.append(f"  {name.upper():<18}{vector(getattr(res, name), unit)}")
    lines.append(f"  {'DIAG1 ORIGIN-NEC':<18}{length(res.diagonal_1, unit, '.7f')}")
    lines.append(f"  {'DIAG2 NWC-SEC':<18}{length(res.diagonal_2, unit, '.7f')}")
    lines.append(f"  {'WIDTH':<18}{length(res.width, unit, '.7f')}")
    lines.append(f"  {'LENGTH':<18}{length(res.length, unit, '.7f')}")
    lines.append(f"  {'SEA':<18}{res.sea_deg:.7f} deg")
    lines.append(f"  {'SWA':<18}{res.swa_deg:.7f} deg")
    sq = ", ".join(f"{v:+.5f}" for v in res.squareness_deg)
    lines.append(f"  {'squareness':<18}{sq} deg (ORIGIN, SEC, NEC, NWC)")
    return "\n".join(lines)


def _decisions(feature: str, fit, *, tolerance, diameter, diameter_tolerance, uncertainty):
    """(name, Decision) for each toleranced characteristic."""
    if tolerance is None and diameter is None:
        return []  # no decision asked: spare scipy.stats its import
    from ..stats import conformance_decision

    u = 0.0 if uncertainty is None else uncertainty
    out = []
    if tolerance is not None:
        out.append((_FORM[feature], conformance_decision(fit.form_error, upper=tolerance,
                                                         uncertainty=u)))
    if diameter is not None:
        out.append(("diameter", conformance_decision(
            fit.diameter, lower=diameter - diameter_tolerance,
            upper=diameter + diameter_tolerance, uncertainty=u)))
    return out


def format_verdicts(decisions, *, unit: str | None, iso: bool, floor: float = 0.0) -> str:
    """One line per toleranced characteristic: value, limits, PASS/FAIL or ISO verdict."""
    lines = []
    for name, d in decisions:
        if math.isinf(d.lower):
            limits = f"at most {length(d.upper, unit, '.6g')}"
        else:
            limits = f"{number(d.lower, '.10g')} to {length(d.upper, unit, '.10g')}"
        value = length(d.value, unit, ".6g", floor=floor)
        if iso:
            zone = (f"up to {length(d.acceptance_high, unit, '.10g')}"
                    if math.isinf(d.acceptance_low) else
                    f"{number(d.acceptance_low, '.10g')} to "
                    f"{length(d.acceptance_high, unit, '.10g')}")
            verdict = (f"{str(d.verdict).upper()} (ISO 14253-1, U = "
                       f"{length(d.uncertainty, unit, '.6g')}; acceptance zone {zone})")
        else:
            verdict = "PASS" if str(d.verdict) == "conformance proven" else "FAIL"
        lines.append(f"  {name + ' verdict':<18}{verdict}: {value}, tolerance {limits}")
    return "\n".join(lines)


_HELP = """Fit FEATURE to the points in FILE; decide it with --tolerance or --diameter.

FILE is comma-, semicolon-, tab- or space-separated text (decimal commas with
semicolons or tabs; an optional header row, preamble lines and # comments, the dialect
found from the content), or a .npy array; one point per row. FILE can also be a QIF
Results file (.qif): the measured points of the feature named by --name (or of its only
feature with points), with the file's unit and the feature's side unless --unit and
--side are given. For `rectangle`, FILE is a table with the columns edge (front, left,
back or right), x and y: the edge points measured in the part's plane (thesis
Appendix A).

Every length given (--tolerance, --diameter, --uncertainty) is in --unit; every length
printed or written is in --output-unit. With --tolerance or --diameter the exit status
is the verdict: 0 pass (conformance proven), 3 not proven (only with --uncertainty), 4
fail.

\b
Methods (-m) and their algorithms (-a), default first:
"""


# coordinates per point each feature takes (the geometry functions' own rule)
_COORDINATES = {"line": (2, 3), "circle": (2, 3), "plane": (3,), "sphere": (3,),
                "cylinder": (3,)}


def _check_coordinates(feature: str, file: str, points) -> None:
    """Name FILE and --columns, not the library's ``points`` array, for a wrong width."""
    allowed = _COORDINATES[feature]
    n = points.shape[1]
    if n in allowed:
        return
    need = " or ".join(str(a) for a in allowed)
    example = ",".join(str(j) for j in range(allowed[0]))
    raise InvalidInputError(
        f"{file} holds {n} coordinate{'s' * (n != 1)} per point; a {feature} needs "
        f"{need}: choose them with --columns (e.g. --columns {example}).")


@click.command(help=_HELP + "\n".join(methods_help().split("; ")))
@click.argument("feature", type=click.Choice(_FEATURES))
@click.argument("file", type=click.Path(dir_okay=False))
@click.option("--method", "-m", default="least-squares", show_default=True,
              help="Association criterion (listed above).")
@click.option("--algorithm", "-a", default=None,
              help="Algorithm of the method, when it has several (listed above).")
@click.option("--columns", default=None, metavar="I,J[,K]|X,Y[,Z]",
              help="Use only these columns: 0-based numbers, or names from the header.")
@click.option("--delimiter", default=None, metavar="SEP",
              help="The field separator: ',', ';', 'tab', 'space' or one other character "
                   "[default: found from the content].")
@click.option("--json", "as_json", is_flag=True, help="Print the full result as JSON.")
@plot_option("the form plot (line: straightness profile, circle: polar chart, "
             "plane: flatness map, each with the least-squares and minimum-zone "
             "references; cylinder: developed deviation map, sphere: latitude-longitude "
             "map, about the fitted feature)")
@csv_option("each point's coordinates and signed deviation")
@click.option("--qif", "qif_file", type=click.Path(dir_okay=False), default=None,
              metavar="FILE", help="Also write a QIF 3.0 Results document to FILE "
                                   "(needs --tolerance or --diameter).")
@click.option("--tolerance", type=click.FloatRange(min=0, min_open=True), default=None,
              help="The form tolerance (straightness, flatness, circularity, sphericity "
                   "or cylindricity): print the verdict, and exit with it; a circle's "
                   "--plot draws its zone.")
@click.option("--diameter", type=click.FloatRange(min=0, min_open=True), default=None,
              help="The nominal diameter (circle, sphere, cylinder), with "
                   "--diameter-tolerance: print the verdict, and exit with it.")
@click.option("--diameter-tolerance", type=click.FloatRange(min=0, min_open=True),
              default=None, help="With --diameter: its symmetric tolerance (+-).")
@click.option("--uncertainty", type=click.FloatRange(min=0), default=None,
              help="Expanded uncertainty U of the values: decide by ISO 14253-1 (U as the "
                   "guard band; the verdict may be 'not proven').")
@click.option("--name", "feature_name", default=None,
              help="The feature's name: with --qif, in the document written [default: "
                   "LINE1, CIR1, ...]; with a QIF FILE, the feature whose points to fit.")
@click.option("--max-offset", type=click.FloatRange(min=0, min_open=True), default=None,
              metavar="LENGTH",
              help="Cylinder and sphere minimum-zone, maximum-inscribed and "
                   "minimum-circumscribed fits: the feasible region, axes (centres) within "
                   "LENGTH of the least-squares one [default: 0.2 x its radius].")
@click.option("--side", type=click.Choice(("external", "internal")), default="external",
              show_default=True, help="With --qif: a shaft (external) or a hole (internal).")
@unit_option("Length unit of FILE and of the lengths given: mm, um (or \u00b5m), m or in.")
@output_unit_option()
def fit(feature: str, file: str, method: str, algorithm: str | None, columns: str | None,
        delimiter: str | None, as_json: bool, plot_file: str | None, csv_file: str | None,
        qif_file: str | None, tolerance: float | None, diameter: float | None,
        diameter_tolerance: float | None, uncertainty: float | None,
        feature_name: str | None, max_offset: float | None, side: str, unit: str,
        output_unit: str | None) -> None:
    from .._units import unit_factor
    from ..io import read_points

    check_outputs(inputs=[file], plot_file=plot_file, csv_file=csv_file, qif_file=qif_file)
    _check_report_options(feature, plot_file, csv_file, qif_file, tolerance, diameter,
                          diameter_tolerance, uncertainty)
    _check_name(feature_name)
    method, algorithm = _check_method(feature, method, algorithm)
    _check_max_offset(feature, method, max_offset)
    cols = _parse_columns(columns)
    out_unit = output_unit or unit
    k = unit_factor(unit, out_unit)
    if feature == "rectangle":
        if cols is not None:
            raise click.BadParameter("a rectangle file is read by its columns edge, x and "
                                     "y.", param_hint="--columns")
        res = _rectangle(file, delimiter=delimiter, factor=k)
        if as_json:
            out = res.to_dict()
            out["feature"] = feature
            out["unit"] = out_unit
            echo_json(out)
        else:
            click.echo(format_rectangle(res, unit=out_unit))
        return

    from ._qif_input import fit_input, is_qif

    if is_qif(file):
        # a QIF file states its unit and the feature's side; --unit and --side override
        points, unit, qif_name, side = fit_input(file, name=feature_name, columns=cols,
                                                 unit=unit, side=side)
        feature_name = feature_name or qif_name
        out_unit = output_unit or unit
        k = unit_factor(unit, out_unit)
    else:
        points = read_points(file, columns=cols, delimiter=delimiter)
    _check_coordinates(feature, file, points)
    if k != 1.0:
        points = points * k
    if plot_file is not None and feature == "line" and points.shape[1] != 2:
        raise InvalidInputError(
            f"--plot draws the straightness of points in a plane, but {file} has "
            f"{points.shape[1]} columns; choose two with --columns, e.g. --columns 0,1.")
    func = getattr(geometry, f"fit_{feature}")
    options = {} if algorithm is None else {"algorithm": algorithm}
    if max_offset is not None:
        options["max_offset"] = max_offset * k
    try:
        result = func(points, method=method, **options)
    except (InvalidInputError, DegenerateGeometryError) as exc:
        if not str(exc).startswith("points "):
            raise
        # the library names its parameter; the user gave a file
        raise type(exc)(f"{file}: the {exc}") from None
    scaled = {key: None if v is None else v * k for key, v in (
        ("tolerance", tolerance), ("diameter", diameter),
        ("diameter_tolerance", diameter_tolerance), ("uncertainty", uncertainty))}
    decisions = _decisions(feature, result, **scaled)
    floor = rounding_floor(points)
    if as_json:
        out = result.to_dict()
        out["feature"] = feature
        out["unit"] = out_unit
        if decisions:
            out["decisions"] = {name: d.to_dict() for name, d in decisions}
        echo_json(out)
    else:
        click.echo(format_fit(feature, result, unit=out_unit, floor=floor))
        if decisions:
            click.echo(format_verdicts(decisions, unit=out_unit, iso=uncertainty is not None,
                                       floor=floor))
    _write_reports(feature, points, result, plot_file=plot_file, csv_file=csv_file,
                   qif_file=qif_file, unit=out_unit,
                   qif={"name": feature_name or f"{_QIF_NAMES[feature]}1",
                        "tolerance": scaled["tolerance"], "diameter": scaled["diameter"],
                        "diameter_tolerance": scaled["diameter_tolerance"],
                        "uncertainty": scaled["uncertainty"] or 0.0, "side": side})
    exit_with(verdict_status(d.verdict for _, d in decisions))


def with_units(table, unit: str, lengths=("x", "y", "z", "deviation")):
    """The table with its length columns named with their unit (``x_mm``)."""
    import dataclasses

    names = tuple(f"{n}_{unit}" if n in lengths else n for n in table.names)
    title = f"{table.title}; lengths in {unit_words(unit)}" if table.title else \
        f"lengths in {unit_words(unit)}"
    return dataclasses.replace(table, names=names, title=title)


_QIF_NAMES = {"line": "LINE", "plane": "PLANE", "circle": "CIR", "sphere": "SPH",
              "cylinder": "CYL"}
_PLOTS = {"line": "plot_straightness", "circle": "plot_roundness", "plane": "plot_flatness",
          "cylinder": "plot_cylindricity", "sphere": "plot_sphericity"}
# plots drawn about the fit the command made (the others fit their own references)
_PLOTS_OF_FIT = ("cylinder", "sphere")


def _check_max_offset(feature: str, method: str, max_offset: float | None) -> None:
    from ..errors import InvalidInputError

    if max_offset is not None and (feature not in ("cylinder", "sphere")
                                   or method == "least_squares"
                                   or (feature, method) == ("sphere",
                                                            "minimum_circumscribed")):
        raise InvalidInputError(
            "--max-offset bounds the axis of cylinder fits and the centre of sphere fits "
            "by minimum zone or maximum inscribed (and cylinders' minimum circumscribed); "
            f"not {feature} {_dash(method)}.")


def _check_report_options(feature, plot_file, csv_file, qif_file, tolerance, diameter,
                          diameter_tolerance, uncertainty):
    from ..errors import InvalidInputError

    if feature == "rectangle" and (plot_file or csv_file or qif_file or tolerance
                                   or diameter):
        raise InvalidInputError("--plot, --csv, --qif, --tolerance and --diameter apply to "
                                "fitted features, not to rectangles.")
    if plot_file is not None and feature not in _PLOTS:
        raise InvalidInputError(f"--plot draws lines, planes, circles, cylinders and "
                                f"spheres, not a {feature}.")
    if qif_file is not None and tolerance is None and diameter is None:
        raise InvalidInputError("--qif needs a tolerance to decide against: give "
                                "--tolerance (form) or --diameter with "
                                "--diameter-tolerance.")
    if (diameter is None) != (diameter_tolerance is None):
        given = "--diameter" if diameter is not None else "--diameter-tolerance"
        raise InvalidInputError(f"--diameter and --diameter-tolerance go together; got only "
                                f"{given}.")
    if diameter is not None and feature not in ("circle", "sphere", "cylinder"):
        raise InvalidInputError(f"--diameter applies to circles, spheres and cylinders, not "
                                f"to a {feature}.")
    if uncertainty is not None and tolerance is None and diameter is None:
        raise InvalidInputError("--uncertainty is the guard band of a decision: give "
                                "--tolerance or --diameter too.")


def _write_reports(feature, points, result, *, plot_file, csv_file, qif_file, unit, qif):
    from .. import reports

    if plot_file is not None:
        # the polar chart draws the roundness tolerance's zone; the maps in space are
        # drawn about the command's own fit
        extra = {"tolerance": qif["tolerance"]} if feature == "circle" else {}
        if feature in _PLOTS_OF_FIT:
            extra = {"fit": result}
        getattr(reports, _PLOTS[feature])(points, unit=unit, path=plot_file, **extra)
    if csv_file is not None:
        with_units(reports.fit_table(points, result), unit).write(csv_file)
    if qif_file is not None:
        from .. import qif as qif_format

        qif_format.write_qif(qif_file, qif_format.qif_feature(result, points=points, **qif),
                             unit=unit)
