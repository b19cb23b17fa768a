"""Side-by-side timing that holds up on a shared, loaded machine.

The calls being compared run alternately, each sample timed on its own, and the
median of each is reported: a burst of load from another process then hits both
sides alike and moves neither median much, where means over long loops would absorb
it unevenly.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence

import numpy as np

__all__ = ["paired_medians"]


def paired_medians(funcs: Sequence[Callable[[], object]], *, samples: int = 41,
                   min_time: float = 2e-4, warmup: int = 2) -> list[float]:
    """Median seconds per call of each function, sampled alternately.

    Each sample runs a function `k` times in a row, `k` chosen once per function so
    that a sample lasts about `min_time` (short calls are not dominated by the timer).
    """
    loops = []
    for func in funcs:
        for _ in range(warmup):
            func()
        t0 = time.perf_counter()
        func()
        once = max(time.perf_counter() - t0, 1e-9)
        loops.append(max(1, int(min_time / once)))
    times: list[list[float]] = [[] for _ in funcs]
    for _ in range(samples):
        for func, k, out in zip(funcs, loops, times, strict=True):
            t0 = time.perf_counter()
            for _ in range(k):
                func()
            out.append((time.perf_counter() - t0) / k)
    return [float(np.median(t)) for t in times]
