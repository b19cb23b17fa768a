"""Every bad input raises a typed error with a one-sentence message; none returns NaN."""

from __future__ import annotations

import re

import numpy as np
import pytest

import gmpc
from gmpc.errors import DegenerateGeometryError, InvalidInputError

FITS = {
    "line": gmpc.fit_line,
    "plane": gmpc.fit_plane,
    "circle": gmpc.fit_circle,
    "sphere": gmpc.fit_sphere,
    "cylinder": gmpc.fit_cylinder,
}


def _good(feature):
    rng = np.random.default_rng(0)
    t = np.linspace(0, 6, 12)
    return {
        "line": np.column_stack([t, 0.1 * np.sin(t)]),
        "plane": np.column_stack([np.cos(t), np.sin(t), 0.01 * t]),
        "circle": np.column_stack([np.cos(t), np.sin(t)]),
        "sphere": rng.normal(size=(12, 3)) / 1.0,
        "cylinder": np.column_stack([np.cos(t), np.sin(t), t]),
    }[feature]


def _one_sentence(msg: str) -> None:
    assert msg.endswith(".")
    assert msg.count(". ") == 0, msg  # one sentence


@pytest.mark.parametrize("layout", ["contiguous", "strided"])
def test_coordinate_limit_is_exact_on_both_validation_paths(layout):
    # The fast path bounds the magnitude by one sum of squares; where that sum is
    # over the limit squared (many coordinates near the limit, or one beyond it) the
    # exact maximum decides. Points at the limit pass; just beyond it they fail.
    from gmpc._validation import COORDINATE_LIMIT, as_points

    def check(pts):
        pts = np.asarray(pts, dtype=float)
        if layout == "strided":
            pts = np.column_stack([pts, np.zeros(len(pts))])[:, :2]
            assert not pts.flags.c_contiguous
        return as_points(pts, copy=False)

    at = COORDINATE_LIMIT
    assert check([[at, -at], [-at, at], [0.0, 1.0]]).shape == (3, 2)
    with pytest.raises(InvalidInputError, match=r"within \+-1e\+100, got one of magnitude"):
        check([[1.0000001 * at, 0.0], [0.0, 1.0]])
    with pytest.raises(InvalidInputError, match="must be finite, but row 1"):
        check([[at, at], [np.inf, 0.0]])


@pytest.mark.parametrize("feature", FITS)
@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite(feature, bad):
    pts = _good(feature).copy()
    pts[4, 1] = bad
    with pytest.raises(InvalidInputError) as info:
        FITS[feature](pts)
    assert str(info.value).startswith("points must be finite, but row 4 is [")
    _one_sentence(str(info.value))


@pytest.mark.parametrize("feature", FITS)
def test_wrong_shape(feature):
    pts = np.zeros((12, 4))
    with pytest.raises(InvalidInputError, match=r"^points must have shape .* got \(12, 4\)\.$"):
        FITS[feature](pts)
    with pytest.raises(InvalidInputError, match=r"got \(12,\)\.$"):
        FITS[feature](np.zeros(12))


def test_wrong_dimension_for_feature():
    msg = "points must have shape (n, 3), got (5, 2)."
    with pytest.raises(InvalidInputError, match=re.escape(msg)):
        gmpc.fit_plane(np.zeros((5, 2)))
    with pytest.raises(InvalidInputError, match=re.escape(msg)):
        gmpc.fit_sphere(np.zeros((5, 2)))


def test_not_numbers():
    with pytest.raises(InvalidInputError, match="^points must be an array of numbers"):
        gmpc.fit_circle([["a", "b"], ["c", "d"], ["e", "f"]])


@pytest.mark.parametrize(
    ("feature", "minimum", "dim"),
    [("line", 2, 2), ("plane", 3, 3), ("circle", 3, 2), ("sphere", 4, 3), ("cylinder", 5, 3)],
)
def test_too_few_points(feature, minimum, dim):
    pts = np.eye(max(minimum - 1, 1), dim)
    with pytest.raises(InvalidInputError) as info:
        FITS[feature](pts)
    assert str(info.value) == (
        f"points must hold at least {minimum} points for a {feature} (least squares), "
        f"got {minimum - 1}."
    )


@pytest.mark.parametrize("feature", FITS)
def test_all_identical(feature):
    dim = 2 if feature in ("line", "circle") else 3
    pts = np.ones((10, dim)) * 3.25
    with pytest.raises(DegenerateGeometryError, match=r"^points are all identical; "):
        FITS[feature](pts)


def test_coincident_points():
    pts = [[0, 0], [1, 1], [1, 1]]
    msg = ("points hold only 2 distinct points (the others coincide); a circle "
           "(least squares) needs at least 3.")
    with pytest.raises(DegenerateGeometryError, match=re.escape(msg)):
        gmpc.fit_circle(pts)


def test_collinear_circle():
    pts = np.column_stack([np.linspace(0, 10, 7), 2 * np.linspace(0, 10, 7) + 1])
    msg = "points are collinear; a circle needs points that are not all on one line."
    with pytest.raises(DegenerateGeometryError, match=re.escape(msg)):
        gmpc.fit_circle(pts)
    with pytest.raises(DegenerateGeometryError, match=re.escape(msg)):
        gmpc.fit_circle(np.column_stack([pts, np.full(7, 5.0)]))


def test_collinear_plane():
    s = np.linspace(0, 1, 6)
    pts = np.column_stack([s, 2 * s, -s]) + 100.0
    msg = "points are collinear; a plane needs points that are not all on one line."
    with pytest.raises(DegenerateGeometryError, match=re.escape(msg)):
        gmpc.fit_plane(pts)


def test_coplanar_sphere():
    rng = np.random.default_rng(1)
    pts = np.column_stack([rng.normal(size=(20, 2)), np.full(20, 4.0)])
    msg = "points are coplanar; a sphere needs points that do not all lie in one plane."
    with pytest.raises(DegenerateGeometryError, match=re.escape(msg)):
        gmpc.fit_sphere(pts)


def test_unknown_method_lists_the_choices():
    msg = "method ('minmax') must be one of 'least_squares', 'limacon'"
    with pytest.raises(InvalidInputError, match=re.escape(msg)):
        gmpc.fit_circle(_good("circle"), method="minmax")


def test_cli_spelling_of_methods_is_accepted():
    a = gmpc.fit_plane(_good("plane"), method="vertical-least-squares")
    assert a.method == "vertical_least_squares"


def test_unknown_option():
    msg = "option 'tolerance' is not accepted by fit_circle(method='least_squares')."
    with pytest.raises(InvalidInputError, match=re.escape(msg)):
        gmpc.fit_circle(_good("circle"), tolerance=1e-3)


def test_nearly_degenerate_data_never_gives_nan():
    # Points on a 0.5-degree arc of radius 1e4: poorly conditioned but a real circle.
    t = np.radians(np.linspace(0, 0.5, 9))
    pts = 1e4 * np.column_stack([np.cos(t), np.sin(t)])
    fit = gmpc.fit_circle(pts)
    assert np.isfinite(fit.center).all() and np.isfinite(fit.radius)
    assert fit.radius == pytest.approx(1e4, rel=1e-9)
    assert fit.condition_number > 1e4


_RANGE_SETS = {
    "line": [[0, 0], [1, 0.1], [2, 0], [3, 0.2]],
    "plane": [[0, 0, 0], [1, 0, 0.1], [0, 1, 0], [1, 1, 0.2], [0.5, 0.5, 0]],
    "circle": [[1, 0], [0, 1], [-1, 0], [0, -1.1], [0.7, 0.7]],
    "sphere": [[1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1.1]],
    "cylinder": [[np.cos(t), np.sin(t), z] for t, z in zip(np.linspace(0, 6, 12),
                                                             np.linspace(0, 3, 12),
                                                             strict=True)],
}


@pytest.mark.parametrize("feature", sorted(_RANGE_SETS))
@pytest.mark.parametrize("scale", [1e200, 1e-300])
def test_extreme_scales_raise_a_range_error_from_every_method(feature, scale):
    # Issue 15 section 7: NaN from line fits, LinAlgError, QhullError and ValueError at
    # coordinates near 1e200 or a scale near 1e-300.
    fit = getattr(gmpc, f"fit_{feature}")
    pts = np.array(_RANGE_SETS[feature], dtype=float) * scale
    for method in gmpc.geometry.methods(feature):
        with pytest.raises(InvalidInputError, match="numeric range|smallest extent"):
            fit(pts, method=method)


@pytest.mark.parametrize("feature", sorted(_RANGE_SETS))
def test_large_and_small_scales_inside_the_range_scale_the_result(feature):
    fit = getattr(gmpc, f"fit_{feature}")
    pts = np.array(_RANGE_SETS[feature], dtype=float)
    for method in gmpc.geometry.methods(feature):
        if method == "limacon":
            continue  # a chart formula about the origin, not scale-free
        try:
            ref = fit(pts, method=method).form_error
        except DegenerateGeometryError:
            # This small set does not suit the method; it must say so at any scale.
            for scale in (1e60, 1e-60):
                with pytest.raises(DegenerateGeometryError):
                    fit(pts * scale, method=method)
            continue
        for scale in (1e60, 1e-60):
            got = fit(pts * scale, method=method).form_error / scale
            np.testing.assert_allclose(got, ref, rtol=1e-6, atol=1e-12)
