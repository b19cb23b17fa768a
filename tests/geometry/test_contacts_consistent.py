"""A contact's deviation is the point's entry in `deviations`, for every fit method.

Users read contacts and deviations side by side (the CLI prints one, `--csv` writes the
other), so the two must be the same number about the same reference feature.
"""

import numpy as np
import pytest

import gmpc


def _ring(rng, n, dim):
    if dim == 2:
        t = rng.uniform(0, 2 * np.pi, n)
        return np.c_[np.cos(t), np.sin(t)] * (10 + 0.01 * rng.standard_normal((n, 1)))
    if dim == 3:
        v = rng.standard_normal((n, 3))
        return v / np.linalg.norm(v, axis=1)[:, None] * (10 + 0.01 * rng.standard_normal((n, 1)))
    t, z = rng.uniform(0, 2 * np.pi, n), rng.uniform(0, 30, n)
    return np.c_[10 * np.cos(t), 10 * np.sin(t), z] + 0.01 * rng.standard_normal((n, 3))


def _cases():
    rng = np.random.default_rng(3)
    x = np.linspace(0, 10, 50)
    line2 = np.c_[x, 0.01 * rng.standard_normal(50)]
    line3 = np.c_[x, 0.01 * rng.standard_normal((50, 2))]
    plane = np.c_[rng.uniform(0, 10, (60, 2)), 0.01 * rng.standard_normal(60)]
    size = ["minimum_zone", "maximum_inscribed", "minimum_circumscribed"]
    return ([("line", gmpc.fit_line, line2, "minimum_zone"),
             ("line in space", gmpc.fit_line, line3, "minimum_zone"),
             ("plane", gmpc.fit_plane, plane, "minimum_zone")]
            + [("circle", gmpc.fit_circle, _ring(rng, 60, 2), m) for m in size]
            + [("sphere", gmpc.fit_sphere, _ring(rng, 80, 3), m) for m in size]
            + [("cylinder", gmpc.fit_cylinder, _ring(rng, 120, "cyl"), m) for m in size])


@pytest.mark.parametrize(("name", "fit", "points", "method"), _cases(),
                         ids=lambda v: v if isinstance(v, str) else "")
def test_contact_deviation_is_the_points_deviation(name, fit, points, method):
    result = fit(points, method=method)
    assert len(result.contacts) >= 3
    for c in result.contacts:
        assert c.deviation == pytest.approx(result.deviations[c.index], abs=1e-12), name
