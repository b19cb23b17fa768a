"""DMIS tolerances that refer to datums, evaluated by gmpc's datum tolerances.

``TOL/PARLEL``, ``PERPEND``, ``CONCEN``, ``COAXIAL``, ``PROFL``, ``PROFS`` and a ``TOL/POS``
that names datums go to :mod:`gmpc.gdt`: its datums are ISO 5459's associations of the
datum features' measured points (the constrained minimax plane outside the material, the
maximum inscribed cylinder of a hole), its zones the smallest of the right shape,
orientation and location. A DMIS datum ``DAT(x)`` is a plane or a cylinder (a hole for
``INNER``, a shaft for ``OUTER``); the toleranced feature gives its measured points.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ._avail_vm import fmt
from ._dmis_geometry import unit
from ._elements import cross
from ._vm import Fail

__all__ = ["evaluate_gdt", "GDT_TYPES"]

GDT_TYPES = ("PARLEL", "PERPEND", "CONCEN", "COAXIAL", "PROFL", "PROFS")
_CHARACTERISTIC = {"PARLEL": "parallelism", "PERPEND": "perpendicularity",
                   "CONCEN": "concentricity", "COAXIAL": "coaxiality"}


def _kind(act: Any, name: str, allowed: tuple[str, ...], what: str) -> str:
    """The gmpc.gdt feature kind of an actual."""
    kinds = {"PLANE": "plane", "LINE": "line",
             "CYLNDR": "hole" if act.side == "INNER" else "shaft"}
    kind = kinds.get(act.type)
    if kind is None or kind not in allowed:
        listed = ", ".join(sorted({k for k, v in kinds.items() if v in allowed}))
        raise Fail("E0409", f"{what} applies to a {listed}, but {name} is a {act.type}.")
    if act.points is None:
        raise Fail("E0409", f"{name} has no points of its own (it was constructed), so "
                            f"{what} has nothing to evaluate.")
    return kind


def _datum_feature(vm: Any, letter: str):
    from ..gdt import datum_feature

    entry = vm.datums.get(letter)
    if entry is None:
        raise Fail("E0406", f"DAT({letter}) is not defined yet: no DATDEF/ has defined it "
                            "so far in this run.")
    how, what = entry
    act = what if how == "FA" else vm.actual(what)
    kind = _kind(act, f"DAT({letter})", ("plane", "hole", "shaft"), "a datum")
    if kind == "plane":
        return datum_feature(act.points, label=letter, feature="plane",
                             outward=act.el.normal)
    from ..geometry import methods

    # ISO 5459 associates a hole with its maximum inscribed cylinder and a shaft with its
    # minimum circumscribed one; until gmpc.geometry has them, least squares stands in.
    iso = "maximum_inscribed" if kind == "hole" else "minimum_circumscribed"
    method = None
    if iso not in methods("cylinder"):
        method = "least_squares"
        note = (f"DAT({letter}) is associated by least squares: the "
                f"{iso.replace('_', ' ')} cylinder of ISO 5459 is not in this gmpc.")
        if note not in vm.notes:
            vm.notes.append(note)
    return datum_feature(act.points, label=letter, feature=kind, axis=act.el.axis,
                         method=method)


def _frame(vm: Any, letters: tuple[str, ...]):
    from ..gdt import datum_frame

    return datum_frame(*[_datum_feature(vm, d) for d in letters])


def _record(tname: str, kind: str, res: Any, tol: float, datums: tuple[str, ...],
            prefix: str = "", extra: dict | None = None) -> tuple[dict, str]:
    allowed = float(res.allowed) if res.allowed is not None else tol
    status = "INTOL" if res.value <= allowed else "OUTOL"
    values = {"actual": float(res.value), "tolerance": tol, "allowed": allowed,
              "bonus": float(res.bonus), "status": status, "datums": ",".join(datums),
              "characteristic": res.characteristic, **(extra or {})}
    return values, f"TA({tname}) = TOL/{kind},{prefix}{fmt(float(res.value))},{status}"


def evaluate_gdt(vm: Any, tname: str, tol: dict, name: str, act: Any) -> tuple[dict, str]:
    """Evaluate a datum-referenced tolerance on FA(`name`)."""
    from .. import gdt

    kind = tol["type"]
    datums = tuple(tol.get("datums", ()))
    label = f"FA({name})"
    if kind in ("PARLEL", "PERPEND"):
        feature = _kind(act, label, ("plane", "line", "hole", "shaft"), f"TOL/{kind}")
        fn = getattr(gdt, _CHARACTERISTIC[kind])
        res = fn(act.points, _frame(vm, datums[:1]).primary, feature=feature,
                 tolerance=tol["tol"])
        return _record(tname, kind, res, tol["tol"], datums)
    if kind == "COAXIAL":
        feature = _kind(act, label, ("line", "hole", "shaft"), "TOL/COAXIAL")
        res = gdt.coaxiality(act.points, _frame(vm, datums[:1]).primary, feature=feature,
                             tolerance=tol["tol"])
        return _record(tname, kind, res, tol["tol"], datums)
    if kind == "CONCEN":
        if act.type not in ("CIRCLE", "ARC", "CYLNDR") or act.points is None:
            raise Fail("E0409", f"TOL/CONCEN applies to a measured circle, arc or "
                                f"cylinder, but {label} is a {act.type}.")
        res = gdt.concentricity(act.points, _frame(vm, datums[:1]).primary,
                                tolerance=tol["tol"])
        return _record(tname, kind, res, tol["tol"], datums)
    if kind in ("PROFS", "PROFL"):
        return _profile(vm, tname, tol, name, act, datums)
    return _position(vm, tname, tol, name, act, datums)


def _profile(vm: Any, tname: str, tol: dict, name: str, act: Any,
             datums: tuple[str, ...]) -> tuple[dict, str]:
    from .. import gdt

    kind = tol["type"]
    lo, hi = tol["lo"], tol["hi"]
    if abs(lo + hi) > 1e-12 * max(1.0, abs(hi)):
        raise Fail("E0416", f"TOL/{kind} with unequal limits ({lo:g}, {hi:g}) is outside "
                            "gmpc's subset: the profile zone is centred on the nominal.")
    if act.points is None:
        raise Fail("E0409", f"FA({name}) has no points of its own, so TOL/{kind} has "
                            "nothing to evaluate.")
    frame = _frame(vm, datums) if datums else None
    g = vm.nominal_geometry(vm.nominal(name))
    nom = vm.nominal(name)

    def pt(p: np.ndarray) -> np.ndarray:
        return frame.to_frame(p) if frame is not None else p

    def vec(d: np.ndarray) -> np.ndarray:
        return frame.rotation @ d if frame is not None else d

    t, k = act.type, vm.k
    internal = nom.side == "INNER"
    if kind == "PROFS":
        if t == "PLANE":
            nominal = gdt.NominalPlane(pt(g["pos"]), vec(g["vec"]))
        elif t == "CYLNDR":
            nominal = gdt.NominalCylinder(pt(g["pos"]), vec(g["vec"]), 0.5 * nom.size * k,
                                          internal=internal)
        elif t == "SPHERE":
            nominal = gdt.NominalSphere(pt(g["pos"]), 0.5 * nom.size * k, internal=internal)
        else:
            raise Fail("E0409", f"TOL/PROFS applies to a plane, cylinder or sphere, but "
                                f"FA({name}) is a {t}.")
        res = gdt.profile_surface(act.points, nominal, frame=frame, tolerance=hi - lo)
        return _record(tname, kind, res, hi - lo, datums)
    if t in ("CIRCLE", "ARC"):
        r = (nom.size if t == "ARC" else 0.5 * nom.size) * k
        nominal = gdt.NominalCylinder(pt(g["pos"]), vec(g["vec"]), r, internal=internal)
        section = vec(g["vec"])
    elif t == "LINE":
        normal = unit(cross(g["pn"], g["vec"]), "the line's profile normal")
        nominal = gdt.NominalPlane(pt(g["pos"]), vec(normal))
        section = vec(g["pn"])
    else:
        raise Fail("E0409", f"TOL/PROFL applies to a line, circle or arc, but FA({name}) "
                            f"is a {t}.")
    res = gdt.profile_line(act.points, nominal, section_normal=section, frame=frame,
                           tolerance=hi - lo)
    return _record(tname, kind, res, hi - lo, datums)


def _position(vm: Any, tname: str, tol: dict, name: str, act: Any,
              datums: tuple[str, ...]) -> tuple[dict, str]:
    """TOL/POS that names datums: the position in their datum reference frame."""
    from .. import gdt

    frame = _frame(vm, datums)
    nom = vm.nominal(name)
    g = vm.nominal_geometry(nom)
    ted = frame.to_frame(g["pos"])
    material = tol["material"]
    kw: dict[str, Any] = {}
    if act.type in ("CIRCLE", "ARC", "CYLNDR"):
        feature = "hole" if act.side == "INNER" else "shaft"
        points = act.points
        if tol["dim"] == "3D":
            kw["nominal_axis"] = frame.rotation @ g["vec"]
        if material != "RFS":
            size = tol.get("size")
            if size is None:
                raise Fail("E0411", f"TOL/POS with {material} needs FA({name})'s size "
                                    "limits: output its TOL/DIAM first in the same OUTPUT, "
                                    f"as in OUTPUT/FA({name}),TA(diameter),TA({tname}).")
            kw.update(modifier=material, size_limits=size)
    elif material != "RFS":
        raise Fail("E0409", f"TOL/POS with {material} applies to a circle or a cylinder, "
                            f"but FA({name}) is a {act.type}.")
    elif act.points is None or act.type in ("POINT", "SPHERE"):
        feature = "point"
        from ._dmis_geometry import location

        points = location(act.el)
    else:
        raise Fail("E0409", f"TOL/POS with datums applies to a point, circle, cylinder or "
                            f"sphere, but FA({name}) is a {act.type}.")
    nominal = ted[:2] if tol["dim"] == "2D" else ted
    if feature == "hole" and act.type in ("CIRCLE", "ARC"):
        nominal = ted[:2]
    res = gdt.position(points, frame, nominal=nominal, feature=feature,
                       tolerance=tol["tol"], **kw)
    return _record(tname, "POS", res, tol["tol"], datums, prefix=f"{tol['dim']},",
                   extra={"dim": tol["dim"], "material": material})
