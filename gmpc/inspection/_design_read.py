"""Reading a design file: every key checked, a bad one named with its file and key.

The tables are documented key by key in ``docs/design-file.md``; the model they fill
is :mod:`._design`. The process and lot tables are read in :mod:`._design_process`.
"""

from __future__ import annotations

import copy
import math
from pathlib import Path
from typing import Any

import numpy as np

# The located TOML reader of the run file also reads the design file's own tables,
# so that both report bad keys the same way.
from .._config import Table, load_toml
from ..errors import ConfigError, InvalidInputError
from ._design import (
    DESIGN_KEYS,
    FORM_KEYS,
    KINDS,
    MM_PER_INCH,
    NAME_PATTERN,
    RESERVED_NAMES,
    SIDE_FACES,
    TOLERANCES,
    Characteristic,
    Design,
    InspectFeature,
)
from ._design_cylinders import cylinder_geometry, round_wall
from ._design_gdt import CALLOUTS, check_callouts, read_callout
from ._design_planes import read_plane_profile, read_side_plane
from ._design_process import read_lot, read_process

__all__ = ["read_design", "design_from_dict"]


def read_design(path: str | Path) -> Design:
    """Read and validate a design file (TOML).

    Parameters
    ----------
    path : str or pathlib.Path
        The file.

    Returns
    -------
    Design

    Raises
    ------
    ConfigError
        For any invalid key, naming the file, the dotted key and what was expected.
    """
    p = Path(path)
    if not p.is_file():
        raise ConfigError("no such design file.", path=str(path))
    data = load_toml(p, kind="design")
    return design_from_dict(data, path=p)


def design_from_dict(data: dict, *, path: str | Path | None = None) -> Design:
    """Validate the parsed contents of a design file (see :func:`read_design`)."""
    if not isinstance(data, dict):
        raise InvalidInputError(f"data must be a dict (a parsed design file), got "
                                f"{type(data).__name__}.")
    from ..simulator import setup_from_dict

    where = None if path is None else str(path)
    data = copy.deepcopy(data)
    part = {k: v for k, v in data.items() if k not in DESIGN_KEYS}
    # The run-file part is validated by the simulator, with the same file name.
    setup = setup_from_dict(part, seed=0, path=path)
    rng = np.random.default_rng(0)
    top = Table({k: v for k, v in data.items() if k in DESIGN_KEYS}, path=where, key="",
                rng=rng)
    features = {f["name"]: f for f in part["features"]}
    units = setup.units
    scale = 1.0 if units == "mm" else 1.0 / MM_PER_INCH
    pm = setup.machine.probe_model
    seed = data.get("seed", 0) if isinstance(data.get("seed", 0), int) else 0

    align = top.table("alignment", default=None)
    datum = _read_datum(align, features, where)
    clearance = 10.0 * scale
    if align is not None:
        clearance = align.real("clearance", default=clearance, positive=True)
        align.close()

    inspect_tables = top.tables("inspect")
    if not inspect_tables:
        raise top.fail("inspect", "must hold at least one [[inspect]] table (the features "
                       "to inspect).")
    inspect = []
    for t in inspect_tables:
        inspect.append(_read_inspect(t, features, datum, pm.radius, units))
    names = [f.name for f in inspect]
    for i, n in enumerate(names):
        if n in names[:i]:
            raise inspect_tables[i].fail("name", f"repeats the feature name {n!r}.")
    check_callouts(inspect, inspect_tables)
    used: dict[str, str] = {}
    single: dict[str, str] = {}
    for f, t in zip(inspect, inspect_tables, strict=True):
        for s in f.surfaces:
            if f.kind != "rectangle":
                if s in single:
                    raise t.fail("surface", f"is already inspected by {single[s]!r}; "
                                 "inspect a surface once (a rectangle's edges may share it).")
                single[s] = f.name
            used.setdefault(s, f.name)
    _check_inspected_surfaces(inspect, features, where)

    proc = top.table("process")
    beta, defects, surfaces = read_process(proc, inspect, used)

    rel = top.table("reliability")
    accept_rate = detection = None
    if rel.has("accept_rate") == rel.has("detection_probability"):
        raise rel.error("give exactly one of accept_rate (alpha, with process.defect_rate) "
                        "or detection_probability.", key="reliability")
    if rel.has("accept_rate"):
        accept_rate = rel.real("accept_rate", nonnegative=True)
        if accept_rate > beta:
            raise rel.fail("accept_rate", f"({accept_rate:g}) must not exceed "
                           f"process.defect_rate ({beta:g}): inspection cannot leave more "
                           "defective parts than the process makes.")
    else:
        detection = rel.real("detection_probability")
        if not 0.0 < detection <= 1.0:
            raise rel.fail("detection_probability", f"must lie in (0, 1], got {detection!r}.")
    rel.close()

    unc = top.table("uncertainty", default=None)
    runs, k, extra, bias = 100, 2.0, 0.0, True
    if unc is not None:
        runs = unc.integer("runs", default=100, minimum=2, maximum=100_000)
        k = unc.real("coverage_factor", default=2.0, positive=True)
        extra = unc.real("extra", default=0.0, nonnegative=True)
        bias = unc.boolean("include_bias", default=True)
        unc.close()

    dec = top.table("decision", default=None)
    not_proven = "reject"
    if dec is not None:
        not_proven = dec.choice("not_proven", ("reject", "accept"), default="reject")
        dec.close()

    lot = read_lot(top.table("lot"), inspect)
    top.close()
    return Design(path=None if path is None else Path(path), units=units, part=part,
                  datum=datum, clearance=clearance, inspect=tuple(inspect),
                  defect_rate=beta, defects=defects, surfaces=surfaces,
                  accept_rate=accept_rate, detection_probability=detection, runs=runs,
                  coverage_factor=k, extra_uncertainty=extra, include_bias=bias,
                  not_proven=not_proven, lot=lot, seed=int(seed), probe_radius=pm.radius,
                  probe_noise=pm.noise, description=setup.description, data=data)


def _read_datum(t: Table | None, features: dict, where: str | None) -> str:
    blocks = [n for n, f in features.items() if f.get("type") == "block"]
    if t is not None and t.has("datum"):
        name = t.string("datum")
        if name not in blocks:
            raise t.fail("datum", f"must name a block feature (its top, front and left "
                         f"faces align the part), got {name!r}; the blocks are "
                         f"{', '.join(repr(b) for b in blocks) or 'none'}.")
    elif blocks:
        name = blocks[0]
    else:
        raise ConfigError("a design needs a block feature whose top, front and left faces "
                          "align the part, or alignment.datum naming one.", path=where,
                          key="alignment.datum")
    f = features[name]
    if list(f.get("origin", [0.0, 0.0, 0.0])) != [0.0, 0.0, 0.0] or f.get("rotation", 0.0):
        raise ConfigError("the datum block must sit at origin [0, 0, 0] with rotation 0: "
                          "its front-left-top corner is the part frame's origin.",
                          path=where, key=f"features.{name}")
    return name


def _limits(t: Table, name: str, nominal: float, *, one_sided: bool
            ) -> tuple[float | None, float | None, float]:
    """(lower, upper, nominal) absolute limits from a tolerance key."""
    value = t.raw(name)
    if one_sided:
        if isinstance(value, dict):
            raise t.fail(name, f"must be the width of the tolerance zone (a number), got "
                         f"{value!r}.")
        zone = t.real(name, positive=True)
        return None, zone, 0.0
    if isinstance(value, dict):
        sub = t.table(name)
        nom = sub.real("nominal", default=nominal)
        lo = sub.real("lower", default=None) if sub.has("lower") else None
        hi = sub.real("upper", default=None) if sub.has("upper") else None
        sub.close()
        if lo is None and hi is None:
            raise t.fail(name, "needs lower or upper (deviations from the nominal).")
        if lo is not None and hi is not None and not lo < hi:
            raise t.fail(name, f"lower ({lo:g}) must be less than upper ({hi:g}).")
        return (None if lo is None else nom + lo, None if hi is None else nom + hi, nom)
    tol = t.real(name, positive=True)
    return nominal - tol, nominal + tol, nominal


def _read_inspect(t: Table, features: dict, datum: str, probe_r: float,
                  units: str) -> InspectFeature:
    name = t.string("name")
    if not NAME_PATTERN.match(name) or name.upper() in RESERVED_NAMES:
        raise t.fail("name", f"must be a part-program name of 1 to 8 letters and digits "
                     f"starting with a letter, other than {', '.join(sorted(RESERVED_NAMES))}; "
                     f"got {name!r}.")
    name = name.upper()
    kind = t.choice("kind", KINDS)
    surface = t.string("surface")
    feat_name, _, face = surface.partition(".")
    if feat_name not in features:
        raise t.fail("surface", f"names no feature: got {surface!r}, the features are "
                     f"{', '.join(repr(k) for k in features)}.")
    f = features[feat_name]
    ftype = f.get("type")
    scale = 1.0 if units == "mm" else 1.0 / MM_PER_INCH
    margin_default = 2.0 * probe_r + 1.0 * scale
    geometry: dict[str, Any] = {}
    if kind in ("circle", "cylinder"):
        if ftype not in ("bore", "boss") or face:
            raise t.fail("surface", f"must name a bore or boss for a {kind}, got "
                         f"{surface!r}.")
        geometry = (_round_geometry(t, f, ftype, probe_r) if kind == "circle"
                    else cylinder_geometry(t, f, ftype, probe_r))
        depth = geometry["depth"]
    elif kind in ("line", "plane", "rectangle"):
        if ftype != "block":
            raise t.fail("surface", f"must name a block face for a {kind}, got {surface!r}.")
        if feat_name != datum:
            raise t.fail("surface", f"must be a face of the datum block {datum!r}.")
        L, W, H = (float(f[k]) for k in ("length", "width", "height"))
        if kind == "line" and face not in SIDE_FACES:
            raise t.fail("surface", f"must name a side face of the block for a line "
                         f"(block.front, .back, .left or .right), got {surface!r}.")
        if kind == "plane" and face != "top" and face not in SIDE_FACES:
            raise t.fail("surface", f"must name a face of the block for a plane "
                         f"({feat_name}.top, .front, .back, .left or .right), got "
                         f"{surface!r}.")
        if kind == "rectangle" and face:
            raise t.fail("surface", f"must name the block itself for a rectangle "
                         f"({feat_name!r}), got {surface!r}.")
        depth = 0.0
        if kind != "plane":
            depth = t.real("depth", default=0.5 * H)
            if not probe_r < depth < H - probe_r:
                raise t.fail("depth", f"must lie between the probe radius ({probe_r:g}) and "
                             f"the block's height less it ({H - probe_r:g}), got {depth:g}.")
        geometry = {"length": L, "width": W, "height": H, "depth": depth}
        if kind == "plane" and face == "top":
            geometry["holes"] = _holes(features, L, W)
        elif kind == "plane":
            read_side_plane(t, geometry, margin_default=margin_default, probe_r=probe_r)
    else:  # pragma: no cover - choice() already checked
        raise AssertionError(kind)
    margin = t.real("margin", default=margin_default, nonnegative=True)
    if kind not in ("circle", "cylinder") and margin < probe_r:
        raise t.fail("margin", f"must be at least the probe radius ({probe_r:g}) so that "
                     f"the ball touches the face and not its edge, got {margin:g}.")
    layouts = {"circle": ("equal", "jittered", "random"), "line": ("equal",),
               "plane": ("hammersley", "halton"), "rectangle": ("equal",),
               "cylinder": ("equal", "jittered", "random")}[kind]
    layout = t.choice("layout", layouts, default=layouts[0])
    round_ = kind in ("circle", "cylinder")
    points = t.integer("points", minimum=3 if round_ else 2) if t.has("points") else None
    if kind == "rectangle" and points is None:
        points = 4
    crit_choices = ("minimum_zone", "least_squares")
    criterion = t.choice("criterion", crit_choices, default="minimum_zone") \
        if kind != "rectangle" else t.choice("criterion", ("least_squares", "minimum_zone"),
                                             default="least_squares")
    size_choices = ("least_squares", "maximum_inscribed" if ftype == "bore"
                    else "minimum_circumscribed")
    size_criterion = t.choice("size_criterion", size_choices, default="least_squares") \
        if round_ else "least_squares"
    chars = []
    own = TOLERANCES[kind]
    listed = own[0] if len(own) == 1 else f"{', '.join(own[:-1])} or {own[-1]}"
    if kind == "circle" and t.has("coaxiality"):
        raise t.fail("coaxiality", "a circle is one cross-section, so its axis is not "
                     "measured: give concentricity, the location of its centre (ISO 1101), "
                     "or inspect the bore in several sections (kind = \"cylinder\", "
                     "depths = [...]).")
    for k in dict.fromkeys(k for keys in TOLERANCES.values() for k in keys if k not in own):
        if t.has(k):
            takers = [other for other, keys in TOLERANCES.items() if k in keys]
            takers = ", ".join(takers[:-1]) + " or " + takers[-1] if len(takers) > 1 \
                else takers[0]
            raise t.fail(k, f"applies to a {takers}, not to a {kind} (a "
                            f"{kind} takes {listed}).")
    given = [k for k in TOLERANCES[kind] if t.has(k)]
    if not given:
        raise t.error(f"a {kind} needs a tolerance: give {listed}.", key=t.key)
    for q in given:
        key = t.where(q)
        if q in ("roundness", "straightness", "flatness", "cylindricity"):
            lo, hi, nom = _limits(t, q, 0.0, one_sided=True)
            chars.append(Characteristic(feature=name, quantity=q, criterion=criterion,
                                        nominal=None, lower=lo, upper=hi, form=True, key=key))
        elif q in CALLOUTS:
            diameter = next(((c.lower, c.upper) for c in chars if c.quantity == "diameter"),
                            None)
            read = read_plane_profile if (kind, q) == ("plane", "profile") else read_callout
            chars.append(read(t, q, name=name, geometry=geometry, diameter=diameter))
        elif q == "diameter":
            nominal = 2.0 * geometry["radius"]
            lo, hi, nom = _limits(t, q, nominal, one_sided=False)
            chars.append(Characteristic(feature=name, quantity=q, criterion=size_criterion,
                                        nominal=nom, lower=lo, upper=hi, form=False, key=key))
        elif q == "diagonal":
            nominal = math.hypot(geometry["length"], geometry["width"])
            lo, hi, nom = _limits(t, q, nominal, one_sided=False)
            for qq in ("diagonal_1", "diagonal_2"):
                chars.append(Characteristic(feature=name, quantity=qq, criterion=criterion,
                                            nominal=nom, lower=lo, upper=hi, form=False,
                                            key=key))
        else:  # angle, degrees
            nominal = math.degrees(math.atan2(geometry["width"], geometry["length"]))
            lo, hi, nom = _limits(t, q, nominal, one_sided=False)
            for qq in ("sea", "swa"):
                chars.append(Characteristic(feature=name, quantity=qq, criterion=criterion,
                                            nominal=nom, lower=lo, upper=hi, form=False,
                                            key=key))
    t.allow(k for ks in TOLERANCES.values() for k in ks)
    t.close()
    return InspectFeature(name=name, kind=kind, surface=surface, part_feature=feat_name,
                          face=face or None, criterion=criterion,
                          size_criterion=size_criterion, depth=depth, layout=layout,
                          margin=margin, points=points, characteristics=tuple(chars),
                          geometry=geometry, key=t.key)


def _round_geometry(t: Table, f: dict, ftype: str, probe_r: float) -> dict:
    center, r0, taper, top, length = round_wall(f, ftype)
    depth = t.real("depth", default=0.5 * length)
    if not probe_r < depth < length - probe_r:
        raise t.fail("depth", f"must lie between the probe radius ({probe_r:g}) and the "
                     f"wall's length less it ({length - probe_r:g}), got {depth:g}.")
    sign = -1.0 if ftype == "bore" else 1.0  # the bore narrows, the boss widens going down
    radius = r0 + sign * math.tan(taper) * depth
    return {"center": center, "radius": radius, "z": top - depth, "inner": ftype == "bore",
            "depth": depth}


def _holes(features: dict, length: float, width: float) -> list[tuple[float, float, float]]:
    """Bores that open in the block's top face: (x, y, radius)."""
    out = []
    for f in features.values():
        if f.get("type") == "bore" and float(f.get("top", 0.0)) == 0.0:
            x, y = (float(v) for v in f["center"])
            if 0.0 < x < length and 0.0 < y < width:
                out.append((x, y, float(f["radius"])))
    return out


def _check_inspected_surfaces(inspect: list[InspectFeature], features: dict,
                              where: str | None) -> None:
    """Inspected surfaces take their deviations from [process] only (truth is known)."""
    for f in inspect:
        feat = features[f.part_feature]
        idx = next(i for i, ff in enumerate(features.values()) if ff is feat)
        if f.kind in ("circle", "cylinder"):
            for k in ("lobes", "defects", "roughness", "tilt"):
                if k in feat:
                    as_ = " as tilt_x and tilt_y" if k == "tilt" else ""
                    raise ConfigError(
                        f"an inspected surface takes its form errors from [process] (so that "
                        f"each part's true form is known); move {k!r} to "
                        f"[process.surfaces.{f.part_feature}]{as_}.", path=where,
                        key=f"features[{idx}].{k}")
            continue
        if "roughness" in feat:
            raise ConfigError("an inspected block's roughness belongs in [process.surfaces] "
                              "(per face).", path=where, key=f"features[{idx}].roughness")
        faces = feat.get("faces", {}) if isinstance(feat.get("faces", {}), dict) else {}
        for s in f.surfaces:
            face = s.partition(".")[2]
            for k in FORM_KEYS:
                if isinstance(faces.get(face), dict) and k in faces[face]:
                    raise ConfigError(
                        f"an inspected face takes its deviations from [process] (so that "
                        f"each part's true geometry is known); move {k!r} to "
                        f"[process.surfaces.\"{s}\"].", path=where,
                        key=f"features[{idx}].faces.{face}.{k}")


