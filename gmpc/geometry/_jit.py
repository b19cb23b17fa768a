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


def jit(func: Callable[..., Any]) -> Callable[..., Any]:
    """Compile `func` in nopython mode, cached on disk where a cache can be written."""
    try:
        return numba.njit(cache=True, nogil=True)(func)
    except RuntimeError:  # "cannot cache function ...: no locator available"
        return numba.njit(cache=False, nogil=True)(func)
