"""Inspection planning: how many points, where, and what they are sure to find.

- :func:`plan_points`: the number of hits that finds the smallest defect with a given
  probability (the thesis's error-cone rule, §3.1.2, for circles, lines and planes, with
  defect depth against probe noise);
- :func:`detection_probability`: the exact probability for a layout or for given hits;
- :func:`filter_rule_points`: the alternative rule of 7 points per filter cut-off;
- :func:`simulate_detection` and :func:`compare_with_simulation`: the Monte Carlo check,
  with pluggable samplers and measures (for example a simulated CMM);
- layouts for part programs: :func:`arc_angles`, :func:`circle_points`,
  :func:`line_positions`, :func:`line_points`, :func:`grid_points`,
  :func:`face_points`, :func:`hammersley`, :func:`halton`.
"""

from ._detection import detection_probability
from ._layouts import (
    arc_angles,
    circle_points,
    face_points,
    grid_points,
    halton,
    hammersley,
    line_points,
    line_positions,
)
from ._montecarlo import (
    Defects,
    DetectionCheck,
    SimulationComparison,
    compare_with_simulation,
    per_trial,
    simulate_detection,
)
from ._plan import FilterPlan, PointPlan, filter_rule_points, plan_points

__all__ = [
    "plan_points",
    "PointPlan",
    "detection_probability",
    "filter_rule_points",
    "FilterPlan",
    "simulate_detection",
    "DetectionCheck",
    "compare_with_simulation",
    "SimulationComparison",
    "Defects",
    "per_trial",
    "arc_angles",
    "circle_points",
    "line_positions",
    "line_points",
    "grid_points",
    "face_points",
    "hammersley",
    "halton",
]
