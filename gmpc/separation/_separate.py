"""The separation: solve [C]{P} = {S} honestly, with its rank and null space in words."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._validation import check_int, check_nonnegative, check_positive
from ..errors import InvalidInputError
from ._linalg import BlockProblem, Column, LocalColumn, fix_gauges, run_rotation, svd_solve
from ._model import (
    coefficient_matrix,
    readings_vector,
    resolve_model,
    setup_signs,
    unknown_layout,
)
from ._readings import ThreeProbeReadings, as_reading_array
from ._results import KbCalibration, SeparationResult
from ._straightness import evaluate_straightness

__all__ = ["separate", "calibrate_kb"]

_LINE_GROUPS = ("CAP_AP", "CAR_AR")
# Backward error below which the least-squares optimality condition counts as met.
_CERTIFY = 1e-11
# |cos| between an undetermined profile shape and a parabola that names it a parabola.
_PARABOLA_COS = 1.0 - 1e-8


# --------------------------------------------------------------------------------------
# Building the blocks


def _patterns(n: int) -> dict[str, np.ndarray]:
    i = np.arange(1, n + 1, dtype=float)
    return {
        "CAP": np.ones((n, 3)),
        "AP": np.column_stack([i - 1, i, i + 1]),
        "CAR": np.ones((n, 3)),
        "AR": np.repeat((i - 1)[:, None], 3, axis=1),
        "kB": np.tile([0.0, 1.0, 0.0], (n, 1)),
    }


_LOCAL_PATTERN = {"RR": np.array([1.0, 1.0, 1.0]), "delta": np.array([-1.0, 0.0, 1.0])}
_GLOBAL_GROUPS = (("CAP_AP", ("CAP", "AP"), "h"), ("CAR_AR", ("CAR", "AR"), "s"),
                  ("kB", ("kB",), "v"))
_LOCAL_GROUPS = (("RR", "k"), ("delta", "t"))


@dataclass
class _Key:
    """Where a block column belongs: group, component, rotated run (None if shared)."""

    group: str
    component: int
    run: int | None


def _build_block(n, counts, m, rhs, *, core_runs, profile_weights, shared_weights,
                 line_weights):
    """A block over the rotated runs `core_runs` (or a per-run template if None)."""
    pats = _patterns(n)
    c = rhs.shape[1]
    globals_, keys = [], []
    for group, names, index in _GLOBAL_GROUPS:
        count = counts[index]
        if count == 0:
            continue
        if count == 1 and m > 1:
            if core_runs is None:
                continue  # shared groups live in the core only
            w = line_weights if group == "CAP_AP" else shared_weights
            for comp, name in enumerate(names):
                globals_.append(Column(name, group, pats[name], w))
                keys.append(_Key(group, comp, None))
        else:
            for r in range(c):
                w = np.zeros(c)
                w[r] = 1.0
                run = core_runs[r] if core_runs is not None else -1
                for comp, name in enumerate(names):
                    globals_.append(Column(f"{name}'{run}", group, pats[name], w))
                    keys.append(_Key(group, comp, run))
    locals_, lkeys = [], []
    for group, index in _LOCAL_GROUPS:
        count = counts[index]
        if count == 0:
            continue
        if count == 1 and m > 1:
            if core_runs is None:
                continue
            locals_.append(LocalColumn(group, group, _LOCAL_PATTERN[group], shared_weights))
            lkeys.append(_Key(group, 0, None))
        else:
            for r in range(c):
                w = np.zeros(c)
                w[r] = 1.0
                run = core_runs[r] if core_runs is not None else -1
                locals_.append(LocalColumn(f"{group}'{run}", group, _LOCAL_PATTERN[group], w))
                lkeys.append(_Key(group, 0, run))
    block = BlockProblem(n_positions=n, profile_weights=profile_weights,
                         globals_=globals_, locals_=locals_, rhs=rhs)
    return block, keys, lkeys


def _line_basis(n_p: int) -> np.ndarray:
    """Orthonormal rows spanning constants and lines over the profile points."""
    m = np.arange(n_p, dtype=float)
    q, _ = np.linalg.qr(np.column_stack([np.ones(n_p), m - m.mean()]))
    return q.T


def _parabola_direction(n_p: int) -> np.ndarray:
    m = np.arange(n_p, dtype=float)
    p = m ** 2
    basis = _line_basis(n_p)
    p = p - basis.T @ (basis @ p)
    return p / np.linalg.norm(p)


# --------------------------------------------------------------------------------------
# Inputs


def _readings_and_setup(readings, setup):
    if isinstance(readings, ThreeProbeReadings):
        if setup is not None:
            raise InvalidInputError(
                "setup must not be given with ThreeProbeReadings, which carry their own."
            )
        return as_reading_array(readings), list(readings.setup)
    arr = as_reading_array(readings)
    return arr, (list(setup) if setup is not None else None)


def _kb_input(kb, kb_std):
    """(value, std, source) from a number or a KbCalibration, or None."""
    if kb is None:
        if kb_std is not None:
            raise InvalidInputError("kb_std was given without kb; give both or neither.")
        return None
    if isinstance(kb, KbCalibration):
        if kb_std is not None:
            raise InvalidInputError(
                "kb_std must not be given with a KbCalibration, which carries its own."
            )
        return float(kb.value), float(kb.std), "calibrated"
    value = _finite(kb, "kb")
    std = 0.0 if kb_std is None else check_nonnegative(kb_std, name="kb_std")
    return value, std, "given"


def _finite(value, name):
    try:
        out = float(value)
    except (TypeError, ValueError):
        raise InvalidInputError(f"{name} must be a real number, got {value!r}.") from None
    if not math.isfinite(out):
        raise InvalidInputError(f"{name} must be finite, got {value!r}.")
    return out


def _pitch_array(pitch, m, n):
    try:
        theta = np.array(pitch, dtype=float)
    except (TypeError, ValueError):
        raise InvalidInputError(
            f"pitch must be an array of angles in radians, got {type(pitch).__name__}."
        ) from None
    if theta.shape == (n,):
        theta = np.broadcast_to(theta, (m, n)).copy()
    if theta.shape != (m, n):
        raise InvalidInputError(
            f"pitch must have shape (N,) = ({n},) or (M, N) = ({m}, {n}) (radians), got "
            f"{theta.shape}."
        )
    if not np.isfinite(theta).all():
        raise InvalidInputError("pitch must be finite.")
    return theta


# --------------------------------------------------------------------------------------
# The solve


@dataclass
class _Solved:
    """Everything the two front ends (separate, calibrate) need from one solve."""

    n: int
    m: int
    signs: np.ndarray
    counts: dict
    u: np.ndarray
    core: BlockProblem
    core_keys: list
    core_lkeys: list
    core_svd: Any
    template: BlockProblem | None
    t_keys: list
    t_lkeys: list
    t_svd: Any


def _solve_blocks(y, signs, counts, *, with_profile=True):
    m, n = y.shape[:2]
    u, c = run_rotation(signs)
    yr = np.einsum("ju,jnq->unq", u, y)
    a = u.T @ signs
    sqrt_m = math.sqrt(m)
    shared = np.zeros(c)
    shared[0] = sqrt_m
    core_rhs = yr[:c].transpose(1, 0, 2)[..., None]  # (N, c, 3, 1)
    core, ckeys, clkeys = _build_block(
        n, counts, m, core_rhs, core_runs=list(range(c)),
        profile_weights=a[:c] if with_profile else None,
        shared_weights=shared, line_weights=a[:c])
    core_svd = svd_solve(core.reduced, core.reduced_rhs, scale=core.column_scale)
    template = tsvd = None
    tkeys = tlkeys = []
    if m > c:
        t_rhs = np.moveaxis(yr[c:], 0, -1)[:, None, :, :]  # (N, 1, 3, M - c)
        template, tkeys, tlkeys = _build_block(
            n, counts, m, t_rhs, core_runs=None, profile_weights=None,
            shared_weights=np.ones(1), line_weights=np.ones(1))
        tsvd = svd_solve(template.reduced, template.reduced_rhs,
                         scale=template.column_scale)
    return _Solved(n, m, signs, counts, u, core, ckeys, clkeys, core_svd, template,
                   tkeys, tlkeys, tsvd)


def _selector(keys, n_p, n_red, groups):
    rows = [n_p + j for j, k in enumerate(keys) if k.group in groups]
    sel = np.zeros((len(rows), n_red))
    sel[np.arange(len(rows)), rows] = 1.0
    return sel


def _kb_column(keys, n_p):
    """Index of the k_B column that carries the mean k_B (shared, or rotated run 0)."""
    for j, k in enumerate(keys):
        if k.group == "kB" and (k.run is None or k.run == 0):
            return n_p + j
    return None


@dataclass
class _Constraint:
    kind: str  # "null" (fixes an undetermined direction) or "estimable"
    free_estimate: float | None
    free_std_unit: float | None  # std of the free estimate per unit sigma


def _apply_constraint(sv, x, null, col, value):
    """Impose x[col] = value on the least-squares solutions of a block.

    Returns the new x, null space, the linear maps (x = T A^+ y + t value), and a
    description of what the constraint did.
    """
    n_red = x.shape[0]
    e = np.zeros(n_red)
    e[col] = 1.0
    ne = null.T @ e
    if np.linalg.norm(ne) > 1e-9:
        t = null @ ne / (ne @ ne)
        x = x + np.outer(t, value - e @ x)
        # Null directions that leave x[col] unchanged.
        _, _, vt = np.linalg.svd(ne[None, :], full_matrices=True)
        null = null @ vt[1:].T
        tmap = np.eye(n_red) - np.outer(t, e)
        return x, null, tmap, t, _Constraint("null", None, None), 0.0
    g = sv.gram_pinv(e[:, None])[:, 0]
    q = float(e @ g)
    free = float(e @ x[:, 0])
    x = x - np.outer(g / q, e @ x - value)
    tmap = np.eye(n_red) - np.outer(g / q, e)
    extra_rss = (free - value) ** 2 / q
    return x, null, tmap, g / q, _Constraint("estimable", free, math.sqrt(q)), extra_rss


def separate(readings: Any, *, spacing: float, model: Any = "complete",
             setup: Any = None, kb: Any = None, kb_std: float | None = None,
             pitch: Any = None, reading_std: float | None = None,
             draws: int = 1000, mz_draws: int = 200, rng: Any = 0) -> SeparationResult:
    """Separate the part's straightness profile from robot, pitch and zero errors.

    Solves the seed's stacked system [C]{P} = {S} (Eqs. 14-20) by a rank-revealing
    method (see :mod:`gmpc.separation._linalg`), fixes the harmless gauges by stated
    conventions, and fixes the profile's parabola only from information that truly
    determines it.

    Parameters
    ----------
    readings : ThreeProbeReadings or (M, N, 3) array_like
        Readings of sensors A, B, C per run and position (position i: B on profile
        point i). An (N, 3) array is one run.
    spacing : float
        Sensor spacing L, which is also the step, in the readings' length unit (for
        readings in um and L = 18 mm, ``spacing=18000``).
    model : {"complete", "simplified"} or ErrorModel
        The seed's presets, or an :class:`ErrorModel` with indices h, k, s, t, v.
    setup : sequence of {"normal", "reversed"}, optional
        Set-up of each run, for array `readings`. A reversed run sees the profile with
        the opposite sign; together with a k_B shared between runs (v = 1) it fixes the
        parabola.
    kb : float or KbCalibration, optional
        A known zero-adjustment error of sensor B (for v = "M", the mean of the runs'
        k_B), e.g. from :func:`calibrate_kb` on a reference artefact.
    kb_std : float, optional
        Standard uncertainty of a numeric `kb` (default 0).
    pitch : (N,) or (M, N) array_like, optional
        A measured pitch theta (radians) of the probing head at each position; its
        displacements delta = theta L are removed from the readings and the model
        carries no pitch unknowns (t = 0).
    reading_std : float, optional
        A known standard deviation of one reading, used for the covariance instead of
        the residual estimate (needed when the runs leave no residual freedom).
    draws : int
        Monte Carlo draws for the least-squares straightness uncertainty (0 to skip).
    mz_draws : int
        Draws for the minimum-zone straightness uncertainty (each needs a
        minimum-zone fit, so fewer; 0 to skip).
    rng : int, Generator or None
        Seed of the Monte Carlo draws (default 0, so that reports are repeatable).

    Returns
    -------
    SeparationResult
        `profile`, `determined`, `null_space` (plain words), `rank`, `unknowns`,
        `kB`, `sigma`, the profile `covariance` and `straightness`.

    Raises
    ------
    InvalidInputError
        For readings of the wrong shape, a bad option or inconsistent information.

    Examples
    --------
    >>> import numpy as np
    >>> from gmpc.separation import model_readings, separate
    >>> x = np.arange(25.0)
    >>> profile = 0.02 * (x - 12) ** 2            # a 2.9 um bow
    >>> rng = np.random.default_rng(1)
    >>> runs = np.stack([model_readings(profile, 100 * rng.standard_normal(23),
    ...                                 rng.standard_normal(23), kb=3.0)
    ...                  for _ in range(4)])
    >>> free = separate(runs, spacing=18000.0)
    >>> free.determined, free.null_space[0][:40]
    (False, 'a parabola in the profile, together with')
    >>> fixed = separate(runs, spacing=18000.0, kb=3.0)
    >>> round(fixed.straightness.least_squares, 6)
    2.88
    """
    arr, setups = _readings_and_setup(readings, setup)
    m, n = arr.shape[:2]
    spacing = check_positive(spacing, name="spacing")
    mod = resolve_model(model)
    signs = setup_signs(setups, m)
    kb_in = _kb_input(kb, kb_std)
    if reading_std is not None:
        reading_std = check_positive(reading_std, name="reading_std")
    y = arr.copy()
    notes: list[str] = []
    solved_model = mod
    delta_given = None
    if pitch is not None:
        theta = _pitch_array(pitch, m, n)
        delta_given = theta * spacing
        y[:, :, 0] += delta_given
        y[:, :, 2] -= delta_given
        solved_model = solved_model.replace(t=0)
        notes.append("pitch given: its displacements theta L were removed from S_A and "
                     "S_C, and delta is not an unknown (t = 0).")
    counts = solved_model.counts(m)
    kb_v0 = counts["v"] == 0 and kb_in is not None
    if kb_v0:
        # A model without k_B but a known k_B: carry it as a shared unknown fixed to
        # the given value, and report rank and unknowns of the model without it.
        solved_model = solved_model.replace(v=1)
        counts = solved_model.counts(m)

    sol = _solve_blocks(y, signs, counts)
    core, sv = sol.core, sol.core_svd
    n_p = core.n_profile
    n_red = core.n_reduced
    x = sv.x.copy()
    null = sv.null
    tmap = None
    tvec = None
    constraint = None
    extra_rss = 0.0
    kb_value = kb_std_value = None
    if kb_in is not None:
        kb_value, kb_std_value, _ = kb_in
        col = _kb_column(sol.core_keys, n_p)
        scale = 1.0 if counts["v"] == 1 else math.sqrt(m)
        x, null, tmap, tvec, constraint, extra_rss = _apply_constraint(
            sv, x, null, col, scale * kb_value)
        tvec = tvec * scale  # sensitivity to kb itself

    # Classify the null space of the core before fixing gauges.
    line_sel = np.zeros((2, n_red))
    line_sel[:, :n_p] = _line_basis(n_p)
    prof_sel = np.zeros((n_p, n_red))
    prof_sel[:, :n_p] = np.eye(n_p)
    line_par_sel = _selector(sol.core_keys, n_p, n_red, _LINE_GROUPS)
    kb_sel = _selector(sol.core_keys, n_p, n_red, ("kB",))
    x, remaining, fixed = fix_gauges(x, null, [line_sel, prof_sel, line_par_sel])
    harmful = _harmful_directions(null, line_sel, prof_sel)
    determined = harmful.shape[1] == 0
    kb_null = kb_sel @ null if kb_sel.size else np.zeros((0, null.shape[1]))
    kb_determined = kb_sel.shape[0] == 0 or np.abs(kb_null).max(initial=0.0) < 1e-9

    # Per-run template blocks (rotated runs beyond the core).
    tx = None
    t_rank = 0
    t_rss = 0.0
    t_null_dim = 0
    t_kb_determined = True
    if sol.template is not None:
        tsv = sol.t_svd
        t_line = _selector(sol.t_keys, 0, sol.template.n_reduced, _LINE_GROUPS)
        tx, _, _ = fix_gauges(tsv.x, tsv.null, [t_line])
        t_rank = tsv.rank
        t_rss = float(tsv.rss.sum())
        t_null_dim = tsv.null.shape[1]
        t_kbsel = _selector(sol.t_keys, 0, sol.template.n_reduced, ("kB",))
        if t_kbsel.size and tsv.null.size:
            t_kb_determined = np.abs(t_kbsel @ tsv.null).max() < 1e-9

    # Rank bookkeeping over the whole of [C].
    reps = m - core.rhs.shape[1]
    rank_c = sv.rank + n * core.local_rank
    if sol.template is not None:
        rank_c += reps * (t_rank + n * sol.template.local_rank)
    equations = 3 * n * m
    lay = unknown_layout(n, m, solved_model)
    unknowns_c = lay["kB"].stop
    rank = rank_c + (1 if constraint is not None and constraint.kind == "null" else 0)
    dof = equations - rank_c + (1 if constraint is not None
                                and constraint.kind == "estimable" else 0)
    rss = float(sv.rss.sum()) + t_rss + extra_rss
    sigma = math.sqrt(rss / dof) if dof > 0 else None
    reported_unknowns = unknowns_c - (1 if kb_v0 else 0)
    reported_rank = rank - (1 if kb_v0 else 0)
    gauge_dim = (reported_unknowns - reported_rank) - harmful.shape[1]

    # The reported profile: about its least-squares line, without undetermined shapes.
    # (The gauge fixing already zeroed both where they are gauges; a line that the
    # model does determine, e.g. with h = 0 and t = 0, is removed here.)
    proj = _projector(n_p, harmful[:n_p])
    profile = proj @ x[:n_p, 0]
    sigma_used = reading_std if reading_std is not None else sigma
    covariance = None
    factor = None
    kb_factor = None
    if sigma_used is not None:
        vr = sv.v
        if tmap is not None:
            vr = tmap @ vr
        factor = sigma_used * (proj @ (vr[:n_p] / sv.s[None, :]))
        covariance = factor @ factor.T
        if tvec is not None and kb_std_value:
            kb_factor = kb_std_value * (proj @ tvec[:n_p])
            covariance = covariance + np.outer(kb_factor, kb_factor)

    # k_B and the per-run parameters in the original runs.
    params = _assemble(sol, x, tx, solved_model, delta_given)
    kb_est, kb_std_out, kb_source = _kb_report(
        sol, sv, tmap, tvec, x, tx, counts, kb_in, kb_v0,
        kb_determined and t_kb_determined, sigma_used)

    # Plain words.
    null_space, remedies, conventions = _describe(
        sol, null, harmful, x, fixed, remaining, determined, kb_determined, counts,
        signs, kb_in, mod, delta_given is not None, gauge_dim, t_null_dim)
    notes.extend(remedies)
    if constraint is not None and constraint.kind == "estimable":
        free = constraint.free_estimate / (1.0 if counts["v"] == 1 else math.sqrt(m))
        if sigma_used is not None:
            su = sigma_used * constraint.free_std_unit / (
                1.0 if counts["v"] == 1 else math.sqrt(m))
            notes.append(f"the readings also determine k_B by themselves: {free:.4g} +- "
                         f"{su:.2g} (1 sigma); the given {kb_value:.4g} was imposed.")
        else:
            notes.append(f"the readings also determine k_B by themselves ({free:.4g}); "
                         f"the given {kb_value:.4g} was imposed.")
    if counts["v"] == 0 and not kb_v0:
        bow = "(N + 1)^2 |e| / 4"
        notes.append("k_B is taken as zero (model index v = 0); this assumption fixes "
                     f"the parabola: a real zero error e would bow the profile by {bow}.")
    if counts["t"] == 0 and delta_given is None and counts["v"] != 0:
        notes.append("the pitch is taken as zero (model index t = 0); this assumption "
                     "can fix the parabola: a real linear drift of the pitch would "
                     "appear as a parabola in the profile.")
    if sigma is None:
        notes.append("the runs leave no residual degrees of freedom: sigma cannot be "
                     "estimated (give reading_std for a covariance).")

    full_c = coefficient_matrix(n, m, solved_model, setup=_setup_names(signs))
    s_vec = readings_vector(y)
    optimality = _optimality(full_c, s_vec, params, lay, counts, kb_in is not None)
    certified = optimality <= _CERTIFY

    positions = spacing * np.arange(n_p, dtype=float)
    straight = evaluate_straightness(
        positions, profile, factor, kb_factor, determined=determined,
        draws=check_int(draws, name="draws", minimum=0),
        mz_draws=check_int(mz_draws, name="mz_draws", minimum=0), rng=rng)
    robot, pitch_out, lines = _unpack(params, lay, n, counts, delta_given)
    return SeparationResult(
        model=mod.describe(),
        n_positions=n,
        n_runs=m,
        spacing=spacing,
        positions=positions,
        profile=profile,
        determined=bool(determined),
        null_space=tuple(null_space),
        conventions=tuple(conventions),
        rank=int(reported_rank),
        unknowns=int(reported_unknowns),
        equations=int(equations),
        gauge_dimension=int(gauge_dim),
        robot=robot,
        pitch=pitch_out,
        kB=kb_est,
        kB_std=kb_std_out,
        kB_source=kb_source,
        reference_lines=lines,
        parameters=params,
        sigma=sigma,
        dof=int(dof),
        sigma_used=sigma_used,
        covariance=covariance,
        straightness=straight,
        certified=bool(certified),
        optimality=float(optimality),
        condition=float(sv.condition),
        algorithm="run rotation + per-position orthogonal elimination + SVD of the "
                  "reduced profile problem",
        notes=tuple(notes),
    )


def _setup_names(signs):
    return ["normal" if s > 0 else "reversed" for s in signs]


def _harmful_directions(null, line_sel, prof_sel):
    """Null directions that change the profile by more than a line (orthonormal)."""
    if null.shape[1] == 0:
        return np.zeros((null.shape[0], 0))
    gn = line_sel @ null
    _, s, vt = np.linalg.svd(gn, full_matrices=True)
    r = int((s > 1e-9).sum())
    n1 = null @ vt[r:].T
    if n1.shape[1] == 0:
        return n1
    pn = prof_sel @ n1
    _, s2, vt2 = np.linalg.svd(pn, full_matrices=True)
    r2 = int((s2 > 1e-9).sum())
    return n1 @ vt2[:r2].T


def _projector(n_p, shapes):
    """Projector removing lines and the undetermined shapes from a profile."""
    basis = np.column_stack([_line_basis(n_p).T, shapes]) if shapes.size else \
        _line_basis(n_p).T
    q, _ = np.linalg.qr(basis)
    return np.eye(n_p) - q @ q.T


def _assemble(sol, x, tx, solved_model, delta_given):
    """The full parameter vector in the seed's order, runs rotated back."""
    n, m = sol.n, sol.m
    counts = sol.counts
    lay = unknown_layout(n, m, solved_model)
    out = np.zeros(lay["kB"].stop)
    core = sol.core
    n_p = core.n_profile
    out[lay["RP"]] = x[:n_p, 0]
    core_loc = core.locals_from(x)[:, :, 0]  # (N, n_loc)
    t_loc = sol.template.locals_from(tx) if sol.template is not None else None
    c = core.rhs.shape[1]

    def per_run_values(group, comp_count, size):
        """(M, size) rotated values of a per-run group, then rotated back."""
        rot = np.zeros((m, comp_count, size))
        for j, k in enumerate(sol.core_keys):
            if k.group == group and k.run is not None:
                rot[k.run, k.component, :] = x[n_p + j, 0]
        for j, k in enumerate(sol.core_lkeys):
            if k.group == group and k.run is not None:
                rot[k.run, 0, :] = core_loc[:, j]
        if sol.template is not None:
            for j, k in enumerate(sol.t_keys):
                if k.group == group:
                    rot[c:, k.component, :] = tx[j][:, None]
            for j, k in enumerate(sol.t_lkeys):
                if k.group == group:
                    rot[c:, 0, :] = t_loc[:, j, :].T
        return np.einsum("ju,ucs->jcs", sol.u, rot)

    def shared_values(group, comp_count, size):
        val = np.zeros((1, comp_count, size))
        for j, k in enumerate(sol.core_keys):
            if k.group == group and k.run is None:
                val[0, k.component, :] = x[n_p + j, 0]
        for j, k in enumerate(sol.core_lkeys):
            if k.group == group and k.run is None:
                val[0, 0, :] = core_loc[:, j]
        return val

    def fill(group, index, comp_count, size, flip=False):
        count = counts[index]
        if count == 0:
            return
        if count == 1 and m > 1:
            vals = shared_values(group, comp_count, size)
        else:
            vals = per_run_values(group, comp_count, size)
            if flip:
                vals = vals * sol.signs[:, None, None]
        out[lay[group]] = vals.reshape(-1) if comp_count > 1 else vals[:, 0, :].reshape(-1)

    fill("CAP_AP", "h", 2, 1, flip=True)
    fill("RR", "k", 1, n)
    fill("CAR_AR", "s", 2, 1)
    fill("delta", "t", 1, n)
    fill("kB", "v", 1, 1)
    return out


def _unpack(params, lay, n, counts, delta_given):
    robot = params[lay["RR"]].reshape(-1, n)
    if delta_given is not None:
        pitch = delta_given.copy()
    else:
        pitch = params[lay["delta"]].reshape(-1, n)
    cap_ap = params[lay["CAP_AP"]].reshape(-1, 2)
    car_ar = params[lay["CAR_AR"]].reshape(-1, 2)
    lines = {"CAP": cap_ap[:, 0].tolist(), "AP": cap_ap[:, 1].tolist(),
             "CAR": car_ar[:, 0].tolist(), "AR": car_ar[:, 1].tolist()}
    return robot, pitch, lines


def _kb_report(sol, sv, tmap, tvec, x, tx, counts, kb_in, kb_v0, determined, sigma):
    """k_B per set with standard uncertainties, in the original runs."""
    m = sol.m
    n_p = sol.core.n_profile
    if kb_v0:
        value, std, source = kb_in
        return np.array([value]), np.array([std]), source
    if counts["v"] == 0:
        return None, None, "assumed zero"
    source = kb_in[2] if kb_in is not None else "estimated"
    if not determined:
        return None, None, "not determined"
    kcols = [(n_p + j, k) for j, k in enumerate(sol.core_keys) if k.group == "kB"]
    if counts["v"] == 1 or m == 1:
        col = kcols[0][0]
        value = np.array([x[col, 0]])
        std = None
        if sigma is not None:
            e = np.zeros(x.shape[0])
            e[col] = 1.0
            w = e @ (tmap if tmap is not None else np.eye(x.shape[0]))
            var = sigma ** 2 * float(w @ sv.gram_pinv(w[:, None])[:, 0])
            if tvec is not None:
                var += (kb_in[1] * float(e @ tvec)) ** 2
            std = np.array([math.sqrt(max(var, 0.0))])
        return value, std, source
    # Per-run k_B: rotated values, core block covariance + template variances.
    rot = np.zeros(m)
    c = sol.core.rhs.shape[1]
    idx = []
    for col, k in kcols:
        rot[k.run] = x[col, 0]
        idx.append((col, k.run))
    if sol.template is not None:
        jk = [j for j, k in enumerate(sol.t_keys) if k.group == "kB"][0]
        rot[c:] = tx[jk]
    values = sol.u @ rot
    std = None
    if sigma is not None:
        cov_rot = np.zeros((m, m))
        nred = x.shape[0]
        tm = tmap if tmap is not None else np.eye(nred)
        rows = np.zeros((len(idx), nred))
        for r, (col, _run) in enumerate(idx):
            e = np.zeros(nred)
            e[col] = 1.0
            rows[r] = e @ tm
        block = sigma ** 2 * rows @ sv.gram_pinv(rows.T)
        runs = [run for _, run in idx]
        cov_rot[np.ix_(runs, runs)] = block
        if tvec is not None:
            sens = np.array([tvec[col] for col, _ in idx])
            cov_rot[np.ix_(runs, runs)] += kb_in[1] ** 2 * np.outer(sens, sens)
        if sol.template is not None:
            e = np.zeros(sol.template.n_reduced)
            e[jk] = 1.0
            var = sigma ** 2 * float(e @ sol.t_svd.gram_pinv(e[:, None])[:, 0])
            cov_rot[c:, c:] = np.eye(m - c) * var
        cov = sol.u @ cov_rot @ sol.u.T
        std = np.sqrt(np.clip(np.diag(cov), 0.0, None))
    return values, std, source


def _describe(sol, null, harmful, x, fixed, remaining, determined, kb_determined, counts,
              signs, kb_in, mod, pitch_given, gauge_dim, t_null_dim):
    """The null space in plain words, remedies, and the conventions used for the gauges."""
    null_space: list[str] = []
    remedies: list[str] = []
    n_p = sol.core.n_profile
    if not determined:
        shapes = harmful[:n_p]
        parabola = _parabola_direction(n_p)
        is_parabola = shapes.shape[1] == 1 and abs(
            float(parabola @ shapes[:, 0]) / np.linalg.norm(shapes[:, 0])) > _PARABOLA_COS
        kb_rows = [n_p + j for j, k in enumerate(sol.core_keys) if k.group == "kB"]
        with_kb = bool(kb_rows) and np.abs(harmful[kb_rows]).max() > 1e-12
        lifted = sol.core.locals_from(harmful, rhs=np.zeros_like(sol.core.rhs[..., :1])
                                      .repeat(harmful.shape[1], axis=-1))
        groups = {k.group for j, k in enumerate(sol.core_lkeys)
                  if np.abs(lifted[:, j, :]).max() > 1e-12}
        also = []
        if "RR" in groups:
            also.append("a matching parabola in R_R")
        if "delta" in groups:
            also.append("a linear drift of the pitch delta")
        what = "a parabola in the profile" if is_parabola else (
            f"{shapes.shape[1]} profile shape(s) beyond its reference line")
        text = what + (", together with k_B," if with_kb else "")
        text += " is not observable from these runs"
        if also:
            text += " (it also brings " + " and ".join(also) + ")"
        text += "; the profile is reported with it removed and its straightness is not "
        text += "determined."
        null_space.append(text)
        hints = []
        reversed_runs = bool(np.any(signs < 0))
        if kb_in is None and counts["v"] != 0:
            hints.append("a k_B calibrated on a reference artefact of known profile")
        if reversed_runs and counts["v"] == sol.m > 1:
            hints.append("one k_B shared by the normal and reversed runs (v = 1), so "
                         "that the reversed runs can fix it")
        elif not reversed_runs:
            hints.append("a run with the part or the probe head reversed, with k_B shared "
                         "between runs (v = 1)")
        if not pitch_given:
            hints.append("a measured pitch")
        if hints:
            remedies.append("Any of these would determine the parabola: " +
                            "; ".join(hints) + ".")
    elif not kb_determined and counts["v"] != 0:
        null_space.append("k_B is not determined by these runs (the profile does not "
                          "depend on it).")
    conventions = ["The profile is reported about its least-squares line: three-probe "
                   "readings cannot fix its offset and tilt relative to the robot path."]
    if fixed[2] or t_null_dim:
        conventions.append("CAP, AP, CAR and AR are set to zero wherever R_R and delta "
                           "can carry them: the readings cannot tell a reference line "
                           "from the robot error and the pitch.")
    if gauge_dim:
        conventions.append(f"{gauge_dim} gauge direction(s) of [C] are fixed this way; "
                           "they change no reported profile value.")
    return null_space, remedies, conventions


def _optimality(c, s, params, lay, counts, constrained):
    """Normwise backward error of C^T (S - C P) = 0, projected on the k_B constraint."""
    r = s - c @ params
    g = c.T @ r
    if constrained and counts["v"]:
        kb = lay["kB"]
        f = np.zeros(c.shape[1])
        f[kb] = 1.0
        f /= np.linalg.norm(f)
        g = g - f * (f @ g)
    norm_c = math.sqrt(float((c.data ** 2).sum()))
    scale = norm_c * (norm_c * float(np.linalg.norm(params)) + float(np.linalg.norm(s)))
    return float(np.linalg.norm(g) / scale) if scale > 0 else 0.0


def calibrate_kb(readings: Any, reference_profile: Any, *, model: Any = "complete",
                 setup: Any = None, reference_std: float = 0.0) -> KbCalibration:
    """Calibrate k_B from readings of a reference artefact whose profile is known.

    With the profile known (up to a line, which does not matter), every run's second
    differences S_A - 2 S_B + S_C give -2 k_B directly: the parabola that makes k_B
    unobservable on an unknown part is fixed by the reference.

    Parameters
    ----------
    readings : ThreeProbeReadings or (M, N, 3) array_like
        Readings of the reference artefact, taken with the same probing head.
    reference_profile : (N + 2,) array_like
        The artefact's known profile R_P0 .. R_P(N+1) (e.g. from a reversal
        measurement), in the readings' unit.
    model : {"complete", "simplified"} or ErrorModel
        The error model; it must carry k_B (v = 1 or "M").
    setup : sequence of str, optional
        Set-ups of the runs for array `readings`.
    reference_std : float
        Standard uncertainty of each reference profile value (independent values).

    Returns
    -------
    KbCalibration
        The value (the mean k_B when each run has its own) and its uncertainty; pass it
        to :func:`separate` as ``kb=``.
    """
    arr, setups = _readings_and_setup(readings, setup)
    m, n = arr.shape[:2]
    mod = resolve_model(model)
    counts = mod.counts(m)
    if counts["v"] == 0:
        raise InvalidInputError(
            "model must carry k_B (index v = 1 or 'M') to calibrate it, got v = 0."
        )
    ref = np.array(reference_profile, dtype=float) if not isinstance(
        reference_profile, str) else None
    if ref is None or ref.ndim != 1 or ref.shape[0] != n + 2:
        shape = None if ref is None else ref.shape
        raise InvalidInputError(
            f"reference_profile must hold N + 2 = {n + 2} values for readings of N = {n} "
            f"positions, got shape {shape}."
        )
    if not np.isfinite(ref).all():
        raise InvalidInputError("reference_profile must be finite.")
    reference_std = check_nonnegative(reference_std, name="reference_std")
    signs = setup_signs(setups, m)
    y = arr - signs[:, None, None] * np.stack([ref[:-2], ref[1:-1], ref[2:]], axis=-1)
    sol = _solve_blocks(y, signs, counts, with_profile=False)
    sv = sol.core_svd
    col = _kb_column(sol.core_keys, 0)
    e = np.zeros(sol.core.n_reduced)
    e[col] = 1.0
    if sv.null.size and np.abs(e @ sv.null).max() > 1e-9:  # pragma: no cover
        raise InvalidInputError("the reference readings do not determine k_B.")
    scale = 1.0 if counts["v"] == 1 else math.sqrt(m)
    value = float(sv.x[col, 0]) / scale
    # The reading noise is estimated from the runs' scatter about their mean (the
    # rotated runs beyond the core): an error of the reference profile is the same in
    # every run, so it cannot inflate that estimate (it is counted in std_reference).
    c = sol.core.rhs.shape[1]
    if sol.template is not None:
        reps = m - c
        dof = reps * (3 * n - sol.t_svd.rank - n * sol.template.local_rank)
        rss = float(sol.t_svd.rss.sum())
    else:
        dof = 3 * n * c - sv.rank - n * sol.core.local_rank
        rss = float(sv.rss.sum())
    sigma = math.sqrt(rss / dof) if dof > 0 else None
    w = sv.pinv_apply(np.eye(sv.u.shape[0]))[col] / scale  # k_B = w . y_red
    std_readings = sigma * float(np.linalg.norm(w)) if sigma is not None else float("nan")
    # Sensitivity to the reference profile, through the projected readings.
    shared = np.zeros(c)
    shared[0] = math.sqrt(m)
    weights = (sol.u.T @ signs)[:c]
    with_p, _, _ = _build_block(n, counts, m, sol.core.rhs, core_runs=list(range(c)),
                                profile_weights=weights, shared_weights=shared,
                                line_weights=weights)
    a_p = with_p.reduced[:, : n + 2]
    sens = -(w @ a_p)
    std_ref = reference_std * float(np.linalg.norm(sens))
    if sigma is None:
        raise InvalidInputError(
            "the reference readings leave no residual degrees of freedom, so the "
            "calibration uncertainty cannot be estimated; give at least two runs."
        )
    per_run = None
    if counts["v"] == 1 or m == 1:
        per_run = np.array([value])
    else:
        rot = np.zeros(m)
        for j, k in enumerate(sol.core_keys):
            if k.group == "kB":
                rot[k.run] = sv.x[j, 0]
        if sol.template is not None:
            jk = [j for j, k in enumerate(sol.t_keys) if k.group == "kB"][0]
            rot[sol.core.rhs.shape[1]:] = sol.t_svd.x[jk]
        per_run = sol.u @ rot
    std = math.hypot(std_readings, std_ref)
    return KbCalibration(value=value, std=std, std_readings=std_readings,
                         std_reference=std_ref, per_run=per_run, sigma=sigma, dof=int(dof),
                         model=mod.describe())



