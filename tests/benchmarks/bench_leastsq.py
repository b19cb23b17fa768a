"""Least-squares circle and plane: gmpc against scikit-spatial, circle-fit and engeom.

Accuracy is measured against answers known by construction (deviations orthogonal to
the Jacobian, tests/geometry/_constructed.py) and against NIST's reference pairs; time
is the median of repeated calls, all in one run on one machine. Requires the `bench`
extra: ``pip install ".[bench]"``.

Run: ``python tests/benchmarks/bench_leastsq.py``. BLAS and engeom's rayon pool are
pinned to one thread, so every peer runs on one core.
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
from tests._support import DATASETS, load_csv, nist_reference  # noqa: E402
from tests.benchmarks._report import (  # noqa: E402
    machine_line,
    markdown_table,
    median_time,
    progress,
    write_section,
)
from tests.geometry import _constructed as C  # noqa: E402


def _circle_peers():
    peers = {"gmpc": lambda p: _gm_circle(p)}
    try:
        from skspatial.objects import Circle

        def sk(p):
            c = Circle.best_fit(p)
            return np.asarray(c.point, float), float(c.radius)

        peers["scikit-spatial"] = sk
    except ImportError:
        pass
    try:
        import circle_fit

        def cf_std(p):
            xc, yc, r, _ = circle_fit.standardLSQ(p)
            return np.array([xc, yc]), float(r)

        def cf_hyper(p):
            xc, yc, r, _ = circle_fit.hyperLSQ(p)
            return np.array([xc, yc]), float(r)

        peers["circle-fit standardLSQ"] = cf_std
        peers["circle-fit hyperLSQ"] = cf_hyper
    except ImportError:
        pass
    try:
        from engeom.geom2 import Circle2

        def eg(p):
            c = Circle2.from_fit(p)
            return np.array([c.x, c.y]), float(c.r)

        peers["engeom"] = eg
    except ImportError:
        pass
    return peers


# The peer tables time gmpc in its steady state: fits of up to 4096 points on the
# compiled tier (the tier table below compares the two tiers and first calls).
def _gm_circle(p):
    from tests.benchmarks._small_calls import on_tier

    f = on_tier("compiled", lambda: gmpc.fit_circle(p))()
    return f.center, f.radius


def _gm_plane(p):
    from tests.benchmarks._small_calls import on_tier

    f = on_tier("compiled", lambda: gmpc.fit_plane(p))()
    return f.point, f.normal


def _plane_peers():
    peers = {"gmpc": lambda p: _gm_plane(p)}
    try:
        from skspatial.objects import Plane

        def sk(p):
            pl = Plane.best_fit(p, full_matrices=False)
            return np.asarray(pl.point, float), np.asarray(pl.normal, float)

        peers["scikit-spatial"] = sk
    except ImportError:
        pass
    try:
        from engeom.geom3 import Plane3

        def eg(p):
            pl = Plane3.from_fit(p)
            n = np.array([pl.a, pl.b, pl.c])
            # engeom stores a x + b y + c z = d with a unit normal.
            return pl.d * n, n

        peers["engeom"] = eg
    except ImportError:
        pass
    return peers


def _circle_error(res, center, radius):
    c, r = res
    if not (np.all(np.isfinite(c)) and math.isfinite(r)):
        return math.inf
    return max(float(np.abs(np.asarray(c)[:2] - center[:2]).max()), abs(r - radius))


def _plane_error(res, point, normal):
    p, n = res
    n = np.asarray(n, float) / np.linalg.norm(n)
    ang = min(np.abs(n - normal).max(), np.abs(n + normal).max())
    offset = abs(float((np.asarray(p) - point) @ normal))
    return max(ang, offset)


def _try_error(fit, pts, measure):
    try:
        return measure(fit(pts))
    except Exception:  # noqa: BLE001 - a peer failing is a result
        return math.inf


def _fmt_err(e):
    return "fails" if not math.isfinite(e) else f"{e:.1e}"


def _fmt_t(t):
    return f"{t * 1e3:.3g} ms" if t < 1 else f"{t:.3g} s"


def tier_table(rng) -> tuple[list[list[str]], list[list[str]]]:
    """Small sets on each tier against engeom (paired), and first calls of a process."""
    from engeom.geom2 import Circle2, Line2
    from engeom.geom3 import Plane3, Sphere3

    from tests.benchmarks._small_calls import (
        first_call_ms,
        on_tier,
        paired_on_tiers,
        same_as_engeom,
    )

    rows, first = [], []
    for n in (10, 100, 1000):
        center = np.array([812.5, -433.2])
        ring = C.circle2d(rng, n=n, center=center, radius=40.0, amplitude=2e-3)
        normal = np.array([0.2, -0.3, 0.93]) / np.linalg.norm([0.2, -0.3, 0.93])
        plate = C.plane(rng, n=n, point=np.array([512.0, -300.0, 95.0]), normal=normal,
                        amplitude=2e-3)
        edge = C.line(rng, n=n, point=np.array([512.0, -300.0]),
                      direction=np.array([0.96, 0.28]), amplitude=2e-3)
        ball = C.sphere(rng, n=n, center=np.array([512.0, -300.0, 95.0]), radius=12.7,
                        amplitude=2e-3)
        for name, pts, ours, theirs in (("line", edge, gmpc.fit_line, Line2.from_fit),
                                        ("circle", ring, gmpc.fit_circle, Circle2.from_fit),
                                        ("plane", plate, gmpc.fit_plane, Plane3.from_fit),
                                        ("sphere", ball, gmpc.fit_sphere, Sphere3.from_fit)):
            compiled = on_tier("compiled", lambda ours=ours, pts=pts: ours(pts))
            numpy_ = on_tier("numpy", lambda ours=ours, pts=pts: ours(pts))
            peer = theirs(pts)
            assert same_as_engeom(name, compiled(), peer)
            assert same_as_engeom(name, numpy_(), peer)
            t, tn, te = (1e3 * x for x in paired_on_tiers(
                lambda ours=ours, pts=pts: ours(pts), lambda theirs=theirs, pts=pts: theirs(pts)))
            rows.append([name, f"{n}", f"{t:.4f}", f"{tn:.3f}", f"{te:.4f}",
                         f"{t / te:.1f}", f"{tn / te:.0f}"])
            if n == 1000:
                first.append([name, f"{n}"] + [f"{first_call_ms(name, pts, who):.2f}"
                                              for who in ("auto", "always", "engeom")])
            print(rows[-1], flush=True)
    return rows, first


def main() -> None:
    rng = np.random.default_rng(20261214)
    sizes = [1_000, 100_000, 1_000_000]
    lines = [f"Measured on {machine_line()}, BLAS and engeom pinned to one thread, load "
             f"average {os.getloadavg()[0]:.1f} at the start. Errors are the largest of "
             "the centre and radius (circle) or normal and offset (plane) errors against the known "
             "answer, in mm; times are medians."]

    # --- circles -----------------------------------------------------------------
    peers = _circle_peers()
    header = ["case"] + [f"{name}" for name in peers]
    rows = []
    nist_worst = {name: 0.0 for name in peers}
    for path in sorted((DATASETS / "nist").glob("nist_l2_circle2d_*.csv")):
        _, pts = load_csv(path)
        ref = nist_reference(path)
        keep = [i for i in range(3) if np.ptp(pts[:, i]) > 0]
        center, radius = ref["centre"][keep], ref["diameter"] / 2
        for name, fit in peers.items():
            try:
                err = _circle_error(fit(pts[:, keep]), center, radius)
            except Exception:  # noqa: BLE001 - a peer failing is a result
                err = math.inf
            nist_worst[name] = max(nist_worst[name], err)
    rows.append(["NIST 2-D circles (5 sets), worst error"]
                + [_fmt_err(nist_worst[n]) for n in peers])
    arc_pts = C.circle2d(rng, n=1_000, center=np.array([812.5, -433.2]), radius=40.0,
                         arc_deg=20, amplitude=2e-3)
    rows.append(["20-degree arc, 1e3 points, error"]
                + [_fmt_err(_circle_error(f(arc_pts), np.array([812.5, -433.2]), 40.0))
                   for f in peers.values()])
    times_1e6 = {}
    for n in progress(sizes, "circle sizes"):
        center = np.array([812.5, -433.2])
        pts = C.circle2d(rng, n=n, center=center, radius=40.0, amplitude=2e-3)
        errs, times = [], []
        for name, fit in peers.items():
            errs.append(_try_error(fit, pts, lambda r, c=center: _circle_error(r, c, 40.0)))
            t = median_time(lambda fit=fit, pts=pts: fit(pts), repeat=5 if n < 1e6 else 7)
            times.append(t)
            if n == 1_000_000:
                times_1e6[name] = t
        rows.append([f"full circle, {n:.0e} points, error"] + [_fmt_err(e) for e in errs])
        rows.append([f"full circle, {n:.0e} points, time"] + [_fmt_t(t) for t in times])
    circle_table = markdown_table(header, rows)
    ratio = times_1e6.get("engeom", math.nan) / times_1e6["gmpc"]

    # --- planes ------------------------------------------------------------------
    ppeers = _plane_peers()
    pheader = ["case"] + list(ppeers)
    prows = []
    path = DATASETS / "nist" / "nist_l2_plane_pla22.csv"
    _, pts = load_csv(path)
    ref = nist_reference(path)
    prows.append(["NIST plane pla22, error"] + [
        _fmt_err(_plane_error(f(pts), ref["point on plane"], ref["unit normal"]))
        for f in ppeers.values()])
    ptimes_1e6 = {}
    for n in progress(sizes, "plane sizes"):
        point = np.array([512.0, -300.0, 95.0])
        normal = np.array([0.2, -0.3, 0.93])
        normal /= np.linalg.norm(normal)
        pts = C.plane(rng, n=n, point=point, normal=normal, amplitude=2e-3)
        errs, times = [], []
        for name, fit in ppeers.items():
            errs.append(_try_error(fit, pts, lambda r, p=point, m=normal: _plane_error(r, p, m)))
            t = median_time(lambda fit=fit, pts=pts: fit(pts), repeat=5 if n < 1e6 else 7)
            times.append(t)
            if n == 1_000_000:
                ptimes_1e6[name] = t
        prows.append([f"{n:.0e} points, error"] + [_fmt_err(e) for e in errs])
        prows.append([f"{n:.0e} points, time"] + [_fmt_t(t) for t in times])
    plane_table = markdown_table(pheader, prows)
    pratio = ptimes_1e6.get("engeom", math.nan) / ptimes_1e6["gmpc"]

    tiers, first = tier_table(rng)
    body = "\n\n".join([
        "## Least-squares circle and plane against peers",
        lines[0],
        "### Circle",
        circle_table,
        f"At 1e6 points engeom's median time is {ratio:.2f}x gmpc's "
        "(above 1 means gmpc is faster).",
        "### Plane",
        plane_table,
        f"At 1e6 points engeom's median time is {pratio:.2f}x gmpc's.",
        "### Small sets: the compiled and numpy tiers",
        "Fits of up to 4096 points start on numpy and move to compiled kernels once their "
        "time adds up to the one-off cost of loading those (docs/least-squares.md, \"Small "
        "fits\"). Compiled is the steady state after the switch (each tier timed for a "
        "whole block, paired with engeom). Paired medians (ms); "
        "every timed result matched engeom's radius, normal or direction to 1e-9.",
        markdown_table(["fit", "n", "gmpc compiled", "gmpc numpy", "engeom",
                        "compiled / engeom", "numpy / engeom"], tiers),
        "First call in a fresh process, imports excluded (median of 5 processes, ms): "
        "the default (\"auto\", numpy), straight to the kernels (\"always\", which "
        "loads numba and the cached kernels), and engeom.",
        markdown_table(["fit", "n", "gmpc auto", "gmpc always", "engeom"], first),
    ])
    write_section("leastsq", body)
    print(body)


if __name__ == "__main__":
    main()
