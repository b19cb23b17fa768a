"""gmpc: CMM inspection planning, form-tolerance evaluation and statistical acceptance.

The top level holds the names most users need. Subpackages own one concern each:

- :mod:`gmpc.geometry`: least-squares and other fits, rectangles, angles, distances;
- :mod:`gmpc.io`: reading point files and tables;
- :mod:`gmpc.separation`: three-probe straightness error separation (ADMsys);
- :mod:`gmpc.errors`: the exception and warning hierarchy.
"""

from importlib.metadata import PackageNotFoundError, version

from . import errors
from ._results import Contact
from .errors import (
    ConvergenceError,
    DegenerateGeometryError,
    GmpcError,
    InvalidInputError,
)
from .geometry import (
    CircleFit,
    CylinderFit,
    LineFit,
    PlaneFit,
    RectangleResult,
    SphereFit,
    angle_between,
    chebyshev_lp,
    distance_between_lines,
    distance_point_line,
    distance_point_plane,
    distance_point_point,
    evaluate_rectangle,
    fit_circle,
    fit_cylinder,
    fit_line,
    fit_plane,
    fit_sphere,
    intersect_lines,
    level_heights,
    solve_chebyshev_lp,
)
from .separation import SeparationResult, separate, simulate_admsys

try:
    __version__ = version("gmpc")
except PackageNotFoundError:  # running from a source tree
    __version__ = "0.1.0"

__all__ = [
    "__version__",
    "errors",
    "GmpcError",
    "InvalidInputError",
    "DegenerateGeometryError",
    "ConvergenceError",
    "Contact",
    "fit_line",
    "fit_plane",
    "fit_circle",
    "fit_sphere",
    "fit_cylinder",
    "LineFit",
    "PlaneFit",
    "CircleFit",
    "SphereFit",
    "CylinderFit",
    "evaluate_rectangle",
    "RectangleResult",
    "angle_between",
    "distance_point_point",
    "distance_point_line",
    "distance_point_plane",
    "distance_between_lines",
    "intersect_lines",
    "chebyshev_lp",
    "solve_chebyshev_lp",
    "level_heights",
    "separate",
    "SeparationResult",
    "simulate_admsys",
]
