"""The grid of Monte Carlo checks of the detection formulas (issue 4's acceptance).

Run ``PYTHONPATH=. python -m tests.planning.montecarlo_grid`` for the summary table
quoted in docs/planning.md; tests/planning/test_montecarlo.py asserts on the same grid.
"""

from __future__ import annotations

from shapely.geometry import Point, box

from gmpc.planning import simulate_detection

FACE = box(0, 0, 100, 60).difference(Point(50, 30).buffer(12))

CIRCLE = [dict(feature="circle", cone_angle=theta, n_points=n, layout=layout)
          for theta in (2.0, 5.0, 12.0, 40.0)
          for n in (3, 10, 36, 100)
          for layout in ("equal", "inclusive", "jittered", "random")]
LINE = [dict(feature="line", defect_width=w, length=100.0, n_points=n, layout=layout)
        for w in (1.0, 7.0)
        for n in (3, 13, 40)
        for layout in ("equal", "inclusive", "jittered", "random")]
PLANE = [dict(feature="plane", defect_area=a, face=FACE, defect_shape=shape, n_points=n,
              layout=layout)
         for shape in ("disk", "square")
         for a in (20.0, 150.0)
         for n in (10, 60)
         for layout in ("grid", "hammersley", "halton", "random")]
DEPTH = [
    dict(feature="circle", cone_angle=5.0, n_points=36, layout=layout, depth=0.01,
         noise=0.004, threshold=0.008)
    for layout in ("equal", "inclusive", "jittered", "random")
] + [
    dict(feature="circle", cone_angle=50.0, n_points=18, layout="equal", depth=1.0,
         noise=0.4, threshold=0.5),
    dict(feature="line", defect_width=7.0, length=100.0, n_points=13, layout="jittered",
         depth=1.0, noise=0.5),
    dict(feature="line", defect_width=7.0, length=100.0, n_points=13, layout="equal",
         depth=1.0, noise=0.3, threshold=0.6),
    dict(feature="plane", defect_area=150.0, face=FACE, n_points=60, layout="halton",
         depth=1.0, noise=0.4, threshold=0.6),
    dict(feature="plane", defect_area=150.0, face=FACE, n_points=60, layout="random",
         depth=1.0, noise=0.4, threshold=0.6),
]
GRID = CIRCLE + LINE + PLANE + DEPTH


def run_grid(*, confidence: float = 0.99, seed: int = 20261214):
    """Run every cell; trials 20000 on circles and lines, 10000 on faces."""
    out = []
    for i, cell in enumerate(GRID):
        kw = dict(cell)
        trials = 10_000 if kw["feature"] == "plane" else 20_000
        check = simulate_detection(kw.pop("feature"), trials=trials, confidence=confidence,
                                   rng=seed + i, **kw)
        out.append((cell, check))
    return out


def summary(results) -> str:
    """A markdown table: cells and misses per family."""
    from collections import defaultdict

    fam = defaultdict(lambda: [0, 0, 0.0])
    for cell, check in results:
        name = cell["feature"] + (", with depth" if "depth" in cell else "")
        comps = [check.detection] + ([check.flagging] if "depth" in cell else [])
        for c in comps:
            f = fam[name]
            f[0] += 1
            f[1] += not c.consistent
            half = (c.high - c.low) / 2
            f[2] = max(f[2], abs(c.predicted - c.observed) / half if half > 0 else 0.0)
    rows = ["| family | comparisons | outside the 99% interval "
            "| largest |P - observed| / half-width |",
            "|---|---|---|---|"]
    for name, (n, miss, worst) in fam.items():
        rows.append(f"| {name} | {n} | {miss} | {worst:.2f} |")
    return "\n".join(rows)


if __name__ == "__main__":
    print(summary(run_grid()))  # noqa: T201
