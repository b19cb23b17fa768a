"""Planes on the datum block's side faces: reading, checking, points and values.

A ``kind = "plane"`` entry on ``block.front``, ``.back``, ``.left`` or ``.right`` is
probed horizontally from outside the material over a band of depths below the top
(``band = [from, to]``), kept ``margin`` inside the face's vertical edges, with the
plane layouts of the top (Hammersley or Halton). Besides ``flatness`` it may carry

- ``perpendicularity``, ``parallelism`` or ``angularity = { tolerance, datum, angle }``
  to one datum: the inspected top plane (datum A, associated from its own points, not
  the nominal top), or an inspected plane or line on another side face. The zone is two
  parallel planes at the basic angle to that datum alone (:func:`gmpc.perpendicularity`
  with ``feature="plane"``), free to turn about the datum's direction where the angle
  is not 0, as ISO 1101 has it for a single datum.
- ``profile = { tolerance, datums }``, profile of a surface: the face against its
  design plane in the frame A|B(|C) (:func:`gmpc.gdt.profile_surface`, the zone fixed
  by the frame). B is on the opposite face, C on an adjacent one, as for a line's
  profile; A is the inspected top plane when ``datums`` names it first, else the
  nominal top.

The face is the whole side: its true value is taken over the full length and height,
while the hits cover the band, so a taper's effect is read over the band only; the
plan's Monte Carlo study carries that difference into U with the bias. A defect
(``[[process.defects]]``) is a disc anywhere wholly on the face, and the plan counts
the band's hits that catch it with the design's probability.
"""

from __future__ import annotations

import math

import numpy as np

from .._config import Table
from ._design import SIDE_FACES, Characteristic, InspectFeature

__all__ = ["is_side_plane", "read_side_plane", "side_face_polygon", "side_plane_uv",
           "side_plane_hits", "true_side_plane",
           "read_plane_profile", "check_plane_callouts", "plane_callout_values",
           "face_axes"]

# Opposite side faces are parallel (basic angle 0); adjacent ones and the top meet a
# side face at 90 degrees.
_OPPOSITE = {frozenset(("front", "back")), frozenset(("left", "right"))}
_DOWN = np.array([0.0, 0.0, -1.0])


def is_side_plane(f: InspectFeature) -> bool:
    """Whether `f` is a plane on a side face of the datum block."""
    return f.kind == "plane" and f.face in SIDE_FACES


def read_side_plane(t: Table, geometry: dict, *, margin_default: float,
                    probe_r: float) -> None:
    """Read ``band`` (depths below the top where the hits go) into `geometry`."""
    height = geometry["height"]
    margin = t.real("margin", default=margin_default, nonnegative=True)
    lo_ok, hi_ok = margin, height - margin
    if t.has("band"):
        band = t.raw("band")
        if not (isinstance(band, list) and len(band) == 2
                and all(isinstance(b, (int, float)) and not isinstance(b, bool)
                        for b in band)):
            raise t.fail("band", f"must be [from, to], two depths below the top, got "
                         f"{band!r}.")
        lo, hi = (float(b) for b in band)
    else:
        lo, hi = lo_ok, hi_ok
    if not (max(lo_ok, probe_r) - 1e-12 <= lo < hi <= hi_ok + 1e-12):
        raise t.fail("band", f"must be depths with margin ({margin:g}) <= from < to <= the "
                     f"block's height less the margin ({hi_ok:g}), got [{lo:g}, {hi:g}].")
    geometry["band"] = (lo, hi)
    t.allow(("band",))


def face_axes(f: InspectFeature, edge_frames):
    """(outward normal, u direction, u origin, extent) of the plane's face, in 3-D."""
    g = f.geometry
    _, n, u, org, extent = edge_frames(g["length"], g["width"])[f.face]
    return (np.array([n[0], n[1], 0.0]), np.array([u[0], u[1], 0.0]),
            np.array([org[0], org[1], 0.0]), float(extent))


def side_face_polygon(f: InspectFeature, edge_frames):
    """The whole face in (along, depth) coordinates, where its defects may lie."""
    from shapely.geometry import box

    return box(0.0, 0.0, face_axes(f, edge_frames)[3], f.geometry["height"])


def side_plane_uv(f: InspectFeature, n: int, edge_frames) -> np.ndarray:
    """The planned hits in (along, depth) coordinates, in the layout's order."""
    from shapely.geometry import box

    from ..planning import face_points

    lo, hi = f.geometry["band"]
    m = f.margin
    # face_points keeps the margin inside the polygon, so the box is the band grown by
    # the margin.
    return face_points(box(0.0, lo - m, face_axes(f, edge_frames)[3], hi + m), n,
                       layout=f.layout, margin=m)


def side_plane_hits(f: InspectFeature, n: int, edge_frames, order_path):
    """The planned hits: (points, approaches), part frame, in visiting order."""
    normal, u, org, extent = face_axes(f, edge_frames)
    uv = side_plane_uv(f, n, edge_frames)
    uv = uv[order_path(uv)]
    pts = org[None, :] + uv[:, :1] * u[None, :] + uv[:, 1:] * _DOWN[None, :]
    return pts, np.tile(-normal, (len(pts), 1))


def _face_normal(normal0: np.ndarray, squareness: float, taper: float) -> np.ndarray:
    """The simulator's side face: turned about z, then about its top edge (a draft)."""
    c, s = math.cos(squareness), math.sin(squareness)
    n = np.array([c * normal0[0] - s * normal0[1], s * normal0[0] + c * normal0[1], 0.0])
    return math.cos(taper) * n + math.sin(taper) * np.array([0.0, 0.0, 1.0])


def true_side_plane(f: InspectFeature, sd, edge_frames, face_profile) -> np.ndarray:
    """Dense points of the whole true face (its full length and height), part frame."""
    g = f.geometry
    centre = edge_frames(g["length"], g["width"])[f.face][0]
    normal0, u, org, extent = face_axes(f, edge_frames)
    n = _face_normal(normal0, sd.squareness, sd.taper)
    p = np.array([centre[0], centre[1], 0.0]) + sd.size * n
    a, d = np.meshgrid(np.linspace(0.0, extent, 61), np.linspace(0.0, g["height"], 25))
    a, d = a.ravel(), d.ravel()
    if sd.defect is not None:
        # The defect's centre and rings just inside and outside its edge.
        uc, vc, r = sd.defect
        ang = np.tile(np.linspace(0.0, 2 * math.pi, 8, endpoint=False), 2)
        ring = np.concatenate([np.full(8, 0.9), np.full(8, 1.01)]) * r
        a = np.concatenate([a, [uc], uc + ring * np.cos(ang)])
        d = np.concatenate([d, [vc], vc + ring * np.sin(ang)])
        keep = (a >= 0.0) & (a <= extent) & (d >= 0.0) & (d <= g["height"])
        a, d = a[keep], d[keep]
    q0 = org[None, :] + a[:, None] * u[None, :] + d[:, None] * _DOWN[None, :]
    # Onto the face along its nominal normal, as the probe approaches it.
    s = ((p[None, :] - q0) @ n) / float(normal0 @ n)
    q = q0 + s[:, None] * normal0[None, :]
    dev = face_profile(sd, a, extent)
    if sd.defect is not None:
        dev = dev - sd.depth * (np.hypot(a - uc, d - vc) < r)
    return q + dev[:, None] * n[None, :]


# ----------------------------------------------------------------------------------
# Callouts


def _kinds(features: dict) -> str:
    listed = [k for k, g in features.items() if g.kind == "line" or is_side_plane(g)
              or (g.kind == "plane" and g.face == "top")]
    return ", ".join(listed) or "none"


def _datum_of(t: Table, key: str, f: InspectFeature, ref: str,
              features: dict) -> InspectFeature:
    if ref == f.name:
        raise t.error(f"names the toleranced plane {ref!r} itself; the datum is another "
                      "inspected feature.", key=key)
    g = features.get(ref)
    if g is None or g.kind not in ("plane", "line"):
        what = "not inspected" if g is None else f"a {g.kind}"
        raise t.error(f"names {ref!r}, which is {what}; the datum is the inspected top "
                      f"plane (A) or a plane or line on another side face (the planes and "
                      f"lines: {_kinds(features)}).", key=key)
    if g.face == f.face:
        raise t.error(f"names {ref!r}, on the {f.face} face as {f.name!r} itself; the "
                      "datum is on another face.", key=key)
    return g


def check_plane_callouts(f: InspectFeature, t: Table, features: dict) -> None:
    """The datums of a plane's callouts, and their basic angles (converted to radians)."""
    callouts = f.geometry.get("callouts", {})
    if callouts and not is_side_plane(f):
        q = next(iter(callouts))
        raise t.error(f"{q} is for planes on the block's side faces; the top is datum A's "
                      "face.", key=t.where(q))
    for q, spec in callouts.items():
        if q == "profile":
            _check_profile(t, f, spec, features)
            continue
        key = f"{t.where(q)}.datum"
        datum = _datum_of(t, key, f, spec["datum"], features)
        parallel = datum.face != "top" and frozenset((f.face, datum.face)) in _OPPOSITE
        basic = 0.0 if parallel else 90.0
        where = "the top" if datum.face == "top" else f"the {datum.face} face"
        if q == "angularity":
            if abs(spec["angle"] - basic) > 1e-9:
                raise t.error(f"must be the design's angle between the {f.face} face and "
                              f"{where} ({basic:g} degrees), got {spec['angle']:g}.",
                              key=f"{t.where(q)}.angle")
            spec["angle"] = math.radians(spec["angle"])
        elif parallel != (q == "parallelism"):
            other = "parallelism" if parallel else "perpendicularity"
            raise t.error(f"names {spec['datum']!r} on {where}, which is "
                          f"{'parallel' if parallel else 'perpendicular'} to the {f.face} "
                          f"face: the callout is {other}.", key=key)


def read_plane_profile(t: Table, q: str, *, name: str, geometry: dict, diameter=None):
    """A side plane's ``profile``: its Characteristic; the spec goes in `geometry`."""
    sub = t.table(q)
    tol = sub.real("tolerance", positive=True)
    if not sub.has("datums"):
        raise sub.error("a profile without datums is the plane's form alone: give "
                        "flatness, or name the datums in datums.", key=sub.key)
    refs = sub.raw("datums")
    if not (isinstance(refs, list) and 1 <= len(refs) <= 3
            and all(isinstance(r, str) for r in refs)):
        raise sub.fail("datums", "must name one to three inspected features: optionally "
                       "the top plane (A), then a plane or line on the opposite face (B) "
                       f"and one on an adjacent face (C); got {refs!r}.")
    sub.close()
    geometry.setdefault("callouts", {})[q] = {"datums": tuple(r.upper() for r in refs)}
    # The zone sits on the design's place of the face; nothing is fitted.
    return Characteristic(feature=name, quantity=q, criterion="fixed_zone", nominal=None,
                          lower=None, upper=tol, form=False, key=t.where(q))


def _check_profile(t: Table, f: InspectFeature, spec: dict, features: dict) -> None:
    """A|B(|C): A the top plane if named first, B on the opposite face, C adjacent."""
    key = f"{t.where('profile')}.datums"
    refs = spec["datums"]
    datums = [_datum_of(t, key, f, r, features) for r in refs]
    faces = [g.face for g in datums]
    if "top" in faces[1:]:
        raise t.error(f"names the top plane {refs[faces.index('top', 1)]!r} after "
                      f"{refs[0]}: the top is datum A, named first.", key=key)
    sides = [(r, g) for r, g in zip(refs, faces, strict=True) if g != "top"]
    if not sides:
        raise t.error(f"names the top plane {refs[0]!r} alone: B, a plane or line on the "
                      f"face opposite the {f.face} face, must follow (without it the "
                      "face's location is free).", key=key)
    if len(sides) > 2:
        raise t.error(f"names {len(sides)} side faces; the frame takes B on the opposite "
                      "face and C on an adjacent one.", key=key)
    opposite = [frozenset((f.face, g)) in _OPPOSITE for _, g in sides]
    if not opposite[0]:
        got = ", ".join(f"{r} on the {g} face" for r, g in sides)
        raise t.error(f"must name a plane or line on the face opposite the {f.face} face "
                      f"first (B), got {got}: without it the face's location is free.",
                      key=key)
    if len(sides) == 2 and opposite[1]:
        raise t.error(f"names {sides[0][0]} and {sides[1][0]}, both on the opposite face; "
                      "the second (C) is on an adjacent face.", key=key)
    spec["top"] = faces[0] == "top"


def _datum(design, g: InspectFeature, label: str, points: dict, edge_frames, frame):
    """The datum of inspected feature `g`: its associated plane (ISO 5459)."""
    from ..gdt import datum_feature, datum_frame

    if g.kind == "line":
        # A side line: the plane square to the nominal top through it (as lines use).
        return frame(design, (g.name,), points, edge_frames).B
    outward = np.array([0.0, 0.0, 1.0]) if g.face == "top" else \
        face_axes(g, edge_frames)[0]
    return datum_frame(datum_feature(np.asarray(points[g.name], dtype=float), label=label,
                                     outward=outward))[label]


def _frame_of(design, datums: tuple, points: dict, edge_frames, top: bool):
    """A|B(|C) from the datums' points; A is the nominal top unless `top` names it."""
    from ..gdt import datum_feature, datum_frame

    specs = []
    if not top:
        g = np.linspace(0.0, 1.0, 4)
        u, v = (a.ravel() for a in np.meshgrid(g, g))
        block = next(f for f in design.part["features"] if f["name"] == design.datum)
        length, width = float(block["length"]), float(block["width"])
        specs.append(datum_feature(np.column_stack([length * u, width * v, 0.0 * u]),
                                   label="A", outward=[0.0, 0.0, 1.0]))
    for label, name in zip("ABC"[len(specs):], datums, strict=False):
        f = design.feature(name)
        pts = np.asarray(points[name], dtype=float)
        if pts.shape[1] == 2:  # a line, in the part's x-y plane
            pts = np.column_stack([pts, np.zeros(len(pts))])
        outward = [0.0, 0.0, 1.0] if f.face == "top" else face_axes(f, edge_frames)[0]
        specs.append(datum_feature(pts, label=label, outward=outward))
    return datum_frame(*specs)


def _nominal_points(design, name: str, edge_frames) -> np.ndarray:
    """A feature's design place: a grid on its face (a line's, at the part's z = 0)."""
    f = design.feature(name)
    g = f.geometry
    if f.face == "top":
        a, b = np.meshgrid(np.linspace(0, g["length"], 3), np.linspace(0, g["width"], 3))
        return np.column_stack([a.ravel(), b.ravel(), 0.0 * a.ravel()])
    _, u, org, extent = face_axes(f, edge_frames)
    a, d = np.meshgrid(np.linspace(0.0, extent, 3), np.linspace(0.0, g["height"], 3))
    if f.kind == "line":
        d = 0.0 * d
    return org[None, :] + a.ravel()[:, None] * u[None, :] + d.ravel()[:, None] * _DOWN


def _profile(design, f: InspectFeature, spec: dict, points: dict, edge_frames) -> float:
    from ..gdt import NominalPlane, profile_surface

    datums = spec["datums"]
    nominal_pts = {n: _nominal_points(design, n, edge_frames) for n in datums}
    true_frame = _frame_of(design, datums, nominal_pts, edge_frames, spec["top"])
    normal, _, _, _ = face_axes(f, edge_frames)
    centre = edge_frames(f.geometry["length"], f.geometry["width"])[f.face][0]
    # The face's design plane, in the coordinates of the frame of the design's faces.
    nominal = NominalPlane(true_frame.to_frame(np.array([centre[0], centre[1], 0.0])),
                           true_frame.rotation @ normal)
    frame = _frame_of(design, datums, points, edge_frames, spec["top"])
    res = profile_surface(np.asarray(points[f.name], dtype=float), nominal, frame=frame)
    return float(res.value)


def plane_callout_values(design, f: InspectFeature, points: dict, *, edge_frames,
                         frame) -> dict[str, float]:
    """``"NAME.quantity"`` to the value of each callout of side plane `f`.

    `frame` is the builder of the design's A|B(|C) frame from lines (``_gdt._frame``).
    """
    from .. import gdt

    out = {}
    pts = np.asarray(points[f.name], dtype=float)
    for q, spec in f.geometry.get("callouts", {}).items():
        if q == "profile":
            out[f"{f.name}.{q}"] = _profile(design, f, spec, points, edge_frames)
            continue
        g = design.feature(spec["datum"])
        datum = _datum(design, g, "A" if g.face == "top" else "B", points, edge_frames,
                       frame)
        options = {"angle": spec["angle"]} if q == "angularity" else {}
        res = getattr(gdt, q)(pts, datum, feature="plane", **options)
        out[f"{f.name}.{q}"] = float(res.value)
    return out
