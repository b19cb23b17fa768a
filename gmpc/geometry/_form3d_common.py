"""Shared set-up and certification steps of the 3-D Chebyshev-type fits."""

from __future__ import annotations

import math

import numpy as np

from .._results import Contact
from .._validation import check_positive
from ..errors import ConvergenceError, InvalidInputError
from ._form3d_local import LocalSolution

__all__ = ["REFERENCE_POINTS", "subsample", "region_radius", "contacts_of", "NOT_SHARP",
           "covered_note",
           "working_subset", "roles", "candidates"]

# The reference feature (least squares) is fitted to at most this many points, evenly
# spread through the input: it only centres the feasible region.
REFERENCE_POINTS = 1024
DEFAULT_OFFSET = 0.2  # default max_offset, as a fraction of the reference radius


def subsample(points: np.ndarray, cap: int = REFERENCE_POINTS) -> np.ndarray:
    n = points.shape[0]
    if n <= cap:
        return points
    return points[np.linspace(0, n - 1, cap).astype(int)]


def region_radius(max_offset, radius: float, what: str) -> float:
    """The region's radius in input units: `max_offset`, or 0.2 of `radius`."""
    if max_offset is None:
        return DEFAULT_OFFSET * radius
    if isinstance(max_offset, bool):
        raise InvalidInputError(f"max_offset must be a positive length, got {max_offset!r}.")
    try:
        value = float(max_offset)
    except (TypeError, ValueError):
        raise InvalidInputError(
            f"max_offset must be a positive length, got {max_offset!r}.") from None
    check_positive(value, name="max_offset")
    if not math.isfinite(value):
        raise InvalidInputError(f"max_offset must be finite, got {max_offset!r}.")
    return value


def roles(sol: LocalSolution, tol: float = 0.0) -> list[tuple[int, str]]:
    """The contacts with their roles; with `tol`, also the points tied with them.

    Points within `tol` of a surface the solution touches define it as much as the
    solver's contacts do (data on the zone's boundary), and the certificate uses them:
    at most 64 per surface are listed, spread through the input.
    """
    from ._minzone_core import spread_subset

    out, inn = sol.outer, sol.inner
    if tol > 0.0:
        if out.size:
            ties = spread_subset(np.flatnonzero(sol.r >= sol.r_out - tol))
            out = np.concatenate([out, np.setdiff1d(ties, out)])
        if inn.size:
            ties = spread_subset(np.flatnonzero(sol.r <= sol.r_in + tol))
            inn = np.concatenate([inn, np.setdiff1d(ties, inn)])
    return [(int(i), "outer") for i in out] + [(int(i), "inner") for i in inn]


def contacts_of(pairs, dev: np.ndarray) -> tuple[Contact, ...]:
    return tuple(Contact(index=int(i), role=role, deviation=float(dev[i]))
                 for i, role in pairs)


def working_subset(r: np.ndarray, sol: LocalSolution, kind: str, k: int = 24) -> np.ndarray:
    """Contacts and the points nearest the zone's boundaries: the bounds' subset."""
    n = r.shape[0]
    parts = [sol.outer, sol.inner]
    if 2 * k >= n:
        return np.arange(n)
    if kind in ("mz", "mcc"):
        parts.append(np.argpartition(r, n - k)[n - k:])
    if kind in ("mz", "mic"):
        parts.append(np.argpartition(r, k)[:k])
    return np.unique(np.concatenate(parts).astype(int))


def candidates(sol: LocalSolution, kind: str, terms_fn, *, tol: float, k: int = 256):
    """(out, inn): (r, g, c, eta) of the contacts and the k points nearest each surface.

    Sorted by their offset eta from the surface, contacts first with eta = 0; points
    within `tol` of the surface count as contacts (ties: data on the zone's boundary).
    `terms_fn(idx)` gives (r, g, c) at the solution.
    """
    def side(contacts, offset):
        if not contacts.size:
            return (np.zeros(0), np.zeros((0, 1)), np.zeros(0), np.zeros(0))
        eta = np.maximum(offset, 0.0)
        eta[eta <= tol] = -1.0
        eta[contacts] = -1.0
        n = eta.shape[0]
        take = np.argpartition(eta, min(k, n - 1))[:min(k, n)] if n > k else np.arange(n)
        take = take[np.argsort(eta[take], kind="stable")]
        r, g, c = terms_fn(take)
        return r, g, c, np.maximum(eta[take], 0.0)

    out = side(sol.outer, sol.r_out - sol.r) if kind in ("mz", "mcc") else side(
        np.zeros(0, int), None)
    inn = side(sol.inner, sol.r - sol.r_in) if kind in ("mz", "mic") else side(
        np.zeros(0, int), None)
    return out, inn


def restart_limit_error(what: str) -> ConvergenceError:
    return ConvergenceError(f"the {what} search kept finding better local optima; "
                            "the data have no well-defined optimum near the reference.")


NOT_SHARP = ("not proved optimal: the optimality (KKT) conditions hold at the contacts, "
             "but they do not form a sharp vertex (too few contacts or a vanishing "
             "multiplier), so neither uniqueness nor global optimality was shown")


def covered_note(kappa: float, radius: float, what: str) -> str:
    """The note of a solution whose uniqueness ball covers the feasible region."""
    return (f"global in the feasible region: the contacts (sharpness {kappa:.3g}) and "
            f"their neighbours make it the only optimum among {what} within {radius:.3g} "
            "(input units) of it, which covers the region")

