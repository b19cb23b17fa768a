"""The one place that imports numba: a `jit` decorator for the compiled kernels.

Kernel modules import this at their top and are themselves imported lazily, inside the
functions that call them, so ``import gmpc`` never loads numba. Compiled machine code
is cached on disk (``cache=True``): next to the source when that folder is writable,
otherwise in numba's user-wide cache (``NUMBA_CACHE_DIR`` when set). When no cache
location is writable at all, the kernels still compile, once per process.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numba

__all__ = ["jit"]


def jit(func: Callable[..., Any] | None = None, *, reorder_sums: bool = False,
        hold_gil: bool = False) -> Any:
    """Compile `func` in nopython mode, cached on disk where a cache can be written.

    With ``reorder_sums=True`` (as ``@jit(reorder_sums=True)``) the compiler may reorder
    floating-point sums and fuse multiply-adds, which lets it vectorise reductions
    (4 times faster on long sums). Only for functions whose sole rounding-sensitive
    work is such a sum, where the order of terms does not matter to the answer; NaN
    and infinity keep their IEEE meaning.

    Kernels release the GIL while they run, so that threads can fit in parallel,
    except with ``hold_gil=True``: for entry points that only ever see small inputs
    (a few microseconds), where releasing and taking it back costs 0.1 us a call.
    """
    options: dict[str, Any] = {"nogil": not hold_gil}
    if reorder_sums:
        options["fastmath"] = {"reassoc", "contract"}

    def compile_(f: Callable[..., Any]) -> Callable[..., Any]:
        try:
            return numba.njit(cache=True, **options)(f)
        except RuntimeError:  # "cannot cache function ...: no locator available"
            return numba.njit(cache=False, **options)(f)

    return compile_ if func is None else compile_(func)
