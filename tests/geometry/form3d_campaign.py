"""The verification campaign behind the figures in docs/form-evaluation.md, "Form in space".

Run as ``PYTHONPATH=$PWD python tests/geometry/form3d_campaign.py [cases]`` (default 40
cases per criterion; not collected by pytest, which runs a few of each in
test_form3d_search.py and test_form3d_constructed.py). For each criterion it reports:

* constructed optima: the largest relative error of gmpc's zone (or radius) against the
  constructed one, and how many were certified;
* independent search: on random data (a few lobes, a taper, noise; any orientation;
  offsets to 500), Nelder-Mead from 8 starts (the least-squares feature and random
  perturbations at two scales) minimising the true criterion; the largest amount by
  which it beat gmpc (relative; negative means it never reached gmpc's value) and the
  median amount by which it fell short;
* how many results were certified, and the median time per fit.
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

import gmpc  # noqa: E402
from tests.geometry._form3d_cases import (  # noqa: E402
    constructed_cylinder,
    constructed_line,
    constructed_sphere,
    search_axis,
    search_centre,
)
from tests.geometry.test_form3d_search import (  # noqa: E402
    random_cylinder,
    random_line,
    random_sphere,
)

NAMES = {"mz": "minimum_zone", "mic": "maximum_inscribed", "mcc": "minimum_circumscribed"}


def _value(fit, kind):
    return {"mz": fit.form_error, "mcc": fit.radius, "mic": -fit.radius}[kind]


def constructed(cases: int):
    rows = []
    for label, make, call in (
            ("cylindricity", lambda r: constructed_cylinder(r, "mz", offset=r.uniform(
                -1000, 1000, 3)), lambda p: gmpc.fit_cylinder(p, method="minimum_zone")),
            ("inscribed cylinder", lambda r: constructed_cylinder(r, "mic", offset=r.uniform(
                -1000, 1000, 3)), lambda p: gmpc.fit_cylinder(p, method="maximum_inscribed")),
            ("circumscribed cylinder", lambda r: constructed_cylinder(
                r, "mcc", offset=r.uniform(-1000, 1000, 3)),
             lambda p: gmpc.fit_cylinder(p, method="minimum_circumscribed")),
            ("line in space", lambda r: constructed_line(r, offset=r.uniform(-1000, 1000, 3)),
             lambda p: gmpc.fit_line(p, method="minimum_zone")),
            ("sphericity", lambda r: constructed_sphere(r, "mz", offset=r.uniform(
                -1000, 1000, 3)), lambda p: gmpc.fit_sphere(p, method="minimum_zone")),
            ("inscribed sphere", lambda r: constructed_sphere(r, "mic", offset=r.uniform(
                -1000, 1000, 3)), lambda p: gmpc.fit_sphere(p, method="maximum_inscribed"))):
        rng = np.random.default_rng(2026)
        worst, cert, times = 0.0, 0, []
        for _ in range(cases):
            pts, value, _ = make(rng)
            t0 = time.perf_counter()
            fit = call(pts)
            times.append(time.perf_counter() - t0)
            got = fit.form_error if label.startswith(("cylindricity", "sphericity", "line")) \
                else fit.radius
            worst = max(worst, abs(got - value) / value)
            cert += bool(fit.certified)
        rows.append((label, cases, worst, cert, statistics.median(times)))
        print(f"constructed  {label:24s} n={cases} worst rel err {worst:.2g} "
              f"certified {cert}/{cases} median {statistics.median(times):.3f} s",
              flush=True)
    return rows


def searched(cases: int):
    rows = []
    specs = [("cylinder", k) for k in ("mz", "mic", "mcc")] + [("sphere", "mz"),
                                                                ("sphere", "mic"),
                                                                ("line", "mcc")]
    for feature, kind in specs:
        rng = np.random.default_rng(4711)
        beat, short, cert, times = -np.inf, [], 0, []
        for _ in range(cases):
            pts = {"cylinder": random_cylinder, "sphere": random_sphere,
                   "line": random_line}[feature](rng, 120)
            method = NAMES[kind] if feature != "line" else "minimum_zone"
            fit_fn = getattr(gmpc, f"fit_{feature}")
            t0 = time.perf_counter()
            fit = fit_fn(pts, method=method)
            times.append(time.perf_counter() - t0)
            ls = fit_fn(pts)
            if feature == "sphere":
                mine = _value(fit, kind)
                best = search_centre(pts, kind, ls.center, starts=8, spread=(0.02, 1.0),
                                     rng=rng)
            else:
                mine = _value(fit, kind) if feature == "cylinder" else 0.5 * fit.form_error
                axis = ls.axis if feature == "cylinder" else ls.direction
                spread = (0.02, 0.5) if feature == "cylinder" else (0.002, 0.01)
                best = search_axis(pts, kind, ls.point, axis, starts=8, spread=spread,
                                   rng=rng)
            rel = (mine - best) / abs(mine)  # > 0: the search beat gmpc
            beat = max(beat, rel)
            short.append(-rel)
            cert += bool(fit.certified)
        label = f"{feature} {kind}"
        rows.append((label, cases, beat, statistics.median(short), cert,
                     statistics.median(times)))
        print(f"search       {label:24s} n={cases} max beat {beat:.2g} median shortfall "
              f"{statistics.median(short):.2g} certified {cert}/{cases} median "
              f"{statistics.median(times):.3f} s", flush=True)
    return rows


def main() -> None:
    cases = int(sys.argv[1]) if len(sys.argv) > 1 else 40
    constructed(cases)
    searched(cases)


if __name__ == "__main__":
    main()
