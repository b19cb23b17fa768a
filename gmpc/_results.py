"""Result objects: frozen dataclasses with read-only arrays and a JSON-ready `to_dict`.

Use :func:`result` instead of ``@dataclass`` for every value gmpc returns. It applies
``frozen=True, slots=True, kw_only=True, eq=False`` (``eq=False`` because the default
equality raises on array fields), copies array fields and marks them read-only, and
gives a short ``repr`` that leaves out long arrays.
"""

from __future__ import annotations

import dataclasses
import enum
import math
from collections.abc import Callable
from typing import Any, TypeVar

import numpy as np

__all__ = ["Result", "result", "readonly", "owned", "taking_ownership", "to_jsonable",
           "Contact"]

T = TypeVar("T")

# Arrays longer than this are shown as "<array (n, d)>" in repr.
_REPR_ARRAY_LIMIT = 6


def readonly(value: Any) -> np.ndarray:
    """Return a read-only float copy of an array-like."""
    arr = np.array(value, dtype=np.float64, copy=True)
    arr.setflags(write=False)
    return arr


def to_jsonable(value: Any) -> Any:
    """Convert a result value to plain JSON types (lists, floats, dicts, str, None)."""
    if isinstance(value, Result):
        return value.to_dict()
    if isinstance(value, np.ndarray):
        return to_jsonable(value.tolist())
    if isinstance(value, enum.Enum):
        return value.value
    if isinstance(value, np.generic):
        return to_jsonable(value.item())
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {str(k): to_jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [to_jsonable(v) for v in value]
    return value


class Result:
    """Base of gmpc's result dataclasses."""

    __slots__ = ()

    def __post_init__(self) -> None:
        for name in _field_names(type(self)):
            v = getattr(self, name)
            if isinstance(v, np.ndarray) and v.flags.writeable:
                if v.dtype.kind in "fiu":
                    object.__setattr__(self, name, readonly(v))
                else:
                    c = v.copy()
                    c.setflags(write=False)
                    object.__setattr__(self, name, c)

    def to_dict(self) -> dict[str, Any]:
        """Return the result as a dictionary of plain JSON-ready values.

        Fields declared with ``metadata={"dict": False}`` are left out; properties
        listed in the class attribute ``_extra_dict`` are added.
        """
        out: dict[str, Any] = {}
        for f in dataclasses.fields(self):  # type: ignore[arg-type]
            if f.metadata.get("dict", True):
                out[f.name] = to_jsonable(getattr(self, f.name))
        for name in getattr(type(self), "_extra_dict", ()):
            out[name] = to_jsonable(getattr(self, name))
        return out

    def __repr__(self) -> str:
        parts = []
        for f in dataclasses.fields(self):  # type: ignore[arg-type]
            if not f.repr:
                continue
            v = getattr(self, f.name)
            if isinstance(v, np.ndarray):
                if v.size > _REPR_ARRAY_LIMIT or v.ndim > 1:
                    text = f"<array {v.shape}>"
                else:
                    text = np.array2string(v, precision=6, separator=", ")
            elif isinstance(v, float):
                text = f"{v:.9g}"
            elif isinstance(v, tuple | list) and len(v) > _REPR_ARRAY_LIMIT:
                text = f"<{len(v)} items>"
            else:
                text = repr(v)
            parts.append(f"{f.name}={text}")
        return f"{type(self).__name__}({', '.join(parts)})"


_FIELD_NAMES: dict[type, tuple[str, ...]] = {}


# Annotations of fields that never hold an array: __post_init__ skips them.
_SCALAR_TYPES = frozenset({"str", "int", "float", "bool", "str | None", "int | None",
                           "float | None", "bool | None"})


def _field_names(cls: type) -> tuple[str, ...]:
    """The fields of `cls` that may hold an array, computed once per class.

    dataclasses.fields() rebuilds its tuple on every call, and results are built often.
    """
    names = _FIELD_NAMES.get(cls)
    if names is None:
        names = _FIELD_NAMES[cls] = tuple(
            f.name for f in dataclasses.fields(cls)
            if not (isinstance(f.type, str) and f.type in _SCALAR_TYPES)
            and f.type not in (str, int, float, bool))
    return names


def owned(arr: np.ndarray) -> np.ndarray:
    """Mark a freshly computed float array read-only in place and return it.

    For arrays a function has just built and hands to a result: the result keeps them
    as they are instead of copying them.
    """
    arr.setflags(write=False)
    return arr


def taking_ownership(cls: type[T], *, read_only: bool = False,
                     order: tuple[str, ...] | None = None,
                     fixed: dict[str, Any] | None = None) -> Callable[..., T]:
    """A constructor of `cls` for hot paths that own their arrays.

    It builds the same object as ``cls(...)`` from freshly computed float arrays, which
    it marks read-only in place (as `owned` does) instead of copying, and it fills the
    slots directly: a 19-field result in 0.7 us against 6 for the dataclass
    constructor and its ``__post_init__``. Only for arrays nobody else holds. With
    `read_only` the arrays must already be read-only (views of one buffer that was
    marked so: one call instead of one per array, 0.2 us each).

    Keyword-only by default. With `order`, the names of the fields the constructor
    takes positionally, in that order, and with `fixed` the values of all the others
    (immutable, and the same in every result it builds): binding 17 keywords costs about 1 us more
    than a few positions, which matters to 5 us fits. The names are checked against
    the fields here, so a renamed or added field fails at import, not silently.

    The slots are filled on an unfrozen twin of `cls` (same bases, same slots, so the
    same memory layout) whose instance then becomes a `cls` by ``__class__``
    assignment: plain attribute stores, where the frozen class's slot descriptors cost
    0.2 us a call.
    """
    fields = dataclasses.fields(cls)  # type: ignore[arg-type]
    names = tuple(f.name for f in fields)
    twin = type(cls.__name__, cls.__bases__, {"__slots__": names})
    if cls.__dict__.get("__slots__") != names:  # a layout the twin would not match
        raise TypeError(f"{cls.__name__} keeps some fields outside its own slots.")
    fixed = dict(fixed or {})
    if set(fixed) - set(names):
        raise TypeError(f"fixed names fields {cls.__name__} does not have: "
                        f"{', '.join(sorted(set(fixed) - set(names)))}.")
    if order is not None and sorted((*order, *fixed)) != sorted(names):
        raise TypeError(f"order and fixed must name each field of {cls.__name__} once: "
                        f"{', '.join(names)}.")
    ns: dict[str, Any] = {"_new": object.__new__, "_cls": cls, "_twin": twin}
    params, body = [], []
    for f in fields:
        if f.name in fixed:
            ns[f"_fixed_{f.name}"] = fixed[f.name]
            body.append(f"    obj.{f.name} = _fixed_{f.name}")
            continue
        if f.default is dataclasses.MISSING or order is not None:
            params.append(f.name)
        else:
            ns[f"_default_{f.name}"] = f.default
            params.append(f"{f.name}=_default_{f.name}")
        if "ndarray" in str(f.type) and not read_only:
            body.append(f"    if {f.name} is not None:\n"
                        f"        {f.name}.setflags(write=False)")
        body.append(f"    obj.{f.name} = {f.name}")
    signature = ", ".join(order) if order is not None else f"*, {', '.join(params)}"
    src = (f"def make({signature}):\n    obj = _new(_twin)\n" + "\n".join(body)
           + "\n    obj.__class__ = _cls\n    return obj\n")
    exec(src, ns)  # noqa: S102 - built from the class's own field names only
    return ns["make"]


def result(cls: type[T]) -> type[T]:
    """Make `cls` a frozen, slotted, keyword-only result dataclass."""
    return dataclasses.dataclass(frozen=True, slots=True, kw_only=True, eq=False,
                                 repr=False)(cls)


@result
class Contact(Result):
    """A data point that defines a Chebyshev-type solution.

    Attributes
    ----------
    index : int
        The row of the point in the input.
    role : str
        Where it touches the zone: ``"outer"``/``"inner"`` (circles, spheres) or
        ``"upper"``/``"lower"`` (lines, planes).
    deviation : float
        Its signed deviation from the reference feature.
    """

    index: int
    role: str
    deviation: float = 0.0
