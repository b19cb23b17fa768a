"""Three-probe straightness error separation (ADMsys) and classical baselines."""

from ._model import (
    ErrorModel,
    coefficient_matrix,
    model_readings,
    readings_vector,
    unknown_labels,
    unknown_layout,
)
from ._readings import ThreeProbeReadings, make_readings, read_readings, write_readings
from ._results import BaselineProfile, KbCalibration, SeparationResult, Straightness
from ._separate import calibrate_kb, separate

__all__ = [
    "ErrorModel",
    "coefficient_matrix",
    "readings_vector",
    "unknown_layout",
    "unknown_labels",
    "model_readings",
    "ThreeProbeReadings",
    "make_readings",
    "read_readings",
    "write_readings",
    "separate",
    "calibrate_kb",
    "SeparationResult",
    "Straightness",
    "KbCalibration",
    "BaselineProfile",
]
