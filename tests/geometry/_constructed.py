"""Reference data whose least-squares answer is known by construction.

The deviations added to an exact feature are made orthogonal to the columns of the
Jacobian at the chosen parameters, so those parameters are a stationary point of the
sum of squares; with deviations small against the feature's size it is the minimum
(domain-notes §6). The answers are therefore exact, up to the rounding of the points.
"""

from __future__ import annotations

import numpy as np


def orthogonal_noise(rng, columns: np.ndarray, amplitude: float) -> np.ndarray:
    """Random deviations orthogonal to every column of `columns` (n, p)."""
    e = rng.normal(size=columns.shape[0])
    q, _ = np.linalg.qr(columns)
    e = e - q @ (q.T @ e)
    return amplitude * e / np.max(np.abs(e))


def random_rotation(rng) -> np.ndarray:
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    return q


def circle2d(rng, *, n, center, radius, arc_deg=360.0, amplitude=1e-3):
    arc = np.radians(arc_deg)
    if arc_deg >= 360:
        theta = np.sort(rng.uniform(0, 2 * np.pi, n))
    else:
        theta = np.sort(rng.uniform(0, arc, n))
        theta[0], theta[-1] = 0.0, arc
    cols = np.column_stack([np.cos(theta), np.sin(theta), np.ones(n)])
    e = orthogonal_noise(rng, cols, amplitude) if n > 3 else np.zeros(n)
    pts = np.asarray(center) + (radius + e)[:, None] * cols[:, :2]
    return pts


def circle3d(rng, *, n, center, radius, arc_deg=360.0, amplitude=1e-3):
    """A circle in a random plane; the deviations are in-plane (radial)."""
    rot = random_rotation(rng)
    uv = circle2d(rng, n=n, center=(0.0, 0.0), radius=radius, arc_deg=arc_deg,
                  amplitude=amplitude)
    pts = np.asarray(center) + uv[:, :1] * rot[:, 0] + uv[:, 1:2] * rot[:, 1]
    return pts, rot[:, 2]


def line(rng, *, n, point, direction, amplitude=1e-3, length=100.0):
    d = np.asarray(direction, float)
    d = d / np.linalg.norm(d)
    s = np.linspace(-length / 2, length / 2, n)
    cols = np.column_stack([np.ones(n), s])
    if d.size == 2:
        normal = np.array([-d[1], d[0]])
        e = orthogonal_noise(rng, cols, amplitude) if n > 2 else np.zeros(n)
        return np.asarray(point) + s[:, None] * d + e[:, None] * normal
    helper = np.eye(3)[int(np.argmin(np.abs(d)))]
    e1 = np.cross(d, helper)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(d, e1)
    a = orthogonal_noise(rng, cols, amplitude) if n > 2 else np.zeros(n)
    b = orthogonal_noise(rng, cols, amplitude) if n > 2 else np.zeros(n)
    return np.asarray(point) + s[:, None] * d + a[:, None] * e1 + b[:, None] * e2


def plane(rng, *, n, point, normal, amplitude=1e-3, size=100.0):
    nrm = np.asarray(normal, float)
    nrm = nrm / np.linalg.norm(nrm)
    helper = np.eye(3)[int(np.argmin(np.abs(nrm)))]
    e1 = np.cross(nrm, helper)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(nrm, e1)
    u = rng.uniform(-size / 2, size / 2, n)
    v = rng.uniform(-size / 3, size / 3, n)
    u -= u.mean()
    v -= v.mean()
    cols = np.column_stack([np.ones(n), u, v])
    d = orthogonal_noise(rng, cols, amplitude) if n > 3 else np.zeros(n)
    return (np.asarray(point) + u[:, None] * e1 + v[:, None] * e2 + d[:, None] * nrm)


def sphere(rng, *, n, center, radius, amplitude=1e-3, cap_deg=180.0):
    """Points on a spherical cap of half-angle cap_deg about a random pole."""
    w = rng.normal(size=(n, 3))
    w /= np.linalg.norm(w, axis=1)[:, None]
    if cap_deg < 180:
        pole = random_rotation(rng)[:, 2]
        cosmin = np.cos(np.radians(cap_deg))
        keep = w @ pole >= cosmin
        while keep.sum() < n:
            extra = rng.normal(size=(4 * n, 3))
            extra /= np.linalg.norm(extra, axis=1)[:, None]
            w = np.vstack([w[keep], extra])
            keep = w @ pole >= cosmin
        w = w[keep][:n]
    cols = np.column_stack([w, np.ones(n)])
    e = orthogonal_noise(rng, cols, amplitude) if n > 4 else np.zeros(n)
    return np.asarray(center) + (radius + e)[:, None] * w


def cylinder(rng, *, n, point, axis, radius, length, amplitude=1e-3):
    a = np.asarray(axis, float)
    a = a / np.linalg.norm(a)
    helper = np.eye(3)[int(np.argmin(np.abs(a)))]
    e1 = np.cross(a, helper)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(a, e1)
    phi = rng.uniform(0, 2 * np.pi, n)
    z = rng.uniform(-length / 2, length / 2, n)
    z -= z.mean()
    c, s = np.cos(phi), np.sin(phi)
    cols = np.column_stack([c, s, z * c, z * s, np.ones(n)])
    e = orthogonal_noise(rng, cols, amplitude)
    r = radius + e
    return (np.asarray(point) + z[:, None] * a + (r * c)[:, None] * e1
            + (r * s)[:, None] * e2)
