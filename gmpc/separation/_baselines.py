"""Classical straightness separation methods, for comparison with the stacked model.

- **S3P**, sequential three points (Tanaka and Sato, 1986): integrate the second
  differences S_A - 2 S_B + S_C twice. A zero difference alpha (here -2 k_B) that is
  not corrected leaves a parabola of peak-to-valley |alpha| n^2 / 8 over n steps.
- **Two-probe** (Tanaka et al., 1981): integrate the first differences S_B - S_A. A zero
  difference only tilts the result (a line, harmless for straightness), but the pitch
  of the probing head is not separated: it is integrated into the profile.
- **Reversal** (Donaldson): one probe, the part measured in a normal and a reversed
  set-up. The profile is half the difference, the machine error half the sum, exact
  only if the machine repeats its motion between the two runs.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._validation import check_option, check_positive
from ..errors import InvalidInputError
from ._readings import ThreeProbeReadings, as_reading_array
from ._results import BaselineProfile

__all__ = ["s3p_profile", "two_probe_profile", "reversal_profile"]


def _line_free(profile: np.ndarray) -> np.ndarray:
    m = np.arange(profile.shape[0], dtype=float)
    x = np.column_stack([np.ones_like(m), m])
    return profile - x @ np.linalg.lstsq(x, profile, rcond=None)[0]


def _ls_straightness(profile: np.ndarray, spacing: float) -> float:
    from ..geometry import fit_line

    x = spacing * np.arange(profile.shape[0], dtype=float)
    return float(fit_line(np.column_stack([x, profile])).form_error)


def _normal_runs(readings: Any) -> np.ndarray:
    arr = as_reading_array(readings)
    if isinstance(readings, ThreeProbeReadings) and "reversed" in readings.setup:
        raise InvalidInputError(
            "readings for this baseline must all be normal set-ups; got reversed runs."
        )
    return arr


def s3p_profile(readings: Any, *, spacing: float, kb: float = 0.0) -> BaselineProfile:
    """Sequential three-point (S3P) reconstruction.

    The second differences of the readings, averaged over the runs and corrected by
    the assumed `kb`, are integrated twice from R_P0 = R_P1 = 0.

    Parameters
    ----------
    readings : ThreeProbeReadings or (M, N, 3) array_like
        Normal set-up readings of sensors A, B, C.
    spacing : float
        Sensor spacing L, in the readings' unit.
    kb : float
        The zero-adjustment error of sensor B assumed for the correction.

    Returns
    -------
    BaselineProfile
        The N + 2 profile values about their least-squares line.
    """
    arr = _normal_runs(readings)
    spacing = check_positive(spacing, name="spacing")
    d = (arr[:, :, 0] - 2.0 * arr[:, :, 1] + arr[:, :, 2]).mean(axis=0) + 2.0 * float(kb)
    n = d.shape[0]
    p = np.zeros(n + 2)
    for i in range(n):
        p[i + 2] = d[i] + 2.0 * p[i + 1] - p[i]
    p = _line_free(p)
    return BaselineProfile(
        method="s3p", profile=p, machine=None,
        straightness=_ls_straightness(p, spacing),
        notes=(f"k_B assumed {float(kb):g}; an error e in it adds a parabola of "
               "peak-to-valley |e| (N + 1)^2 / 4.",))


def two_probe_profile(readings: Any, *, spacing: float, sensors: str = "AB"
                      ) -> BaselineProfile:
    """Two-probe reconstruction from sensors A and B (or B and C) of three-probe readings.

    The first differences S_B - S_A (or S_C - S_B), averaged over the runs, are summed
    from R_P0 = 0 (or R_P1 = 0).

    Parameters
    ----------
    readings : ThreeProbeReadings or (M, N, 3) array_like
        Normal set-up readings.
    spacing : float
        Sensor spacing L, in the readings' unit.
    sensors : {"AB", "BC"}
        The two sensors used.

    Returns
    -------
    BaselineProfile
        N + 1 profile values (R_P0 .. R_PN for "AB", R_P1 .. R_P(N+1) for "BC") about
        their least-squares line.
    """
    arr = _normal_runs(readings)
    spacing = check_positive(spacing, name="spacing")
    pair = check_option(sensors, name="sensors", choices=("ab", "bc"))
    lo, hi = (0, 1) if pair == "ab" else (1, 2)
    diff = (arr[:, :, hi] - arr[:, :, lo]).mean(axis=0)
    p = _line_free(np.concatenate([[0.0], np.cumsum(diff)]))
    return BaselineProfile(
        method="two_probe", profile=p, machine=None,
        straightness=_ls_straightness(p, spacing),
        notes=("a zero difference between the two probes only tilts the profile; the "
               "pitch of the probing head is integrated into it.",))


def reversal_profile(normal: Any, reversed_: Any, *, spacing: float) -> BaselineProfile:
    """Reversal: profile and machine error from one probe in two set-ups.

    Parameters
    ----------
    normal, reversed_ : (n,) array_like
        The probe's readings along the part in the normal and the reversed set-up,
        at the same positions.
    spacing : float
        Distance between positions, in the readings' unit.

    Returns
    -------
    BaselineProfile
        ``profile = (normal - reversed) / 2`` about its least-squares line, and
        ``machine = (normal + reversed) / 2``.
    """
    a = np.array(normal, dtype=float)
    b = np.array(reversed_, dtype=float)
    if a.ndim != 1 or a.shape != b.shape or a.shape[0] < 2:
        raise InvalidInputError(
            f"normal and reversed_ must be 1-D with the same length (at least 2), got "
            f"shapes {a.shape} and {b.shape}."
        )
    if not (np.isfinite(a).all() and np.isfinite(b).all()):
        raise InvalidInputError("normal and reversed_ readings must be finite.")
    spacing = check_positive(spacing, name="spacing")
    p = _line_free(0.5 * (a - b))
    return BaselineProfile(
        method="reversal", profile=p, machine=0.5 * (a + b),
        straightness=_ls_straightness(p, spacing),
        notes=("exact only if the machine repeats its motion between the two set-ups; "
               "half the difference of its two motions enters the profile.",))
