"""Straightness and flatness on small integer point sets against exhaustive enumeration.

Integer coordinates give ties (several points on one zone line, repeated abscissae),
where an exchange can stop without alternation. The narrowest strip is parallel to a
line through two points; the narrowest slab to a plane through three points or to two
point-pair directions (Houle and Toussaint), so trying every such direction is exact.
"""

import itertools

import numpy as np
import pytest

import gmpc


def _brute_line(p):
    best = np.inf
    for i, j in itertools.combinations(range(len(p)), 2):
        d = p[j] - p[i]
        if not d.any():  # a repeated point gives no direction
            continue
        n = np.array([-d[1], d[0]]) / np.hypot(*d)
        proj = p @ n
        best = min(best, proj.max() - proj.min())
    return best


def _brute_plane(p):
    idx = range(len(p))
    normals = [np.cross(p[j] - p[i], p[k] - p[i]) for i, j, k in itertools.combinations(idx, 3)]
    pairs = list(itertools.combinations(idx, 2))
    normals += [np.cross(p[b] - p[a], p[d] - p[c])
                for (a, b), (c, d) in itertools.combinations(pairs, 2)]
    best = np.inf
    for n in normals:
        m = np.linalg.norm(n)
        if m > 1e-12:
            proj = p @ (n / m)
            best = min(best, proj.max() - proj.min())
    return best


def test_three_points_sharing_an_abscissa_in_the_least_squares_frame():
    # [a, -2a, a]: no alternating reference exists in the least-squares frame.
    fit = gmpc.fit_line(np.array([[0.0, 1.0], [1.0, -2.0], [2.0, 1.0]]), method="minimum_zone")
    assert fit.form_error == pytest.approx(6 / np.sqrt(10), rel=1e-12)  # 3 * 2 / sqrt(10)
    assert fit.certified
    assert not any("prove it global" in n for n in fit.notes)


@pytest.mark.parametrize("seed", range(3))
def test_integer_lines_match_enumeration(seed):
    rng = np.random.default_rng(seed)
    checked = 0
    for _ in range(150):
        p = rng.integers(-3, 4, size=(int(rng.integers(3, 8)), 2)).astype(float)
        if np.linalg.matrix_rank(p - p[0]) < 2:
            continue
        fit = gmpc.fit_line(p, method="minimum_zone")
        assert fit.form_error == pytest.approx(_brute_line(p), rel=1e-9, abs=1e-12), p.tolist()
        assert fit.certified, p.tolist()
        checked += 1
    assert checked > 100


@pytest.mark.parametrize("seed", range(2))
def test_integer_planes_match_enumeration(seed):
    rng = np.random.default_rng(100 + seed)
    checked = 0
    for _ in range(80):
        p = rng.integers(-2, 3, size=(int(rng.integers(4, 8)), 3)).astype(float)
        if np.linalg.matrix_rank(p - p[0]) < 3:
            continue
        fit = gmpc.fit_plane(p, method="minimum_zone")
        assert fit.form_error == pytest.approx(_brute_plane(p), rel=1e-9, abs=1e-12), p.tolist()
        assert fit.certified, p.tolist()
        checked += 1
    assert checked > 50
