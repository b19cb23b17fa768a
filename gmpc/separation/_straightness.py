"""Straightness of a separated profile, by least squares and minimum zone, with uncertainty."""

from __future__ import annotations

import numpy as np

from ._results import Straightness

__all__ = ["evaluate_straightness", "straightness_values", "has_minimum_zone"]


def has_minimum_zone() -> bool:
    """Whether gmpc.fit_line offers ``method="minimum_zone"``."""
    from ..geometry import methods

    return "minimum_zone" in methods("line")


def straightness_values(positions: np.ndarray, profile: np.ndarray, *,
                        minimum_zone: bool) -> tuple[float, float | None]:
    """(least-squares, minimum-zone) straightness of the points (positions, profile)."""
    from ..geometry import fit_line

    pts = np.column_stack([positions, profile])
    ls = float(fit_line(pts, method="least_squares").form_error)
    mz = float(fit_line(pts, method="minimum_zone").form_error) if minimum_zone else None
    return ls, mz


def evaluate_straightness(positions, profile, factor, kb_factor, *, determined, draws, rng):
    """Straightness values and their Monte Carlo uncertainty.

    The profile's uncertainty is ``factor @ z (+ kb_factor w)`` with standard normal z
    and w. Straightness is not linear in the profile (it is a peak-to-valley), so the
    uncertainty is propagated by Monte Carlo (GUM Supplement 1) rather than by a
    derivative.
    """
    if not determined:
        return Straightness(least_squares=None, minimum_zone=None,
                            method="not determined: the profile is known only up to "
                                   "shapes the readings cannot see")
    mz_ok = has_minimum_zone()
    ls, mz = straightness_values(positions, profile, minimum_zone=mz_ok)
    if factor is None or draws <= 0:
        return Straightness(least_squares=ls, minimum_zone=mz,
                            method="no uncertainty (no covariance)" if factor is None
                            else "no uncertainty requested")
    gen = np.random.default_rng(rng)
    z = gen.standard_normal((factor.shape[1], draws))
    sample = profile[:, None] + factor @ z
    if kb_factor is not None:
        sample += np.outer(kb_factor, gen.standard_normal(draws))
    ls_d = np.empty(draws)
    mz_d = np.empty(draws) if mz_ok else None
    for k in range(draws):
        a, b = straightness_values(positions, sample[:, k], minimum_zone=mz_ok)
        ls_d[k] = a
        if mz_ok:
            mz_d[k] = b

    def summary(value, d):
        if d is None:
            return None, None
        # Basic (reverse-percentile) bootstrap interval: the spread of the draws around
        # the estimate mirrors the estimate's spread around the truth, which corrects
        # the upward bias of a peak-to-valley of noisy values.
        lo, hi = np.quantile(d, [0.025, 0.975])
        interval = (max(0.0, 2 * value - hi), max(0.0, 2 * value - lo))
        return float(np.std(d, ddof=1)), (float(interval[0]), float(interval[1]))

    ls_u, ls_i = summary(ls, ls_d)
    mz_u, mz_i = summary(mz, mz_d) if mz_ok else (None, None)
    return Straightness(least_squares=ls, minimum_zone=mz, least_squares_u=ls_u,
                        minimum_zone_u=mz_u, least_squares_interval=ls_i,
                        minimum_zone_interval=mz_i,
                        method="Monte Carlo propagation of the profile covariance, "
                               "basic bootstrap 95 % interval", draws=int(draws))
