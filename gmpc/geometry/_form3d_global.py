"""Global certificates of the 3-D Chebyshev-type fits inside their feasible region.

Two arguments, both rigorous up to the rounding allowance `tol` of the distances:

1. **Uniqueness ball.** At a solution x* whose contacts form a vertex of the linearised
   problem (positive multipliers), the linear part grows at least as kappa |x - x*| in
   every direction, kappa the inradius about the origin of conv{g_o - g_i} (minimum
   zone), conv{g_i} (inscribed) or conv{g_o} (circumscribed). The Taylor remainders of
   ``_form3d_bounds`` grow as |x - x*|^2, so no other feature within a radius nu_u of x*
   does as well. nu_u is a sizeable fraction of the radius for well-spread points.
2. **Branch and bound** over the rest of the region, in boxes of the station (or
   centre) coordinates. On a box of half-diagonal nu about x_c every distance lies in
   [r_i(x_c) - c_i nu - beta_i, r_i(x_c) + c_i nu], so the box cannot hold a better
   feature when the criterion evaluated with those intervals is already worse than the
   solution's. A subset of the points gives valid bounds (fewer points can only make a
   zone narrower or an inscribed feature larger); a box whose centre looks better on
   the subset is checked on every point, and either yields a better start for the local
   solver or the points that rule it out.

For the minimum circumscribed cylinder the inner problem at a fixed direction is the
smallest enclosing circle of the projected points, which is convex; see
:func:`direction_search`.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ._form3d_bounds import beta, gamma, inradius

__all__ = ["Certificate", "uniqueness_radius", "box_search", "sharpness_of"]

BUDGET = 200_000  # box evaluations (times the subset size) before giving up


@dataclasses.dataclass
class Certificate:
    kappa: float            # sharpness of the vertex (0 if not a vertex)
    nu_unique: float        # radius of the uniqueness ball
    global_: bool           # the region was searched completely
    better: np.ndarray | None  # a better start found by the search, if any
    boxes: int              # boxes evaluated
    note: str


def sharpness_of(kind: str, g_out: np.ndarray, g_in: np.ndarray) -> float:
    """The sharpness kappa of a vertex with outer gradients g_out and inner gradients g_in."""
    if kind == "mz":
        if not (len(g_out) and len(g_in)):
            return 0.0
        v = (g_out[:, None, :] - g_in[None, :, :]).reshape(-1, g_out.shape[1])
    elif kind == "mcc":
        v = g_out
    else:
        v = g_in
    return inradius(v)


def _shell(kind: str, out, inn, *, kappa: float, tol: float, length: float | None,
           nu_max: float) -> tuple[float, float]:
    """The interval (nu0, nu1) of distances at which the solution beats every feature.

    `out` and `inn` are (r, c, eta) of the outer and inner points used, eta their
    offsets from the zone's surfaces (0 for contacts). At distance nu the criterion is
    worse than the solution's by at least kappa nu - max eta - remainders - 2 tol.
    Returns (inf, 0) if that is never positive.
    """
    if kappa <= 0.0:
        return math.inf, 0.0
    use_o = kind in ("mz", "mcc") and len(out[0])
    use_i = kind in ("mz", "mic") and len(inn[0])
    offset = 2.0 * tol + (float(out[2].max()) if use_o else 0.0) + (
        float(inn[2].max()) if use_i else 0.0)

    def margins(nu: np.ndarray) -> np.ndarray:
        # One row of radii at a time: the same elementwise arithmetic as one radius.
        m = kappa * nu - offset
        if use_o:
            m = m - beta(out[0][:, None], out[1][:, None], nu[None, :], length).max(axis=0)
        if use_i:
            m = m - gamma(inn[0][:, None], inn[1][:, None], nu[None, :]).max(axis=0)
        return np.where(np.isfinite(m), m, -np.inf)

    grid = nu_max * np.logspace(-14, 0, 141)
    vals = margins(grid)
    pos = np.flatnonzero(vals > 0)
    if not pos.size:
        return math.inf, 0.0
    # margin is concave in nu (linear minus convex), so its positive set is an interval.
    k0, k1 = int(pos[0]), int(pos[-1])

    def edge(lo: float, hi: float, rising: bool) -> float:
        # Narrow the bracket 63-fold per round (4 rounds: 1.6e-8 of it); the end
        # returned always has a positive margin, so the shell stays proven.
        for _ in range(4):
            t = np.linspace(lo, hi, 64)
            ok = margins(t) > 0
            if rising:
                j = int(np.argmax(ok)) if ok.any() else 63
                lo, hi = float(t[max(j - 1, 0)]), float(t[j])
            else:
                j = 63 - int(np.argmax(ok[::-1])) if ok.any() else 0
                lo, hi = float(t[j]), float(t[min(j + 1, 63)])
        return hi if rising else lo

    nu0 = 0.0 if k0 == 0 else edge(grid[k0 - 1], grid[k0], True)
    nu1 = float(nu_max) if k1 == grid.size - 1 else edge(grid[k1], grid[k1 + 1], False)
    return nu0, nu1


def uniqueness_radius(kind: str, out, inn, *, tol: float, length: float | None,
                      nu_max: float,
                      sizes=(0, 8, 12, 16, 24, 32, 48, 64, 96, 128, 192, 256)) -> tuple:
    """Radius of a ball about the solution in which no other feature does as well.

    `out` and `inn` are (r, g, c, eta) of candidate points sorted by eta (contacts first,
    eta = 0). The contacts alone prove uniqueness on (nu0, nu1) with nu0 at rounding
    level; the k points nearest each surface, with their offsets eta, prove it on
    another shell, and shells that overlap chain into one ball. Returns (nu_u, kappa of
    the contacts).
    """
    n_o = int(np.count_nonzero(out[3] <= 0)) if len(out[3]) else 0
    n_i = int(np.count_nonzero(inn[3] <= 0)) if len(inn[3]) else 0
    reach = 0.0
    kappa0 = 0.0
    for k in sizes:
        if kind == "mz" and k > 64:
            break  # k^2 differences: larger sets cost more than they prove
        ko = max(k, n_o) if len(out[0]) else 0
        ki = max(k, n_i) if len(inn[0]) else 0
        go, gi = out[1][:ko], inn[1][:ki]
        kappa = sharpness_of(kind, go, gi)
        if k == 0:
            kappa0 = kappa
        nu0, nu1 = _shell(kind, (out[0][:ko], out[2][:ko], out[3][:ko]),
                          (inn[0][:ki], inn[2][:ki], inn[3][:ki]), kappa=kappa, tol=tol,
                          length=length, nu_max=nu_max)
        if k == 0:
            if nu1 <= 0:
                return 0.0, kappa0
            reach = nu1
        elif nu0 <= reach:
            reach = max(reach, nu1)
        if reach >= nu_max or (ko >= len(out[0]) and ki >= len(inn[0])):
            break
    return float(reach), kappa0


def _children(centres: np.ndarray, half: float) -> np.ndarray:
    p = centres.shape[1]
    signs = np.array(np.meshgrid(*([[-1.0, 1.0]] * p), indexing="ij")).reshape(p, -1).T
    return (centres[:, None, :] + 0.5 * half * signs[None, :, :]).reshape(-1, p)


def _square_dist(c: np.ndarray, half: float, far: bool) -> np.ndarray:
    """Nearest (or farthest) distance from the origin to axis-aligned squares/cubes."""
    a = np.abs(c)
    d = a + half if far else np.maximum(a - half, 0.0)
    return np.sqrt(np.einsum("ij,ij->i", d, d))


def box_search(kind: str, dist_fn, *, x_star: np.ndarray, value: float, tol: float,
               region: float, groups: int, nu_unique: float, levers_fn, beta_fn,
               full_fn, subset: np.ndarray, budget: int = BUDGET) -> Certificate:
    """Branch and bound over the region for kind "mz" (minimise) or "mic" (maximise).

    Parameters
    ----------
    dist_fn : callable
        ``dist_fn(centres (m, p), idx) -> (m, k)`` distances of points idx.
    x_star : (p,) array
        The solution, in the search coordinates (the region is centred on 0).
    value : float
        Its criterion: the zone width (mz) or the inscribed radius (mic).
    region : float
        Radius of the region: each of the `groups` blocks of coordinates (two stations,
        or one centre) lies within `region` of 0.
    levers_fn, beta_fn : callable
        ``levers_fn(centres, idx) -> c (m, k)`` and ``beta_fn(r, c, nu) -> (m, k)``.
    full_fn : callable
        ``full_fn(x) -> distances of all points`` at one feature.
    subset : array of int
        The points used for the bounds (grown when a box needs more).
    """
    p = x_star.shape[0]
    block = p // groups
    half = float(region)
    cells = np.zeros((1, p))
    s_idx = np.asarray(subset, dtype=int)
    boxes = 0
    checked = 0
    while cells.shape[0]:
        nu = half * math.sqrt(p)
        keep = np.ones(cells.shape[0], dtype=bool)
        inside = np.ones(cells.shape[0], dtype=bool)
        for gi in range(groups):
            part = cells[:, gi * block:(gi + 1) * block]
            keep &= _square_dist(part, half, far=False) <= region
            inside &= _square_dist(part, half, far=True) <= region
        off = np.sqrt(np.einsum("ij,ij->i", cells - x_star, cells - x_star))
        keep &= off + nu >= nu_unique
        cells, inside = cells[keep], inside[keep]
        if not cells.shape[0]:
            break
        while True:
            boxes += cells.shape[0]
            if boxes * max(1, s_idx.size) > budget * 64:
                return Certificate(0.0, nu_unique, False, None, boxes,
                                   "the branch-and-bound search did not finish within "
                                   "its budget")
            r = dist_fn(cells, s_idx)
            c = levers_fn(cells, s_idx)
            if kind == "mz":
                lo_bound = np.max(np.where(np.isfinite(r), r - c * nu
                                           - beta_fn(r, c, nu), -np.inf), axis=1)
                bound = lo_bound - np.min(r + c * nu, axis=1)
                centre_val = r.max(axis=1) - r.min(axis=1)
                prune = bound >= value - tol
                better = centre_val < value - tol
            else:
                bound = np.min(r + c * nu, axis=1)
                centre_val = r.min(axis=1)
                prune = bound <= value + tol
                better = centre_val > value + tol
            # Centres that look better on the subset: settle them on every point.
            cand = np.flatnonzero(better & ~prune)
            if cand.size and checked < 64:
                order = np.argsort(centre_val[cand]) if kind == "mz" else np.argsort(
                    -centre_val[cand])
                grown = False
                for j in cand[order[:4]]:
                    checked += 1
                    full = full_fn(cells[j])
                    in_region = all(
                        np.linalg.norm(cells[j, gi * block:(gi + 1) * block]) <= region
                        for gi in range(groups))
                    fv = (full.max() - full.min()) if kind == "mz" else full.min()
                    if in_region and ((kind == "mz" and fv < value - tol)
                                      or (kind == "mic" and fv > value + tol)):
                        return Certificate(0.0, nu_unique, False, cells[j].copy(), boxes,
                                           "a better feature was found")
                    add = np.argsort(full)
                    extra = np.concatenate([add[:8], add[-8:]]) if kind == "mz" else add[:8]
                    new = np.setdiff1d(extra, s_idx)
                    if new.size:
                        s_idx = np.concatenate([s_idx, new])
                        grown = True
                if grown:
                    continue
            break
        cells = cells[~prune]
        if not cells.shape[0]:
            break
        if half < 1e-13 * max(region, 1e-300):
            return Certificate(0.0, nu_unique, False, None, boxes,
                               "the branch-and-bound search could not separate boxes "
                               "near the solution from it (a tie, to rounding)")
        cells = _children(cells, half)
        half *= 0.5
    return Certificate(0.0, nu_unique, True, None, boxes, "")
