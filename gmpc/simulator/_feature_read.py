"""Reading ``[[features]]`` tables of a run file into features (every key checked).

A mesh feature's ``file`` must lie in the run file's folder (or a folder the caller
allows with ``mesh_dirs``); a path elsewhere gets one message, whether or not a file is
there, so that a run file cannot probe the machine's file system.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._config import Table
from ._features import (
    BLOCK_FACES,
    FEATURE_TYPES,
    Block,
    Bore,
    Boss,
    Feature,
    MeshPart,
    PlanePatch,
    Sphere,
    block_corners,
    block_face_frames,
    block_planes,
)
from ._form import Form, read_form
from ._surfaces import rot_z

__all__ = ["ReadContext", "read_feature"]

_SIDE_FACES = ("front", "back", "left", "right")


@dataclass
class ReadContext:
    """What feature readers need besides their table."""

    probe_radius: float
    base_dir: Path
    mesh_dirs: tuple[Path, ...] = ()


_MESH_CACHE: dict[tuple, np.ndarray] = {}


def read_feature(t: Table, ctx: ReadContext) -> Feature:
    """Build one feature from its ``[[features]]`` table (validated)."""
    name = t.string("name")
    if not name.strip():
        raise t.fail("name", "must be a non-empty string.")
    kind = t.choice("type", FEATURE_TYPES)
    reader = {"block": _read_block, "plane": _read_plane, "bore": _read_bore,
              "boss": _read_boss, "sphere": _read_sphere, "mesh": _read_mesh}[kind]
    feature = reader(t, name, ctx)
    t.close()
    return feature


def _read_block(t: Table, name: str, ctx: ReadContext) -> Block:
    length = t.real("length", positive=True)
    width = t.real("width", positive=True)
    height = t.real("height", positive=True)
    origin = t.vector("origin", 3, default=[0.0, 0.0, 0.0])
    rotation = t.angle("rotation", default=0.0)
    rough = t.real("roughness", default=0.0, nonnegative=True)
    faces_t = t.table("faces", default=None)
    deviations: dict[str, dict] = {}
    forms: dict[str, Form] = {}
    frames = block_face_frames(length, width, height)
    face_tables = {}
    if faces_t is not None:
        for face, _ in list(faces_t.items()):
            if face not in BLOCK_FACES:
                listed = ", ".join(repr(f) for f in BLOCK_FACES)
                raise faces_t.fail(face, f"is not a block face; the faces are {listed}.")
            face_tables[face] = faces_t.table(face)
    limit = math.radians(20.0)
    for face in BLOCK_FACES:
        ft = face_tables.get(face)
        ext = frames[face][3]
        if ft is None:
            forms[face] = Form("face", roughness=rough, length=ext[0])
            continue
        dev: dict = {"offset": ft.real("offset", default=0.0)}
        if face in _SIDE_FACES:
            for key in ("squareness", "taper"):
                val = ft.angle(key, default=0.0)
                if abs(val) > limit:
                    raise ft.fail(key, f"must be within +-20 degrees, got "
                                  f"{math.degrees(val):.6g}.")
                dev[key] = val
            if ft.has("tilt"):
                raise ft.fail("tilt", "is for the top and bottom faces; side faces take "
                              "'squareness' and 'taper'.")
        else:
            if ft.has("squareness") or ft.has("taper"):
                bad = "squareness" if ft.has("squareness") else "taper"
                raise ft.fail(bad, "is for the side faces; the top and bottom take "
                              "'tilt' = [about x, about y] in degrees.")
            tilt = np.radians(ft.vector("tilt", 2, default=[0.0, 0.0]))
            if np.any(np.abs(tilt) > limit):
                raise ft.fail("tilt", f"must be within +-20 degrees, got "
                              f"{np.degrees(tilt).tolist()}.")
            dev["tilt"] = (float(tilt[0]), float(tilt[1]))
        forms[face] = read_form(ft, "face", extent=ext, roughness=rough)
        ft.close()
        deviations[face] = dev
    planes = block_planes(length, width, height, deviations)
    verts, _ = block_corners(planes)
    tol = 1e-9 * max(length, width, height)
    for v in verts:
        for face, (p, n) in planes.items():
            if float((v - p) @ n) > tol:
                raise t.fail("faces", f"the face deviations are too large for a block of "
                             f"{length:g} x {width:g} x {height:g}: the {face} face no "
                             "longer bounds it.")
    return Block(name, length=length, width=width, height=height, origin=origin,
                 rotation=rotation, planes=planes, forms=forms)


def _read_plane(t: Table, name: str, ctx: ReadContext) -> PlanePatch:
    point = t.vector("point", 3, default=[0.0, 0.0, 0.0])
    normal = t.vector("normal", 3, default=[0.0, 0.0, 1.0], unit=True)
    size = t.vector("size", 2)
    if np.any(size <= 0):
        raise t.fail("size", f"must hold two positive lengths, got {size.tolist()}.")
    if t.has("direction"):
        u = t.vector("direction", 3, unit=True)
        u = u - float(u @ normal) * normal
        if np.linalg.norm(u) < 1e-9:
            raise t.fail("direction", "must not be parallel to 'normal'.")
    else:
        ref = np.eye(3)[0] if abs(normal[0]) < 0.9 else np.eye(3)[1]
        u = ref - float(ref @ normal) * normal
    u = u / np.linalg.norm(u)
    form = read_form(t, "face", extent=(float(size[0]), float(size[1])))
    return PlanePatch(name, point=point, normal=normal, u=u, size=size, form=form)


def _read_round_common(t: Table):
    center = t.vector("center", 2)
    radius = t.real("radius", positive=True)
    taper = t.angle("taper", default=0.0)
    if abs(taper) >= math.radians(45.0):
        raise t.fail("taper", f"must be within +-45 degrees, got {math.degrees(taper):.6g}.")
    tilt = np.radians(t.vector("tilt", 2, default=[0.0, 0.0]))
    if np.any(np.abs(tilt) > math.radians(20.0)):
        raise t.fail("tilt", f"must be within +-20 degrees, got {np.degrees(tilt).tolist()}.")
    return center, radius, taper, (float(tilt[0]), float(tilt[1]))


def _check_probe_fits(t: Table, key: str, radius: float, ctx: ReadContext, what: str):
    if radius <= ctx.probe_radius:
        raise t.fail(key, f"must be larger than the probe radius ({ctx.probe_radius:g}) so "
                     f"that the ball fits in the {what}, got {radius:g}.")


def _read_bore(t: Table, name: str, ctx: ReadContext) -> Bore:
    center, radius, taper, tilt = _read_round_common(t)
    depth = t.real("depth", positive=True)
    top = t.real("top", default=0.0)
    through = t.boolean("through", default=False)
    _check_probe_fits(t, "radius", radius, ctx, "bore")
    bottom = radius - math.tan(taper) * depth
    if bottom <= ctx.probe_radius:
        raise t.fail("taper", f"narrows the bore to radius {bottom:g} at its bottom, which "
                     f"is not larger than the probe radius ({ctx.probe_radius:g}).")
    form = read_form(t, "circle", radius=radius, inner=True)
    return Bore(name, center=center, top=top, radius=radius, depth=depth, taper=taper,
                through=through, form=form, tilt=tilt)


def _read_boss(t: Table, name: str, ctx: ReadContext) -> Boss:
    center, radius, taper, tilt = _read_round_common(t)
    height = t.real("height", positive=True)
    base = t.real("base", default=0.0)
    form = read_form(t, "circle", radius=radius)
    return Boss(name, center=center, base=base, radius=radius, height=height, taper=taper,
                form=form, tilt=tilt)


def _read_sphere(t: Table, name: str, ctx: ReadContext) -> Sphere:
    center = t.vector("center", 3)
    radius = t.real("radius", positive=True)
    form = read_form(t, "sphere", radius=radius)
    return Sphere(name, center=center, radius=radius, form=form)


def _read_mesh(t: Table, name: str, ctx: ReadContext) -> MeshPart:
    file = t.string("file")
    path = Path(file)
    if not path.is_absolute():
        path = ctx.base_dir / path
    _check_mesh_place(t, file, path, ctx)
    scale = t.real("scale", default=1.0, positive=True)
    origin = t.vector("origin", 3, default=[0.0, 0.0, 0.0])
    rotation = t.angle("rotation", default=0.0)
    rough = t.real("roughness", default=0.0, nonnegative=True)
    for key in ("lobes", "defects"):
        if t.has(key):
            raise t.fail(key, "is not available for mesh features (only 'roughness').")
    stat = path.stat() if path.is_file() else None
    key = (str(path.resolve()), stat.st_mtime_ns, stat.st_size) if stat else None
    tri = _MESH_CACHE.get(key) if key else None
    if tri is None:
        tri = _load_mesh(t, path)
        if key:
            if len(_MESH_CACHE) >= 8:  # Monte Carlo rebuilds set-ups: keep a few meshes
                _MESH_CACHE.pop(next(iter(_MESH_CACHE)))
            _MESH_CACHE[key] = tri
    tri = scale * tri
    tri = tri @ rot_z(rotation).T + origin
    return MeshPart(name, triangles=tri, roughness=rough, source=str(path))


def _inside(path: Path, folder: Path) -> bool:
    try:
        path.resolve().relative_to(folder.resolve())
    except (ValueError, OSError):
        return False
    return True


def _check_mesh_place(t: Table, file: str, path: Path, ctx: ReadContext) -> None:
    """One message for any path outside the allowed folders, whether a file is there."""
    folders = ctx.mesh_dirs or (ctx.base_dir,)
    if not any(_inside(path, d) for d in folders):
        raise t.fail("file", f"({file!r}) must name a mesh file in the run file's folder "
                             f"{str(ctx.base_dir)!r}; a file elsewhere (an absolute path, "
                             "'..') must be allowed: mesh_dirs= in Python, --mesh-dir on "
                             "the command line.")


def _load_mesh(t: Table, path: Path) -> np.ndarray:
    if not path.is_file():
        raise t.fail("file", f"names no readable file: {str(path)!r} does not exist.")
    import trimesh  # heavy: load only when a mesh is used

    try:
        mesh = trimesh.load(str(path), force="mesh")
    except Exception as exc:  # noqa: BLE001 - trimesh raises many types
        raise t.fail("file", f"could not be read as a mesh ({type(exc).__name__}: "
                     f"{exc}).") from None
    tri = np.asarray(getattr(mesh, "triangles", np.zeros((0, 3, 3))), dtype=float)
    if tri.ndim != 3 or len(tri) == 0:
        raise t.fail("file", f"holds no triangles: {str(path)!r}.")
    return tri
