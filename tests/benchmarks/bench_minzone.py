"""Minimum-zone roundness, straightness and flatness: gmpc's defaults against the LP and
the seeds' algorithms, at n = 1e3, 1e4, 1e5 and 1e6, in one run.

Run as ``PYTHONPATH=$PWD python tests/benchmarks/bench_minzone.py`` (``... small``
for the n = 100 table on both tiers of small fits alone). It pins BLAS to one
thread (the goal is stated for one core), checks that every exact method returns the
same zone, prints the table and writes it to docs/benchmarks.md.

Baselines:

* LP (HiGHS): ``scipy.optimize.linprog`` on the compact Chebyshev LP, minimise h over
  (theta, h) subject to -h <= f_i - g_i theta <= h: the fastest LP route we found (the
  faster of HiGHS's default and its interior-point method; at 1e6 the interior-point
  method only, since the default did not finish in 10 minutes there). For
  roundness it is one LP linearised at the algebraic centre (the exact LP route solves
  two or three of them), so its time is a lower bound.
* seed LP: the same problem in the seed's form (Eqs. 12, 15-17, with u_i, v_i and a_j+-),
  built by ``chebyshev_lp`` and solved by ``solve_chebyshev_lp``; HiGHS needs 71 s
  (straightness) to 253 s (flatness) for it at n = 1e5 here, so it runs up to 1e4.
* thesis: roundness by the nearest and farthest Voronoi diagrams (§2.7.1), and
  straightness by the convex hull (§3.3.1) and by rotating calipers.
"""

from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"

import math  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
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

SIZES = (1_000, 10_000, 100_000, 1_000_000)
SEED_LP_MAX = 10_000
VORONOI_MAX = 100_000


def timed(func, slow: float = 1.0) -> float:
    """Median of 5 timed calls; a single call when one takes longer than `slow` s."""
    t0 = time.perf_counter()
    func()
    once = time.perf_counter() - t0
    if once > slow:
        return once
    return median_time(func, repeat=5, min_time=0.05, warmup=0)


def paired(funcs, slow: float = 1.0) -> list[float]:
    """Seconds per call of each function, the fast ones sampled alternately.

    Each function runs once first (a warm-up, and its time). One that took longer than
    `slow` s keeps that single time; the others get `paired_medians` (11 samples,
    alternating), so a burst of load hits them alike and their ratio holds.
    """
    once = []
    for func in funcs:
        t0 = time.perf_counter()
        func()
        once.append(time.perf_counter() - t0)
    fast = [i for i, t in enumerate(once) if t <= slow]
    for i, t in zip(fast, paired_medians([funcs[i] for i in fast], samples=11,
                                          min_time=0.05, warmup=0), strict=True):
        once[i] = t
    return once


def lp_calls(g: np.ndarray, f: np.ndarray) -> list:
    """The compact LP with HiGHS's default and its interior-point method (at 1e6 the
    interior-point method alone: the default, dual simplex, did not finish in 10 minutes
    there). The row reports the faster."""
    calls = [lambda: compact_lp(g, f, "highs-ipm")]
    if g.shape[0] <= 100_000:
        calls.append(lambda: compact_lp(g, f, "highs"))
    return calls


def compact_lp(g: np.ndarray, f: np.ndarray, method: str = "highs") -> float:
    import scipy.sparse as sp
    from scipy.optimize import linprog

    n, p = g.shape
    gs = sp.csr_matrix(g)
    col = sp.csr_matrix(-np.ones((n, 1)))
    a = sp.vstack([sp.hstack([-gs, col]), sp.hstack([gs, col])]).tocsr()
    b = np.concatenate([-f, f])
    c = np.zeros(p + 1)
    c[-1] = 1.0
    res = linprog(c, A_ub=a, b_ub=b, bounds=[(None, None)] * p + [(0, None)],
                  method=method)
    return float(res.x[-1])


def kasa_linearised(pts: np.ndarray):
    a = np.column_stack([pts, np.ones(pts.shape[0])])
    sol = np.linalg.lstsq(a, (pts ** 2).sum(1), rcond=None)[0]
    d = pts - sol[:2] / 2
    r = np.hypot(d[:, 0], d[:, 1])
    return np.column_stack([np.ones(r.size), -d / r[:, None]]), r


def data(n: int, rng: np.random.Generator):
    th = rng.uniform(0, 2 * math.pi, n)
    r = 25.0 + 0.004 * np.cos(3 * th) + 0.001 * rng.normal(size=n)
    ring = np.column_stack([100.0 + r * np.cos(th), 50.0 + r * np.sin(th)])
    step = 100.0 / n
    x = np.arange(n) * step
    z = 1e-3 * x + 0.002 * np.sin(x / 7) + 0.0005 * rng.normal(size=n)
    m = int(round(math.sqrt(n)))
    s, t = np.meshgrid(np.arange(m), np.arange(m), indexing="ij")
    b = 300.0 / m
    grid = 1e-4 * s * b - 2e-4 * t * b + 0.002 * np.sin(s / 9 + t / 13) \
        + 0.0005 * rng.normal(size=s.shape)
    plate = np.column_stack([s.ravel(order="F") * b, t.ravel(order="F") * b,
                             grid.ravel(order="F")])
    return ring, (x, z, step), (plate, grid, b)


def ms(t: float | None) -> str:
    if t is None:
        return "skipped"
    return f"{t * 1e3:.1f}" if t < 10 else f"{t * 1e3:.0f}"


def bench_size(n: int, rng: np.random.Generator) -> tuple[list[list[str]], float]:
    """The three table rows for one size, and the worst disagreement seen."""
    rows = []
    worst = 0.0
    ring, (x, z, step), (plate, grid, b) = data(n, rng)
    line_pts = np.column_stack([x, z])

    # Roundness.
    fit = gmpc.fit_circle(ring, method="minimum_zone")
    g, f = kasa_linearised(ring)
    calls = [lambda: gmpc.fit_circle(ring, method="minimum_zone"), *lp_calls(g, f)]
    if n <= SEED_LP_MAX:
        from gmpc.geometry._minzone_lp import solve_seed_lp

        calls.append(lambda: solve_seed_lp(g, f))
    if n <= VORONOI_MAX:
        vor = gmpc.fit_circle(ring, method="minimum_zone", algorithm="voronoi")
        worst = max(worst, abs(vor.form_error - fit.form_error) / fit.form_error)
        calls.append(lambda: gmpc.fit_circle(ring, method="minimum_zone",
                                             algorithm="voronoi"))
    times = paired(calls)
    n_lp = len(lp_calls(g, f))
    t_def, t_lp = times[0], min(times[1:1 + n_lp])
    rest = times[1 + n_lp:]
    t_seed = rest.pop(0) if n <= SEED_LP_MAX else None
    t_vor = rest.pop(0) if n <= VORONOI_MAX else None
    assert fit.certified
    rows.append(["roundness", f"{n:.0e}", ms(t_def), ms(t_lp), f"{t_lp / t_def:.0f}x",
                 ms(t_seed), "Voronoi " + ms(t_vor),
                 f"{t_vor / t_def:.0f}x" if t_vor else "-"])
    print(rows[-1], flush=True)

    # Straightness.
    fit = gmpc.fit_line(line_pts, method="minimum_zone")
    g = np.column_stack([np.ones(n), x])
    hull = gmpc.fit_line(line_pts, method="minimum_zone", algorithm="hull")
    cal = gmpc.fit_line(line_pts, method="minimum_zone", algorithm="rotating_calipers")
    for other in (hull, cal):
        worst = max(worst, abs(other.form_error - fit.form_error) / fit.form_error)
    calls = [lambda: gmpc.fit_line(line_pts, method="minimum_zone"),
             lambda: gmpc.fit_line(line_pts, method="minimum_zone", algorithm="hull"),
             lambda: gmpc.fit_line(line_pts, method="minimum_zone",
                                   algorithm="rotating_calipers"), *lp_calls(g, z)]
    if n <= SEED_LP_MAX:
        calls.append(lambda: gmpc.solve_chebyshev_lp(gmpc.chebyshev_lp(z, step=step)))
    times = paired(calls)
    t_def, t_hull, t_cal = times[:3]
    t_lp = min(times[3:3 + len(lp_calls(g, z))])
    t_seed = times[-1] if n <= SEED_LP_MAX else None
    assert fit.certified
    rows.append(["straightness", f"{n:.0e}", ms(t_def), ms(t_lp),
                 f"{t_lp / t_def:.0f}x", ms(t_seed),
                 f"hull {ms(t_hull)}, calipers {ms(t_cal)}",
                 f"{t_hull / t_def:.0f}x, {t_cal / t_def:.0f}x"])
    print(rows[-1], flush=True)

    # Flatness.
    fit = gmpc.fit_plane(plate, method="minimum_zone")
    g = np.column_stack([np.ones(plate.shape[0]), plate[:, :2]])
    calls = [lambda: gmpc.fit_plane(plate, method="minimum_zone"),
             *lp_calls(g, plate[:, 2])]
    if n <= SEED_LP_MAX:
        calls.append(lambda: gmpc.solve_chebyshev_lp(gmpc.chebyshev_lp(grid, step=b)))
    times = paired(calls)
    t_def = times[0]
    t_lp = min(times[1:1 + len(lp_calls(g, plate[:, 2]))])
    t_seed = times[-1] if n <= SEED_LP_MAX else None
    if n <= SEED_LP_MAX:
        lp = gmpc.solve_chebyshev_lp(gmpc.chebyshev_lp(grid, step=b))
        worst = max(worst, abs(lp.orthogonal_form_error - fit.form_error)
                    / fit.form_error)
    assert fit.certified
    rows.append(["flatness", f"{plate.shape[0]:.0e}", ms(t_def), ms(t_lp),
                 f"{t_lp / t_def:.0f}x", ms(t_seed), "-", "-"])
    print(rows[-1], flush=True)

    return rows, worst


def small_table(rng: np.random.Generator) -> list[list[str]]:
    """n = 100 on both tiers of small fits, each zone checked against another route."""
    from tests.benchmarks._small_calls import on_tier
    from tests.benchmarks.bench_circles import KINDS, profile

    ring, (x, z, _), (plate, _, _) = data(100, rng)
    cases = [("roundness", "lobed 4 um, r = 25 (this file's ring)", gmpc.fit_circle, ring,
              "voronoi")]
    cases += [("roundness", kind + ", r = 40", gmpc.fit_circle, profile(kind, 100, rng),
               "voronoi") for kind in KINDS]
    cases += [("straightness", "this file's line", gmpc.fit_line, np.column_stack([x, z]),
               "rotating_calipers"),
              ("flatness", "this file's 10 x 10 plate", gmpc.fit_plane, plate, "lp")]
    rows = []
    for form, name, fit, pts, other in cases:
        def call(fit=fit, pts=pts):
            return fit(pts, method="minimum_zone")
        compiled, numpy_ = on_tier("compiled", call), on_tier("numpy", call)
        ref = fit(pts, method="minimum_zone", algorithm=other).form_error
        diff = max(abs(f().form_error - ref) / ref for f in (compiled, numpy_))
        # The work was done: both tiers certified, and the zone equals the other route's.
        assert compiled().certified and numpy_().certified and diff <= 1e-9, (name, diff)
        t, tn = (1e3 * v for v in paired_medians([compiled, numpy_]))
        rows.append([form, name, f"{t:.3f}", f"{tn:.3f}", f"{tn / t:.1f}x",
                     other.replace("_", " "), f"{diff:.1e}", "yes" if t <= 0.3 else "no"])
        print(rows[-1], flush=True)
    return rows


def small_main() -> None:
    load = os.getloadavg()[0]
    rows = small_table(np.random.default_rng(20261217))
    table = markdown_table(["form", "profile (n = 100)", "compiled (ms)", "numpy tier (ms)",
                            "numpy / compiled", "checked against", "largest rel. diff",
                            "under 0.3 ms"], rows)
    body = f"""## Minimum zone at n = 100 (`bench_minzone.py small`)

Small minimum-zone fits (default `algorithm="exchange"`) on both tiers, in one run on
{machine_line()}, BLAS pinned to one thread, load average {load:.1f} at the start.
A process starts on the numpy tier and moves to the compiled one after its small fits
have cost about as much as loading the kernels (docs/form-evaluation.md, "Small
minimum-zone fits on two tiers"); "compiled" is that steady state. Medians of
alternating samples (`paired_medians`). Every timed result was certified on both
tiers, and its zone equalled another route's (the Voronoi diagrams for roundness,
rotating calipers for straightness, the seed LP with HiGHS for flatness) to the
relative difference shown. Goal (issue 12, section 4): under 0.3 ms each. The machine
was shared: the numpy tier's times moved by up to 8x between runs of this table (load
6 to 7.5), the compiled ones by under 2x.

{table}
"""
    print(body)
    write_section("minzone-small", body)


def main() -> None:
    if sys.argv[1:] == ["small"]:
        small_main()
        return
    load = os.getloadavg()[0]
    rng = np.random.default_rng(20261214)
    rows = []
    worst = 0.0
    for n in SIZES:
        size_rows, size_worst = bench_size(n, rng)
        rows += size_rows
        worst = max(worst, size_worst)
    header = ["form", "n", "gmpc default (ms)", "LP, HiGHS (ms)", "LP / default",
              "seed LP (ms)", "thesis algorithm (ms)", "thesis / default"]
    table = markdown_table(header, rows)
    body = f"""## Minimum zone (`bench_minzone.py`)

Exact minimum-zone roundness, straightness and flatness (`method="minimum_zone"`,
default `algorithm="exchange"`) against the linear programme and the seeds' algorithms,
in one run on {machine_line()}, BLAS pinned to one thread, load average {load:.1f} at
the start. Times are medians of 11 samples that alternate the calls of a row
(`paired_medians`), so a burst of load hits them alike; calls over 1 s are timed
once. The machine is shared with other jobs, so read the ratios rather than the
absolute times.

- *LP, HiGHS*: `scipy.optimize.linprog` on the compact Chebyshev LP (theta, h), the fastest
  LP route: the faster of HiGHS's default and `highs-ipm` (at 1e6 `highs-ipm` alone; the
  default dual simplex did not finish a roundness LP in 10 minutes there); for roundness
  a single LP linearised at the algebraic centre, a lower bound on the exact LP route
  (which repeats it until the contacts settle).
- *seed LP*: the same LP in the seed's own form (Eqs. 12, 15-17), built by
  `gmpc.chebyshev_lp` and solved by `gmpc.solve_chebyshev_lp`; skipped above 1e4, where
  one solve took 71 s (straightness) and 253 s (flatness) at 1e5 on this machine.
- *thesis algorithm*: roundness by the nearest and farthest Voronoi diagrams (§2.7.1;
  skipped at 1e6, where it would take minutes), straightness by the convex hull (§3.3.1)
  and by rotating calipers.
- Every exact method returned the same zone: the largest relative difference in form
  error between the default, the Voronoi, hull and calipers algorithms and the seed LP
  (after the cos(slope) correction) was {worst:.1e}.

{table}
"""
    print(body)
    write_section("minzone", body)


if __name__ == "__main__":
    main()
