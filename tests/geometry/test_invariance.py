"""Rigid motions of the points leave every least-squares form error unchanged.

Points are moved by random rotations and translations of up to 1000 mm; the form
errors (about 1e-2 mm here) must agree to 1e-11 mm, the rounding of coordinates near
1000 mm amplified a little by the fit.
"""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

import gmpc

from . import _constructed as C

ATOL = 1e-11


def _motion(seed: int, dim: int):
    rng = np.random.default_rng(seed)
    if dim == 2:
        a = rng.uniform(0, 2 * np.pi)
        rot = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    else:
        rot = C.random_rotation(rng)
    return rot, rng.uniform(-1000, 1000, dim)


def _noisy(seed: int, shape):
    rng = np.random.default_rng(seed + 1)
    return rng.normal(0, 5e-3, shape)


seeds = st.integers(0, 2**31 - 1)


@given(seeds)
def test_circle(seed):
    t = np.linspace(0, 5.5, 30)
    pts = np.column_stack([20 * np.cos(t), 20 * np.sin(t)]) + _noisy(seed, (30, 2))
    rot, shift = _motion(seed, 2)
    a = gmpc.fit_circle(pts)
    b = gmpc.fit_circle(pts @ rot.T + shift)
    assert abs(a.form_error - b.form_error) <= ATOL
    assert abs(a.radius - b.radius) <= ATOL
    np.testing.assert_allclose(b.center, rot @ a.center + shift, rtol=0, atol=1e-10)


@given(seeds)
def test_plane_and_vertical_plane(seed):
    rng = np.random.default_rng(seed)
    uv = rng.uniform(-50, 50, (40, 2))
    pts = np.column_stack([uv, 0.01 * uv[:, 0]]) + _noisy(seed, (40, 3))
    rot, shift = _motion(seed, 3)
    a = gmpc.fit_plane(pts)
    b = gmpc.fit_plane(pts @ rot.T + shift)
    assert abs(a.form_error - b.form_error) <= ATOL


@given(seeds)
def test_line_2d_and_3d(seed):
    s = np.linspace(0, 100, 25)
    for dim in (2, 3):
        pts = np.column_stack([s] + [0.001 * s] * (dim - 1)) + _noisy(seed, (25, dim))
        rot, shift = _motion(seed, dim)
        a = gmpc.fit_line(pts)
        b = gmpc.fit_line(pts @ rot.T + shift)
        assert abs(a.form_error - b.form_error) <= ATOL


@given(seeds)
def test_sphere(seed):
    rng = np.random.default_rng(seed)
    w = rng.normal(size=(40, 3))
    w /= np.linalg.norm(w, axis=1)[:, None]
    pts = 8 * w + _noisy(seed, (40, 3))
    rot, shift = _motion(seed, 3)
    a = gmpc.fit_sphere(pts)
    b = gmpc.fit_sphere(pts @ rot.T + shift)
    assert abs(a.form_error - b.form_error) <= ATOL


@given(seeds)
def test_cylinder(seed):
    rng = np.random.default_rng(seed)
    phi = rng.uniform(0, 2 * np.pi, 80)
    z = rng.uniform(0, 30, 80)
    pts = np.column_stack([6 * np.cos(phi), 6 * np.sin(phi), z]) + _noisy(seed, (80, 3))
    rot, shift = _motion(seed, 3)
    a = gmpc.fit_cylinder(pts)
    b = gmpc.fit_cylinder(pts @ rot.T + shift)
    assert abs(a.form_error - b.form_error) <= ATOL
