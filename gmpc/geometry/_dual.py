"""Dual weights of a Chebyshev reference: the alternation test shared by the solvers.

For a reference of p + 1 points with signs s_i, the dual weights y solve
``sum(y_i s_i G_i) = 0``, ``sum(y) = 1``; the reference is dual feasible (its
contacts alternate) when every y_i >= 0.
"""

from __future__ import annotations

import numpy as np

__all__ = ["basis_matrix", "dual_weights", "is_dual_feasible"]


def basis_matrix(g: np.ndarray, sign: np.ndarray) -> np.ndarray:
    """Rows s_i G_i with a last column of ones: the reference's system matrix."""
    m, p = g.shape
    a = np.empty((m, p + 1))
    np.multiply(sign[:, None], g, out=a[:, :p])
    a[:, p] = 1.0
    return a


def dual_weights(g: np.ndarray, sign: np.ndarray) -> np.ndarray | None:
    """The dual weights y of the reference, or None if its matrix is singular."""
    a = basis_matrix(g, sign)
    rhs = np.zeros(a.shape[0])
    rhs[-1] = 1.0
    try:
        return np.linalg.solve(a.T, rhs)
    except np.linalg.LinAlgError:
        return None


def is_dual_feasible(g: np.ndarray, sign: np.ndarray) -> bool:
    """Whether the signed reference has non-negative dual weights (alternation)."""
    y = dual_weights(g, sign)
    return y is not None and bool(np.all(np.isfinite(y))) and bool(np.all(y >= -1e-12))
