"""Benchmark: three-probe separation, N positions x M = 10 runs.

Goal (issue 7): N = 1000 positions x M = 10 runs solves in under 2 s on this machine.

gmpc's solve (run rotation + per-position elimination + SVD of the reduced profile
problem, with the profile covariance and the optimality check on the full sparse [C]) is
compared, in the same run, with two generic routes on the same [C]: scipy's sparse LSQR
(iterative, not rank-revealing) and numpy's dense SVD (rank-revealing; only where [C]
fits in memory as a dense matrix).

Each configuration runs in a child process, once with single-threaded BLAS and once
with the BLAS default: on a shared machine the default oversubscribes the cores.

Run: PYTHONPATH=$PWD python tests/benchmarks/bench_separation.py
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
M = 10
SPACING = 18_000.0
SIZES = (23, 200, 1000)
_THREAD_VARS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def readings(n, rng):
    import numpy as np

    from gmpc.separation import model_readings

    x = np.arange(n + 2.0) / (n + 1)
    profile = 20 * np.sin(3 * x) + 5 * np.cos(17 * x)
    runs = [model_readings(profile, 100 * rng.standard_normal(n), rng.standard_normal(n),
                           -3.0) for _ in range(M)]
    return np.stack(runs) + 0.3 * rng.standard_normal((M, n, 3))


def child() -> None:
    """Measure every size in this process; print one JSON row per size."""
    import numpy as np
    from scipy.sparse.linalg import lsqr

    from gmpc.separation import coefficient_matrix, readings_vector, separate
    from tests.benchmarks._report import median_time

    rng = np.random.default_rng(0)
    for n in SIZES:
        y = readings(n, rng)
        c = coefficient_matrix(n, M, "complete")
        s = readings_vector(y)
        row = {"n": n, "shape": list(c.shape)}
        row["solve"] = median_time(lambda y=y: separate(y, spacing=SPACING, kb=-3.0,
                                                        draws=0, mz_draws=0),
                                   repeat=5, min_time=0.0)
        row["full"] = median_time(lambda y=y: separate(y, spacing=SPACING, kb=-3.0),
                                  repeat=3, min_time=0.0)
        row["lsqr"] = median_time(lambda c=c, s=s: lsqr(c, s, atol=1e-12, btol=1e-12,
                                                        iter_lim=50_000),
                                  repeat=1, min_time=0.0, warmup=0)
        out = lsqr(c, s, atol=1e-12, btol=1e-12, iter_lim=50_000)
        row["lsqr_stop"] = [int(out[1]), int(out[2]),
                            float(np.abs(c.T @ (s - c @ out[0])).max())]
        row["svd"] = None
        if c.shape[1] <= 3000:
            dense = c.toarray()
            row["svd"] = median_time(lambda d=dense: np.linalg.svd(d, full_matrices=False),
                                     repeat=1, min_time=0.0, warmup=0)
        print(json.dumps(row), flush=True)


def run_child(threads: str | None) -> list[dict]:
    env = dict(os.environ)
    for var in _THREAD_VARS:
        env.pop(var, None)
        if threads is not None:
            env[var] = threads
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    done = subprocess.run([sys.executable, __file__, "--child"], env=env, check=True,
                          capture_output=True, text=True)
    return [json.loads(line) for line in done.stdout.splitlines() if line.strip()]


def main() -> None:
    sys.path.insert(0, str(ROOT))
    from tests.benchmarks._report import machine_line, markdown_table, write_section

    load = os.getloadavg()[0]
    rows = []
    for label, threads in (("1 thread", "1"), ("BLAS default", None)):
        for r in run_child(threads):
            istop, its, grad = r["lsqr_stop"]
            gb = r["shape"][0] * r["shape"][1] * 8 / 1e9
            svd = (f"{r['svd']:.3f} ({r['svd'] / r['solve']:.0f}x)" if r["svd"] is not None
                   else f"not run ({gb:.1f} GB dense)")
            rows.append([label, r["n"], f"{r['shape'][0]} x {r['shape'][1]}",
                         f"{r['solve']:.3f}", f"{r['full']:.3f}",
                         f"{r['lsqr']:.3f} ({r['lsqr'] / r['solve']:.0f}x; istop {istop}, "
                         f"{its} it., max C^T r {grad:.1e})", svd])
    header = ["BLAS", "N", "[C] rows x unknowns", "gmpc solve (s)",
              "gmpc with straightness uncertainty (s)", "scipy LSQR on [C] (s, ratio)",
              "numpy dense SVD of [C] (s, ratio)"]
    body = (
        "## Three-probe error separation (`gmpc.separation.separate`)\n\n"
        f"M = {M} runs, complete model, k_B given. *gmpc solve*: the rank-revealing solve "
        "with the profile covariance and the optimality check on the full sparse [C] "
        "(`draws=0`). *With straightness uncertainty*: the defaults (1000 least-squares "
        "and 200 minimum-zone Monte Carlo draws, each at two levels). LSQR (tolerances "
        "1e-12) gives no rank information, and on this ill-conditioned, rank-deficient "
        "[C] it stops on its condition limit (istop 3) short of a least-squares solution "
        "(max |C^T r| far from 0), while gmpc's solutions pass that check. The dense SVD "
        "is rank-revealing but needs [C] in memory. Ratios are against gmpc's solve. "
        "Goal: N = 1000 in under 2 s.\n\n"
        + markdown_table(header, rows)
        + f"\n\nMedians on {machine_line()}, load average {load:.1f} at the start; the "
          "machine is shared with other jobs, so the times are noisy: read the ratios. "
          "With the BLAS default, other jobs' threads and ours compete for the 2 cores, "
          "which can slow the SVD many times over; single-threaded BLAS is steadier "
          "there.\n")
    write_section("separation", body)


if __name__ == "__main__":
    if "--child" in sys.argv:
        sys.path.insert(0, str(ROOT))
        child()
    else:
        main()
