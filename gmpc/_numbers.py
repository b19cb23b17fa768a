"""Numbers as reports print them: never ``-0``, and an interval's ends with equal decimals.

Shared by the CLI's text reports (:mod:`gmpc.cli._format`) and by the formulas results
print themselves (:mod:`gmpc.stats`); it imports nothing of gmpc.
"""

from __future__ import annotations

import math

__all__ = ["number", "pair"]


def number(x: float, spec: str = ".10g", *, floor: float = 0.0) -> str:
    """`x` formatted with `spec`; 0 when ``|x| <= floor``, and never ``-0``."""
    x = float(x)
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    if math.isnan(x):
        return "nan"
    if abs(x) <= floor:
        return "0"
    text = format(x + 0.0, spec)
    return text[1:] if text.startswith("-") and float(text) == 0.0 else text


def pair(low: float, high: float, *, digits: int = 10) -> tuple[str, str]:
    """The ends of an interval with `digits` significant digits and equal decimals.

    Trailing zeros are dropped from both ends together, so ``6.10384027`` and
    ``6.104349729`` print as ``6.103840271`` and ``6.104349729``, never as ends of
    different precision.
    """
    finite = [abs(v) for v in (low, high) if math.isfinite(v)]
    if not finite:
        return number(low), number(high)
    big = max(finite)
    decimals = max(0, digits - 1 - (math.floor(math.log10(big)) if big > 0 else 0))
    ends = []
    for v in (low, high):
        ends.append(number(v) if not math.isfinite(v) else f"{v + 0.0:.{decimals}f}")
    while decimals > 0 and all(e.endswith("0") for e, v in zip(ends, (low, high),
                                                                 strict=True)
                               if math.isfinite(v)):
        ends = [e[:-1] if math.isfinite(v) else e
                for e, v in zip(ends, (low, high), strict=True)]
        decimals -= 1
    ends = [e[:-1] if e.endswith(".") else e for e in ends]
    return ends[0], ends[1]
