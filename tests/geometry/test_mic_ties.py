"""MIC on noise-free circles: every point touches to rounding, and the result lists
three that surround the centre (with a note) instead of one Contact per point, which
took 8 s at 1e6 points (i12d). Reference values are the constructed circles."""

from __future__ import annotations

import math

import numpy as np
import pytest

import gmpc


def _angles(fit, pts):
    c = np.asarray(fit.center)
    return np.sort([math.atan2(*(pts[k.index] - c)[::-1]) for k in fit.contacts])


@pytest.mark.parametrize("n", [40, 2_000, 50_000])
def test_noise_free_circle_lists_three_surrounding_contacts(n):
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    pts = np.column_stack([5 + 10 * np.cos(t), 3 + 10 * np.sin(t)])
    fit = gmpc.fit_circle(pts, method="maximum_inscribed")
    assert fit.certified and abs(fit.radius - 10.0) <= 1e-13
    assert len(fit.contacts) == 3
    assert f"{n} points touch the circle to rounding" in " ".join(fit.notes)
    ang = _angles(fit, pts)
    gaps = np.diff(np.append(ang, ang[0] + 2 * np.pi))
    assert gaps.max() < np.pi  # they surround the centre: the proof needs no more
    assert all(abs(k.deviation) <= 1e-12 for k in fit.contacts)


def test_noise_free_arc_keeps_its_ends():
    t = np.linspace(0, 1.5 * np.pi, 20_000)
    pts = np.column_stack([10 * np.cos(t), 10 * np.sin(t)])
    fit = gmpc.fit_circle(pts, method="maximum_inscribed")
    assert abs(fit.radius - 10.0) <= 1e-12
    assert {k.index for k in fit.contacts} == {0, 10_000 - 1, 20_000 - 1}


def test_few_contacts_are_left_as_they_are():
    rng = np.random.default_rng(4)
    t = rng.uniform(0, 2 * np.pi, 500)
    pts = np.column_stack([np.cos(t), np.sin(t)]) * (10 + 0.01 * rng.normal(size=500))[:, None]
    fit = gmpc.fit_circle(pts, method="maximum_inscribed")
    assert 2 <= len(fit.contacts) <= 4 and not any("touch" in n for n in fit.notes)
    d = np.hypot(*(pts - fit.center).T)
    assert {k.index for k in fit.contacts} == set(np.flatnonzero(d <= d.min() + 1e-9))
