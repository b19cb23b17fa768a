"""Circle evaluators on several profile kinds, MIC and MCC speed, and small calls.

Run as ``PYTHONPATH=$PWD python tests/benchmarks/bench_circles.py`` (add ``mic`` for the
maximum-inscribed table alone, which has its own section of docs/benchmarks.md). BLAS and engeom's
rayon pool are pinned to one thread (a shared machine makes threads wait; one core on
each side is the fair comparison). Every row is measured side by side with its
baseline in the same run, and every timed gmpc call is checked for the work it did
(certified, and the same radius as the peer to 1e-12 where a peer computes the same
thing). The table goes to the
`minzone-kinds` section of docs/benchmarks.md.

Baselines:

* LP: one linearised Chebyshev LP at the algebraic centre (``scipy.optimize.linprog``,
  the faster of HiGHS's default and ``highs-ipm``), a lower bound on the iterated LP
  route; for MIC the one-sided LP "maximise t subject to r_i - u_i . e >= t".
* engeom (Rust): ``Circle2.from_min_enclosing`` and ``Sphere3.from_min_enclosing`` for
  MCC, ``Line2.from_fit``, ``Circle2.from_fit``, ``Plane3.from_fit`` and
  ``Sphere3.from_fit`` for least squares.
"""

from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS",
             "RAYON_NUM_THREADS"):
    os.environ[_var] = "1"

import math  # noqa: E402
import sys  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

import gmpc  # noqa: E402
from tests.benchmarks._paired import paired_medians  # noqa: E402
from tests.benchmarks._report import (  # noqa: E402
    machine_line,
    markdown_table,
    median_time,
    write_section,
)
from tests.benchmarks.bench_minzone import compact_lp, kasa_linearised  # noqa: E402


def t_ms(func, repeat=5, min_time=0.05) -> float:
    return 1e3 * median_time(func, repeat=repeat, min_time=min_time)


def _met(ok: bool) -> str:
    return "yes" if ok else "not met"


def lp_ms(g, f) -> float:
    ipm = t_ms(lambda: compact_lp(g, f, "highs-ipm"), repeat=3, min_time=0)
    if g.shape[0] > 100_000:
        return ipm
    return min(ipm, t_ms(lambda: compact_lp(g, f, "highs"), repeat=3, min_time=0))


def profile(kind: str, n: int, rng: np.random.Generator) -> np.ndarray:
    """A bore of r = 40 mm: lobed, noisy, with outliers, or with scratches."""
    th = rng.uniform(0, 2 * math.pi, n)
    r = np.full(n, 40.0)
    if kind == "lobed (3 and 7 lobes, 1 um noise)":
        r += 0.004 * np.cos(3 * th) + 0.002 * np.cos(7 * th + 1) + 0.001 * rng.normal(size=n)
    elif kind == "noisy (5 um noise)":
        r += 0.005 * rng.normal(size=n)
    elif kind == "outliers (0.1 % at +-50 um)":
        r += 0.001 * rng.normal(size=n)
        bad = rng.choice(n, n // 1000, replace=False)
        r[bad] += rng.choice([-0.05, 0.05], bad.size)
    else:  # scratches: 5 narrow grooves 20 um deep
        r += 0.001 * rng.normal(size=n)
        for c in rng.uniform(0, 2 * math.pi, 5):
            r -= 0.02 * np.exp(-(((th - c + math.pi) % (2 * math.pi) - math.pi) / 0.002) ** 2)
    return np.column_stack([120.0 + r * np.cos(th), -35.0 + r * np.sin(th)])


KINDS = ("lobed (3 and 7 lobes, 1 um noise)", "noisy (5 um noise)",
         "outliers (0.1 % at +-50 um)", "scratches (5 grooves, 20 um)")


def kinds_table(rng) -> list[list[str]]:
    rows = []
    for kind in KINDS:
        pts = profile(kind, 100_000, rng)
        fit = gmpc.fit_circle(pts, method="minimum_zone")
        assert fit.certified, fit.notes
        t = t_ms(lambda pts=pts: gmpc.fit_circle(pts, method="minimum_zone"))
        g, f = kasa_linearised(pts)
        t_lp = lp_ms(g, f)
        rows.append([kind, f"{t:.1f}", f"{t_lp:.0f}", f"{t_lp / t:.0f}x",
                     f"{fit.form_error * 1e3:.2f}", _met(t_lp / t >= 50)])
        print(rows[-1], flush=True)
    return rows


def mic_lp(pts) -> float:
    """One linearised maximum-inscribed LP at the algebraic centre: its radius t."""
    import scipy.sparse as sp
    from scipy.optimize import linprog

    g, r = kasa_linearised(pts)
    n = r.size
    # maximise t s.t. r_i - u_i . e >= t (e: the centre's offset), as A x <= b.
    a = sp.csr_matrix(np.column_stack([g[:, 1:], np.ones(n)]))
    res = linprog([0.0, 0.0, -1.0], A_ub=a, b_ub=r, bounds=[(None, None)] * 3,
                  method="highs-ipm")
    return float(res.x[-1])


# The LP linearises r_i about the algebraic centre, off by |e|^2 / (2 r) for a centre
# offset e (under 1e-9 mm for the micrometre offsets here), and HiGHS's interior-point
# method stops near 1e-8 mm: the radii must agree to MIC_LP_TOL (mm) when both did their
# work.
MIC_LP_TOL = 1e-6


def mic_table(rng) -> list[list[str]]:
    rows = []
    for n in (8, 30, 1000, 100_000, 1_000_000):
        pts = profile(KINDS[0], n, rng)
        fit = gmpc.fit_circle(pts, method="maximum_inscribed")
        mz = gmpc.fit_circle(pts, method="minimum_zone")
        r_lp = mic_lp(pts)
        assert fit.certified and mz.certified, (fit.notes, mz.notes)
        assert abs(fit.radius - r_lp) <= MIC_LP_TOL, (n, fit.radius, r_lp)
        calls = [lambda pts=pts: gmpc.fit_circle(pts, method="maximum_inscribed"),
                 lambda pts=pts: gmpc.fit_circle(pts, method="minimum_zone")]
        if n >= 100_000:
            # The LP takes seconds: few samples, each still alternating with ours.
            calls.append(lambda pts=pts: mic_lp(pts))
            times = paired_medians(calls, samples=5 if n <= 100_000 else 3, min_time=0,
                                   warmup=0)
        else:
            times = paired_medians(calls)
        t, t_mz = 1e3 * times[0], 1e3 * times[1]
        t_lp = 1e3 * times[2] if n >= 100_000 else math.nan
        met = [t < 2.0] if n <= 1000 else [t_lp / t >= 50]
        if n >= 1_000_000:
            met.append(t <= 2 * t_mz)
        rows.append([f"{n:.0e}" if n > 1000 else str(n), f"{t:.2f}", f"{t_mz:.2f}",
                     f"{t / t_mz:.2f}", "-" if math.isnan(t_lp) else f"{t_lp:.0f}",
                     "-" if math.isnan(t_lp) else f"{t_lp / t:.0f}x",
                     f"{abs(fit.radius - r_lp):.0e}", _met(all(met))])
        print(rows[-1], flush=True)
    return rows


def mic_section(rows, load: float) -> str:
    return f"""## Maximum inscribed circle (`bench_circles.py mic`)

One run on {machine_line()}, BLAS pinned to one thread, load average {load:.1f} at the
start (other jobs shared the machine). A lobed bore of r = 40 mm (3 and 7 lobes, 1 um
noise). Medians of samples that alternate gmpc's MIC, gmpc's minimum-zone roundness and
(from 1e5) the LP, so each ratio is measured side by side: 41 samples up to n = 1000, 5
at 1e5 and 3 at 1e6. Every MIC and MZ result was certified (proven global), and the MIC
radius matched the LP's to {MIC_LP_TOL * 1e6:g} nm, as asserted (column "MIC - LP": the
LP's own linearisation and solver tolerance).

LP: one linearised one-sided LP (HiGHS `highs-ipm`), a lower bound on the iterated LP
route. Goals: under 2 ms up to n = 1000; 50x the LP at 1e5 and above; at 1e6 no slower
than twice minimum-zone roundness.

{markdown_table(["n", "gmpc MIC (ms)", "gmpc MZ roundness (ms)", "MIC / MZ", "LP (ms)",
                 "LP / MIC", "MIC - LP (mm)", "goal met"], rows)}
"""


def mcc_table(rng) -> list[list[str]]:
    from engeom import geom2, geom3

    rows = []
    for n in (1000, 10_000, 100_000, 1_000_000):
        pts = profile(KINDS[0], n, rng)
        fit = gmpc.fit_circle(pts, method="minimum_circumscribed")
        eg = geom2.Circle2.from_min_enclosing(pts)
        assert fit.certified and abs(eg.r - fit.radius) <= 1e-12 * fit.radius
        ball = rng.normal(size=(n, 3))
        ball = 12.7 * ball / np.linalg.norm(ball, axis=1)[:, None] + [5.0, 6.0, 7.0]
        sf = gmpc.fit_sphere(ball, method="minimum_circumscribed")
        es = geom3.Sphere3.from_min_enclosing(ball)
        assert sf.certified and abs(es.r - sf.radius) <= 1e-9 * sf.radius
        t, te, ts, tes = (1e3 * x for x in paired_medians([
            lambda pts=pts: gmpc.fit_circle(pts, method="minimum_circumscribed"),
            lambda pts=pts: geom2.Circle2.from_min_enclosing(pts),
            lambda ball=ball: gmpc.fit_sphere(ball, method="minimum_circumscribed"),
            lambda ball=ball: geom3.Sphere3.from_min_enclosing(ball)],
            samples=31 if n < 1e6 else 9))
        rows.append([f"{n:.0e}", f"{t:.3f}", f"{te:.3f}", f"{t / te:.1f}",
                     _met(t <= 2 * te), f"{ts:.3f}", f"{tes:.3f}", f"{ts / tes:.1f}",
                     _met(ts <= 2 * tes)])
        print(rows[-1], flush=True)
    return rows


def small_table(rng) -> tuple[list[list[str]], list[list[str]]]:
    """Least squares on each tier against engeom, first calls, and minimum zone."""
    from engeom import geom2, geom3

    from tests.benchmarks._small_calls import (
        first_call_ms,
        on_tier,
        paired_on_tiers,
        same_as_engeom,
    )

    n = 100
    ring = profile(KINDS[0], n, rng)
    x = np.linspace(0, 50, n)
    line = np.column_stack([x, 1e-3 * x + 0.002 * np.sin(x / 7) + 5e-4 * rng.normal(size=n)])
    xy = rng.uniform(0, 100, (n, 2))
    plate = np.column_stack([xy, 1e-4 * xy[:, 0] + 0.002 * np.sin(xy[:, 1] / 9)
                             + 5e-4 * rng.normal(size=n)])
    ball = rng.normal(size=(n, 3))
    ball = 12.7 * ball / np.linalg.norm(ball, axis=1)[:, None] + 1e-3 * rng.normal(size=(n, 3))
    rows, first = [], []
    peers = {
        "line": (line, gmpc.fit_line, geom2.Line2.from_fit),
        "circle": (ring, gmpc.fit_circle, geom2.Circle2.from_fit),
        "plane": (plate, gmpc.fit_plane, geom3.Plane3.from_fit),
        "sphere": (ball, gmpc.fit_sphere, geom3.Sphere3.from_fit),
    }
    for name, (pts, ours, theirs) in peers.items():
        compiled = on_tier("compiled", lambda ours=ours, pts=pts: ours(pts))
        numpy_ = on_tier("numpy", lambda ours=ours, pts=pts: ours(pts))
        peer = theirs(pts)
        assert same_as_engeom(name, compiled(), peer) and same_as_engeom(name, numpy_(), peer)
        t, tn, te = (1e3 * x for x in paired_on_tiers(
            lambda ours=ours, pts=pts: ours(pts), lambda theirs=theirs, pts=pts: theirs(pts)))
        rows.append([f"least squares {name}", f"{t:.4f}", f"{tn:.3f}", f"{te:.4f}",
                     f"{t / te:.1f}", f"{tn / te:.0f}", "2x engeom", _met(t <= 2 * te)])
        first.append([name] + [f"{first_call_ms(name, pts, who):.2f}"
                               for who in ("auto", "always", "engeom")])
        print(rows[-1], first[-1], flush=True)
    for name, fit, pts, other in (
            ("minimum-zone roundness", gmpc.fit_circle, ring, "voronoi"),
            ("minimum-zone straightness", gmpc.fit_line, line, "rotating_calipers"),
            ("minimum-zone flatness", gmpc.fit_plane, plate, "lp")):
        def call(fit=fit, pts=pts):
            return fit(pts, method="minimum_zone")
        compiled, numpy_ = on_tier("compiled", call), on_tier("numpy", call)
        # The work was done: certified on both tiers, and the zone of another route.
        ref = fit(pts, method="minimum_zone", algorithm=other).form_error
        for f in (compiled, numpy_):
            assert f().certified and abs(f().form_error - ref) <= 1e-9 * ref
        t, tn = (1e3 * x for x in paired_medians([compiled, numpy_]))
        rows.append([name, f"{t:.3f}", f"{tn:.3f}", "-", "-", "-", "0.3 ms",
                     _met(t <= 0.3)])
        print(rows[-1], flush=True)
    return rows, first


def main() -> None:
    load = os.getloadavg()[0]
    if sys.argv[1:] == ["mic"]:
        # The MIC table alone, from its own generator.
        write_section("circles-mic", mic_section(mic_table(np.random.default_rng(2026121)),
                                                 load))
        return
    rng = np.random.default_rng(20261216)
    kinds = kinds_table(rng)
    small, first = small_table(rng)
    mcc = mcc_table(rng)
    # "bench_circles.py kinds" refreshes this section only, leaving the MIC one as it is.
    mic = None if sys.argv[1:] == ["kinds"] else mic_table(np.random.default_rng(2026121))
    body = f"""## Circle evaluators: profile kinds, MIC, MCC, small calls (`bench_circles.py`)

One run on {machine_line()}, BLAS and engeom pinned to one thread, load average {load:.1f} at the
start (other jobs shared the machine): medians; read the ratios, which are measured side
by side. Every timed gmpc result was certified (proven
global for minimum zone and MIC), and MCC radii matched engeom's to 1e-12 (circles)
and 1e-9 (spheres).

### Minimum-zone roundness at 1e5 points on four profile kinds (r = 40 mm)

LP: one linearised Chebyshev LP (HiGHS), a lower bound on the LP route. Goal: 50x.

{markdown_table(["profile", "gmpc default (ms)", "LP (ms)", "LP / gmpc", "zone (um)",
                 "50x met"], kinds)}

### Small calls (n = 100)

Small least-squares fits run on numpy first and move to compiled kernels once their
time adds up to the one-off cost of loading those (docs/least-squares.md, "Small fits").
"Compiled" is the steady state after that switch, "numpy" the tier before it; both
returned engeom's radius (normal for the plane, direction for the line) to 1e-9 in every
timed row. The minimum-zone rows follow the same rule (docs/form-evaluation.md); on
both tiers their zones were certified and equalled another route's (Voronoi diagrams,
rotating calipers, the seed LP) to 1e-9.

{markdown_table(["fit", "gmpc compiled (ms)", "gmpc numpy (ms)", "engeom (ms)",
                 "compiled / engeom", "numpy / engeom", "goal", "met"], small)}

The first call in a fresh process, imports excluded (median of 5 processes, ms): what a
command that makes one fit pays by default ("auto", the numpy tier), what it would pay
if it went straight to the kernels ("always": loading numba and the cached kernels),
and engeom's.

{markdown_table(["fit", "gmpc auto", "gmpc always", "engeom"], first)}

### Minimum circumscribed circle and sphere against engeom

Goal: no slower than twice engeom at every n.

{markdown_table(["n", "gmpc circle (ms)", "engeom circle (ms)", "gmpc / engeom", "met",
                 "gmpc sphere (ms)", "engeom sphere (ms)", "gmpc / engeom", "met"], mcc)}
"""
    print(body)
    write_section("minzone-kinds", body)
    if mic is not None:
        write_section("circles-mic", mic_section(mic, load))


if __name__ == "__main__":
    main()
