"""The virtual features: where a moving probe ball touches each of them.

Everything here works in the *part frame* (the frame the part's TOML describes). A
feature answers three questions:

* :meth:`Feature.touch`: the first contact of a ball moving along a line;
* :meth:`Feature.spots`: where an operator would take manual hits on one of its faces;
* :meth:`Feature.removes`: whether it cuts away material at some points (bores do).

Contacts on ideal surfaces are exact. Form errors are displacements along the nominal
normal evaluated at the foot point of the ball centre (the small-slope approximation:
the ball is assumed smaller than the curvature radius of the error, so it does not
bridge a defect). Block edges and corners are exact rounded contacts; the rims of
bores, bosses and plane patches are not modelled as contact geometry.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._config import Table
from ..errors import MachineError
from ._form import Form, read_form
from ._sweep import cone_band, plane_band, sphere_band, swept_triangles

__all__ = [
    "Touch",
    "Feature",
    "Block",
    "PlanePatch",
    "Bore",
    "Boss",
    "Sphere",
    "MeshPart",
    "FEATURE_TYPES",
    "BLOCK_FACES",
    "read_feature",
]

BLOCK_FACES = ("top", "bottom", "front", "back", "left", "right")
_SIDE_FACES = ("front", "back", "left", "right")
_Z = np.array([0.0, 0.0, 1.0])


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


class _Surface:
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


class _PlaneSurface(_Surface):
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


class _ConeSurface(_Surface):
    """rho = r0 + k h about the axis (q, +z); a bore if `inner`."""

    def __init__(self, q, r0, k, inner, h_range, form: Form):
        self.q, self.r0, self.k, self.inner = q, r0, k, inner
        self.h_lo, self.h_hi = h_range
        self.s = math.sqrt(1.0 + k * k)
        self.form = form

    def band(self, c0, a, dist):
        shift = dist * self.s
        r0 = self.r0 - shift if self.inner else self.r0 + shift
        return cone_band(c0, a, self.q, _Z, r0, self.k, inner=self.inner)

    def measure(self, c, full=True):
        rel = c - self.q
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
        foot[:, 0] = self.q[0] + rho_f * ex
        foot[:, 1] = self.q[1] + rho_f * ey
        foot[:, 2] = self.q[2] + h_f
        nrm = np.empty_like(c)
        nrm[:, 0], nrm[:, 1], nrm[:, 2] = ex / s, ey / s, -k / s
        if self.inner:
            off, nrm = -off, -nrm
        return off, foot, nrm, (theta,)

    def valid(self, foot):
        h = foot[2] - self.q[2]
        tol = 1e-9 * (1.0 + abs(self.h_lo))
        return self.h_lo - tol <= h <= self.h_hi + tol


class _SphereSurface(_Surface):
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


def _rot_z(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


class Feature:
    """Base of the virtual features (part frame).

    Attributes
    ----------
    name : str
        The feature's name in the run file.
    additive : bool
        False for features that remove material (bores).
    faces : tuple of str
        The face names that contacts report.
    """

    def __init__(self, name: str) -> None:
        self.name = name
        self.additive = True
        self.faces: tuple[str, ...] = ()

    def touch(self, c0: np.ndarray, a: np.ndarray, r: float, t_max: float,
              z: float) -> list[Touch]:
        """Candidate first contacts of a ball (radius r) moving from c0 along a.

        `z` is the standard normal draw of this probing for roughness.
        """
        raise NotImplementedError

    def removes(self, points: np.ndarray) -> np.ndarray:
        """Whether material at these points has been cut away by this feature."""
        return np.zeros(len(points), dtype=bool)

    def spots(self, face: str | None, n: int, rng: np.random.Generator, *,
              r: float, band: tuple[float, float] | None, order: str | None,
              margin: float) -> list[Spot]:
        """Aim points of `n` manual hits on `face`, in the default or given order."""
        raise NotImplementedError

    # helpers for subclasses
    def _touch_from(self, surf: _Surface, c0, a, r, t_max, z, face, frame=None):
        extra = z * surf.form.roughness
        found = surf.touch(c0, a, r, t_max, extra)
        if found is None:
            return []
        t, c, n, foot = found
        if frame is not None:
            c, n, foot = frame(c, n, foot)
        return [Touch(t=t, centre=c, normal=n, foot=foot, feature=self.name, face=face,
                      additive=self.additive)]


def _strata(n: int, lo: float, hi: float, rng: np.random.Generator) -> np.ndarray:
    """One uniform draw in each of n equal cells of [lo, hi], ascending."""
    cells = (np.arange(n) + rng.uniform(0.0, 1.0, n)) / n
    return lo + (hi - lo) * cells


def _angles(n: int, rng: np.random.Generator) -> np.ndarray:
    """N angles spread round the circle: one per 360/n cell, random phase, ascending."""
    phase = rng.uniform(0.0, 2.0 * math.pi)
    jitter = rng.uniform(-0.3, 0.3, n)
    return phase + 2.0 * math.pi * (np.arange(n) + jitter) / n


class Block(Feature):
    """A rectangular block: front-left-top corner at `origin`, x along the length.

    The faces are planes that may be offset, out of square (rotated about the
    vertical through their centre) and tapered (rotated about their top edge); the
    top and bottom may be tilted. The block is the convex solid they bound.
    """

    def __init__(self, name: str, *, length: float, width: float, height: float,
                 origin: np.ndarray, rotation: float, planes: dict, forms: dict[str, Form]):
        super().__init__(name)
        self.faces = BLOCK_FACES
        self.length, self.width, self.height = length, width, height
        self.origin = np.asarray(origin, dtype=float)
        self.rotation = rotation
        self._r = _rot_z(rotation)
        self.planes = planes  # face -> (point, normal) in the block frame
        self._surfaces: dict[str, _PlaneSurface] = {}
        frames = _block_face_frames(length, width, height)
        for face in BLOCK_FACES:
            p, nrm = planes[face]
            u, v, org, _ = frames[face]
            self._surfaces[face] = _PlaneSurface(
                p, nrm, u, v, org, forms[face], self._face_validator(face))
        self.vertices, self.edges = _block_corners(planes)

    def _face_validator(self, face: str) -> Callable[[np.ndarray], bool]:
        others = [(p, n) for f, (p, n) in self.planes.items() if f != face]
        tol = 1e-9 * (1.0 + max(self.length, self.width, self.height))

        def valid(foot: np.ndarray) -> bool:
            return all(float((foot - p) @ n) <= tol for p, n in others)

        return valid

    # frame changes
    def _to_local(self, p: np.ndarray) -> np.ndarray:
        return self._r.T @ (p - self.origin)

    def _from_local(self, c, n, foot):
        return (self.origin + self._r @ c, self._r @ n, self.origin + self._r @ foot)

    def touch(self, c0, a, r, t_max, z):
        lc0, la = self._to_local(c0), self._r.T @ a
        out: list[Touch] = []
        for face, surf in self._surfaces.items():
            out += self._touch_from(surf, lc0, la, r, t_max, z, face, self._from_local)
        empty = np.zeros((0, 3, 3))
        hit = swept_triangles(lc0, la, r, t_max, empty, np.zeros((0, 3)), self.edges,
                              self.vertices)
        if hit is not None:
            t, foot = hit
            c = lc0 + t * la
            n = (c - foot) / np.linalg.norm(c - foot)
            c, n, foot = self._from_local(c, n, foot)
            out.append(Touch(t=t, centre=c, normal=n, foot=foot, feature=self.name,
                             face="edge"))
        return out

    def spots(self, face, n, rng, *, r, band, order, margin):
        frames = _block_face_frames(self.length, self.width, self.height)
        u, v, org, (lu, lv) = frames[face]
        p, nrm = self.planes[face]
        m_u = max(margin * lu, r)
        out = []
        if face in ("top", "bottom"):
            m_v = max(margin * lv, r)
            cu, cv = 0.5 * lu, 0.5 * lv
            ang = _angles(n, rng)
            if face == "bottom":
                ang = -ang  # counter-clockwise seen from below
            frac = rng.uniform(0.45, 1.0, n)
            uu = cu + frac * (cu - m_u) * np.cos(ang)
            vv = cv + frac * (cv - m_v) * np.sin(ang)
        else:
            uu = _strata(n, m_u, lu - m_u, rng)
            lo, hi = band if band is not None else (0.25 * lv, 0.75 * lv)
            vv = rng.uniform(lo, hi, n)
        if order in ("right_to_left", "back_to_front", "cw"):
            uu, vv = uu[::-1], vv[::-1]
        for ui, vi in zip(uu, vv, strict=True):
            nominal = org + ui * u + vi * v
            # put the aim point on the (possibly tilted) face plane
            nominal = nominal - float((nominal - p) @ nrm) * nrm
            out.append(Spot(point=self.origin + self._r @ nominal,
                            approach=-(self._r @ nrm)))
        return out


def _block_face_frames(length, width, height):
    """Per face: u and v directions, the (u, v) origin and the extent along u and v."""
    ex, ey, down = np.eye(3)[0], np.eye(3)[1], -_Z
    return {
        "top": (ex, ey, np.zeros(3), (length, width)),
        "bottom": (ex, ey, np.array([0.0, 0.0, -height]), (length, width)),
        "front": (ex, down, np.zeros(3), (length, height)),
        "back": (ex, down, np.array([0.0, width, 0.0]), (length, height)),
        "left": (ey, down, np.zeros(3), (width, height)),
        "right": (ey, down, np.array([length, 0.0, 0.0]), (width, height)),
    }


def block_planes(length, width, height, deviations: dict) -> dict:
    """The six face planes (point, outward normal) of a block in its own frame.

    `deviations` maps a face to a dict with ``offset`` (length), ``squareness`` and
    ``taper`` (radians, side faces) or ``tilt`` ((about x, about y), top and bottom).
    """
    L, W, H = length, width, height
    nominal = {
        "top": (np.array([L / 2, W / 2, 0.0]), np.array([0.0, 0.0, 1.0])),
        "bottom": (np.array([L / 2, W / 2, -H]), np.array([0.0, 0.0, -1.0])),
        "front": (np.array([L / 2, 0.0, 0.0]), np.array([0.0, -1.0, 0.0])),
        "back": (np.array([L / 2, W, 0.0]), np.array([0.0, 1.0, 0.0])),
        "left": (np.array([0.0, W / 2, 0.0]), np.array([-1.0, 0.0, 0.0])),
        "right": (np.array([L, W / 2, 0.0]), np.array([1.0, 0.0, 0.0])),
    }
    out = {}
    for face, (p, n) in nominal.items():
        dev = deviations.get(face, {})
        if face in _SIDE_FACES:
            # pivot: the vertical through the face centre, then the top edge
            n = _rot_z(dev.get("squareness", 0.0)) @ n
            tau = dev.get("taper", 0.0)
            n = math.cos(tau) * n + math.sin(tau) * _Z
        else:
            ax, ay = dev.get("tilt", (0.0, 0.0))
            n = _rot_y(ay) @ (_rot_x(ax) @ n)
        n = n / np.linalg.norm(n)
        out[face] = (p + dev.get("offset", 0.0) * n, n)
    return out


def _rot_x(angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _rot_y(angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def _block_corners(planes: dict) -> tuple[np.ndarray, np.ndarray]:
    """The 8 vertices and 12 edges of the hexahedron bounded by the six planes."""
    pick = {}
    for i, xs in enumerate(("left", "right")):
        for j, ys in enumerate(("front", "back")):
            for k, zs in enumerate(("top", "bottom")):
                rows = [planes[f] for f in (xs, ys, zs)]
                m = np.array([n for _, n in rows])
                rhs = np.array([float(p @ n) for p, n in rows])
                pick[(i, j, k)] = np.linalg.solve(m, rhs)
    verts = np.array(list(pick.values()))
    edges = []
    for (i, j, k), v in pick.items():
        for d in range(3):
            key = [i, j, k]
            if key[d] == 0:
                key[d] = 1
                edges.append((v, pick[tuple(key)]))
    return verts, np.array(edges)


class PlanePatch(Feature):
    """A rectangular patch of a plane; the material lies behind its normal."""

    def __init__(self, name, *, point, normal, u, size, form: Form):
        super().__init__(name)
        self.faces = ("face",)
        self.point, self.normal = point, normal
        self.u = u
        self.v = np.cross(normal, u)
        self.size = size
        corner = point - 0.5 * size[0] * self.u - 0.5 * size[1] * self.v
        half = 0.5 * np.asarray(size)
        tol = 1e-9 * (1.0 + float(max(size)))

        def valid(foot):
            rel = foot - point
            return abs(float(rel @ self.u)) <= half[0] + tol and \
                abs(float(rel @ self.v)) <= half[1] + tol

        self._surface = _PlaneSurface(point, normal, self.u, self.v, corner, form, valid)
        self._corner = corner

    def touch(self, c0, a, r, t_max, z):
        return self._touch_from(self._surface, c0, a, r, t_max, z, "face")

    def spots(self, face, n, rng, *, r, band, order, margin):
        lu, lv = self.size
        ang = _angles(n, rng)
        if order == "cw":
            ang = ang[::-1]
        frac = rng.uniform(0.45, 1.0, n)
        hu, hv = 0.5 * lu - max(margin * lu, r), 0.5 * lv - max(margin * lv, r)
        return [Spot(point=self.point + f * (hu * math.cos(t) * self.u
                                             + hv * math.sin(t) * self.v),
                     approach=-self.normal) for t, f in zip(ang, frac, strict=True)]


class _Round(Feature):
    """Shared parts of bores and bosses: axis along +z through (x, y) at z = top."""

    def __init__(self, name, *, center, top, radius, length, taper, form: Form, inner):
        super().__init__(name)
        self.center = np.asarray(center, dtype=float)
        self.top, self.radius, self.length, self.taper = top, radius, length, taper
        q = np.array([center[0], center[1], top])
        k = math.tan(taper) * (1.0 if inner else -1.0)
        self.k = k
        self._wall = _ConeSurface(q, radius, k, inner, (-length, 0.0), form)
        self._q = q

    def radius_at(self, h: float) -> float:
        """The nominal radius at height h above the top (h <= 0)."""
        return self.radius + self.k * h

    def _spots_round(self, n, rng, *, r, band, order, inner):
        lo, hi = band if band is not None else (0.25 * self.length, 0.75 * self.length)
        ang = _angles(n, rng)
        if order == "cw":
            ang = ang[::-1]
        out = []
        for t, d in zip(ang, rng.uniform(lo, hi, n), strict=True):
            e = np.array([math.cos(t), math.sin(t), 0.0])
            rad = self.radius_at(-d)
            point = self._q + rad * e - d * _Z
            out.append(Spot(point=point, approach=e if inner else -e))
        return out


class Bore(_Round):
    """A bore (hole) with its axis along +z, open at the top."""

    def __init__(self, name, *, center, top, radius, depth, taper, through, form: Form):
        super().__init__(name, center=center, top=top, radius=radius, length=depth,
                         taper=taper, form=form, inner=True)
        self.additive = False
        self.through = through
        self.faces = ("wall",) if through else ("wall", "floor")
        self.depth = depth
        if not through:
            rb = self.radius_at(-depth)
            cxy = self._q.copy()
            cxy[2] = top - depth

            def valid(foot):
                return math.hypot(foot[0] - cxy[0], foot[1] - cxy[1]) <= rb * (1 + 1e-12)

            self._floor = _PlaneSurface(cxy, _Z.copy(), np.eye(3)[0], np.eye(3)[1],
                                        cxy, Form("face"), valid)

    def touch(self, c0, a, r, t_max, z):
        out = self._touch_from(self._wall, c0, a, r, t_max, z, "wall")
        if not self.through:
            out += self._touch_from(self._floor, c0, a, r, t_max, z, "floor")
        return out

    def removes(self, points):
        rel = points - self._q
        h = rel[:, 2]
        tol = 1e-9 * (1.0 + self.radius + self.depth)
        inside_h = (h <= tol) & (h >= -self.depth - tol)
        rad = self.radius + self.k * np.clip(h, -self.depth, 0.0)
        return inside_h & (np.hypot(rel[:, 0], rel[:, 1]) < rad - tol)

    def spots(self, face, n, rng, *, r, band, order, margin):
        return self._spots_round(n, rng, r=r, band=band, order=order, inner=True)


class Boss(_Round):
    """A boss (cylindrical stud) with its axis along +z, standing on z = base."""

    def __init__(self, name, *, center, base, radius, height, taper, form: Form):
        super().__init__(name, center=center, top=base + height, radius=radius,
                         length=height, taper=taper, form=form, inner=False)
        self.base, self.height = base, height
        self.faces = ("wall", "top")
        self.hole_radius = 0.0  # set by Part when a coaxial bore opens in the top
        cap = self._q.copy()

        def valid(foot):
            return math.hypot(foot[0] - cap[0], foot[1] - cap[1]) <= radius * (1 + 1e-12)

        self._cap = _PlaneSurface(cap, _Z.copy(), np.eye(3)[0], np.eye(3)[1], cap,
                                  Form("face"), valid)

    def touch(self, c0, a, r, t_max, z):
        return (self._touch_from(self._wall, c0, a, r, t_max, z, "wall")
                + self._touch_from(self._cap, c0, a, r, t_max, z, "top"))

    def spots(self, face, n, rng, *, r, band, order, margin):
        if face == "top":
            ang = _angles(n, rng)
            if order == "cw":
                ang = ang[::-1]
            inner = max(self.hole_radius, 0.45 * self.radius * (self.hole_radius == 0.0))
            width = self.radius - inner
            lo = inner + r + margin * width if self.hole_radius else inner
            hi = max(self.radius - r - margin * width, lo)
            rad = rng.uniform(lo, hi, n)
            return [Spot(point=self._q + f * np.array([math.cos(t), math.sin(t), 0.0]),
                         approach=-_Z) for t, f in zip(ang, rad, strict=True)]
        return self._spots_round(n, rng, r=r, band=band, order=order, inner=False)


class Sphere(Feature):
    """A sphere (for example a reference sphere)."""

    def __init__(self, name, *, center, radius, form: Form):
        super().__init__(name)
        self.faces = ("surface",)
        self.center, self.radius = np.asarray(center, dtype=float), radius
        self._surface = _SphereSurface(self.center, radius, form)

    def touch(self, c0, a, r, t_max, z):
        return self._touch_from(self._surface, c0, a, r, t_max, z, "surface")

    def spots(self, face, n, rng, *, r, band, order, margin):
        lo, hi = band if band is not None else (math.radians(15), math.radians(60))
        ang = _angles(n, rng)
        if order == "cw":
            ang = ang[::-1]
        out = []
        for t, el in zip(ang, rng.uniform(lo, hi, n), strict=True):
            e = np.array([math.cos(el) * math.cos(t), math.cos(el) * math.sin(t),
                          math.sin(el)])
            out.append(Spot(point=self.center + self.radius * e, approach=-e))
        return out


class MeshPart(Feature):
    """A triangle mesh (STL, OBJ, ...), touched exactly by the swept ball."""

    def __init__(self, name, *, triangles: np.ndarray, roughness: float, source: str):
        super().__init__(name)
        self.faces = ("surface",)
        self.triangles = triangles
        self.roughness = roughness
        self.source = source
        e1 = triangles[:, 1] - triangles[:, 0]
        e2 = triangles[:, 2] - triangles[:, 0]
        nrm = np.cross(e1, e2)
        norm = np.linalg.norm(nrm, axis=1)
        keep = norm > 0.0
        self.triangles = triangles[keep]
        self.normals = nrm[keep] / norm[keep, None]
        tri = self.triangles
        verts, inverse = np.unique(tri.reshape(-1, 3), axis=0, return_inverse=True)
        idx = inverse.reshape(-1, 3)
        pairs = np.sort(np.concatenate([idx[:, [0, 1]], idx[:, [1, 2]], idx[:, [2, 0]]]),
                        axis=1)
        pairs = np.unique(pairs, axis=0)
        self.vertices = verts
        self.edges = verts[pairs]
        self._centroids = tri.mean(axis=1)
        self._radii = np.max(np.linalg.norm(tri - self._centroids[:, None], axis=2), axis=1)
        self._edge_mid = self.edges.mean(axis=1)
        self._edge_rad = 0.5 * np.linalg.norm(self.edges[:, 1] - self.edges[:, 0], axis=1)

    def touch(self, c0, a, r, t_max, z):
        rr = r + z * self.roughness
        # Broad phase: keep elements whose bounding sphere can reach the swept segment.
        def near(points, radii):
            rel = points - c0
            s = np.clip(rel @ a, 0.0, t_max)
            d = np.linalg.norm(rel - s[:, None] * a, axis=1)
            return d <= radii + rr

        ti = near(self._centroids, self._radii)
        ei = near(self._edge_mid, self._edge_rad)
        vi = near(self.vertices, np.zeros(len(self.vertices)))
        if not (ti.any() or ei.any() or vi.any()):
            return []
        hit = swept_triangles(c0, a, rr, t_max, self.triangles[ti], self.normals[ti],
                              self.edges[ei], self.vertices[vi])
        if hit is None:
            return []
        t, foot = hit
        c = c0 + t * a
        n = (c - foot) / np.linalg.norm(c - foot)
        return [Touch(t=t, centre=c, normal=n, foot=foot, feature=self.name,
                      face="surface")]

    def spots(self, face, n, rng, *, r, band, order, margin):
        # The run-file reader makes mesh targets list their points, so this is a guard.
        raise MachineError(f"manual hits on the mesh {self.name!r} need explicit points.")


FEATURE_TYPES = ("block", "plane", "bore", "boss", "sphere", "mesh")


# ----------------------------------------------------------------------------------
# Reading features from the run file


@dataclass
class ReadContext:
    """What feature readers need besides their table."""

    probe_radius: float
    base_dir: Path


_MESH_CACHE: dict[tuple, np.ndarray] = {}


def read_feature(t: Table, ctx: ReadContext) -> Feature:
    """Build one feature from its ``[[features]]`` table (validated)."""
    name = t.string("name")
    if not name.strip():
        raise t.fail("name", "must be a non-empty string.")
    kind = t.choice("type", FEATURE_TYPES)
    reader = {"block": _read_block, "plane": _read_plane, "bore": _read_bore,
              "boss": _read_boss, "sphere": _read_sphere, "mesh": _read_mesh}[kind]
    feature = reader(t, name, ctx)
    t.close()
    return feature


def _read_block(t: Table, name: str, ctx: ReadContext) -> Block:
    length = t.real("length", positive=True)
    width = t.real("width", positive=True)
    height = t.real("height", positive=True)
    origin = t.vector("origin", 3, default=[0.0, 0.0, 0.0])
    rotation = t.angle("rotation", default=0.0)
    rough = t.real("roughness", default=0.0, nonnegative=True)
    faces_t = t.table("faces", default=None)
    deviations: dict[str, dict] = {}
    forms: dict[str, Form] = {}
    frames = _block_face_frames(length, width, height)
    face_tables = {}
    if faces_t is not None:
        for face, _ in list(faces_t.items()):
            if face not in BLOCK_FACES:
                listed = ", ".join(repr(f) for f in BLOCK_FACES)
                raise faces_t.fail(face, f"is not a block face; the faces are {listed}.")
            face_tables[face] = faces_t.table(face)
    limit = math.radians(20.0)
    for face in BLOCK_FACES:
        ft = face_tables.get(face)
        ext = frames[face][3]
        if ft is None:
            forms[face] = Form("face", roughness=rough, length=ext[0])
            continue
        dev: dict = {"offset": ft.real("offset", default=0.0)}
        if face in _SIDE_FACES:
            for key in ("squareness", "taper"):
                val = ft.angle(key, default=0.0)
                if abs(val) > limit:
                    raise ft.fail(key, f"must be within +-20 degrees, got "
                                  f"{math.degrees(val):.6g}.")
                dev[key] = val
            if ft.has("tilt"):
                raise ft.fail("tilt", "is for the top and bottom faces; side faces take "
                              "'squareness' and 'taper'.")
        else:
            if ft.has("squareness") or ft.has("taper"):
                bad = "squareness" if ft.has("squareness") else "taper"
                raise ft.fail(bad, "is for the side faces; the top and bottom take "
                              "'tilt' = [about x, about y] in degrees.")
            tilt = np.radians(ft.vector("tilt", 2, default=[0.0, 0.0]))
            if np.any(np.abs(tilt) > limit):
                raise ft.fail("tilt", f"must be within +-20 degrees, got "
                              f"{np.degrees(tilt).tolist()}.")
            dev["tilt"] = (float(tilt[0]), float(tilt[1]))
        forms[face] = read_form(ft, "face", extent=ext, roughness=rough)
        ft.close()
        deviations[face] = dev
    planes = block_planes(length, width, height, deviations)
    verts, _ = _block_corners(planes)
    tol = 1e-9 * max(length, width, height)
    for v in verts:
        for face, (p, n) in planes.items():
            if float((v - p) @ n) > tol:
                raise t.fail("faces", f"the face deviations are too large for a block of "
                             f"{length:g} x {width:g} x {height:g}: the {face} face no "
                             "longer bounds it.")
    return Block(name, length=length, width=width, height=height, origin=origin,
                 rotation=rotation, planes=planes, forms=forms)


def _read_plane(t: Table, name: str, ctx: ReadContext) -> PlanePatch:
    point = t.vector("point", 3, default=[0.0, 0.0, 0.0])
    normal = t.vector("normal", 3, default=[0.0, 0.0, 1.0], unit=True)
    size = t.vector("size", 2)
    if np.any(size <= 0):
        raise t.fail("size", f"must hold two positive lengths, got {size.tolist()}.")
    if t.has("direction"):
        u = t.vector("direction", 3, unit=True)
        u = u - float(u @ normal) * normal
        if np.linalg.norm(u) < 1e-9:
            raise t.fail("direction", "must not be parallel to 'normal'.")
    else:
        ref = np.eye(3)[0] if abs(normal[0]) < 0.9 else np.eye(3)[1]
        u = ref - float(ref @ normal) * normal
    u = u / np.linalg.norm(u)
    form = read_form(t, "face", extent=(float(size[0]), float(size[1])))
    return PlanePatch(name, point=point, normal=normal, u=u, size=size, form=form)


def _read_round_common(t: Table):
    center = t.vector("center", 2)
    radius = t.real("radius", positive=True)
    taper = t.angle("taper", default=0.0)
    if abs(taper) >= math.radians(45.0):
        raise t.fail("taper", f"must be within +-45 degrees, got {math.degrees(taper):.6g}.")
    return center, radius, taper


def _check_probe_fits(t: Table, key: str, radius: float, ctx: ReadContext, what: str):
    if radius <= ctx.probe_radius:
        raise t.fail(key, f"must be larger than the probe radius ({ctx.probe_radius:g}) so "
                     f"that the ball fits in the {what}, got {radius:g}.")


def _read_bore(t: Table, name: str, ctx: ReadContext) -> Bore:
    center, radius, taper = _read_round_common(t)
    depth = t.real("depth", positive=True)
    top = t.real("top", default=0.0)
    through = t.boolean("through", default=False)
    _check_probe_fits(t, "radius", radius, ctx, "bore")
    bottom = radius - math.tan(taper) * depth
    if bottom <= ctx.probe_radius:
        raise t.fail("taper", f"narrows the bore to radius {bottom:g} at its bottom, which "
                     f"is not larger than the probe radius ({ctx.probe_radius:g}).")
    form = read_form(t, "circle", radius=radius, inner=True)
    return Bore(name, center=center, top=top, radius=radius, depth=depth, taper=taper,
                through=through, form=form)


def _read_boss(t: Table, name: str, ctx: ReadContext) -> Boss:
    center, radius, taper = _read_round_common(t)
    height = t.real("height", positive=True)
    base = t.real("base", default=0.0)
    form = read_form(t, "circle", radius=radius)
    return Boss(name, center=center, base=base, radius=radius, height=height, taper=taper,
                form=form)


def _read_sphere(t: Table, name: str, ctx: ReadContext) -> Sphere:
    center = t.vector("center", 3)
    radius = t.real("radius", positive=True)
    form = read_form(t, "sphere", radius=radius)
    return Sphere(name, center=center, radius=radius, form=form)


def _read_mesh(t: Table, name: str, ctx: ReadContext) -> MeshPart:
    file = t.string("file")
    path = Path(file)
    if not path.is_absolute():
        path = ctx.base_dir / path
    scale = t.real("scale", default=1.0, positive=True)
    origin = t.vector("origin", 3, default=[0.0, 0.0, 0.0])
    rotation = t.angle("rotation", default=0.0)
    rough = t.real("roughness", default=0.0, nonnegative=True)
    for key in ("lobes", "defects"):
        if t.has(key):
            raise t.fail(key, "is not available for mesh features (only 'roughness').")
    stat = path.stat() if path.is_file() else None
    key = (str(path.resolve()), stat.st_mtime_ns, stat.st_size) if stat else None
    tri = _MESH_CACHE.get(key) if key else None
    if tri is None:
        tri = _load_mesh(t, path)
        if key:
            if len(_MESH_CACHE) >= 8:  # Monte Carlo rebuilds set-ups: keep a few meshes
                _MESH_CACHE.pop(next(iter(_MESH_CACHE)))
            _MESH_CACHE[key] = tri
    tri = scale * tri
    tri = tri @ _rot_z(rotation).T + origin
    return MeshPart(name, triangles=tri, roughness=rough, source=str(path))


def _load_mesh(t: Table, path: Path) -> np.ndarray:
    if not path.is_file():
        raise t.fail("file", f"names no readable file: {str(path)!r} does not exist.")
    import trimesh  # heavy: load only when a mesh is used

    try:
        mesh = trimesh.load(str(path), force="mesh")
    except Exception as exc:  # noqa: BLE001 - trimesh raises many types
        raise t.fail("file", f"could not be read as a mesh ({type(exc).__name__}: "
                     f"{exc}).") from None
    tri = np.asarray(getattr(mesh, "triangles", np.zeros((0, 3, 3))), dtype=float)
    if tri.ndim != 3 or len(tri) == 0:
        raise t.fail("file", f"holds no triangles: {str(path)!r}.")
    return tri
