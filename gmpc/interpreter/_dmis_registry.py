"""The DMIS subset as data: each statement form, its shape, its handler, its meaning.

A *shape* reads a statement's arguments with the binder's reader
(:class:`~._dmis_binder.Reader`), reports what is wrong where, records the labels and
variables it defines, and returns the handler's prepared arguments. ``docs/dmis.md`` is
written from the summaries and deviations here, statement by statement.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from . import _dmis_shapes as sh
from ._dmis import LABEL_MAJOR
from ._dmis_handlers import HANDLERS
from ._dmis_words import FEATURE_TYPES

__all__ = ["DCommand", "COMMANDS"]

@dataclass(frozen=True, slots=True)
class DCommand:
    """One DMIS statement form.

    Attributes
    ----------
    major, minor : str
        The statement word and its minor word (``FEAT``, ``CIRCLE``).
    target : str
        ``none``, ``F``, ``T``, ``D``, ``S``, ``DID`` (a label of that kind), ``variable``,
        ``label`` (a jump label); a trailing ``?`` makes it optional.
    role : str or None
        Block role, as for AVAIL: ``open``, ``hits``, ``close``, ``loop``, ``endloop``,
        ``if``, ``else``, ``endif``, ``jump``, ``end``.
    shape : callable or None
        ``shape(reader, statement) -> prepared arguments``.
    handler : callable or None
        What runs (None: the statement lowers to nothing).
    summary : str
        What it does in gmpc.
    deviation : str
        How gmpc's reading departs from, or narrows, DMIS 5.3.
    """

    major: str
    minor: str
    target: str = "none"
    role: str | None = None
    shape: Callable[..., Any] | None = None
    handler: Callable[..., Any] | None = None
    summary: str = ""
    deviation: str = ""
    name: str = field(init=False, repr=False)

    def __post_init__(self) -> None:
        name = self.major if self.major != LABEL_MAJOR else "(label)"
        object.__setattr__(self, "name", f"{name}/{self.minor}" if self.minor else name)


# --- the table ----------------------------------------------------------------------------

def _c(major: str, minor: str = "", *, target: str = "none", role: str | None = None,
       shape=None, handler: str | None = None, summary: str, deviation: str = ""):
    fn = HANDLERS[handler] if handler else None
    return DCommand(major, minor, target, role, shape, fn, summary, deviation)


_FEAT_SUMMARY = {
    "POINT": "F(n)=FEAT/POINT,CART,x,y,z,i,j,k: a point and its surface normal.",
    "LINE": "F(n)=FEAT/LINE,BND,CART,x1,y1,z1,x2,y2,z2,pi,pj,pk or UNBND,CART,x,y,z,i,j,k,"
            "pi,pj,pk: a line (its ends, or a point and its direction) lying in the plane "
            "of normal pi,pj,pk.",
    "PLANE": "F(n)=FEAT/PLANE,CART,x,y,z,i,j,k: a plane through x,y,z with normal i,j,k "
             "(out of the material).",
    "CIRCLE": "F(n)=FEAT/CIRCLE,INNER|OUTER,CART,x,y,z,i,j,k,diam: a circle (INNER: a hole).",
    "ARC": "F(n)=FEAT/ARC,INNER|OUTER,CART,x,y,z,i,j,k,rad,ang1,ang2: an arc from ang1 to "
           "ang2 about i,j,k.",
    "CYLNDR": "F(n)=FEAT/CYLNDR,INNER|OUTER,CART,x,y,z,i,j,k,diam[,len]: a cylinder with axis "
              "i,j,k through x,y,z.",
    "SPHERE": "F(n)=FEAT/SPHERE,INNER|OUTER,CART,x,y,z[,i,j,k],diam: a sphere.",
    "CONE": "F(n)=FEAT/CONE,INNER|OUTER,CART,x,y,z,i,j,k,ang: a cone with its apex at x,y,z, "
            "axis i,j,k into the cone, and included angle ang.",
}
_FEAT_DEVIATION = "POL (radius, angle, height in the current XY plane) is read wherever " \
                  "CART is; output is always CART."

_TABLE: list[DCommand] = [
    _c("DMISMN", shape=sh.shape_start, handler="start",
       summary="DMISMN/'name',version: the program's first statement; echoed to the output.",
       deviation="required as the first statement (DMISMD/ for a module)."),
    _c("DMISMD", shape=sh.shape_start, handler="start",
       summary="DMISMD/'name',version: a module's first statement."),
    _c("FILNAM", shape=sh.shape_start, handler="start",
       summary="FILNAM/'name',version: the output file's identity; echoed to the output."),
    _c("ENDFIL", role="end", handler="end",
       summary="ENDFIL: the end of the program.", deviation="required."),
    _c("ENDMDL", role="end", handler="end", summary="ENDMDL: the end of a module."),
    *[_c("UNITS", u, shape=sh.shape_units, handler="units",
         summary=f"UNITS/{u}[,ANGDEC|ANGRAD]: program lengths are "
                 f"{'inches' if u == 'INCH' else 'millimetres'} and angles degrees (ANGDEC) "
                 "or radians (ANGRAD) from here on; converted to the machine's units.",
         deviation="FEET, METER, CM and ANGDMS are outside the subset; a temperature "
                   "unit is not read.") for u in ("MM", "INCH")],
    _c("DISPLY", shape=sh.shape_loose, handler="setting",
       summary="DISPLY/...: where output is displayed; recorded, the report goes to stdout."),
    _c("PRCOMP", "ON", handler="prcomp",
       summary="PRCOMP/ON: measured points are compensated for the tip (the default)."),
    _c("PRCOMP", "OFF", handler="prcomp",
       summary="PRCOMP/OFF: measured points are ball centres."),
    *[_c("MODE", m, shape=sh.shape_mode, handler="mode",
         summary=f"MODE/{m}[,...]: manual (MAN, PROG,MAN) or automatic (AUTO) "
                 "measurement: in a manual mode a MEAS block without PTMEAS takes its "
                 "points from the operator ([operator] in the part file).")
      for m in ("PROG", "MAN", "AUTO")],
    _c("SNSDEF", "PROBE", target="S", shape=sh.shape_snsdef, handler="snsdef",
       summary="S(n)=SNSDEF/PROBE,FIXED|INDEX,CART|POL,...,diam: a probe; its last number "
               "is the tip diameter.",
       deviation="the numbers before the diameter (angles, vector, length) are recorded, "
                 "not modelled: the part file describes the machine's probe."),
    _c("SNSMNT", shape=sh.shape_loose, handler="setting",
       summary="SNSMNT/...: how the sensor is mounted; recorded."),
    _c("SNSLCT", shape=sh.shape_snslct, handler="snslct",
       summary="SNSLCT/S(n): make the sensor the machine's active tip (the part file's "
               "[probe] name must be n); a declared diameter that differs from the "
               "machine's tip is noted."),
    *[_c("SNSET", w, shape=sh.shape_one_number("the distance"), handler="snset",
         summary=f"SNSET/{w},d: {m}.")
      for w, m in (("APPRCH", "the approach distance (recorded; the part file's "
                              "approach_distance moves the simulated probe)"),
                   ("SEARCH", "how far past the nominal point a probe searches"),
                   ("RETRCT", "the retract distance (recorded)"),
                   ("DEPTH", "the depth of automatic features (recorded)"))],
    *[_c("FEDRAT", w, shape=sh.shape_fedrat, handler="setting",
         summary=f"FEDRAT/{w},unit,speed: a feed rate; recorded (the part file's speeds "
                 "time the simulated machine).") for w in ("MESVEL", "POSVEL", "SCNVEL")],
    _c("GOTO", shape=sh.shape_goto, handler="goto",
       summary="GOTO/x,y,z: move the probe to x,y,z in the current coordinate system."),
    _c("GOTO", "INCR", shape=sh.shape_goto_incr, handler="goto_incr",
       summary="GOTO/INCR,d,i,j,k: move the probe d along i,j,k."),
    *[_c("FEAT", t, target="F", shape=sh.shape_feat, handler="feat", summary=_FEAT_SUMMARY[t],
         deviation=_FEAT_DEVIATION) for t in FEATURE_TYPES],
    *[_c("MEAS", t, role="open", shape=sh.shape_meas(False), handler="meas",
         summary=f"MEAS/{t},F(n),k ... ENDMES: measure k points of F(n) (PTMEAS, or the "
                 f"operator in a manual mode) and fit FA(n) by the GEOALG in force.")
      for t in FEATURE_TYPES],
    *[_c("RMEAS", t, role="open", shape=sh.shape_meas(True), handler="meas",
         summary=f"RMEAS/{t},F(n),k,FA(r) ... ENDMES: as MEAS, with every PTMEAS moved by "
                 "the deviation of FA(r) from F(r).",
         deviation="only the relative form with one reference feature, and a translation.")
      for t in FEATURE_TYPES],
    *[_c("PTMEAS", f, role="hits", shape=sh.shape_ptmeas, handler="ptmeas",
         summary=f"PTMEAS/{f},{'x,y,z' if f == 'CART' else 'r,a,h'},i,j,k: probe the point "
                 "with surface normal i,j,k (the probe travels along -i,-j,-k).",
         deviation="the vector is required.") for f in ("CART", "POL")],
    _c("ENDMES", role="close", handler="endmes",
       summary="ENDMES: end the measurement; the points must number as MEAS declared."),
    *[_c("CONST", t, shape=sh.shape_const, handler="const",
         summary=f"CONST/{t},F(n),{'|'.join(sh.CONST_HOW[t])},FA(a),...: construct FA(n) "
                 "from actuals (or F(n) from nominals).")
      for t in ("POINT", "LINE", "PLANE", "CIRCLE")],
    *[_c("CONST", t, shape=sh.shape_const, handler="const",
         summary=f"CONST/{t},F(n),BF,FA(m): the points of the measured FA(m) fitted anew "
                 "by the GEOALG in force (one set of points, a second criterion).",
         deviation="a gmpc reading of BF with one feature.")
      for t in ("ARC", "CYLNDR", "SPHERE")],
    _c("DATDEF", shape=sh.shape_datdef, handler="datdef",
       summary="DATDEF/FA(n),DAT(x): datum x is the actual of n (F(n): its actual when "
               "used)."),
    _c("DATSET", "MCS", target="D?", shape=sh.shape_datset_mcs, handler="datset_mcs",
       summary="D(n)=DATSET/MCS: the machine coordinate system."),
    _c("DATSET", target="D?", shape=sh.shape_datset, handler="datset",
       summary="D(n)=DATSET/DAT(a),ZDIR,ZORIG,DAT(b),XDIR,YORIG,...: the first DIR sets "
               "that axis along datum a's vector, the second its axis along datum b's "
               "made square to the first, the third follows; each ORIG puts the origin "
               "where that datum lies along that axis.",
       deviation="datums are the least-squares actuals (not the ISO 5459 associations); "
                 "-XDIR, -YDIR and -ZDIR set the axis opposite to the datum's vector."),
    _c("TRANS", target="D?", shape=sh.shape_trans, handler="trans",
       summary="D(n)=TRANS/XORIG,v|FA(f)|DAT(d),YORIG,...,ZORIG,...: move the origin to "
               "x = v of the current system, or to where the feature or datum lies."),
    *[_c("ROTATE", a, target="D?", shape=sh.shape_rotate, handler="rotate",
         summary=f"D(n)=ROTATE/{a},angle | ,FA(f),XDIR|YDIR|ZDIR: turn the system about "
                 "its own axis by the angle (right-handed), or until that axis points "
                 "along the feature's direction.") for a in ("XAXIS", "YAXIS", "ZAXIS")],
    _c("SAVE", shape=sh.shape_save, handler="save",
       summary="SAVE/DA(n): keep the current coordinate system as n."),
    _c("RECALL", shape=sh.shape_recall, handler="recall",
       summary="RECALL/DA(n): make coordinate system n current."),
    *[_c("TOL", t, target="T", shape=sh.shape_tol, handler="tol", summary=s)
      for t, s in (
          ("FLAT", "T(n)=TOL/FLAT,t: flatness of a plane."),
          ("STRGHT", "T(n)=TOL/STRGHT,t: straightness of a line in its plane."),
          ("CIRLTY", "T(n)=TOL/CIRLTY,t: roundness of a circle or arc."),
          ("CYLCTY", "T(n)=TOL/CYLCTY,t: cylindricity of a cylinder."),
          ("PARLEL", "T(n)=TOL/PARLEL,t,DAT(a): parallelism to a datum."),
          ("PERPEND", "T(n)=TOL/PERPEND,t,DAT(a): perpendicularity to a datum."),
          ("ANGLB", "T(n)=TOL/ANGLB,ang,lo,hi[,DAT(a)]: the angle between two features (or "
                    "a feature and a datum)."),
          ("DIAM", "T(n)=TOL/DIAM,lo,hi: the diameter's deviation from the nominal's."),
          ("DISTB", "T(n)=TOL/DISTB,NOMINL,d,lo,hi[,AVG|MIN|MAX]: the distance between two "
                    "features (MIN and MAX take off or add the radii)."),
          ("POS", "T(n)=TOL/POS,2D|3D,t,RFS|MMC|LMC[,DAT(a)...]: position: twice the "
                  "distance of the actual from its nominal location (2D: across the "
                  "nominal's axis)."),
          ("PROFL", "T(n)=TOL/PROFL,lo,hi[,DAT(a)...]: profile of a line."),
          ("PROFS", "T(n)=TOL/PROFS,lo,hi[,DAT(a)...]: profile of a surface."),
          ("CONCEN", "T(n)=TOL/CONCEN,t,DAT(a): concentricity to a datum."),
          ("COAXIAL", "T(n)=TOL/COAXIAL,t,DAT(a): coaxiality to a datum."))],
    *[_c("GEOALG", t, shape=sh.shape_geoalg, handler="geoalg",
         summary=f"GEOALG/{t},LSTSQR|MINMAX|MAXINS|MINCIR|DEFALT: how FA() of a {t} is "
                 "fitted from now on: least squares (the default), minimum zone, maximum "
                 "inscribed or minimum circumscribed, where gmpc.geometry has them.")
      for t in FEATURE_TYPES if t != "POINT"],
    _c("OUTPUT", shape=sh.shape_output, handler="output",
       summary="OUTPUT/FA(n),TA(t),F(n),T(t),...: write records in the standard form; a "
               "TA(t) evaluates t on the feature (two for DISTB, ANGLB) listed before it."),
    _c("DEVICE", "STOR", target="DID", shape=sh.shape_device, handler="device",
       summary="DID(n)=DEVICE/STOR,'file': a file for output, in the run's folder unless "
               "allowed (gmpc run --allow-path)."),
    _c("OPEN", shape=sh.shape_open, handler="open",
       summary="OPEN/DID(n),FDATA,DMIS,OUTPUT[,OVERWR|APPEND]: send the output to the "
               "device too (DIRECT,OUTPUT alike)."),
    _c("CLOSE", shape=sh.shape_close, handler="close", summary="CLOSE/DID(n): stop sending."),
    _c("WRITE", shape=sh.shape_write, handler="write",
       summary="WRITE/DID(n),value,...: write one line of values to an open device."),
    _c("TEXT", "OPER", shape=sh.shape_text, handler="text",
       summary="TEXT/OPER,'text': a message for the operator (stderr)."),
    _c("TEXT", "OUTFIL", shape=sh.shape_text, handler="text",
       summary="TEXT/OUTFIL,'text': a line in the output."),
    _c("DECL", shape=sh.shape_decl, handler="decl",
       summary="DECL/[COMMON|GLOBAL|LOCAL|SYSTEM,]BOOL|INTGR|LONG|REAL|DOUBLE|CHAR,[len,]"
               "names: declare variables (numbers start at 0, text empty).",
       deviation="arrays are outside the subset; every scope is one run-wide scope."),
    _c("ASSIGN", target="variable", shape=sh.shape_assign, handler="assign",
       summary="v=ASSIGN/expression: + - * / **, brackets, .EQ. .NE. .LT. .LE. .GT. .GE. "
               ".AND. .OR. .NOT., and the functions of docs/dmis.md."),
    _c("IF", role="if", shape=sh.shape_if, handler="if",
       summary="IF/(condition) ... [ELSE ...] ENDIF."),
    _c("ELSE", role="else", handler="jump", summary="ELSE: the other branch of an IF/."),
    _c("ENDIF", role="endif", handler="nop", summary="ENDIF: the end of an IF/."),
    _c("DO", role="loop", shape=sh.shape_do, handler="do",
       summary="DO/i,start,end[,step] ... ENDDO: repeat with i from start to end; the "
               "bounds are read once."),
    _c("ENDDO", role="endloop", handler="enddo", summary="ENDDO: the end of a DO/ body."),
    _c("JUMPTO", role="jump", shape=sh.shape_jumpto, handler="jumpto",
       summary="JUMPTO/(label): jump; it may leave DO/ loops but not enter one, nor enter "
               "or leave a MEAS block."),
    _c(LABEL_MAJOR, target="label", summary="(label): a jump target."),
]

COMMANDS: dict[tuple[str, str], DCommand] = {(c.major, c.minor): c for c in _TABLE}
