"""A drawing's feature control frames in one TOML file, evaluated: ``gmpc gdt FILE``.

The file names each feature's point file, the datums, and the callouts (see
docs/gdt.md for every key). Point files are read relative to the TOML file.
"""

from __future__ import annotations

from dataclasses import field
from pathlib import Path
from typing import Any

import numpy as np

from .._config import Table, load_toml
from .._results import Result, result
from ..errors import ConfigError, GmpcError
from ._datums import FEATURES as DATUM_FEATURES
from ._datums import datum_feature
from ._frame import datum_frame
from ._location import coaxiality, concentricity, symmetry
from ._nominal import NominalCylinder, NominalPlane, NominalSphere
from ._orientation import angularity, parallelism, perpendicularity
from ._position import position, position_pattern
from ._profile import profile_line, profile_surface
from ._results import DatumFrame, ToleranceResult

__all__ = ["evaluate_callouts", "callout_inputs", "format_report", "CalloutReport",
           "CHARACTERISTICS"]

CHARACTERISTICS = ("parallelism", "perpendicularity", "angularity", "position",
                   "coaxiality", "concentricity", "symmetry", "profile_surface",
                   "profile_line")
KINDS = ("plane", "line", "hole", "shaft", "point", "surface")
_ORIENTATION = {"parallelism": parallelism, "perpendicularity": perpendicularity,
                "angularity": angularity}


@result
class CalloutReport(Result):
    """Every callout of a GD&T file, evaluated.

    Attributes
    ----------
    source : str
        The file.
    units : str
        The length unit of its point files.
    description : str
        Its description.
    names : tuple of str
        The callouts' names, in file order.
    results : tuple of ToleranceResult
        Their evaluations.
    frames : dict
        The datum reference frames used, by their datum references (``"A|B|C"``).
    features : dict
        Each callout's toleranced feature (its name in ``[features]``).
    points : dict
        Each callout's toleranced points (not in ``to_dict``).
    """

    source: str
    units: str
    description: str
    names: tuple[str, ...]
    results: tuple[ToleranceResult, ...]
    frames: dict
    features: dict = field(default_factory=dict)
    points: dict = field(default_factory=dict, metadata={"dict": False})

    _extra_dict = ("verdict",)

    @property
    def verdict(self) -> str:
        """The worst verdict: nonconformance, then not proven, then conformance."""
        verdicts = {r.verdict for r in self.results}
        for v in ("nonconformance_proven", "not_proven"):
            if v in verdicts:
                return v
        return "conformance_proven"


def _read_features(top: Table, base: Path) -> dict[str, tuple[str, np.ndarray]]:
    from ..io import read_points

    feats = top.table("features")
    out = {}
    for name, _ in feats.items():
        t = feats.table(name)
        kind = t.choice("kind", KINDS)
        if kind == "point" and t.has("point"):
            pts = t.vector("point", 3)
        else:
            file = t.string("file")
            cols = t.raw("columns", None)
            if cols is not None and (not isinstance(cols, list) or not all(
                    isinstance(c, int) and not isinstance(c, bool) and c >= 0
                    for c in cols)):
                raise t.fail("columns", f"must be an array of column numbers from 0, got "
                                        f"{cols!r}.")
            path = base / file
            if not path.is_file():
                raise t.fail("file", f"{str(path)!r} does not exist.")
            pts = read_points(path, columns=None if cols is None else tuple(cols))
            if pts.shape[1] != 3:
                raise t.fail("file", f"{file} has {pts.shape[1]} columns; a feature needs "
                                     "x, y, z (choose them with columns = [i, j, k]).")
            if kind == "point":
                if pts.shape[0] != 1:
                    raise t.fail("file", f"a point feature's file holds one point, "
                                         f"{file} holds {pts.shape[0]}.")
                pts = pts[0]
        t.close()
        out[name] = (kind, pts)
    return out


def _read_datums(top: Table, features: dict) -> dict[str, tuple[Table, dict]]:
    dats = top.table("datums", default=None)
    out: dict[str, tuple[Table, dict]] = {}
    if dats is None:
        return out
    for label, _ in dats.items():
        t = dats.table(label)
        feat = t.choice("feature", tuple(features))
        kind, pts = features[feat]
        if kind not in DATUM_FEATURES:
            raise t.fail("feature", f"{feat!r} is a {kind}; a datum feature is a plane, a "
                                    "hole or a shaft.")
        spec = {"points": pts, "label": label, "feature": kind,
                "method": t.string("method") if t.has("method") else None,
                "outward": t.vector("outward", 3, default=None),
                "axis": t.vector("axis", 3, default=None),
                "location": t.vector("location", 2, default=None),
                "boundary": t.real("boundary", default=None, positive=True)}
        t.close()
        out[label] = (t, spec)
    return out


def _frame_for(refs: list[str], datums: dict, cache: dict, where: Table,
               key: str) -> DatumFrame:
    specs = []
    for ref in refs:
        label, mod = ref, None
        if ref.endswith(("(M)", "(L)")):
            label, mod = ref[:-3], {"(M)": "MMB", "(L)": "LMB"}[ref[-3:]]
        if label not in datums:
            known = ", ".join(datums) or "none"
            raise where.fail(key, f"names datum {label!r}, which [datums] does not define "
                                  f"(defined: {known}).")
        t, spec = datums[label]
        spec = dict(spec)
        if mod is not None:
            if spec["boundary"] is None:
                raise t.fail("boundary", f"is required to reference datum {label} at "
                                         f"{mod} ({ref}).")
            spec["modifier"] = mod
        else:
            spec["boundary"] = None
        specs.append(spec)
    name = "|".join(refs)
    if name not in cache:
        try:
            built = [datum_feature(**s) for s in specs]
            cache[name] = datum_frame(*built)
        except GmpcError as exc:
            raise where.fail(key, f"datum reference frame {name}: {exc}") from None
    return cache[name]


def _nominal(t: Table, base: Path):
    value = t.raw("nominal")
    if isinstance(value, str):
        return str(base / value)
    n = t.table("nominal")
    kind = n.choice("type", ("plane", "cylinder", "sphere"))
    if kind == "plane":
        out = NominalPlane(n.vector("point", 3), n.vector("normal", 3))
    elif kind == "cylinder":
        out = NominalCylinder(n.vector("point", 3), n.vector("axis", 3),
                              n.real("radius", positive=True),
                              internal=n.boolean("internal", default=False))
    else:
        out = NominalSphere(n.vector("center", 3), n.real("radius", positive=True),
                            internal=n.boolean("internal", default=False))
    n.close()
    return out


def _pattern(t: Table, features: dict, frame: DatumFrame,
             common: dict) -> list[tuple[str, ToleranceResult]]:
    """A position callout on a pattern: ``features = [...]``, ``nominals = [...]``."""
    names = t.raw("features")
    if not (isinstance(names, list) and len(names) >= 2
            and all(isinstance(n, str) and n in features for n in names)):
        raise t.fail("features", f"must name two or more features of [features] (defined: "
                                 f"{', '.join(features)}), got {names!r}.")
    if len(set(names)) != len(names):
        raise t.fail("features", f"names a feature twice: {names!r}.")
    kinds = {features[n][0] for n in names}
    if len(kinds) != 1 or not kinds <= {"hole", "shaft"}:
        raise t.fail("features", "a pattern's features must be all holes or all shafts, "
                                 f"got {', '.join(sorted(kinds))}.")
    noms = t.raw("nominals")
    if not isinstance(noms, list) or len(noms) != len(names):
        raise t.fail("nominals", f"must give one true position per feature ({len(names)}), "
                                 f"got {noms!r}.")
    noms = [t.vector_value(n, f"{t.where('nominals')}[{i}]", (2, 3))
            for i, n in enumerate(noms)]
    if isinstance(common["tolerance"], tuple):
        raise t.fail("tolerance", "must be one diameter for a pattern.")
    res = position_pattern(
        [features[n][1] for n in names], frame, nominals=noms, feature=kinds.pop(),
        modifier=t.choice("modifier", ("mmc", "lmc")).upper() if t.has("modifier") else None,
        size_limits=t.vector("size", 2, default=None),
        axis=t.choice("axis", ("median_line", "least_squares", "mating"),
                      default="median_line"), **common)
    return list(zip(names, res.results, strict=True))


def _evaluate(t: Table, kind: str, features: dict, datums: dict, cache: dict,
              base: Path) -> list[tuple[str, ToleranceResult]]:
    """The callout's rows: (toleranced feature, result), several for a pattern."""
    refs = t.raw("datums", [])
    if not isinstance(refs, list) or not all(isinstance(r, str) for r in refs):
        raise t.fail("datums", f"must be an array of datum letters such as [\"A\", "
                               f"\"B(M)\"], got {refs!r}.")
    common: dict[str, Any] = {
        "uncertainty": t.real("uncertainty", default=None, nonnegative=True),
        "coverage_factor": t.real("coverage_factor", default=2.0, positive=True)}
    if kind == "position" and t.has("tolerance") and isinstance(t.raw("tolerance"), list):
        common["tolerance"] = tuple(t.real_list("tolerance"))
    else:
        common["tolerance"] = t.real("tolerance", positive=True)
    needs = {"position": (1, 3), "profile_surface": (0, 3), "profile_line": (0, 3),
             **dict.fromkeys(_ORIENTATION, (1, 2))}.get(kind, (1, 1))
    if not needs[0] <= len(refs) <= needs[1]:
        want = ("one datum" if needs == (1, 1) else
                f"{needs[0]} to {needs[1]} datums")
        raise t.fail("datums", f"{kind} takes {want} here, got {len(refs)}.")
    frame = _frame_for(refs, datums, cache, t, "datums") if refs else None
    if kind == "position" and t.has("features"):
        return _pattern(t, features, frame, common)
    feat = t.choice("feature", tuple(features))
    return [(feat, _evaluate_one(t, kind, feat, features, frame, common, base))]


def _evaluate_one(t: Table, kind: str, feat: str, features: dict, frame: Any,
                  common: dict, base: Path) -> ToleranceResult:
    fkind, pts = features[feat]
    if kind in _ORIENTATION:
        extra = {"feature": fkind, "diameter": t.boolean("diameter", default=False),
                 "axis": t.choice("axis", ("median_line", "least_squares"),
                                  default="median_line")}
        if kind == "angularity":
            extra["angle"] = t.angle("angle")
        if len(frame.labels) == 2:
            # A|B: the second datum fixes the zone's turn about the first.
            extra["secondary"] = frame[frame.labels[1]]
        return _ORIENTATION[kind](pts, frame[frame.labels[0]], **extra, **common)
    if kind == "position":
        return position(
            pts, frame, nominal=t.vector("nominal", (2, 3)), feature=fkind,
            diameter=t.boolean("diameter", default=True),
            nominal_axis=t.vector("nominal_axis", 3, default=None),
            nominal_normal=t.vector("nominal_normal", 3, default=None),
            modifier=t.choice("modifier", ("mmc", "lmc")).upper()
            if t.has("modifier") else None,
            size_limits=t.vector("size", 2, default=None),
            axis=t.choice("axis", ("median_line", "least_squares", "mating"),
                          default="median_line"), **common)
    if kind in ("coaxiality", "concentricity"):
        datum = frame[frame.labels[0]]
        if kind == "coaxiality":
            return coaxiality(pts, datum, feature=fkind, **common)
        return concentricity(pts, datum, **common)
    if kind == "symmetry":
        other = t.choice("opposite", tuple(features))
        return symmetry(pts, frame[frame.labels[0]], opposite=features[other][1], **common)
    nominal = _nominal(t, base)
    if kind == "profile_surface":
        return profile_surface(pts, nominal, frame=frame,
                               best_fit_zone=t.boolean("best_fit", default=True), **common)
    return profile_line(pts, nominal, frame=frame,
                        section_normal=t.vector("section_normal", 3), **common)


def callout_inputs(path: str | Path) -> list[Path]:
    """The point and mesh files a GD&T file names (for the never-over-an-input check).

    A file that cannot be parsed names none here; :func:`evaluate_callouts` reports it.
    """
    p = Path(path)
    try:
        data = load_toml(p)
    except (ConfigError, OSError):
        return []
    out = []
    feats = data.get("features")
    for f in feats.values() if isinstance(feats, dict) else ():
        if isinstance(f, dict) and isinstance(f.get("file"), str):
            out.append(p.parent / f["file"])
    calls = data.get("callouts")
    for c in calls if isinstance(calls, list) else ():
        if isinstance(c, dict) and isinstance(c.get("nominal"), str):
            out.append(p.parent / c["nominal"])
    return out


def evaluate_callouts(path: str | Path) -> CalloutReport:
    """Evaluate every callout of a GD&T file (TOML; see docs/gdt.md).

    Parameters
    ----------
    path : path-like
        The file.

    Returns
    -------
    CalloutReport
    """
    p = Path(path)
    if not p.is_file():
        raise ConfigError("no such file.", path=str(p))
    top = Table(load_toml(p, kind="gdt"), path=str(p), key="", rng=np.random.default_rng(0))
    units = top.string("units", default="mm")
    description = top.string("description", default="")
    base = p.parent
    features = _read_features(top, base)
    datums = _read_datums(top, features)
    cache: dict[str, DatumFrame] = {}
    names, results, used, which = [], [], {}, {}
    calls = top.tables("callouts")
    if not calls:
        raise top.fail("callouts", "must list at least one callout ([[callouts]]).")
    for i, t in enumerate(calls):
        name = t.string("name", default=f"FCF{i + 1}")
        if name in names:
            raise t.fail("name", f"{name!r} names another callout too.")
        kind = t.choice("type", CHARACTERISTICS)
        try:
            rows = _evaluate(t, kind, features, datums, cache, base)
        except ConfigError:
            raise
        except GmpcError as exc:
            raise t.error(f"{exc}", key=t.key) from None
        t.close()
        for feat, res in rows:
            # A pattern gives a row per feature, NAME/FEATURE.
            row = name if len(rows) == 1 else f"{name}/{feat}"
            if row in names:
                raise t.fail("name", f"{row!r} names another callout too.")
            names.append(row)
            results.append(res)
            used[row] = features[feat][1]
            which[row] = feat
    top.close()
    return CalloutReport(source=str(p), units=units, description=description,
                         names=tuple(names), results=tuple(results), frames=dict(cache),
                         features=which, points=used)


def format_report(report: CalloutReport) -> str:
    """The table printed by ``gmpc gdt``."""
    def fmt(x):
        return "-" if x is None else f"{x:.6g}"

    counts = {v: sum(r.verdict == v for r in report.results)
              for v in ("conformance_proven", "not_proven", "nonconformance_proven")}
    head = (f"gmpc gdt {report.source}: {len(report.results)} callouts, "
            f"{counts['conformance_proven']} conforming, "
            f"{counts['nonconformance_proven']} nonconforming, "
            f"{counts['not_proven']} not proven")
    rows = [("name", "characteristic", "feature", "datums", "value", "tolerance", "bonus",
             "allowed", "verdict")]
    words = {"conformance_proven": "conforms", "nonconformance_proven": "NONCONFORMING",
             "not_proven": "not proven"}
    for name, r in zip(report.names, report.results, strict=True):
        extra = r.bonus + r.datum_shift
        rows.append((name, r.characteristic, r.feature, "|".join(r.datums) or "-",
                     fmt(r.value), fmt(r.tolerance), "-" if extra == 0 else fmt(extra),
                     fmt(r.allowed), words.get(r.verdict, "-")))
    widths = [max(len(row[k]) for row in rows) for k in range(len(rows[0]))]
    lines = [head, ""]
    for row in rows:
        lines.append("  " + "  ".join(c.ljust(w) for c, w in zip(row, widths, strict=True))
                     .rstrip())
    lines.append("")
    lines.append(f"  lengths in {report.units}; verdicts by ISO 14253-1 with each callout's "
                 "uncertainty (0 when none is given)")
    return "\n".join(lines)

