"""The DMIS dialect's handlers: one function per statement form.

Each takes ``(vm, instruction)`` and returns the next pc, or None for the next
instruction. The binder has checked each statement's shape and prepared its arguments
(numbers and texts are getters; labels are names); the handlers check values.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from ._dmis_expr import format_value, number_of, text_of, truth_of
from ._dmis_geometry import (
    construct,
    datum_frame,
    fit_feature,
    location,
    rotate,
    translate,
    vector_of,
)
from ._dmis_tolerances import evaluate
from ._dmis_vm import Actual, DmisVM, Nominal
from ._elements import Alignment
from ._vm import Fail, Instruction, finite, next_iteration, whole

__all__ = ["HANDLERS"]


def _num(g, vm: DmisVM, what: str) -> float:
    return number_of(g(vm), what)


def _nums(gs, vm: DmisVM, what: str) -> np.ndarray:
    return np.array([_num(g, vm, what) for g in gs], dtype=float)


# --- framing, units, settings ------------------------------------------------------------

def h_start(vm: DmisVM, ins: Instruction) -> None:
    """DMISMN, DMISMD, FILNAM: echo the statement into the output."""
    name_g, version_g = ins.args
    name = text_of(name_g(vm), "the program's name")
    text = f"{ins.stmt.major}/'{name}'"
    if version_g is not None:
        text += f",{_num(version_g, vm, 'the version'):04.1f}"
    vm.settings[ins.stmt.major] = text
    vm.out(text)


def h_end(vm: DmisVM, ins: Instruction) -> int:
    """ENDFIL, ENDMDL: the end of the program."""
    vm.out(ins.stmt.major)
    return vm.halt()


def h_units(vm: DmisVM, ins: Instruction) -> None:
    """UNITS/MM|INCH[,ANGDEC|ANGRAD]."""
    vm.set_units("inch" if ins.stmt.minor == "INCH" else "mm")
    vm.angle_unit = "rad" if ins.args[0] == "ANGRAD" else "deg"
    vm.out(vm.units_line())


def h_setting(vm: DmisVM, ins: Instruction) -> None:
    """A statement recorded for the trace that changes nothing on the simulated CMM."""
    vals = [format_value(a(vm)) if callable(a) else a for a in ins.args]
    vm.settings[vm.program.statement_name(ins.stmt)] = vals
    vm.emit("setting", command=vm.program.statement_name(ins.stmt), values=vals)


def h_mode(vm: DmisVM, ins: Instruction) -> None:
    """MODE/AUTO|PROG|MAN: manual when the words are MAN or PROG,MAN."""
    words = (ins.stmt.minor, *ins.args)
    vm.mode = "auto" if "AUTO" in words else "manual"
    vm.emit("setting", command="MODE", values=list(words))


def h_prcomp(vm: DmisVM, ins: Instruction) -> None:
    """PRCOMP/ON|OFF: report compensated surface points or ball centres."""
    vm.prcomp = ins.stmt.minor == "ON"


def h_snsdef(vm: DmisVM, ins: Instruction) -> None:
    """S(name)=SNSDEF/PROBE,...: record the sensor; its last number is the tip diameter."""
    values = [_num(g, vm, "a sensor number") for g in ins.args[1]]
    dia = values[-1]
    if not dia > 0:
        raise Fail("E0411", f"the tip diameter of S({ins.target.name}) must be positive, "
                            f"got {dia:g}.")
    vm.sensors[ins.target.name] = {"kind": ins.args[0], "numbers": values,
                                   "diameter": dia}


def h_snslct(vm: DmisVM, ins: Instruction) -> None:
    """SNSLCT/S(name): make the sensor the active tip of the machine."""
    name = ins.args[0]
    vm.tool = vm.machine.select_tool(name)
    sensor = vm.sensors.get(name)
    machine_dia = 2.0 * float(vm.tool.radius) / vm.k
    if sensor is not None and abs(sensor["diameter"] - machine_dia) > 1e-6 * max(
            1.0, machine_dia):
        vm.notes.append(f"S({name}) is declared with a tip of diameter "
                        f"{sensor['diameter']:g}, but the machine's tip measures "
                        f"{machine_dia:.6g} (program units); the machine's is used.")
    vm.emit("tool", name=name, radius=float(vm.tool.radius) / vm.k)


def h_snset(vm: DmisVM, ins: Instruction) -> None:
    """SNSET/APPRCH|SEARCH|RETRCT|DEPTH,d."""
    d = finite(_num(ins.args[0], vm, "the distance"), "the distance")
    minor = ins.stmt.minor
    if minor == "SEARCH":
        if not d > 0:
            raise Fail("E0411", f"the search distance must be positive, got {d:g}.")
        vm.search = d * vm.k
    elif d < 0:
        raise Fail("E0411", f"the {minor} distance must not be negative, got {d:g}.")
    elif minor == "APPRCH":
        vm.approach = d * vm.k
    vm.settings[f"SNSET/{minor}"] = d


# --- motion ----------------------------------------------------------------------------

def h_goto(vm: DmisVM, ins: Instruction) -> None:
    """GOTO/x,y,z in the current system."""
    x, y, z = _nums(ins.args, vm, "a coordinate")
    vm.move(vm.point_in(np.array([x, y, z])))


def h_goto_incr(vm: DmisVM, ins: Instruction) -> None:
    """GOTO/INCR,d,i,j,k: move d along i,j,k (current system)."""
    d, i, j, k = _nums(ins.args, vm, "a number")
    step = vm.vec_in(np.array([i, j, k]), "the direction of GOTO/INCR") * d * vm.k
    vm.move(np.asarray(vm.machine.position(), dtype=float) + step)


# --- features and measurement ------------------------------------------------------------

def h_feat(vm: DmisVM, ins: Instruction) -> None:
    """F(name)=FEAT/...: store the nominal."""
    spec = ins.args[0]
    ftype = ins.stmt.minor
    form = spec["form"]
    nums = [_num(g, vm, "a number of the feature") for g in spec["numbers"]]
    pos = np.array(vm.cart(form, *nums[0:3]))
    kw: dict = {"side": spec.get("side"), "pos": pos}
    rest = nums[3:]
    if ftype == "LINE" and spec["bounded"]:
        kw["end"] = np.array(vm.cart(form, *rest[0:3]))
        kw["pn"] = np.array(rest[3:6])
        kw["bounded"] = True
        if np.allclose(kw["end"], pos):
            raise Fail("E0411", f"the two ends of F({ins.target.name}) are the same point.")
    elif ftype == "SPHERE":
        kw["size"] = rest[-1]
        if len(rest) == 4:
            kw["vec"] = np.array(rest[0:3])
    else:
        kw["vec"] = np.array(rest[0:3])
        vm.vec_in(kw["vec"], f"the vector of F({ins.target.name})")
        rest = rest[3:]
        if ftype == "LINE":
            kw["pn"] = np.array(rest[0:3])
        elif ftype in ("CIRCLE", "CYLNDR", "CONE"):
            kw["size"] = rest[0]
            if ftype == "CYLNDR" and len(rest) > 1:
                kw["extra"] = (rest[1],)
        elif ftype == "ARC":
            kw["size"] = rest[0]
            kw["extra"] = (rest[1], rest[2])
    size = kw.get("size")
    if size is not None and not size > 0:
        raise Fail("E0411", f"the size of F({ins.target.name}) must be positive, got "
                            f"{size:g}.")
    if ftype == "CONE" and not 0 < vm.to_radians(size) < math.pi:
        raise Fail("E0411", f"the included angle of F({ins.target.name}) must lie between "
                            f"0 and 180 degrees, got {size:g}.")
    if kw.get("pn") is not None:
        vm.vec_in(kw["pn"], f"the plane normal of F({ins.target.name})")
    vm.nominals[ins.target.name] = Nominal(ftype, **kw)
    vm.emit("define", name=f"F({ins.target.name})", kind=ftype)


def h_meas(vm: DmisVM, ins: Instruction) -> None:
    """MEAS/type,F(name),n and RMEAS/type,F(name),n,FA(ref): open the measurement."""
    name, n_g, ref = ins.args
    nom = vm.nominal(name)
    if nom.type != ins.stmt.minor:
        raise Fail("E0409", f"{ins.stmt.major}/{ins.stmt.minor} measures F({name}), which "
                            f"is a {nom.type}.")
    n = whole(_num(n_g, vm, "the number of points"), "the number of points")
    vm.reserve(n, f"{ins.stmt.major}/{ins.stmt.minor} of F({name})")
    offset = np.zeros(3)
    if ref is not None:
        ref_act = vm.actual(ref)
        ref_nom = vm.nominal(ref)
        offset = location(ref_act.el) - vm.point_in(ref_nom.pos)
    vm.block = [ins.stmt.minor, name, n, [], offset, nom]


def h_ptmeas(vm: DmisVM, ins: Instruction) -> None:
    """PTMEAS/CART|POL,x,y,z,i,j,k: probe one point; i,j,k is the surface normal."""
    form = ins.stmt.minor
    a, b, c, i, j, k = _nums(ins.args, vm, "a number of PTMEAS")
    p = np.array(vm.cart(form, a, b, c))
    normal = vm.vec_in(np.array([i, j, k]), "the PTMEAS vector")
    block = vm.block
    if len(block[3]) >= block[2]:
        raise Fail("E0411", f"MEAS of F({block[1]}) declares {block[2]} points, and this "
                            "PTMEAS would be one more.")
    block[3].append(vm.probe(vm.point_in(p) + block[4], -normal))


def h_endmes(vm: DmisVM, ins: Instruction) -> None:
    """ENDMES: take manual points if needed, then fit FA(name) by the GEOALG in force."""
    ftype, name, n, hits, _, nom = vm.block
    vm.block = None
    if not hits and vm.mode == "manual":
        hits = vm.manual(n, name)
    if len(hits) != n:
        why = "" if vm.mode == "manual" else " (in MODE/AUTO every point needs a PTMEAS)"
        raise Fail("E0411", f"MEAS of F({name}) declares {n} point{'s' if n != 1 else ''}, "
                            f"but {len(hits)} {'was' if len(hits) == 1 else 'were'} "
                            f"measured{why}.")
    hs = vm.hits_from(hits)
    points = hs.points if vm.prcomp else hs.centres
    method = vm.method_of(ftype)
    geometry = vm.nominal_geometry(nom)
    el, fit, extra = fit_feature(ftype, points, hs.normals, geometry, method, vm.align.rot)
    vm.actuals[name] = Actual(ftype, el, side=nom.side, hits=hs, points=points, fit=fit,
                              method=None if ftype == "POINT" else method,
                              extra=extra, bounded=nom.bounded)
    vm.emit("define", name=f"FA({name})", kind=ftype)


# --- constructions and datums ----------------------------------------------------------

def h_const(vm: DmisVM, ins: Instruction) -> None:
    """CONST/type,F(name),BF|INTOF|PROJCT|MIDPT|MIDLI|MIDPL,FA(a),FA(b),..."""
    name, how, sources = ins.args
    ftype = ins.stmt.minor
    kinds = {k for k, _ in sources}
    like = vm.nominals.get(name)
    if how == "BF" and len(sources) == 1 and kinds == {"FA"}:
        src = vm.actual(sources[0][1])
        if src.points is not None:
            _refit(vm, name, ftype, sources[0][1], like)
            return
        if ftype in ("ARC", "CYLNDR", "SPHERE"):
            raise Fail("E0409", f"FA({sources[0][1]}) has no points of its own (it was "
                                f"constructed), so CONST/{ftype} has nothing to fit.")
    els = [vm.element_of(k, n) for k, n in sources]
    el = construct(ftype, how, els, vm.align.rot[:, 0])
    if like is not None and (v := vector_of(el)) is not None and like.vec is not None:
        ref = vm.vec_in(like.vec)
        if float(v @ ref) < 0:  # orient the construction like its nominal
            _flip(el)
    if kinds == {"F"}:
        vm.nominals[name] = vm.element_nominal(ftype, el, like)
        vm.emit("define", name=f"F({name})", kind=ftype)
        return
    vm.actuals[name] = Actual(ftype, el, side=getattr(like, "side", None),
                              fit=getattr(el, "fit", None))
    if name not in vm.nominals:
        # A construction from actuals gets the nominal of the same construction from the
        # nominals of its sources, when they all have one.
        if all(n in vm.nominals for _, n in sources):
            nel = construct(ftype, how, [vm.element_of("F", n) for _, n in sources],
                            vm.align.rot[:, 0])
            vm.nominals[name] = vm.element_nominal(ftype, nel)
    vm.emit("define", name=f"FA({name})", kind=ftype)


def _refit(vm: DmisVM, name: str, ftype: str, source: str, like: Nominal | None) -> None:
    """CONST/type,F(n),BF,FA(a) of one measured feature: its points fitted anew."""
    src = vm.actual(source)
    nominal = vm.nominal_geometry(like if like is not None else vm.nominal(source))
    method = vm.method_of(ftype)
    el, fit, extra = fit_feature(ftype, src.points, src.hits.normals, nominal, method,
                                 vm.align.rot)
    vm.actuals[name] = Actual(ftype, el, side=src.side, hits=src.hits, points=src.points,
                              fit=fit, method=None if ftype == "POINT" else method,
                              extra=extra, bounded=src.bounded)
    vm.emit("define", name=f"FA({name})", kind=ftype)


def _flip(el) -> None:
    for attr in ("normal", "direction", "axis"):
        if getattr(el, attr, None) is not None:
            setattr(el, attr, -getattr(el, attr))
            return


def h_datdef(vm: DmisVM, ins: Instruction) -> None:
    """DATDEF/FA(name)|F(name),DAT(x): name a datum."""
    kind, name, letter = ins.args
    if kind == "FA":
        vm.datums[letter] = ("FA", vm.actual(name))
    else:
        vm.nominal(name)
        vm.datums[letter] = ("F", name)
    vm.emit("datum", datum=letter, feature=f"{kind}({name})")


def _make_current(vm: DmisVM, ins: Instruction, align: Alignment,
                  lineage: tuple[str, ...]) -> None:
    vm.align = align
    vm.lineage = lineage
    if ins.target is not None:
        vm.csys_name = ins.target.name
        vm.saved[ins.target.name] = align
        vm.saved_lineage[ins.target.name] = lineage
    vm.emit("align", **align.to_dict())


def h_datset_mcs(vm: DmisVM, ins: Instruction) -> None:
    """D(name)=DATSET/MCS: the machine coordinate system."""
    _make_current(vm, ins, Alignment(), ())


def h_datset(vm: DmisVM, ins: Instruction) -> None:
    """D(name)=DATSET/DAT(a),ZDIR,ZORIG,DAT(b),XDIR,...: a system fixed by datums."""
    specs = [(vm.datum_element(letter), list(words)) for letter, words in ins.args[0]]
    labels = [letter for letter, _ in ins.args[0]]
    _make_current(vm, ins, datum_frame(vm.align, specs, labels),
                  tuple(letter for letter, _ in ins.args[0]))


def h_trans(vm: DmisVM, ins: Instruction) -> None:
    """D(name)=TRANS/XORIG,v|FA(f)|DAT(d),...: move the origin."""
    align = vm.align
    for axis, how, what in ins.args[0]:
        if how == "value":
            v = _num(what, vm, f"the {axis} origin")
            e = align.rot[:, "XYZ".index(axis)]
            to = align.origin + v * vm.k * e
        elif how == "DAT":
            to = location(vm.datum_element(what))
        else:
            to = location(vm.element_of(how, what))
        align = translate(align, axis, to)
    _make_current(vm, ins, align, vm.lineage)


def h_rotate(vm: DmisVM, ins: Instruction) -> None:
    """D(name)=ROTATE/XAXIS|YAXIS|ZAXIS,angle | ,FA(f),XDIR|YDIR|ZDIR."""
    axis = ins.stmt.minor[0]
    how, what, direction = ins.args
    align = vm.align
    if how == "value":
        angle = vm.to_radians(_num(what, vm, "the angle"))
    else:
        el = vm.datum_element(what) if how == "DAT" else vm.element_of(how, what)
        v = vector_of(el)
        if v is None:
            raise Fail("E0409", f"ROTATE needs a feature with a direction, and {how}({what})"
                                " has none.")
        i = "XYZ".index(axis)
        j, k = (i + 1) % 3, (i + 2) % 3
        d = align.dir_to_part(v)
        d[i] = 0.0
        if float(d @ d) < 1e-18:
            raise Fail("E0408", f"the direction of {how}({what}) is along the rotation "
                                "axis, so it sets no rotation.")
        if direction.startswith("-"):
            d = -d
        target = "XYZ".index(direction.lstrip("-")[0])
        if target == i:
            raise Fail("E0411", f"ROTATE/{axis}AXIS cannot turn the {direction} onto a "
                                "feature: that axis does not move.")
        # The angle that brings axis `target` (j or k) onto the feature's direction.
        ang = math.atan2(d[k], d[j])
        angle = ang if target == j else ang - math.pi / 2
    _make_current(vm, ins, rotate(align, axis, angle), vm.lineage)


def h_save(vm: DmisVM, ins: Instruction) -> None:
    """SAVE/DA(name): keep the current system."""
    name = ins.args[0]
    vm.saved[name] = vm.align
    vm.saved_lineage[name] = vm.lineage


def h_recall(vm: DmisVM, ins: Instruction) -> None:
    """RECALL/DA(name): make a saved system current."""
    name = ins.args[0]
    if name not in vm.saved:
        raise Fail("E0406", f"no coordinate system D({name}) has been made or saved so far "
                            "in this run.")
    vm.align = vm.saved[name]
    vm.lineage = vm.saved_lineage.get(name, ())
    vm.csys_name = name
    vm.emit("align", **vm.align.to_dict())


# --- tolerances and output -----------------------------------------------------------------

def h_tol(vm: DmisVM, ins: Instruction) -> None:
    """T(name)=TOL/...: store the tolerance, its numbers evaluated now."""
    spec = dict(ins.args[0])
    for key, value in list(spec.items()):
        if callable(value):
            spec[key] = finite(_num(value, vm, f"the tolerance's {key}"),
                               f"the tolerance's {key}")
    if "tol" in spec and spec["tol"] < 0:
        raise Fail("E0411", f"the tolerance of T({ins.target.name}) must not be negative, "
                            f"got {spec['tol']:g}.")
    if "lo" in spec and spec["lo"] > spec["hi"]:
        raise Fail("E0411", f"the lower limit of T({ins.target.name}) ({spec['lo']:g}) is "
                            f"above its upper limit ({spec['hi']:g}).")
    vm.tolerances[ins.target.name] = spec


def h_geoalg(vm: DmisVM, ins: Instruction) -> None:
    """GEOALG/type,LSTSQR|MINMAX|MAXINS|MINCIR|DEFALT."""
    vm.geoalg[ins.stmt.minor] = ins.args[0]


def h_output(vm: DmisVM, ins: Instruction) -> None:
    """OUTPUT/FA(a),TA(t),F(b),T(u),...: write records in the current system."""
    feats: list[tuple[str, str]] = []
    sizes: dict[str, tuple[float, float]] = {}  # diameter limits, for MMC and LMC
    for kind, name in ins.args[0]:
        if kind == "FA":
            values, text = vm.actual_record(name)
            vm.record_output(f"FA({name})", f"FEAT/{vm.actuals[name].type}", values, text)
            feats.append((kind, name))
        elif kind == "F":
            values, text = vm.nominal_record(name)
            vm.record_output(f"F({name})", f"FEAT/{vm.nominals[name].type}", values, text)
        elif kind == "TA":
            tol = vm.tolerances.get(name)
            if tol is None:
                raise Fail("E0406", f"T({name}) has no tolerance yet: no TOL/ has defined it "
                                    "so far in this run.")
            if tol["type"] == "POS" and feats:
                tol = {**tol, "size": sizes.get(feats[-1][1])}
            values, text = evaluate(vm, name, tol, feats)
            if tol["type"] == "DIAM" and feats:
                sizes[feats[-1][1]] = (values["nominal"] + tol["lo"],
                                       values["nominal"] + tol["hi"])
            vm.record_output(f"TA({name})", f"TOL/{tol['type']}", values, text)
        else:
            tol = vm.tolerances.get(name)
            if tol is None:
                raise Fail("E0406", f"T({name}) has no tolerance yet: no TOL/ has defined it "
                                    "so far in this run.")
            shown = {k: v for k, v in tol.items() if k != "type" and v is not None}
            word = "NOMINL," if tol["type"] == "DISTB" else ""
            vm.record_output(f"T({name})", f"TOL/{tol['type']}", shown,
                             f"T({name}) = TOL/{tol['type']},{word}" + _tol_text(shown))


def _tol_text(values: dict) -> str:
    parts = []
    for v in values.values():
        if isinstance(v, tuple | list):
            parts += [f"DAT({d})" for d in v]
        elif isinstance(v, str):
            parts.append(v)
        else:
            parts.append(format_value(v))
    return ",".join(parts)


def h_text(vm: DmisVM, ins: Instruction) -> None:
    """TEXT/OPER,'...' to the operator; TEXT/OUTFIL,'...' to the output."""
    text = text_of(ins.args[0](vm), "the text")
    if ins.stmt.minor == "OPER":
        vm.tell(text)
        vm.emit("display", text=text)
    else:
        vm.out(f"TEXT/OUTFIL,'{text}'")


def h_device(vm: DmisVM, ins: Instruction) -> None:
    """DID(name)=DEVICE/STOR,'file': a storage device, confined to the run's folder."""
    path = text_of(ins.args[0](vm), "the file name")
    vm.devices[ins.target.name] = {"path": vm.device_path(path), "open": False,
                                   "lines": [], "used": False}


def _device(vm: DmisVM, name: str) -> dict:
    dev = vm.devices.get(name)
    if dev is None:
        raise Fail("E0406", f"DID({name}) is not a device yet: no DEVICE/ has defined it so "
                            "far in this run.")
    return dev


def h_open(vm: DmisVM, ins: Instruction) -> None:
    """OPEN/DID(name),FDATA,DMIS,OUTPUT[,OVERWR|APPEND]: send the output there too."""
    name, append = ins.args
    dev = _device(vm, name)
    if dev["open"]:
        raise Fail("E0411", f"DID({name}) is already open.")
    if not append:
        dev["lines"] = []
    dev["open"] = dev["used"] = True
    head = [vm.settings.get(k) for k in ("DMISMN", "DMISMD", "FILNAM")]
    dev["lines"] += [h for h in head if h] + [vm.units_line()]


def h_close(vm: DmisVM, ins: Instruction) -> None:
    """CLOSE/DID(name)."""
    dev = _device(vm, ins.args[0])
    if not dev["open"]:
        raise Fail("E0411", f"DID({ins.args[0]}) is not open.")
    dev["lines"].append("ENDFIL")
    dev["open"] = False


def h_write(vm: DmisVM, ins: Instruction) -> None:
    """WRITE/DID(name),value,...: one line of the values."""
    name, getters = ins.args
    dev = _device(vm, name)
    if not dev["open"]:
        raise Fail("E0411", f"DID({name}) is not open; OPEN it before WRITE.")
    dev["lines"].append("".join(format_value(g(vm)) for g in getters))


# --- variables and control ---------------------------------------------------------------

def h_decl(vm: DmisVM, ins: Instruction) -> None:
    """DECL/[scope,]type,[length,]names: declare (and reset) variables."""
    vtype, names = ins.args
    init = "" if vtype == "CHAR" else (False if vtype == "BOOL" else 0.0)
    for name in names:
        vm.var_types[name] = vtype
        vm.vars[name] = init


def h_assign(vm: DmisVM, ins: Instruction) -> None:
    """name=ASSIGN/expression."""
    vm.set_var(ins.target.base, ins.args[0](vm))


def h_if(vm: DmisVM, ins: Instruction) -> int | None:
    """IF/(condition): fall through when true, else jump past the ELSE or to ENDIF."""
    if truth_of(ins.args[0](vm), "the condition of IF/"):
        return None
    return ins.jump


def h_jump(vm: DmisVM, ins: Instruction) -> int:
    """ELSE (skip to ENDIF)."""
    return ins.jump


def h_nop(vm: DmisVM, ins: Instruction) -> None:
    """ENDIF."""


def h_do(vm: DmisVM, ins: Instruction) -> int | None:
    """DO/i,start,end[,step]: the bounds are read once; i must be whole."""
    var, start_g, end_g, step_g = ins.args
    start = _num(start_g, vm, "the DO loop's start")
    last = _num(end_g, vm, "the DO loop's end")
    step = _num(step_g, vm, "the DO loop's step") if step_g is not None else 1.0
    for v, what in ((start, "start"), (last, "end"), (step, "step")):
        if not float(v).is_integer():
            raise Fail("E0410", f"the DO loop's {what} must be a whole number, got {v:g}.")
    if step == 0:
        raise Fail("E0410", "the DO loop's step must not be zero.")
    vm.set_var(var, start)
    if (step > 0 and start > last) or (step < 0 and start < last):
        return ins.jump
    main = ins.data and not vm.loops
    vm.loops.append([start, last, step, var, 0, main])
    if main:
        vm.row += 1
    return None


def h_enddo(vm: DmisVM, ins: Instruction) -> int | None:
    """ENDDO: the next value of the index, or leave the loop."""
    f = vm.loops[-1]
    value = next_iteration(vm, f)
    vm.set_var(f[3], f[0] + f[4] * f[2])
    return None if value is None else ins.jump


def h_jumpto(vm: DmisVM, ins: Instruction) -> int:
    """JUMPTO/(label)."""
    vm.end_frames(ins.data[1])
    vm.emit("jump", label=ins.data[0])
    return ins.jump


HANDLERS: dict[str, Callable[[DmisVM, Instruction], int | None]] = {
    name[2:]: fn for name, fn in globals().items() if name.startswith("h_") and callable(fn)
}
