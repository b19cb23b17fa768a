"""Uncertainty of form results computed from indirect data: electronic-level flatness.

Seed 001 measures a granite plate with an electronic level: angle readings along each
generator and along the line through the generators' origins, turned into heights by
its Eqs. 18 and 19 (:func:`gmpc.geometry.level_heights`). The flatness is then the
Chebyshev (minimum-zone) width 2h of the seed's LP, or the peak-to-valley about the
least-squares plane. Its Table 5 gives expanded uncertainties of 1.28 um (Chebyshev) and
2.16 um (least squares), a ratio of 1.69.

Both flatness values are functions of the readings, so their uncertainty follows by
the GUM's law of propagation (first order, readings independent) and by Monte Carlo
(GUM Supplement 1):

- minimum zone: h is the optimum of the seed's LP, whose equality rows carry the
  heights as right-hand sides, so dh/dz_i is the dual value of row i (non-zero only at
  the contacts, where s_i (z_i - g_i a) = h);
- least squares: F = e_max - e_min with e = (I - H) z, so each height acts through the
  residuals of the fitted plane: grad F = (I - H)(d_max - d_min);
- each height is a cumulative sum of b sin(reading), so a reading's sensitivity is the
  sum of the height sensitivities of every point downstream of it.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

from .._results import Result, result
from .._validation import check_int, check_nonnegative, check_positive
from ..errors import InvalidInputError

__all__ = ["LevelFlatnessUncertainty", "level_flatness_uncertainty", "level_readings"]

_NO_DICT = {"dict": False}


@result
class LevelFlatnessUncertainty(Result):
    """Minimum-zone and least-squares flatness from level readings, with uncertainties.

    Attributes
    ----------
    minimum_zone, least_squares : float
        The flatness by the seed's Chebyshev LP (2h) and about the least-squares plane
        (vertical deviations, as the seed's LSM).
    u_mz_gum, u_ls_gum : float
        Standard uncertainties by the GUM's first-order propagation.
    u_mz_mc, u_ls_mc : float
        Standard uncertainties by Monte Carlo.
    mc_runs : int
        Monte Carlo runs.
    coverage_factor : float
        k for the expanded uncertainties.
    contacts : int
        Points of the minimum-zone reference (4 for flatness, de la Vallee Poussin).
    mz_sensitivity_norm, ls_sensitivity_norm : float
        Euclidean norms of the sensitivities to the heights (per unit height).
    """

    minimum_zone: float
    least_squares: float
    u_mz_gum: float
    u_ls_gum: float
    u_mz_mc: float
    u_ls_mc: float
    mc_runs: int
    coverage_factor: float
    contacts: int
    mz_sensitivity_norm: float
    ls_sensitivity_norm: float
    mz_mc_mean: float = 0.0
    ls_mc_mean: float = 0.0
    sensitivities: dict = dataclasses.field(default_factory=dict, repr=False,
                                            metadata=_NO_DICT)

    _extra_dict = ("ratio_gum", "ratio_mc", "U_mz_gum", "U_ls_gum", "U_mz_mc", "U_ls_mc")

    @property
    def ratio_gum(self) -> float:
        """u_LS / u_MZ by the GUM (the seed's Table 5 prints 1.69)."""
        return self.u_ls_gum / self.u_mz_gum

    @property
    def ratio_mc(self) -> float:
        """u_LS / u_MZ by Monte Carlo."""
        return self.u_ls_mc / self.u_mz_mc

    @property
    def U_mz_gum(self) -> float:  # noqa: N802 - U is the GUM's symbol
        """K u_MZ (GUM)."""
        return self.coverage_factor * self.u_mz_gum

    @property
    def U_ls_gum(self) -> float:  # noqa: N802
        """K u_LS (GUM)."""
        return self.coverage_factor * self.u_ls_gum

    @property
    def U_mz_mc(self) -> float:  # noqa: N802
        """K u_MZ (Monte Carlo)."""
        return self.coverage_factor * self.u_mz_mc

    @property
    def U_ls_mc(self) -> float:  # noqa: N802
        """K u_LS (Monte Carlo)."""
        return self.coverage_factor * self.u_ls_mc


def level_readings(z: Any, *, base: float) -> tuple[np.ndarray, np.ndarray]:
    """The level readings (alpha, beta) that Eqs. 18 and 19 turn into the grid `z`.

    The inverse of :func:`gmpc.geometry.level_heights`: alpha[s, t-1] =
    asin((z[s, t] - z[s, t-1])/b) along each generator s, beta[s-1] =
    asin((z[s, 0] - z[s-1, 0])/b) along the line through the origins. z[0, 0] is the
    reference and must be 0.
    """
    b = check_positive(base, name="base")
    arr = np.array(z, dtype=float)
    if arr.ndim != 2 or min(arr.shape) < 2:
        raise InvalidInputError(f"z must be a grid of at least 2 x 2 heights, got shape "
                                f"{arr.shape}.")
    steps = np.concatenate([np.diff(arr, axis=1).ravel(), np.diff(arr[:, 0])])
    if np.any(np.abs(steps) >= b):
        raise InvalidInputError("z rises by more than the base between neighbours; a level "
                                "reads angles below 90 degrees.")
    return np.arcsin(np.diff(arr, axis=1) / b), np.arcsin(np.diff(arr[:, 0]) / b)


def _flatness(z: np.ndarray, b: float, g: np.ndarray):
    from ..geometry import chebyshev_lp, solve_chebyshev_lp

    fit = solve_chebyshev_lp(chebyshev_lp(z, step=b))
    f = z.ravel(order="F")
    coef, *_ = np.linalg.lstsq(g, f, rcond=None)
    e = f - g @ coef
    return fit, float(e.max() - e.min()), e


def _mz_gradient(z: np.ndarray, b: float) -> np.ndarray:
    """d(2h)/dz: the duals of the LP's equality rows (the seed's Eq. 15), times 2."""
    from scipy.optimize import linprog

    from ..geometry import chebyshev_lp

    res = linprog(**chebyshev_lp(z, step=b).linprog_args(), method="highs")
    if res.status != 0:  # pragma: no cover - the LP is always feasible and bounded
        raise InvalidInputError(f"the Chebyshev LP failed: {res.message}")
    return 2.0 * np.asarray(res.eqlin.marginals, dtype=float)


def _reading_sensitivity(grad_z: np.ndarray, shape: tuple[int, int], alpha: np.ndarray,
                         beta: np.ndarray, b: float) -> tuple[np.ndarray, np.ndarray]:
    gz = grad_z.reshape(shape, order="F")
    # alpha[s, j] moves z[s, t] for every t > j; beta[k] moves every z[s, t] with s > k.
    down_t = np.cumsum(gz[:, ::-1], axis=1)[:, ::-1][:, 1:]
    down_s = np.cumsum(gz.sum(axis=1)[::-1])[::-1][1:]
    return down_t * b * np.cos(alpha), down_s * b * np.cos(beta)


def level_flatness_uncertainty(alpha: Any, beta: Any, *, base: float, u_angle: float,
                               u_base: float = 0.0, runs: int = 2000,
                               coverage_factor: float = 2.0,
                               rng: int | np.random.Generator | None = None
                               ) -> LevelFlatnessUncertainty:
    """Uncertainty of minimum-zone and least-squares flatness from level readings.

    Parameters
    ----------
    alpha, beta : array_like
        The readings in radians, as :func:`gmpc.geometry.level_heights` takes them:
        (m, n-1) along the m generators and (m-1,) along the line through their origins.
    base : float
        The level's base b, also the grid step.
    u_angle : float
        Standard uncertainty of one reading, radians (the readings independent).
    u_base : float
        Standard uncertainty of the base length.
    runs : int
        Monte Carlo runs (each solves the LP once).
    coverage_factor : float
        k of the expanded uncertainties.
    rng : int, Generator or None
        The Monte Carlo's randomness.

    Returns
    -------
    LevelFlatnessUncertainty
    """
    from ..geometry import level_heights

    b = check_positive(base, name="base")
    ua = check_nonnegative(u_angle, name="u_angle")
    ub = check_nonnegative(u_base, name="u_base")
    runs = check_int(runs, name="runs", minimum=2)
    k = check_positive(coverage_factor, name="coverage_factor")
    z = level_heights(alpha, beta, base=b)
    a = np.array(alpha, dtype=float)
    be = np.array(beta, dtype=float)
    m, n = z.shape
    s, t = np.meshgrid(np.arange(m), np.arange(n), indexing="ij")
    g = np.column_stack([np.ones(m * n), s.ravel(order="F") * b, t.ravel(order="F") * b])
    fit, ls, e = _flatness(z, b, g)
    mz = float(fit.form_error)
    grad_mz = _mz_gradient(z, b)
    h = g @ np.linalg.solve(g.T @ g, g.T)
    delta = np.zeros(m * n)
    delta[int(np.argmax(e))] += 1.0
    delta[int(np.argmin(e))] -= 1.0
    grad_ls = delta - h @ delta
    sens = {}
    u = {}
    for name, grad, value in (("mz", grad_mz, mz), ("ls", grad_ls, ls)):
        ca, cb = _reading_sensitivity(grad, (m, n), a, be, b)
        sens[name] = (ca, cb)
        # F is homogeneous of degree 1 in b at fixed angles: dF/db = F/b.
        u[name] = math.sqrt(ua**2 * (float(np.sum(ca**2)) + float(np.sum(cb**2)))
                            + (value / b * ub) ** 2)
    gen = np.random.default_rng(rng)
    mz_s = np.empty(runs)
    ls_s = np.empty(runs)
    for i in range(runs):
        bb = b + ub * float(gen.standard_normal()) if ub else b
        zz = level_heights(a + ua * gen.standard_normal(a.shape),
                           be + ua * gen.standard_normal(be.shape), base=bb)
        f_i, l_i, _ = _flatness(zz, bb, g if bb == b else g * [1.0, bb / b, bb / b])
        mz_s[i], ls_s[i] = f_i.form_error, l_i
    return LevelFlatnessUncertainty(
        minimum_zone=mz, least_squares=ls, u_mz_gum=u["mz"], u_ls_gum=u["ls"],
        u_mz_mc=float(np.std(mz_s, ddof=1)), u_ls_mc=float(np.std(ls_s, ddof=1)),
        mc_runs=runs, coverage_factor=k, contacts=len(fit.contacts),
        mz_sensitivity_norm=float(np.linalg.norm(grad_mz)),
        ls_sensitivity_norm=float(np.linalg.norm(grad_ls)),
        mz_mc_mean=float(mz_s.mean()), ls_mc_mean=float(ls_s.mean()), sensitivities=sens)
