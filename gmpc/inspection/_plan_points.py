"""How many points each feature gets, where they go, and the hit threshold.

Step 1 of GMP/C's plan (see :mod:`._plan`): the thesis's rule, generalised by
:func:`gmpc.planning.plan_points` to lines, planes and defect depth against probe noise,
searched up where margins or edges break the planner's closed forms.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..errors import ConfigError, InvalidInputError
from ._design import Design, InspectFeature
from ._design_cylinders import cylinder_plan_points
from ._design_planes import is_side_plane, side_face_polygon, side_plane_hits, side_plane_uv
from ._process import edge_frames, face_polygon
from ._program import order_path

__all__ = ["plan_feature_points", "hit_thresholds", "target_probability", "reliability_key",
           "design_error", "describe_defect"]


def _rates(design: Design) -> dict:
    if design.accept_rate is not None:
        return {"accept_rate": design.accept_rate, "defect_rate": design.defect_rate}
    return {"target_probability": design.detection_probability}


def reliability_key(design: Design) -> str:
    return ("reliability.accept_rate" if design.accept_rate is not None
            else "reliability.detection_probability")


def design_error(design: Design, key: str, message: str) -> ConfigError:
    return ConfigError(message, path=None if design.path is None else str(design.path),
                       key=key)


def _noise(design: Design, f: InspectFeature) -> float:
    proc = design.surfaces.get(f.surface)
    rough = proc.roughness if proc is not None else 0.0
    return math.hypot(design.probe_noise, rough)


def _search(p_of, start: int, target: float, cap: int = 20_000) -> int | None:
    """Smallest n >= start with p_of(n) >= target, by doubling then bisection."""
    if p_of(start) >= target - 1e-12:
        return start
    lo, hi = start, start
    while p_of(hi) < target - 1e-12:
        lo, hi = hi, min(cap, 2 * hi)
        if lo == cap:
            return None
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if p_of(mid) >= target - 1e-12:
            hi = mid
        else:
            lo = mid
    return hi


def _planned_n(design: Design, p_of, start_of) -> int:
    """N for a face or line with margins: planning's N without them, then searched up."""
    n = _search(p_of, start_of(), target_probability(design))
    if n is None:
        raise InvalidInputError(f"no number of points up to 20000 reaches detection "
                                f"probability {target_probability(design):g}")
    return n


def _edge_positions(n: int, extent: float, margin: float) -> np.ndarray:
    return margin + (extent - 2.0 * margin) * (np.arange(n) + 0.5) / n


def _edge_points(f: InspectFeature, face: str, u: np.ndarray):
    g = f.geometry
    c, nrm, t0, org, _ = edge_frames(g["length"], g["width"])[face]
    xy = org[None, :] + u[:, None] * t0[None, :]
    pts = np.column_stack([xy, np.full(len(u), -g["depth"])])
    app = np.tile(np.array([-nrm[0], -nrm[1], 0.0]), (len(u), 1))
    return pts, app


def _face_hits(f: InspectFeature, n: int, face) -> np.ndarray:
    from ..planning import face_points

    return face_points(face, n, layout=f.layout, margin=f.margin)


def plan_feature_points(design: Design, f: InspectFeature, threshold: float | None) -> dict:
    """Number and places of the points of one feature, and their detection probability."""
    from ..planning import arc_angles, detection_probability, plan_points

    spec = design.defect_of(f.name)
    noise = _noise(design, f)
    out: dict[str, Any] = {"notes": []}
    law: dict[str, Any] = {}
    if spec is not None:
        if noise == 0.0 and spec.depth <= threshold:
            raise design_error(design, f"{spec.key}.depth",
                        f"({spec.depth:g}) does not clear the acceptance limit "
                        f"{threshold:g} of {f.name}'s form tolerance, so a hit on the "
                        "defect would not reject the part.")
        law = {"depth": spec.depth, "noise": noise, "threshold": max(threshold, 0.0)}
        if noise > 0.0 and target_probability(design) >= 1.0 and f.points is None:
            from scipy import special

            q = float(special.ndtr((spec.depth - law["threshold"]) / noise))
            if q < 1.0:
                raise design_error(design, reliability_key(design),
                            f"cannot be met for {f.name}: through the probe noise a hit on "
                            f"its smallest defect rejects the part only with probability "
                            f"{q:.4g}, so detection cannot be certain; ask for a detection "
                            "probability below 1, or a positive accept_rate.")
    g = f.geometry
    try:
        if f.kind == "circle":
            if spec is None:
                n = _need_points(design, f)
                rule = f"N = {n} (given in the design; no defect is planned for)"
                p = None
            else:
                plan = plan_points("circle", cone_angle=spec.size, layout=f.layout,
                                   n_points=f.points, **law,
                                   **({} if f.points else _rates(design)))
                n, p, rule = plan.n_points, plan.detection_probability, plan.formula
                out["notes"] += list(plan.notes)
            theta = arc_angles(n, layout=f.layout, rng=design.seed)
            e = np.column_stack([np.cos(theta), np.sin(theta), np.zeros(n)])
            pts = np.column_stack([g["center"][0] + g["radius"] * e[:, 0],
                                   g["center"][1] + g["radius"] * e[:, 1],
                                   np.full(n, g["z"])])
            out.update(points=pts, approaches=e if g["inner"] else -e, edges=())
        elif f.kind == "cylinder":
            n_section = _need_points(design, f)
            depths = ", ".join(f"{d:g}" for d in g["depths"])
            p, rule = None, (f"{n_section} points in each of {len(g['depths'])} sections "
                             f"(at depths {depths}; given in the design)")
            out.update(cylinder_plan_points(design, f, n_section))
            n = len(out["points"])
        elif f.kind == "line":
            extent = edge_frames(g["length"], g["width"])[f.face][4]
            if spec is None:
                n = _need_points(design, f)
                p, rule = None, f"N = {n} (given in the design; no defect is planned for)"
            else:
                def p_of(k: int) -> float:
                    return detection_probability(
                        "line", defect_width=spec.size, length=extent,
                        hits=_edge_positions(k, extent, f.margin), **law)
                n = f.points or _planned_n(design, p_of, lambda: plan_points(
                    "line", defect_width=spec.size, length=extent, **law,
                    **_rates(design)).n_points)
                p = p_of(n)
                rule = (f"smallest N with P(N) >= {target_probability(design):.6g}: hits at "
                        "cell centres"
                        f" of [{f.margin:g}, {extent - f.margin:g}] (margin {f.margin:g} from "
                        f"each end), P exact for a defect {spec.size:g} wide anywhere on the "
                        f"{extent:g} line; N = {n} gives P = {p:.6g}")
            u = _edge_positions(n, extent, f.margin)
            pts, app = _edge_points(f, f.face, u)
            out.update(points=pts, approaches=app, edges=())
        elif f.kind == "plane":
            side = is_side_plane(f)
            # A side face in (along, depth) coordinates; its hits lie in the band.
            face = side_face_polygon(f, edge_frames) if side else face_polygon(f)

            def hits_of(k: int) -> np.ndarray:
                return side_plane_uv(f, k, edge_frames) if side else _face_hits(f, k, face)
            if spec is None:
                n = _need_points(design, f)
                p, rule = None, f"N = {n} (given in the design; no defect is planned for)"
            else:
                area = math.pi * (spec.size / 2) ** 2

                def p_of(k: int) -> float:
                    return detection_probability("plane", defect_area=area, face=face,
                                                 hits=hits_of(k), **law)
                # Planning's closed form spreads the hits over the whole face; a side
                # face's band packs them closer, so its search starts low.
                n = f.points or _planned_n(design, p_of, (lambda: 3) if side else (
                    lambda: plan_points("plane", defect_area=area, face=face,
                                        layout=f.layout, **law,
                                        **_rates(design)).n_points))
                p = p_of(n)
                within = (f"the band {f.geometry['band'][0]:g} to "
                          f"{f.geometry['band'][1]:g} deep, " if side else "")
                rule = (f"smallest N with P(N) >= {target_probability(design):.6g}: "
                        f"{f.layout} hits kept {within}"
                        f"{f.margin:g} inside the face and its holes, P exact for a disc "
                        f"{spec.size:g} across anywhere wholly on the face; N = {n} gives "
                        f"P = {p:.6g}")
            if side:
                pts, app = side_plane_hits(f, n, edge_frames, order_path)
            else:
                xy = _face_hits(f, n, face)
                xy = xy[order_path(xy)]
                pts = np.column_stack([xy, np.zeros(len(xy))])
                app = np.tile([0.0, 0.0, -1.0], (len(xy), 1))
            out.update(points=pts, approaches=app, edges=())
        else:
            n_edge = f.points
            pts, app, edges = [], [], []
            for face in ("front", "right", "back", "left"):
                extent = edge_frames(g["length"], g["width"])[face][4]
                pe, ae = _edge_points(f, face, _edge_positions(n_edge, extent, f.margin))
                pts.append(pe)
                app.append(ae)
                edges += [face] * n_edge
            n, p = 4 * n_edge, None
            rule = f"{n_edge} points per edge (given in the design), equally spaced"
            out.update(points=np.vstack(pts), approaches=np.vstack(app), edges=tuple(edges))
    except InvalidInputError as exc:
        if isinstance(exc, ConfigError):
            raise
        raise design_error(design, reliability_key(design),
                    f"cannot be met for {f.name}: {exc}") from None
    out.update(n=n, p=p, rule=rule, spec=spec)
    return out


def target_probability(design: Design) -> float:
    if design.accept_rate is not None:
        return 1.0 - design.accept_rate / design.defect_rate if design.defect_rate else 1.0
    return float(design.detection_probability)


def _need_points(design: Design, f: InspectFeature) -> int:
    if f.points is None:
        raise design_error(design, f"{f.key}.points",
                    "is required: no [[process.defects]] entry names this feature, so "
                    "nothing else sets its number of points.")
    return f.points


def describe_defect(f: InspectFeature, spec) -> str | None:
    if spec is None:
        return None
    if f.kind == "circle":
        return f"{spec.size:g} deg of the circle, {spec.depth:g} deep"
    if f.kind == "line":
        return f"{spec.size:g} long on the line, {spec.depth:g} deep"
    return f"a disc {spec.size:g} across on the face, {spec.depth:g} deep"


def hit_thresholds(design: Design, u: dict[str, float] | None) -> dict[str, float]:
    out = {}
    for f in design.inspect:
        form = next((c for c in f.characteristics if c.form), None)
        if form is None:
            continue
        g = 0.0 if u is None else u[form.name]
        limit = form.upper - g if design.not_proven == "reject" else form.upper + g
        if limit <= 0.0:
            raise design_error(design, form.key,
                        f"the expanded uncertainty U = {g:.4g} of {form.name} leaves no "
                        f"acceptance zone inside its tolerance {form.upper:g}: measure "
                        "more precisely or widen the tolerance.")
        out[f.name] = limit
    return out
