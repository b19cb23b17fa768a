"""Form errors of a virtual feature: harmonic lobes, localized defects, roughness.

A form error is a displacement ``d`` of the real surface along the nominal outward
normal of the material, positive where material is added. Each feature evaluates it at
the foot point of a contact, in the feature's own surface coordinates:

* circular features (bore, boss): the angle about the axis;
* faces and planes: in-face coordinates ``(u, v)``;
* spheres: azimuth and elevation.

Lobes change the feature's size: ``r(theta) = r0 + a cos(k theta + phase)`` for circles
(a larger radius), ``h(u) = a cos(2 pi k u / length + phase)`` for faces (outward).
Defects remove material (positive depth) or add it (negative depth) over a patch: an
arc of cone angle Theta_e on circles (the thesis's Fig. 3.1), a cone about a direction
on spheres, a disc of diameter `width` on faces. Within the patch the profile is
``"flat"`` (the full depth everywhere), ``"triangle"`` or ``"cosine"`` (raised cosine).
Roughness is an independent normal deviation drawn afresh for every contact.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._config import Table

__all__ = ["Lobe", "Defect", "Form", "read_form", "PROFILES"]

PROFILES = ("cosine", "flat", "triangle")
_TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class Lobe:
    """One harmonic: `order` waves of `amplitude`, shifted by `phase` (radians)."""

    order: int
    amplitude: float
    phase: float


@dataclass(frozen=True)
class Defect:
    """A localized defect.

    `at` is its centre (an angle, or a pair of coordinates), `half_width` its half
    cone angle (radians) or its radius (length), `depth` the material removed at its
    deepest (negative for a bump) and `profile` its shape.
    """

    at: tuple[float, ...]
    half_width: float
    depth: float
    profile: str

    def shape(self, x: np.ndarray) -> np.ndarray:
        """Profile at normalized distances `x` from the centre (0 outside x < 1)."""
        x = np.abs(x)
        inside = x < 1.0
        if self.profile == "flat":
            return inside.astype(float)
        if self.profile == "triangle":
            return np.where(inside, 1.0 - x, 0.0)
        return np.where(inside, 0.5 * (1.0 + np.cos(math.pi * np.minimum(x, 1.0))), 0.0)


@dataclass(frozen=True)
class Form:
    """The form error of one surface.

    Attributes
    ----------
    kind : str
        ``"circle"``, ``"face"`` or ``"sphere"``: which coordinates it takes.
    lobes, defects : tuple
        The harmonic lobes and localized defects.
    roughness : float
        1-sigma of the random normal deviation per contact.
    length : float
        For faces, the length along u over which `Lobe.order` waves fit.
    inner : bool
        For circles: the material lies outside (a bore), so a larger radius removes
        material.
    """

    kind: str
    lobes: tuple[Lobe, ...] = ()
    defects: tuple[Defect, ...] = ()
    roughness: float = 0.0
    length: float = 1.0
    inner: bool = False

    @property
    def bound(self) -> float:
        """An upper bound of the deterministic deviation |d|."""
        return (sum(abs(lb.amplitude) for lb in self.lobes)
                + sum(abs(df.depth) for df in self.defects))

    @property
    def is_perfect(self) -> bool:
        """No deterministic form error (roughness aside)."""
        return self.bound == 0.0

    def deviation(self, *coords: np.ndarray) -> np.ndarray:
        """The material-added displacement d at surface coordinates `coords`."""
        first = np.asarray(coords[0], dtype=float)
        d = np.zeros_like(first)
        if self.kind == "face":
            u, v = first, np.asarray(coords[1], dtype=float)
            for lb in self.lobes:
                d += lb.amplitude * np.cos(_TWO_PI * lb.order * u / self.length + lb.phase)
            for df in self.defects:
                rho = np.hypot(u - df.at[0], v - df.at[1])
                d -= df.depth * df.shape(rho / df.half_width)
            return d
        if self.kind == "circle":
            theta = first
            size = np.zeros_like(theta)
            for lb in self.lobes:
                size += lb.amplitude * np.cos(lb.order * theta + lb.phase)
            d += -size if self.inner else size
            for df in self.defects:
                gap = np.remainder(theta - df.at[0] + math.pi, _TWO_PI) - math.pi
                d -= df.depth * df.shape(gap / df.half_width)
            return d
        # sphere: azimuth and elevation
        az, el = first, np.asarray(coords[1], dtype=float)
        for lb in self.lobes:
            d += lb.amplitude * np.cos(lb.order * az + lb.phase)
        if self.defects:
            here = _direction(az, el)
            for df in self.defects:
                centre = _direction(np.float64(df.at[0]), np.float64(df.at[1]))
                cosang = np.clip(np.tensordot(centre, here, axes=(0, 0)), -1.0, 1.0)
                d -= df.depth * df.shape(np.arccos(cosang) / df.half_width)
        return d


def _direction(az: np.ndarray, el: np.ndarray) -> np.ndarray:
    return np.stack([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])


def read_form(t: Table, kind: str, *, radius: float | None = None,
              extent: tuple[float, float] | None = None, inner: bool = False,
              length: float | None = None, roughness: float = 0.0) -> Form:
    """Read `lobes`, `defects` and `roughness` from a feature (or face) table.

    Parameters
    ----------
    t : Table
        The table holding the keys.
    kind : str
        ``"circle"``, ``"face"`` or ``"sphere"``.
    radius : float, optional
        Nominal radius (circles), to turn a defect `width` into an angle.
    extent : (float, float), optional
        Face size along u and v, for ``at = "random"`` on faces.
    inner : bool
        A bore.
    length : float, optional
        Face length along u for lobes (defaults to ``extent[0]``).
    roughness : float
        The roughness when the table does not give one.
    """
    lobes = []
    for lt in t.tables("lobes"):
        order = lt.integer("order", minimum=1)
        amp = lt.real("amplitude")
        phase = lt.angle("phase", default=0.0, random=True)
        lt.close()
        lobes.append(Lobe(order, amp, phase))
    defects = []
    for dt in t.tables("defects"):
        defects.append(_read_defect(dt, kind, radius=radius, extent=extent))
    rough = t.real("roughness", default=roughness, nonnegative=True)
    if length is None:
        length = extent[0] if extent is not None else 1.0
    return Form(kind=kind, lobes=tuple(lobes), defects=tuple(defects), roughness=rough,
                length=float(length), inner=inner)


def _read_defect(dt: Table, kind: str, *, radius: float | None,
                 extent: tuple[float, float] | None) -> Defect:
    depth = dt.real("depth")
    profile = dt.choice("profile", PROFILES, default="cosine")
    if kind == "face":
        if dt.has("angle"):
            raise dt.fail("angle", "is for circular and spherical features; give a face "
                          "defect its diameter as 'width'.")
        half = 0.5 * dt.real("width", positive=True)
        at = _read_face_at(dt, extent)
    else:
        has_angle, has_width = dt.has("angle"), dt.has("width")
        if has_angle == has_width:
            raise dt.error("a defect needs exactly one of 'angle' (cone angle, degrees) "
                           f"or 'width' (arc length), got keys {sorted(dt._data)}.",
                           key=dt.key)
        if has_angle:
            full = dt.angle("angle")
            if not 0.0 < full <= 2.0 * math.pi:
                raise dt.fail("angle", "must lie in (0, 360] degrees, got "
                              f"{math.degrees(full):.6g}.")
            half = 0.5 * full
        else:
            half = 0.5 * dt.real("width", positive=True) / float(radius)
        if kind == "circle":
            at = (dt.angle("at", random=True) if dt.has("at")
                  else float(dt.rng.uniform(0.0, _TWO_PI)),)
        else:
            at = _read_sphere_at(dt)
    dt.close()
    return Defect(at=at, half_width=half, depth=depth, profile=profile)


def _read_face_at(dt: Table, extent: tuple[float, float] | None) -> tuple[float, float]:
    value = dt.raw("at", "random")
    if isinstance(value, str) and value.strip().lower() == "random":
        ext = extent or (1.0, 1.0)
        return (float(dt.rng.uniform(0.0, ext[0])), float(dt.rng.uniform(0.0, ext[1])))
    vec = dt.vector("at", 2)
    return (float(vec[0]), float(vec[1]))


def _read_sphere_at(dt: Table) -> tuple[float, float]:
    value = dt.raw("at", "random")
    if isinstance(value, str) and value.strip().lower() == "random":
        # uniform on the sphere
        z = float(dt.rng.uniform(-1.0, 1.0))
        return (float(dt.rng.uniform(0.0, _TWO_PI)), math.asin(z))
    vec = dt.vector("at", 2)
    return (math.radians(vec[0]), math.radians(vec[1]))
