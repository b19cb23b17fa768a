"""The local solver of the 3-D Chebyshev-type fits: exact, with its contacts and multipliers.

Three criteria over the distances r_i(x) of the points from a feature (an axis or a
centre, see ``_form3d_charts``):

* ``"mz"``: minimise max r - min r (cylindricity, sphericity);
* ``"mcc"``: minimise max r (minimum circumscribed cylinder, straightness in space);
* ``"mic"``: maximise min r (maximum inscribed cylinder or sphere).

Step 1, trust-region sequential linear programming on a working set of extreme points:
the distances are linearised at the current feature, r_i + g_i . x, the linear
Chebyshev problem is solved by HiGHS inside a box |x| <= Delta, and the step is kept
when the true objective on the working set falls. Points of the full set that violate
the result join the working set.

Step 2, Newton's method on the optimality (KKT) system of the contacts found in step 1:

    r_j(x) = R_out (j outer),  r_k(x) = R_in (k inner),
    sum_j lam_j grad r_j - sum_k mu_k grad r_k = 0,  sum lam = 1,  sum mu = 1,

with the exact second derivatives, so that contact sets with fewer points than unknowns
(an enclosing cylinder touching four points, say) converge as fast as vertices do. The
answer is then checked against every point; a violator returns to step 1.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..errors import ConvergenceError
from ._minzone_core import extreme_indices

__all__ = ["LocalSolution", "solve_local", "objective", "KINDS"]

KINDS = ("mz", "mcc", "mic")
_WORKING = 24
_BATCH = 48


@dataclasses.dataclass
class LocalSolution:
    chart: object
    r: np.ndarray            # distances of all points at the solution
    outer: np.ndarray        # indices of outer contacts (mz, mcc)
    inner: np.ndarray        # indices of inner contacts (mz, mic)
    lam: np.ndarray          # multipliers of the outer contacts (sum 1)
    mu: np.ndarray           # multipliers of the inner contacts (sum 1)
    r_out: float
    r_in: float
    iterations: int
    kkt_residual: float
    newton: bool             # whether the Newton polish converged on these contacts


def objective(r: np.ndarray, kind: str) -> float:
    """The criterion in minimisation form."""
    if kind == "mz":
        return float(r.max() - r.min())
    if kind == "mcc":
        return float(r.max())
    return -float(r.min())


def _working_set(r: np.ndarray, kind: str, k: int) -> np.ndarray:
    n = r.shape[0]
    if kind == "mz":
        return extreme_indices(r, k)
    if 2 * k >= n:
        return np.arange(n)
    if kind == "mcc":
        return np.sort(np.argpartition(r, n - 2 * k)[n - 2 * k:])
    return np.sort(np.argpartition(r, 2 * k)[:2 * k])


def _violators(r: np.ndarray, kind: str, hi: float, lo: float, tol: float):
    """Points outside [lo, hi] by more than tol, worst first (at most a batch).

    The batch grows with n (as n^(1/3)): a bigger working set costs little in the LP
    and saves passes over the points.
    """
    batch = max(_BATCH, int(2.0 * r.shape[0] ** (1.0 / 3.0)))
    excess = np.zeros_like(r)
    if kind in ("mz", "mcc"):
        excess = np.maximum(excess, r - hi)
    if kind in ("mz", "mic"):
        excess = np.maximum(excess, lo - r)
    bad = np.flatnonzero(excess > tol)
    if bad.size > batch:
        bad = bad[np.argpartition(-excess[bad], batch)[:batch]]
    return bad


def _lp(r: np.ndarray, g: np.ndarray, kind: str, delta: float):
    """The linearised problem on a working set inside the box |x| <= delta.

    Returns (x, predicted objective, outer duals, inner duals) or None if HiGHS fails.
    The problem is given to HiGHS shifted and scaled so that its absolute tolerances act
    relative to the spread of the distances.
    """
    from scipy.optimize import linprog

    m, p = g.shape
    ref = float(np.median(r))
    s = max(float(np.ptp(r)), delta * 1e-6, 1e-300)
    rs = (r - ref) / s
    has_o = kind in ("mz", "mcc")
    has_i = kind in ("mz", "mic")
    nv = p + int(has_o) + int(has_i)
    blocks, rhs = [], []
    if has_o:
        a = np.zeros((m, nv))
        a[:, :p] = g
        a[:, p] = -1.0
        blocks.append(a)
        rhs.append(-rs)
    if has_i:
        a = np.zeros((m, nv))
        a[:, :p] = -g
        a[:, nv - 1] = 1.0
        blocks.append(a)
        rhs.append(rs)
    c = np.zeros(nv)
    if has_o:
        c[p] = 1.0
    if has_i:
        c[nv - 1] = -1.0
    box = delta / s
    bounds = [(-box, box)] * p + [(None, None)] * (nv - p)
    res = linprog(c, A_ub=np.vstack(blocks), b_ub=np.concatenate(rhs), bounds=bounds,
                  method="highs")
    if res.status != 0:
        return None
    v = res.x
    marg = np.abs(res.ineqlin.marginals)
    d_o = marg[:m] if has_o else np.zeros(0)
    d_i = marg[m:] if (has_o and has_i) else (marg if has_i else np.zeros(0))
    pred = float(c @ v) * s + (ref if has_o and not has_i else 0.0)
    if kind == "mic":
        pred -= ref
    return v[:p] * s, pred, d_o, d_i


def _newton(chart, kind: str, outer, inner, lam, mu, *, max_iter: int = 40):
    """Newton's method on the KKT system of the given contacts.

    Returns (chart, lam, mu, residual, converged).
    """
    p = chart.p
    has_o = kind in ("mz", "mcc")
    has_i = kind in ("mz", "mic")
    no, ni = outer.size, inner.size
    idx = np.concatenate([outer, inner]).astype(int)
    r, _, _ = chart.derivs(idx)
    r_o = float(r[:no].mean()) if no else 0.0
    r_i = float(r[no:].mean()) if ni else 0.0
    res_norm = np.inf
    best = None
    for _ in range(max_iter):
        r, g, h = chart.derivs(idx)
        go, gi = g[:no], g[no:]
        rows = []
        res = []
        # unknown order: x (p), R_out, R_in, lam (no), mu (ni)
        nv = p + int(has_o) + int(has_i) + no + ni
        col_ro = p
        col_ri = p + int(has_o)
        col_l = p + int(has_o) + int(has_i)
        col_m = col_l + no
        for j in range(no):
            row = np.zeros(nv)
            row[:p] = go[j]
            row[col_ro] = -1.0
            rows.append(row)
            res.append(r[j] - r_o)
        for k in range(ni):
            row = np.zeros(nv)
            row[:p] = gi[k]
            row[col_ri] = -1.0
            rows.append(row)
            res.append(r[no + k] - r_i)
        stat = np.zeros(p)
        hl = np.zeros((p, p))
        if no:
            stat += lam @ go
            hl += np.einsum("k,kij->ij", lam, h[:no])
        if ni:
            stat -= mu @ gi
            hl -= np.einsum("k,kij->ij", mu, h[no:])
        block = np.zeros((p, nv))
        block[:, :p] = hl
        if no:
            block[:, col_l:col_l + no] = go.T
        if ni:
            block[:, col_m:col_m + ni] = -gi.T
        rows.extend(block)
        res.extend(stat)
        if has_o:
            row = np.zeros(nv)
            row[col_l:col_l + no] = 1.0
            rows.append(row)
            res.append(float(lam.sum()) - 1.0)
        if has_i:
            row = np.zeros(nv)
            row[col_m:col_m + ni] = 1.0
            rows.append(row)
            res.append(float(mu.sum()) - 1.0)
        jac = np.array(rows)
        resv = np.array(res)
        res_norm = float(np.abs(resv).max())
        if best is None or res_norm < best[3]:
            best = (chart, lam.copy(), mu.copy(), res_norm)
        step = np.linalg.lstsq(jac, -resv, rcond=None)[0]
        dx = step[:p]
        if res_norm <= 1e-15 and float(np.abs(dx).max()) <= 1e-15:
            return chart, lam, mu, res_norm, True
        chart = chart.moved(dx)
        if has_o:
            r_o += step[col_ro]
            lam = lam + step[col_l:col_l + no]
        if has_i:
            r_i += step[col_ri]
            mu = mu + step[col_m:col_m + ni]
        if float(np.abs(dx).max()) <= 1e-15 and res_norm <= 1e-12:
            r, _, _ = chart.derivs(idx)
            return chart, lam, mu, res_norm, True
    chart, lam, mu, res_norm = best
    return chart, lam, mu, res_norm, res_norm <= 1e-12


def _contacts_from_duals(w: np.ndarray, d_o: np.ndarray, d_i: np.ndarray):
    def pick(d):
        if d.size == 0 or float(d.max()) <= 0.0:
            return np.zeros(0, dtype=int), np.zeros(0)
        keep = d > 1e-9 * float(d.max())
        return w[keep], d[keep] / float(d[keep].sum())

    o, lam = pick(d_o)
    i, mu = pick(d_i)
    return o, lam, i, mu


def solve_local(chart, kind: str, *, tol: float, delta: float, inside=None,
                max_rounds: int = 60, r_all: np.ndarray | None = None) -> LocalSolution:
    """Solve criterion `kind` from `chart` (see the module docstring).

    Parameters
    ----------
    chart : CentreChart or AxisChart
        The start.
    tol : float
        Rounding allowance of the distances.
    delta : float
        Initial trust-region half-width (a length).
    inside : callable, optional
        ``inside(chart) -> bool``: the feasible region. A step that leaves it stops the
        solver with ``RegionExit`` (for MIC, an unbounded direction of the data).
    r_all : array, optional
        The distances at the start, if already known (saves a pass over the points).
    """
    if r_all is None:
        r_all = chart.radii()
    w = _working_set(r_all, kind, max(_WORKING, int(r_all.shape[0] ** (1.0 / 3.0))))
    total = 0
    newton_tried: set[tuple] = set()
    for _ in range(max_rounds):
        # --- step 1: trust-region SLP on the working set -----------------------------
        contacts = None
        last_key = None
        for _ in range(80):
            total += 1
            r, g = chart.grads(w)
            f0 = objective(r, kind)
            out = _lp(r, g, kind, delta)
            if out is None:
                delta *= 0.25
                continue
            x, pred, d_o, d_i = out
            contacts = _contacts_from_duals(w, d_o, d_i)
            gain = f0 - pred
            if gain <= 2.0 * tol:
                break
            # The same contacts twice: Newton settles them faster than the trust region
            # (which zigzags when there are fewer contacts than unknowns).
            key = (tuple(contacts[0].tolist()), tuple(contacts[2].tolist()))
            if key == last_key and key not in newton_tried:
                break
            last_key = key
            trial = chart.moved(x)
            f1 = objective(trial.radii(w), kind)
            ratio = (f0 - f1) / gain
            if ratio > 0.1:
                if inside is not None and not inside(trial):
                    # A step out of the region is only an unbounded direction of the
                    # data if it improves on every point; otherwise the working set
                    # lacked the points that stop it: add them and step again.
                    extra = _stoppers(chart, trial, kind, w, tol)
                    if extra is None:
                        raise RegionExit(trial)
                    w = np.unique(np.concatenate([w, extra]))
                    delta = 0.25 * float(np.abs(x).max())
                    last_key = None
                    continue
                chart = trial
                if ratio > 0.75 and float(np.abs(x).max()) >= 0.99 * delta:
                    delta *= 2.0
                elif ratio < 0.25:
                    delta *= 0.5
            else:
                delta = 0.25 * float(np.abs(x).max())
            if delta <= 1e-15:
                break
        # --- step 2: Newton on the KKT system of the contacts ------------------------
        o, lam, i, mu = contacts if contacts is not None else (
            np.zeros(0, int), np.zeros(0), np.zeros(0, int), np.zeros(0))
        key = (tuple(o.tolist()), tuple(i.tolist()))
        cand = chart
        ok = False
        if key not in newton_tried and (o.size or i.size):
            newton_tried.add(key)
            cand, lam, mu, resid, ok = _newton(chart, kind, o, i, lam, mu)
        r_all = cand.radii()
        # Newton may settle a subset of the true contacts at a distant, worse KKT point:
        # only an improvement counts, and only an improvement outside the region exits.
        ok = ok and objective(r_all[w], kind) <= objective(chart.radii(w), kind) + 4 * tol
        if ok and inside is not None and not inside(cand):
            extra = _stoppers(chart, cand, kind, w, tol)
            if extra is None:
                raise RegionExit(cand)
            w = np.unique(np.concatenate([w, extra]))
            ok = False
        if ok:
            chart = cand
        else:
            r_all = chart.radii()
            ok = False
            resid = np.inf
        hi = float(r_all[o].max()) if o.size else float(r_all.max())
        lo = float(r_all[i].min()) if i.size else float(r_all.min())
        bad = _violators(r_all, kind, hi, lo, tol)
        if bad.size == 0 and ok and np.all(lam > 0) and np.all(mu > 0):
            return LocalSolution(chart=chart, r=r_all, outer=o, inner=i, lam=lam, mu=mu,
                                 r_out=hi, r_in=lo, iterations=total,
                                 kkt_residual=float(resid), newton=True)
        if bad.size == 0 and not ok:
            # Newton did not settle these contacts: shrink the box and continue the SLP
            # from here; if the contacts repeat, accept the SLP answer.
            if key in newton_tried and total > 40:
                return LocalSolution(chart=chart, r=r_all, outer=o, inner=i, lam=lam,
                                     mu=mu, r_out=hi, r_in=lo, iterations=total,
                                     kkt_residual=float("inf"), newton=False)
        w = np.unique(np.concatenate([w, bad, o, i]))
        delta = max(delta, 4.0 * float(np.ptp(r_all[w])) if kind == "mz" else delta)
    raise ConvergenceError("the 3-D minimum-zone solver did not converge.")


def _stoppers(chart, trial, kind: str, w: np.ndarray, tol: float) -> np.ndarray | None:
    """The points outside the working set that stop a move from `chart` to `trial`.

    None when the move improves the criterion on every point by more than the
    rounding (a genuine way out of the region); otherwise the points that bound the
    criterion at `trial` more tightly than the working set does.
    """
    r_trial = trial.radii()
    if objective(r_trial, kind) < objective(chart.radii(), kind) - 4 * tol:
        return None
    part = r_trial[w]
    bad = _violators(r_trial, kind, float(part.max()), float(part.min()), tol)
    bad = np.setdiff1d(bad, w)
    return bad if bad.size else None


class RegionExit(Exception):
    """Internal: the iterate left the feasible region."""

    def __init__(self, chart):
        super().__init__("left the feasible region")
        self.chart = chart
