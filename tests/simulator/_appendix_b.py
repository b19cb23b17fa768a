"""Appendix B of the thesis, computed directly with gmpc.geometry (not the interpreter).

TOP from 3 manual hits, FORO (the bore) from 3 manual hits, the alignment TOP, machine
X axis, FORO; then the off-centre point PP = ZONE (cos THETA, sin THETA) from FORO, and
for N = 4..20 an inner circle of N hits from 0 to 360 degrees inclusive about PP
(AUTO/CIR repeats its first hit; see docs/simulator.md). Each N gives the thesis's
A = 2 sum(x)/N, B = 2 sum(y)/N and R = sum(r)/N about PP. Hits are taken 0.25 in below
the top (the thesis's PROBE.SC2 depth is not known).
"""

from __future__ import annotations

import math

import numpy as np

import gmpc


def appendix_b(setup, counts=range(4, 21), depth=0.25):
    m = setup.machine
    top = gmpc.fit_plane(np.array([h.point for h in m.manual_hits(3, "TOP")]))
    foro = gmpc.fit_circle(np.array([h.point for h in m.manual_hits(3, "FORO")]))
    z = top.normal if top.normal[2] > 0 else -top.normal
    x = np.array([1.0, 0.0, 0.0]) - z[0] * z
    x /= np.linalg.norm(x)
    rot = np.vstack([x, np.cross(z, x), z])
    origin = foro.center - ((foro.center - top.point) @ z) * z
    theta = math.radians(setup.answers["THETA.SC2"])
    zone = setup.answers["ZONE.SC1"]
    pp = origin + rot.T @ np.array([zone * math.cos(theta), zone * math.sin(theta), -depth])
    reach = foro.radius - zone
    rows = {}
    for n in counts:
        pts = []
        for ang in np.linspace(0.0, 2 * math.pi, n):
            e = rot.T @ np.array([math.cos(ang), math.sin(ang), 0.0])
            hit = m.probe(pp + reach * e, e, 2 * zone + 0.2)
            pts.append((rot @ (hit.point - pp))[:2])
        pts = np.array(pts)
        rows[n] = (2 * pts[:, 0].mean(), 2 * pts[:, 1].mean(),
                   np.linalg.norm(pts, axis=1).mean())
    return rows
