"""Form in space: cylindricity, straightness of a line in space, sphericity, and the
inscribed and circumscribed cylinder and sphere, against the linearised-LP route.

Run as ``PYTHONPATH=$PWD python tests/benchmarks/bench_form3d.py``. It pins BLAS to one
thread (the goals are stated for one core), prints the table and writes it to
docs/benchmarks.md.

Baseline, "LP route": the classical linearised Chebyshev LP solved by HiGHS
(``scipy.optimize.linprog``, the faster of its default and interior-point methods) on
every point, linearised once at the least-squares feature: minimise h over (R, x, h)
with |r_i - R - g_i . x| <= h (zone), or R with r_i + g_i . x <= R (enclosing), where
g_i are the derivatives of the distances at the least-squares axis or centre. The exact
route re-linearises until the contacts settle (two or three LPs), so its time here is a
lower bound. Each row checks the work: gmpc's zone is certified, no wider than least
squares, and no wider than the exact zone about the LP's own axis or centre.

Goals (issue 13): cylindricity of 1e5 points under 0.5 s and at least 20 times the LP
route; a line in space of 1e6 points under 0.5 s; sphericity of 1e5 points under 0.5 s.
"""

from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"

import math  # noqa: E402
import sys  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

import gmpc  # noqa: E402
from tests.benchmarks._report import machine_line, markdown_table, write_section  # noqa: E402
from tests.benchmarks.bench_minzone import timed  # noqa: E402


def _linprog(c, a, b, bounds, method):
    from scipy.optimize import linprog

    res = linprog(c, A_ub=a, b_ub=b, bounds=bounds, method=method)
    assert res.status == 0, res.message
    return res.x


def zone_lp(g: np.ndarray, f: np.ndarray, method: str) -> np.ndarray:
    """min h s.t. -h <= f - g theta <= h (sparse, as bench_minzone's compact LP)."""
    import scipy.sparse as sp

    n, p = g.shape
    gs = sp.csr_matrix(g)
    col = sp.csr_matrix(-np.ones((n, 1)))
    a = sp.vstack([sp.hstack([-gs, col]), sp.hstack([gs, col])]).tocsr()
    c = np.zeros(p + 1)
    c[-1] = 1.0
    return _linprog(c, a, np.concatenate([-f, f]), [(None, None)] * p + [(0, None)],
                    method)[:p]


def enclosing_lp(g: np.ndarray, f: np.ndarray, method: str) -> np.ndarray:
    """min R s.t. f_i - g_i x <= R, the variables (x, R)."""
    import scipy.sparse as sp

    n, p = g.shape
    a = sp.hstack([sp.csr_matrix(-g), sp.csr_matrix(-np.ones((n, 1)))]).tocsr()
    c = np.zeros(p + 1)
    c[-1] = 1.0
    return _linprog(c, a, -f, [(None, None)] * (p + 1), method)[:p]


def lp_time(solve, g, f) -> tuple[float, np.ndarray]:
    """The faster of HiGHS's default and its interior-point method, and the solution."""
    x = solve(g, f, "highs-ipm")
    t = timed(lambda: solve(g, f, "highs-ipm"))
    if g.shape[0] <= 100_000:
        t = min(t, timed(lambda: solve(g, f, "highs")))
    return t, x


def _frame(axis: np.ndarray) -> np.ndarray:
    helper = np.eye(3)[int(np.argmin(np.abs(axis)))]
    e1 = np.cross(helper, axis)
    e1 /= np.linalg.norm(e1)
    return np.vstack([e1, np.cross(axis, e1), axis])


def axis_linearised(pts: np.ndarray, point: np.ndarray, axis: np.ndarray):
    """Distances from the axis and the columns [1, c, s, c z, s z] of the linear model."""
    rot = _frame(axis)
    loc = (pts - point) @ rot.T
    r = np.hypot(loc[:, 0], loc[:, 1])
    c, s = loc[:, 0] / r, loc[:, 1] / r
    z = loc[:, 2]
    return r, np.column_stack([np.ones(r.size), c, s, c * z, s * z]), rot


def axis_of(theta: np.ndarray, point: np.ndarray, rot: np.ndarray):
    """The axis (point, direction) of the LP's (x0, y0, a, b)."""
    x0, y0, a, b = theta
    p = point + rot.T @ np.array([x0, y0, 0.0])
    d = rot.T @ np.array([a, b, 1.0])
    return p, d / np.linalg.norm(d)


def axis_dist(pts, p, d):
    return np.linalg.norm(np.cross(pts - p, d), axis=1)


def cylinder(n: int, rng) -> np.ndarray:
    th = rng.uniform(0, 2 * math.pi, n)
    z = rng.uniform(-20, 20, n)
    r = 10 + 0.002 * np.cos(3 * th) + 0.0005 * z / 20 + 0.001 * rng.uniform(-1, 1, n)
    pts = np.column_stack([r * np.cos(th), r * np.sin(th), z])
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    return pts @ q.T + [120.0, -80.0, 300.0]


def sphere(n: int, rng) -> np.ndarray:
    u = rng.normal(size=(n, 3))
    u /= np.linalg.norm(u, axis=1)[:, None]
    r = 25 + 0.002 * u[:, 0] * u[:, 1] + 0.001 * rng.uniform(-1, 1, n)
    return u * r[:, None] + [50.0, 60.0, -70.0]


def line(n: int, rng) -> np.ndarray:
    t = np.linspace(0, 100, n)
    pts = np.column_stack([t, 0.002 * np.sin(t / 7) + 0.001 * rng.normal(size=n),
                           0.001 * rng.normal(size=n)])
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    return pts @ q.T + [300.0, 200.0, 100.0]


def ms(t: float | None) -> str:
    if t is None:
        return "-"
    return f"{t * 1e3:.1f}" if t < 10 else f"{t * 1e3:.0f}"


def row(what, n, fit, t_fit, t_lp, goal=None):
    ratio = "-" if t_lp is None else f"{t_lp / t_fit:.2g}x"
    cells = [what, f"{n:.0e}", ms(t_fit), ms(t_lp), ratio,
             "yes" if fit.certified else "no", goal or "-"]
    print(cells, flush=True)
    return cells


def bench_cylinder(n, rng, rows):
    pts = cylinder(n, rng)
    ls = gmpc.fit_cylinder(pts)
    fit = gmpc.fit_cylinder(pts, method="minimum_zone")
    t_fit = timed(lambda: gmpc.fit_cylinder(pts, method="minimum_zone"))
    r, g, rot = axis_linearised(pts, ls.point, ls.axis)
    t_lp, theta = lp_time(zone_lp, g, r)
    p, d = axis_of(theta[1:], ls.point, rot)
    lp_zone = np.ptp(axis_dist(pts, p, d))
    assert fit.certified and fit.form_error <= ls.form_error
    assert lp_zone >= fit.form_error * (1 - 1e-12), (lp_zone, fit.form_error)
    goal = None
    if n == 100_000:
        met = t_fit < 0.5 and t_lp >= 20 * t_fit
        goal = f"< 0.5 s and >= 20x: {'met' if met else 'not met'}"
    rows.append(row("cylindricity", n, fit, t_fit, t_lp, goal))
    for method, label in (("maximum_inscribed", "inscribed cylinder"),
                          ("minimum_circumscribed", "circumscribed cylinder")):
        fit = gmpc.fit_cylinder(pts, method=method)
        t_fit = timed(lambda m=method: gmpc.fit_cylinder(pts, method=m))
        assert fit.certified
        assert (fit.radius <= ls.radius) == (method == "maximum_inscribed")
        t_lp = None
        if method == "minimum_circumscribed":
            t_lp, theta = lp_time(enclosing_lp, g[:, 1:], r)
        rows.append(row(label, n, fit, t_fit, t_lp))


def bench_line(n, rng, rows):
    pts = line(n, rng)
    ls = gmpc.fit_line(pts)
    fit = gmpc.fit_line(pts, method="minimum_zone")
    t_fit = timed(lambda: gmpc.fit_line(pts, method="minimum_zone"))
    t_lp = None
    if n <= 100_000:
        r, g, rot = axis_linearised(pts, ls.point, ls.direction)
        t_lp, theta = lp_time(enclosing_lp, g[:, 1:], r)
        p, d = axis_of(theta, ls.point, rot)
        assert 2 * axis_dist(pts, p, d).max() >= fit.form_error * (1 - 1e-12)
    assert fit.certified and fit.form_error <= ls.form_error
    goal = None
    if n == 1_000_000:
        goal = f"< 0.5 s: {'met' if t_fit < 0.5 else 'not met'}"
    rows.append(row("line in space", n, fit, t_fit, t_lp, goal))


def bench_sphere(n, rng, rows):
    pts = sphere(n, rng)
    ls = gmpc.fit_sphere(pts)
    fit = gmpc.fit_sphere(pts, method="minimum_zone")
    t_fit = timed(lambda: gmpc.fit_sphere(pts, method="minimum_zone"))
    d = pts - ls.center
    r = np.linalg.norm(d, axis=1)
    g = np.column_stack([np.ones(n), d / r[:, None]])
    t_lp, theta = lp_time(zone_lp, g, r)
    lp_zone = np.ptp(np.linalg.norm(pts - (ls.center + theta[1:]), axis=1))
    assert fit.certified and fit.form_error <= ls.form_error
    assert lp_zone >= fit.form_error * (1 - 1e-12), (lp_zone, fit.form_error)
    goal = None
    if n == 100_000:
        goal = f"< 0.5 s: {'met' if t_fit < 0.5 else 'not met'}"
    rows.append(row("sphericity", n, fit, t_fit, t_lp, goal))
    fit = gmpc.fit_sphere(pts, method="maximum_inscribed")
    t_fit = timed(lambda: gmpc.fit_sphere(pts, method="maximum_inscribed"))
    assert fit.certified and fit.radius <= ls.radius
    rows.append(row("inscribed sphere", n, fit, t_fit, None))


def main() -> None:
    rng = np.random.default_rng(20261216)
    load_start = os.getloadavg()[0]
    rows: list[list[str]] = []
    gmpc.fit_cylinder(cylinder(100, rng), method="minimum_zone")  # imports, warm-up
    for n in (1_000, 10_000, 100_000):
        bench_cylinder(n, rng, rows)
        bench_sphere(n, rng, rows)
    for n in (10_000, 100_000, 1_000_000):
        bench_line(n, rng, rows)
    header = ["evaluation", "n", "gmpc (ms)", "LP route, HiGHS (ms)", "LP / gmpc",
              "certified", "goal (issue 13)"]
    body = "\n".join([
        "## Form in space: cylinders, spheres, lines (tests/benchmarks/bench_form3d.py)",
        "",
        f"Measured on {machine_line()}, BLAS on one thread, load average "
        f"{load_start:.1f} at the start and {os.getloadavg()[0]:.1f} at the end (the "
        "machine is shared: read the ratios); medians of 5 calls (one call above 1 s). "
        "The LP route is one linearised Chebyshev LP over every point (a "
        "lower bound of its time: the exact route solves two or three); gmpc's time "
        "includes the least-squares reference, the exact solution and its global "
        "certificate.",
        "",
        markdown_table(header, rows),
    ])
    write_section("form3d", body)
    print(body)


if __name__ == "__main__":
    main()
