"""GD&T callouts of a design's ``[[inspect]]`` entries: reading and checking them.

A circle may carry ``position``, ``concentricity`` (to another inspected circle on
the same axis) and ``symmetry`` (about the median plane of two inspected lines on
opposite faces); a cylinder (:mod:`._design_cylinders`) ``perpendicularity`` to the
top plane, ``parallelism`` and ``coaxiality`` to another cylinder; a side-face line
``parallelism``, ``perpendicularity`` and ``angularity``, each to another inspected
line, and ``profile`` to one or two of them (see
``docs/design-file.md``); a side-face plane's callouts are checked in
:mod:`._design_planes`. Each is read into a :class:`Characteristic` (an upper limit,
the tolerance) and a spec kept in the feature's ``geometry["callouts"]``, which
:mod:`._gdt` evaluates; the datum names are checked once every entry is read.
"""

from __future__ import annotations

import math

import numpy as np

from .._config import Table
from ._design import Characteristic, InspectFeature
from ._design_cylinders import check_cylinder_callout
from ._design_planes import check_plane_callouts

__all__ = ["CALLOUTS", "ORIENTATION", "read_callout", "check_callouts"]

ORIENTATION = ("parallelism", "perpendicularity", "angularity")
CALLOUTS = ("position", "concentricity", "symmetry", "profile", "coaxiality") + ORIENTATION
# The basic angle (degrees) between two side faces: opposite faces are parallel.
_OPPOSITE = {frozenset(("front", "back")), frozenset(("left", "right"))}


def _two_lines(sub: Table, what: str) -> tuple[str, str]:
    refs = sub.raw("datums")
    if not (isinstance(refs, list) and len(refs) == 2
            and all(isinstance(r, str) for r in refs)):
        raise sub.fail("datums", f"must name {what}, got {refs!r}.")
    return refs[0].upper(), refs[1].upper()


def read_callout(t: Table, q: str, *, name: str, geometry: dict,
                 diameter: tuple[float | None, float | None] | None) -> Characteristic:
    """Read callout `q` of the entry `t` of feature `name`; record its spec in `geometry`.

    `diameter` is the circle's (lower, upper) diameter limits, when it has them.
    """
    sub = t.table(q)
    tol = sub.real("tolerance", positive=True)
    if q == "position":
        refs = _two_lines(sub, "the two inspected side-face lines that are the secondary "
                          "and tertiary datums")
        modifier = sub.choice("modifier", ("rfs", "mmc", "lmc"), default="rfs").upper()
        if modifier != "RFS" and (diameter is None or None in diameter):
            raise sub.fail("modifier", f"{modifier} takes its bonus from the circle's size: "
                           "give the circle a diameter tolerance with both limits.")
        spec = {"datums": refs,
                "modifier": None if modifier == "RFS" else modifier,
                "size_limits": diameter if modifier != "RFS" else None}
        criterion = "least_squares"
    elif q == "symmetry":
        spec = {"datums": _two_lines(sub, "the two inspected lines on opposite side faces "
                                          "whose median plane is the datum")}
        criterion = "least_squares"  # the least-squares centre, as for concentricity
    elif q == "profile":
        if not sub.has("datums"):
            raise sub.error("a profile without datums is the line's form alone: give "
                            "straightness, or name the datum lines in datums.", key=sub.key)
        refs = sub.raw("datums")
        if not (isinstance(refs, list) and len(refs) in (1, 2)
                and all(isinstance(r, str) for r in refs)):
            raise sub.fail("datums", "must name one or two inspected side-face lines "
                           f"(the secondary and tertiary datums), got {refs!r}.")
        spec = {"datums": tuple(r.upper() for r in refs)}
        criterion = "fixed_zone"  # the zone sits on the nominal; nothing is fitted
    else:
        ref = sub.string("datum")
        angle = None
        if q == "angularity":
            angle = sub.real("angle", nonnegative=True)
        spec = {"datum": ref.upper(), "angle": angle}
        # Concentricity and coaxiality locate least-squares centres; orientation takes
        # the smallest zone.
        criterion = "least_squares" if q in ("concentricity", "coaxiality") \
            else "minimum_zone"
    sub.close()
    geometry.setdefault("callouts", {})[q] = spec
    return Characteristic(feature=name, quantity=q, criterion=criterion, nominal=None,
                          lower=None, upper=tol, form=False, key=t.where(q))


def _lines(features: dict) -> str:
    return ", ".join(k for k, g in features.items() if g.kind == "line") or "none"


def _check_line(t: Table, key: str, ref: str, features: dict) -> InspectFeature:
    if ref not in features or features[ref].kind != "line":
        raise t.error(f"names {ref!r}, which is not an inspected line (the lines: "
                      f"{_lines(features)}).", key=key)
    return features[ref]


def _check_coaxial(t: Table, f: InspectFeature, ref: str, features: dict) -> None:
    key = f"{t.where('concentricity')}.datum"
    circles = ", ".join(k for k, g in features.items() if g.kind == "circle" and k != f.name)
    if ref == f.name:
        raise t.error(f"names the toleranced circle {ref!r} itself; the datum is another "
                      "inspected circle on the same axis.", key=key)
    if ref not in features or features[ref].kind != "circle":
        raise t.error(f"names {ref!r}, which is not another inspected circle (the circles: "
                      f"{circles or 'none'}).", key=key)
    a = np.asarray(f.geometry["center"], dtype=float)[:2]
    b = np.asarray(features[ref].geometry["center"], dtype=float)[:2]
    if float(np.hypot(*(a - b))) > 1e-9 * max(1.0, float(np.abs(a).max())):
        raise t.error(f"names {ref!r}, centred at ({b[0]:g}, {b[1]:g}), but "
                      f"{f.name!r} is centred at ({a[0]:g}, {a[1]:g}): concentricity "
                      "needs two circles on one axis.", key=key)


def _check_width(t: Table, f: InspectFeature, refs: tuple[str, str], features: dict) -> None:
    """Symmetry's datums: two lines on opposite faces whose median plane holds the centre."""
    key = f"{t.where('symmetry')}.datums"
    a, b = (_check_line(t, key, r, features) for r in refs)
    if frozenset((a.face, b.face)) not in _OPPOSITE:
        raise t.error(f"must name lines on two opposite faces (front and back, or left and "
                      f"right), got {refs[0]} on the {a.face} face and {refs[1]} on the "
                      f"{b.face} face.", key=key)
    # The median plane of the design's faces: y = W/2 (front, back) or x = L/2.
    along = 1 if a.face in ("front", "back") else 0
    mid = 0.5 * float(a.geometry["width" if along else "length"])
    at = float(np.asarray(f.geometry["center"], dtype=float)[along])
    if abs(at - mid) > 1e-9 * max(1.0, mid):
        raise t.error(f"names {refs[0]} and {refs[1]}, whose median plane is at "
                      f"{'xy'[along]} = {mid:g}, but {f.name!r} is centred at "
                      f"{'xy'[along]} = {at:g}: symmetry needs a circle the design "
                      "centres on the median plane.", key=key)


def _check_profile(t: Table, f: InspectFeature, refs: tuple[str, ...],
                   features: dict) -> None:
    """Profile's datums: they must fix the line's location, so one is the opposite face."""
    key = f"{t.where('profile')}.datums"
    if f.name in refs:
        raise t.error(f"names the toleranced line {f.name!r} itself; the datums are other "
                      "inspected lines.", key=key)
    faces = [_check_line(t, key, r, features).face for r in refs]
    opposite = [frozenset((f.face, g)) in _OPPOSITE for g in faces]
    if not any(opposite):
        got = ", ".join(f"{r} on the {g} face" for r, g in zip(refs, faces, strict=True))
        raise t.error(f"must name a line on the face opposite the {f.face} face, got "
                      f"{got}: without it the line's location is free.", key=key)
    if len(refs) == 2 and all(opposite):
        raise t.error(f"names {refs[0]} and {refs[1]}, both on the opposite face; the "
                      "second datum is a line on an adjacent face.", key=key)


def check_callouts(inspect: list[InspectFeature], tables: list[Table]) -> None:
    """The datums of every callout: inspected lines, on faces the callout can refer to."""
    features = {f.name: f for f in inspect}
    for f, t in zip(inspect, tables, strict=True):
        if f.kind == "plane":
            check_plane_callouts(f, t, features)
            continue
        for q, spec in f.geometry.get("callouts", {}).items():
            if f.kind == "cylinder":
                check_cylinder_callout(t, f, q, spec, features)
                continue
            if q == "concentricity":
                _check_coaxial(t, f, spec["datum"], features)
                continue
            if q == "symmetry":
                _check_width(t, f, spec["datums"], features)
                continue
            if q == "profile":
                _check_profile(t, f, spec["datums"], features)
                continue
            if q == "position":
                key = f"{t.where(q)}.datums"
                faces = {_check_line(t, key, r, features).face for r in spec["datums"]}
                if not (faces & {"front", "back"} and faces & {"left", "right"}):
                    raise t.error(
                        f"must name lines on two adjacent faces (one of front and back, "
                        f"one of left and right), got {', '.join(spec['datums'])}.", key=key)
                continue
            key = f"{t.where(q)}.datum"
            ref = spec["datum"]
            if ref == f.name:
                raise t.error(f"names the toleranced line {ref!r} itself; the datum is "
                              "another inspected line.", key=key)
            datum = _check_line(t, key, ref, features)
            parallel = frozenset((f.face, datum.face)) in _OPPOSITE
            basic = 0.0 if parallel else 90.0
            if q == "angularity":
                if abs(spec["angle"] - basic) > 1e-9:
                    raise t.error(
                        f"must be the design's angle between the {f.face} and "
                        f"{datum.face} faces ({basic:g} degrees), got {spec['angle']:g}.",
                        key=f"{t.where(q)}.angle")
                spec["angle"] = math.radians(spec["angle"])
            elif parallel != (q == "parallelism"):
                other = "parallelism" if parallel else "perpendicularity"
                raise t.error(
                    f"names {ref!r} on the {datum.face} face, which is "
                    f"{'parallel' if parallel else 'perpendicular'} to the {f.face} face: "
                    f"the callout is {other}.", key=key)
