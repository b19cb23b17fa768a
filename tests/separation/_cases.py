"""Shared constructions for the separation tests: readings with a known answer."""

from __future__ import annotations

import numpy as np

from gmpc.separation import model_readings

SPACING = 18_000.0  # um: the seed's L = 18 mm


def line_free(p):
    m = np.arange(p.shape[0], dtype=float)
    x = np.column_stack([np.ones_like(m), m])
    return p - x @ np.linalg.lstsq(x, p, rcond=None)[0]


def parabola_free(p):
    m = np.arange(p.shape[0], dtype=float)
    x = np.column_stack([np.ones_like(m), m, m ** 2])
    return p - x @ np.linalg.lstsq(x, p, rcond=None)[0]


def bowed_profile(n):
    """A profile with a real bow (parabola) plus waves: about 10 um peak-to-valley."""
    m = np.arange(n + 2, dtype=float)
    u = m / (n + 1)
    return 6.0 * (u - 0.5) ** 2 + 3.0 * np.sin(5 * u) + 1.5 * np.cos(11 * u)


def synthetic_runs(profile, *, runs, kb, rng, robot=1000.0, pitch=2.0, setups=None,
                   delta=None):
    """Noise-free readings per Eq. (10): robot and pitch differ every run."""
    n = profile.shape[0] - 2
    setups = setups or ["normal"] * runs
    out, deltas = [], []
    for j in range(runs):
        d = pitch * rng.standard_normal(n) if delta is None else delta[j]
        deltas.append(d)
        out.append(model_readings(
            profile, robot * rng.standard_normal(n), d, kb,
            cap=rng.normal(0, 5), ap=rng.normal(0, 0.5), car=rng.normal(0, 5),
            ar=rng.normal(0, 0.5), setup=setups[j]))
    return np.stack(out), np.stack(deltas)
