"""``gmpc plan-inspection`` and ``gmpc inspect``: GMP/C from a design file."""

from __future__ import annotations

import math
from pathlib import Path

import click

from ._common import echo_json, exit_with, verdict_status
from ._format import PROBABILITY_FLOOR, number, plural
from ._options import budget_options, force_option
from ._outputs import check_outputs

_ANGLES = ("sea", "swa", "angle")


def _row(lines: list[str], label: str, value: str, indent: int = 2) -> None:
    lines.append(f"{' ' * indent}{label:<18}{value}")


def _g(x) -> str:
    if x is None:
        return "-"
    return number(x, ".6g", floor=PROBABILITY_FLOOR)


def _unit_of(c, units: str) -> str:
    """The unit of a characteristic: degrees for angles, else the design's length unit."""
    quantity = c.name.split(".", 1)[-1].lower()
    return "deg" if quantity in _ANGLES else ("in" if units == "inch" else units)


def _limits(c, u: str) -> str:
    if c.lower is None:
        return f"at most {_g(c.upper)} {u}"
    if c.upper is None:
        return f"at least {_g(c.lower)} {u}"
    return f"{_g(c.lower)} to {_g(c.upper)} {u}"


def _zone(c, u: str) -> str:
    if math.isinf(c.acceptance_low):
        return f"accept up to {_g(c.acceptance_high)} {u}"
    if math.isinf(c.acceptance_high):
        return f"accept from {_g(c.acceptance_low)} {u}"
    return f"accept {_g(c.acceptance_low)} to {_g(c.acceptance_high)} {u}"


def format_inspection_plan(plan) -> str:
    """Human-readable summary of an InspectionPlan."""
    length = "in" if plan.units == "inch" else plan.units
    words = "inches" if plan.units == "inch" else plan.units
    lines = [f"GMP/C plan for {plan.design} (lengths in {words}, angles in degrees, times "
             f"in seconds; {plan.mc_runs} Monte Carlo runs, seed {plan.seed})"]
    for f in plan.features:
        lines.append(f"{f.name}: {f.kind} on {f.surface}, {f.n_points} points "
                     f"({f.layout} layout), criterion {f.criterion}")
        if f.defect is not None:
            _row(lines, "defect", f.defect)
            _row(lines, "detection P", f"{_g(f.detection_probability)} (target "
                                       f"{_g(f.target_probability)}; a hit rejects when it "
                                       f"reads more than {_g(f.threshold)} {length})")
            _row(lines, "escape rate", _g(f.escape_rate))
        _row(lines, "points", f.rule)
        _row(lines, "probing time", f"{f.cycle_time:.1f} s")
        for c in f.characteristics:
            u = _unit_of(c, plan.units)
            _row(lines, c.name.split(".", 1)[1],
                 f"{_limits(c, u)}; U = {_g(c.expanded_uncertainty)} {u} (u = "
                 f"{_g(c.uncertainty)}: MC spread {_g(c.mc_std)}, bias {_g(c.mc_bias)}); "
                 f"{_zone(c, u)}")
        for note in f.notes:
            _row(lines, "note", note)
    ct = plan.cycle_time
    lines.append(f"program: {ct['points']} points and {ct['manual_points']} manual hits, "
                 f"cycle time {ct['total']:.1f} s (moving {ct['moving']:.1f}, probing "
                 f"{ct['probing']:.1f}, manual {ct['manual']:.1f})")
    pr = plan.predictions
    lines.append("per inspected part:")
    for label, key in (("defective", "p_defective"), ("escape", "p_escape"),
                       ("false reject", "p_false_reject"), ("reject", "p_reject")):
        _row(lines, label, _g(pr[key]))
    lot = plan.lot
    if lot.method == "attributes":
        head = f"attributes, n = {lot.sample_size}, c = {lot.acceptance_number}"
    else:
        head = f"variables, n = {lot.sample_size}, k = {lot.k:.4f}"
    lines.append(f"lot plan: {head} (aql {_g(lot.aql)}, ltpd {_g(lot.ltpd)}; "
                 f"P(accept lot) for this process {_g(pr['p_lot_accept'])})")
    _row(lines, "rule", lot.formula)
    _row(lines, "risks", f"producer {_g(lot.producer_risk_actual)} (asked "
                         f"{_g(lot.producer_risk)}), consumer {_g(lot.consumer_risk_actual)} "
                         f"(asked {_g(lot.consumer_risk)})")
    step = max(1, len(lot.curve_p) // 8)
    ps = lot.curve_p[::step]
    pas = lot.curve_pa[::step]
    _row(lines, "OC: p", "  ".join(f"{p:6.3f}" for p in ps))
    _row(lines, "    P(accept)", "  ".join(f"{p:6.3f}" for p in pas))
    for note in plan.notes:
        _row(lines, "note", note)
    return "\n".join(lines)


def _plan(design_path: str, runs: int | None, seed: int | None):
    from ..inspection import plan_inspection, read_design

    design = read_design(design_path)
    return plan_inspection(design, runs=runs, seed=seed, source=design_path)


_RUNS = click.option("--runs", type=click.IntRange(min=2), default=None,
                     help="Monte Carlo runs of the uncertainty study [default: the "
                          "design's uncertainty.runs].")
_SEED = click.option("--seed", type=click.IntRange(min=0), default=None,
                     help="Seed of every draw [default: the design's seed].")


def _sidecar(program_path: str | None) -> Path | None:
    if program_path is None:
        return None
    if Path(program_path).suffix.lower() == ".toml":
        raise click.BadParameter(f"{program_path!r} must not end in .toml: the program's "
                                 "sidecar takes that name beside it.", param_hint="--program")
    return Path(program_path).with_suffix(".toml")


def format_failures(plan) -> str:
    """The Monte Carlo runs that failed, one line each, with their seeds."""
    lines = [f"{plural(len(plan.mc_failures), 'Monte Carlo run')} of {plan.mc_runs} failed "
             "(left out of the uncertainty study):"]
    for f in plan.mc_failures:
        lines.append(f"  run {f['run']} ({f['seed']}): {f['message']}")
    return "\n".join(lines)


@click.command("plan-inspection")
@click.argument("design", type=click.Path(dir_okay=False))
@click.option("--json", "as_json", is_flag=True, help="Print the whole plan as JSON.")
@click.option("--program", "program_path", type=click.Path(dir_okay=False), default=None,
              help="Write the generated program here (DMIS when the name ends in .dmi, "
                   ".dms or .dmis, else AVAIL), and its sidecar run file beside it (same "
                   "name, .toml); never over DESIGN.")
@force_option("--program or its sidecar")
@_RUNS
@_SEED
@budget_options()
def plan_inspection(design: str, as_json: bool, program_path: str | None, force: bool,
                    runs: int | None, seed: int | None) -> None:
    """Plan the inspection of DESIGN (a design file): points, uncertainty, lot plan.

    Up to 10% of the Monte Carlo runs may fail (an operator's unlucky hits, a surface
    not found); they are reported with their seeds and left out. With more, nothing is
    planned, and --program still writes the program the runs failed on, so that the
    line numbers of the message can be read.
    """
    from .._files import write_text_atomic
    from ..errors import MonteCarloError

    side = _sidecar(program_path)
    check_outputs(inputs=[design], protected={"--program": program_path,
                                              "the sidecar of --program": side},
                  force=force)
    try:
        plan = _plan(design, runs, seed)
    except MonteCarloError as exc:
        if program_path is None or not exc.program:
            raise MonteCarloError(f"{exc} (line numbers refer to the generated program; "
                                  "give --program FILE to write it)") from None
        write_text_atomic(program_path, exc.program)
        raise MonteCarloError(f"{exc} (line numbers refer to {program_path}, written; no "
                              "sidecar, since nothing was planned)") from None
    if program_path is not None:
        from ..inspection import write_program

        prog, side_path = write_program(plan, program_path, force=True)  # checked above
        click.echo(f"wrote {prog} and its sidecar {side_path}", err=True)
    if as_json:
        echo_json(plan)
    else:
        click.echo(format_inspection_plan(plan))
    if plan.mc_failures:
        click.echo(f"Warning: {format_failures(plan)}", err=True)


_LABELS = {"true_accept": "true accepts", "false_accept": "false accepts",
           "true_reject": "true rejects", "false_reject": "false rejects"}


def format_lot(lot, design: str, seed: int) -> str:
    """Human-readable summary of a LotInspection."""
    c = lot.counts
    lines = [f"GMP/C lot of {plural(lot.lot_size, 'part')} from {design} (seed {seed}): "
             f"lot {lot.decision.upper()}ED"]
    _row(lines, "rule", lot.rule)
    _row(lines, "in the lot", f"{c['defective']} made with a defect, {c['nonconforming']} "
                              f"truly nonconforming")
    _row(lines, "inspected", f"{plural(c['inspected'], 'part')}; "
                             f"{plural(c['not_proven'], 'verdict')} not proven")
    lines.append(f"  {'':<18}{'count':>6}  {'share':>7}  {'plan':>7}  99% interval")
    for key, label in _LABELS.items():
        r = lot.comparison[key]
        mark = "" if r["consistent"] else "  (outside)"
        lines.append(f"  {label:<18}{r['count']:>6}  {r['observed']:7.4f}  "
                     f"{r['predicted']:7.4f}  {r['low']:.4f} to {r['high']:.4f}{mark}")
    _row(lines, "escapes", f"{plural(c['false_accept'], 'nonconforming part')} passed the "
                           "inspection")
    _row(lines, "lot acceptance", f"the plan accepts such lots with probability "
                                  f"{lot.predicted_lot_accept:.4g}")
    if lot.decision == "accept":
        n = c["outgoing_nonconforming"]
        _row(lines, "outgoing", f"{plural(n, 'nonconforming part')} {'goes' if n == 1 else 'go'}"
                                " to the customer with the lot")
    return "\n".join(lines)


def format_parts(lot) -> str:
    """One line per inspected part, for --report."""
    rows = lot.table()
    names = list(rows[0]["values"]) if rows else []
    head = ["part", "defect", "conforming", *names, "verdict", "outcome"]
    lines = ["\t".join(head)]
    for r in rows:
        lines.append("\t".join([str(r["index"]), r["defect"] or "-",
                                "yes" if r["conforming"] else "no",
                                *(f"{r['values'][n]:.6g}" for n in names),
                                r["verdict"], r["outcome"]]))
    return "\n".join(lines) + "\n"


@click.command("inspect")
@click.argument("design", type=click.Path(dir_okay=False))
@click.option("--lot", "lot_size", type=click.IntRange(min=1), required=True,
              help="The number of parts N in the lot.")
@_SEED
@click.option("--json", "as_json", is_flag=True, help="Print the lot and its parts as JSON.")
@click.option("--report", "report_path", type=click.Path(dir_okay=False), default=None,
              help="Write one line per inspected part (tab-separated) to this file.")
@_RUNS
@budget_options()
def inspect(design: str, lot_size: int, seed: int | None, as_json: bool,
            report_path: str | None, runs: int | None) -> None:
    """Make a lot of N parts from DESIGN's process, inspect the planned sample, decide.

    The plan (points, program, Monte Carlo uncertainties, sampling plan) is made first,
    as plan-inspection makes it; the lot then comes from the process with the same seed.
    The exit status is the lot's fate: 0 accepted, 4 rejected.
    """
    from .._files import write_text_atomic
    from .._limits import current_budget
    from ..inspection import inspect_lot

    check_outputs(inputs=[design], reports={"--report": report_path})
    # a lot is made part by part: refuse a lot over the budget before planning
    current_budget().check_points(lot_size, what=f"a lot of {lot_size:,} parts")
    plan = _plan(design, runs, seed)
    lot = inspect_lot(plan, lot_size=lot_size, seed=seed)
    if report_path is not None:
        write_text_atomic(report_path, format_parts(lot))
    if as_json:
        data = lot.to_dict()
        data["plan"] = {"sample_size": plan.lot.sample_size,
                        "acceptance_number": plan.lot.acceptance_number,
                        "k": plan.lot.k, "predictions": plan.predictions}
        data["parts"] = lot.table()
        data["unit"] = "in" if plan.units == "inch" else plan.units
        echo_json(data)
    else:
        click.echo(format_lot(lot, design, plan.seed if seed is None else seed))
    exit_with(verdict_status([lot.decision]))
