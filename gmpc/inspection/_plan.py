"""The inspection plan: points per feature, their uncertainty and time, and the lot plan.

GMP/C's procedure (Kim 1993, Fig. 1.1 and §3.1): from the design file, decide for every
feature which points to measure and how many, so that the smallest defect is caught
with the reliability asked for, and decide how many parts of a lot to inspect.

1. Points: the thesis's rule N = (360/Theta_min)(1 - alpha/beta), generalised by
   :func:`gmpc.planning.plan_points` to lines, planes and defect depth against probe
   noise. A hit on the defect counts when its reading clears the acceptance limit of
   the feature's form tolerance (the tolerance narrowed by the guard band U), so the
   threshold depends on the uncertainty, and the plan iterates once.
2. Uncertainty: a Monte Carlo study on the simulated CMM. Each run draws a defect-free
   part from the process, measures it with the generated program and evaluates every
   characteristic; the spread of measured minus true values is the standard
   uncertainty (ISO/TS 15530-4 in spirit), with the task's bias in quadrature.
3. Predictions per inspected part: escape rate beta sum_j share_j (1 - P_j), and the
   false-reject and false-accept rates of defect-free parts from the same study.
4. The lot plan and its OC curve (:mod:`._sampling`).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .._limits import Deadline, current_budget
from ..errors import (
    ConvergenceError,
    DegenerateGeometryError,
    InvalidInputError,
    MachineError,
    MonteCarloError,
    ProgramError,
)
from ._design import Design, InspectFeature
from ._dmis_program import program_for
from ._measure import MeasurementSession, decide_part, verdict_accepts
from ._plan_points import (
    describe_defect,
    design_error,
    hit_thresholds,
    plan_feature_points,
    target_probability,
)
from ._plan_results import CharacteristicPlan, FeaturePlan, InspectionPlan
from ._process import draw_part
from ._program import program_text
from ._sampling import SamplingPlan, attributes_plan, variables_plan

__all__ = ["plan_inspection", "sidecar_data", "write_program"]


# A study may lose a few runs to bad luck, such as two operator hits so close together
# that the manual alignment turns the part frame and a later DCC hit finds no surface.
# More failures than this share mean the program does not work on the process's parts.
MAX_FAILED_SHARE = 0.1
_RUN_FAILURES = (ProgramError, MachineError, DegenerateGeometryError, ConvergenceError)


def _run_seed(seed: int, runs: int, index: int) -> str:
    return f"numpy.random.SeedSequence([{seed}, 7]).spawn({runs})[{index}]"


def _study(design: Design, session: MeasurementSession, runs: int, seed: int,
           deadline: Deadline) -> dict:
    """Measure `runs` defect-free parts from the process: measured and true values.

    A run whose program fails is counted with its seed and left out; more than
    ``MAX_FAILED_SHARE`` of the runs failing raises :class:`MonteCarloError`.
    """
    root = np.random.SeedSequence([seed, 7])
    measured = {c.name: [] for c in design.characteristics}
    true = {c.name: [] for c in design.characteristics}
    conforming = []
    failures = []
    for i, child in enumerate(root.spawn(runs)):
        deadline.check(f"the Monte Carlo study, after {i} of {runs} runs,")
        part_seq, machine_seq = child.spawn(2)
        part = draw_part(design, np.random.default_rng(part_seq), defect=False)
        try:
            values = session.measure(part.data, machine_seq).values
        except _RUN_FAILURES as exc:
            failures.append({"run": i, "seed": _run_seed(seed, runs, i),
                             "message": str(exc)})
            continue
        for name in measured:
            measured[name].append(values[name])
            true[name].append(part.truth[name])
        conforming.append(part.conforming)
    if len(failures) > MAX_FAILED_SHARE * runs or len(conforming) < 2:
        first = failures[0]
        raise MonteCarloError(
            f"the Monte Carlo study failed in {len(failures)} of {runs} runs (at most "
            f"{MAX_FAILED_SHARE:.0%} may fail); the first, run {first['run']}, on the "
            f"generated program: {first['message']}", failures=tuple(failures),
            program=session.text)
    return {"measured": {k: np.array(v) for k, v in measured.items()},
            "true": {k: np.array(v) for k, v in true.items()},
            "conforming": np.array(conforming), "failures": tuple(failures)}


def _check_budget(runs: int, feats: list[FeaturePlan]) -> None:
    per_run = sum(f.n_points for f in feats)
    current_budget().check_points(runs * per_run, what=f"{runs} Monte Carlo runs of the "
                                                       f"program's {per_run:,} points")


def _uncertainties(design: Design, study: dict) -> dict[str, dict]:
    out = {}
    n = len(study["conforming"])
    for c in design.characteristics:
        err = study["measured"][c.name] - study["true"][c.name]
        sd = float(np.std(err, ddof=1))
        bias = float(np.mean(err))
        uc = math.sqrt(sd**2 + (bias**2 if design.include_bias else 0.0)
                       + design.extra_uncertainty**2)
        out[c.name] = {"std": sd, "bias": bias, "u": uc, "U": design.coverage_factor * uc,
                       "std_se": sd / math.sqrt(2 * (n - 1))}
    return out


def plan_inspection(design: Design, *, runs: int | None = None,
                    seed: int | None = None, source: str | None = None) -> InspectionPlan:
    """Plan the inspection of a design (the GMP/C procedure).

    Parameters
    ----------
    design : Design
        From :func:`read_design`.
    runs : int, optional
        Runs of the uncertainty study; default the design's ``uncertainty.runs``.
    seed : int, optional
        Overrides the design's seed.
    source : str, optional
        The design file's name for the program header and the report.

    Returns
    -------
    InspectionPlan

    Raises
    ------
    ConfigError
        When the design cannot be planned: an unreachable reliability, a defect that
        does not clear the acceptance limit, an uncertainty that leaves no acceptance
        zone, naming the key at fault.
    """
    if not isinstance(design, Design):
        raise InvalidInputError(f"design must be a Design from read_design(), got "
                                f"{type(design).__name__}.")
    if seed is not None:
        design = design.with_seed(seed)
    runs = design.runs if runs is None else int(runs)
    if runs < 2:
        raise InvalidInputError(f"runs must be at least 2, got {runs}.")
    name = source or (str(design.path) if design.path is not None else "<design>")
    deadline = current_budget().deadline()
    thresholds = hit_thresholds(design, None)
    pts = {f.name: plan_feature_points(design, f, thresholds.get(f.name)) for f in design.inspect}
    for _ in range(2):
        feats = [_stub(f, pts[f.name]) for f in design.inspect]
        _check_budget(runs, feats)
        text = program_text(design, feats, source=name)
        session = MeasurementSession(design, text)
        study = _study(design, session, runs, design.seed, deadline)
        unc = _uncertainties(design, study)
        thresholds = hit_thresholds(design, {k: v["U"] for k, v in unc.items()})
        new = {f.name: plan_feature_points(design, f, thresholds.get(f.name))
               for f in design.inspect}
        changed = any(new[k]["n"] != pts[k]["n"] for k in pts)
        pts = new
        if not changed:
            break
    feats = [_stub(f, pts[f.name]) for f in design.inspect]
    text = program_text(design, feats, source=name)
    session = MeasurementSession(design, text)
    if changed:  # the second pass moved N: measure the final program once more
        _check_budget(runs, feats)
        study = _study(design, session, runs, design.seed, deadline)
        unc = _uncertainties(design, study)
    U = {k: v["U"] for k, v in unc.items()}
    rates = _rates_from_study(design, study, U)
    rep = draw_part(design, np.random.default_rng([design.seed, 3]), defect=False, mean=True)
    try:
        run = session.measure(rep.data, np.random.SeedSequence([design.seed, 5]))
    except _RUN_FAILURES as exc:
        raise MonteCarloError(f"the generated program fails on the design's mean part: "
                              f"{exc}", program=text) from exc
    timelog = run.time
    features = []
    for f, stub in zip(design.inspect, feats, strict=True):
        p = pts[f.name]
        chars = []
        for c in f.characteristics:
            lo = -math.inf if c.lower is None else c.lower + U[c.name]
            hi = math.inf if c.upper is None else c.upper - U[c.name]
            chars.append(CharacteristicPlan(
                name=c.name, criterion=c.criterion, nominal=c.nominal, lower=c.lower,
                upper=c.upper, uncertainty=unc[c.name]["u"], expanded_uncertainty=U[c.name],
                mc_std=unc[c.name]["std"], mc_bias=unc[c.name]["bias"],
                mc_std_se=unc[c.name]["std_se"], acceptance_low=lo, acceptance_high=hi,
                false_reject_rate=rates["char_reject"][c.name]))
        spec = p["spec"]
        escape = None
        if spec is not None and p["p"] is not None:
            escape = design.defect_rate * spec.share * (1.0 - p["p"]) * (1.0 - rates["r0"])
        notes = list(p["notes"])
        pos = f.geometry.get("callouts", {}).get("position")
        if pos is not None and pos.get("modifier"):
            # The printed limit is the drawing's tolerance; the value judged against it
            # is net of the bonus, which a reader of the plan would otherwise miss.
            notes.append(f"position at {pos['modifier']}: the value judged is the "
                         "position zone less the bonus the feature's size earns, so its "
                         "limit is the drawing's tolerance.")
        target = target_probability(design)
        if p["p"] is not None and p["p"] < target - 1e-9:
            notes.append(f"P = {p['p']:.4g} falls short of the target {target:.4g}.")
        features.append(dataclasses.replace(
            stub, detection_probability=p["p"],
            target_probability=None if spec is None else target_probability(design),
            escape_rate=escape, defect=describe_defect(f, spec),
            threshold=thresholds.get(f.name) if spec is not None else None, rule=p["rule"],
            cycle_time=session.plan_time(stub.points, stub.approaches),
            characteristics=tuple(chars), notes=tuple(notes)))
    lot = _lot_plan(design)
    predictions = _predictions(design, features, rates, lot, study, U)
    notes = []
    if lot.sample_size > (design.lot.size or math.inf):
        notes.append(f"the plan's sample of {lot.sample_size} exceeds the lot of "
                     f"{design.lot.size}: inspect every part.")
    failed = study["failures"]
    if failed:
        which = ", ".join(str(f["run"]) for f in failed[:10]) + (", ..." if len(failed) > 10
                                                                 else "")
        notes.append(f"{len(failed)} of {runs} Monte Carlo runs failed (runs {which}) and "
                     f"are left out of the uncertainty study; the first: "
                     f"{failed[0]['message']}")
    return InspectionPlan(design=name, units=design.units, features=tuple(features),
                          lot=lot, predictions=predictions,
                          cycle_time=timelog.to_dict(), mc_runs=runs, seed=design.seed,
                          program=text, design_obj=design, notes=tuple(notes),
                          mc_failures=failed)


def _stub(f: InspectFeature, p: dict) -> FeaturePlan:
    return FeaturePlan(name=f.name, kind=f.kind, surface=f.surface, criterion=f.criterion,
                       layout=f.layout, n_points=int(len(p["points"])), points=p["points"],
                       approaches=p["approaches"], edges=p["edges"])


def _rates_from_study(design: Design, study: dict, U: dict[str, float]) -> dict:
    runs = len(study["conforming"])
    accepted = np.zeros(runs, dtype=bool)
    char_reject = {}
    verdicts = []
    for i in range(runs):
        values = {k: float(v[i]) for k, v in study["measured"].items()}
        verdict, per = decide_part(design, values, U)
        verdicts.append(verdict)
        accepted[i] = verdict_accepts(design, verdict)
        for name, d in per.items():
            char_reject.setdefault(name, 0)
            char_reject[name] += not verdict_accepts(design, d.verdict)
    conforming = study["conforming"]
    return {"r0": float(np.mean(~accepted)),
            "fa0": float(np.mean(~conforming & accepted)),
            "nc0": float(np.mean(~conforming)),
            "char_reject": {k: v / runs for k, v in char_reject.items()}}


def _lot_plan(design: Design) -> SamplingPlan:
    spec = design.lot
    try:
        if spec.method == "attributes":
            return attributes_plan(aql=spec.aql, ltpd=spec.ltpd,
                                   producer_risk=spec.producer_risk,
                                   consumer_risk=spec.consumer_risk,
                                   sample_size=spec.sample_size, lot_size=spec.size,
                                   oc=spec.oc)
        return variables_plan(aql=spec.aql, ltpd=spec.ltpd, producer_risk=spec.producer_risk,
                              consumer_risk=spec.consumer_risk)
    except InvalidInputError as exc:
        raise design_error(design, "lot", str(exc)) from None


def _predictions(design: Design, features, rates: dict, lot: SamplingPlan, study: dict,
                 U: dict[str, float]) -> dict:
    beta = design.defect_rate
    miss = sum(design.defect_of(f.name).share * (1.0 - f.detection_probability)
               for f in features if f.detection_probability is not None
               and design.defect_of(f.name) is not None)
    r0, fa0, nc0 = rates["r0"], rates["fa0"], rates["nc0"]
    p_nc = beta + (1 - beta) * nc0
    p_escape = beta * miss * (1 - r0) + (1 - beta) * fa0
    p_false_reject = (1 - beta) * (r0 - (nc0 - fa0))
    p_true_reject = p_nc - p_escape
    p_reject = p_true_reject + p_false_reject
    out = {"p_defective": beta, "p_nonconforming": p_nc, "p_escape": p_escape,
           "p_false_reject": p_false_reject, "p_true_reject": p_true_reject,
           "p_true_accept": 1.0 - p_nc - p_false_reject, "p_reject": p_reject,
           "study_reject_rate": r0}
    if lot.method == "attributes":
        out["p_lot_accept"] = float(lot.probability(min(max(p_reject, 0.0), 1.0)))
    else:
        from scipy import special

        c = next(c for c in design.characteristics if c.name == design.lot.characteristic)
        x = study["measured"][c.name]
        mu, sd = float(np.mean(x)), float(np.std(x, ddof=1))
        if sd == 0.0:
            beyond = 0.0
        elif design.lot.limit == "upper":
            beyond = float(special.ndtr((mu - c.upper) / sd))
        else:
            beyond = float(special.ndtr((c.lower - mu) / sd))
        out["p_beyond_limit"] = beyond
        out["p_lot_accept"] = float(lot.probability(beyond))
    return out


def sidecar_data(plan: InspectionPlan) -> dict:
    """The run file on which the generated program runs: the plan's representative part.

    It is the design's part with the process's mean sizes and lobe amplitudes (phases
    drawn from the design's seed) and no defect, the part of the plan's cycle time, with
    the operator's alignment hits added.
    """
    design = plan.design_obj
    rep = draw_part(design, np.random.default_rng([design.seed, 3]), defect=False, mean=True)
    data = dict(rep.data)
    data["seed"] = design.seed
    return data


def write_program(plan: InspectionPlan, path, *, force: bool = False) -> tuple[str, str]:
    """Write the plan's program to `path` and its sidecar run file beside it.

    The program is DMIS when `path` ends in ``.dmi``, ``.dms`` or ``.dmis``, else AVAIL.
    Both are written atomically. Neither may be the design file the plan was made
    from, and an existing program or sidecar (which may hold edits) is replaced only
    with `force`.

    Returns
    -------
    (str, str)
        The program's path and the sidecar's (same name, ``.toml``).
    """
    from pathlib import Path

    from .._files import check_not_input, write_text_atomic
    from ._toml import dumps_toml

    p = Path(path)
    if p.suffix.lower() == ".toml":
        raise InvalidInputError(f"path ({str(path)!r}) must not end in .toml: the sidecar "
                                "takes that name beside the program.")
    side = p.with_suffix(".toml")
    design = plan.design_obj
    check_not_input({"path": p, "the sidecar of path": side},
                    [None if design is None else design.path])
    if not force:
        for what, q in (("path", p), ("the sidecar of path", side)):
            if q.exists():
                raise InvalidInputError(f"{what} ({str(q)!r}) exists and may hold edits; "
                                        "pass force=True to replace it.")
    header = (f"Sidecar of {p.name}, written by gmpc plan-inspection from {plan.design}.\n"
              "The design's part as the process makes it on average (mean sizes and lobe\n"
              "amplitudes, phases from the design's seed), with no defect; format:\n"
              "docs/simulator.md.")
    write_text_atomic(p, program_for(plan, p))
    write_text_atomic(side, dumps_toml(sidecar_data(plan), header=header))
    return str(p), str(side)
