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

import numpy as np

from ..errors import MachineError
from ._form import Form
from ._surfaces import (
    Z_AXIS,
    ConeSurface,
    PlaneSurface,
    SphereSurface,
    Spot,
    Surface,
    Touch,
    rot_z,
)
from ._sweep import swept_triangles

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
    "block_planes",
    "block_corners",
    "block_face_frames",
]

BLOCK_FACES = ("top", "bottom", "front", "back", "left", "right")
_SIDE_FACES = ("front", "back", "left", "right")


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
    def _touch_from(self, surf: Surface, c0, a, r, t_max, z, face, frame=None):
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
        self._r = rot_z(rotation)
        self.planes = planes  # face -> (point, normal) in the block frame
        self._surfaces: dict[str, PlaneSurface] = {}
        frames = block_face_frames(length, width, height)
        for face in BLOCK_FACES:
            p, nrm = planes[face]
            u, v, org, _ = frames[face]
            self._surfaces[face] = PlaneSurface(
                p, nrm, u, v, org, forms[face], self._face_validator(face))
        self.vertices, self.edges = block_corners(planes)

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
        frames = block_face_frames(self.length, self.width, self.height)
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


def block_face_frames(length, width, height):
    """Per face: u and v directions, the (u, v) origin and the extent along u and v."""
    ex, ey, down = np.eye(3)[0], np.eye(3)[1], -Z_AXIS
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
            n = rot_z(dev.get("squareness", 0.0)) @ n
            tau = dev.get("taper", 0.0)
            n = math.cos(tau) * n + math.sin(tau) * Z_AXIS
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


def block_corners(planes: dict) -> tuple[np.ndarray, np.ndarray]:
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

        self._surface = PlaneSurface(point, normal, self.u, self.v, corner, form, valid)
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


def tilt_frame(tilt) -> np.ndarray | None:
    """The local axes (columns x, y, axis) of a round feature tilted about x, then y.

    None for no tilt, so an upright feature keeps the exact arithmetic of the +z axis.
    """
    ax, ay = (float(a) for a in tilt)
    if ax == 0.0 and ay == 0.0:
        return None
    return _rot_y(ay) @ _rot_x(ax)


class _Round(Feature):
    """Shared parts of bores and bosses: axis along +z through (x, y) at z = top.

    `tilt` ((about x, about y), radians) turns the axis about the point (x, y, top):
    the rotation about x first, then about y.
    """

    def __init__(self, name, *, center, top, radius, length, taper, form: Form, inner,
                 tilt=(0.0, 0.0)):
        super().__init__(name)
        self.center = np.asarray(center, dtype=float)
        self.top, self.radius, self.length, self.taper = top, radius, length, taper
        q = np.array([center[0], center[1], top])
        k = math.tan(taper) * (1.0 if inner else -1.0)
        self.k = k
        self.tilt = (float(tilt[0]), float(tilt[1]))
        self.frame = tilt_frame(self.tilt)
        self.axis = Z_AXIS.copy() if self.frame is None else self.frame[:, 2].copy()
        self._wall = ConeSurface(q, radius, k, inner, (-length, 0.0), form, self.frame)
        self._q = q

    def _local(self, v: np.ndarray) -> np.ndarray:
        """A local vector (x, y, along the axis) in the part frame."""
        return v if self.frame is None else self.frame @ v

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
            e = self._local(np.array([math.cos(t), math.sin(t), 0.0]))
            rad = self.radius_at(-d)
            point = self._q + rad * e - d * self.axis
            out.append(Spot(point=point, approach=e if inner else -e))
        return out


class Bore(_Round):
    """A bore (hole) with its axis along +z (or tilted), open at the top."""

    def __init__(self, name, *, center, top, radius, depth, taper, through, form: Form,
                 tilt=(0.0, 0.0)):
        super().__init__(name, center=center, top=top, radius=radius, length=depth,
                         taper=taper, form=form, inner=True, tilt=tilt)
        self.additive = False
        self.through = through
        self.faces = ("wall",) if through else ("wall", "floor")
        self.depth = depth
        if not through:
            rb = self.radius_at(-depth)
            cxy = self._q - depth * self.axis
            ex, ey = self._local(np.eye(3)[0]), self._local(np.eye(3)[1])
            axis = self.axis

            def valid(foot):
                rel = foot - cxy
                return float(np.linalg.norm(rel - (rel @ axis) * axis)) <= rb * (1 + 1e-12)

            self._floor = PlaneSurface(cxy, axis.copy(), ex, ey, cxy, Form("face"), valid)

    def touch(self, c0, a, r, t_max, z):
        out = self._touch_from(self._wall, c0, a, r, t_max, z, "wall")
        if not self.through:
            out += self._touch_from(self._floor, c0, a, r, t_max, z, "floor")
        return out

    def removes(self, points):
        rel = points - self._q
        if self.frame is not None:
            rel = rel @ self.frame
        h = rel[:, 2]
        tol = 1e-9 * (1.0 + self.radius + self.depth)
        inside_h = (h <= tol) & (h >= -self.depth - tol)
        rad = self.radius + self.k * np.clip(h, -self.depth, 0.0)
        return inside_h & (np.hypot(rel[:, 0], rel[:, 1]) < rad - tol)

    def spots(self, face, n, rng, *, r, band, order, margin):
        return self._spots_round(n, rng, r=r, band=band, order=order, inner=True)


class Boss(_Round):
    """A boss (cylindrical stud) with its axis along +z (or tilted), standing on z = base.

    A tilt turns it about the centre of its top.
    """

    def __init__(self, name, *, center, base, radius, height, taper, form: Form,
                 tilt=(0.0, 0.0)):
        super().__init__(name, center=center, top=base + height, radius=radius,
                         length=height, taper=taper, form=form, inner=False, tilt=tilt)
        self.base, self.height = base, height
        self.faces = ("wall", "top")
        self.hole_radius = 0.0  # set by Part when a coaxial bore opens in the top
        cap = self._q.copy()
        axis = self.axis

        def valid(foot):
            rel = foot - cap
            return float(np.linalg.norm(rel - (rel @ axis) * axis)) <= radius * (1 + 1e-12)

        self._cap = PlaneSurface(cap, axis.copy(), self._local(np.eye(3)[0]),
                                 self._local(np.eye(3)[1]), cap, Form("face"), valid)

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
            return [Spot(point=self._q + f * self._local(np.array([math.cos(t), math.sin(t),
                                                                    0.0])),
                         approach=-self.axis) for t, f in zip(ang, rad, strict=True)]
        return self._spots_round(n, rng, r=r, band=band, order=order, inner=False)


class Sphere(Feature):
    """A sphere (for example a reference sphere)."""

    def __init__(self, name, *, center, radius, form: Form):
        super().__init__(name)
        self.faces = ("surface",)
        self.center, self.radius = np.asarray(center, dtype=float), radius
        self._surface = SphereSurface(self.center, radius, form)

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
