"""Contacts of a moving ball with ideal surfaces: planes, cones and spheres.

The building blocks of :mod:`._features`. Everything works in the part frame.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ._form import Form
from ._sweep import cone_band, plane_band, sphere_band

__all__ = ["Touch", "Spot", "Surface", "PlaneSurface", "ConeSurface", "SphereSurface",
           "Z_AXIS", "rot_z"]

Z_AXIS = np.array([0.0, 0.0, 1.0])


@dataclass(frozen=True)
class Touch:
    """One contact, in the part frame.

    Attributes
    ----------
    t : float
        Travel of the ball centre from the start of the move.
    centre : numpy.ndarray
        Ball centre at contact.
    normal : numpy.ndarray
        Unit outward normal of the material at the contact.
    foot : numpy.ndarray
        The touched point of the nominal surface (used to test holes).
    feature, face : str
        What was touched.
    additive : bool
        Whether the touched surface bounds added material (False for bores).
    """

    t: float
    centre: np.ndarray
    normal: np.ndarray
    foot: np.ndarray
    feature: str
    face: str | None
    additive: bool = True


@dataclass(frozen=True)
class Spot:
    """Where a manual hit aims: a nominal surface point and the direction of travel."""

    point: np.ndarray
    approach: np.ndarray


# ----------------------------------------------------------------------------------
# Smooth surfaces with form errors


class Surface:
    """A smooth nominal surface carrying a form error.

    Subclasses give ``band(c0, a, dist)`` (where the centre enters the region within
    `dist` of the surface on its free side), ``measure(c)`` (signed distance on the
    free side, foot point, normal and surface coordinates, vectorized over rows of
    `c`) and ``valid(foot)``.
    """

    form: Form

    def band(self, c0, a, dist):  # pragma: no cover - interface
        raise NotImplementedError

    def measure(self, c, full=True):  # pragma: no cover - interface
        raise NotImplementedError

    def valid(self, foot) -> bool:  # pragma: no cover - interface
        raise NotImplementedError

    def touch(self, c0: np.ndarray, a: np.ndarray, r: float, t_max: float,
              extra: float) -> tuple[float, np.ndarray, np.ndarray, np.ndarray] | None:
        """First contact: (t, centre, normal, foot) or None."""
        form = self.form
        bound = form.bound + abs(extra)
        if bound == 0.0:
            t, _ = self.band(c0, a, r)
            if t is None or t < 0.0 or t > t_max:
                return None
            c = c0 + t * a
            _, foot, n, _ = self.measure(c[None, :])
            if not self.valid(foot[0]):
                return None
            return t, c, n[0], foot[0]
        # Search the band where the deviated surface can lie, widened a little so
        # that a contact exactly at its edge is not lost to rounding.
        wide = bound * 1.01
        lo, leave = self.band(c0, a, r + wide)
        if lo is None or lo > t_max:
            return None
        hi, _ = self.band(c0, a, r - wide)
        if hi is None or hi < lo:
            hi = leave
        lo, hi = max(lo, 0.0), min(hi, t_max)
        if hi < lo:
            return None

        def gap(t: np.ndarray) -> np.ndarray:
            c = c0 + np.multiply.outer(t, a)
            dist, coords = self.measure(c, full=False)
            return dist - r - form.deviation(*coords) - extra

        k = int(min(128, max(8, math.ceil(8.0 * (hi - lo) / (2.0 * wide)))))
        ts = np.linspace(lo, hi, k + 1)
        gs = gap(ts)
        below = np.flatnonzero(gs <= 0.0)
        if below.size == 0:
            return None
        i = int(below[0])
        if i == 0:
            if lo == 0.0 and gs[0] < 0.0:
                return None  # already inside at the start: no approach from free space
            t = float(ts[0])
        else:
            from scipy.optimize import brentq  # scipy.optimize is slow to import

            t = brentq(lambda s: float(gap(np.array([s]))[0]), ts[i - 1], ts[i],
                       xtol=1e-15 * (1.0 + abs(ts[i])), rtol=1e-15)
        c = c0 + t * a
        _, foot, n, _ = self.measure(c[None, :])
        if not self.valid(foot[0]):
            return None
        return t, c, n[0], foot[0]


class PlaneSurface(Surface):
    def __init__(self, p, n, u, v, origin, form: Form, valid: Callable[[np.ndarray], bool]):
        self.p, self.n, self.u, self.v, self.origin = p, n, u, v, origin
        self.form = form
        self._valid = valid

    def band(self, c0, a, dist):
        return plane_band(c0, a, self.p, self.n, dist)

    def measure(self, c, full=True):
        dist = (c - self.p) @ self.n
        foot = c - dist[:, None] * self.n
        rel = foot - self.origin
        coords = (rel @ self.u, rel @ self.v)
        if not full:
            return dist, coords
        return dist, foot, np.broadcast_to(self.n, c.shape), coords

    def valid(self, foot):
        return self._valid(foot)


class ConeSurface(Surface):
    """rho = r0 + k h about the axis (q, w); a bore if `inner`.

    `frame` is None for the axis +z (theta from +x), or a rotation matrix whose
    columns are the local x, y and axis w: a tilted bore or boss, theta measured from
    the tilted x.
    """

    def __init__(self, q, r0, k, inner, h_range, form: Form, frame=None):
        self.q, self.r0, self.k, self.inner = q, r0, k, inner
        self.h_lo, self.h_hi = h_range
        self.s = math.sqrt(1.0 + k * k)
        self.form = form
        self.frame = None if frame is None else np.asarray(frame, dtype=float)
        self.w = Z_AXIS if frame is None else self.frame[:, 2].copy()

    def band(self, c0, a, dist):
        shift = dist * self.s
        r0 = self.r0 - shift if self.inner else self.r0 + shift
        return cone_band(c0, a, self.q, self.w, r0, self.k, inner=self.inner)

    def measure(self, c, full=True):
        rel = c - self.q
        if self.frame is not None:
            rel = rel @ self.frame  # local coordinates
        h = rel[:, 2]
        x, y = rel[:, 0], rel[:, 1]
        rho = np.hypot(x, y)
        k, s = self.k, self.s
        off = (rho - (self.r0 + k * h)) / s
        theta = np.arctan2(y, x)
        if not full:
            return (-off if self.inner else off), (theta,)
        safe = np.where(rho > 0.0, rho, 1.0)
        ex, ey = np.where(rho > 0.0, x / safe, 1.0), np.where(rho > 0.0, y / safe, 0.0)
        rho_f = rho - off / s
        h_f = h + off * k / s
        foot = np.empty_like(c)
        nrm = np.empty_like(c)
        if self.frame is None:
            foot[:, 0] = self.q[0] + rho_f * ex
            foot[:, 1] = self.q[1] + rho_f * ey
            foot[:, 2] = self.q[2] + h_f
            nrm[:, 0], nrm[:, 1], nrm[:, 2] = ex / s, ey / s, -k / s
        else:
            foot[:] = self.q + np.column_stack([rho_f * ex, rho_f * ey, h_f]) @ self.frame.T
            nrm[:] = np.column_stack([ex / s, ey / s, np.full_like(ex, -k / s)]) @ self.frame.T
        if self.inner:
            off, nrm = -off, -nrm
        return off, foot, nrm, (theta,)

    def valid(self, foot):
        h = float((np.asarray(foot) - self.q) @ self.w)
        tol = 1e-9 * (1.0 + abs(self.h_lo))
        return self.h_lo - tol <= h <= self.h_hi + tol


class SphereSurface(Surface):
    def __init__(self, centre, radius, form: Form):
        self.c, self.radius, self.form = centre, radius, form

    def band(self, c0, a, dist):
        return sphere_band(c0, a, self.c, self.radius + dist)

    def measure(self, c, full=True):
        rel = c - self.c
        rho = np.linalg.norm(rel, axis=1)
        unit = rel / np.where(rho > 0.0, rho, 1.0)[:, None]
        az = np.arctan2(unit[:, 1], unit[:, 0])
        el = np.arcsin(np.clip(unit[:, 2], -1.0, 1.0))
        if not full:
            return rho - self.radius, (az, el)
        return rho - self.radius, self.c + self.radius * unit, unit, (az, el)

    def valid(self, foot):
        return True


# ----------------------------------------------------------------------------------
# Features


def rot_z(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
