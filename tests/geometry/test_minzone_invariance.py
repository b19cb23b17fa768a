"""Rigid motions leave every Chebyshev-type result unchanged (Hypothesis).

The data are fixed, well-conditioned sets (zone width about 1 % of the extent); the
motions are any rotation and a translation up to 100 units, where the rounding of the
moved coordinates (about 2e-14) stays far below the 1e-12 relative bar.
"""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

import gmpc

from ._minzone_cases import rel, ring, rotation2

_RNG = np.random.default_rng(77)
RING = ring(_RNG, 120, amp=0.05)
_x = np.sort(_RNG.uniform(0, 20, 80))
PROFILE = np.column_stack([_x, 0.1 * np.sin(_x / 3) + 0.02 * _RNG.normal(size=80)])
BASE = {
    "line": gmpc.fit_line(PROFILE, method="minimum_zone"),
    "minimum_zone": gmpc.fit_circle(RING, method="minimum_zone"),
    "maximum_inscribed": gmpc.fit_circle(RING, method="maximum_inscribed"),
    "minimum_circumscribed": gmpc.fit_circle(RING, method="minimum_circumscribed"),
}

angles = st.floats(-np.pi, np.pi, allow_nan=False)
shifts = st.floats(-100, 100, allow_nan=False)


@given(angles, shifts, shifts)
def test_straightness_is_invariant(angle, dx, dy):
    fit = gmpc.fit_line(PROFILE @ rotation2(angle).T + [dx, dy], method="minimum_zone")
    assert rel(fit.form_error, BASE["line"].form_error) <= 1e-12
    assert {c.index for c in fit.contacts} == {c.index for c in BASE["line"].contacts}


@given(angles, shifts, shifts)
def test_circles_are_invariant(angle, dx, dy):
    rot = rotation2(angle)
    moved = RING @ rot.T + [dx, dy]
    for method in ("minimum_zone", "maximum_inscribed", "minimum_circumscribed"):
        fit = gmpc.fit_circle(moved, method=method)
        base = BASE[method]
        assert rel(fit.form_error, base.form_error) <= 1e-12, method
        assert rel(fit.radius, base.radius) <= 1e-12, method
        assert np.abs(fit.center - (rot @ base.center + [dx, dy])).max() <= 1e-11
