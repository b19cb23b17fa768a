"""Bores and bosses inspected in several sections: a design's ``kind = "cylinder"``.

A cylinder is a bore or boss probed in ``depths = [d1, d2, ...]`` (two or more
horizontal sections, ``points`` each, laid out as a circle's), evaluated as one
surface with the 3-D fits: ``cylindricity`` by the feature's criterion (ISO 1101's
minimum zone by default), ``diameter`` by its size criterion (least squares, ISO 14405
GG, by default; or the maximum inscribed (GX) cylinder of a bore, the minimum
circumscribed (GN) one of a boss), whose nominal is the design's diameter at the middle
of the inspected length. Its axis carries the callouts (see ``docs/design-file.md``):

- ``perpendicularity = { tolerance, datum }``, ``datum`` an inspected top plane: the
  derived axis (ISO 1101's extracted median line: the least-squares centres of the
  sections) within a cylinder of diameter t square to A, where A is the top's
  associated plane (ISO 5459: tangent outside the material, from the plane's points);
- ``parallelism = { tolerance, datum }`` and ``coaxiality = { tolerance, datum }``,
  ``datum`` another inspected cylinder, whose axis is its least-squares cylinder's
  (ISO 5459's common alternative to the inscribed or circumscribed cylinder; see
  :func:`_axis_datum` for why); for coaxiality it must share the design centre (a
  counterbore and its bore).

The same functions give the measured values (from the probed sections) and the true
ones (from the part's dense true sections, at the same depths).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["CYLINDER_CALLOUTS", "MAX_SECTIONS", "round_wall", "cylinder_geometry",
           "check_cylinder_callout", "stack_sections", "evaluate_cylinder",
           "cylinder_callouts", "true_sections", "cylinder_plan_points", "tilt_axes"]

CYLINDER_CALLOUTS = ("perpendicularity", "parallelism", "coaxiality")
MAX_SECTIONS = 9
# Samples per true section. The minimum-zone cylinder certifies its optimum globally,
# which costs about 0.9 s on 2 x 360 points; 240 keep the truth within about 1e-7 of
# the continuous section for the lobes of a casting while keeping a lot's parts quick.
_DENSE = 240


def round_wall(f: dict, ftype: str) -> tuple[np.ndarray, float, float, float, float]:
    """(centre, radius at the top, taper (radians), z of the top, wall length)."""
    center = np.asarray(f["center"], dtype=float)
    taper = math.radians(float(f.get("taper", 0.0)))
    if ftype == "bore":
        top, length = float(f.get("top", 0.0)), float(f["depth"])
    else:
        length = float(f["height"])
        top = float(f.get("base", 0.0)) + length
    return center, float(f["radius"]), taper, top, length


def cylinder_geometry(t, f: dict, ftype: str, probe_r: float) -> dict:
    """The geometry of a ``kind = "cylinder"`` entry, its ``depths`` checked."""
    if t.has("depth"):
        raise t.fail("depth", "is one section's depth; a cylinder takes depths = [d1, d2, "
                     "...], two or more sections.")
    raw = t.raw("depths")
    if not (isinstance(raw, list) and all(isinstance(d, (int, float))
                                          and not isinstance(d, bool) for d in raw)):
        raise t.fail("depths", f"must be a list of section depths (numbers), got {raw!r}.")
    if not 2 <= len(raw) <= MAX_SECTIONS:
        raise t.fail("depths", f"must list 2 to {MAX_SECTIONS} sections, got {len(raw)}: "
                     "one section measures no axis (inspect it as kind = \"circle\").")
    if not t.has("points"):
        raise t.fail("points", "is required for a cylinder: the number of points in each "
                     "section (no defect is planned on a cylinder to set it).")
    center, r0, taper, top, length = round_wall(f, ftype)
    depths = [float(d) for d in raw]
    for d in depths:
        if not probe_r < d < length - probe_r:
            raise t.fail("depths", f"must each lie between the probe radius ({probe_r:g}) "
                         f"and the wall's length less it ({length - probe_r:g}), got {d:g}.")
    if any(b <= a for a, b in zip(depths, depths[1:], strict=False)):
        raise t.fail("depths", f"must increase (from the mouth down), got {raw!r}.")
    inner = ftype == "bore"
    # The simulator's wall: rho = r0 + k h, h <= 0 the height above the top.
    k = math.tan(taper) * (1.0 if inner else -1.0)
    mid = 0.5 * (depths[0] + depths[-1])
    return {"center": center, "radius": r0 - k * mid, "top_radius": r0, "k": k,
            "top": top, "inner": inner, "depth": depths[0], "depths": tuple(depths),
            "length": depths[-1] - depths[0],
            "sections": tuple({"z": top - d, "radius": r0 - k * d} for d in depths)}


def check_cylinder_callout(t, f, q: str, spec: dict, features: dict) -> None:
    """The datum of a cylinder's callout `q`: the top plane, or another cylinder."""
    key = f"{t.where(q)}.datum"
    ref = spec["datum"]
    if ref == f.name:
        raise t.error(f"names the toleranced cylinder {ref!r} itself; the datum is another "
                      "inspected feature.", key=key)
    g = features.get(ref)
    if q == "perpendicularity":
        planes = ", ".join(k for k, h in features.items() if h.kind == "plane") or "none"
        if g is None or g.kind != "plane" or g.face != "top":
            raise t.error(f"names {ref!r}, which is not the inspected top plane (datum A, "
                          f"square to the axis; the planes: {planes}).", key=key)
        return
    cylinders = ", ".join(k for k, h in features.items()
                          if h.kind == "cylinder" and k != f.name) or "none"
    if g is None or g.kind != "cylinder":
        why = (": a circle is one section and has no measured axis; inspect it as kind = "
               "\"cylinder\"" if g is not None and g.kind == "circle" else "")
        raise t.error(f"names {ref!r}, which is not another inspected cylinder (the "
                      f"cylinders: {cylinders}){why}.", key=key)
    if q == "coaxiality":
        a = np.asarray(f.geometry["center"], dtype=float)[:2]
        b = np.asarray(g.geometry["center"], dtype=float)[:2]
        if float(np.hypot(*(a - b))) > 1e-9 * max(1.0, float(np.abs(a).max())):
            raise t.error(f"names {ref!r}, centred at ({b[0]:g}, {b[1]:g}), but {f.name!r} "
                          f"is centred at ({a[0]:g}, {a[1]:g}): coaxiality needs two "
                          "cylinders on one design axis.", key=key)


def stack_sections(points: dict) -> tuple[np.ndarray, np.ndarray]:
    """(n, 3) points of the sections ``{"1": ..., "2": ...}`` and each one's section."""
    keys = sorted(points, key=int)
    pts = np.vstack([np.asarray(points[k], dtype=float)[:, :3] for k in keys])
    labels = np.concatenate([np.full(len(points[k]), i) for i, k in enumerate(keys)])
    return pts, labels


def evaluate_cylinder(f, points: dict) -> dict[str, float]:
    """Cylindricity and diameter of a cylinder from its sections' (n, 3) points."""
    from ..geometry import fit_cylinder

    wanted = {c.quantity for c in f.characteristics}
    pts, _ = stack_sections(points)
    out: dict[str, float] = {}
    if "cylindricity" in wanted:
        out["cylindricity"] = float(fit_cylinder(pts, method=f.criterion).form_error)
    if "diameter" in wanted:
        out["diameter"] = 2.0 * float(fit_cylinder(pts, method=f.size_criterion).radius)
    return out


def _axis_datum(f, points: dict):
    """A cylinder's datum axis: its least-squares cylinder's axis.

    ISO 5459's default for a bore is the maximum inscribed cylinder (a boss's the
    minimum circumscribed one), and least squares its common alternative. The
    inscribed cylinder of a short lobed bore is ill-conditioned: on the dense true
    sections of cast_bore_cylinders.toml's bore the solver failed 15 times in 30 (3 in
    30 at 60 points a section), so a plan's truth could not rely on it.
    """
    from ..gdt import datum_feature, datum_frame

    pts, _ = stack_sections(points)
    spec = datum_feature(pts, label="A", feature="hole" if f.geometry["inner"] else "shaft",
                         method="least_squares", axis=[0.0, 0.0, 1.0])
    return datum_frame(spec).A


def _top_datum(points) -> object:
    """The top face's datum plane: tangent to its high points, outside the material."""
    from ..gdt import datum_feature, datum_frame

    spec = datum_feature(np.asarray(points, dtype=float), label="A",
                         outward=[0.0, 0.0, 1.0])
    return datum_frame(spec).A


def cylinder_callouts(design, f, points: dict) -> dict[str, float]:
    """The value of every callout of cylinder `f`: ``"NAME.quantity"`` to its value."""
    from .. import gdt

    pts, labels = stack_sections(points[f.name])
    feature = "hole" if f.geometry["inner"] else "shaft"
    out = {}
    for q, spec in f.geometry.get("callouts", {}).items():
        ref = spec["datum"]
        if q == "perpendicularity":
            res = gdt.perpendicularity(pts, _top_datum(points[ref]), feature=feature,
                                       diameter=True, sections=labels)
        else:
            datum = _axis_datum(design.feature(ref), points[ref])
            if q == "parallelism":
                res = gdt.parallelism(pts, datum, feature=feature, diameter=True,
                                      sections=labels)
            else:
                res = gdt.coaxiality(pts, datum, feature=feature, sections=labels)
        out[f"{f.name}.{q}"] = float(res.value)
    return out


def tilt_axes(tilt: tuple[float, float]) -> np.ndarray:
    """The local axes (columns) of a round feature tilted about x, then y (radians).

    The simulator's convention (``tilt`` of a bore or boss in ``docs/simulator.md``).
    """
    ax, ay = tilt
    cx, sx, cy, sy = math.cos(ax), math.sin(ax), math.cos(ay), math.sin(ay)
    rx = np.array([[1.0, 0.0, 0.0], [0.0, cx, -sx], [0.0, sx, cx]])
    ry = np.array([[cy, 0.0, sy], [0.0, 1.0, 0.0], [-sy, 0.0, cy]])
    return ry @ rx


def true_sections(f, sd, *, dense: int = _DENSE) -> dict[str, np.ndarray]:
    """The part's true wall in each inspected section (horizontal, at its depth).

    `sd` is the surface's draw: its radius change, lobes, centre shift and tilt. A
    tilted wall's section is found exactly: along each local angle theta the wall's
    height h solves z(h, theta) = top - depth, which is linear in h.
    """
    g = f.geometry
    rot = tilt_axes(getattr(sd, "tilt", (0.0, 0.0)))
    q = np.array([g["center"][0] + sd.shift[0], g["center"][1] + sd.shift[1], g["top"]])
    th = np.linspace(0.0, 2 * math.pi, dense, endpoint=False)
    k = g["k"]
    # The simulator offsets the form along the wall's normal: radially, times sqrt(1+k^2).
    rho0 = g["top_radius"] + sd.size + np.zeros_like(th)
    for order, a, ph in sd.lobes:
        rho0 += math.sqrt(1.0 + k * k) * a * np.cos(order * th + ph)
    c = rot[2, 0] * np.cos(th) + rot[2, 1] * np.sin(th)
    out = {}
    for i, d in enumerate(g["depths"], start=1):
        h = (-d - rho0 * c) / (rot[2, 2] + k * c)
        rho = rho0 + k * h
        local = np.column_stack([rho * np.cos(th), rho * np.sin(th), h])
        out[str(i)] = q + local @ rot.T
    return out


def cylinder_plan_points(design, f, n: int) -> dict:
    """The planned points of `n` hits per section: as a circle's, in every section."""
    from ..planning import arc_angles

    g = f.geometry
    theta = arc_angles(n, layout=f.layout, rng=design.seed)
    e = np.column_stack([np.cos(theta), np.sin(theta), np.zeros(n)])
    pts, labels = [], []
    for i, s in enumerate(g["sections"], start=1):
        pts.append(np.column_stack([g["center"][0] + s["radius"] * e[:, 0],
                                    g["center"][1] + s["radius"] * e[:, 1],
                                    np.full(n, s["z"])]))
        labels += [str(i)] * n
    app = e if g["inner"] else -e
    return {"points": np.vstack(pts), "approaches": np.vstack([app] * len(pts)),
            "edges": tuple(labels)}
