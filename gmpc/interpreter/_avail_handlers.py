"""The AVAIL dialect's handlers: one function per command, and the table of them.

Each handler takes ``(vm, instruction)`` and returns the next pc, or None for the next
instruction. The binder has checked every argument's form; the handlers check values.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from ._avail_vm import AvailVM, fmt
from ._elements import (
    Alignment,
    Angle,
    Buffer,
    Circle,
    Distance,
    Element,
    Form,
    HitSet,
    Plane,
    Point,
    angle_between_elements,
    distance_2d,
    fit_circle_in_plane,
    fit_line_in_plane,
    fit_plane_element,
    fit_plane_points,
    intersect,
    plane_basis,
    position_of,
    project,
)
from ._vm import Fail, Instruction, divide, finite, next_iteration, power, whole

__all__ = ["HANDLERS", "h_end_auto", "h_halt"]

# --------------------------------------------------------------------------
# Each takes (vm, instruction) and returns the next pc, or None for the next one.

def h_nop(vm: AvailVM, ins: Instruction) -> None:
    """Record a setting that has no effect on the simulated run."""
    vals = [a(vm) if callable(a) else a for a in ins.args]
    vm.settings[ins.stmt.command] = vals
    vm.emit("setting", command=ins.stmt.command, values=vals)


def h_units(vm: AvailVM, ins: Instruction) -> None:
    """UNITS/ENGLISH and UNITS/METRIC."""
    vm.set_units("inch" if ins.stmt.minor == "ENGLISH" else "mm")


def h_old_tip(vm: AvailVM, ins: Instruction) -> None:
    """QUALIFY/OLD_TIP; tip."""
    tip = ins.args[0]
    name = f"{tip(vm):g}" if callable(tip) else str(tip)
    vm.tool = vm.machine.select_tool(name)
    vm.emit("tool", name=name, radius=float(vm.tool.radius) / vm.k)


def h_setup(vm: AvailVM, ins: Instruction) -> None:
    """SETUP/PARAMETERS: the 4th value is the approach, the 5th the search distance."""
    vals = [a(vm) if a is not None else None for a in ins.args]
    for i, v in enumerate(vals):
        if v is not None:
            finite(v, f"parameter {i + 1}")
    if len(vals) > 3 and vals[3] is not None:
        if vals[3] < 0:
            raise Fail("E0411", f"the approach distance must not be negative, got "
                                f"{vals[3]:g}.")
        vm.approach = vals[3] * vm.k
    if len(vals) > 4 and vals[4] is not None:
        if vals[4] <= 0:
            raise Fail("E0411", f"the search distance must be positive, got {vals[4]:g}.")
        vm.search = vals[4] * vm.k
    vm.settings["SETUP/PARAMETERS"] = vals
    vm.emit("setting", command="SETUP/PARAMETERS", values=vals)


def _calc(op: Callable[[float, float], float]):
    def handler(vm: AvailVM, ins: Instruction) -> None:
        a, b = ins.args
        vm.assign(ins.target, finite(op(a(vm), b(vm)), "the result"))
    return handler


def h_copy(vm: AvailVM, ins: Instruction) -> None:
    """CALCULATION/COPY."""
    vm.assign(ins.target, ins.args[0](vm))


def _func(fn: Callable[[float], float], name: str, *, degrees: bool = True):
    def handler(vm: AvailVM, ins: Instruction) -> None:
        x = ins.args[0](vm)
        if degrees:
            x = math.radians(x)
        vm.assign(ins.target, finite(fn(x), f"{name}({ins.args[0](vm):g})"))
    return handler


def h_sqrt(vm: AvailVM, ins: Instruction) -> None:
    """FUNCTION/SQRT."""
    x = ins.args[0](vm)
    if x < 0:
        raise Fail("E0402", f"the square root of {x:g} is not a real number.")
    vm.assign(ins.target, math.sqrt(x))


def h_arctan(vm: AvailVM, ins: Instruction) -> None:
    """FUNCTION/ARCTAN; y[,x], in degrees."""
    y = ins.args[0](vm)
    xg = ins.args[1]
    value = math.atan(y) if xg is None else math.atan2(y, xg(vm))
    vm.assign(ins.target, math.degrees(value))


def h_display(vm: AvailVM, ins: Instruction) -> None:
    """TEXT/DISPLAY."""
    vm.tell(ins.args[0])
    vm.emit("display", text=ins.args[0])


def h_printer(vm: AvailVM, ins: Instruction) -> None:
    """TEXT/PRINTER."""
    vm.print_line(ins.args[0])


def h_report(vm: AvailVM, ins: Instruction) -> None:
    """TEXT/REPORT; values..., text: shown to the operator."""
    values, text = ins.args
    shown = [fmt(g(vm)) for g in values if g is not None]
    msg = "  ".join(shown)
    if text:
        msg = f"{msg}\n{text}" if msg else text
    vm.tell(msg)
    vm.emit("report", values=shown, text=text)


def h_prompt(vm: AvailVM, ins: Instruction) -> None:
    """TEXT/PROMPT: an answer from the script, or from the operator."""
    target = ins.target
    key = f"{vm.name_of(target)}.{target.field}"
    text = ins.args[0]
    if key in vm.answers:
        value, source = vm.answers[key], "scripted"
        vm.used_answers.add(key)
    elif vm.ask is not None:
        value, source = float(vm.ask(key, text)), "interactive"
    else:
        raise Fail("E0404", f"the prompt for {key} has no answer; give one (gmpc run "
                            f"--answer {key}=VALUE, or [answers] in the part file).")
    finite(value, f"the answer for {key}")
    vm.emit("prompt", name=key, answer=value, source=source, text=text)
    if source == "scripted":
        vm.tell(f"{text}\n> {key} = {value:g}")
    vm.assign(target, value)


def h_pause(vm: AvailVM, ins: Instruction) -> None:
    """PAUSE/: the simulated machine does not wait."""
    vm.tell("PAUSE (the program continues)")
    vm.emit("pause")


# --- feature blocks -------------------------------------------------------------------

def h_begin(vm: AvailVM, ins: Instruction) -> None:
    """GEOMETRIC/...: open a hit-collecting block."""
    kind = ins.data
    plane = None
    option = None
    if kind in ("LINE", "CIRCLE"):
        plane = vm.feature(ins.args[0], ("PLANE",), "projection plane")
    elif kind == "POINT":
        option = ins.args[0]
    vm.block = [kind, vm.name_of(ins.target), plane, option, [], ins.target.base]


def h_manual(vm: AvailVM, ins: Instruction) -> None:
    """MANUAL/; n."""
    n = whole(ins.args[0](vm), "the number of manual hits")
    vm.block[4].extend(vm.manual(n, vm.block[5]))


def h_measure(vm: AvailVM, ins: Instruction) -> None:
    """MEASURE/; x,y,z,i,j,k."""
    x, y, z, i, j, k = (g(vm) for g in ins.args)
    d = np.array([i, j, k])
    norm = math.sqrt(float(d @ d))
    if not norm > 0 or not math.isfinite(norm):
        raise Fail("E0411", f"the approach vector must be non-zero and finite, got "
                            f"({i:g}, {j:g}, {k:g}).")
    for v, what in ((x, "x"), (y, "y"), (z, "z")):
        finite(v, what)
    nominal = vm.to_machine(x, y, z)
    vm.block[4].append(vm.probe(nominal, vm.align.dir_to_machine(d / norm)))


def h_recall(vm: AvailVM, ins: Instruction) -> None:
    """RECALL/; element, or RECALL/; buffer[,first[,count]]."""
    ref, first_g, count_g = ins.args
    el = vm.element(ref)
    hits = vm.block[4]
    if isinstance(el, Buffer):
        n = len(el.hits)
        if first_g is None:
            first, count = 1, n
        else:
            first = whole(first_g(vm), "the first hit")
            count = whole(count_g(vm), "the hit count") if count_g is not None else 1
        if first + count - 1 > n:
            raise Fail("E0411", f"{vm.name_of(ref)} holds {n} hits, so hits {first} to "
                                f"{first + count - 1} do not exist.")
        for i in range(first - 1, first - 1 + count):
            hits.append((el.hits.points[i], el.hits.centres[i], el.hits.normals[i]))
        return
    if first_g is not None:
        raise Fail("E0411", f"hit numbers apply to buffers, but {vm.name_of(ref)} is a "
                            f"{el.kind}.")
    if isinstance(el, Point | Circle):
        p = position_of(el)
        d = el.dir if isinstance(el, Point) and el.dir is not None else np.zeros(3)
        hits.append((p, p, d))
        return
    raise Fail("E0409", f"RECALL/ takes points, circles and buffers, but "
                        f"{vm.name_of(ref)} is a {el.kind}.", ref.span)


def _need(hits: HitSet, n: int, what: str) -> None:
    if len(hits) < n:
        raise Fail("E0411", f"{what} needs at least {n} hits, got {len(hits)}.")


def h_end(vm: AvailVM, ins: Instruction) -> None:
    """DONE/ of a GEOMETRIC block: evaluate the feature."""
    kind, name, plane, option, collected, _ = vm.block
    vm.block = None
    hits = vm.hits_from(collected)
    x_hint = vm.align.rot[:, 0]
    if kind == "POINT":
        if len(hits) != 1:
            raise Fail("E0411", f"a POINT takes exactly one hit, got {len(hits)}.")
        pts = hits.points if option == "YES" else hits.centres
        n = hits.normals[0]
        el: Element = Point(pts[0].copy(), n.copy() if float(n @ n) > 0 else None)
    elif kind == "PLANE":
        _need(hits, 3, "a PLANE")
        el = fit_plane_element(hits)
    elif kind == "LINE":
        _need(hits, 2, "a 2D_LINE")
        el, _ = fit_line_in_plane(hits, plane, x_hint)
    else:
        _need(hits, 3, "a CIRCLE")
        el, _ = fit_circle_in_plane(hits, plane, x_hint)
    vm.last_hits = hits
    vm.define(ins.target, el)


def h_auto_cir(vm: AvailVM, ins: Instruction) -> None:
    """AUTO/CIR: hits from the start to the end angle inclusive."""
    plane_ref, side, n_g, x_g, y_g, z_g, d_g, a0_g, a1_g = ins.args
    plane = vm.feature(plane_ref, ("PLANE",), "plane")
    n = whole(n_g(vm), "the number of hits")
    vm.reserve(n, "AUTO/CIR")
    dia = d_g(vm)
    if not dia > 0:
        raise Fail("E0411", f"the diameter must be positive, got {dia:g}.")
    a0, a1 = finite(a0_g(vm), "the start angle"), finite(a1_g(vm), "the end angle")
    centre = vm.to_machine(finite(x_g(vm), "x"), finite(y_g(vm), "y"),
                           finite(z_g(vm), "z"))
    u, v = plane_basis(plane.normal, vm.align.rot[:, 0])
    r = 0.5 * dia * vm.k
    sign = 1.0 if side == "IC" else -1.0
    step = (a1 - a0) / (n - 1) if n > 1 else 0.0
    collected = []
    for i in range(n):
        t = math.radians(a0 + i * step)
        radial = math.cos(t) * u + math.sin(t) * v
        collected.append(vm.probe(centre + r * radial, sign * radial))
    vm.block = ["AUTO", vm.name_of(ins.target), plane, side, collected, ins.target.base]


def h_end_auto(vm: AvailVM, ins: Instruction) -> None:
    """DONE/ of AUTO/CIR: fit the circle in the plane."""
    _, name, plane, _, collected, _ = vm.block
    vm.block = None
    hits = vm.hits_from(collected)
    _need(hits, 3, "an AUTO/CIR circle")
    el, _ = fit_circle_in_plane(hits, plane, vm.align.rot[:, 0])
    vm.last_hits = hits
    vm.define(ins.target, el)


def h_buffer_dump(vm: AvailVM, ins: Instruction) -> None:
    """BUFFER/DUMP: keep the last feature's hits."""
    if vm.last_hits is None:
        raise Fail("E0411", "there are no hits to keep: no feature has been measured yet.")
    if ins.target is not None:
        vm.define(ins.target, Buffer(vm.last_hits))
    else:
        vm.define_name(ins.args[0], Buffer(vm.last_hits))


# --- constructions and evaluations ------------------------------------------------------

def h_intersect(vm: AvailVM, ins: Instruction) -> None:
    """INTERSECT/POINT; a,b."""
    a = vm.feature(ins.args[0], ("LINE", "PLANE"), "first feature")
    b = vm.feature(ins.args[1], ("LINE", "PLANE"), "second feature")
    vm.define(ins.target, Point(intersect(a, b), None))


def h_projection(vm: AvailVM, ins: Instruction) -> None:
    """PROJECTION/POINT; point,plane|line."""
    p = vm.feature(ins.args[0], ("POINT", "CIRCLE"), "point")
    onto = vm.feature(ins.args[1], ("PLANE", "LINE"), "plane or line")
    vm.define(ins.target, Point(project(p, onto), None))


def h_distance(vm: AvailVM, ins: Instruction) -> None:
    """DISTANCE/2D; a,b[,plane]."""
    kinds = ("POINT", "CIRCLE", "LINE")
    a = vm.feature(ins.args[0], kinds, "first feature")
    b = vm.feature(ins.args[1], kinds, "second feature")
    if ins.args[2] is not None:
        normal = vm.feature(ins.args[2], ("PLANE",), "projection plane").normal
    else:
        normal = vm.align.rot[:, 2]
    value, vector = distance_2d(a, b, normal)
    vm.define(ins.target, Distance(value, vector))


def h_angle(vm: AvailVM, ins: Instruction) -> None:
    """ANGLE/BETWEEN; a,b."""
    a = vm.feature(ins.args[0], ("LINE", "PLANE"), "first feature")
    b = vm.feature(ins.args[1], ("LINE", "PLANE"), "second feature")
    vm.define(ins.target, Angle(angle_between_elements(a, b)))


def h_form(vm: AvailVM, ins: Instruction) -> None:
    """FORM/STRAIGHTNESS, FLATNESS, ROUNDNESS."""
    kind = ins.data
    ref, criterion = ins.args
    el = vm.feature(ref, (kind,), "feature")
    hits = getattr(el, "hits", None)
    name = vm.name_of(ref)
    if hits is None:
        raise Fail("E0409", f"{name} was not measured (it has no hits), so it has no form.",
                   ref.span)
    method = "minimum_zone" if criterion == "MINZONE" else "least_squares"
    if kind == "LINE":
        if el.plane is None:
            raise Fail("E0409", f"{name} is not a 2D_LINE, so its straightness is not "
                                "defined.", ref.span)
        _need(hits, 2, "straightness")
        _, fit = fit_line_in_plane(hits, Plane(el.point, el.plane), el.direction,
                                   method=method)
    elif kind == "PLANE":
        _need(hits, 3, "flatness")
        fit = fit_plane_points(hits.points, method=method)
    else:
        _need(hits, 3, "roundness")
        _, fit = fit_circle_in_plane(hits, Plane(el.center, el.normal),
                                     vm.align.rot[:, 0], method=method)
    vm.define(ins.target, Form(float(fit.form_error), method, name, fit))


# --- alignment and motion ----------------------------------------------------------------

def h_align_part(vm: AvailVM, ins: Instruction) -> None:
    """ALIGNMENT/PART; plane,line,point[,axes]: a 3-2-1 alignment.

    Built by ``gmpc.gdt.frame_from_datums`` from the fitted features as datums: the
    plane's normal sets z, the line's direction made square to it sets x, and the point
    sets the origin along the axes named (the others keep the previous alignment's).
    """
    from ..errors import DegenerateGeometryError
    from ..gdt import Datum, frame_from_datums

    refs = ins.args[:3]
    plane = vm.feature(refs[0], ("PLANE",), "primary plane")
    line = vm.feature(refs[1], ("LINE",), "secondary line")
    datum = vm.feature(refs[2], ("POINT", "CIRCLE"), "origin")
    names = [vm.name_of(r) for r in refs]
    datums = [Datum.from_geometry("plane", plane.point, plane.normal, label=names[0]),
              Datum.from_geometry("line", line.point, line.direction, label=names[1]),
              Datum.from_geometry("point", position_of(datum), label=names[2])]
    try:
        frame = frame_from_datums(datums, directions=["z", "x", None],
                                  origins=["", "", ins.args[3].lower()],
                                  start=(vm.align.origin, vm.align.rot.T))
    except DegenerateGeometryError:
        raise Fail("E0408", "the secondary line is perpendicular to the primary plane, so "
                            "it cannot give the x axis.") from None
    vm.align = Alignment(frame.rotation.T, frame.origin)
    vm.emit("align", **vm.align.to_dict())


def h_align_save(vm: AvailVM, ins: Instruction) -> None:
    """ALIGNMENT/SAVE; name[,tag]."""
    vm.saved[ins.args[0]] = vm.align
    vm.emit("align_save", name=ins.args[0], tag=ins.args[1])


def h_align_recall(vm: AvailVM, ins: Instruction) -> None:
    """ALIGNMENT/RECALL; name."""
    name = ins.args[0]
    if name not in vm.saved:
        raise Fail("E0406", f"no alignment has been saved as {name} so far in this run.")
    vm.align = vm.saved[name]
    vm.emit("align", **vm.align.to_dict())


def h_move_to(vm: AvailVM, ins: Instruction) -> None:
    """MOVE/TO; x,y,z in the current alignment."""
    x, y, z = (finite(g(vm), w) for g, w in zip(ins.args, "xyz", strict=True))
    vm.move(vm.to_machine(x, y, z))


def h_move_by(vm: AvailVM, ins: Instruction) -> None:
    """MOVE/BY; dx,dy,dz along the alignment's axes."""
    d = np.array([finite(g(vm), w) for g, w in zip(ins.args, ("dx", "dy", "dz"),
                                                     strict=True)])
    vm.move(np.asarray(vm.machine.position(), dtype=float)
            + vm.align.dir_to_machine(d * vm.k))


# --- printing and control -----------------------------------------------------------------

def h_axes(vm: AvailVM, ins: Instruction) -> None:
    """PRINT_OPTION/AXES."""
    vm.axes = ins.args[0]


def h_format(vm: AvailVM, ins: Instruction) -> None:
    """PRINT_OPTION/FORMAT."""
    vm.format = ins.args[0]


def h_loop(vm: AvailVM, ins: Instruction) -> int | None:
    """LOOP/TIMES; last,start,step: counter from start to last (bounds read once)."""
    last = finite(ins.args[0](vm), "the loop's last value")
    start = finite(ins.args[1](vm), "the loop's start")
    step = finite(ins.args[2](vm), "the loop's step")
    if step == 0:
        raise Fail("E0410", "the loop's step must not be zero.")
    if (step > 0 and start > last) or (step < 0 and start < last):
        return ins.jump
    main = ins.data and not vm.loops
    # frame: start, last, step, body pc, iteration, is the --table main loop
    vm.loops.append([start, last, step, 0, 0, main])
    if main:
        vm.row += 1
    return None


def h_endloop(vm: AvailVM, ins: Instruction) -> int | None:
    """ENDOF/LOOP."""
    return None if next_iteration(vm, vm.loops[-1]) is None else ins.jump


_RELATIONS = {
    "EQ": lambda a, b: a == b, "NE": lambda a, b: a != b, "GT": lambda a, b: a > b,
    "LT": lambda a, b: a < b, "GE": lambda a, b: a >= b, "LE": lambda a, b: a <= b,
}


def _jump(vm: AvailVM, ins: Instruction) -> int:
    vm.end_frames(ins.data[1])
    vm.emit("jump", label=ins.data[0])
    return ins.jump


def h_iftest(vm: AvailVM, ins: Instruction) -> int | None:
    """IFTEST/rel; a,b,label."""
    rel = _RELATIONS[ins.stmt.minor]
    if rel(ins.args[0](vm), ins.args[1](vm)):
        return _jump(vm, ins)
    return None


def h_goto(vm: AvailVM, ins: Instruction) -> int:
    """GOTO/LABEL; label."""
    return _jump(vm, ins)


def h_halt(vm: AvailVM, ins: Instruction) -> int:
    """ENDOF/PROGRAM."""
    return vm.halt()


HANDLERS: dict[tuple[str, str], Callable[[AvailVM, Instruction], int | None]] = {
    ("VERSION", "NUMBER"): h_nop,
    ("UNITS", "ENGLISH"): h_units,
    ("UNITS", "METRIC"): h_units,
    ("OUTPUT", "DEVICE"): h_nop,
    ("OUTPUT", "USER_FORM"): h_nop,
    ("RESET", "OUTPUT"): h_nop,
    ("QUALIFY", "RECALL"): h_nop,
    ("QUALIFY", "OLD_TIP"): h_old_tip,
    ("SETUP", "PARAMETERS"): h_setup,
    ("CALCULATION", "COPY"): h_copy,
    ("CALCULATION", "ADD"): _calc(lambda a, b: a + b),
    ("CALCULATION", "SUB"): _calc(lambda a, b: a - b),
    ("CALCULATION", "MULTIPLY"): _calc(lambda a, b: a * b),
    ("CALCULATION", "DIVIDE"): _calc(divide),
    ("CALCULATION", "POWEROF"): _calc(power),
    ("FUNCTION", "SINE"): _func(math.sin, "SINE"),
    ("FUNCTION", "COSINE"): _func(math.cos, "COSINE"),
    ("FUNCTION", "TANGENT"): _func(math.tan, "TANGENT"),
    ("FUNCTION", "ARCTAN"): h_arctan,
    ("FUNCTION", "SQRT"): h_sqrt,
    ("TEXT", "DISPLAY"): h_display,
    ("TEXT", "PROMPT"): h_prompt,
    ("TEXT", "PRINTER"): h_printer,
    ("TEXT", "REPORT"): h_report,
    ("GEOMETRIC", "PLANE"): h_begin,
    ("GEOMETRIC", "2D_LINE"): h_begin,
    ("GEOMETRIC", "POINT"): h_begin,
    ("GEOMETRIC", "CIRCLE"): h_begin,
    ("MANUAL", ""): h_manual,
    ("MEASURE", ""): h_measure,
    ("RECALL", ""): h_recall,
    ("DONE", ""): h_end,
    ("INTERSECT", "POINT"): h_intersect,
    ("PROJECTION", "POINT"): h_projection,
    ("ALIGNMENT", "PART"): h_align_part,
    ("ALIGNMENT", "SAVE"): h_align_save,
    ("ALIGNMENT", "RECALL"): h_align_recall,
    ("MOVE", "TO"): h_move_to,
    ("MOVE", "BY"): h_move_by,
    ("DISTANCE", "2D"): h_distance,
    ("ANGLE", "BETWEEN"): h_angle,
    ("AUTO", "CIR"): h_auto_cir,
    ("BUFFER", "DUMP"): h_buffer_dump,
    ("FORM", "STRAIGHTNESS"): h_form,
    ("FORM", "FLATNESS"): h_form,
    ("FORM", "ROUNDNESS"): h_form,
    ("PRINT_OPTION", "AXES"): h_axes,
    ("PRINT_OPTION", "FORMAT"): h_format,
    ("LOOP", "TIMES"): h_loop,
    ("ENDOF", "LOOP"): h_endloop,
    **{("IFTEST", rel): h_iftest for rel in _RELATIONS},
    ("GOTO", "LABEL"): h_goto,
    ("PAUSE", ""): h_pause,
    ("ENDOF", "PROGRAM"): h_halt,
}
