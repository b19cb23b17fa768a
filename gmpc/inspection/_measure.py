"""Measuring a part with the generated program, and deciding it by ISO 14253-1."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import InvalidInputError
from ._design import Design
from ._dmis_program import dmis_sources
from ._gdt import callout_values
from ._process import edge_frames, evaluate_feature, operator_entries
from ._program import buffer_names

__all__ = ["MeasurementSession", "Measurement", "decide_part", "verdict_accepts",
           "decide_characteristic"]


@dataclass
class Measurement:
    """One run of the program on one part: the values, the run and its cycle time."""

    values: dict[str, float]
    result: Any  # ProgramResult
    time: Any  # TimeLog


class MeasurementSession:
    """The generated program, parsed once, ready to measure parts on the simulated CMM.

    Parameters
    ----------
    design : Design
        The design the program was generated for.
    text : str
        The program's source.
    dialect : str
        ``"avail"`` (the plan's program) or ``"dmis"`` (the plan as DMIS).
    """

    def __init__(self, design: Design, text: str, *, dialect: str = "avail") -> None:
        from ..interpreter import parse

        self.design = design
        self.text = text
        self.dialect = dialect
        self.program = parse(text, path="<generated program>", dialect=dialect)
        self._motion = None

    def measure(self, data: dict, seed: Any) -> Measurement:
        """Run the program on the part described by the run-file dict `data`."""
        from ..interpreter import run_program
        from ..simulator import setup_from_dict

        setup = setup_from_dict(data, seed=seed)
        dmis = self.dialect == "dmis"
        res = run_program(self.program, setup.machine, answers=setup.answers,
                          **({"device_files": False} if dmis else {}))
        values: dict[str, float] = {}
        measured = {}
        for f in self.design.inspect:
            # Where the program keeps each feature's measured points.
            names = dmis_sources(f) if dmis else buffer_names(f)
            if f.kind in ("rectangle", "cylinder"):  # per edge, per section
                pts = {part: np.asarray(res.elements[b]["points"]) for part, b in
                       names.items()}
            else:
                pts = np.asarray(res.elements[names[""]]["points"])
            measured[f.name] = pts
            for q, v in evaluate_feature(f, pts).items():
                values[f"{f.name}.{q}"] = v
        values.update(callout_values(self.design, measured, edge_frames=edge_frames))
        return Measurement(values=values, result=res, time=setup.machine.time)

    def plan_time(self, points: np.ndarray, approaches: np.ndarray) -> float:
        """Seconds to probe part-frame `points` along `approaches` on this machine."""
        from ..simulator import setup_from_dict

        if self._motion is None:
            data = dict(self.design.part)
            data["operator"] = {**operator_entries(self.design),
                                **dict(data.get("operator", {}))}
            s = setup_from_dict(data, seed=0)
            self._motion = (s.machine.motion, s.part,
                            s.machine.probe_model.effective_radius)
        motion, part, radius = self._motion
        nominals = np.array([part.to_machine(p) for p in np.asarray(points)])
        dirs = np.array([part.dir_to_machine(a) for a in np.asarray(approaches)])
        return float(motion.plan_time(nominals, dirs, radius=radius).total)


def decide_characteristic(design: Design, name: str, value: float, U: float):
    """The ISO 14253-1 decision for one characteristic's measured value."""
    from ..stats import conformance_decision

    c = next((c for c in design.characteristics if c.name == name), None)
    if c is None:
        raise InvalidInputError(f"name ({name!r}) must be a characteristic of the design.")
    return conformance_decision(value, lower=c.lower, upper=c.upper, uncertainty=U,
                                coverage_factor=design.coverage_factor)


def decide_part(design: Design, values: dict[str, float], U: dict[str, float]):
    """The part's verdict and the decision of each characteristic.

    Nonconformance of any characteristic proves the part nonconforming; conformance of
    all of them proves it conforming; otherwise neither is proven.
    """
    from ..stats import Verdict

    per = {name: decide_characteristic(design, name, v, U[name]) for name, v in
           values.items()}
    verdicts = [d.verdict for d in per.values()]
    if Verdict.NONCONFORMANCE_PROVEN in verdicts:
        verdict = Verdict.NONCONFORMANCE_PROVEN
    elif all(v == Verdict.CONFORMANCE_PROVEN for v in verdicts):
        verdict = Verdict.CONFORMANCE_PROVEN
    else:
        verdict = Verdict.NOT_PROVEN
    return verdict, per


def verdict_accepts(design: Design, verdict) -> bool:
    """Whether a verdict passes the part, under the design's rule for 'not proven'."""
    from ..stats import Verdict

    if verdict == Verdict.CONFORMANCE_PROVEN:
        return True
    return verdict == Verdict.NOT_PROVEN and design.not_proven == "accept"
