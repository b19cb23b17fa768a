"""Local coordinates ("charts") for the 3-D Chebyshev-type fits: an axis or a centre.

A chart is the current iterate of a solver together with coordinates x in which a
nearby feature is described, x = 0 being the iterate itself. The solvers only ever need,
at x = 0, the exact distances r_i of the points from the feature and their first and
second derivatives with respect to x; after a step they move to a new chart centred on
the new feature. That keeps every derivative exact at the point where it is used.

* :class:`CentreChart`: a sphere's centre; x is the displacement of the centre (3).
* :class:`AxisChart`: a line in space; x = (d_lo, d_hi) are the displacements (2 + 2) of
  the line in two "station" planes perpendicular to the chart's axis, at heights z_lo
  and z_hi along it. Lengths as parameters keep the problems well scaled whatever the
  length of the feature, and make the bounds of ``_form3d_global`` uniform.

With an axis through (x0, y0, 0) and direction (a, b, 1), a point at local (X, Y, Z)
has r^2 = (U^2 + V^2 + (U b - V a)^2) / (1 + a^2 + b^2), U = X - x0 - a Z,
V = Y - y0 - b Z. The derivatives below are those of this formula at 0, mapped to the
station coordinates by the linear change (x0, y0, a, b) = T (d_lo, d_hi).
"""

from __future__ import annotations

import numpy as np

__all__ = ["CentreChart", "AxisChart", "Cloud", "frame_from_axis", "axis_chart", "rotate"]


class Cloud:
    """The (scaled) points, as contiguous coordinate columns for passes over all of them.

    Indexing (``cloud[idx]``) gives rows, as for an (n, 3) array; ``cloud.q`` builds that
    array when first asked for.
    """

    __slots__ = ("cols", "_q")

    def __init__(self, q: np.ndarray | None = None, *, cols=None):
        if cols is None:
            cols = [np.ascontiguousarray(q[:, k]) for k in range(3)]
        self.cols = list(cols)
        self._q = q

    @property
    def q(self) -> np.ndarray:
        if self._q is None:
            self._q = np.column_stack(self.cols)
        return self._q

    def __getitem__(self, idx):
        if self._q is not None:
            return self._q[idx]
        if np.ndim(idx) == 0:
            return np.array([c[idx] for c in self.cols])
        return np.column_stack([c[idx] for c in self.cols])

    @property
    def shape(self):
        return (self.cols[0].shape[0], 3)


# From this many points on, passes over a Cloud run in the compiled kernels of
# ``_form3d_kernels`` (4 to 25 times faster at 1e6 points, the same bits); below it the
# numpy expressions cost less than compiling the kernels once.
JIT_MIN = 200_000


def _compiled(q) -> bool:
    return isinstance(q, Cloud) and q.shape[0] >= JIT_MIN


def _f64(a) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float64)


def rotate(q, origin: np.ndarray, rows: np.ndarray) -> list[np.ndarray]:
    """rows[j] . (q_i - origin) for each row j, as separate arrays.

    Written out column by column: a tall (n, 3) @ (3, 3) product goes through BLAS,
    which is many times slower for this shape (and slower still on a busy machine).
    `q` is a :class:`Cloud` or an (n, 3) array.
    """
    if _compiled(q):
        from ._form3d_kernels import rotate_columns

        return list(rotate_columns(*q.cols, _f64(origin), _f64(np.atleast_2d(rows))))
    if isinstance(q, Cloud):
        src = q.cols
    else:
        src = [q[:, k] for k in range(3)]
    cols = [src[k] - origin[k] for k in range(3)]
    return [cols[0] * r[0] + cols[1] * r[1] + cols[2] * r[2] for r in np.atleast_2d(rows)]


def frame_from_axis(axis: np.ndarray) -> np.ndarray:
    """A rotation matrix whose rows are (e1, e2, axis)."""
    axis = axis / np.linalg.norm(axis)
    helper = np.eye(3)[int(np.argmin(np.abs(axis)))]
    e1 = np.cross(helper, axis)
    e1 /= np.linalg.norm(e1)
    return np.vstack([e1, np.cross(axis, e1), axis])


def _turn(rot: np.ndarray, new_axis: np.ndarray) -> np.ndarray:
    """`rot` turned by the smallest rotation that takes its third row to `new_axis`."""
    a = rot[2]
    b = new_axis / np.linalg.norm(new_axis)
    v = np.cross(a, b)
    c = float(a @ b)
    s2 = float(v @ v)
    if s2 < 1e-300:
        return rot.copy() if c > 0 else frame_from_axis(b)
    k = np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])
    turn = np.eye(3) + k + (k @ k) * ((1.0 - c) / s2)
    out = rot @ turn.T
    # Re-orthonormalise (rounding accumulates over many steps).
    q, r = np.linalg.qr(out.T)
    q = q * np.sign(np.diag(r))
    return q.T


class CentreChart:
    """A centre c; x is its displacement."""

    p = 3

    def __init__(self, q: np.ndarray, centre: np.ndarray):
        self.q = q
        self.centre = np.asarray(centre, dtype=np.float64)

    def radii(self, idx=None) -> np.ndarray:
        if idx is None:
            if _compiled(self.q):
                from ._form3d_kernels import centre_distances

                return centre_distances(*self.q.cols, _f64(self.centre))
            x, y, z = rotate(self.q, self.centre, np.eye(3))
            return np.sqrt(x * x + y * y + z * z)
        d = self.q[idx] - self.centre
        return np.sqrt(np.einsum("ij,ij->i", d, d))

    def derivs(self, idx):
        """(r, gradients (k, 3), Hessians (k, 3, 3)) at x = 0."""
        d = self.q[idx] - self.centre
        r = np.sqrt(np.einsum("ij,ij->i", d, d))
        u = d / r[:, None]
        hess = (np.eye(3)[None] - u[:, :, None] * u[:, None, :]) / r[:, None, None]
        return r, -u, hess

    def grads(self, idx):
        d = self.q[idx] - self.centre
        r = np.sqrt(np.einsum("ij,ij->i", d, d))
        return r, -d / r[:, None]

    def moved(self, x: np.ndarray) -> CentreChart:
        return CentreChart(self.q, self.centre + x)

    def lever(self, idx=None) -> np.ndarray:
        """Bound on |dr_i/dx| per unit step (1: a distance is 1-Lipschitz in c)."""
        n = self.q.shape[0] if idx is None else len(np.atleast_1d(idx))
        return np.ones(n)


class AxisChart:
    """A line through `origin` along the third row of `rot`, with stations z_lo < z_hi."""

    p = 4

    def __init__(self, q: np.ndarray, origin: np.ndarray, rot: np.ndarray,
                 z_lo: float, z_hi: float):
        self.q = q
        self.origin = np.asarray(origin, dtype=np.float64)
        self.rot = rot
        self.z_lo = float(z_lo)
        self.z_hi = float(z_hi)
        length = self.z_hi - self.z_lo
        w = -self.z_lo / length
        # (x0, y0, a, b) = T (d_lo_x, d_lo_y, d_hi_x, d_hi_y)
        self.T = np.array([[1.0 - w, 0.0, w, 0.0],
                           [0.0, 1.0 - w, 0.0, w],
                           [-1.0 / length, 0.0, 1.0 / length, 0.0],
                           [0.0, -1.0 / length, 0.0, 1.0 / length]])

    @property
    def axis(self) -> np.ndarray:
        return self.rot[2]

    @property
    def length(self) -> float:
        return self.z_hi - self.z_lo

    def local(self, idx=None) -> np.ndarray:
        if idx is None:
            return np.column_stack(rotate(self.q, self.origin, self.rot))
        return (self.q[idx] - self.origin) @ self.rot.T

    def radii(self, idx=None) -> np.ndarray:
        if idx is None:
            if _compiled(self.q):
                from ._form3d_kernels import axis_distances

                return axis_distances(*self.q.cols, _f64(self.origin), _f64(self.rot[:2]))
            x, y = rotate(self.q, self.origin, self.rot[:2])
            # Not np.hypot: many times slower, and the scaled values cannot overflow.
            return np.sqrt(x * x + y * y)
        loc = self.local(idx)
        return np.hypot(loc[:, 0], loc[:, 1])

    def grads(self, idx):
        loc = self.local(idx)
        x, y, z = loc[:, 0], loc[:, 1], loc[:, 2]
        r = np.hypot(x, y)
        c, s = x / r, y / r
        g = -np.column_stack([c, s, c * z, s * z])
        return r, g @ self.T

    def derivs(self, idx):
        """(r, gradients (k, 4), Hessians (k, 4, 4)) at x = 0, in station coordinates."""
        loc = self.local(idx)
        x, y, z = loc[:, 0], loc[:, 1], loc[:, 2]
        r = np.hypot(x, y)
        k = r.shape[0]
        gf = -2.0 * np.column_stack([x, y, x * z, y * z])
        hf = np.zeros((k, 4, 4))
        one = np.ones(k)
        hf[:, 0, 0] = hf[:, 1, 1] = 2.0 * one
        hf[:, 0, 2] = hf[:, 2, 0] = hf[:, 1, 3] = hf[:, 3, 1] = 2.0 * z
        hf[:, 2, 2] = hf[:, 3, 3] = 2.0 * z * z - 2.0 * r * r
        dv = np.column_stack([np.zeros(k), np.zeros(k), -y, x])
        hf += 2.0 * dv[:, :, None] * dv[:, None, :]
        g = gf / (2.0 * r[:, None])
        h = hf / (2.0 * r[:, None, None]) - g[:, :, None] * g[:, None, :] / r[:, None, None]
        t = self.T
        return r, g @ t, np.einsum("ji,kjl,lm->kim", t, h, t)

    def point_at(self, x: np.ndarray, z: float) -> np.ndarray:
        """The point of the line x at local height z, in input coordinates."""
        f = (z - self.z_lo) / self.length
        d = (1.0 - f) * x[:2] + f * x[2:]
        return self.origin + self.rot.T @ np.array([d[0], d[1], z])

    def moved(self, x: np.ndarray) -> AxisChart:
        a = self.point_at(x, self.z_lo)
        b = self.point_at(x, self.z_hi)
        rot = _turn(self.rot, b - a)
        # New origin: the point of the new line nearest the old origin.
        u = rot[2]
        o = a + float((self.origin - a) @ u) * u
        return AxisChart(self.q, o, rot, self.z_lo, self.z_hi)

    def stations_of(self, other: AxisChart) -> np.ndarray:
        """The station coordinates, in this chart, of the line of chart `other`."""
        u = other.axis
        out = np.empty(4)
        for k, z in enumerate((self.z_lo, self.z_hi)):
            # Where `other`'s line crosses the plane at local height z.
            t = (z - float((other.origin - self.origin) @ self.rot[2])) / float(
                u @ self.rot[2])
            p = other.origin + t * u
            loc = self.rot @ (p - self.origin)
            out[2 * k:2 * k + 2] = loc[:2]
        return out

    def lever(self, idx=None) -> np.ndarray:
        """Bound on |dr_i/dx| per unit step: sqrt((1 - f)^2 + f^2).

        f is the point's station fraction, between 0 and 1 for points between the stations.
        """
        loc = self.local(idx)
        f = (loc[:, 2] - self.z_lo) / self.length
        return np.sqrt((1.0 - f) ** 2 + f * f)


def axis_chart(q: np.ndarray, point: np.ndarray, axis: np.ndarray, *,
               pad: float = 0.0) -> AxisChart:
    """A chart on the line (point, axis) with stations at the extremes of the points."""
    rot = frame_from_axis(np.asarray(axis, dtype=np.float64))
    origin = np.asarray(point, dtype=np.float64)
    (z,) = rotate(q, origin, rot[2])
    lo, hi = float(z.min()), float(z.max())
    if hi - lo <= 0.0:
        hi, lo = lo + 1.0, lo - 1.0
    mid = 0.5 * (lo + hi)
    origin = origin + mid * rot[2]
    half = 0.5 * (hi - lo) * (1.0 + pad)
    return AxisChart(q, origin, rot, -half, half)

