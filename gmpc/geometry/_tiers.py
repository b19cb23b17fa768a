"""When small fits move from numpy to compiled kernels: a ski-rental rule.

A small fit on the numpy path costs a few hundred microseconds; the compiled kernel
does it in a few, but the first compiled call of a process pays a one-off load
(importing numba, initialising it, and loading the cached machine code). A CLI run
that makes one fit must not pay that; a lot simulation that makes 1e5 fits should.

The rule (the ski-rental problem, 2-competitive): small fits run on numpy and add
their time to a process-wide account; once the account exceeds the one-off cost of
switching, the next small fit loads the kernels and every later one uses them. No
process then spends more than twice what the better choice in hindsight would have.

The environment setting ``GMPC_COMPILED`` (read once, at the first small fit) forces
either path: ``auto`` (the default, the rule above), ``always`` or ``never``.
"""

from __future__ import annotations

import os
import sys

from ..errors import InvalidInputError

__all__ = ["use_compiled", "charge", "mode"]

# The one-off cost of the switch, in seconds, measured on the 2-core development
# machine with numba's disk cache warm: in a fresh process, importing numba took
# 0.17-0.31 s, the kernel module 0.10 s and the first kernel call 0.37 s (numba's own
# initialisation), 0.65-0.8 s in all (1.3-1.4 s under heavy load). With numba already
# loaded and initialised (a large fit ran), loading the small-fit kernels took
# 0.07-0.08 s. Set to the typical figures, not the worst, as the rule needs.
SWITCH_COST_FRESH = 0.8
SWITCH_COST_LOADED = 0.1
# Before the kernels were ever compiled on this install (no numba cache index for them
# yet) the switch compiles them: 15 s for the circle and sphere kernels and 3.4 s for
# the plane's on the same machine. Charging the warm figure then would make the first
# lot simulation on a fresh install pay 20 times its budget.
SWITCH_COST_COLD = 19.0
_KERNELS = ("_leastsq_kernels", "_axis_kernels")

_MODES = ("auto", "always", "never")

_mode: str | None = None
_spent = 0.0  # seconds spent in small numpy fits so far
_switched = False
_warm: bool | None = None
# Other kernel families (the minimum-zone kernels): each switches on its own, by the
# same rule and the same account, once its own cache is known to be warm.
_families: dict[str, bool] = {}
_family_warm: dict[str, bool] = {}


def _cache_is_warm() -> bool:
    """Whether numba's disk cache already holds the small-fit kernels (no compile due).

    Looked up once, without importing numba: the index files numba writes next to the
    source (``__pycache__``) or under ``NUMBA_CACHE_DIR``. Not finding them only makes
    the switch wait longer, so a cache elsewhere is safely taken for a cold one.
    """
    global _warm
    if _warm is None:
        from pathlib import Path

        here = Path(__file__).resolve().parent / "__pycache__"
        custom = os.environ.get("NUMBA_CACHE_DIR")

        def cached(module: str) -> bool:
            pattern = f"{module}.*.nbi"
            return any(here.glob(pattern)) or bool(custom) and any(
                Path(custom).rglob(pattern))

        _warm = all(cached(m) for m in _KERNELS)
    return _warm


def mode() -> str:
    """The ``GMPC_COMPILED`` setting, read from the environment once per process."""
    global _mode
    if _mode is None:
        value = os.environ.get("GMPC_COMPILED", "auto").strip().lower() or "auto"
        if value not in _MODES:
            raise InvalidInputError(
                f"the environment setting GMPC_COMPILED must be 'auto', 'always' or "
                f"'never'; got {os.environ.get('GMPC_COMPILED')!r}."
            )
        _mode = value
    return _mode


def _family_cache_is_warm(kernels: str) -> bool:
    """`_cache_is_warm` for another family's kernel module (looked up once)."""
    if kernels not in _family_warm:
        from pathlib import Path

        pattern = f"{kernels}.*.nbi"
        here = Path(__file__).resolve().parent / "__pycache__"
        custom = os.environ.get("NUMBA_CACHE_DIR")
        _family_warm[kernels] = any(here.glob(pattern)) or bool(custom) and any(
            Path(custom).rglob(pattern))
    return _family_warm[kernels]


def use_compiled(kernels: str | None = None, *, cold: float | None = None) -> bool:
    """Whether this small fit should run on the compiled kernels.

    By default the least-squares family's; another family (its kernel module's name,
    such as ``"_minzone_kernels"``) switches by the same rule on the same account,
    but on its own, since its disk cache may be cold while the least-squares one is
    warm; `cold` is that family's compile cost in seconds (default SWITCH_COST_COLD).
    """
    global _switched
    if kernels is not None:
        return _family_switch(kernels, SWITCH_COST_COLD if cold is None else cold)
    if _switched:
        return True
    m = mode()
    if m == "never":
        return False
    if m == "auto":
        cost = SWITCH_COST_LOADED if "numba" in sys.modules else SWITCH_COST_FRESH
        if _spent < cost:
            return False
        # Looked at only once the warm budget is spent: a compile still due costs more.
        if _spent < SWITCH_COST_COLD and not _cache_is_warm():
            return False
    _switched = True
    return True


def _family_switch(kernels: str, cold: float) -> bool:
    m = mode()
    if m != "auto":
        return m == "always"
    if _families.get(kernels):
        return True
    cost = SWITCH_COST_LOADED if "numba" in sys.modules else SWITCH_COST_FRESH
    if _spent < cost or (_spent < cold and not _family_cache_is_warm(kernels)):
        return False
    _families[kernels] = True
    return True


def charge(seconds: float) -> None:
    """Add the time of one small numpy fit to the account."""
    global _spent
    _spent += seconds
