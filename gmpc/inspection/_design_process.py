"""Reading a design file's ``[process]`` and ``[lot]`` tables."""

from __future__ import annotations

import math

from .._config import Table
from ._design import (
    FORM_OF,
    DefectSpec,
    Dist,
    InspectFeature,
    Lobe,
    LotSpec,
    SurfaceProcess,
)

__all__ = ["read_process", "read_lot"]


def _dist(t: Table, name: str, default: float = 0.0) -> Dist:
    if not t.has(name):
        t.raw(name, None)
        return Dist(default)
    value = t.raw(name)
    if isinstance(value, dict):
        sub = t.table(name)
        centre = sub.real("value")
        if sub.has("sigma") == sub.has("half_width"):
            raise t.fail(name, "a distribution must give exactly one of 'sigma' (normal) or "
                         "'half_width' (uniform) beside 'value'.")
        sigma = sub.real("sigma", nonnegative=True) if sub.has("sigma") else 0.0
        half = sub.real("half_width", nonnegative=True) if sub.has("half_width") else 0.0
        sub.close()
        return Dist(centre, sigma, half)
    return Dist(t.real(name))


def read_process(t: Table, inspect: list[InspectFeature], used: dict[str, str]):
    beta = t.real("defect_rate")
    if not 0.0 <= beta <= 1.0:
        raise t.fail("defect_rate", f"must lie in [0, 1], got {beta!r}.")
    by_name = {f.name: f for f in inspect}
    defects = []
    tables = t.tables("defects")
    for dt in tables:
        fname = dt.string("inspect").upper()
        if fname not in by_name:
            raise dt.fail("inspect", f"names no inspected feature: got {fname!r}, they are "
                          f"{', '.join(repr(n) for n in by_name)}.")
        f = by_name[fname]
        if f.kind == "rectangle":
            raise dt.fail("inspect", "a rectangle has no form tolerance for a localized "
                          "defect to spoil; put the defect on a circle, line or plane.")
        if f.kind == "cylinder":
            raise dt.fail("inspect", "defects are planned on circles, lines and planes; a "
                          "cylinder's points per section are given (points), so put the "
                          "defect on a circle, line or plane.")
        if any(d[0] == fname for d in defects):
            raise dt.fail("inspect", f"repeats the feature {fname!r}; give each feature's "
                          "smallest defect once.")
        depth = dt.real("depth", positive=True)
        if f.kind == "circle":
            if dt.has("angle") == dt.has("width"):
                raise dt.error("a circle's defect needs exactly one of 'angle' (cone angle, "
                               "degrees) or 'width' (arc length).", key=dt.key)
            if dt.has("angle"):
                size = dt.real("angle", positive=True)
                if size > 360.0:
                    raise dt.fail("angle", f"must lie in (0, 360] degrees, got {size:g}.")
            else:
                size = math.degrees(dt.real("width", positive=True) / f.geometry["radius"])
        elif f.kind == "line":
            size = dt.real("width", positive=True)
            length = _line_length(f)
            if size >= length:
                raise dt.fail("width", f"must be less than the line's length ({length:g}), "
                              f"got {size:g}.")
        else:
            if dt.has("area") == dt.has("width"):
                raise dt.error("a plane's defect needs exactly one of 'width' (the diameter "
                               "of the disc) or 'area'.", key=dt.key)
            size = (dt.real("width", positive=True) if dt.has("width")
                    else 2.0 * math.sqrt(dt.real("area", positive=True) / math.pi))
        share = dt.real("share", default=None) if dt.has("share") else None
        form = next((c for c in f.characteristics if c.form), None)
        if form is None:
            raise dt.error(f"feature {fname!r} needs a {FORM_OF[f.kind]} tolerance: its "
                           "smallest defect spoils its form.", key=f.key)
        if depth <= form.upper:
            raise dt.fail("depth", f"({depth:g}) must exceed the {form.quantity} tolerance "
                          f"of {fname} ({form.upper:g}): a defect within tolerance does not "
                          "make the part defective.")
        dt.close()
        defects.append((fname, size, depth, share, dt.key))
    given = [d[3] for d in defects if d[3] is not None]
    if defects:
        if given and len(given) != len(defects):
            raise t.fail("defects", "give every defect a share, or none (they then split "
                         "the defect rate equally).")
        shares = given if given else [1.0 / len(defects)] * len(defects)
        if any(s <= 0 for s in shares) or abs(sum(shares) - 1.0) > 1e-9:
            raise t.fail("defects", f"the shares must be positive and add up to 1, got "
                         f"{shares}.")
    else:
        shares = []
    specs = tuple(DefectSpec(inspect=d[0], size=d[1], depth=d[2], share=s, key=d[4])
                  for d, s in zip(defects, shares, strict=True))
    if beta > 0 and not specs:
        raise t.fail("defect_rate", "is positive but no [[process.defects]] says what the "
                     "defects are.")
    surfaces: dict[str, SurfaceProcess] = {}
    st = t.table("surfaces", default=None)
    if st is not None:
        for key, _ in list(st.items()):
            if key not in used:
                raise st.fail(key, f"is not an inspected surface; they are "
                              f"{', '.join(repr(u) for u in used)}.")
            sub = st.table(key)
            round_ = "." not in key
            shift = tilt = (Dist(0.0), Dist(0.0))
            taper = Dist(0.0)
            if round_:
                size = _dist(sub, "radius")
                squareness = Dist(0.0)
                shift = (_dist(sub, "x"), _dist(sub, "y"))
                tilt = _tilt(sub, by_name[used[key]])
            else:
                size = _dist(sub, "offset")
                squareness = _dist(sub, "squareness")
                if key.endswith(".top") and (squareness.value or squareness.std):
                    raise sub.fail("squareness", "is for side faces, not the top.")
                squareness = _radians(squareness)
                taper = _radians(_dist(sub, "taper"))
                if (taper.value or taper.std) and (key.endswith(".top") or not any(
                        f.surface == key and f.kind == "plane" for f in inspect)):
                    raise sub.fail("taper", "turns a side face about its top edge; it is "
                                   "for faces inspected as planes (a line is one depth).")
            lobes = []
            for lt in sub.tables("lobes"):
                order = lt.integer("order", minimum=1)
                amp = _dist(lt, "amplitude")
                phase = lt.raw("phase", "random")
                if isinstance(phase, str) and phase.strip().lower() == "random":
                    ph = None
                else:
                    ph = lt.angle("phase")
                lt.close()
                lobes.append(Lobe(order, amp, ph))
            rough = sub.real("roughness", default=0.0, nonnegative=True)
            sub.close()
            surfaces[key] = SurfaceProcess(key=key, size=size, squareness=squareness,
                                           lobes=tuple(lobes), roughness=rough, shift=shift,
                                           tilt=tilt, taper=taper)
        st.close()
    t.close()
    return beta, specs, surfaces


def _radians(d: Dist) -> Dist:
    return Dist(math.radians(d.value), math.radians(d.sigma), math.radians(d.half_width))


def _tilt(sub: Table, f: InspectFeature) -> tuple[Dist, Dist]:
    """``tilt_x``, ``tilt_y`` (degrees) of a bore's or boss's axis, in radians."""
    out = []
    for name in ("tilt_x", "tilt_y"):
        d = _dist(sub, name)
        if (d.value or d.std) and f.kind != "cylinder":
            raise sub.fail(name, f"tilts the axis of {f.name!r}, which is inspected as a "
                           "circle (one section, whose truth is an upright circle): inspect "
                           "it in several sections (kind = \"cylinder\", depths = [...]).")
        if abs(d.value) + 6.0 * d.std > 20.0:
            raise sub.fail(name, f"must stay within +-20 degrees (the simulator's limit), "
                           f"got {d.value:g} with spread {d.std:g}.")
        out.append(_radians(d))
    return out[0], out[1]


def _line_length(f: InspectFeature) -> float:
    g = f.geometry
    return g["length"] if f.face in ("front", "back") else g["width"]


def read_lot(t: Table, inspect: list[InspectFeature]) -> LotSpec:
    method = t.choice("plan", ("attributes", "variables"), default="attributes")
    aql = t.real("aql")
    if not 0.0 < aql < 1.0:
        raise t.fail("aql", f"must lie strictly between 0 and 1 (a fraction nonconforming), "
                     f"got {aql!r}.")
    ltpd = t.real("ltpd") if t.has("ltpd") else None
    if ltpd is not None and not aql < ltpd < 1.0:
        raise t.fail("ltpd", f"must lie between aql ({aql:g}) and 1, got {ltpd!r}.")
    pr = t.real("producer_risk", default=0.05)
    cr = t.real("consumer_risk", default=0.10)
    for key, v in (("producer_risk", pr), ("consumer_risk", cr)):
        if not 0.0 < v < 0.5:
            raise t.fail(key, f"must lie strictly between 0 and 0.5, got {v!r}.")
    size = t.integer("size", minimum=1) if t.has("size") else None
    oc = t.choice("oc", ("binomial", "hypergeometric"), default="binomial")
    if oc == "hypergeometric" and size is None:
        raise t.fail("oc", "'hypergeometric' needs lot.size, the number of parts in a lot.")
    n = t.integer("sample_size", minimum=1) if t.has("sample_size") else None
    if method == "attributes" and (ltpd is None) == (n is None):
        raise t.error("an attributes plan needs exactly one of ltpd (with both risks n and "
                      "c follow) or sample_size (c follows from the aql).", key="lot")
    char = limit = None
    if method == "variables":
        if ltpd is None:
            raise t.fail("ltpd", "is required for a variables plan.")
        if n is not None:
            raise t.fail("sample_size", "does not apply to a variables plan (n follows from "
                         "aql and ltpd).")
        char = t.string("characteristic")
        names = {c.name.upper(): c for f in inspect for c in f.characteristics}
        c = names.get(char.upper())
        if c is None:
            raise t.fail("characteristic", f"must name a characteristic as FEATURE.quantity, "
                         f"one of {', '.join(repr(n) for n in names)}; got {char!r}.")
        char = c.name
        sides = [s for s, v in (("lower", c.lower), ("upper", c.upper)) if v is not None]
        if t.has("limit"):
            limit = t.choice("limit", ("lower", "upper"))
            if limit not in sides:
                raise t.fail("limit", f"{char} has no {limit} limit.")
        elif len(sides) == 1:
            limit = sides[0]
        else:
            raise t.fail("limit", f"is required: {char} has two limits and the s-method "
                         "controls one ('lower' or 'upper').")
    t.close()
    return LotSpec(method=method, aql=aql, ltpd=ltpd, producer_risk=pr, consumer_risk=cr,
                   sample_size=n, size=size, oc=oc, characteristic=char, limit=limit)
