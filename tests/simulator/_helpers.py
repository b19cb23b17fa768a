"""Shared builders for the simulator tests."""

from __future__ import annotations

import copy
import math
import tomllib

import numpy as np

import gmpc.simulator as sim


def run_file(*features, units="mm", radius=1.0, placement=None, probe=None, **top):
    """A minimal run-file dict around the given feature tables."""
    data = {"units": units, "probe": {"radius": radius, **(probe or {})},
            "features": [copy.deepcopy(f) for f in features]}
    if placement is not None:
        data["placement"] = placement
    data.update(top)
    return data


def shipped(name, **probe_overrides):
    """A shipped run file as a dict, with probe keys overridden."""
    data = tomllib.loads(sim.example_path(name).read_text())
    data["probe"].update(probe_overrides)
    return data


def circle_targets(part, center_xy, radius, n, *, z, inner, phase=0.0):
    """Nominal points and radial approach vectors (machine frame) round a circle."""
    out = []
    for k in range(n):
        th = phase + 2.0 * math.pi * k / n
        e = np.array([math.cos(th), math.sin(th), 0.0])
        p = np.array([center_xy[0], center_xy[1], z]) + radius * e
        a = e if inner else -e
        out.append((part.to_machine(p), part.dir_to_machine(a)))
    return out


def probe_circle(setup, center_xy, radius, n, *, z, inner, phase=0.0, search=None):
    """Probe n equally spaced points and return the hits."""
    m = setup.machine
    s = search if search is not None else 0.25 * radius
    return [m.probe(p, a, s) for p, a in
            circle_targets(setup.part, center_xy, radius, n, z=z, inner=inner, phase=phase)]
