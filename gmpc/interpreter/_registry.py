"""The command registry and the slot tables: what each statement means, as data.

The grammar knows no command. Each ``MAJOR/MINOR`` is described here: its
arguments, whether it takes a target, its role in blocks, the kind of element it
defines, a one-line description and its closest DMIS equivalent. The binder checks
statements against these entries, so a command is added (or a DMIS dialect given its
own table) without touching the parser.

The slot tables say what ``.SC1``, ``.SC2`` and ``.SC3`` mean for each kind of
element. They are reconstructed from the thesis's two programs (see
``docs/avail.md``) and kept here so that a correction is a one-line change.
"""

from __future__ import annotations

from dataclasses import dataclass, field

__all__ = [
    "ArgSpec",
    "Command",
    "COMMANDS",
    "lookup",
    "DERIVED_SLOTS",
    "FREE_SLOT_KINDS",
    "FREE_SLOTS",
    "POSITION_KINDS",
    "DIRECTION_KINDS",
    "TYPE_CODES",
    "KIND_OF_CODE",
    "AXES",
    "BUILTINS",
    "VALUE_AXIS_SLOT",
]


@dataclass(frozen=True, slots=True)
class ArgSpec:
    """One argument position.

    Attributes
    ----------
    name : str
        What the argument is, for messages ("diameter", "start angle").
    kind : str
        ``value`` (a number or a slot/component reference, optionally negated),
        ``element`` (the name of an element), ``keyword`` (one of `choices`), ``axes``
        (letters from X Y Z D R A), ``label``, ``newname`` (a name this statement
        creates, such as a buffer or an alignment), ``text`` (braces), ``tip`` (a
        number or a word), ``source`` (an element or a hit buffer).
    required : bool
        Whether the position may be left empty.
    default : object
        The value of an empty optional position.
    choices : tuple of str
        For ``keyword``.
    kinds : tuple of str
        For ``element``: the element kinds accepted (empty: any).
    """

    name: str
    kind: str
    required: bool = True
    default: object = None
    choices: tuple[str, ...] = ()
    kinds: tuple[str, ...] = ()


@dataclass(frozen=True, slots=True)
class Command:
    """One statement form.

    Attributes
    ----------
    major, minor : str
        The command words.
    args : tuple of ArgSpec
        The argument positions, in order.
    target : str
        ``none`` (no ``NAME =``), ``element`` (a bare name or ``NAME[]``: the statement
        defines an element), ``slot`` (``NAME.SLOT``: it assigns a number), ``label``
        (a bare name: the statement defines a label) or ``optional-element``.
    role : str or None
        Block role: ``open`` (starts a hit-collecting block closed by DONE/),
        ``auto`` (starts a block that measures by itself), ``hits`` (only inside an
        ``open`` block), ``close`` (DONE/), ``loop``, ``endloop``, ``jump``, ``end``.
    defines : str or None
        The kind of element the target becomes.
    summary : str
        What it does.
    dmis : str
        The closest DMIS statement.
    extra_values : int
        For commands with a variable tail of values (TEXT/REPORT): how many.
    name : str
        ``MAJOR/MINOR``.
    """

    major: str
    minor: str
    args: tuple[ArgSpec, ...] = ()
    target: str = "none"
    role: str | None = None
    defines: str | None = None
    summary: str = ""
    dmis: str = ""
    extra_values: int = 0
    name: str = field(init=False, repr=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "name", f"{self.major}/{self.minor}")


def _v(name: str, *, required: bool = True, default: object = None) -> ArgSpec:
    return ArgSpec(name, "value", required, default)


def _e(name: str, *kinds: str, required: bool = True) -> ArgSpec:
    return ArgSpec(name, "element", required, kinds=kinds)


def _k(name: str, *choices: str, required: bool = True, default: object = None) -> ArgSpec:
    return ArgSpec(name, "keyword", required, default, choices=choices)


def _t(name: str = "text") -> ArgSpec:
    return ArgSpec(name, "text")


def _n(name: str, *, required: bool = True) -> ArgSpec:
    return ArgSpec(name, "newname", required)


_LINEAR = ("LINE", "POINT", "CIRCLE")
_POINTLIKE = ("POINT", "CIRCLE")
_PLANE = ("PLANE",)

_TABLE: tuple[Command, ...] = (
    # setup and output
    Command("VERSION", "NUMBER", (_v("version"),),
            summary="Record the AVAIL language version the program was written for.",
            dmis="DMISMN/'name',05.2"),
    Command("UNITS", "ENGLISH", summary="Program lengths are inches from here on.",
            dmis="UNITS/INCH,ANGDEC"),
    Command("UNITS", "METRIC", summary="Program lengths are millimetres from here on.",
            dmis="UNITS/MM,ANGDEC"),
    Command("OUTPUT", "DEVICE", (_n("device"),),
            summary="Name the report device (recorded; the report goes to stdout or "
                    "--report).", dmis="DEVICE/STOR,..."),
    Command("OUTPUT", "USER_FORM", (_n("form"),),
            summary="Name the user form used by PRINT_OPTION/FORMAT; USER (recorded).",
            dmis="DISPLY/..."),
    Command("RESET", "OUTPUT", summary="Return the report to the default device.",
            dmis="DISPLY/OFF"),
    Command("QUALIFY", "RECALL", (_n("tip set"),),
            summary="Recall a set of qualified tips (recorded).", dmis="SNSDEF/..."),
    Command("QUALIFY", "OLD_TIP", (ArgSpec("tip", "tip"),),
            summary="Select a qualified tip on the machine.", dmis="SNSLCT/S(name)"),
    Command("SETUP", "PARAMETERS",
            (_v("move speed", required=False), _v("parameter 2", required=False),
             _v("touch speed", required=False), _v("approach distance", required=False),
             _v("search distance", required=False), _v("parameter 6", required=False),
             _v("parameter 7", required=False), _v("parameter 8", required=False)),
            summary="Machine parameters; the 4th is the approach and the 5th the search "
                    "distance (program units).",
            dmis="SNSET/APPRCH,d / SNSET/SEARCH,d"),
    # arithmetic
    Command("CALCULATION", "COPY", (_v("value"),), target="slot",
            summary="target = value", dmis="V=ASSIGN/value"),
    Command("CALCULATION", "ADD", (_v("first value"), _v("second value")), target="slot",
            summary="target = a + b", dmis="V=ASSIGN/a+b"),
    Command("CALCULATION", "SUB", (_v("first value"), _v("second value")), target="slot",
            summary="target = a - b", dmis="V=ASSIGN/a-b"),
    Command("CALCULATION", "MULTIPLY", (_v("first value"), _v("second value")), target="slot",
            summary="target = a * b", dmis="V=ASSIGN/a*b"),
    Command("CALCULATION", "DIVIDE", (_v("first value"), _v("second value")), target="slot",
            summary="target = a / b", dmis="V=ASSIGN/a/b"),
    Command("CALCULATION", "POWEROF", (_v("first value"), _v("second value")), target="slot",
            summary="target = a ** b", dmis="V=ASSIGN/a**b"),
    Command("FUNCTION", "SINE", (_v("angle (degrees)"),), target="slot",
            summary="target = sin(angle), angle in degrees", dmis="V=ASSIGN/SIN(a)"),
    Command("FUNCTION", "COSINE", (_v("angle (degrees)"),), target="slot",
            summary="target = cos(angle), angle in degrees", dmis="V=ASSIGN/COS(a)"),
    Command("FUNCTION", "TANGENT", (_v("angle (degrees)"),), target="slot",
            summary="target = tan(angle), angle in degrees", dmis="V=ASSIGN/TAN(a)"),
    Command("FUNCTION", "ARCTAN", (_v("y"), _v("x", required=False)), target="slot",
            summary="target = atan(y) or atan2(y, x), in degrees",
            dmis="V=ASSIGN/ATAN2(y,x)"),
    Command("FUNCTION", "SQRT", (_v("value"),), target="slot",
            summary="target = sqrt(value)", dmis="V=ASSIGN/SQRT(a)"),
    # text
    Command("TEXT", "DISPLAY", (_t(),), summary="Show text to the operator (stderr).",
            dmis="TEXT/OPER,'...'"),
    Command("TEXT", "PROMPT", (_t(),), target="slot",
            summary="Ask the operator for a number and store it in the target.",
            dmis="TEXT/QUERY,(V),...'"),
    Command("TEXT", "PRINTER", (_t(),), summary="Write text to the report.",
            dmis="TEXT/OUTFIL,'...'"),
    Command("TEXT", "REPORT", (_t(),), extra_values=6,
            summary="Show up to six values and a text to the operator.",
            dmis="TEXT/OPER,'...' with VALUE/"),
    # features and hits
    Command("GEOMETRIC", "PLANE", (), target="element", role="open", defines="PLANE",
            summary="A least-squares plane from the hits of its block.",
            dmis="F(n)=FEAT/PLANE + MEAS/PLANE"),
    Command("GEOMETRIC", "2D_LINE", (_e("projection plane", *_PLANE),), target="element",
            role="open", defines="LINE",
            summary="A least-squares line in the plane, from the hits projected onto it.",
            dmis="F(n)=FEAT/LINE + MEAS/LINE"),
    Command("GEOMETRIC", "POINT", (_k("compensation", "YES", "NO", required=False,
                                      default="YES"),),
            target="element", role="open", defines="POINT",
            summary="A point from one hit (YES: the compensated surface point; NO: the "
                    "ball centre).", dmis="F(n)=FEAT/POINT + MEAS/POINT"),
    Command("GEOMETRIC", "CIRCLE", (_e("projection plane", *_PLANE),), target="element",
            role="open", defines="CIRCLE",
            summary="A least-squares circle in the plane, from the hits projected onto it.",
            dmis="F(n)=FEAT/CIRCLE + MEAS/CIRCLE"),
    Command("MANUAL", "", (_v("hits"),), role="hits",
            summary="Take that many hits by hand (the operator, or the simulated one).",
            dmis="MODE/MAN + PTMEAS"),
    Command("MEASURE", "", (_v("x"), _v("y"), _v("z"), _v("i"), _v("j"), _v("k")),
            role="hits",
            summary="Probe the nominal point x,y,z travelling along i,j,k (current "
                    "alignment).", dmis="PTMEAS/CART,x,y,z,i,j,k"),
    Command("RECALL", "", (ArgSpec("element or buffer", "source"),
                           _v("first hit", required=False),
                           _v("hit count", required=False, default=1.0)),
            role="hits",
            summary="Use an element's point (or hits of a dumped buffer) as hits.",
            dmis="CONST/...,BF,FA(...)"),
    Command("DONE", "", role="close", summary="Close a feature block and evaluate it.",
            dmis="ENDMES"),
    # constructions
    Command("INTERSECT", "POINT", (_e("first", "LINE", "PLANE"), _e("second", "LINE",
                                                                      "PLANE")),
            target="element", defines="POINT",
            summary="The intersection of two lines (or of a line and a plane).",
            dmis="CONST/POINT,F(n),INTOF,FA(a),FA(b)"),
    Command("PROJECTION", "POINT", (_e("point", *_POINTLIKE), _e("onto", "PLANE", "LINE")),
            target="element", defines="POINT",
            summary="A point projected onto a plane or a line.",
            dmis="CONST/POINT,F(n),PROJPT,FA(p),FA(plane)"),
    # alignment and motion
    Command("ALIGNMENT", "PART",
            (_e("primary plane", *_PLANE), _e("secondary line", "LINE"),
             _e("origin", *_POINTLIKE), _k("origin axes", "XYZ", "XY", "XZ", "YZ", "X",
                                           "Y", "Z", required=False, default="XYZ")),
            summary="3-2-1 alignment: z from the plane, x from the line, origin from the "
                    "point.", dmis="D(n)=DATSET/FA(p),ZDIR,FA(l),XDIR,FA(o),..."),
    Command("ALIGNMENT", "SAVE", (_n("name"), _n("tag", required=False)),
            summary="Save the current alignment under a name.", dmis="SAVE/D(n)"),
    Command("ALIGNMENT", "RECALL", (ArgSpec("name", "alignment"),),
            summary="Make a saved alignment current (gmpc extension).",
            dmis="RECALL/D(n)"),
    Command("MOVE", "TO", (_v("x"), _v("y"), _v("z")),
            summary="Move the probe to x,y,z (current alignment).", dmis="GOTO/x,y,z"),
    Command("MOVE", "BY", (_v("dx"), _v("dy"), _v("dz")),
            summary="Move the probe by dx,dy,dz along the alignment's axes.",
            dmis="GOTO/INCR,..."),
    # evaluations
    Command("DISTANCE", "2D", (_e("from", *_LINEAR), _e("to", *_LINEAR),
                               _e("projection plane", *_PLANE, required=False)),
            target="element", defines="DISTANCE",
            summary="Distance between points and lines projected onto the plane "
                    "(default: the alignment's XY plane).", dmis="T(n)=TOL/DISTB + OUTPUT"),
    Command("ANGLE", "BETWEEN", (_e("first", "LINE", "PLANE"), _e("second", "LINE",
                                                                    "PLANE")),
            target="element", defines="ANGLE",
            summary="Angle between directed lines (0-180 degrees), or lines and planes.",
            dmis="T(n)=TOL/ANGLB + OUTPUT"),
    # automatic measurement
    Command("AUTO", "CIR",
            (_e("plane", *_PLANE), _k("side", "IC", "OC"), _v("hits"), _v("x"), _v("y"),
             _v("z"), _v("diameter"), _v("start angle"), _v("end angle")),
            target="element", role="auto", defines="CIRCLE",
            summary="Measure a circle: hits spread from the start to the end angle "
                    "inclusive.", dmis="F(n)=FEAT/CIRCLE + MEAS/CIRCLE with PTMEAS"),
    Command("BUFFER", "DUMP", (_n("buffer", required=False),), target="optional-element",
            defines="BUFFER",
            summary="Keep the hits of the last measured feature under a name.",
            dmis="(none)"),
    # form (gmpc extension)
    Command("FORM", "STRAIGHTNESS", (_e("line", "LINE"),
                                     _k("criterion", "MINZONE", "LSQ", required=False,
                                        default="MINZONE")),
            target="element", defines="FORM",
            summary="Straightness of a 2D line's hits (gmpc extension).",
            dmis="T(n)=TOL/STRGHT"),
    Command("FORM", "FLATNESS", (_e("plane", "PLANE"),
                                 _k("criterion", "MINZONE", "LSQ", required=False,
                                    default="MINZONE")),
            target="element", defines="FORM",
            summary="Flatness of a plane's hits (gmpc extension).", dmis="T(n)=TOL/FLAT"),
    Command("FORM", "ROUNDNESS", (_e("circle", "CIRCLE"),
                                  _k("criterion", "MINZONE", "LSQ", required=False,
                                     default="MINZONE")),
            target="element", defines="FORM",
            summary="Roundness of a circle's hits (gmpc extension).",
            dmis="T(n)=TOL/CIRLTY"),
    # printing
    Command("PRINT_OPTION", "AXES", (ArgSpec("axes", "axes", required=False),),
            summary="Choose what printed elements show: X Y Z D R A; empty stops "
                    "printing.", dmis="DISPLY/... + OUTPUT"),
    Command("PRINT_OPTION", "FORMAT", (_k("format", "NONE", "USER", "MEASURED"),),
            summary="Choose the layout of printed elements.", dmis="DISPLY/..."),
    # control flow
    Command("LOOP", "TIMES", (_v("last"), _v("start", required=False, default=1.0),
                              _v("step", required=False, default=1.0)),
            role="loop",
            summary="Repeat to ENDOF/LOOP with LOOP.SC1 running from start to last.",
            dmis="DO/i,start,last,step"),
    Command("ENDOF", "LOOP", role="endloop", summary="End of a LOOP/TIMES body.",
            dmis="ENDDO"),
    *(Command("IFTEST", rel, (_v("first value"), _v("second value"),
                              ArgSpec("label", "label")), role="jump",
              summary=f"Jump to the label if a {op} b.",
              dmis=f"IF/(a.{rel}.b) JUMPTO/(label)")
      for rel, op in (("EQ", "=="), ("NE", "!="), ("GT", ">"), ("LT", "<"),
                      ("GE", ">="), ("LE", "<="))),
    Command("LABEL", "", target="label", summary="A jump target.", dmis="(label)"),
    Command("GOTO", "LABEL", (ArgSpec("label", "label"),), role="jump",
            summary="Jump to the label.", dmis="JUMPTO/(label)"),
    # other
    Command("PAUSE", "", summary="Tell the operator the program pauses (it continues "
                                 "on the simulated machine).", dmis="PAUSE"),
    Command("REMARK", "", (_t(),), summary="A comment kept in the program's listing.",
            dmis="$$ comment"),
    Command("ENDOF", "PROGRAM", role="end", summary="Stop the program.", dmis="ENDFIL"),
)

COMMANDS: dict[tuple[str, str], Command] = {(c.major, c.minor): c for c in _TABLE}


def lookup(major: str, minor: str) -> Command | None:
    """The command for ``MAJOR/MINOR``, or None."""
    return COMMANDS.get((major, minor))


# Slots with a fixed meaning per element kind (machine-derived values). The value
# axes of PRINT_OPTION/AXES follow the same numbering: R is SC1, D is SC2, A is SC3.
DERIVED_SLOTS: dict[str, dict[str, str]] = {
    "CIRCLE": {"SC1": "radius", "SC2": "diameter"},
    "DISTANCE": {"SC2": "distance"},
    "ANGLE": {"SC3": "angle in degrees"},
    "FORM": {"SC2": "form error (zone width)"},
    "PROBE": {"SC1": "tip radius", "SC2": "tip diameter"},
    "LOOP": {"SC1": "counter of the innermost loop", "SC2": "its last value"},
}
VALUE_AXIS_SLOT = {"R": "SC1", "D": "SC2", "A": "SC3"}

# Kinds whose other slots SC1..SC9 hold whatever the program stores there.
FREE_SLOT_KINDS = frozenset({"VARIABLE", "POINT", "LINE", "PLANE"})
FREE_SLOTS = frozenset(f"SC{i}" for i in range(1, 10))

# Which kinds have X Y Z and I J K components.
POSITION_KINDS = frozenset({"POINT", "LINE", "PLANE", "CIRCLE", "DISTANCE"})
DIRECTION_KINDS = frozenset({"POINT", "LINE", "PLANE", "CIRCLE"})

# The .TYP codes.
TYPE_CODES: dict[str, int] = {
    "VARIABLE": 0, "POINT": 1, "LINE": 2, "PLANE": 3, "CIRCLE": 4, "DISTANCE": 5,
    "ANGLE": 6, "FORM": 7, "BUFFER": 8,
}
KIND_OF_CODE = {v: k for k, v in TYPE_CODES.items()}

AXES = "XYZDRA"

# Built-in names and the kind each behaves as. They are read-only, and the geometric
# ones are defined in the alignment current when they are read.
BUILTINS: dict[str, str] = {
    "ORIGIN": "POINT", "XAXIS": "LINE", "YAXIS": "LINE", "ZAXIS": "LINE",
    "PROBE": "PROBE", "LOOP": "LOOP",
}
