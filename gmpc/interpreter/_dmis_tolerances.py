"""DMIS tolerances evaluated on actual features: the ``TA()`` of an ``OUTPUT``.

Each evaluation returns the values of the ``TA()`` record (actual, nominal, deviation,
limits, status) and its DMIS text, ``TA(T1) = TOL/DIAM,dev,INTOL``. A status is
``INTOL`` when the actual is within the tolerance (limits included) and ``OUTOL``
otherwise: the bare comparison DMIS defines, with no allowance for the uncertainty of
measurement (for an ISO 14253-1 decision use ``gmpc accept``).

Form tolerances are the zone width of the feature's fit by the ``GEOALG`` in force:
``MINMAX`` gives ISO 1101's minimum zone; the default least squares gives the
peak-to-valley about the least-squares feature, which is never smaller.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ._avail_vm import fmt
from ._dmis_gdt import GDT_TYPES, evaluate_gdt
from ._dmis_geometry import angle_between, distance_between, location, vector_of
from ._dmis_vm import METHODS
from ._vm import Fail

__all__ = ["evaluate", "FORM_TYPES", "TWO_FEATURE"]

# The feature types each form tolerance applies to.
FORM_TYPES = {"FLAT": ("PLANE",), "STRGHT": ("LINE",), "CIRLTY": ("CIRCLE", "ARC"),
              "CYLCTY": ("CYLNDR",)}
# Tolerances between two features (an ANGLB with a datum takes one feature).
TWO_FEATURE = ("DISTB", "ANGLB")
_SIZE_TYPES = ("CIRCLE", "ARC", "CYLNDR", "SPHERE")


def _status(ok: bool) -> str:
    return "INTOL" if ok else "OUTOL"


def _two_sided(vm: Any, tname: str, kind: str, actual: float, nominal: float, lo: float,
               hi: float, extra: dict | None = None) -> tuple[dict, str]:
    dev = actual - nominal
    # Compare in the printed resolution's terms only through exact arithmetic: a
    # deviation of exactly the limit is in tolerance.
    status = _status(lo <= dev <= hi)
    values = {"actual": actual, "nominal": nominal, "deviation": dev, "lower": lo,
              "upper": hi, "status": status, **(extra or {})}
    return values, f"TA({tname}) = TOL/{kind},{fmt(dev)},{status}"


def _zone(tname: str, kind: str, actual: float, tol: float, extra: dict | None = None,
          prefix: str = "") -> tuple[dict, str]:
    status = _status(actual <= tol)
    values = {"actual": actual, "tolerance": tol, "status": status, **(extra or {})}
    return values, f"TA({tname}) = TOL/{kind},{prefix}{fmt(actual)},{status}"


def evaluate(vm: Any, tname: str, tol: dict, feats: list[tuple[str, str]]
             ) -> tuple[dict, str]:
    """Evaluate tolerance `tname` on the actual features `feats` ((kind, name) pairs)."""
    kind = tol["type"]
    need = 2 if kind == "DISTB" or (kind == "ANGLB" and tol.get("datum") is None) else 1
    if len(feats) < need:
        listed = ", ".join(f"FA({n})" for _, n in feats) or "none"
        raise Fail("E0411", f"TA({tname}) evaluates TOL/{kind} on {need} feature"
                            f"{'s' if need > 1 else ''} listed before it in the OUTPUT, but "
                            f"it has {listed}.")
    feats = feats[-need:]
    acts = [vm.actual(n) for _, n in feats]
    k = vm.k
    if kind in FORM_TYPES:
        act = acts[0]
        if act.type not in FORM_TYPES[kind]:
            raise Fail("E0409", f"TOL/{kind} applies to a {' or '.join(FORM_TYPES[kind])}, "
                                f"but FA({feats[0][1]}) is a {act.type}.")
        if act.fit is None:
            raise Fail("E0409", f"FA({feats[0][1]}) has no points of its own (it was "
                                f"constructed), so TOL/{kind} has nothing to evaluate.")
        method = act.method or "least_squares"
        word = next(w for w, m in METHODS.items() if m == method)
        return _zone(tname, kind, float(act.fit.form_error) / k, tol["tol"],
                     {"algorithm": word, "method": method})
    if kind == "DIAM":
        act, name = acts[0], feats[0][1]
        if act.type not in _SIZE_TYPES:
            raise Fail("E0409", f"TOL/DIAM applies to a circle, arc, cylinder or sphere, "
                                f"but FA({name}) is a {act.type}.")
        nom = vm.nominal(name)
        nominal = 2.0 * nom.size if act.type == "ARC" else nom.size
        return _two_sided(vm, tname, kind, 2.0 * act.el.radius / k, nominal, tol["lo"],
                          tol["hi"])
    if kind == "DISTB":
        d = distance_between(acts[0].el, acts[1].el, tol["mode"]) / k
        return _two_sided(vm, tname, kind, d, tol["nominal"], tol["lo"], tol["hi"],
                          {"mode": tol["mode"]})
    if kind == "ANGLB":
        other = acts[1].el if tol.get("datum") is None else vm.datum_element(tol["datum"])
        a = vm.from_radians(angle_between(acts[0].el, other))
        return _two_sided(vm, tname, kind, a, tol["nominal"], tol["lo"], tol["hi"])
    if kind in GDT_TYPES or (kind == "POS" and (tol["datums"] or tol["material"] != "RFS")):
        if kind == "POS":
            _check_lineage(vm, tname, tol["datums"])
            if not tol["datums"]:
                raise Fail("E0415", f"TOL/POS of T({tname}) with {tol['material']} needs "
                                    "its datums, as in TOL/POS,2D,t,MMC,DAT(A),DAT(B).")
        return evaluate_gdt(vm, tname, tol, feats[0][1], acts[0])
    return _position(vm, tname, tol, feats[0][1], acts[0])


def _check_lineage(vm: Any, tname: str, datums: tuple[str, ...]) -> None:
    # The nominal location is read in the current coordinate system, so that system must
    # be the datums': otherwise the true position would mean something else.
    if datums and tuple(vm.lineage[:len(datums)]) != tuple(datums):
        made = ", ".join(f"DAT({d})" for d in vm.lineage) or "no datums (DATSET/MCS)"
        want = ",".join(f"DAT({d})" for d in datums)
        raise Fail("E0415", f"TOL/POS of T({tname}) refers to {want}, but the current "
                            f"coordinate system was made from {made}; make it with "
                            f"DATSET/{want},... before the OUTPUT.")


def _position(vm: Any, tname: str, tol: dict, name: str, act: Any) -> tuple[dict, str]:
    """TOL/POS with no datums: RFS, in the current coordinate system."""
    nom = vm.nominal(name)
    actual_pos = vm.point_out(location(act.el))
    nominal_pos = np.asarray(nom.pos, dtype=float)
    axis = None
    if tol["dim"] == "2D":
        v = nom.vec if nom.vec is not None else (
            None if vector_of(act.el) is None else vm.vec_out(vector_of(act.el)))
        if v is None:
            raise Fail("E0409", f"a 2D position needs a direction, and FA({name}) (a "
                                f"{act.type}) has none; use TOL/POS,3D.")
        axis = np.asarray(v, dtype=float) / math.sqrt(float(np.dot(v, v)))
    points = [actual_pos]
    if act.type == "CYLNDR" and "length" in act.extra:
        # The whole measured axis must lie in the zone: check both of its ends.
        a = vm.vec_out(act.el.axis)
        half = 0.5 * act.extra["length"] / vm.k
        points = [actual_pos - half * a, actual_pos + half * a]
    worst = 0.0
    for p in points:
        d = p - nominal_pos
        if axis is not None:
            d = d - float(d @ axis) * axis
        worst = max(worst, 2.0 * math.sqrt(float(d @ d)))
    return _zone(tname, "POS", worst, tol["tol"], {"dim": tol["dim"], "material": "RFS"},
                 prefix=f"{tol['dim']},")
