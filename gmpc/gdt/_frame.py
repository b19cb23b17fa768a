"""Datum reference frames: a primary, secondary and tertiary datum -> a coordinate system.

The primary datum (a plane or an axis) fixes the frame's first axis and two rotations.
Each later datum is associated under the constraints of those before it (ISO 5459,
ASME Y14.5), and takes up the freedom left:

- a plane whose normal lies across the primary direction: with the rotation about the
  primary free, its normal (perpendicular to the primary) fixes that rotation and, after
  a primary plane, the translation along it; with the rotation fixed, its normal is fully
  determined and it fixes the one translation left;
- a plane across a primary axis: the translation along the axis;
- a hole or shaft parallel to the primary direction: its centre fixes both translations
  across the primary direction when they are free (the frame's axis goes through it);
  otherwise it clocks the frame (the rotation that puts its centre in the direction of its
  basic location), or fixes the one translation left.

Freedom that no datum takes up is reported in ``free`` and set by convention: the origin
is then the primary datum feature's centroid projected onto the datums, and a free
rotation puts the frame's second axis along the machine x axis (or y) projected.

This module is the association step: it establishes each datum under the constraints of
those before it and decides what each one fixes (its direction, the axes of the origin
it sets). The coordinate system is then built from the datums by
:func:`~gmpc.gdt.frame_from_datums`, the one frame builder.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .._validation import check_option
from ..errors import InvalidInputError
from ._construct import frame_from_datums
from ._datums import (
    establish_circle,
    establish_cylinder,
    establish_plane_fixed,
    establish_plane_free,
    establish_plane_in,
)
from ._results import Datum, DatumFeature, DatumFrame
from ._zones import basis_for

__all__ = ["datum_frame"]

_AXES = ("xyz", "xzy", "yxz", "yzx", "zxy", "zyx")
_LETTERS = "xyz"
# A datum direction within this angle (degrees) of the primary direction counts as
# parallel to it, beyond (90 - this) as perpendicular; between is refused.
_PARALLEL_DEG = 30.0
_NAMES = ("primary", "secondary", "tertiary")


class _Builder:
    def __init__(self, primary: DatumFeature, secondary: DatumFeature | None):
        self.datums: list[Datum] = []
        self.notes: list[str] = []
        # Per datum: the sign of the direction it sets (None: none) and the frame axes
        # it sets the origin along, as slots 0, 1, 2 of `axes` (t3, t1, t2).
        self.roles: list[tuple[str | None, str]] = []
        self.clocking = 0.0
        self.shift: dict[str, float] = {}
        self.e1: np.ndarray | None = None
        if primary.feature == "plane":
            d = establish_plane_free(primary, precedence="primary")
            self.e3 = -d.direction
            self.roles.append(("-", "0"))
            self.free = {"t1", "t2", "r3"}
            self.axis_point = None
        else:
            d = establish_cylinder(primary, precedence="primary")
            z = d.direction
            if primary.axis is None and secondary is not None and \
                    secondary.feature == "plane" and \
                    abs(float(secondary.outward @ z)) > math.cos(math.radians(_PARALLEL_DEG)):
                # A face across the axis: the axis points into the material from it.
                z = -z if float(secondary.outward @ z) > 0 else z
                d = _replace(d, direction=z)
            self.e3 = z
            self.roles.append(("+", "12"))
            self.free = {"t3", "r3"}
            self.axis_point = d.point
        self._modifier_note(primary, "primary")
        self.datums.append(d)
        self.u, self.v = basis_for(self.e3)
        self.origin0 = primary.points.mean(axis=0)

    def _modifier_note(self, spec: DatumFeature, precedence: str) -> None:
        if spec.modifier is not None and not (precedence == "secondary"
                                              and "t1" in self.free):
            self.notes.append(
                f"datum {spec.label} at {spec.modifier}: the shift it allows is not "
                "computed in this place of the frame (only a secondary hole or shaft on "
                "a primary plane); it is evaluated at RMB, which is never more lenient")

    def refs(self) -> str:
        return " and ".join(d.label for d in self.datums)

    def add(self, spec: DatumFeature, precedence: str) -> None:
        if spec.feature == "plane":
            self._add_plane(spec, precedence)
        else:
            self._add_axis(spec, precedence)
        self._modifier_note(spec, precedence)

    def _add_plane(self, spec: DatumFeature, precedence: str) -> None:
        cos_z = abs(float(spec.outward @ self.e3))
        primary = self.datums[0]
        if cos_z > math.cos(math.radians(_PARALLEL_DEG)):
            if "t3" not in self.free:
                raise InvalidInputError(
                    f"datum {spec.label}: a plane parallel to the primary plane "
                    f"{primary.label} adds no constraint; a {precedence} datum plane must "
                    f"be perpendicular to it.")
            d = establish_plane_fixed(spec, normal=self.e3, precedence=precedence,
                                      constraint=f"perpendicular to {primary.label}")
            self.roles.append((None, "0"))
            self.free.discard("t3")
            if self.e3 @ d.direction > 0:
                self.notes.append(f"datum {spec.label}: the frame's first axis points out "
                                  "of its material (it follows the primary axis)")
        elif cos_z < math.sin(math.radians(_PARALLEL_DEG)):
            if "r3" in self.free:
                d = establish_plane_in(spec, axis=self.e3, u=self.u, v=self.v,
                                       precedence=precedence,
                                       constraint=f"perpendicular to {self.refs()}")
                self.e1 = -d.direction
                self.free.discard("r3")
                if "t1" in self.free:
                    self.roles.append(("-", "1"))
                    self.free.discard("t1")
                else:
                    self.roles.append(("-", ""))
                    self.notes.append(f"datum {spec.label} fixes the rotation only; its "
                                      "location is not used")
            else:
                e2 = np.cross(self.e3, self.e1)
                if abs(float(spec.outward @ self.e1)) > abs(float(spec.outward @ e2)):
                    raise InvalidInputError(
                        f"datum {spec.label}: a plane parallel to datum "
                        f"{self.datums[-1].label} adds no constraint; the {precedence} "
                        f"plane must be perpendicular to {self.refs()}.")
                if "t2" not in self.free:
                    raise InvalidInputError(
                        f"datum {spec.label}: every translation is already fixed by "
                        f"{self.refs()}; it adds no constraint.")
                d = establish_plane_fixed(spec, normal=e2, precedence=precedence,
                                          constraint=f"perpendicular to {self.refs()}")
                self.roles.append((None, "2"))
                self.free.discard("t2")
        else:
            angle = math.degrees(math.acos(min(1.0, cos_z)))
            raise InvalidInputError(
                f"datum {spec.label}: its outward normal is {angle:.1f} degrees from the "
                f"primary direction; a {precedence} plane must be perpendicular or "
                "parallel to it (inclined datum planes are not supported).")
        self.datums.append(d)

    def _add_axis(self, spec: DatumFeature, precedence: str) -> None:
        if spec.axis is not None and abs(float(spec.axis @ self.e3)) < math.cos(
                math.radians(_PARALLEL_DEG)):
            raise InvalidInputError(
                f"datum {spec.label}: a {precedence} {spec.feature} must be parallel to the "
                f"primary direction (axis {np.round(spec.axis, 6).tolist()} is not).")
        primary = self.datums[0]
        rel = "perpendicular to" if primary.kind == "plane" else "parallel to"
        d = establish_circle(spec, axis=self.e3, u=self.u, v=self.v, origin=self.origin0,
                             precedence=precedence, constraint=f"{rel} {primary.label}")
        if "t1" in self.free and "t2" in self.free:
            self.roles.append((None, "12"))
            self.free -= {"t1", "t2"}
            self.axis_point = d.point
            self._shift(spec, d)
        elif "r3" in self.free:
            w = d.point - self.axis_point
            w -= float(w @ self.e3) * self.e3
            if float(np.linalg.norm(w)) <= 1e-9 * max(1.0, float(np.abs(d.point).max())):
                raise InvalidInputError(
                    f"datum {spec.label}: its axis coincides with the frame's axis, so "
                    "it cannot fix the rotation about it.")
            w /= np.linalg.norm(w)
            if spec.location is not None:
                self.clocking = math.atan2(float(spec.location[1]),
                                           float(spec.location[0]))
            beta = self.clocking
            self.e1 = math.cos(beta) * w - math.sin(beta) * np.cross(self.e3, w)
            self.roles.append(("+", ""))
            self.free.discard("r3")
            d = _replace(d, constraint=d.constraint + f", clocking about {self.refs()}")
        elif "t2" in self.free:
            self.roles.append((None, "2"))
            self.free.discard("t2")
        else:
            raise InvalidInputError(f"datum {spec.label}: {self.refs()} already fix every "
                                    "degree of freedom it could; it adds no constraint.")
        self.datums.append(d)

    def _shift(self, spec: DatumFeature, d: Datum) -> None:
        if spec.modifier is None:
            return
        from ..geometry import fit_circle

        pts = spec.points
        q2 = np.column_stack([(pts - self.origin0) @ self.u, (pts - self.origin0) @ self.v])
        hole = spec.feature == "hole"
        mmb = spec.modifier == "MMB"
        # The envelope that meets the boundary: the mating envelope at MMB (the largest
        # inscribed cylinder of a hole), the minimum-material one at LMB.
        inscribed = hole == mmb
        env = fit_circle(q2, method="maximum_inscribed" if inscribed
                         else "minimum_circumscribed")
        size = 2.0 * env.radius
        room = (size - spec.boundary) if inscribed else (spec.boundary - size)
        if room < 0:
            self.notes.append(
                f"datum {spec.label}: its envelope ({size:.6g}) violates its "
                f"{spec.modifier} boundary ({spec.boundary:.6g}); no shift is allowed")
            room = 0.0
        self.shift[spec.label] = 0.5 * room
        self.notes.append(
            f"datum {spec.label} at {spec.modifier} {spec.boundary:.6g}: envelope "
            f"{size:.6g}, so the part may shift up to {0.5 * room:.6g} in any direction "
            f"across {self.datums[0].label}")

    def finish(self, axes: str) -> DatumFrame:
        start = np.eye(3)
        if self.e1 is None:
            # The convention for a free rotation: the frame's second axis along the
            # machine x axis (y if x is near the primary direction), made square.
            ref = 0 if abs(float(self.e3[0])) <= 0.9 else 1
            i0, i1, i2 = (_LETTERS.index(c) for c in axes)
            start = np.zeros((3, 3))
            start[i1, ref] = 1.0
            start[i2, 1 - ref] = 1.0
            start[i0] = np.cross(start[(i0 + 1) % 3], start[(i0 + 2) % 3])
            self.notes.append("the rotation about the primary direction is free; the "
                              f"frame's {axes[1]} axis is set along the machine "
                              f"{'xy'[ref]} axis")
        directions = [None if sign is None else sign + axes[0 if k == 0 else 1]
                      for k, (sign, _) in enumerate(self.roles)]
        origins = ["".join(axes[int(c)] for c in slots) for _, slots in self.roles]
        frame = frame_from_datums(self.datums, directions=directions, origins=origins,
                                  axes=axes, start=(self.origin0, start),
                                  clocking=self.clocking)
        return dataclasses.replace(frame, shift=dict(self.shift), notes=tuple(self.notes))


def _replace(d: Datum, **changes) -> Datum:
    return dataclasses.replace(d, **changes)


def datum_frame(primary: DatumFeature, secondary: DatumFeature | None = None,
                tertiary: DatumFeature | None = None, *, axes: str = "zxy") -> DatumFrame:
    """Build a datum reference frame from up to three datum features.

    Parameters
    ----------
    primary, secondary, tertiary : DatumFeature
        From :func:`datum_feature`, in precedence order (as in the feature control
        frame: ``| A | B | C |``).
    axes : str
        Which frame axis each datum sets: the first letter is the primary direction
        (a plane's normal into the material, or the axis), the second the direction
        that fixes the rotation about it (a perpendicular plane's normal into the
        material, or the direction to a clocking feature), the third completes a
        right-handed frame. Default ``"zxy"``.

    Returns
    -------
    DatumFrame
        With the established datums (``frame.A``, ``frame["B"]``), the origin and
        rotation (``frame.to_frame(points)``) and the degrees of freedom left free.

    Examples
    --------
    A 100 x 60 x 20 block measured in a machine frame turned 30 degrees about z:

    >>> import numpy as np
    >>> import gmpc
    >>> c, s = np.cos(np.pi / 6), np.sin(np.pi / 6)
    >>> turn = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    >>> g = np.linspace(0.1, 0.9, 4)
    >>> u, v = [a.ravel() for a in np.meshgrid(g, g)]
    >>> bottom = np.column_stack([100 * u, 60 * v, 0 * u]) @ turn.T
    >>> left = np.column_stack([0 * u, 60 * u, 20 * v]) @ turn.T
    >>> front = np.column_stack([100 * u, 0 * u, 20 * v]) @ turn.T
    >>> A = gmpc.datum_feature(bottom, label="A", outward=turn @ [0, 0, -1])
    >>> B = gmpc.datum_feature(left, label="B", outward=turn @ [-1, 0, 0])
    >>> C = gmpc.datum_feature(front, label="C", outward=turn @ [0, -1, 0])
    >>> frame = gmpc.datum_frame(A, B, C)
    >>> frame.to_frame(turn @ [100, 60, 20]).round(9).tolist(), frame.free
    ([100.0, 60.0, 20.0], ())
    """
    specs = [primary, secondary, tertiary]
    for name, spec in zip(_NAMES, specs, strict=True):
        if spec is not None and not isinstance(spec, DatumFeature):
            raise InvalidInputError(
                f"{name} must be a DatumFeature from datum_feature(), got "
                f"{type(spec).__name__}.")
    if primary is None:
        raise InvalidInputError("primary is required: the frame's first datum feature.")
    if secondary is None and tertiary is not None:
        raise InvalidInputError("tertiary needs a secondary datum before it.")
    axes = check_option(axes, name="axes", choices=_AXES)
    given = [s for s in specs if s is not None]
    labels = [s.label for s in given]
    if len(set(labels)) != len(labels):
        raise InvalidInputError(f"datum labels must differ, got {', '.join(labels)}.")
    b = _Builder(primary, secondary)
    for name, spec in zip(_NAMES[1:], given[1:], strict=False):
        b.add(spec, name)
    return b.finish(axes)
