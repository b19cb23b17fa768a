"""The compiled passes of the 3-D fits give the same bits as the numpy expressions.

Reference: the numpy formulas written out here (local coordinates rows . (q - origin),
distances from an axis and from a centre), on sets above the size from which the
compiled kernels are used.
"""

from __future__ import annotations

import numpy as np

from gmpc.geometry import _form3d_charts as charts

N = charts.JIT_MIN + 7


def _data(seed):
    rng = np.random.default_rng(seed)
    q = rng.normal(size=(N, 3))
    rot = np.linalg.qr(rng.normal(size=(3, 3)))[0]
    return q, charts.Cloud(q), rng.normal(size=3), rot


def test_local_coordinates_and_distances_match_numpy_bit_for_bit():
    q, cloud, origin, rot = _data(1)
    d = [q[:, k] - origin[k] for k in range(3)]
    want = [d[0] * r[0] + d[1] * r[1] + d[2] * r[2] for r in rot]
    got = charts.rotate(cloud, origin, rot)
    assert all(np.array_equal(g, w) for g, w in zip(got, want, strict=True))
    (z,) = charts.rotate(cloud, origin, rot[2])
    assert np.array_equal(z, want[2])
    axis = charts.AxisChart(cloud, origin, rot, -1.0, 1.0)
    assert np.array_equal(axis.radii(), np.sqrt(want[0] ** 2 + want[1] ** 2))
    centre = charts.CentreChart(cloud, origin)
    assert np.array_equal(centre.radii(), np.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]))


def test_small_sets_and_plain_arrays_stay_on_numpy():
    q, cloud, origin, rot = _data(2)
    assert charts._compiled(cloud)
    assert not charts._compiled(q) and not charts._compiled(charts.Cloud(q[:1000]))
    got = charts.rotate(q, origin, rot)
    assert np.allclose(np.column_stack(got), (q - origin) @ rot.T, rtol=0, atol=1e-14)
