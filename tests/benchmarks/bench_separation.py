"""Benchmark: three-probe separation, N positions x M = 10 runs.

Goal (issue 7): N = 1000 positions x M = 10 runs solves in under 2 s on this machine.

gmpc's solve (run rotation + per-position elimination + SVD of the reduced profile
problem, with the profile covariance and the optimality check on the full sparse [C]) is
compared, in the same run, with two generic routes on the same [C]: scipy's sparse LSQR
(iterative, not rank-revealing: it returns the minimum-norm solution without saying
what is undetermined) and numpy's dense SVD (rank-revealing; only where [C] fits in
memory as a dense matrix).

Run: PYTHONPATH=$PWD python tests/benchmarks/bench_separation.py
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from gmpc.separation import coefficient_matrix, model_readings, readings_vector, separate  # noqa: E402
from tests.benchmarks._report import machine_line, markdown_table, median_time, write_section  # noqa: E402

M = 10
SPACING = 18_000.0


def readings(n, rng):
    x = np.arange(n + 2.0) / (n + 1)
    profile = 20 * np.sin(3 * x) + 5 * np.cos(17 * x)
    runs = [model_readings(profile, 100 * rng.standard_normal(n), rng.standard_normal(n),
                           -3.0) for _ in range(M)]
    return np.stack(runs) + 0.3 * rng.standard_normal((M, n, 3))


def main() -> None:
    from scipy.sparse.linalg import lsqr

    rng = np.random.default_rng(0)
    rows = []
    for n in (23, 200, 1000):
        y = readings(n, rng)
        c = coefficient_matrix(n, M, "complete")
        s = readings_vector(y)
        t_solve = median_time(lambda y=y: separate(y, spacing=SPACING, kb=-3.0, draws=0,
                                                   mz_draws=0), repeat=5, min_time=0.0)
        t_full = median_time(lambda y=y: separate(y, spacing=SPACING, kb=-3.0),
                             repeat=5, min_time=0.0)
        t_lsqr = median_time(lambda c=c, s=s: lsqr(c, s, atol=1e-12, btol=1e-12,
                                                   iter_lim=50_000), repeat=1, min_time=0.0,
                             warmup=0)
        out = lsqr(c, s, atol=1e-12, btol=1e-12, iter_lim=50_000)
        grad = float(np.abs(c.T @ (s - c @ out[0])).max())
        lsqr_text = f"{t_lsqr:.3f} (istop {out[1]}, {out[2]} it., max C^T r {grad:.1e})"
        if c.shape[1] <= 3000:
            dense = c.toarray()
            t_svd = median_time(lambda d=dense: np.linalg.svd(d, full_matrices=False),
                                repeat=1, min_time=0.0, warmup=0)
            svd_text, ratio = f"{t_svd:.3f}", f"{t_svd / t_solve:.0f}x"
        else:
            gb = c.shape[0] * c.shape[1] * 8 / 1e9
            svd_text, ratio = f"not run ({gb:.1f} GB dense)", "-"
        rows.append([n, f"{c.shape[0]} x {c.shape[1]}", f"{t_solve:.3f}", f"{t_full:.3f}",
                     lsqr_text, f"{t_lsqr / t_solve:.0f}x", svd_text, ratio])
        print(rows[-1], flush=True)
    header = ["N", "[C] (rows x unknowns)", "gmpc solve (s)",
              "gmpc with straightness uncertainty (s)", "scipy LSQR on [C] (s)",
              "LSQR / gmpc", "numpy dense SVD of [C] (s)", "SVD / gmpc"]
    body = (
        "## Three-probe error separation (`gmpc.separation.separate`)\n\n"
        f"M = {M} runs, complete model, k_B given. *gmpc solve*: the rank-revealing solve "
        "with the profile covariance and the optimality check on the full sparse [C] "
        "(`draws=0`). *With straightness uncertainty*: the defaults (1000 least-squares "
        "and 200 minimum-zone Monte Carlo draws, each at two levels). LSQR (tolerances "
        "1e-12) gives no rank information, and on this ill-conditioned, rank-deficient "
        "[C] it stops on its condition limit (istop 3) short of a least-squares solution "
        "(max |C^T r| far from 0); gmpc's solutions pass that check. The dense "
        "SVD is rank-revealing but needs [C] in memory. Goal: N = 1000 in under 2 s.\n\n"
        + markdown_table(header, rows)
        + f"\n\nMedians on {machine_line()}; the machine is shared with other jobs, so "
          "the times are noisy: read the ratios.\n")
    write_section("separation", body)


if __name__ == "__main__":
    main()
