"""Global search over axis directions for the smallest enclosing cylinder.

For a fixed direction d the best axis is the centre of the smallest circle enclosing the
points projected onto the plane normal to d: a convex problem, solved exactly (Welzl).
Over directions the radius G(d) is not convex, but it has a global lower bound from one
evaluation. Project along d_c; with the circle's centre p*, radius R*, contacts j, their
unit vectors u_j and multipliers lam_j (lam >= 0, sum lam = 1, sum lam_j u_j = 0), and
z_j the contacts' coordinates along d_c, every axis whose direction has tilt tau (a
2-vector, |tau| = tan of the angle) in the frame of d_c satisfies

    G >= (R* + sigma . tau) / sqrt(1 + |tau|^2),   sigma = -sum_j lam_j z_j u_j.

(The oblique projection along the tilted direction maps distances from the axis to at
most sqrt(1 + |tau|^2) times themselves, and |v| >= u . v for unit u.) A branch and
bound over squares of tilt then bounds G on each square by one projection and one small
enclosing circle at its centre.
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from ._form3d_charts import rotate
from ._minzone_circle import _min_ball, _welzl

__all__ = ["mec", "direction_frame", "direction_search"]


def direction_frame(tau: np.ndarray) -> np.ndarray:
    """Rows (f1, f2, d) in the reference chart's local frame, d along (tau, 1).

    The smallest rotation taking e3 to d (Rodrigues' formula, written out).
    """
    a, b = float(tau[0]), float(tau[1])
    n = math.sqrt(1.0 + a * a + b * b)
    dx, dy, dz = a / n, b / n, 1.0 / n
    k = 1.0 / (1.0 + dz)
    return np.array([[1.0 - k * dx * dx, -k * dx * dy, -dx],
                     [-k * dx * dy, 1.0 - k * dy * dy, -dy],
                     [dx, dy, dz]])


def _circle(w: np.ndarray, support) -> tuple[np.ndarray, float]:
    pts = w[list(support)]
    if len(support) == 1:
        return pts[0].copy(), 0.0
    if len(support) == 2:
        c = 0.5 * (pts[0] + pts[1])
        return c, math.hypot(*(pts[0] - c))
    a = pts[0]
    bx, by = pts[1] - a
    cx, cy = pts[2] - a
    det = 2.0 * (bx * cy - by * cx)
    if det == 0.0:
        return a.copy(), math.inf
    b2, c2 = bx * bx + by * by, cx * cx + cy * cy
    off = np.array([(cy * b2 - by * c2) / det, (bx * c2 - cx * b2) / det])
    return a + off, math.hypot(*off)


def _weights(w: np.ndarray, support, centre: np.ndarray) -> np.ndarray:
    if len(support) == 1:
        return np.ones(1)
    if len(support) == 2:
        return np.full(2, 0.5)
    pts = w[list(support)]
    a = np.vstack([pts.T, np.ones(3)])
    try:
        lam = np.linalg.solve(a, np.concatenate([centre, [1.0]]))
    except np.linalg.LinAlgError:
        return np.full(3, 1.0 / 3.0)
    return lam


def _circle_of_few(w: np.ndarray, idx: list[int], tol: float):
    """Smallest circle holding the points idx (at most 3, plus a new last one on it).

    The new point idx[-1] lies outside the circle of the others, so it is on the new
    circle: only pairs and triples containing it are candidates.
    """
    if len(idx) == 1:
        return w[idx[0]].copy(), 0.0, [idx[0]]
    new, old = idx[-1], idx[:-1]
    pts = w[idx]
    best = None
    for size in (1, 2):
        for sub in itertools.combinations(old, size):
            support = [*sub, new]
            c, r = _circle(w, support)
            if not math.isfinite(r) or (best is not None and r >= best[1]):
                continue
            d = pts - c
            if float(np.einsum("ij,ij->i", d, d).max()) <= (r + tol) ** 2:
                best = (c, r, support)
        if best is not None:
            # A diametral circle holding all is the smallest; triples cannot beat it.
            return best
    return best


def _exact_of_few(w: np.ndarray, idx: list[int], tol: float):
    """Smallest circle of at most 3 points, by trying every pair and the triple."""
    pts = w[idx]
    best = None
    for size in range(1, len(idx) + 1):
        for sub in itertools.combinations(range(len(idx)), size):
            c, r = _circle(pts, list(sub))
            if not math.isfinite(r) or (best is not None and r >= best[1]):
                continue
            d = pts - c
            if float(np.einsum("ij,ij->i", d, d).max()) <= (r + tol) ** 2:
                best = (c, r, [idx[j] for j in sub])
    return best


def mec(w: np.ndarray, tol: float, guess=None):
    """Smallest enclosing circle of a small 2-D set: (centre, radius, support, weights).

    Starts from the circle of `guess` (indices; the contacts of a neighbouring
    direction) and, while a point lies outside, replaces the support by that of the
    smallest circle of the support and the farthest outside point. The radius grows at
    every step and the supports are finitely many, so this ends, at a circle through
    points of the set that holds them all: the smallest.
    """
    n = w.shape[0]
    if guess is None or not 1 <= len(guess) <= 3:
        d0 = np.einsum("ij,ij->i", w - w[0], w - w[0])
        guess = [0, int(np.argmax(d0))]
    guess = list(guess)
    c, r = _circle(w, guess)
    if not (math.isfinite(r) and np.all(_weights(w, guess, c) >= -1e-12)):
        # Not the smallest circle of the guess (an obtuse triple): try its subsets.
        c, r, guess = _exact_of_few(w, guess, tol)
    support = guess
    for _ in range(4 * n + 8):
        d = np.sqrt(np.einsum("ij,ij->i", w - c, w - c))
        k = int(np.argmax(d))
        if d[k] <= r + tol:
            break
        if k in support:
            # The farthest point is on the support already: the circle through nearly
            # coincident support points misses them by its own rounding (more than
            # tol). About c, the radius d[k] holds every point; nothing else is out.
            r = float(d[k])
            break
        few = _circle_of_few(w, support + [k], tol)
        if few is None:  # rounding left no candidate holding the few: Welzl decides
            c, r, support = _welzl(w, tol)
            support = list(support)
            break
        c, r, support = few
    else:
        c, r, support = _welzl(w, tol)
        support = list(support)
    lam = _weights(w, support, c)
    if np.any(lam < -1e-12):
        # Not a smallest circle after all (rounding): Welzl decides.
        c, r, support = _welzl(w, tol)
        support = list(support)
        if len(support) >= 2:
            c, r = _circle(w, support)
        lam = np.maximum(_weights(w, support, c), 0.0)
        lam /= lam.sum()
    return c, r, support, lam


def _best_weights(w, z, c, r, dist, cand, tan_a):
    """Multipliers over near-active points that make the bound largest.

    With lam >= 0, sum lam = 1, sum lam_j u_j = 0 over points at distance r - eta_j, the
    bound is r - sum lam_j eta_j - |sigma| tan(alpha). Any such lam is valid; the basic
    ones (three points around the centre, or two opposite) are tried in one batched
    solve and the best is returned as (sum lam eta, |sigma|), or None.
    """
    cand = cand[:12]
    u = (w[cand] - c) / dist[cand][:, None]
    eta = r - dist[cand]
    zu = -(z[cand][:, None] * u)
    m = cand.size
    best = None
    if m >= 3:
        tri = np.array(list(itertools.combinations(range(m), 3)))
        a = np.stack([u[tri, 0], u[tri, 1], np.ones(tri.shape)], axis=1)
        ok = np.abs(np.linalg.det(a)) > 1e-14
        lam = np.linalg.solve(a[ok], np.broadcast_to([0.0, 0.0, 1.0], (int(ok.sum()), 3)
                                                     )[..., None])[..., 0]
        good = np.all(lam >= -1e-12, axis=1)
        if good.any():
            t, lam = tri[ok][good], np.maximum(lam[good], 0.0)
            lam /= lam.sum(axis=1)[:, None]
            cost = np.einsum("kj,kj->k", lam, eta[t])
            sig = np.linalg.norm(np.einsum("kj,kjd->kd", lam, zu[t]), axis=1)
            k = int(np.argmin(cost + tan_a * sig))
            best = (float(cost[k]), float(sig[k]))
    for i, j in itertools.combinations(range(m), 2):
        if float(u[i] @ u[j]) < -1.0 + 1e-12:  # diametral
            cost = 0.5 * float(eta[i] + eta[j])
            sig = float(np.linalg.norm(0.5 * (zu[i] + zu[j])))
            if best is None or cost + tan_a * sig < best[0] + tan_a * best[1]:
                best = (cost, sig)
    return best


def _sigma(w, z, c, r, support, lam):
    u = (w[support] - c) / r
    return -(lam * z[support]) @ u


def _evaluate(loc: np.ndarray, tau: np.ndarray, tol: float, tan_a: float, guess=None,
              need: float = -math.inf):
    """Radius at the direction tau and the lower bound's numerator on its square.

    The LP over near-active points runs only when the contacts' bound falls short of
    `need` and a perfect balance (sigma = 0) would reach it. Returns (radius, bound
    numerator, support, centre, frame, (w, z, sigma)).
    """
    frame = direction_frame(tau)
    w = loc @ frame[:2].T
    z = loc @ frame[2]
    c, r, support, lam = mec(w, tol, guess)
    if r <= 0:
        return r, r, support, c, frame, (w, z, np.zeros(2))
    sig = _sigma(w, z, c, r, support, lam)
    numer = r - float(np.linalg.norm(sig)) * tan_a
    # A point at eta inside the circle can help the bound by at most (r - numer), and
    # the bound needs at most r - need more: farther points cannot matter.
    dist = np.sqrt(np.einsum("ij,ij->i", w - c, w - c))
    reach = (r - numer) + max(0.0, r - need)
    cand = np.flatnonzero(dist >= r - reach)
    if cand.size > len(support) and numer < need <= r:
        best = _best_weights(w, z, c, r, dist, cand, tan_a)
        if best is not None:
            numer = max(numer, r - best[0] - best[1] * tan_a)
    return r, numer, support, c, frame, (w, z, sig)


def _cut_bound(w, z, tol, r0, sig0, tan_a, guess) -> float:
    """The minimum over |tau| <= tan_a of the cutting-plane model of the convex T (a lower bound).

    T(tau) = smallest circle of the sheared points w - z tau is convex in tau, and each
    evaluation at t_k with its sigma_k gives T(tau) >= T(t_k) + sigma_k . (tau - t_k).
    The cuts at 0 and at three tilts on the disc's edge (against the contacts' sigma
    and across it) are minimised over a 16-gon that contains the disc.
    """
    norm = float(np.linalg.norm(sig0))
    if norm == 0.0:
        return r0
    e = -sig0 / norm
    cuts = [(np.zeros(2), r0, sig0)]
    for t in (tan_a * e, tan_a * np.array([-e[1], e[0]]), -tan_a * np.array([-e[1], e[0]])):
        ws = w - z[:, None] * t
        c, r, support, lam = mec(ws, tol, guess)
        if r > 0:
            cuts.append((t, r, _sigma(ws, z, c, r, support, lam)))
    return _min_of_max_over_polygon(cuts, tan_a / math.cos(math.pi / 16))


def _min_of_max_over_polygon(cuts, radius: float) -> float:
    """The minimum over the regular 16-gon, of circumradius `radius` of max_k (r_k + s_k.(t - t_k)).

    A convex piecewise-linear function on a polygon attains its minimum at a vertex of
    the arrangement: a polygon vertex, a point of an edge where two pieces are equal,
    or an interior point where three are. All are enumerated.
    """
    ang = np.linspace(0, 2 * math.pi, 16, endpoint=False)
    verts = radius * np.column_stack([np.cos(ang), np.sin(ang)])
    s_ = np.array([c[2] for c in cuts])
    off = np.array([c[1] - float(c[2] @ c[0]) for c in cuts])  # f_k(t) = off_k + s_k.t
    pts = [verts]
    k = len(cuts)
    a, b = verts, np.roll(verts, -1, axis=0)
    for i, j in itertools.combinations(range(k), 2):
        ds, do = s_[i] - s_[j], off[i] - off[j]
        # On edge a + u (b - a): do + ds.(a + u (b - a)) = 0.
        den = (b - a) @ ds
        with np.errstate(divide="ignore", invalid="ignore"):
            u = -(do + a @ ds) / den
        ok = np.isfinite(u) & (u >= 0) & (u <= 1)
        pts.append(a[ok] + u[ok, None] * (b - a)[ok])
    for i, j, m in itertools.combinations(range(k), 3):
        mat = np.array([s_[i] - s_[j], s_[i] - s_[m]])
        if abs(np.linalg.det(mat)) < 1e-300:
            continue
        t = np.linalg.solve(mat, -np.array([off[i] - off[j], off[i] - off[m]]))
        pts.append(t[None, :])
    cand = np.vstack(pts)
    # Keep candidates inside the polygon (to rounding).
    normals = np.column_stack([np.cos(ang + math.pi / 16), np.sin(ang + math.pi / 16)])
    inside = np.all(cand @ normals.T <= radius * math.cos(math.pi / 16) * (1 + 1e-12)
                    + 1e-300, axis=1)
    cand = cand[inside]
    vals = (cand @ s_.T + off).max(axis=1)
    return float(vals.min())


def direction_search(loc, subset: np.ndarray, *, value: float, tol: float,
                     tau_max: float, axis_star: np.ndarray | None = None,
                     budget: int = 3_000):
    """Prove that no direction with |tilt| <= tau_max encloses with a radius below `value`.

    Or find one that does (to the tolerance `tol`).

    Parameters
    ----------
    loc : (n, 3) array, or callable
        All points in the reference chart's local frame, or a function returning them
        (called only if a direction must be checked on every point).
    subset : array of int
        The points whose circles bound the radius (grown as needed).
    axis_star : (3,) array, optional
        The solution's direction in the same frame, at which the solution's own
        multipliers give sigma = 0: every direction within the angle atan(sqrt(2 tol /
        value)) of it improves the radius by at most tol, so those squares are skipped.

    Returns
    -------
    (status, info, evaluations): status "global" (proved), "better" (info = (tau,
    centre in the direction's frame, frame)), or "budget".
    """
    s_idx = np.asarray(subset, dtype=int)
    half = float(tau_max)
    cache: dict[str, np.ndarray] = {}

    def all_local() -> np.ndarray:
        if "loc" not in cache:
            cache["loc"] = loc() if callable(loc) else loc
        return cache["loc"]

    def rows(idx: np.ndarray) -> np.ndarray:
        if "loc" in cache or not callable(loc):
            return all_local()[idx]
        return loc(idx)
    cells = [np.zeros(2)]
    guesses = [None]
    evals = 0
    checked = 0
    skip = math.atan(math.sqrt(2.0 * tol / value)) if value > 0 else 0.0
    if axis_star is not None:
        axis_star = axis_star / np.linalg.norm(axis_star)
    while cells:
        nxt, nxt_guess = [], []
        alpha = min(math.sqrt(2.0) * half, 0.5 * math.pi - 1e-9)
        ta, ca = math.tan(alpha), math.cos(alpha)
        for tau, guess in zip(cells, guesses, strict=True):
            near = np.maximum(np.abs(tau) - half, 0.0)
            if float(np.hypot(*near)) > tau_max:
                continue
            if axis_star is not None:
                d = np.array([tau[0], tau[1], 1.0])
                cosang = float(d @ axis_star) / float(np.linalg.norm(d))
                if math.acos(min(1.0, cosang)) + alpha <= skip:
                    continue
            while True:
                evals += 1
                if evals > budget:
                    return "budget", None, evals
                sub = rows(s_idx)
                r, numer, support, c, frame, cutdata = _evaluate(
                    sub, tau, tol, ta, guess, need=(value - tol) / ca)
                if r < value - tol and checked < 200 and float(np.hypot(*tau)) <= tau_max:
                    checked += 1
                    w_all = np.column_stack(rotate(all_local(), np.zeros(3), frame[:2]))
                    c_all, r_all, _, _ = _min_ball(w_all, tol)
                    if r_all < value - tol:
                        return "better", (tau.copy(), c_all, frame), evals
                    dist = np.sqrt(np.einsum("ij,ij->i", w_all - c, w_all - c))
                    out = np.flatnonzero(dist > r + tol)
                    out = out[np.argsort(-dist[out])[:8]]
                    new = np.setdiff1d(out, s_idx)
                    if new.size:
                        s_idx = np.concatenate([s_idx, new])
                        guess = None
                        continue
                break
            bound = numer * ca
            if bound < value - tol <= r * ca:
                # A ridge (a kink across, a slope along): cutting planes settle it.
                w_c, z_c, sig_c = cutdata
                bound = max(bound, _cut_bound(w_c, z_c, tol, r, sig_c, ta, support) * ca)
            if bound >= value - tol:
                continue
            if half < 1e-13:
                return "budget", None, evals
            g = [int(s_idx[k]) for k in support]
            for dx in (-0.5, 0.5):
                for dy in (-0.5, 0.5):
                    nxt.append(tau + half * np.array([dx, dy]))
                    nxt_guess.append(g)
        # Children keep the parent's contacts (as global indices) for the warm start.
        pos = {int(v): k for k, v in enumerate(s_idx)}
        cells = nxt
        guesses = [None if gg is None or any(v not in pos for v in gg)
                   else [pos[v] for v in gg] for gg in nxt_guess]
        half *= 0.5
    return "global", None, evals
