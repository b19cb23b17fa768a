"""The design file: the simulated-CMM run file extended with what GMP/C needs.

A design file is a run file (``docs/simulator.md``) holding the part as designed, plus
seven tables of its own: ``[alignment]``, ``[[inspect]]`` (the features to inspect, with
their tolerances and association criteria), ``[process]`` (defect rate, smallest
defects, part-to-part form and size spread), ``[reliability]``, ``[uncertainty]``,
``[decision]`` and ``[lot]``. Every key is checked; a bad one raises a
:class:`~gmpc.errors.ConfigError` naming the file and the dotted key. The format is
documented key by key in ``docs/design-file.md``.

This module holds what a design is (frozen dataclasses); :mod:`._design_read` and
:mod:`._design_process` read it.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import InvalidInputError

__all__ = ["Design", "InspectFeature", "Characteristic", "DefectSpec", "Dist", "Lobe",
           "SurfaceProcess", "LotSpec", "DESIGN_KEYS", "KINDS", "SIDE_FACES", "FORM_KEYS",
           "TOLERANCES", "FORM_OF", "NAME_PATTERN", "RESERVED_NAMES", "MM_PER_INCH"]

DESIGN_KEYS = ("alignment", "inspect", "process", "reliability", "uncertainty",
               "decision", "lot")
KINDS = ("circle", "line", "plane", "rectangle", "cylinder")
SIDE_FACES = ("front", "back", "left", "right")
NAME_PATTERN = re.compile(r"[A-Za-z][A-Za-z0-9]{0,7}\Z")
RESERVED_NAMES = {"TOP", "FORX", "FORY", "FORO", "ORIGIN", "XAXIS", "YAXIS", "ZAXIS", "PROBE",
             "LOOP"}
FORM_KEYS = ("lobes", "defects", "roughness", "offset", "squareness", "taper", "tilt")
TOLERANCES = {"circle": ("roundness", "diameter", "position", "concentricity",
                         "symmetry"),
              "line": ("straightness", "parallelism", "perpendicularity", "angularity",
                       "profile"),
              "plane": ("flatness", "parallelism", "perpendicularity", "angularity",
                        "profile"),
              "rectangle": ("diagonal", "angle"),
              "cylinder": ("cylindricity", "diameter", "perpendicularity", "parallelism",
                           "coaxiality")}
FORM_OF = {"circle": "roundness", "line": "straightness", "plane": "flatness",
           "cylinder": "cylindricity"}
MM_PER_INCH = 25.4


@dataclass(frozen=True)
class Dist:
    """A number written as fixed, normal (`sigma`) or uniform (`half_width`)."""

    value: float
    sigma: float = 0.0
    half_width: float = 0.0

    def draw(self, rng: np.random.Generator) -> float:
        """One value."""
        if self.sigma:
            return self.value + self.sigma * float(rng.standard_normal())
        if self.half_width:
            return self.value + self.half_width * float(rng.uniform(-1.0, 1.0))
        return self.value

    @property
    def std(self) -> float:
        """The standard deviation of the drawn values."""
        return self.sigma or self.half_width / math.sqrt(3.0)


@dataclass(frozen=True)
class Lobe:
    """A harmonic of the process's form error; `phase` None means uniformly random."""

    order: int
    amplitude: Dist
    phase: float | None  # radians


@dataclass(frozen=True)
class SurfaceProcess:
    """Part-to-part deviations of one inspected surface (``[process.surfaces.KEY]``)."""

    key: str
    size: Dist  # radius change (round features) or outward offset (block faces)
    squareness: Dist  # radians, block side faces
    lobes: tuple[Lobe, ...]
    roughness: float
    # The centre moved along the part's x and y (round features: a location error).
    shift: tuple[Dist, Dist] = (Dist(0.0), Dist(0.0))
    # A side face turned about its top edge (radians; planes on side faces).
    taper: Dist = Dist(0.0)
    # The axis tilted about the part's x, then y (radians; round features inspected as
    # cylinders), about the centre of the mouth (bore) or top (boss).
    tilt: tuple[Dist, Dist] = (Dist(0.0), Dist(0.0))


@dataclass(frozen=True)
class DefectSpec:
    """The smallest defect to catch on one inspected feature (``[[process.defects]]``)."""

    inspect: str
    size: float  # cone angle (deg) on circles, width on lines, disc diameter on planes
    depth: float
    share: float
    key: str  # the entry's dotted key, for messages


@dataclass(frozen=True)
class Characteristic:
    """One toleranced quantity of an inspected feature.

    `lower` and `upper` are absolute limits (None when absent); angles are degrees.
    """

    feature: str
    quantity: str
    criterion: str
    nominal: float | None
    lower: float | None
    upper: float | None
    form: bool
    key: str

    @property
    def name(self) -> str:
        """``FEATURE.quantity``."""
        return f"{self.feature}.{self.quantity}"

    @property
    def tolerance(self) -> float:
        """The width of the tolerance zone (the upper limit for form)."""
        if self.lower is None:
            return float(self.upper)
        if self.upper is None:
            return math.inf
        return float(self.upper - self.lower)


@dataclass(frozen=True)
class InspectFeature:
    """A feature to inspect (``[[inspect]]``), with its geometry in the part frame."""

    name: str
    kind: str
    surface: str  # the part feature ("bore") or block face ("block.top")
    part_feature: str
    face: str | None
    criterion: str
    size_criterion: str
    depth: float
    layout: str
    margin: float
    points: int | None
    characteristics: tuple[Characteristic, ...]
    geometry: dict
    key: str

    @property
    def surfaces(self) -> tuple[str, ...]:
        """The part surfaces this feature's points lie on."""
        if self.kind == "rectangle":
            return tuple(f"{self.part_feature}.{f}" for f in SIDE_FACES)
        return (self.surface,)


@dataclass(frozen=True)
class LotSpec:
    """``[lot]``: how many parts of a lot to inspect, and how to decide the lot."""

    method: str
    aql: float
    ltpd: float | None
    producer_risk: float
    consumer_risk: float
    sample_size: int | None
    size: int | None
    oc: str
    characteristic: str | None
    limit: str | None


@dataclass(frozen=True, eq=False)
class Design:
    """A validated design file.

    Attributes
    ----------
    path : pathlib.Path or None
        The file read.
    units : str
        ``"inch"`` or ``"mm"``.
    part : dict
        The run-file part of the file (the keys ``docs/simulator.md`` describes).
    datum : str
        The block whose top, front and left faces align the part.
    clearance : float
        Height above the datum's top face for moves between features.
    inspect : tuple of InspectFeature
        The features to inspect.
    defect_rate : float
        beta, the share of parts the process makes with a defect.
    defects : tuple of DefectSpec
        The smallest defect of each feature that may carry one.
    surfaces : dict of str to SurfaceProcess
        Part-to-part deviations of inspected surfaces.
    accept_rate, detection_probability : float or None
        The reliability required: alpha (with beta), or a detection probability.
    runs : int
        Monte Carlo runs of the plan's uncertainty study.
    coverage_factor : float
        k, with U = k u.
    extra_uncertainty : float
        A standard uncertainty the simulation does not model, added in quadrature.
    include_bias : bool
        Whether the task's simulated bias enters the uncertainty in quadrature.
    not_proven : str
        ``"reject"`` or ``"accept"``: what happens to a part whose conformance is not
        proven either way (ISO 14253-1).
    lot : LotSpec
        The sampling plan's specification.
    seed : int
        The root of every random draw of the plan and of the lots.
    probe_radius, probe_noise : float
        From ``[probe]``.
    """

    path: Path | None
    units: str
    part: dict
    datum: str
    clearance: float
    inspect: tuple[InspectFeature, ...]
    defect_rate: float
    defects: tuple[DefectSpec, ...]
    surfaces: dict
    accept_rate: float | None
    detection_probability: float | None
    runs: int
    coverage_factor: float
    extra_uncertainty: float
    include_bias: bool
    not_proven: str
    lot: LotSpec
    seed: int
    probe_radius: float
    probe_noise: float
    description: str = ""
    data: dict = field(default_factory=dict, repr=False)

    @property
    def characteristics(self) -> tuple[Characteristic, ...]:
        """Every toleranced characteristic, feature by feature."""
        return tuple(c for f in self.inspect for c in f.characteristics)

    def feature(self, name: str) -> InspectFeature:
        """The inspected feature called `name`."""
        for f in self.inspect:
            if f.name == name:
                return f
        raise InvalidInputError(f"name ({name!r}) must be one of the inspected features: "
                                f"{', '.join(f.name for f in self.inspect)}.")

    def defect_of(self, name: str) -> DefectSpec | None:
        """The defect spec of feature `name`, if any."""
        return next((d for d in self.defects if d.inspect == name), None)

    def with_seed(self, seed: int) -> Design:
        """The same design with another root seed."""
        import dataclasses

        return dataclasses.replace(self, seed=int(seed))
