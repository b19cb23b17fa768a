"""The two tiers of small least-squares fits: numpy, and compiled kernels.

Both must give the same answer to a few ulp (the figures below were measured on 3000
random sets and are stated in docs/least-squares.md), both must meet NIST's reference
values, and the switch between them must follow the rule in `gmpc/geometry/_tiers.py`.
"""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

import gmpc
from gmpc.errors import InvalidInputError
from gmpc.geometry import _leastsq, _leastsq_small, _tiers

from .._support import DATASETS, load_csv, nist_reference

EPS = float(np.finfo(np.float64).eps)
# The tiers agree to ULP_TOL ulp of the coordinate size (|centre| + R, or |point| +
# half-extent) times the condition number kappa: the float64 limit of the problem.
# Measured worst cases on these 3000 sets, in units of eps * size * kappa: centre 0.50,
# radius 0.24, deviations 1.16 (circles, kappa up to 629 on short arcs); 0.43, 0.16,
# 0.47 (spheres); point 1.10, normal 0.97 (eps * kappa), deviations 1.39 (planes);
# point 1.39, direction 1.25, deviations 1.26 (2-D lines), 1.16, 3.25, 1.34 (3-D lines:
# the numpy path's own direction error is 3.2 eps * kappa there, the kernel's 1.7).
ULP_TOL = 4.0


def _circle_cases(rng, count, d):
    for k in range(count):
        n = int(rng.integers(6, 300))
        c = rng.uniform(-500, 500, d)
        r = rng.uniform(1, 100)
        amp = 10 ** rng.uniform(-6, -1) * r
        if d == 2 and k % 5 == 0:  # partial arcs, down to 17 degrees
            t = rng.uniform(0, rng.uniform(0.3, 6.3), n)
            v = np.column_stack([np.cos(t), np.sin(t)])
        else:
            v = rng.normal(size=(n, d))
            v /= np.linalg.norm(v, axis=1)[:, None]
        yield c + (r + amp * rng.normal(size=n))[:, None] * v, np.abs(c).max() + r


def _plane_cases(rng, count):
    for _ in range(count):
        n = int(rng.integers(6, 300))
        c = rng.uniform(-500, 500, 3)
        half = rng.uniform(1, 100)
        m = rng.normal(size=3)
        m /= np.linalg.norm(m)
        e1 = np.cross(m, rng.normal(size=3))
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(m, e1)
        uv = rng.uniform(-half, half, (n, 2))
        dev = 10 ** rng.uniform(-6, -1) * half * rng.normal(size=(n, 1))
        yield c + uv[:, :1] * e1 + uv[:, 1:] * e2 + dev * m, np.abs(c).max() + half


def _line_cases(rng, count, d):
    for _ in range(count):
        n = int(rng.integers(3, 300))
        c = rng.uniform(-500, 500, d)
        half = rng.uniform(1, 100)
        u = rng.normal(size=d)
        u /= np.linalg.norm(u)
        noise = 10 ** rng.uniform(-6, -1) * half * rng.normal(size=(n, d))
        yield c + rng.uniform(-half, half, (n, 1)) * u + noise, np.abs(c).max() + half


def _assert_same(a, b, size):
    """The tiers agree: geometry and deviations to ULP_TOL, derived figures alike."""
    k = a.condition_number
    tol = ULP_TOL * EPS * size * k
    for name in ("center", "point", "normal", "direction"):
        if getattr(a, name, None) is not None:
            scale = 1.0 / size if name in ("normal", "direction") else 1.0
            assert np.abs(getattr(a, name) - getattr(b, name)).max() <= tol * scale, name
    if hasattr(a, "radius"):
        assert abs(a.radius - b.radius) <= tol
    if hasattr(a, "arc_coverage"):
        assert abs(a.arc_coverage - b.arc_coverage) <= 1e-13
    assert np.abs(a.deviations - b.deviations).max() <= tol
    assert abs(a.rms - b.rms) <= tol
    assert abs(a.form_error - b.form_error) <= 2 * tol
    # Covariance and condition number also carry the normal equations' kappa^2.
    cov_tol = ULP_TOL * (tol / a.rms + EPS * k * k)
    assert np.abs(a.covariance - b.covariance).max() <= cov_tol * np.abs(a.covariance).max()
    assert abs(b.condition_number / k - 1) <= 256 * EPS * k * k
    assert a.certified == b.certified
    # Damped (Levenberg-Marquardt) runs on very noisy sets can take a few more or
    # fewer steps, as rounding decides which trial steps are accepted.
    assert abs(a.iterations - b.iterations) <= max(1, a.iterations // 10)
    assert (a.method, a.algorithm, a.parameter_names) == (b.method, b.algorithm,
                                                         b.parameter_names)


@pytest.mark.parametrize("feature", ["circle", "sphere", "plane", "line2", "line3"])
def test_compiled_and_numpy_tiers_agree_on_random_small_sets(feature):
    rng = np.random.default_rng({"circle": 1, "sphere": 2, "plane": 3, "line2": 4,
                                 "line3": 5}[feature])
    numpy_fit, compiled = {
        "circle": (_leastsq._circle_numpy, _leastsq_small.circle),
        "sphere": (_leastsq._sphere_numpy, _leastsq_small.sphere),
        "plane": (_leastsq._plane_numpy, _leastsq_small.plane),
        "line2": (_leastsq._line_numpy, _leastsq_small.line),
        "line3": (_leastsq._line_numpy, _leastsq_small.line),
    }[feature]
    if feature.startswith("line"):
        cases = _line_cases(rng, 1000, int(feature[-1]))
    elif feature == "plane":
        cases = _plane_cases(rng, 1000)
    else:
        cases = _circle_cases(rng, 1000, 2 if feature == "circle" else 3)
    compared = 0
    for pts, size in cases:
        b = compiled(pts)
        if b is None:  # a branch only numpy has; the public fit then runs numpy
            continue
        _assert_same(numpy_fit(pts), b, size)
        compared += 1
    assert compared >= 990


@pytest.fixture(params=["numpy", "compiled"])
def tier(request, monkeypatch):
    """Run the public fits on one tier, whatever the process's account says."""
    monkeypatch.setattr(_tiers, "_mode", "never" if request.param == "numpy" else "always")
    monkeypatch.setattr(_tiers, "_switched", False)
    return request.param


NIST_TOL = 1e-10  # as tests/geometry/test_nist.py


@pytest.mark.parametrize("path", sorted((DATASETS / "nist").glob("nist_l2_circle2d_*.csv")),
                         ids=lambda p: p.stem)
def test_nist_circles_on_both_tiers(path, tier):
    _, pts = load_csv(path)
    ref = nist_reference(path)
    keep = [i for i in range(3) if np.ptp(pts[:, i]) > 0]
    fit = gmpc.fit_circle(pts[:, keep])
    assert np.abs(fit.center - ref["centre"][keep]).max() <= NIST_TOL
    assert abs(2 * fit.radius - ref["diameter"]) <= NIST_TOL
    assert fit.certified


def test_nist_sphere_and_plane_on_both_tiers(tier):
    path = DATASETS / "nist" / "nist_l2_sphere_sph11.csv"
    _, pts = load_csv(path)
    ref = nist_reference(path)
    fit = gmpc.fit_sphere(pts)
    assert np.abs(fit.center - ref["centre"]).max() <= NIST_TOL
    assert abs(2 * fit.radius - ref["diameter"]) <= NIST_TOL
    path = DATASETS / "nist" / "nist_l2_plane_pla22.csv"
    _, pts = load_csv(path)
    ref = nist_reference(path)
    fit = gmpc.fit_plane(pts)
    assert np.abs(fit.point - ref["point on plane"]).max() <= NIST_TOL
    err = min(np.abs(fit.normal - ref["unit normal"]).max(),
              np.abs(fit.normal + ref["unit normal"]).max())
    assert err <= NIST_TOL


def test_degenerate_input_raises_the_same_on_the_compiled_tier(tier):
    line = np.column_stack([np.arange(10.0), 2 * np.arange(10.0)])
    with pytest.raises(gmpc.errors.DegenerateGeometryError, match="collinear"):
        gmpc.fit_circle(line)
    flat = np.column_stack([line, np.zeros(10)])
    with pytest.raises(gmpc.errors.DegenerateGeometryError, match="collinear"):
        gmpc.fit_plane(flat)
    square = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [2, 3, 0.0]])
    with pytest.raises(gmpc.errors.DegenerateGeometryError, match="coplanar"):
        gmpc.fit_sphere(square)


# The switch, in fresh processes. The budget is lowered to 0.05 s so that the test is
# quick; the rule is the one that runs with the real budget.
_SWITCH_SCRIPT = """
import sys, numpy as np, gmpc
from gmpc.geometry import _tiers
_tiers.SWITCH_COST_FRESH = _tiers.SWITCH_COST_COLD = 0.05
rng = np.random.default_rng(0)
t = rng.uniform(0, 2 * np.pi, 100)
ring = np.column_stack([40 * np.cos(t) + 3, 40 * np.sin(t) - 2])
ring += 1e-3 * rng.normal(size=ring.shape)
first = gmpc.fit_circle(ring)
fits = 1
while _tiers._spent < 0.05 and fits < 100000:
    assert "numba" not in sys.modules
    gmpc.fit_circle(ring)
    fits += 1
assert "numba" not in sys.modules
after = gmpc.fit_circle(ring)
print("numba" in sys.modules, fits > 1, repr(first.radius), repr(after.radius),
      float(np.abs(first.center - after.center).max()))
"""


def _run(script, mode):
    env = dict(os.environ)
    env.pop("GMPC_COMPILED", None)
    if mode is not None:
        env["GMPC_COMPILED"] = mode
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                         env=env)
    assert out.returncode == 0, out.stderr[-2000:]
    return out.stdout.split()


def test_the_switch_comes_only_after_the_budget_and_keeps_the_result():
    loaded, several, r0, r1, dc = _run(_SWITCH_SCRIPT, None)
    assert loaded == "True" and several == "True"
    # The same points, before (numpy) and after (compiled) the switch.
    # kappa is about 1.4 for a full circle of 100 points; size |centre| + R = 43.
    assert abs(float(r0) - float(r1)) <= ULP_TOL * EPS * 43.0 * 2
    assert float(dc) <= ULP_TOL * EPS * 43.0 * 2


def test_never_keeps_small_fits_on_numpy():
    loaded, *_ = _run(_SWITCH_SCRIPT, "never")
    assert loaded == "False"


def test_always_loads_the_kernels_at_the_first_small_fit():
    script = ("import sys, numpy as np, gmpc\n"
              "gmpc.fit_plane(np.random.default_rng(0).normal(size=(20, 3)))\n"
              "print('numba' in sys.modules)\n")
    assert _run(script, "always") == ["True"]


def test_a_bad_setting_is_named(monkeypatch):
    monkeypatch.setattr(_tiers, "_mode", None)
    monkeypatch.setattr(_tiers, "_switched", False)
    monkeypatch.setenv("GMPC_COMPILED", "sometimes")
    with pytest.raises(InvalidInputError, match="GMPC_COMPILED must be"):
        gmpc.fit_circle([[1, 0], [0, 1], [-1, 0], [0, -1]])


def test_a_cold_cache_waits_for_the_compile_budget(monkeypatch):
    # No cache index for the kernels yet: the switch would compile them (about 30 s),
    # so the rule waits until the small fits have cost that much.
    monkeypatch.setattr(_tiers, "_mode", "auto")
    monkeypatch.setattr(_tiers, "_switched", False)
    monkeypatch.setattr(_tiers, "_warm", False)
    monkeypatch.setattr(_tiers, "_spent", _tiers.SWITCH_COST_FRESH + 0.01)
    assert not _tiers.use_compiled()
    monkeypatch.setattr(_tiers, "_spent", _tiers.SWITCH_COST_COLD)
    assert _tiers.use_compiled()
    monkeypatch.setattr(_tiers, "_switched", False)
    monkeypatch.setattr(_tiers, "_warm", True)
    monkeypatch.setattr(_tiers, "_spent", _tiers.SWITCH_COST_FRESH + 0.01)
    assert _tiers.use_compiled()


def test_the_cache_lookup_finds_an_index_under_numba_cache_dir(monkeypatch, tmp_path):
    monkeypatch.setattr(_tiers, "_KERNELS", ("_no_such_kernels",))
    monkeypatch.setattr(_tiers, "_warm", None)
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    assert _tiers._cache_is_warm() is False
    (tmp_path / "deep" / "er").mkdir(parents=True)
    (tmp_path / "deep" / "er" / "_no_such_kernels.fit-12.py311.nbi").write_bytes(b"")
    monkeypatch.setattr(_tiers, "_warm", None)
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))
    assert _tiers._cache_is_warm() is True


# The fast lane (`_leastsq_small.quick`): once switched, a float64 array goes straight
# to its kernel, which makes `as_points`'s checks itself.

_FITS = {"line": gmpc.fit_line, "plane": gmpc.fit_plane, "circle": gmpc.fit_circle,
         "sphere": gmpc.fit_sphere}


@pytest.fixture
def switched(monkeypatch):
    monkeypatch.setattr(_tiers, "_mode", "always")
    monkeypatch.setattr(_tiers, "_switched", True)


def _sample(feature, rng):
    if feature == "line":
        t = np.linspace(0, 40, 30)
        return np.column_stack([t, 0.1 * t + 1e-3 * rng.normal(size=30)])
    if feature == "plane":
        return np.column_stack([rng.uniform(0, 50, (30, 2)), 1e-3 * rng.normal(size=30)])
    d = 2 if feature == "circle" else 3
    v = rng.normal(size=(30, d))
    return 7 + 12 * v / np.linalg.norm(v, axis=1)[:, None] + 1e-3 * rng.normal(size=(30, d))


@pytest.mark.parametrize("feature", sorted(_FITS))
def test_the_fast_lane_returns_the_compiled_tiers_result(feature, switched):
    pts = _sample(feature, np.random.default_rng(7))
    quick = _leastsq_small.quick(feature, pts)
    assert quick is not None
    via_dispatch = gmpc.geometry._registry.dispatch(feature, pts, "least_squares", {})
    for name in ("center", "point", "normal", "direction", "radius", "deviations", "rms",
                 "form_error", "covariance", "condition_number", "certified"):
        a, b = getattr(quick, name, None), getattr(via_dispatch, name, None)
        assert (a is None) == (b is None), name
        if a is not None:
            assert np.array_equal(a, b), name
    # The arrays a result holds are read-only, as on every other path.
    assert not quick.deviations.flags.writeable
    # Inputs the lane leaves to the full path: other dtypes, orders, list input.
    for other in (pts.astype(np.float32), np.asfortranarray(pts), pts.tolist()):
        assert _leastsq_small.quick(feature, other) is None
        same = _leastsq_small.quick(feature, np.ascontiguousarray(other, dtype=np.float64))
        assert np.array_equal(_FITS[feature](other).deviations, same.deviations)


def _bad_inputs(feature, rng):
    good = _sample(feature, rng)
    d = good.shape[1]
    least = {"line": 2, "plane": 3, "circle": 3, "sphere": 4}[feature]
    for value in (np.nan, np.inf, -np.inf, 1e101):
        bad = good.copy()
        bad[5, d - 1] = value
        yield bad
    yield np.full((10, d), 3.0)  # all identical
    few = good.copy()
    few[least - 1:] = few[0]  # one distinct row short
    yield few
    tiny = good * 1e-103  # an extent below the floor
    yield tiny


@pytest.mark.parametrize("feature", sorted(_FITS))
def test_bad_input_gives_the_same_error_on_the_fast_lane(feature, switched, monkeypatch):
    for bad in _bad_inputs(feature, np.random.default_rng(11)):
        assert _leastsq_small.quick(feature, bad) is None
        with pytest.raises(gmpc.errors.GmpcError) as fast:
            _FITS[feature](bad)
        monkeypatch.setattr(_tiers, "_switched", False)
        monkeypatch.setattr(_tiers, "_mode", "never")
        with pytest.raises(gmpc.errors.GmpcError) as full:
            _FITS[feature](bad)
        monkeypatch.setattr(_tiers, "_mode", "always")
        monkeypatch.setattr(_tiers, "_switched", True)
        assert (type(fast.value), str(fast.value)) == (type(full.value), str(full.value))


def test_the_compiled_checks_use_the_validation_limits():
    from gmpc import _validation
    from gmpc.geometry import _kernel_linalg

    assert _kernel_linalg.COORDINATE_LIMIT == _validation.COORDINATE_LIMIT
    assert _kernel_linalg.EXTENT_FLOOR == _validation.EXTENT_FLOOR


def test_line_layout_the_builder_spells_out():
    from gmpc.geometry import _axis_kernels, _leastsq_small

    assert _axis_kernels.LINE_HEAD[2] == _leastsq_small._DEV2.start == 15
    assert _axis_kernels.LINE_HEAD[3] == 30
