"""The DMIS dialect's run-time state: nominals, actuals, tolerances, datums, devices.

DMIS keeps nominals (``F()``) and actuals (``FA()``) apart. A nominal is the numbers the
program wrote, in its units, read in the coordinate system in force when it is used (so
nominals declared before an alignment mean part coordinates after it). An actual is
measured or constructed geometry, kept like every element in machine coordinates and
units and reported in the coordinate system in force when it is output. Output records
go to the report, to the devices the program opened, and to the run's JSON.
"""

from __future__ import annotations

import math
from pathlib import Path, PureWindowsPath
from typing import Any

import numpy as np

from ._avail_vm import fmt
from ._dmis_geometry import location, unit, vector_of
from ._elements import (
    Alignment,
    Circle,
    Cone,
    Cylinder,
    Element,
    HitSet,
    Line,
    Plane,
    Point,
    Sphere,
)
from ._vm import VM, Fail

__all__ = ["DmisVM", "Nominal", "Actual", "METHODS"]

# GEOALG words -> gmpc.geometry methods.
METHODS = {"LSTSQR": "least_squares", "MINMAX": "minimum_zone",
           "MAXINS": "maximum_inscribed", "MINCIR": "minimum_circumscribed",
           "DEFALT": "least_squares"}
_ALGORITHM = {v: k for k, v in METHODS.items() if k != "DEFALT"}


class Nominal:
    """A nominal feature: the program's numbers (program units, Cartesian).

    ``pos`` is the location (a line's first end, a cone's apex), ``vec`` the normal,
    axis or direction, ``pn`` a line's plane normal, ``end`` a bounded line's second end,
    ``size`` the diameter (circle, cylinder, sphere), radius (arc) or included angle
    (cone, program angle units), ``extra`` an arc's angles or a cylinder's length.
    """

    __slots__ = ("type", "side", "pos", "vec", "pn", "end", "size", "extra", "bounded")

    def __init__(self, ftype: str, *, side: str | None = None, pos=None, vec=None, pn=None,
                 end=None, size: float | None = None, extra: tuple = (),
                 bounded: bool = False) -> None:
        self.type = ftype
        self.side = side
        self.pos = None if pos is None else np.asarray(pos, dtype=float)
        self.vec = None if vec is None else np.asarray(vec, dtype=float)
        self.pn = None if pn is None else np.asarray(pn, dtype=float)
        self.end = None if end is None else np.asarray(end, dtype=float)
        self.size = size
        self.extra = extra
        self.bounded = bounded


class Actual:
    """A measured or constructed feature: its element (machine frame) and how it was got."""

    __slots__ = ("type", "side", "el", "hits", "points", "fit", "method", "extra",
                 "bounded")

    def __init__(self, ftype: str, el: Element, *, side: str | None = None,
                 hits: HitSet | None = None, points: np.ndarray | None = None,
                 fit: Any = None, method: str | None = None, extra: dict | None = None,
                 bounded: bool = False) -> None:
        self.type = ftype
        self.el = el
        self.side = side
        self.hits = hits
        self.points = points  # what was fitted: compensated points or ball centres
        self.fit = fit
        self.method = method
        self.extra = extra or {}
        self.bounded = bounded


class DmisVM(VM):
    """The state of one DMIS run."""

    def __init__(self, program: Any, machine: Any, *, answers: Any = None, ask: Any = None,
                 output_dir: str | Path | None = None, allow_paths: tuple = (),
                 protected: tuple = (), device_files: bool = True, **limits: Any) -> None:
        super().__init__(program, machine, **limits)
        self.angle_unit = "deg"
        self.vars: dict[str, Any] = {}
        self.var_types: dict[str, str] = {}
        self.nominals: dict[str, Nominal] = {}
        self.actuals: dict[str, Actual] = {}
        self.tolerances: dict[str, tuple] = {}
        self.datums: dict[str, tuple[str, Any]] = {}   # letter -> ("F"|"FA", name or Actual)
        self.saved: dict[str, Alignment] = {}
        self.csys_name = "MCS"
        self.lineage: tuple[str, ...] = ()
        self.saved_lineage: dict[str, tuple[str, ...]] = {}
        self.sensors: dict[str, dict] = {}
        self.geoalg: dict[str, str] = {}
        self.mode = "auto"
        self.prcomp = True
        self.block: list | None = None
        self.outputs: list[dict] = []
        self.header: list[str] = []
        self.devices: dict[str, dict] = {}
        self.root = Path(output_dir if output_dir is not None else ".").resolve()
        self.allowed = tuple(Path(p).resolve() for p in allow_paths)
        self.protected = tuple(p for p in protected if p is not None)
        self.device_files = device_files
        if program.source.path:
            self.protected += (program.source.path,)

    # --- units, angles, variables ------------------------------------------------------

    def to_radians(self, a: float) -> float:
        """A program angle in radians."""
        return math.radians(a) if self.angle_unit == "deg" else a

    def from_radians(self, a: float) -> float:
        """Radians as a program angle."""
        return math.degrees(a) if self.angle_unit == "deg" else a

    def get_var(self, name: str) -> Any:
        """A variable's value."""
        return self.vars[name]

    def set_var(self, name: str, value: Any) -> None:
        """Store a value, converted to the variable's declared type."""
        from ._dmis_expr import number_of, text_of, truth_of

        t = self.var_types[name]
        if t == "CHAR":
            value = text_of(value, f"the value of {name}")
        elif t == "BOOL":
            value = truth_of(value, f"the value of {name}")
        else:
            value = number_of(value, f"the value of {name}")
            if t in ("INTGR", "LONG"):
                value = float(math.trunc(value))
        self.vars[name] = value
        if self.trace is not None:
            self.emit("assign", name=name, value=value)

    # --- coordinates -------------------------------------------------------------------

    def cart(self, form: str, a: float, b: float, c: float) -> tuple[float, float, float]:
        """A position written CART (x,y,z) or POL (radius, angle, height) as x,y,z."""
        if form == "POL":
            t = self.to_radians(b)
            return a * math.cos(t), a * math.sin(t), c
        return a, b, c

    def point_in(self, p: np.ndarray) -> np.ndarray:
        """A program point (current system) in machine coordinates and units."""
        return self.align.to_machine(np.asarray(p, dtype=float) * self.k)

    def vec_in(self, d: np.ndarray, what: str = "the vector") -> np.ndarray:
        """A program direction as a machine unit vector."""
        d = np.asarray(d, dtype=float)
        n = math.sqrt(float(d @ d))
        if not n > 0 or not math.isfinite(n):
            raise Fail("E0411", f"{what} must be non-zero and finite, got "
                                f"({', '.join(f'{v:g}' for v in d)}).")
        return self.align.dir_to_machine(d / n)

    def point_out(self, p: np.ndarray) -> np.ndarray:
        """A machine point in the current system, program units."""
        return self.align.to_part(p) / self.k

    def vec_out(self, d: np.ndarray) -> np.ndarray:
        """A machine direction in the current system."""
        return self.align.dir_to_part(d)

    # --- features -------------------------------------------------------------------------

    def nominal(self, name: str) -> Nominal:
        """The nominal F(name), or a run-time error."""
        nom = self.nominals.get(name)
        if nom is None:
            raise Fail("E0406", f"F({name}) has no nominal yet: no FEAT/ or CONST/ has "
                                "defined it so far in this run.")
        return nom

    def actual(self, name: str) -> Actual:
        """The actual FA(name), or a run-time error."""
        act = self.actuals.get(name)
        if act is None:
            raise Fail("E0406", f"FA({name}) has no actual yet: F({name}) has not been "
                                "measured or constructed so far in this run.")
        return act

    def nominal_geometry(self, nom: Nominal) -> dict:
        """A nominal's geometry in machine coordinates (for fits and constructions)."""
        g: dict[str, Any] = {}
        if nom.pos is not None:
            g["pos"] = self.point_in(nom.pos)
        if nom.vec is not None:
            g["vec"] = self.vec_in(nom.vec, f"the vector of the nominal {nom.type}")
        if nom.end is not None:
            g["end"] = self.point_in(nom.end)
            g["vec"] = unit(g["end"] - g["pos"], "the bounded line")
        if nom.pn is not None:
            g["pn"] = self.vec_in(nom.pn, "the line's plane normal")
        if nom.type == "CONE" and nom.size is not None:
            g["angle"] = 0.5 * self.to_radians(nom.size)
        return g

    def nominal_element(self, nom: Nominal) -> Element:
        """A nominal as an element in machine coordinates."""
        g = self.nominal_geometry(nom)
        k = self.k
        t = nom.type
        if t == "POINT":
            return Point(g["pos"], g.get("vec"))
        if t == "LINE":
            return Line(g["pos"], g["vec"], g.get("pn"))
        if t == "PLANE":
            return Plane(g["pos"], g["vec"])
        if t in ("CIRCLE", "ARC"):
            r = nom.size * k if t == "ARC" else 0.5 * nom.size * k
            return Circle(g["pos"], g["vec"], r)
        if t == "CYLNDR":
            return Cylinder(g["pos"], g["vec"], 0.5 * nom.size * k)
        if t == "SPHERE":
            return Sphere(g["pos"], 0.5 * nom.size * k)
        return Cone(g["pos"], g["vec"], g["angle"])

    def element_nominal(self, ftype: str, el: Element, like: Nominal | None = None
                        ) -> Nominal:
        """A constructed nominal: an element's numbers in the current system."""
        pos = self.point_out(location(el))
        v = vector_of(el)
        vec = None if v is None else self.vec_out(v)
        size = None
        if isinstance(el, Circle):
            size = 2.0 * el.radius / self.k
        pn = None
        if isinstance(el, Line):
            pn = self.vec_out(el.plane) if el.plane is not None else None
        return Nominal(ftype, side=getattr(like, "side", None), pos=pos, vec=vec, pn=pn,
                       size=size)

    def element_of(self, kind: str, name: str) -> Element:
        """The element a label means: ``FA`` its actual, ``F`` its nominal."""
        if kind == "FA":
            return self.actual(name).el
        return self.nominal_element(self.nominal(name))

    def datum_element(self, letter: str) -> Element:
        """The element a datum stands for now."""
        entry = self.datums.get(letter)
        if entry is None:
            raise Fail("E0406", f"DAT({letter}) is not defined yet: no DATDEF/ has defined "
                                "it so far in this run.")
        how, what = entry
        if how == "FA":
            return what.el
        return self.actual(what).el

    def method_of(self, ftype: str) -> str:
        """The gmpc.geometry method the GEOALG in force selects for a feature type."""
        return self.geoalg.get("CIRCLE" if ftype == "ARC" else ftype, "least_squares")

    # --- output ---------------------------------------------------------------------------

    def out(self, line: str) -> None:
        """An output line: to the report and to every open output device."""
        self.print_line(line)
        for dev in self.devices.values():
            if dev["open"]:
                dev["lines"].append(line)

    def units_line(self) -> str:
        """The UNITS statement in force, for output files."""
        length = "INCH" if self.units == "inch" else "MM"
        return f"UNITS/{length},{'ANGDEC' if self.angle_unit == 'deg' else 'ANGRAD'}"

    def record_output(self, label: str, kind: str, values: dict[str, Any], text: str
                      ) -> None:
        """Keep an output for the JSON and the table, and write its line."""
        self.outputs.append({"label": label, "kind": kind, "values": values,
                             "line": self.ins.stmt.line if self.ins else None})
        numeric = {k.upper(): float(v) for k, v in values.items()
                   if isinstance(v, int | float) and not isinstance(v, bool)}
        self.record(label, kind, numeric)
        self.out(text)

    def feature_values(self, ftype: str, side: str | None, pos, vec, *, pn=None,
                       end=None, size: dict | None = None) -> tuple[dict, str]:
        """The values and the DMIS text of a feature, in the current system."""
        values: dict[str, Any] = {}
        parts: list[str] = []
        if side is not None:
            values["side"] = side
            parts.append(side)
        if ftype == "LINE":
            parts.append("BND" if end is not None else "UNBND")
        parts.append("CART")

        def put(names: str, v) -> None:
            for n, x in zip(names.split(), v, strict=True):
                values[n] = float(x)
                parts.append(fmt(float(x)))

        put("x y z", pos)
        if end is not None:
            put("x2 y2 z2", end)
        elif vec is not None and ftype != "SPHERE":
            put("i j k", vec)
        if ftype == "LINE" and pn is not None:
            put("pi pj pk", pn)
        for name, v in (size or {}).items():
            put(name, [v])
        return values, ",".join(parts)

    def actual_record(self, name: str) -> tuple[dict, str]:
        """FA(name) in the current system: its values and its DMIS text."""
        act = self.actual(name)
        el, t = act.el, act.type
        k = self.k
        pos = self.point_out(location(el))
        v = vector_of(el)
        vec = None if v is None else self.vec_out(v)
        size: dict[str, float] = {}
        end = pn = None
        if t == "LINE":
            pn = self.vec_out(el.plane) if el.plane is not None else None
            if act.bounded and "ends" in act.extra:
                pos = self.point_out(act.extra["ends"][0])
                end = self.point_out(act.extra["ends"][1])
        elif t == "CIRCLE":
            size["diam"] = 2.0 * el.radius / k
        elif t == "ARC":
            size["rad"] = el.radius / k
            a0, a1 = act.extra.get("angles", (0.0, 360.0))
            size["start"] = self.from_radians(math.radians(a0))
            size["end"] = self.from_radians(math.radians(a1))
        elif t == "CYLNDR":
            size["diam"] = 2.0 * el.radius / k
            if "length" in act.extra:
                size["length"] = act.extra["length"] / k
        elif t == "SPHERE":
            size["diam"] = 2.0 * el.radius / k
        elif t == "CONE":
            size["angle"] = self.from_radians(2.0 * el.half_angle)
        values, text = self.feature_values(t, act.side, pos, vec, pn=pn, end=end,
                                           size=size)
        if act.method is not None:
            values["algorithm"] = _ALGORITHM.get(act.method, act.method)
        if act.hits is not None:
            values["points"] = len(act.hits)
        if act.fit is not None and hasattr(act.fit, "form_error"):
            values["form"] = float(act.fit.form_error) / k
        return values, f"FA({name}) = FEAT/{t},{text}"

    def nominal_record(self, name: str) -> tuple[dict, str]:
        """F(name), as the program declared it (in its units, Cartesian)."""
        nom = self.nominal(name)
        t = nom.type
        size: dict[str, float] = {}
        if t in ("CIRCLE", "CYLNDR", "SPHERE"):
            size["diam"] = nom.size
        elif t == "ARC":
            size["rad"] = nom.size
            size["start"], size["end"] = nom.extra
        elif t == "CONE":
            size["angle"] = nom.size
        if t == "CYLNDR" and nom.extra:
            size["length"] = nom.extra[0]
        values, text = self.feature_values(t, nom.side, nom.pos, nom.vec, pn=nom.pn,
                                           end=nom.end, size=size)
        return values, f"F({name}) = FEAT/{t},{text}"

    # --- devices ----------------------------------------------------------------------------

    def device_path(self, text: str) -> Path | None:
        """Resolve a DEVICE/STOR path, confined to the run's folder or an allowed one.

        None when the output goes elsewhere (``device_files=False``).
        """
        from .._files import same_file

        if not self.device_files:
            return None
        if PureWindowsPath(text).drive or "\\" in text:
            raise Fail("E0414", f"DEVICE/STOR '{text}' is a Windows path, outside the run's "
                                f"folder {self.root}; give gmpc run --dmis-output FILE to "
                                "write the output elsewhere.")
        p = Path(text)
        full = (p if p.is_absolute() else self.root / p).resolve()
        if not any(full.is_relative_to(d) for d in (self.root, *self.allowed)):
            raise Fail("E0414", f"DEVICE/STOR '{text}' is outside the run's folder "
                                f"{self.root}; allow its folder with gmpc run --allow-path "
                                "DIR (allow_paths=), or give --dmis-output FILE.")
        if not full.parent.is_dir():
            raise Fail("E0414", f"DEVICE/STOR '{text}': the folder {full.parent} does not "
                                "exist.")
        for src in self.protected:
            if same_file(full, src):
                raise Fail("E0414", f"DEVICE/STOR '{text}' is one of the run's inputs "
                                    f"({src}); choose another file so that the input is "
                                    "kept.")
        return full

    # --- the run's result --------------------------------------------------------------------

    def run_notes(self, complete: bool) -> list[str]:
        """Warnings about the run."""
        return list(self.notes)

    def element_dicts(self) -> dict[str, dict[str, Any]]:
        """Every nominal and actual at the end, in the final coordinate system."""
        out: dict[str, dict[str, Any]] = {}
        for name in self.nominals:
            values, _ = self.nominal_record(name)
            out[f"F({name})"] = {"type": self.nominals[name].type, "values": values}
        for name, act in self.actuals.items():
            values, _ = self.actual_record(name)
            out[f"FA({name})"] = {"type": act.type, "values": values}
            if act.points is not None:
                out[f"FA({name})"]["points"] = [self.point_out(p).tolist()
                                                for p in act.points]
        return out

    def device_texts(self) -> dict[str, str]:
        """The text each storage device received, by resolved path."""
        return {str(d["path"]): "\n".join(d["lines"]) + "\n" for d in self.devices.values()
                if d["path"] is not None and d["used"]}
