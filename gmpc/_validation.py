"""Input validation: the one place where user input is checked.

Every public function validates its arguments through these helpers so that the
messages are uniform: one sentence, naming the parameter, echoing what was received
and saying what was expected.
"""

from __future__ import annotations

import math
import numbers
import operator
from collections.abc import Iterable
from typing import Any

import numpy as np

from .errors import DegenerateGeometryError, InvalidInputError

__all__ = [
    "as_points",
    "as_sample",
    "as_vector",
    "check_option",
    "check_finite_real",
    "check_positive",
    "check_nonnegative",
    "check_int",
    "check_probability",
    "check_open_unit",
    "count_distinct",
    "normalize_option",
]


def _shape_text(shape: tuple[int, ...]) -> str:
    return "(" + ", ".join(str(s) for s in shape) + ("," if len(shape) == 1 else "") + ")"


def as_points(
    points: Any,
    *,
    name: str = "points",
    dims: Iterable[int] = (2, 3),
    min_points: int = 1,
    feature: str | None = None,
    min_distinct: int | None = None,
    copy: bool = True,
) -> np.ndarray:
    """Return `points` as a fresh C-contiguous float64 array of shape (n, d).

    Parameters
    ----------
    points : array_like
        The coordinates, one point per row.
    name : str
        The parameter name used in messages.
    dims : iterable of int
        The accepted numbers of columns.
    min_points : int
        The least number of rows.
    feature : str, optional
        The feature being fitted, used in the "too few points" message.
    min_distinct : int, optional
        The least number of distinct rows; defaults to `min_points`.
    copy : bool
        Always copy. With False, a float64 C-contiguous input is returned as is, and
        the caller must not modify it.

    Returns
    -------
    numpy.ndarray
        The points, as float64 of shape (n, d).

    Raises
    ------
    InvalidInputError
        On a wrong type, shape, a non-finite value or too few points.
    DegenerateGeometryError
        When fewer than `min_distinct` points are distinct.
    """
    dims = tuple(dims)
    try:
        arr = np.array(points, dtype=np.float64, copy=True if copy else None)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(
            f"{name} must be an array of numbers, got {type(points).__name__} "
            f"that cannot be converted ({exc})."
        ) from None
    if arr.ndim != 2 or arr.shape[1] not in dims:
        expected = " or ".join(f"(n, {d})" for d in dims)
        raise InvalidInputError(
            f"{name} must have shape {expected}, got {_shape_text(arr.shape)}."
        )
    n = arr.shape[0]
    if n < min_points:
        what = f"a {feature}" if feature else "this operation"
        raise InvalidInputError(
            f"{name} must hold at least {min_points} points for {what}, got {n}."
        )
    if n:
        # For small arrays one dot product (vdot: no overflow warning) answers
        # finiteness (NaN and infinities propagate) and bounds the magnitude: a finite
        # sum of squares under the limit squared puts every coordinate within it.
        # Otherwise (large arrays, where BLAS may go multi-threaded, strided ones, or
        # a sum over the bound) min and max decide; the slow scan only names the bad row.
        small = arr.size <= _DOT_CHECK_MAX and arr.flags.c_contiguous
        flat = arr.reshape(-1)
        ss = float(np.vdot(flat, flat)) if small else math.inf
        big = 0.0
        if not ss <= COORDINATE_LIMIT * COORDINATE_LIMIT:
            low, high = float(arr.min()), float(arr.max())
            if not (math.isfinite(low) and math.isfinite(high)):
                finite = np.isfinite(arr)
                row = int(np.argwhere(~finite)[0][0])
                raise InvalidInputError(
                    f"{name} must be finite, but row {row} is {arr[row].tolist()}."
                )
            big = max(-low, high)
        _check_range(big, _extent(arr), name)
    min_distinct = min_points if min_distinct is None else min_distinct
    if min_distinct > 1:
        distinct = count_distinct(arr, at_least=min_distinct)
        if distinct < min_distinct:
            what = f"a {feature}" if feature else "this operation"
            if distinct == 1:
                raise DegenerateGeometryError(
                    f"{name} are all identical; {what} needs at least {min_distinct} "
                    "distinct points."
                )
            raise DegenerateGeometryError(
                f"{name} hold only {distinct} distinct points (the others coincide); "
                f"{what} needs at least {min_distinct}."
            )
    return np.ascontiguousarray(arr)


# The fits square coordinates and their differences, so both must stay well inside the
# float64 range (about 1e-308 to 1e308) after squaring: real data are nowhere near.
COORDINATE_LIMIT = 1e100
EXTENT_FLOOR = 1e-100
# Up to this many coordinates a dot product is the cheaper finiteness check (BLAS
# stays single-threaded there); above it two reductions are as cheap and never wait.
_DOT_CHECK_MAX = 8192


def _extent(arr: np.ndarray) -> float:
    """The largest per-axis extent, or a lower bound on it when that is >= 1e-99.

    Two differences of rows settle nearly every input without a reduction per axis.
    """
    first = arr[0].tolist()
    for row in (arr[arr.shape[0] // 2].tolist(), arr[-1].tolist()):
        if max(map(abs, map(operator.sub, row, first))) >= 1e-99:
            return 1e-99
    return float(np.ptp(arr, axis=0).max())


def _check_range(big: float, extent: float, name: str) -> None:
    """Raise if the largest |coordinate| or the extent is outside what the fits support."""
    if big > COORDINATE_LIMIT:
        raise InvalidInputError(
            f"{name} must have coordinates within +-{COORDINATE_LIMIT:.0e}, got one of "
            f"magnitude {big:.3g}, beyond the numeric range the fits support."
        )
    if 0.0 < extent < EXTENT_FLOOR:
        raise InvalidInputError(
            f"{name} span only {extent:.3g}, below the smallest extent the fits support "
            f"({EXTENT_FLOOR:.0e}); rescale the coordinates (for example to micrometres)."
        )


def count_distinct(points: np.ndarray, *, at_least: int | None = None) -> int:
    """Count the distinct rows of `points`, stopping early once `at_least` are found."""
    if at_least is not None and points.shape[0] > at_least:
        # Cheap path: the first rows are usually distinct enough.
        for head in (at_least, 64):
            found = len({tuple(row) for row in points[:head].tolist()})
            if found >= at_least:
                return found
    return int(np.unique(points, axis=0).shape[0])


def as_vector(value: Any, *, name: str, size: int | Iterable[int] = 3) -> np.ndarray:
    """Return a finite float64 vector of the given size (or one of the sizes)."""
    sizes = (size,) if isinstance(size, int) else tuple(size)
    try:
        arr = np.array(value, dtype=np.float64, copy=True)
    except (TypeError, ValueError):
        raise InvalidInputError(
            f"{name} must be a vector of numbers, got {value!r}."
        ) from None
    if arr.ndim != 1 or arr.shape[0] not in sizes:
        want = " or ".join(str(s) for s in sizes)
        raise InvalidInputError(
            f"{name} must be a vector of {want} numbers, got shape {_shape_text(arr.shape)}."
        )
    if not np.isfinite(arr).all():
        raise InvalidInputError(f"{name} must be finite, got {arr.tolist()}.")
    return arr


def normalize_option(value: str) -> str:
    """Map CLI spellings to API spellings: ``minimum-zone`` -> ``minimum_zone``."""
    return value.strip().lower().replace("-", "_")


def check_option(value: Any, *, name: str, choices: Iterable[str]) -> str:
    """Validate a named string option and return its canonical spelling.

    Hyphens and underscores are interchangeable, and case is ignored, so the CLI's
    ``minimum-zone`` and the API's ``"minimum_zone"`` are the same option.
    """
    choices = tuple(choices)
    if isinstance(value, str):
        canon = normalize_option(value)
        if canon in choices:
            return canon
    listed = ", ".join(repr(c) for c in choices)
    raise InvalidInputError(f"{name} ({value!r}) must be one of {listed}.")


def check_finite_real(value: Any, *, name: str) -> float:
    """Return `value` as a finite float or raise."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise InvalidInputError(f"{name} must be a real number, got {value!r}.")
    out = float(value)
    if not np.isfinite(out):
        raise InvalidInputError(f"{name} must be finite, got {value!r}.")
    return out


def check_positive(value: Any, *, name: str) -> float:
    """Return `value` as a float > 0 or raise."""
    out = check_finite_real(value, name=name)
    if out <= 0:
        raise InvalidInputError(f"{name} must be positive, got {value!r}.")
    return out


def check_nonnegative(value: Any, *, name: str) -> float:
    """Return `value` as a float >= 0 or raise."""
    out = check_finite_real(value, name=name)
    if out < 0:
        raise InvalidInputError(f"{name} must be non-negative, got {value!r}.")
    return out


def check_int(value: Any, *, name: str, minimum: int | None = None,
              maximum: int | None = None) -> int:
    """Return `value` as an int within [minimum, maximum] or raise."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        if isinstance(value, numbers.Real) and float(value).is_integer():
            value = int(value)
        else:
            raise InvalidInputError(f"{name} must be an integer, got {value!r}.")
    out = int(value)
    if minimum is not None and out < minimum:
        raise InvalidInputError(f"{name} must be at least {minimum}, got {out}.")
    if maximum is not None and out > maximum:
        raise InvalidInputError(f"{name} must be at most {maximum}, got {out}.")
    return out


def check_probability(value: Any, *, name: str) -> float:
    """Return `value` as a float in [0, 1] or raise."""
    out = check_finite_real(value, name=name)
    if not 0.0 <= out <= 1.0:
        raise InvalidInputError(f"{name} must lie in [0, 1], got {value!r}.")
    return out


def check_open_unit(value: Any, *, name: str) -> float:
    """Return `value` as a float in the open interval (0, 1) or raise."""
    out = check_finite_real(value, name=name)
    if not 0.0 < out < 1.0:
        raise InvalidInputError(f"{name} must lie strictly between 0 and 1, got {value!r}.")
    return out


def as_sample(values: Any, *, name: str = "data", min_size: int = 1) -> np.ndarray:
    """Return `values` as a fresh 1-D float64 array of finite numbers.

    Parameters
    ----------
    values : array_like
        The observations.
    name : str
        The parameter name used in messages.
    min_size : int
        The least number of observations.

    Raises
    ------
    InvalidInputError
        On a wrong type or shape, a non-finite value or too few values.
    """
    try:
        arr = np.array(values, dtype=np.float64, copy=True)
    except (TypeError, ValueError):
        raise InvalidInputError(
            f"{name} must be a sequence of numbers, got {type(values).__name__} "
            "that cannot be converted."
        ) from None
    if arr.ndim != 1:
        raise InvalidInputError(
            f"{name} must be one-dimensional, got shape {_shape_text(arr.shape)}."
        )
    if arr.size < min_size:
        raise InvalidInputError(
            f"{name} must hold at least {min_size} values, got {arr.size}."
        )
    finite = np.isfinite(arr)
    if not finite.all():
        i = int(np.flatnonzero(~finite)[0])
        raise InvalidInputError(f"{name} must be finite, but value {i} is {float(arr[i])!r}.")
    return arr
