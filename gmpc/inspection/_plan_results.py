"""The results of inspection planning: per characteristic, per feature, for the design."""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from .._results import Result, result
from ..errors import InvalidInputError
from ._sampling import SamplingPlan

__all__ = ["FeaturePlan", "CharacteristicPlan", "InspectionPlan"]

_NO_DICT = {"dict": False}


@result
class CharacteristicPlan(Result):
    """What the plan expects of one characteristic.

    Attributes
    ----------
    name : str
        ``FEATURE.quantity``.
    criterion : str
        The association criterion it is evaluated by.
    nominal, lower, upper : float or None
        The nominal value and the absolute limits (angles in degrees).
    uncertainty : float
        u, the combined standard uncertainty: the Monte Carlo spread of measured minus
        true values, with the bias and the design's extra uncertainty in quadrature.
    expanded_uncertainty : float
        U = k u, the guard band of the ISO 14253-1 decision.
    mc_std, mc_bias : float
        The spread and the mean of measured minus true over the study.
    mc_std_se : float
        The Monte Carlo standard error of `mc_std`.
    acceptance_low, acceptance_high : float
        The zone in which conformance is proven (limits narrowed by U).
    false_reject_rate : float
        Share of the study's conforming parts that this characteristic failed to prove
        conforming.
    """

    name: str
    criterion: str
    nominal: float | None
    lower: float | None
    upper: float | None
    uncertainty: float
    expanded_uncertainty: float
    mc_std: float
    mc_bias: float
    mc_std_se: float
    acceptance_low: float
    acceptance_high: float
    false_reject_rate: float


@result
class FeaturePlan(Result):
    """The plan of one feature.

    Attributes
    ----------
    name, kind, surface : str
        As in the design's ``[[inspect]]``.
    criterion : str
        The association criterion for form (ISO 1101's default: minimum zone).
    layout : str
        Where the points go.
    n_points : int
        The number of points measured (per edge for rectangles: `n_points` / 4 each).
    points, approaches : numpy.ndarray
        (n, 3) nominal points and directions of travel in the part frame, in the order
        the program measures them.
    edges : tuple of str
        For rectangles, the side face of each point; for cylinders, its section
        (``"1"``, ``"2"``, ... from the mouth down).
    detection_probability : float or None
        P, the chance that the smallest defect, dropped at random on the feature, is
        hit and rejects the part; None for features without a defect.
    target_probability : float or None
        The P asked for (1 - alpha/beta, or the design's detection probability).
    escape_rate : float or None
        beta share (1 - P): the rate of parts with this feature's defect that pass.
    defect : str or None
        The smallest defect, in words.
    threshold : float or None
        The reading a hit on the defect must clear to reject the part (the form
        tolerance's acceptance limit).
    rule : str
        How N was found, with the numbers filled in.
    cycle_time : float
        Seconds to probe the points (moves between them, probing, dwell), from the
        simulated machine's motion model.
    characteristics : tuple of CharacteristicPlan
        One per toleranced characteristic.
    notes : tuple of str
        Remarks.
    """

    name: str
    kind: str
    surface: str
    criterion: str
    layout: str
    n_points: int
    points: np.ndarray = dataclasses.field(metadata=_NO_DICT)
    approaches: np.ndarray = dataclasses.field(metadata=_NO_DICT)
    edges: tuple = dataclasses.field(default=(), metadata=_NO_DICT)
    detection_probability: float | None = None
    target_probability: float | None = None
    escape_rate: float | None = None
    defect: str | None = None
    threshold: float | None = None
    rule: str = ""
    cycle_time: float = 0.0
    characteristics: tuple = ()
    notes: tuple = ()


@result
class InspectionPlan(Result):
    """The GMP/C plan of a design.

    Attributes
    ----------
    design : str
        The design file.
    units : str
        Lengths' unit; angles are degrees.
    features : tuple of FeaturePlan
        Per feature: criterion, points, detection, uncertainty, time.
    lot : SamplingPlan
        How many parts of a lot to inspect, and its OC curve.
    predictions : dict
        Per inspected part: ``p_defective``, ``p_nonconforming``, ``p_escape`` (false
        accept), ``p_false_reject``, ``p_true_reject``, ``p_true_accept`` and
        ``p_reject``; per lot: ``p_lot_accept`` (the OC at the inspection's rejection
        rate), and for variables plans ``p_beyond_limit``.
    cycle_time : dict
        Seconds of the whole program on the representative part: ``moving``,
        ``probing``, ``manual``, ``total``; ``points`` and ``manual_points``.
    mc_runs : int
        Runs of the uncertainty study.
    seed : int
        The design's seed.
    program : str
        The generated AVAIL program (not in ``to_dict``).
    notes : tuple of str
        Remarks on the plan as a whole.
    mc_failures : tuple of dict
        The Monte Carlo runs whose program failed (left out of the study): ``run``,
        ``seed`` (the SeedSequence that draws the run again) and ``message``.
    """

    design: str
    units: str
    features: tuple
    lot: SamplingPlan
    predictions: dict
    cycle_time: dict
    mc_runs: int
    seed: int
    program: str = dataclasses.field(default="", repr=False, metadata=_NO_DICT)
    design_obj: Any = dataclasses.field(default=None, repr=False, metadata=_NO_DICT)
    notes: tuple = ()
    mc_failures: tuple = ()

    def feature(self, name: str) -> FeaturePlan:
        """The plan of feature `name`."""
        for f in self.features:
            if f.name == name.upper():
                return f
        raise InvalidInputError(f"name ({name!r}) must be one of the planned features: "
                                f"{', '.join(f.name for f in self.features)}.")

    def characteristic(self, name: str) -> CharacteristicPlan:
        """The plan of characteristic ``FEATURE.quantity``."""
        for f in self.features:
            for c in f.characteristics:
                if c.name.upper() == name.upper():
                    return c
        raise InvalidInputError(f"name ({name!r}) must be a planned characteristic.")

    @property
    def uncertainties(self) -> dict[str, float]:
        """Expanded uncertainty U of each characteristic."""
        return {c.name: c.expanded_uncertainty for f in self.features
                for c in f.characteristics}
