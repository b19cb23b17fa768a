"""What the circle evaluators share: the 2-D frame, distances, circle centres, results."""

from __future__ import annotations

import math

import numpy as np

from .._results import Contact
from ..errors import DegenerateGeometryError
from ._leastsq import project_to_plane
from ._minzone_core import fast_axes, rounding_tol
from ._numerics import COMPILED_FROM, arc_coverage_about, centre_and_scale
from ._results import CircleFit

__all__ = ["FLAT", "Plane", "dist", "circumcentre", "centre_2_2", "kasa_start",
           "polygon_width_lower_bound",
           "circle_result"]

FLAT = 1e-10


class Plane:
    """2-D coordinates of the input (projected onto the LS plane for 3-D input)."""

    def __init__(self, points: np.ndarray):
        self.dim = points.shape[1]
        if self.dim == 2:
            self.uv = points
            self.normal = None
        else:
            self.uv, self.origin, self.e1, self.e2, self.normal = project_to_plane(points)
        self.centroid, self.scale, self.q = centre_and_scale(self.uv)
        s, _ = fast_axes(self.q)
        if s[1] <= FLAT * s[0]:
            raise DegenerateGeometryError(
                "points are collinear; a circle needs points that are not all on one line."
            )
        self.tol = rounding_tol(float(np.abs(self.q).max()))

    def to_input(self, c: np.ndarray) -> np.ndarray:
        c2 = self.centroid + self.scale * c
        if self.dim == 2:
            return c2
        return self.origin + c2[0] * self.e1 + c2[1] * self.e2


def dist(q: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Distances from each row of q to the centre c (one compiled pass for big sets)."""
    if q.shape[0] <= COMPILED_FROM or not q.flags.c_contiguous:
        d = q - c
        return np.sqrt(np.einsum("ij,ij->i", d, d))
    from . import _ball_kernels

    out = np.empty(q.shape[0])
    _ball_kernels.radii_into(q, float(c[0]), float(c[1]),
                             float(c[2]) if q.shape[1] == 3 else 0.0, out)
    return out


def circumcentre(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Centre of the circle through three 2-D points (relative to `a` for accuracy)."""
    ba, ca = b - a, c - a
    m = 2.0 * np.array([ba, ca])
    rhs = np.array([ba @ ba, ca @ ca])
    return a + np.linalg.solve(m, rhs)


def centre_2_2(a, b, c, d) -> np.ndarray:
    """The point equidistant from a and b and from c and d (two bisectors)."""
    m = 2.0 * np.array([b - a, d - c])
    rhs = np.array([b @ b - a @ a, d @ d - c @ c])
    return np.linalg.solve(m, rhs)


def kasa_start(q: np.ndarray) -> np.ndarray:
    """Algebraic (Kasa) centre of a subsample: a start for the iterative evaluators."""
    step = max(1, q.shape[0] // 4096)
    s = q[::step]
    a = np.column_stack([s, np.ones(s.shape[0])])
    sol = np.linalg.lstsq(a, np.einsum("ij,ij->i", s, s), rcond=None)[0]
    return sol[:2] / 2.0


def circle_result(plane: Plane, c: np.ndarray, contacts, *, method: str, kind: str,
                   algorithm: str, iterations: int, certified: bool, notes,
                   condition: float = 1.0, dist: np.ndarray | None = None) -> CircleFit:
    r = (_distances(plane.q, c) if dist is None else dist) * plane.scale
    r_in, r_out = float(r.min()), float(r.max())
    radius = {"mz": 0.5 * (r_in + r_out), "mic": r_in, "mcc": r_out}[kind]
    dev = r - radius
    n = r.shape[0]
    names = ("center_x", "center_y", "radius") if plane.dim == 2 else (
        "center_u", "center_v", "radius")
    return CircleFit(
        method=method, algorithm=algorithm, n_points=n, center=plane.to_input(c),
        radius=float(radius), inner_radius=r_in, outer_radius=r_out, normal=plane.normal,
        form_error=float(r_out - r_in), deviations=dev,
        rms=math.sqrt(float(dev @ dev) / n),
        arc_coverage=arc_coverage_about(plane.q[:, 0], plane.q[:, 1], c[0], c[1]),
        covariance=None, parameter_names=names, condition_number=float(condition),
        iterations=int(iterations), certified=bool(certified),
        contacts=tuple(Contact(index=int(i), role=role, deviation=float(dev[i]))
                       for i, role in (sorted(contacts) if kind == "mz" else contacts)),
        notes=tuple(notes))




_distances = dist


def polygon_width_lower_bound(pts: np.ndarray, k: int = 16) -> float:
    """A lower bound on the least width of a 2-D point set, in O(n k).

    The extreme points in k directions are hull vertices in counter-clockwise order;
    the width of their convex polygon, an inner approximation of the hull, is exact
    over its edges and never exceeds the width of the set.
    """
    ang = np.arange(k) * (2.0 * math.pi / k)
    dirs = np.column_stack([np.cos(ang), np.sin(ang)])
    idx = np.argmax(pts @ dirs.T, axis=0)
    keep = np.concatenate([[True], idx[1:] != idx[:-1]])
    idx = idx[keep]
    if idx.size > 1 and idx[0] == idx[-1]:
        idx = idx[:-1]
    if idx.size < 3:
        return 0.0
    poly = pts[idx]
    edge = np.roll(poly, -1, axis=0) - poly
    length = np.hypot(edge[:, 0], edge[:, 1])
    ok = length > 0
    rel = poly[None, :, :] - poly[:, None, :]
    cross = np.abs(edge[:, None, 0] * rel[:, :, 1] - edge[:, None, 1] * rel[:, :, 0])
    return float((cross[ok].max(axis=1) / length[ok]).min())
