"""``gmpc plan``: how many points to probe on a feature."""

from __future__ import annotations

import click

from .._units import unit_factor, unit_label, unit_words
from ._common import echo_json
from ._format import PROBABILITY_FLOOR, number
from ._options import budget_options, output_unit_option, unit_option
from ._outputs import check_outputs, csv_option, plot_option

_LAYOUTS = ("equal", "inclusive", "jittered", "random", "grid", "hammersley", "halton")


def _row(lines: list[str], label: str, value: str) -> None:
    lines.append(f"  {label:<18}{value}")


def format_plan(plan, unit: str | None = None) -> str:
    """Human-readable summary of a PointPlan; lengths in `unit`."""
    u = "" if unit is None else f" {unit_label(unit)}"
    has_lengths = plan.feature != "circle" or plan.depth is not None
    lines = [f"{plan.feature} plan: {plan.n_points} points, {plan.layout} layout"
             + (f"; lengths in {unit_words(unit)}" if unit and has_lengths else "")]
    _row(lines, "defect", plan.defect)
    p = number(plan.detection_probability, ".6g", floor=PROBABILITY_FLOOR)
    if plan.target_probability is not None:
        if plan.accept_rate is not None:
            p += f" (target {plan.target_probability:.6g} = 1 - alpha/beta)"
        elif plan.target_probability >= 1.0:
            p += " (target 1: certain detection)"
        else:
            p += f" (target {plan.target_probability:.6g})"
    _row(lines, "detection P", p)
    if plan.depth is not None:
        _row(lines, "per-hit q", f"{plan.hit_detection_probability:.6g} (depth "
                                 f"{plan.depth:g}{u}, noise {plan.noise:g}{u}, threshold "
                                 f"{plan.threshold:g}{u})")
        fa = number(plan.false_alarm_probability, ".4g", floor=PROBABILITY_FLOOR)
        _row(lines, "false alarm", f"{fa} on a perfect part")
    if plan.escape_rate is not None:
        escape = number(plan.escape_rate, ".6g", floor=PROBABILITY_FLOOR)
        _row(lines, "escape rate", f"{escape} (beta (1 - P), beta = "
                                   f"{plan.defect_rate:g})")
    _row(lines, "rule", plan.formula)
    for note in plan.notes:
        _row(lines, "note", note)
    return "\n".join(lines)


def format_filter_plan(plan, unit: str | None = None) -> str:
    """Human-readable summary of a FilterPlan; lengths in `unit`."""
    spacing = " deg" if plan.feature == "circle" else (
        "" if unit is None else f" {unit_label(unit)}")
    lines = [f"{plan.feature} plan: {plan.n_points} points (filter rule)"
             + ("" if unit is None or plan.feature == "circle"
                else f"; lengths in {unit_words(unit)}")]
    _row(lines, "spacing", f"{plan.spacing:.6g}{spacing}")
    _row(lines, "rule", plan.formula)
    _row(lines, "source", plan.standard)
    return "\n".join(lines)


@click.command()
@click.argument("feature", type=click.Choice(("circle", "line", "plane")))
@click.option("--cone-angle", type=float, metavar="DEG",
              help="Circle: the smallest defect's angular width, in degrees.")
@click.option("--defect-width", type=float, help="Line: the smallest defect's width.")
@click.option("--length", type=float, help="Line: its length.")
@click.option("--defect-area", type=float, help="Plane: the smallest defect's area.")
@click.option("--face-width", type=float, help="Plane: the rectangular face's width.")
@click.option("--face-height", type=float, help="Plane: the rectangular face's height.")
@click.option("--defect-shape", type=click.Choice(("disk", "square")), default="disk",
              show_default=True, help="Plane: the defect's shape.")
@click.option("--accept-rate", type=float, metavar="ALPHA",
              help="Defect rate accepted on average (with --defect-rate).")
@click.option("--defect-rate", type=float, metavar="BETA",
              help="Expected rate of defective parts from production.")
@click.option("--target-probability", "target", type=float, metavar="P",
              help="Detection probability to reach (instead of the rates).")
@click.option("--points", "n_points", type=int, metavar="N",
              help="Evaluate N points instead of choosing a number.")
@click.option("--layout", type=click.Choice(_LAYOUTS),
              help="Where the hits go [default: equal; hammersley on planes].")
@click.option("--depth", type=float, help="The defect's depth (with --noise).")
@click.option("--noise", type=float, help="The probe's noise, one standard deviation.")
@click.option("--threshold", type=float, help="Deviation a hit must exceed [default: 3 noise].")
@click.option("--min-points", type=int, help="The fewest points to plan.")
@click.option("--upr", type=float,
              help="Circle, filter rule: cut-off in undulations per revolution.")
@click.option("--cutoff", type=float,
              help="Line or plane, filter rule: cut-off wavelength lambda_c.")
@click.option("--json", "as_json", is_flag=True, help="Print the full plan as JSON.")
@plot_option("the detection probability against N for each layout, with the plan marked")
@csv_option("the detection probability against N for each layout")
@unit_option("The unit of the lengths given (--defect-width, --length, --face-width, "
             "--depth, --noise, ...): mm, um (or \u00b5m), m or in.")
@output_unit_option()
@budget_options()
def plan(feature: str, cone_angle, defect_width, length, defect_area, face_width,
         face_height, defect_shape, accept_rate, defect_rate, target, n_points, layout,
         depth, noise, threshold, min_points, upr, cutoff, as_json: bool,
         plot_file: str | None, csv_file: str | None, unit: str,
         output_unit: str | None) -> None:
    """Plan the number of points for FEATURE (circle, line or plane).

    By default the count finds the smallest defect for certain (circle: N >=
    360/Theta). With --accept-rate and --defect-rate it is the thesis's
    N = ceil((360/Theta)(1 - alpha/beta)); --target-probability asks for a detection
    probability.
    --upr or --cutoff switch to the filter rule (7 points per cut-off).
    """
    from ..errors import InvalidInputError
    from ..planning import filter_rule_points, plan_points

    check_outputs(plot_file=plot_file, csv_file=csv_file)
    out_unit = output_unit or unit
    k = unit_factor(unit, out_unit)
    # lengths convert by k and areas by k^2; probabilities and counts do not change
    defect_width, length, face_width, face_height, depth, noise, threshold, cutoff = (
        None if v is None else v * k for v in (defect_width, length, face_width,
                                               face_height, depth, noise, threshold,
                                               cutoff))
    defect_area = None if defect_area is None else defect_area * k * k
    face = None
    if face_width is not None or face_height is not None:
        if face_width is None or face_height is None:
            raise InvalidInputError("--face-width and --face-height go together.")
        face = (face_width, face_height)
    if upr is not None or cutoff is not None:
        extra = {"--cone-angle": cone_angle, "--defect-width": defect_width,
                 "--defect-area": defect_area, "--accept-rate": accept_rate,
                 "--defect-rate": defect_rate, "--target-probability": target,
                 "--points": n_points,
                 "--layout": layout, "--depth": depth, "--noise": noise,
                 "--threshold": threshold, "--min-points": min_points}
        extra.update({"--plot": plot_file, "--csv": csv_file})
        given = [k for k, v in extra.items() if v is not None]
        if given:
            raise InvalidInputError(
                f"the filter rule (--upr/--cutoff) takes no {', '.join(given)}."
            )
        result = filter_rule_points(feature, upr=upr, cutoff=cutoff, length=length,
                                    face=face)
        if as_json:
            echo_json({**result.to_dict(), "unit": out_unit})
        else:
            click.echo(format_filter_plan(result, out_unit))
        return
    result = plan_points(feature, cone_angle=cone_angle, defect_width=defect_width,
                         length=length, defect_area=defect_area, face=face,
                         defect_shape=defect_shape, accept_rate=accept_rate,
                         defect_rate=defect_rate, target_probability=target,
                         n_points=n_points, layout=layout, depth=depth, noise=noise,
                         threshold=threshold, min_points=min_points)
    if as_json:
        echo_json({**result.to_dict(), "unit": out_unit})
    else:
        click.echo(format_plan(result, out_unit))
    if plot_file is not None or csv_file is not None:
        from ..reports import detection_curves, plot_detection

        spec = {k: v for k, v in {
            "cone_angle": cone_angle, "defect_width": defect_width, "length": length,
            "defect_area": defect_area, "face": face, "depth": depth, "noise": noise,
            "threshold": threshold}.items() if v is not None}
        if feature == "plane":
            spec["defect_shape"] = defect_shape
        layouts = list(_CURVE_LAYOUTS[feature])
        if result.layout not in layouts:
            layouts.append(result.layout)
        curves = detection_curves(feature, layouts=layouts,
                                  n_max=max(10, -(-3 * result.n_points // 2)), **spec)
        if csv_file is not None:
            curves.write(csv_file)
        if plot_file is not None:
            plot_detection(feature, curves=curves, plan=result, path=plot_file)


_CURVE_LAYOUTS = {"circle": ("equal", "jittered", "random"),
                  "line": ("equal", "jittered", "random"),
                  "plane": ("grid", "hammersley", "random")}
