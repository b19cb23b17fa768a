"""Structured, rank-revealing least squares for the stacked ADMsys system [C]{P} = {S}.

[C] (Eq. 16) is large and sparse, but it has two exact structures that orthogonal
transformations can use without changing any least-squares answer:

1. **Runs.** Every parameter group is either shared by all runs (pattern ``1_M``),
   carried once per run (``I_M``), or, for the profile, seen with the set-up sign
   ``s_j`` (pattern ``s``). Rotating the M runs by an orthogonal matrix U whose first
   column is ``1/sqrt(M)`` and whose second (when set-ups are mixed) is along
   ``s - mean(s)`` sends the shared groups and the profile into the first one or two
   rotated runs (the *core*). Every other rotated run holds only its own per-run
   parameters: M - c identical small problems that share one factorisation.
2. **Positions.** The robot error R_Ri and the pitch delta_i touch only the readings
   taken at position i. Projecting those readings onto the orthogonal complement Z of
   their columns (for one run, Z = [1, -2, 1] / sqrt(6): the second difference) removes
   them exactly; they are recovered afterwards from the projected-out part.

What is left is a dense *reduced problem* in the profile and a few global parameters
(N + 2 + a handful of columns), solved by SVD. The rank of [C] is the sum of the ranks
found on the way, and its null space is the lift of the reduced problems' null spaces.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["run_rotation", "BlockProblem", "SvdSolve", "svd_solve", "fix_gauges",
           "Column", "LocalColumn"]

_EPS = np.finfo(float).eps


def run_rotation(signs: np.ndarray) -> tuple[np.ndarray, int]:
    """Orthogonal U (M x M) and the core size c (1, or 2 with mixed set-ups).

    Column 0 is 1/sqrt(M); with mixed set-ups column 1 is along s - mean(s). Then
    ``U.T @ ones`` and ``U.T @ s`` vanish outside the first c entries.
    """
    m = signs.shape[0]
    first = np.ones(m) / np.sqrt(m)
    centred = signs - signs.mean()
    basis = [first]
    if np.abs(centred).max() > 0.5:
        basis.append(centred / np.linalg.norm(centred))
    core = len(basis)
    start = np.column_stack(basis)
    # QR of [start | I]: the first `core` columns of Q span `start` (they equal it up to
    # sign, start being orthonormal), the others complete the basis.
    q, _ = np.linalg.qr(np.column_stack([start, np.eye(m)]))
    return np.column_stack([start, q[:, core:m]]), core


@dataclass
class Column:
    """A global column of a block: a per-position, per-sensor pattern times run weights.

    ``pattern`` has shape (N, 3) (position, sensor A/B/C); ``weights`` has one entry per
    run of the block.
    """

    label: str
    group: str
    pattern: np.ndarray
    weights: np.ndarray


@dataclass
class LocalColumn:
    """A column that lives at one position: pattern over sensors (3,) times run weights."""

    label: str
    group: str
    pattern: np.ndarray
    weights: np.ndarray


@dataclass
class BlockProblem:
    """One block of the rotated system after the positions' local unknowns are removed.

    The block holds ``c`` rotated runs. Its unknowns are the profile (when
    ``profile_weights`` is given), the global columns and, per position, the local
    columns (robot error, pitch). ``reduced`` and ``reduced_rhs`` are the projected
    problem in the profile and the globals only.
    """

    n_positions: int
    profile_weights: np.ndarray | None
    globals_: list[Column]
    locals_: list[LocalColumn]
    rhs: np.ndarray  # (N, c, 3, nrhs)
    z: np.ndarray = field(init=False)
    local_rank: int = field(init=False)
    local_pinv: np.ndarray = field(init=False)
    reduced: np.ndarray = field(init=False)
    reduced_rhs: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        n = self.n_positions
        c = self.rhs.shape[1]
        nl = len(self.locals_)
        lmat = np.zeros((3 * c, nl))
        for j, col in enumerate(self.locals_):
            lmat[:, j] = np.outer(col.weights, col.pattern).ravel()
        if nl:
            u, s, vt = np.linalg.svd(lmat)
            r = int((s > 3 * c * _EPS * max(s.max(), 1.0) * 16).sum())
            self.z = u[:, r:]
            self.local_pinv = vt[:r].T @ (u[:, :r].T / s[:r, None])
        else:
            r = 0
            self.z = np.eye(3 * c)
            self.local_pinv = np.zeros((0, 3 * c))
        self.local_rank = r
        mz = self.z.shape[1]
        n_p = self.n_profile
        ng = len(self.globals_)
        a = np.zeros((n, mz, n_p + ng))
        if n_p:
            pc = self._profile_pattern()  # (3c, 3)
            zp = self.z.T @ pc  # (mz, 3)
            idx = np.arange(n)
            for q in range(3):
                a[idx, :, idx + q] = zp[:, q]
        if ng:
            g = self._global_tensor()  # (N, 3c, ng)
            a[:, :, n_p:] = np.einsum("kz,nkg->nzg", self.z, g)
        self.reduced = a.reshape(n * mz, n_p + ng)
        y = self.rhs.reshape(n, 3 * c, -1)
        self.reduced_rhs = np.einsum("kz,nkr->nzr", self.z, y).reshape(n * mz, -1)

    @property
    def column_scale(self) -> float:
        """Largest 2-norm of a column of the block before the projection."""
        n = self.n_positions
        norms = [0.0]
        if self.n_profile:
            norms.append(float(np.linalg.norm(self.profile_weights)) * 3 ** 0.5)
        for col in self.globals_:
            norms.append(float(np.linalg.norm(col.weights) * np.linalg.norm(col.pattern)))
        return max(norms) if n else 0.0

    @property
    def n_profile(self) -> int:
        """N + 2 if the block carries the profile, else 0."""
        return 0 if self.profile_weights is None else self.n_positions + 2

    @property
    def n_reduced(self) -> int:
        """Columns of the reduced problem."""
        return self.n_profile + len(self.globals_)

    def _profile_pattern(self) -> np.ndarray:
        c = self.rhs.shape[1]
        pc = np.zeros((3 * c, 3))
        for r in range(c):
            for q in range(3):
                pc[3 * r + q, q] = self.profile_weights[r]
        return pc

    def _global_tensor(self) -> np.ndarray:
        n, c = self.n_positions, self.rhs.shape[1]
        g = np.zeros((n, c, 3, len(self.globals_)))
        for j, col in enumerate(self.globals_):
            g[:, :, :, j] = col.weights[None, :, None] * col.pattern[:, None, :]
        return g.reshape(n, 3 * c, -1)

    def column_full(self, values: np.ndarray) -> np.ndarray:
        """Readings (N, c, 3, nrhs) produced by reduced unknowns `values` (n_reduced, nrhs)."""
        n, c = self.n_positions, self.rhs.shape[1]
        if values.ndim == 1:
            values = values[:, None]
        out = np.zeros((n, 3 * c, values.shape[1]))
        n_p = self.n_profile
        if n_p:
            pc = self._profile_pattern()
            p = values[:n_p]
            window = np.stack([p[q: q + n] for q in range(3)], axis=1)  # (N, 3, nrhs)
            out += np.einsum("kq,nqr->nkr", pc, window)
        if self.globals_:
            out += np.einsum("nkg,gr->nkr", self._global_tensor(), values[n_p:])
        return out.reshape(n, c, 3, -1)

    def locals_from(self, values: np.ndarray, rhs: np.ndarray | None = None) -> np.ndarray:
        """Least-squares local unknowns (N, n_local, nrhs) given the reduced unknowns.

        With ``rhs=None`` the block's own readings are used; pass zeros to lift a null
        vector.
        """
        n, c = self.n_positions, self.rhs.shape[1]
        y = self.rhs if rhs is None else rhs
        resid = (y.reshape(n, c, 3, -1) - self.column_full(values)).reshape(n, 3 * c, -1)
        return np.einsum("lk,nkr->nlr", self.local_pinv, resid)


@dataclass
class SvdSolve:
    """SVD of a reduced problem: rank, minimum-norm solutions, null space."""

    rank: int
    singular_values: np.ndarray
    u: np.ndarray  # (m, r)
    s: np.ndarray  # (r,)
    v: np.ndarray  # (n, r)
    null: np.ndarray  # (n, n - r), orthonormal
    x: np.ndarray  # (n, nrhs) minimum-norm least-squares solutions
    rss: np.ndarray  # (nrhs,) residual sums of squares

    @property
    def condition(self) -> float:
        """sigma_max / sigma_min over the retained singular values (inf if rank 0)."""
        return float(self.s[0] / self.s[-1]) if self.rank else float("inf")

    def pinv_apply(self, y: np.ndarray) -> np.ndarray:
        """A^+ y."""
        return self.v @ ((self.u.T @ y) / self.s[:, None])

    def gram_pinv(self, x: np.ndarray) -> np.ndarray:
        """(A^T A)^+ x."""
        return self.v @ ((self.v.T @ x) / (self.s ** 2)[:, None])


def svd_solve(a: np.ndarray, y: np.ndarray, *, scale: float = 0.0) -> SvdSolve:
    """Rank-revealing least squares by SVD.

    The rank tolerance is ``max(m, n) eps max(sigma_max, scale)``. Pass as `scale` the
    size of the columns before any projection: a column that a projection reduced to
    rounding noise must count as zero even when every column did.
    """
    m, n = a.shape
    y = y.reshape(m, -1)
    if n == 0:
        return SvdSolve(0, np.zeros(0), np.zeros((m, 0)), np.zeros(0), np.zeros((0, 0)),
                        np.zeros((0, 0)), np.zeros((0, y.shape[1])),
                        np.einsum("ij,ij->j", y, y))
    if m < n:  # pad so that the economic SVD returns the whole right basis
        a_full = np.vstack([a, np.zeros((n - m, n))])
    else:
        a_full = a
    u, s, vt = np.linalg.svd(a_full, full_matrices=False)
    u = u[:m]
    tol = max(m, n) * _EPS * max(s[0] if s.size else 0.0, scale)
    r = int((s > tol).sum())
    ur, sr, vr = u[:, :r], s[:r], vt[:r].T
    x = vr @ ((ur.T @ y) / sr[:, None]) if r else np.zeros((n, y.shape[1]))
    resid = y - a @ x
    return SvdSolve(rank=r, singular_values=s, u=ur, s=sr, v=vr, null=vt[r:].T, x=x,
                    rss=np.einsum("ij,ij->j", resid, resid))


def fix_gauges(x: np.ndarray, null: np.ndarray, selectors: list[np.ndarray]
               ) -> tuple[np.ndarray, np.ndarray, list[int]]:
    """Move `x` along the null space so that each selector in turn is as small as possible.

    Parameters
    ----------
    x : (n, nrhs)
        Least-squares solutions, orthogonal to `null`.
    null : (n, d)
        Orthonormal null-space basis.
    selectors : list of (p_k, n) arrays
        In priority order: the first is minimised over the whole null space, the next
        over what the first left free, and so on. What is still free at the end is
        left at its minimum-norm value.

    Returns
    -------
    x : (n, nrhs)
        The gauge-fixed solutions (every one still a least-squares solution).
    remaining : (n, d')
        The null directions no selector fixed.
    fixed : list of int
        How many null directions each selector fixed.
    """
    fixed = []
    x = x.copy()
    for g in selectors:
        if null.shape[1] == 0:
            fixed.append(0)
            continue
        gn = g @ null
        u, s, vt = np.linalg.svd(gn, full_matrices=True)
        tol = 1e-9 * max(1.0, float(s.max()) if s.size else 0.0)
        r = int((s > tol).sum())
        if r:
            c = -vt[:r].T @ ((u[:, :r].T @ (g @ x)) / s[:r, None])
            x = x + null @ c
        fixed.append(r)
        null = null @ vt[r:].T
    return x, null, fixed
