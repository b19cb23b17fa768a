"""Parts from the process model, their true geometry, and the evaluation of features.

Each part is drawn explicitly: every inspected surface gets its size change, squareness
and lobes from ``[process.surfaces]``, and with probability beta the part gets one
defect of the smallest size on one feature (chosen by the defects' shares), placed
uniformly where it lies wholly on the feature. The draws are written as plain numbers
into a copy of the design's run-file part, so the simulated CMM measures exactly that
part, and the part's true characteristics follow from the same numbers: each is the
design's evaluation (criterion) applied to the true surface, sampled densely with no
measurement error (the ISO 17450 perfect verification operator, approximated).
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import DegenerateGeometryError
from ..geometry import evaluate_rectangle, fit_circle, fit_line, fit_plane
from ._design import Design, InspectFeature
from ._design_cylinders import evaluate_cylinder, true_sections
from ._design_planes import is_side_plane, side_face_polygon, true_side_plane
from ._gdt import callout_values

__all__ = ["PartDraw", "draw_part", "evaluate_feature", "edge_frames", "operator_entries"]

_FACE_CENTRE_NORMAL = {
    # face: (centre in x-y as a function of (L, W), outward normal, u direction, u origin)
    "front": (lambda L, W: (L / 2, 0.0), (0.0, -1.0), (1.0, 0.0), lambda L, W: (0.0, 0.0)),
    "back": (lambda L, W: (L / 2, W), (0.0, 1.0), (1.0, 0.0), lambda L, W: (0.0, W)),
    "left": (lambda L, W: (0.0, W / 2), (-1.0, 0.0), (0.0, 1.0), lambda L, W: (0.0, 0.0)),
    "right": (lambda L, W: (L, W / 2), (1.0, 0.0), (0.0, 1.0), lambda L, W: (L, 0.0)),
}
_DENSE = 720
# Samples across a defect, and on both sides of its edges, so that the true zone sees the
# step: points 2e-7 of the half width apart bound the zone to about 1e-7 of the depth.
_EDGE = np.concatenate([np.linspace(-0.999, 0.999, 9), [-1 - 1e-7, -1 + 1e-7, 1 - 1e-7,
                                                         1 + 1e-7]])


def edge_frames(length: float, width: float) -> dict:
    """Per side face: (centre, outward normal, u direction, u origin, extent along u)."""
    out = {}
    for face, (c, n, u, o) in _FACE_CENTRE_NORMAL.items():
        extent = length if face in ("front", "back") else width
        out[face] = (np.array(c(length, width)), np.array(n), np.array(u),
                     np.array(o(length, width)), extent)
    return out


@dataclass
class SurfaceDraw:
    """The deviations drawn for one surface of one part."""

    size: float = 0.0
    squareness: float = 0.0  # radians
    lobes: list = field(default_factory=list)  # (order, amplitude, phase radians)
    roughness: float = 0.0
    defect: tuple | None = None  # circle: (centre rad, half rad); face: (u, v, radius)
    depth: float = 0.0
    shift: tuple[float, float] = (0.0, 0.0)  # a round feature's centre moved (x, y)
    tilt: tuple[float, float] = (0.0, 0.0)  # its axis turned about x, then y (radians)
    taper: float = 0.0  # radians, a side face turned about its top edge


@dataclass
class PartDraw:
    """One part from the process.

    Attributes
    ----------
    data : dict
        Its run file (the design's part with the deviations written in).
    surfaces : dict of str to SurfaceDraw
        What was drawn for each inspected surface.
    defect : str or None
        The feature that carries the part's defect, if any.
    truth : dict of str to float
        The true value of every characteristic (``FEATURE.quantity``).
    conforming : bool
        Whether every true value lies within its limits.
    """

    data: dict
    surfaces: dict
    defect: str | None
    truth: dict
    conforming: bool
    nonconforming: tuple[str, ...] = ()


def operator_entries(design: Design) -> dict:
    """Where the simulated operator takes the generated program's alignment hits."""
    d = design.datum
    return {"TOP": {"feature": d, "face": "top"}, "FORX": {"feature": d, "face": "front"},
            "FORY": {"feature": d, "face": "left"}}


def draw_part(design: Design, rng: np.random.Generator, *, defect: bool | None = None,
              mean: bool = False) -> PartDraw:
    """Draw one part from the design's process model.

    Parameters
    ----------
    design : Design
        The design.
    rng : numpy.random.Generator
        The part's random stream.
    defect : bool, optional
        None: a defect with probability beta; True: always one; False: none.
    mean : bool
        Sizes and lobe amplitudes at their means (the phases are still drawn): the
        representative part of the plan and of the generated sidecar.
    """
    surfaces: dict[str, SurfaceDraw] = {}
    for f in design.inspect:
        for s in f.surfaces:
            if s in surfaces:
                continue
            proc = design.surfaces.get(s)
            sd = SurfaceDraw()
            if proc is not None:
                sd.size = proc.size.value if mean else proc.size.draw(rng)
                sd.squareness = proc.squareness.value if mean else proc.squareness.draw(rng)
                sd.taper = proc.taper.value if mean else proc.taper.draw(rng)
                sd.shift = tuple(d.value if mean else d.draw(rng) for d in proc.shift)
                if any(d.value or d.std for d in proc.tilt):  # keeps older streams as they were
                    sd.tilt = tuple(d.value if mean else d.draw(rng) for d in proc.tilt)
                for lb in proc.lobes:
                    amp = lb.amplitude.value if mean else lb.amplitude.draw(rng)
                    ph = float(rng.uniform(0.0, 2 * math.pi)) if lb.phase is None else lb.phase
                    sd.lobes.append((lb.order, amp, ph))
                sd.roughness = proc.roughness
            surfaces[s] = sd
    which = None
    if design.defects and defect is not False:
        has = defect is True or float(rng.random()) < design.defect_rate
        if has:
            shares = np.array([d.share for d in design.defects])
            which = design.defects[int(rng.choice(len(shares), p=shares / shares.sum()))]
            _place_defect(design, which, surfaces, rng)
    data = _write_part(design, surfaces)
    true = {f.name: true_points(design, f, surfaces) for f in design.inspect}
    values = callout_values(design, true, edge_frames=edge_frames)
    for f in design.inspect:
        for q, v in evaluate_feature(f, true[f.name]).items():
            values[f"{f.name}.{q}"] = v
    truth = {}
    bad = []
    for f in design.inspect:
        for c in f.characteristics:
            v = values[c.name]
            truth[c.name] = v
            if (c.lower is not None and v < c.lower) or (c.upper is not None and v > c.upper):
                bad.append(c.name)
    return PartDraw(data=data, surfaces=surfaces,
                    defect=None if which is None else which.inspect, truth=truth,
                    conforming=not bad, nonconforming=tuple(bad))


def _place_defect(design: Design, spec, surfaces: dict, rng: np.random.Generator) -> None:
    f = design.feature(spec.inspect)
    sd = surfaces[f.surface]
    sd.depth = spec.depth
    if f.kind == "circle":
        sd.defect = (float(rng.uniform(0.0, 2 * math.pi)), math.radians(spec.size) / 2)
    elif f.kind == "line":
        extent = edge_frames(f.geometry["length"], f.geometry["width"])[f.face][4]
        w = spec.size
        sd.defect = (float(rng.uniform(w / 2, extent - w / 2)), f.geometry["depth"], w / 2)
    else:
        import shapely

        r = spec.size / 2
        face = side_face_polygon(f, edge_frames) if is_side_plane(f) else face_polygon(f)
        region = face.buffer(-r, quad_segs=32)
        if region.is_empty:
            from ..errors import ConfigError

            raise ConfigError(f"the defect of diameter {spec.size:g} does not fit on the "
                              "face.", path=None if design.path is None else str(design.path),
                              key=spec.key)
        x0, y0, x1, y1 = region.bounds
        while True:  # uniform in the region by rejection
            x, y = rng.uniform(x0, x1), rng.uniform(y0, y1)
            if shapely.intersects_xy(region, x, y):
                break
        sd.defect = (float(x), float(y), r)


def face_polygon(f: InspectFeature):
    """The top face of a plane feature as a shapely polygon (bores cut as holes)."""
    from shapely.geometry import Point, box

    g = f.geometry
    face = box(0.0, 0.0, g["length"], g["width"])
    for x, y, r in g.get("holes", ()):
        face = face.difference(Point(x, y).buffer(r, quad_segs=64))
    return face


def _write_part(design: Design, surfaces: dict) -> dict:
    data = copy.deepcopy(design.part)
    by_name = {f["name"]: f for f in data["features"]}
    for key, sd in surfaces.items():
        fname, _, face = key.partition(".")
        feat = by_name[fname]
        entry: dict = {}
        if sd.lobes:
            entry["lobes"] = [{"order": k, "amplitude": a, "phase": math.degrees(p)}
                              for k, a, p in sd.lobes]
        if sd.roughness:
            entry["roughness"] = sd.roughness
        if not face:  # a bore or a boss
            feat["radius"] = float(feat["radius"]) + sd.size
            if any(sd.shift):
                centre = [float(c) for c in feat["center"]]
                centre[0] += sd.shift[0]
                centre[1] += sd.shift[1]
                feat["center"] = centre
            if any(sd.tilt):
                feat["tilt"] = [math.degrees(a) for a in sd.tilt]
            if sd.defect is not None:
                entry["defects"] = [{"angle": math.degrees(2 * sd.defect[1]),
                                     "depth": sd.depth, "profile": "flat",
                                     "at": math.degrees(sd.defect[0])}]
            feat.update(entry)
            continue
        if sd.size:
            entry["offset"] = sd.size
        if sd.squareness:
            entry["squareness"] = math.degrees(sd.squareness)
        if sd.taper:
            entry["taper"] = math.degrees(sd.taper)
        if sd.defect is not None:
            u, v, r = sd.defect
            entry["defects"] = [{"width": 2 * r, "depth": sd.depth, "profile": "flat",
                                 "at": [u, v]}]
        if entry:
            feat.setdefault("faces", {}).setdefault(face, {}).update(entry)
    ops = data.setdefault("operator", {})
    for label, spec in operator_entries(design).items():
        if not any(k.upper() == label for k in ops):
            ops[label] = spec
    return data


# ----------------------------------------------------------------------------------
# True surfaces


def _face_profile(sd: SurfaceDraw, u: np.ndarray, extent: float) -> np.ndarray:
    d = np.zeros_like(u)
    for k, a, ph in sd.lobes:
        d += a * np.cos(2 * math.pi * k * u / extent + ph)
    return d


def _true_edge(f: InspectFeature, face: str, sd: SurfaceDraw) -> np.ndarray:
    """Dense points of a side face's line at the feature's depth (part x-y)."""
    g = f.geometry
    c, n0, t0, org, extent = edge_frames(g["length"], g["width"])[face]
    cs, sn = math.cos(sd.squareness), math.sin(sd.squareness)
    rot = np.array([[cs, -sn], [sn, cs]])
    n, t = rot @ n0, rot @ t0
    p = c + sd.size * n
    u = np.linspace(0.0, extent, _DENSE + 1)
    if sd.defect is not None:
        uc, _, r = sd.defect
        u = np.union1d(u, np.clip(uc + r * _EDGE, 0.0, extent))
    lam = (u - float((p - org) @ t0)) / float(t @ t0)
    foot = p[None, :] + lam[:, None] * t[None, :]
    d = _face_profile(sd, u, extent)
    if sd.defect is not None:
        uc, _, r = sd.defect
        d -= sd.depth * (np.abs(u - uc) < r)
    return foot + d[:, None] * n[None, :]


def true_points(design: Design, f: InspectFeature, surfaces: dict):
    """The true surface of feature `f`, densely sampled (what `evaluate_feature` takes)."""
    g = f.geometry
    if f.kind == "cylinder":
        return true_sections(f, surfaces[f.surface])
    if f.kind == "circle":
        sd = surfaces[f.surface]
        th = np.linspace(0.0, 2 * math.pi, _DENSE, endpoint=False)
        if sd.defect is not None:
            c, h = sd.defect
            th = np.union1d(th, np.mod(c + h * _EDGE, 2 * math.pi))
        r = g["radius"] + sd.size + np.zeros_like(th)
        for k, a, ph in sd.lobes:
            r += a * np.cos(k * th + ph)
        if sd.defect is not None:
            c, h = sd.defect
            gap = np.remainder(th - c + math.pi, 2 * math.pi) - math.pi
            r += (1.0 if g["inner"] else -1.0) * sd.depth * (np.abs(gap) < h)
        centre = g["center"] + np.asarray(sd.shift)
        return centre[None, :] + r[:, None] * np.column_stack([np.cos(th), np.sin(th)])
    if f.kind == "line":
        return _true_edge(f, f.face, surfaces[f.surface])
    if f.kind == "rectangle":
        return {face: _true_edge(f, face, surfaces[f"{f.part_feature}.{face}"])
                for face in ("front", "left", "back", "right")}
    sd = surfaces[f.surface]
    if is_side_plane(f):
        return true_side_plane(f, sd, edge_frames, _face_profile)
    x, y = np.meshgrid(np.linspace(0.0, g["length"], 61), np.linspace(0.0, g["width"], 43))
    x, y = x.ravel(), y.ravel()
    if sd.defect is not None:
        u, v, r = sd.defect
        ang = np.linspace(0.0, 2 * math.pi, 8, endpoint=False)
        ring = np.concatenate([np.full(8, 0.9), np.full(8, 1.01)]) * r
        ang = np.tile(ang, 2)
        x = np.concatenate([x, [u], u + ring * np.cos(ang)])
        y = np.concatenate([y, [v], v + ring * np.sin(ang)])
    keep = np.ones(x.shape, dtype=bool)
    for hx, hy, hr in g.get("holes", ()):
        keep &= np.hypot(x - hx, y - hy) > hr
    x, y = x[keep], y[keep]
    z = _face_profile(sd, x, g["length"])
    if sd.defect is not None:
        u, v, r = sd.defect
        z -= sd.depth * (np.hypot(x - u, y - v) < r)
    return np.column_stack([x, y, z])


def evaluate_feature(f: InspectFeature, points) -> dict[str, float]:
    """The values of a feature's characteristics from its points.

    Circles and lines take (n, 2) points in the part's x-y plane, planes (n, 3) points,
    cylinders a mapping of section numbers (``"1"``, ``"2"``, ...) to (n, 3) points,
    rectangles a mapping of ``front``, ``left``, ``back`` and ``right`` to (n, 2) edge
    points. Form is evaluated by the feature's criterion, size by its size criterion;
    angles are degrees.
    """
    if f.kind == "cylinder":
        return evaluate_cylinder(f, points)
    wanted = {c.quantity for c in f.characteristics}
    out: dict[str, float] = {}
    if f.kind == "circle":
        pts = np.asarray(points, dtype=float)[:, :2]
        if "roundness" in wanted:
            out["roundness"] = float(fit_circle(pts, method=f.criterion).form_error)
        if "diameter" in wanted:
            out["diameter"] = 2.0 * float(fit_circle(pts, method=f.size_criterion).radius)
    elif f.kind == "line":
        pts = np.asarray(points, dtype=float)[:, :2]
        out["straightness"] = float(fit_line(pts, method=f.criterion).form_error)
    elif f.kind == "plane":
        pts = np.asarray(points, dtype=float)
        try:
            fit = fit_plane(pts, method=f.criterion)
        except DegenerateGeometryError:
            # A face whose form varies along one direction only (lobes, no defect) has a
            # family of minimum zones; the LP finds the common width.
            fit = fit_plane(pts, method=f.criterion, algorithm="lp")
        out["flatness"] = float(fit.form_error)
    else:
        edges = {k: np.asarray(v, dtype=float)[:, :2] for k, v in points.items()}
        lines = {k: fit_line(v, method=f.criterion) for k, v in edges.items()}
        rect = evaluate_rectangle(lines["front"], lines["left"], lines["back"],
                                  lines["right"])
        out.update({"diagonal_1": float(rect.diagonal_1), "diagonal_2": float(rect.diagonal_2),
                    "sea": float(rect.sea_deg), "swa": float(rect.swa_deg)})
    return {k: v for k, v in out.items() if k in wanted}
