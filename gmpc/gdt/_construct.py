"""Frame construction: established datums -> the coordinate system they fix.

This is the second of a datum reference frame's two steps (ISO 5459, ASME Y14.5); the
first, association, turns each datum feature's points into a :class:`Datum`
(``_frame.datum_frame`` does both). The interpreters' alignments (AVAIL's
``ALIGNMENT/PART``, DMIS's ``DATSET``) start from datums a part program has already
fitted and use this step alone, so every frame in gmpc is built here:

- the first datum that sets a direction gives one axis; the second gives another from
  its direction made square to the first (or, when it is a point or an axis parallel to
  the first, from the direction to it from an earlier datum axis: clocking); the
  right-hand rule gives the third;
- each datum sets the origin along the axes it is asked to, at the place where it lies
  along that axis: a plane where the axis through the starting origin meets it, a line
  or axis at its point nearest the starting origin, a point at itself;
- what no datum fixes stays as in the starting frame and is reported in ``free``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from ..errors import DegenerateGeometryError, InvalidInputError
from ._results import Datum, DatumFrame

__all__ = ["frame_from_datums"]

_LETTERS = "xyz"
_AXES = ("xyz", "xzy", "yxz", "yzx", "zxy", "zyx")
_KINDS = ("plane", "axis", "line", "point")
# A direction within this of +-1 (cosine) runs along an axis; a squared length below
# _TINY2 is no direction at all (what remains of a direction parallel to the first).
_ALONG = 1e-9
_TINY2 = 1e-18


def _unit(v: np.ndarray) -> np.ndarray:
    return v / math.sqrt(float(v @ v))


def _check_datums(datums: Any) -> tuple[Datum, ...]:
    if isinstance(datums, Datum):
        datums = (datums,)
    try:
        given = tuple(datums)
    except TypeError:
        raise InvalidInputError("datums must be a sequence of Datum, in precedence "
                                f"order; got {type(datums).__name__}.") from None
    if not given:
        raise InvalidInputError("datums is empty: give at least one Datum.")
    for i, d in enumerate(given):
        if not isinstance(d, Datum):
            raise InvalidInputError(f"datums[{i}] must be a Datum, got {type(d).__name__}.")
        if d.kind not in _KINDS:
            raise InvalidInputError(f"datums[{i}] ({d.label}) has kind {d.kind!r}; a frame "
                                    "is built from 'plane', 'axis', 'line' and 'point' "
                                    "datums.")
    return given


def _check_directions(directions: Any, datums: tuple[Datum, ...], axes: str | None
                      ) -> list[tuple[int, int, float]]:
    """(datum index, axis index, sign) of each datum that sets a direction, in order."""
    if directions is None:  # the first datum sets axes[0]; the second is found later
        return [(0, _LETTERS.index((axes or "zxy")[0]), _sign(datums[0]))]
    directions = list(directions)
    if len(directions) != len(datums):
        raise InvalidInputError(f"directions must have one entry per datum ({len(datums)}), "
                                f"got {len(directions)}.")
    out = []
    for k, w in enumerate(directions):
        if w is None or w == "":
            continue
        word = str(w).strip().lower()
        if word.lstrip("+-") not in tuple(_LETTERS) or len(word) > 2:
            raise InvalidInputError(f"directions[{k}] must be an axis letter with an "
                                    f"optional sign ('x', '-y', ...) or None, got {w!r}.")
        out.append((k, _LETTERS.index(word[-1]), -1.0 if word[0] == "-" else 1.0))
    if len(out) > 2:
        labels = ", ".join(datums[k].label for k, _, _ in out)
        raise InvalidInputError(f"directions: three datums set axis directions ({labels}); "
                                "two fix the rotation and the third axis follows from them.")
    if len(out) == 2 and out[0][1] == out[1][1]:
        raise InvalidInputError(f"directions: datums {datums[out[0][0]].label} and "
                                f"{datums[out[1][0]].label} both set the "
                                f"{_LETTERS[out[0][1]]} axis.")
    return out


def _sign(d: Datum) -> float:
    return -1.0 if d.kind == "plane" else 1.0  # a plane's normal into the material


def _check_axes(axes: str | None, dirs: list[tuple[int, int, float]]) -> str:
    letters = "".join(_LETTERS[i] for _, i, _ in dirs)
    if axes is None:
        if len(letters) == 2:
            return letters + (set(_LETTERS) - set(letters)).pop()
        i = _LETTERS.index(letters) if letters else 2  # none: the start frame, "zxy"
        return "".join(_LETTERS[(i + j) % 3] for j in range(3))
    if axes not in _AXES:
        raise InvalidInputError(f"axes must be one of {', '.join(map(repr, _AXES))}, got "
                                f"{axes!r}.")
    if axes[:len(letters)] != letters:
        raise InvalidInputError(f"axes ({axes!r}) must begin with the axes the directions "
                                f"set, in order ({letters!r}).")
    return axes


def _check_start(start: Any) -> tuple[np.ndarray, np.ndarray]:
    if start is None:
        return np.zeros(3), np.eye(3)
    if isinstance(start, DatumFrame):
        return np.array(start.origin, dtype=float), np.array(start.rotation, dtype=float)
    try:
        origin, rotation = start
        o = np.array(origin, dtype=float)
        r = np.array(rotation, dtype=float)
    except (TypeError, ValueError):
        raise InvalidInputError("start must be a DatumFrame or an (origin, rotation) pair "
                                "of a 3-vector and a 3 x 3 rotation.") from None
    if o.shape != (3,) or r.shape != (3, 3) or not (np.isfinite(o).all()
                                                     and np.isfinite(r).all()):
        raise InvalidInputError("start must be an (origin, rotation) pair of a finite "
                                f"3-vector and a 3 x 3 matrix, got shapes {o.shape} and "
                                f"{r.shape}.")
    if float(np.abs(r @ r.T - np.eye(3)).max()) > 1e-6 or np.linalg.det(r) < 0:
        raise InvalidInputError("start's rotation must be a proper rotation (orthonormal "
                                "rows, determinant +1).")
    return o, r


def _check_origins(origins: Any, n: int) -> list[str] | None:
    if origins is None:
        return None
    origins = list(origins)
    if len(origins) != n:
        raise InvalidInputError(f"origins must have one entry per datum ({n}), got "
                                f"{len(origins)}.")
    out = []
    for k, o in enumerate(origins):
        word = "" if o is None else str(o).strip().lower()
        if any(c not in _LETTERS for c in word) or len(set(word)) != len(word):
            raise InvalidInputError(f"origins[{k}] must be axis letters such as 'z' or "
                                    f"'xy' (each at most once), got {o!r}.")
        out.append(word)
    return out


def _default_origin(d: Datum, rows: np.ndarray) -> str:
    """The axes a datum constrains: its normal's (plane), those across it (line, axis)."""
    if d.kind == "point":
        return _LETTERS
    near = int(np.argmax(np.abs(rows @ np.asarray(d.direction, dtype=float))))
    if d.kind == "plane":
        return _LETTERS[near]
    return "".join(c for i, c in enumerate(_LETTERS) if i != near)


def _clock_from(datums: tuple[Datum, ...], k: int, ea: np.ndarray) -> Datum | None:
    """The nearest datum axis (or line) before datums[k] that runs along `ea`."""
    for d in reversed(datums[:k]):
        if d.kind in ("axis", "line"):
            v = np.asarray(d.direction, dtype=float)
            w = v - float(v @ ea) * ea
            if float(w @ w) < _TINY2 * float(v @ v):
                return d
    return None


def _second_axis(datums, kb: int, sb: float, ea: np.ndarray, first: Datum,
                 clock: bool = False) -> np.ndarray:
    """The second axis's direction (not yet unit) from datums[kb].

    Its own direction made square to `ea`; or, to `clock` or when it has none across
    `ea`, the direction to it from an earlier datum axis.
    """
    db = datums[kb]
    if db.direction is not None and not clock:
        vb = sb * np.asarray(db.direction, dtype=float)
        w = vb - float(vb @ ea) * ea
        if float(w @ w) >= _TINY2:
            return w
    if db.kind == "plane":
        raise DegenerateGeometryError(f"datum {db.label} is parallel to the primary "
                                      f"{first.label}, so it cannot set a second axis.")
    axis = _clock_from(datums, kb, ea)
    if axis is None:
        what = "has no direction" if db.direction is None else \
            f"is parallel to the primary {first.label}"
        raise DegenerateGeometryError(f"datum {db.label} {what}, so it cannot set a second "
                                      "axis (there is no earlier datum axis along "
                                      f"{first.label} to clock it from).")
    w = np.asarray(db.point, dtype=float) - np.asarray(axis.point, dtype=float)
    w = w - float(w @ ea) * ea
    if math.sqrt(float(w @ w)) <= 1e-9 * max(1.0, float(np.abs(db.point).max())):
        raise DegenerateGeometryError(f"datum {db.label} lies on the axis of {axis.label}, "
                                      "so it cannot fix the rotation about it.")
    return sb * w


def _default_second(datums, ea: np.ndarray, first: Datum) -> tuple[int, bool] | None:
    """The first later datum that can fix the rotation about `ea`, and whether it clocks.

    One whose direction is more than 45 degrees from `ea` sets the axis from its
    direction; a point, or an axis or line nearer `ea`, clocks.
    """
    for k in range(1, len(datums)):
        d = datums[k]
        if d.direction is not None:
            v = np.asarray(d.direction, dtype=float)
            if abs(float(v @ ea)) < math.sqrt(0.5) * math.sqrt(float(v @ v)):
                return k, False
        try:
            _second_axis(datums, k, 1.0, ea, first, clock=True)
        except DegenerateGeometryError:
            continue
        return k, True
    return None


def _where(d: Datum, o0: np.ndarray, e: np.ndarray, letter: str) -> np.ndarray:
    """Where datum `d` lies along the axis `e` through the starting origin `o0`."""
    p = np.asarray(d.point, dtype=float)
    if d.kind == "plane":
        n = np.asarray(d.direction, dtype=float)
        den = float(e @ n)
        if abs(den) < _ALONG:
            raise DegenerateGeometryError(f"datum {d.label} is a plane parallel to the "
                                          f"{letter} axis, so it cannot set the origin "
                                          "along it.")
        return o0 + (float((p - o0) @ n) / den) * e
    if d.kind in ("axis", "line"):
        t = np.asarray(d.direction, dtype=float)
        if abs(float(e @ t)) > 1 - _ALONG:
            raise DegenerateGeometryError(f"datum {d.label} runs along the {letter} axis: "
                                          "a line or an axis sets no origin along its own "
                                          "direction.")
        return p + float((o0 - p) @ t) * t
    return p


def frame_from_datums(datums: Sequence[Datum], *, directions: Sequence[str | None] | None = None,
                      origins: Sequence[str] | None = None, axes: str | None = None,
                      start: Any = None, clocking: float = 0.0) -> DatumFrame:
    """Build the coordinate system that established datums fix.

    Parameters
    ----------
    datums : sequence of Datum
        In precedence order: from a :class:`DatumFrame` (``frame.datums``), or made with
        :meth:`Datum.from_geometry` from features fitted elsewhere. Kinds ``"plane"``
        (a point and the outward normal), ``"axis"`` and ``"line"`` (a point and a
        direction), ``"point"`` (a constructed point, a circle's or sphere's centre;
        its direction, if any, is used only to set an axis).
    directions : sequence of str or None, optional
        Per datum, the frame axis its direction sets, with a sign: ``"z"``, ``"-y"``,
        or None. The first datum with one sets that axis; the second sets its axis from
        its direction made square to the first. At most two. Default: the first datum
        sets ``axes[0]`` and the first later datum that can fix the rotation about it
        (a direction more than 45 degrees from it, or a point or axis to clock from an
        earlier datum axis) sets ``axes[1]``; a plane's normal is taken into the
        material (``"-"``), other directions as given.
    origins : sequence of str, optional
        Per datum, the axes along which it sets the origin, e.g. ``"z"``, ``"xy"``,
        ``""``; each axis at most once. Default: each datum sets the axes it
        constrains (a plane's normal, the two across a line or axis, all three for a
        point) that an earlier datum has not set.
    axes : str, optional
        The order the axes are set in, e.g. ``"zxy"``: it must begin with the axes the
        directions set. When only one direction is set, the start frame's ``axes[1]``
        axis, made square, fixes the rotation about it (``axes[2]`` if that one runs
        along it). Default: from `directions` (then cyclic), or ``"zxy"``.
    start : DatumFrame or (origin, rotation), optional
        The frame that gives what the datums leave free (rotation rows are its x, y, z
        axes in machine coordinates, as :attr:`DatumFrame.rotation`). Default: the
        machine frame.
    clocking : float
        Radians about the first axis from the frame's second axis to the direction the
        second datum gives: the basic angle of a clocking feature. Default 0.

    Returns
    -------
    DatumFrame
        With ``free`` naming what no datum fixed (``"rz"``, ``"tx"``, ...).

    Examples
    --------
    A face tilted about x, an edge along it and a corner (a 3-2-1 alignment):

    >>> import numpy as np
    >>> from gmpc.gdt import Datum, frame_from_datums
    >>> c, s = np.cos(0.1), np.sin(0.1)
    >>> top = Datum.from_geometry("plane", [0, 0, 5], [0, -s, c], label="A")
    >>> edge = Datum.from_geometry("line", [0, 2, 5], [1, 0, 0], label="B")
    >>> corner = Datum.from_geometry("point", [3, 2, 5], label="C")
    >>> frame = frame_from_datums([top, edge, corner], directions=["z", "x", None],
    ...                           origins=["", "", "xyz"])
    >>> (frame.to_frame([3, 2, 5]).round(12) + 0.0).tolist(), frame.free
    ([0.0, 0.0, 0.0], ())
    >>> frame.rotation[2].round(6).tolist()
    [0.0, -0.099833, 0.995004]
    """
    given = _check_datums(datums)
    dirs = _check_directions(directions, given, axes)
    axes = _check_axes(axes if directions is not None else (axes or "zxy"), dirs)
    origin_words = _check_origins(origins, len(given))
    o0, r0 = _check_start(start)
    if not (isinstance(clocking, int | float) and math.isfinite(clocking)):
        raise InvalidInputError(f"clocking must be a finite angle in radians, got "
                                f"{clocking!r}.")
    rows = r0.copy()
    notes: list[str] = []
    if dirs:
        (ka, ia, sa), rest = dirs[0], dirs[1:]
        first = given[ka]
        if first.direction is None:
            raise DegenerateGeometryError(
                f"datum {first.label} is a point: it has no direction to set the frame's "
                f"{_LETTERS[ia]} axis (a first datum is a plane, an axis or a line).")
        ea = sa * _unit(np.asarray(first.direction, dtype=float))
        clock = False
        if directions is None:
            found = _default_second(given, ea, first)
            if found is not None:
                rest = [(found[0], _LETTERS.index(axes[1]), _sign(given[found[0]]))]
                dirs.append(rest[0])
                clock = found[1]
        if rest:
            kb, ib, sb = rest[0]
            w = _second_axis(given, kb, sb, ea, first, clock)
        else:
            ib = _LETTERS.index(axes[1])
            if abs(float(r0[ib] @ ea)) > 1 - _ALONG:
                ib = _LETTERS.index(axes[2])
            w = r0[ib] - float(r0[ib] @ ea) * ea
            notes.append(f"the rotation about the {_LETTERS[ia]} axis is free: the "
                         f"{_LETTERS[ib]} axis is the start frame's, made square to "
                         f"{first.label}")
        if clocking:
            w = _unit(w)
            w = math.cos(clocking) * w - math.sin(clocking) * np.cross(ea, w)
            w = w - float(w @ ea) * ea
        rows[ia] = ea
        rows[ib] = _unit(w)
        ic = 3 - ia - ib
        # Right-handed: e_k = e_(k+1) x e_(k+2), indices modulo 3.
        rows[ic] = np.cross(rows[(ic + 1) % 3], rows[(ic + 2) % 3])
    o = o0.copy()
    set_by: dict[int, str] = {}
    for k, d in enumerate(given):
        if origin_words is None:
            letters = "".join(c for c in _default_origin(d, rows)
                              if _LETTERS.index(c) not in set_by)
        else:
            letters = origin_words[k]
        for c in letters:
            i = _LETTERS.index(c)
            if i in set_by:
                raise InvalidInputError(f"origins: the {c} origin is set twice, by "
                                        f"{set_by[i]} and {d.label}; a frame is "
                                        "over-constrained.")
            set_by[i] = d.label
            e = rows[i]
            p = _where(d, o0, e, c)
            o = o + float((p - o) @ e) * e
    if not dirs:
        free = ["rx", "ry", "rz"]
    else:
        free = [f"r{_LETTERS[dirs[0][1]]}"] if len(dirs) == 1 else []
    free += [f"t{c}" for i, c in enumerate(_LETTERS) if i not in set_by]
    return DatumFrame(datums=given, origin=o, rotation=rows, axes=axes,
                      free=tuple(sorted(free)), shift={}, notes=tuple(notes))
