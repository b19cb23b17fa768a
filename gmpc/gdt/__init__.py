"""Geometrical tolerances that refer to datums (ISO 1101, ISO 5459, ASME Y14.5).

- :func:`datum_feature` and :func:`datum_frame`: datums established by ISO 5459's
  associations (the constrained minimax plane outside the material, the maximum
  inscribed cylinder of a hole, the minimum circumscribed one of a shaft) and the
  coordinate system of a datum reference frame; :func:`frame_from_datums`, the frame
  built from datums already established (the one frame builder: ``datum_frame`` and the
  interpreters' alignments use it); :func:`width_datum`, the median plane of a tab's
  two opposite faces;
- :func:`parallelism`, :func:`perpendicularity`, :func:`angularity`: orientation;
- :func:`position`, :func:`coaxiality`, :func:`concentricity`, :func:`symmetry`:
  location;
- :func:`profile_surface`, :func:`profile_line`: profile against an analytic nominal or
  a triangle mesh;
- :func:`evaluate_callouts`: every feature control frame of a TOML file (``gmpc gdt``).

Each tolerance returns a :class:`ToleranceResult` with its value (the size of the
smallest zone of the required shape, orientation and location), the zone, its
contacts and, given a tolerance, an ISO 14253-1 decision.
"""

from ._callouts import CalloutReport, evaluate_callouts
from ._construct import frame_from_datums
from ._datums import datum_feature
from ._frame import datum_frame
from ._location import coaxiality, concentricity, symmetry
from ._nominal import NominalCylinder, NominalPlane, NominalSphere
from ._orientation import angularity, parallelism, perpendicularity
from ._position import PatternResult, position, position_pattern
from ._profile import profile_line, profile_surface
from ._results import Datum, DatumFeature, DatumFrame, ToleranceResult, Zone
from ._width import width_datum

__all__ = [
    "datum_feature",
    "datum_frame",
    "frame_from_datums",
    "datum",
    "width_datum",
    "parallelism",
    "perpendicularity",
    "angularity",
    "position",
    "position_pattern",
    "PatternResult",
    "coaxiality",
    "concentricity",
    "symmetry",
    "profile_surface",
    "profile_line",
    "NominalPlane",
    "NominalCylinder",
    "NominalSphere",
    "evaluate_callouts",
    "CalloutReport",
    "DatumFeature",
    "Datum",
    "DatumFrame",
    "Zone",
    "ToleranceResult",
]


def datum(points, *, label: str, feature: str = "plane", **options) -> Datum:
    """Establish a single datum (as a primary): ``datum_frame(datum_feature(...)).primary``.

    Takes the parameters of :func:`datum_feature`.
    """
    return datum_frame(datum_feature(points, label=label, feature=feature,
                                     **options)).primary
