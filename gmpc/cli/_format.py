"""Number formatting shared by the text reports: units, zero to rounding, intervals.

- :func:`rounding_floor` and :func:`length` print a length with its unit, and print 0
  for a value that is zero to the rounding of the data (``2.2e-16`` is not a result);
- :func:`pair` prints the two ends of an interval with the same number of decimals;
- :func:`plural` gets "1 nonconforming part" and "2 nonconforming parts" right.
"""

from __future__ import annotations

import numpy as np

from .._numbers import number, pair
from .._units import unit_label

__all__ = ["rounding_floor", "length", "number", "pair", "plural", "vector",
           "verdict_counts", "PROBABILITY_FLOOR"]

# A result below 64 ulp of the data's largest coordinate is rounding, not a measurement.
_ULPS = 64.0
# The same for probabilities and other values of order 1 (escape rates, biases).
PROBABILITY_FLOOR = _ULPS * float(np.finfo(np.float64).eps)


def rounding_floor(data: object) -> float:
    """The size below which a length computed from `data` is zero to rounding."""
    a = np.asarray(data, dtype=np.float64)
    scale = float(np.max(np.abs(a))) if a.size else 0.0
    return _ULPS * np.finfo(np.float64).eps * scale


def length(x: float, unit: str | None, spec: str = ".10g", *, floor: float = 0.0) -> str:
    """A length with its unit: ``0.0125 mm`` (just the number when `unit` is None)."""
    text = number(x, spec, floor=floor)
    return text if unit is None else f"{text} {unit_label(unit)}"


def vector(v: object, unit: str | None = None, *, floor: float = 0.0) -> str:
    """Coordinates with 10 decimals, then the unit once."""
    parts = []
    for x in np.asarray(v, dtype=np.float64):
        x = 0.0 if abs(x) <= floor else float(np.round(x, 10)) + 0.0
        parts.append(f"{x: .10f}")
    text = "  ".join(parts)
    return text if unit is None else f"{text} {unit_label(unit)}"


def plural(n: int, word: str, many: str | None = None) -> str:
    """``1 part``, ``2 parts`` (or `many` for an irregular plural)."""
    return f"{n} {word if n == 1 else (many or word + 's')}"


_ORDER = ("conformance_proven", "not_proven", "nonconformance_proven")


def verdict_counts(verdicts) -> str:
    """``2 conformance proven, 1 not proven, 0 nonconformance proven``."""
    values = [getattr(v, "value", str(v)).replace(" ", "_") for v in verdicts]
    return ", ".join(f"{values.count(k)} {k.replace('_', ' ')}" for k in _ORDER)
