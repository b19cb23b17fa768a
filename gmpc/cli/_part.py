"""``gmpc part``: inspect and probe the simulated CMM's virtual parts."""

from __future__ import annotations

import click

from ._common import echo_json
from ._options import budget_options, mesh_dir_option, resolve_part


def _setup(part: str, seed: int | None, mesh_dirs=()):
    from ..simulator import load_setup

    return load_setup(resolve_part(part), seed=seed, mesh_dirs=mesh_dirs)

_PART_HELP = "a run file (.toml) or the name of a shipped part (gmpc part list)"


def _vector(text: str, what: str):
    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        raise click.BadParameter(f"expected three comma-separated numbers for {what}, "
                                 f"got {text!r}.") from None
    if len(values) != 3:
        raise click.BadParameter(f"expected three comma-separated numbers for {what}, "
                                 f"got {len(values)}.")
    return values


def _fmt(v) -> str:
    return "  ".join(f"{x: .6f}" for x in v)


@click.group()
def part() -> None:
    """Virtual parts for the simulated CMM: list, show, probe, take manual hits."""


@part.command("list")
@click.option("--json", "as_json", is_flag=True, help="Print the list as JSON.")
def list_parts(as_json: bool) -> None:
    """List the parts shipped with gmpc."""
    from ..simulator import example_parts, load_setup

    rows = [(name, load_setup(name, seed=0).description) for name in example_parts()]
    if as_json:
        echo_json({"parts": [{"name": n, "description": d} for n, d in rows]})
        return
    width = max(len(n) for n, _ in rows)
    for name, desc in rows:
        click.echo(f"{name:<{width}}  {desc}")


@part.command("show")
@click.argument("part_file", metavar="PART")
@click.option("--json", "as_json", is_flag=True, help="Print the summary as JSON.")
@mesh_dir_option()
def show(part_file: str, as_json: bool, mesh_dirs: tuple[str, ...]) -> None:
    """Check PART and summarize it: features, probe, operator targets, answers.

    PART is a run file (.toml) or the name of a shipped part.
    """
    summary = _setup(part_file, 0, mesh_dirs).summary()
    if as_json:
        echo_json(summary)
        return
    pr, pl = summary["probe"], summary["placement"]
    lines = [summary["description"] or (summary["path"] or part_file)]
    lines.append(f"  file        {summary['path']}")
    lines.append(f"  units       {summary['units']}")
    lines.append(f"  probe       tip {pr['name']!r}, radius {pr['radius']:g} (effective "
                 f"{pr['effective_radius']:g}), noise {pr['noise']:g}, compensation "
                 f"{pr['compensation']}")
    lines.append(f"  placement   origin {[round(v, 6) for v in pl['origin']]}, rotation "
                 f"{pl['rotation_deg']:.6g} deg")
    lines.append("  features")
    for f in summary["features"]:
        lines.append(f"    {f['name']:<10}{f['type']:<8}{f['describe']}")
    if summary["operator"]:
        lines.append("  operator")
        for label, o in summary["operator"].items():
            where = o["feature"] + (f".{o['face']}" if o["face"] else "")
            lines.append(f"    {label:<10}{where} ({o['order']})")
    if summary["answers"]:
        lines.append("  answers")
        for k, v in summary["answers"].items():
            lines.append(f"    {k:<10}{v:g}")
    click.echo("\n".join(lines))


@part.command("probe")
@click.argument("part_file", metavar="PART")
@click.option("--at", "at", required=True, metavar="X,Y,Z",
              help="Nominal point, in machine coordinates (or part ones with --part-frame).")
@click.option("--approach", required=True, metavar="I,J,K",
              help="Direction of probe travel into the surface.")
@click.option("--search", default=None, type=float,
              help="Search distance past the nominal point [default: 5 tip radii].")
@click.option("--part-frame", is_flag=True,
              help="Read --at and --approach in the part's own frame.")
@click.option("--seed", default=None, type=int, help="Seed for the random models.")
@click.option("--json", "as_json", is_flag=True, help="Print the hit as JSON.")
@mesh_dir_option()
def probe(part_file: str, at: str, approach: str, search: float | None, part_frame: bool,
          seed: int | None, as_json: bool, mesh_dirs: tuple[str, ...]) -> None:
    """Take one DCC hit on PART, as the simulated CMM would."""
    setup = _setup(part_file, seed, mesh_dirs)
    p, a = _vector(at, "--at"), _vector(approach, "--approach")
    if part_frame:
        p, a = setup.part.to_machine(p), setup.part.dir_to_machine(a)
    m = setup.machine
    dist = 5.0 * m.probe_model.effective_radius if search is None else search
    hit = m.probe(p, a, dist)
    if as_json:
        out = hit.to_dict()
        out["part_frame_point"] = setup.part.to_part(hit.point)
        echo_json(out)
        return
    click.echo(f"hit on {hit.feature}")
    click.echo(f"  point       {_fmt(hit.point)}")
    click.echo(f"  part frame  {_fmt(setup.part.to_part(hit.point))}")
    click.echo(f"  normal      {_fmt(hit.normal)}")
    click.echo(f"  ball centre {_fmt(hit.centre)}")


@part.command("manual")
@click.argument("part_file", metavar="PART")
@click.argument("label")
@click.option("-n", "count", default=3, show_default=True, type=click.IntRange(min=1),
              help="Number of hits.")
@click.option("--seed", default=None, type=int, help="Seed for the random models.")
@click.option("--json", "as_json", is_flag=True, help="Print the hits as JSON.")
@mesh_dir_option()
@budget_options()
def manual(part_file: str, label: str, count: int, seed: int | None, as_json: bool,
           mesh_dirs: tuple[str, ...]) -> None:
    """Take COUNT operator hits for the program label LABEL (from [operator])."""
    setup = _setup(part_file, seed, mesh_dirs)
    hits = setup.machine.manual_hits(count, label)
    if as_json:
        echo_json({"label": label, "seed": setup.seed, "hits": [h.to_dict() for h in hits]})
        return
    click.echo(f"{count} manual hits for {label} (seed {setup.seed})")
    for i, h in enumerate(hits, 1):
        click.echo(f"  {i:>2}  {_fmt(h.point)}   on {h.feature}")
