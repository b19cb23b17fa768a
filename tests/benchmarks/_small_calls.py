"""Timing small fits on each tier (gmpc/geometry/_tiers.py) and in fresh processes.

`on_tier` runs the public fit on the numpy or the compiled tier whatever the
process's account says; `first_call_ms` times the first call of a fresh process (what
a CLI user pays), with the fit's own imports done before the clock starts.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
from collections.abc import Callable
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from gmpc.geometry import _tiers
from tests.benchmarks._paired import paired_medians

__all__ = ["on_tier", "tier_state", "paired_on_tiers", "first_call_ms", "same_as_engeom",
           "PEER_TOL"]

_ROOT = Path(__file__).resolve().parents[2]


# Least-squares results must equal engeom's to this (relative radius, normal
# components): both solve the same problem; engeom's own error on NIST's circles is
# 3.1e-10 mm.
PEER_TOL = 1e-9


def same_as_engeom(feature: str, fit, peer) -> bool:
    """Whether a gmpc fit and engeom's (Circle2, Sphere3, Plane3 or Line2) agree to PEER_TOL."""
    if feature in ("plane", "line"):
        n = (np.array([peer.a, peer.b, peer.c]) if feature == "plane"
             else np.array([peer.direction.x, peer.direction.y]))
        v = fit.normal if feature == "plane" else fit.direction
        return min(np.abs(v - n).max(), np.abs(v + n).max()) <= PEER_TOL
    return abs(fit.radius - peer.r) <= PEER_TOL * fit.radius


def on_tier(tier: str, call: Callable[[], object]) -> Callable[[], object]:
    """`call`, run with small fits forced onto `tier` ("numpy" or "compiled")."""
    # The compiled tier as a process has it after the switch (fast lane included).
    state = ("never", False) if tier == "numpy" else ("always", True)

    def run():
        saved = _tiers._mode, _tiers._switched
        _tiers._mode, _tiers._switched = state
        try:
            return call()
        finally:
            _tiers._mode, _tiers._switched = saved

    return run


@contextmanager
def tier_state(tier: str):
    """Small fits on `tier` for the block, as a process has it (no per-call switch)."""
    saved = _tiers._mode, _tiers._switched
    _tiers._mode, _tiers._switched = ("never", False) if tier == "numpy" else ("always", True)
    try:
        yield
    finally:
        _tiers._mode, _tiers._switched = saved


def paired_on_tiers(ours: Callable[[], object], theirs: Callable[[], object]):
    """(compiled, numpy, peer) median seconds: each tier paired with the peer in turn.

    The tier is set for the whole timing, not by a wrapper around every call (which
    would add its own 0.4 us to a 5 us fit); the peer's figure is the one measured
    beside the compiled tier.
    """
    with tier_state("compiled"):
        t, te = paired_medians([ours, theirs])
    with tier_state("numpy"):
        tn, _ = paired_medians([ours, theirs])
    return t, tn, te


_SCRIPT = """
import sys, time
import numpy as np
pts = np.load(sys.argv[1])
which = sys.argv[2]
if which == "engeom":
    from engeom import geom2, geom3
    fit = {"circle": geom2.Circle2.from_fit, "plane": geom3.Plane3.from_fit,
           "sphere": geom3.Sphere3.from_fit, "line": geom2.Line2.from_fit}[sys.argv[3]]
else:
    import gmpc
    fit = getattr(gmpc, "fit_" + sys.argv[3])
t0 = time.perf_counter()
fit(pts)
print(time.perf_counter() - t0)
"""


def first_call_ms(feature: str, points: np.ndarray, who: str, *, repeat: int = 5) -> float:
    """Median time (ms) of the first fit in a fresh process, imports excluded.

    `who` is "engeom", or a ``GMPC_COMPILED`` value for gmpc ("auto" is what a user
    gets by default; "always" shows the one-off cost of loading the kernels).
    """
    env = {k: v for k, v in os.environ.items() if k != "GMPC_COMPILED"}
    if who != "engeom":
        env["GMPC_COMPILED"] = who
    env["PYTHONPATH"] = str(_ROOT)
    times = []
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "points.npy")
        np.save(path, points)
        for _ in range(repeat):
            out = subprocess.run([sys.executable, "-c", _SCRIPT, path, who, feature],
                                 capture_output=True, text=True, env=env, check=True)
            times.append(float(out.stdout.strip()))
    return 1e3 * float(np.median(times))
