"""Data whose 3-D Chebyshev-type optimum is known by construction, and independent checks.

Construction (domain-notes §6, carried to 3-D): contact points are placed on the zone's
surfaces so that the first-order optimality condition holds with positive multipliers,
every other point strictly inside. With distances r_i from an axis along z, the
gradient of r_i with respect to the axis (x0, y0, a, b) is -(cos f, sin f, z cos f,
z sin f) at a point of angle f and height z; for a centre it is minus the unit vector.

* cylindricity: 3 outer and 3 inner contacts with sum lam g_o = sum mu g_i;
* inscribed (circumscribed) cylinder: 5 contacts with sum mu g = 0;
* straightness in space: a circumscribed cylinder of a long, thin set;
* sphericity: 3 outer and 2 inner unit vectors with sum lam u_o = sum mu u_i;
* inscribed sphere: 4 unit vectors with sum mu u = 0.

The multipliers solve a square linear system; configurations are drawn until they are
all at least 0.05 (a well-conditioned vertex), so the optimum is strict.

The independent search minimises the true criterion, computed here from a cross
product, over an axis (a point and two angles) or a centre, by Nelder-Mead from many
starts; it shares no code with gmpc's solvers.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import minimize

from ._minzone_cases import rotation3


def _cyl_grad(phi, z):
    c, s = np.cos(phi), np.sin(phi)
    return -np.column_stack([c, s, c * z, s * z])


def _weights(blocks, sums):
    """Solve sum_k w_k v_k = 0 (rows of blocks, signed) with the given group sums."""
    a = np.vstack([np.hstack(blocks), sums])
    rhs = np.zeros(a.shape[0])
    rhs[-sums.shape[0]:] = 1.0
    try:
        return np.linalg.solve(a, rhs)
    except np.linalg.LinAlgError:
        return None


def _place(rng, pts, offset):
    rot = rotation3(rng)
    return pts @ rot.T + offset, rot


def constructed_cylinder(rng, kind, *, n=200, radius=10.0, width=0.02, length=30.0,
                         offset=(0.0, 0.0, 0.0), with_axis=False):
    """(points, value, contact indices): value = zone width (mz) or radius (mic, mcc).

    With `with_axis`, also the constructed axis as (point, unit direction).
    """
    k = {"mz": 3, "mic": 5, "mcc": 5}[kind]
    for _ in range(10_000):
        phi = rng.uniform(0, 2 * np.pi, 2 * k if kind == "mz" else k)
        z = rng.uniform(-length / 2, length / 2, phi.size)
        g = _cyl_grad(phi, z)
        if kind == "mz":
            sums = np.zeros((2, 6))
            sums[0, :3] = 1.0
            sums[1, 3:] = 1.0
            w = _weights([np.vstack([g[:3], -g[3:]]).T], sums)
        else:
            w = _weights([g.T], np.ones((1, k)))
        if w is not None and np.all(w >= 0.05):
            break
    else:
        raise RuntimeError("no configuration found")
    if kind == "mz":
        r_c = np.concatenate([np.full(3, radius + width / 2), np.full(3, radius - width / 2)])
        lo, hi = radius - 0.4 * width, radius + 0.4 * width
    elif kind == "mic":
        r_c = np.full(k, radius)
        lo, hi = radius + 0.1 * width, radius + width
    else:
        r_c = np.full(k, radius)
        lo, hi = radius - width, radius - 0.1 * width
    m = n - phi.size
    phi_all = np.concatenate([phi, rng.uniform(0, 2 * np.pi, m)])
    z_all = np.concatenate([z, rng.uniform(-length / 2, length / 2, m)])
    r_all = np.concatenate([r_c, rng.uniform(lo, hi, m)])
    pts = np.column_stack([r_all * np.cos(phi_all), r_all * np.sin(phi_all), z_all])
    order = rng.permutation(n)
    pts = pts[order]
    contacts = np.flatnonzero(order < phi.size)
    value = width if kind == "mz" else radius
    moved, rot = _place(rng, pts, np.asarray(offset, dtype=float))
    if with_axis:
        return moved, value, contacts, (np.asarray(offset, dtype=float), rot[:, 2])
    return moved, value, contacts


def constructed_line(rng, *, n=300, length=100.0, radius=0.005, offset=(0.0, 0.0, 0.0)):
    """Points near a line whose smallest enclosing cylinder has radius `radius`."""
    pts, value, contacts = constructed_cylinder(rng, "mcc", n=n, radius=radius,
                                                width=0.8 * radius, length=length,
                                                offset=offset)
    return pts, 2.0 * value, contacts


def constructed_sphere(rng, kind, *, n=300, radius=25.0, width=0.01,
                       offset=(0.0, 0.0, 0.0)):
    k_o, k_i = (3, 2) if kind == "mz" else (0, 4)
    for _ in range(10_000):
        u = rng.normal(size=(k_o + k_i, 3))
        u /= np.linalg.norm(u, axis=1)[:, None]
        if kind == "mz":
            sums = np.zeros((2, 5))
            sums[0, :3] = 1.0
            sums[1, 3:] = 1.0
            w = _weights([np.vstack([u[:3], -u[3:]]).T], sums)
        else:
            w = _weights([u.T], np.ones((1, 4)))
        if w is not None and np.all(w >= 0.05):
            break
    else:
        raise RuntimeError("no configuration found")
    if kind == "mz":
        r_c = np.concatenate([np.full(3, radius + width / 2), np.full(2, radius - width / 2)])
        lo, hi = radius - 0.4 * width, radius + 0.4 * width
    else:
        r_c = np.full(4, radius)
        lo, hi = radius + 0.1 * width, radius + width
    m = n - u.shape[0]
    v = rng.normal(size=(m, 3))
    v /= np.linalg.norm(v, axis=1)[:, None]
    pts = np.vstack([u * r_c[:, None], v * rng.uniform(lo, hi, m)[:, None]])
    order = rng.permutation(n)
    pts = pts[order]
    contacts = np.flatnonzero(order < u.shape[0])
    value = width if kind == "mz" else radius
    return pts + np.asarray(offset), value, contacts


def sector_cylinder(rng, n, *, arc_deg=360.0, length=30.0, radius=10.0, form=0.01,
                    offset=(1000.0, -1000.0, 1000.0)):
    """Points on a cylinder sector (a half-bore with arc_deg=180), any orientation."""
    phi = rng.uniform(0, np.radians(arc_deg), n)
    z = rng.uniform(-length / 2, length / 2, n)
    r = radius + form * rng.uniform(-1, 1, n)
    pts = np.column_stack([r * np.cos(phi), r * np.sin(phi), z])
    return pts @ rotation3(rng).T + np.asarray(offset)


# --- independent search ------------------------------------------------------------

def _axis_dist(pts, p0, d):
    d = d / np.linalg.norm(d)
    rel = pts - p0
    return np.linalg.norm(np.cross(rel, d), axis=1)


def criterion(r, kind):
    if kind == "mz":
        return r.max() - r.min()
    if kind == "mcc":
        return r.max()
    return -r.min()


def search_axis(pts, kind, point, axis, *, starts, spread, rng, maxfev=6000):
    """Best criterion found by Nelder-Mead over axes near (point, axis), from `starts`.

    The first start is (point, axis) itself; the others are random, with a scale that
    cycles through `spread` (lengths: offsets, and tilts as displacements at the ends).
    """
    spreads = np.atleast_1d(spread)
    axis = axis / np.linalg.norm(axis)
    helper = np.eye(3)[int(np.argmin(np.abs(axis)))]
    e1 = np.cross(axis, helper)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(axis, e1)
    half = 0.5 * np.ptp(pts @ axis)

    def f(v):
        p0 = point + v[0] * e1 + v[1] * e2
        d = axis + (v[2] * e1 + v[3] * e2) / half
        return criterion(_axis_dist(pts, p0, d), kind)

    best = np.inf
    for k in range(starts):
        sc = float(spreads[k % spreads.size])
        x0 = np.zeros(4) if k == 0 else rng.normal(scale=sc, size=4)
        res = minimize(f, x0, method="Nelder-Mead",
                       options={"xatol": 1e-13, "fatol": 1e-15, "maxiter": maxfev,
                                "maxfev": maxfev, "initial_simplex": x0 + sc * np.vstack(
                                    [np.zeros(4), np.eye(4)])})
        best = min(best, float(res.fun))
    return best


def search_centre(pts, kind, centre, *, starts, spread, rng, maxfev=3000):
    """Like :func:`search_axis`, over centres near `centre`."""
    spreads = np.atleast_1d(spread)

    def f(c):
        return criterion(np.linalg.norm(pts - c, axis=1), kind)

    best = np.inf
    for k in range(starts):
        sc = float(spreads[k % spreads.size])
        x0 = centre + (0 if k == 0 else rng.normal(scale=sc, size=3))
        res = minimize(f, x0, method="Nelder-Mead",
                       options={"xatol": 1e-13, "fatol": 1e-15, "maxiter": maxfev,
                                "maxfev": maxfev, "initial_simplex": x0 + sc * np.vstack(
                                    [np.zeros(3), np.eye(3)])})
        best = min(best, float(res.fun))
    return best
