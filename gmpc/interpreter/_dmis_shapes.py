"""The shapes of DMIS statements: how each one's arguments are read and checked.

A shape takes the binder's :class:`~._dmis_binder.Reader` and the statement, reports
what is wrong where, records the labels and variables the statement defines, and
returns the handler's prepared arguments (numbers and texts as getters, labels as
names). The table of statements that uses them is :mod:`._dmis_registry`.
"""

from __future__ import annotations

from typing import Any

from ..geometry import methods
from ._dmis_vm import METHODS
from ._dmis_words import SCOPES, TYPES
from ._syntax import Label, Op, Ref

__all__ = ["GEOMETRY_FEATURE", "CONST_HOW", "gdt_available"]

# The gmpc.geometry feature each DMIS feature type is fitted as.
GEOMETRY_FEATURE = {"LINE": "line", "PLANE": "plane", "CIRCLE": "circle", "ARC": "circle",
                    "CYLNDR": "cylinder", "SPHERE": "sphere"}
# Numbers after CART or POL in FEAT/...: (least, most), for each type.
_FEAT_NUMBERS = {"POINT": (6, 6), "PLANE": (6, 6), "CIRCLE": (7, 7), "ARC": (9, 9),
                 "CYLNDR": (7, 8), "SPHERE": (4, 7), "CONE": (7, 7)}
_SIDED = ("CIRCLE", "ARC", "CYLNDR", "SPHERE", "CONE")
_AXIS_WORDS = ("XDIR", "YDIR", "ZDIR", "XORIG", "YORIG", "ZORIG")


def gdt_available() -> bool:
    """Whether gmpc's datum tolerances (issue 17, ``gmpc.gdt``) are installed."""
    import importlib.util

    return importlib.util.find_spec("gmpc.gdt") is not None


# --- shapes -----------------------------------------------------------------------------

def shape_start(r, st):
    name = r.text("the name")
    version = r.number("the version") if r.more() else None
    return name, version


def shape_units(r, st):
    return (r.opt_word(("ANGDEC", "ANGRAD")),)


def shape_loose(r, st):
    # Recorded statements: any words, labels, numbers and strings.
    out = []
    while r.more():
        a = r.peek()
        if isinstance(a, Ref) and a.is_word:
            out.append(a.base)
            r.i += 1
        elif isinstance(a, Label):
            r.b.check_label_kind(a)
            out.append(a.text())
            r.i += 1
        else:
            out.append(r.value("an argument"))
    return tuple(out)


def shape_mode(r, st):
    words = []
    while r.more():
        words.append(r.word(("PROG", "MAN", "AUTO"), "the mode"))
    return tuple(words)


def shape_snsdef(r, st):
    kind = r.word(("FIXED", "INDEX"), "the sensor's mounting")
    form = r.word(("CART", "POL"), "the sensor's form")
    nums = []
    while r.more():
        nums.append(r.number("a number of the sensor"))
    if not 4 <= len(nums) <= 9:
        r.fail(f"SNSDEF/PROBE,{kind},{form} takes 4 to 9 numbers (the last is the tip "
               f"diameter), got {len(nums)}", st.command_span, "E0102")
    r.b.sensors.add(st.target.name)
    return f"{kind},{form}", nums


def shape_snslct(r, st):
    lab = r.label(("S", "SA"), "the sensor")
    if lab.kind == "S":
        r.defined(lab, r.b.sensors, "define it with S(name)=SNSDEF/PROBE,...")
    return (lab.name,)


def shape_one_number(what):
    def shape(r, st):
        return (r.number(what),)
    return shape


def shape_fedrat(r, st):
    unit = r.word(("MPM", "MMPS", "IPM", "IPS", "PCENT"), "the unit")
    return unit, r.number("the speed")


def shape_goto(r, st):
    return tuple(r.numbers(3, "x, y and z"))


def shape_goto_incr(r, st):
    return tuple(r.numbers(4, "the distance and the direction i, j, k"))


def shape_feat(r, st):
    ftype = st.minor
    side = None
    bounded = False
    if ftype in _SIDED:
        side = r.word(("INNER", "OUTER"), "the side")
    if ftype == "LINE":
        bounded = r.word(("BND", "UNBND"), "the kind of line") == "BND"
    form = r.word(("CART", "POL"), "the coordinate form")
    nums = []
    while r.more():
        nums.append(r.number("a number of the feature"))
    lo, hi = (9, 9) if ftype == "LINE" else _FEAT_NUMBERS[ftype]
    if not lo <= len(nums) <= hi:
        want = f"{lo}" if lo == hi else f"{lo} to {hi}"
        r.fail(f"FEAT/{ftype}{',' + side if side else ''},{form} takes {want} numbers, got "
               f"{len(nums)}", st.command_span, "E0102")
    r.b.features[st.target.name] = ftype
    return ({"form": form, "side": side, "numbers": nums, "bounded": bounded},)


def shape_meas(relative):
    def shape(r, st):
        lab = r.label(("F",), "the feature")
        name = r.defined(lab, r.b.features, "declare it first with "
                                            f"F({lab.name})=FEAT/{st.minor},...")
        have = r.b.features.get(name)
        if have is not None and have != st.minor:
            r.b.error("E0103", f"{st.major}/{st.minor} measures F({name}), which is a "
                               f"{have}", lab.span)
        n = r.number("the number of points")
        ref = None
        if relative:
            ref_lab = r.label(("FA",), "the reference feature")
            ref = r.defined(ref_lab, r.b.measured, "measure it first")
        r.b.measured.add(name)
        return name, n, ref
    return shape


def shape_ptmeas(r, st):
    return tuple(r.numbers(6, "the point and its surface normal i, j, k"))


CONST_HOW = {"POINT": ("BF", "INTOF", "PROJCT", "MIDPT"),
              "LINE": ("BF", "INTOF", "PROJCT", "MIDLI"),
              "PLANE": ("BF", "MIDPL"), "CIRCLE": ("BF",), "ARC": ("BF",),
              "CYLNDR": ("BF",), "SPHERE": ("BF",)}
# Constructions that only refit the points of one measured feature of the same type.
_REFIT_ONLY = ("ARC", "CYLNDR", "SPHERE")


def shape_const(r, st):
    lab = r.label(("F",), "the constructed feature")
    how = r.word(CONST_HOW[st.minor], f"the construction of a {st.minor}")
    sources = []
    while r.more():
        src = r.label(("F", "FA"), "a feature")
        table = r.b.measured if src.kind == "FA" else r.b.features
        r.defined(src, table, "measure or construct it first" if src.kind == "FA" else
                  "declare it first with FEAT/")
        sources.append((src.kind, src.name))
    kinds = {k for k, _ in sources}
    if len(kinds) > 1:
        r.fail(f"CONST/{st.minor} builds from actuals FA() or from nominals F(), not both",
               st.command_span)
    need = 1 if how == "BF" else 2
    if len(sources) < need or (how != "BF" and len(sources) != 2):
        want = "at least one feature" if how == "BF" else "two features"
        r.fail(f"CONST/{st.minor},...,{how} takes {want}, got {len(sources)}",
               st.command_span, "E0102")
    if st.minor in _REFIT_ONLY:
        src_type = r.b.features.get(sources[0][1])
        if len(sources) != 1 or kinds != {"FA"} or src_type not in (st.minor, None):
            r.fail(f"CONST/{st.minor},...,BF fits anew the points of one measured "
                   f"{st.minor}, as in CONST/{st.minor},F(n),BF,FA(m)", st.command_span)
    if kinds == {"FA"}:
        r.b.measured.add(lab.name)
    r.b.features.setdefault(lab.name, st.minor)
    return lab.name, how, tuple(sources)


def shape_datdef(r, st):
    lab = r.label(("F", "FA"), "the datum feature")
    table = r.b.measured if lab.kind == "FA" else r.b.features
    r.defined(lab, table, "measure it first" if lab.kind == "FA" else
              "declare it first with FEAT/")
    dat = r.label(("DAT",), "the datum")
    r.b.datums.add(dat.name)
    return lab.kind, lab.name, dat.name


def _defines_csys(r, st) -> None:
    if st.target is not None:
        r.b.csys.add(st.target.name)


def shape_datset(r, st):
    specs = []
    seen: dict[str, str] = {}
    while r.more():
        dat = r.label(("DAT",), "a datum")
        r.defined(dat, r.b.datums, "define it first with DATDEF/FA(name),DAT(x)")
        words = []
        while r.peek_signed_word() is not None:
            w = r.signed_word(_AXIS_WORDS, f"what DAT({dat.name}) sets")
            if w.startswith("-") and not w.endswith("DIR"):
                r.fail(f"an origin has no sign, got {w}", st.args[r.i - 1].span)
            key = w.lstrip("-")
            if key in seen:
                r.fail(f"{key} is set twice, by DAT({seen[key]}) and DAT({dat.name})",
                       st.args[r.i - 1].span)
            seen[key] = dat.name
            words.append(w)
        if not words:
            r.fail(f"DAT({dat.name}) sets nothing; follow it with XDIR, YDIR, ZDIR, XORIG, "
                   "YORIG or ZORIG")
        specs.append((dat.name, tuple(words)))
    if not specs:
        r.missing("a datum, as in DAT(A),ZDIR,ZORIG")
    if sum(w.endswith("DIR") for _, ws in specs for w in ws) > 2:
        r.fail("DATSET sets at most two axis directions; the third follows from them",
               st.command_span)
    _defines_csys(r, st)
    return (tuple(specs),)


def shape_datset_mcs(r, st):
    _defines_csys(r, st)
    return ()


def _feature_or_datum(r) -> Label:
    """An FA(), F() or DAT() label, checked to be defined."""
    lab = r.label(("FA", "F", "DAT"), "the feature")
    if lab.kind == "DAT":
        r.defined(lab, r.b.datums, "define it first with DATDEF/")
    else:
        r.defined(lab, r.b.measured if lab.kind == "FA" else r.b.features,
                  "measure it first")
    return lab


def shape_trans(r, st):
    moves = []
    while r.more():
        axis = r.word(("XORIG", "YORIG", "ZORIG"), "the origin to move")[0]
        a = r.peek()
        if isinstance(a, Label):
            lab = _feature_or_datum(r)
            moves.append((axis, lab.kind, lab.name))
        else:
            moves.append((axis, "value", r.number(f"the {axis} origin")))
    if not moves:
        r.missing("an origin and its value, as in XORIG,10")
    _defines_csys(r, st)
    return (tuple(moves),)


def shape_rotate(r, st):
    a = r.peek()
    if isinstance(a, Label):
        lab = _feature_or_datum(r)
        axis = st.minor[0]
        others = tuple(f"{c}DIR" for c in "XYZ" if c != axis)
        direction = r.signed_word(others, "the axis turned onto the feature")
        out = (lab.kind, lab.name, direction)
    else:
        out = ("value", r.number("the angle"), None)
    _defines_csys(r, st)
    return out


def shape_save(r, st):
    lab = r.label(("D", "DA"), "the coordinate system")
    r.b.csys.add(lab.name)
    return (lab.name,)


def shape_recall(r, st):
    lab = r.label(("D", "DA"), "the coordinate system")
    r.defined(lab, r.b.csys, "make it with D(name)=DATSET/... or SAVE/DA(name)")
    return (lab.name,)


def _datum_list(r, most: int) -> tuple[str, ...]:
    # A tolerance may name datums that a DATDEF defines later in the text: programs
    # declare their tolerances first. The binder checks them at the end.
    out = []
    while r.more() and isinstance(r.peek(), Label):
        lab = r.label(("DAT",), "a datum")
        r.b.datum_uses.append(lab)
        out.append(lab.name)
    if len(out) > most:
        r.fail(f"a tolerance refers to at most {most} datums, got {len(out)}")
    return tuple(out)


def shape_tol(r, st):
    kind = st.minor
    spec: dict[str, Any] = {"type": kind}
    if kind in ("FLAT", "STRGHT", "CIRLTY", "CYLCTY"):
        spec["tol"] = r.number("the tolerance")
    elif kind in ("PARLEL", "PERPEND", "CONCEN", "COAXIAL"):
        spec["tol"] = r.number("the tolerance")
        spec["datums"] = _datum_list(r, 1)
        if not spec["datums"]:
            r.missing("the datum, as in DAT(A)")
    elif kind == "DIAM":
        spec["lo"] = r.number("the lower tolerance")
        spec["hi"] = r.number("the upper tolerance")
    elif kind == "DISTB":
        r.word(("NOMINL",), "the first word")
        spec["nominal"] = r.number("the nominal distance")
        spec["lo"] = r.number("the lower tolerance")
        spec["hi"] = r.number("the upper tolerance")
        spec["mode"] = r.opt_word(("AVG", "MIN", "MAX")) or "AVG"
    elif kind == "ANGLB":
        spec["nominal"] = r.number("the nominal angle")
        spec["lo"] = r.number("the lower tolerance")
        spec["hi"] = r.number("the upper tolerance")
        ds = _datum_list(r, 1)
        spec["datum"] = ds[0] if ds else None
    elif kind == "POS":
        spec["dim"] = r.word(("2D", "3D"), "the zone")
        spec["tol"] = r.number("the tolerance")
        spec["material"] = r.word(("RFS", "MMC", "LMC"), "the material condition")
        spec["datums"] = _datum_list(r, 3)
    else:  # PROFL, PROFS
        spec["lo"] = r.number("the lower tolerance")
        spec["hi"] = r.number("the upper tolerance")
        spec["datums"] = _datum_list(r, 3)
    needs_gdt = kind in ("PARLEL", "PERPEND", "PROFL", "PROFS", "CONCEN", "COAXIAL") or (
        kind == "POS" and spec["material"] != "RFS")
    if needs_gdt and not gdt_available():
        what = f"TOL/POS with {spec['material']}" if kind == "POS" else f"TOL/{kind}"
        r.fail(f"{what} needs gmpc's datum tolerances (gmpc.gdt, issue 17), which this "
               "installation does not have", st.command_span, "E0105")
    r.b.tols[st.target.name] = kind
    return (spec,)


def shape_geoalg(r, st):
    alg = r.word(tuple(METHODS), "the algorithm")
    method = METHODS[alg]
    feature = GEOMETRY_FEATURE.get(st.minor)
    have = methods(feature) if feature else ("least_squares",)
    if method not in have:
        shown = ", ".join(k for k, v in METHODS.items() if v in have and k != "DEFALT")
        r.fail(f"GEOALG/{st.minor},{alg} asks for the {method.replace('_', ' ')} "
               f"{st.minor.lower()}, which gmpc does not compute; a {st.minor} takes "
               f"{shown}", st.args[0].span)
    return (method,)


def shape_output(r, st):
    items = []
    while r.more():
        lab = r.label(("F", "FA", "T", "TA"), "what to output")
        if lab.kind == "FA":
            r.defined(lab, r.b.measured, "measure or construct it first")
        elif lab.kind == "F":
            r.defined(lab, r.b.features, "declare it first with FEAT/")
        else:
            r.defined(lab, r.b.tols, "define it first with T(name)=TOL/...")
        items.append((lab.kind, lab.name))
    if not items:
        r.missing("what to output, as in FA(name),TA(name)")
    return (tuple(items),)


def shape_text(r, st):
    return (r.text("the text"),)


def shape_device(r, st):
    r.b.devices.add(st.target.name)
    return (r.text("the file name"),)


def shape_open(r, st):
    lab = r.label(("DID",), "the device")
    r.defined(lab, r.b.devices, "define it first with DID(name)=DEVICE/STOR,'file'")
    if r.opt_word(("FDATA",)):
        r.word(("DMIS",), "the data format")
    else:
        r.word(("DIRECT", "FDATA"), "the device's use")
    r.word(("OUTPUT",), "the direction")
    how = r.opt_word(("OVERWR", "APPEND"))
    return lab.name, how == "APPEND"


def shape_close(r, st):
    lab = r.label(("DID",), "the device")
    r.defined(lab, r.b.devices, "define it first with DEVICE/")
    r.opt_word(("KEEP",))
    return (lab.name,)


def shape_write(r, st):
    lab = r.label(("DID",), "the device")
    r.defined(lab, r.b.devices, "define it first with DEVICE/")
    values = []
    while r.more():
        values.append(r.value("a value to write"))
    return lab.name, tuple(values)


def shape_decl(r, st):
    r.opt_word(SCOPES)
    vtype = r.word(TYPES, "the type")
    if vtype == "CHAR":
        r.number("the length")
    names = []
    while r.more():
        a = r.peek()
        if not (isinstance(a, Ref) and a.is_word and a.base[0].isalpha()):
            r.fail(f"DECL names variables, got {a.text() if isinstance(a, Label) else 'that'}")
        if a.base in r.b.variables:
            r.b.error("E0203", f"{a.base} is declared twice", a.span)
        r.i += 1
        names.append(a.base)
        r.b.variables[a.base] = vtype
    if not names:
        r.missing("the names of the variables")
    return vtype, tuple(names)


def shape_assign(r, st):
    name = st.target.base
    if name not in r.b.variables:
        r.b.error("E0201", f"{name} is not a declared variable; declare it first, as in "
                           f"DECL/LOCAL,DOUBLE,{name}", st.target.span)
    return (r.value("the value"),)


def shape_if(r, st):
    a = r.peek()
    if a is not None and not (isinstance(a, Op) and a.op == "()"):
        r.fail("the condition of IF/ is written in brackets, as in IF/(X.GT.0)")
    return (r.value("the condition"),)


def shape_do(r, st):
    a = r.peek()
    if not (isinstance(a, Ref) and a.is_word):
        r.fail("DO/ starts with its index variable, as in DO/I,1,10,1")
    if a.base not in r.b.variables:
        r.b.error("E0201", f"{a.base} is not a declared variable; declare it first, as in "
                           f"DECL/LOCAL,INTGR,{a.base}", a.span)
    elif r.b.variables[a.base] not in ("INTGR", "LONG"):
        r.b.error("E0103", f"the index of DO/ must be an INTGR or LONG variable, but "
                           f"{a.base} is {r.b.variables[a.base]}", a.span)
    r.i += 1
    start = r.number("the start")
    end = r.number("the end")
    step = r.number("the step") if r.more() else None
    return a.base, start, end, step


def shape_jumpto(r, st):
    a = r.peek()
    inner = a.args[0] if isinstance(a, Op) and a.op == "()" else None
    if not (isinstance(inner, Ref) and inner.is_word):
        r.fail("JUMPTO/ names its label in brackets, as in JUMPTO/(NEXT)")
    r.i += 1
    return (inner,)
