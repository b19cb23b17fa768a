"""GD&T callouts in design files, evaluated on the datum block.

The datum reference frame is the datum block's top (the primary plane A, the plane the
circles and lines are measured in) and inspected side-face lines (secondary B, held
square to A, then tertiary C). Two kinds of callout refer to it:

- a circle's ``position = { tolerance, datums = [B, C], modifier }`` locates its centre
  in the part's x-y plane: :func:`gmpc.position` of the circle's points (the
  least-squares centre, a circular zone; RFS, or MMC/LMC with the bonus from the
  circle's mating or minimum-material size and its diameter limits) against its basic
  centre, the design's centre expressed in the nominal frame of the same faces;
- a circle's ``symmetry = { tolerance, datums = [F, G] }`` locates its centre about the
  median plane of two lines on opposite faces (:func:`gmpc.gdt.width_datum`: the pair
  of parallel planes square to A at the least separation holding both lines, ISO
  5459's association of a tab): twice the distance of the least-squares centre from it;
- a line's ``parallelism``, ``perpendicularity`` or ``angularity = { tolerance, datum }``
  orients its line elements: the width of the two planes perpendicular to A (the
  section's plane) at the basic angle to the datum line B;
- a line's ``profile = { tolerance, datums = [B] or [B, C] }`` bounds location,
  orientation and form at once: :func:`gmpc.gdt.profile_line` of its points against
  the face's design plane, placed in the frame A|B(|C) by the nominal faces, with the
  zone fixed on it (one datum is the opposite face, so the frame fixes the line's
  location; the translation it leaves free runs along the line).

A cylinder's callouts (an axis's perpendicularity, parallelism and coaxiality) are
evaluated in :mod:`._design_cylinders`.

The same function gives the measured value (from the probed points) and the true one
(from the part's dense true profile), so the plan's uncertainty study and the lot's
decisions treat the callouts like any other characteristic.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ._design_cylinders import cylinder_callouts
from ._design_planes import plane_callout_values

__all__ = ["callout_values"]


def _lift(points2d: np.ndarray) -> np.ndarray:
    p = np.asarray(points2d, dtype=float)[:, :2]
    return np.column_stack([p, np.zeros(p.shape[0])])


def _frame(design, datum_names, lines: dict, edge_frames: Callable):
    """A|B(|C): the block's top, then inspected side lines or a circle."""
    from ..gdt import datum_feature, datum_frame

    block = next(f for f in design.part["features"] if f["name"] == design.datum)
    length, width = float(block["length"]), float(block["width"])
    g = np.linspace(0.0, 1.0, 4)
    u, v = (a.ravel() for a in np.meshgrid(g, g))
    # The primary: the block's top, the plane of the measured sections (part z = 0
    # here, as the lines and circles are given in the part's x-y plane).
    top = np.column_stack([length * u, width * v, np.zeros(u.size)])
    specs = [datum_feature(top, label="A", outward=[0.0, 0.0, 1.0])]
    for label, name in zip(("B", "C"), datum_names, strict=False):
        f = next(f for f in design.inspect if f.name == name)
        pts = _lift(np.asarray(lines[name]))
        if f.kind == "circle":
            # A datum bore or boss: its inscribed or circumscribed circle (ISO 5459).
            specs.append(datum_feature(pts, label=label, feature="hole"
                                       if f.geometry["inner"] else "shaft"))
            continue
        normal = edge_frames(length, width)[f.face][1]
        specs.append(datum_feature(pts, label=label, outward=[normal[0], normal[1], 0.0]))
    return datum_frame(*specs)


def _nominal_line(design, name: str, edge_frames: Callable) -> np.ndarray:
    f = next(f for f in design.inspect if f.name == name)
    g = f.geometry
    _, _, u, origin, extent = edge_frames(g["length"], g["width"])[f.face]
    s = np.linspace(0.0, extent, 5)
    return origin[None, :] + s[:, None] * u[None, :]


def callout_values(design, points: dict, *, edge_frames: Callable) -> dict[str, float]:
    """The value of every GD&T callout of the design.

    Parameters
    ----------
    design : Design
        The design.
    points : dict
        Each inspected feature's points by name: (n, 2) part x-y points for circles
        and lines (as :func:`evaluate_feature` takes them).

    Returns
    -------
    dict
        ``"NAME.quantity"`` to its value: for a position with MMC or LMC, the zone the
        circle needs less the bonus its size earns (conforming when at most the
        tolerance); for an orientation callout, the zone's width.
    """
    from .. import gdt

    out: dict[str, float] = {}
    for f in design.inspect:
        if f.kind == "cylinder":
            out.update(cylinder_callouts(design, f, points))
            continue
        if f.kind == "plane":
            out.update(plane_callout_values(design, f, points, edge_frames=edge_frames,
                                            frame=_frame))
            continue
        for q, spec in f.geometry.get("callouts", {}).items():
            if q == "position":
                out[f"{f.name}.{q}"] = _position(design, f, spec, points, edge_frames)
                continue
            if q == "symmetry":
                out[f"{f.name}.{q}"] = _symmetry(design, f, spec, points, edge_frames)
                continue
            if q == "profile":
                out[f"{f.name}.{q}"] = _profile(design, f, spec, points, edge_frames)
                continue
            frame = _frame(design, (spec["datum"],), points, edge_frames)
            if q == "concentricity":
                res = gdt.concentricity(_lift(points[f.name]), frame.B)
                out[f"{f.name}.{q}"] = float(res.value)
                continue
            options = {"angle": spec["angle"]} if q == "angularity" else {}
            res = getattr(gdt, q)(_lift(points[f.name]), frame.B, feature="line",
                                  secondary=frame.A, **options)
            out[f"{f.name}.{q}"] = float(res.value)
    return out


def _true_frame(design, datums, edge_frames: Callable):
    """The frame of the design's own (nominal) faces: where the basic geometry lies."""
    nominal_lines = {n: _nominal_line(design, n, edge_frames) for n in datums}
    return _frame(design, datums, nominal_lines, edge_frames)


def _position(design, f, spec: dict, points: dict, edge_frames: Callable) -> float:
    from ..gdt import position

    datums = spec["datums"]
    true_frame = _true_frame(design, datums, edge_frames)
    centre = np.append(np.asarray(f.geometry["center"], dtype=float)[:2], 0.0)
    basic = true_frame.to_frame(centre)[:2]
    frame = _frame(design, datums, points, edge_frames)
    tol = next(c.upper for c in f.characteristics if c.quantity == "position")
    res = position(_lift(points[f.name]), frame, nominal=basic, tolerance=tol,
                   feature="hole" if f.geometry.get("inner") else "shaft",
                   modifier=spec["modifier"], size_limits=spec["size_limits"])
    # allowed = tolerance + bonus: the value less the bonus is judged against `tol`.
    return float(res.value) - (float(res.allowed) - tol)


def _symmetry(design, f, spec: dict, points: dict, edge_frames: Callable) -> float:
    from ..gdt import symmetry, width_datum

    first, second = spec["datums"]
    face = next(g for g in design.inspect if g.name == first)
    normal = edge_frames(face.geometry["length"], face.geometry["width"])[face.face][1]
    primary = _frame(design, (), points, edge_frames).A
    median = width_datum(_lift(points[first]), _lift(points[second]), label="B",
                         primary=primary, outward=[normal[0], normal[1], 0.0])
    res = symmetry(_lift(points[f.name]), median, feature="circle",
                   axis=primary.direction)
    return float(res.value)


def _profile(design, f, spec: dict, points: dict, edge_frames: Callable) -> float:
    from ..gdt import NominalPlane, profile_line

    g = f.geometry
    centre, normal = edge_frames(g["length"], g["width"])[f.face][:2]
    true_frame = _true_frame(design, spec["datums"], edge_frames)
    # The face's design plane and the section's normal (A's), in frame coordinates.
    nominal = NominalPlane(true_frame.to_frame(np.append(centre, 0.0)),
                           true_frame.rotation @ np.array([normal[0], normal[1], 0.0]))
    section = true_frame.rotation @ np.array([0.0, 0.0, 1.0])
    frame = _frame(design, spec["datums"], points, edge_frames)
    res = profile_line(_lift(points[f.name]), nominal, section_normal=section, frame=frame)
    return float(res.value)
