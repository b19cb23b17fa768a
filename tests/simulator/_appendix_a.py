"""Appendix A of the thesis, computed directly with gmpc.geometry (not the interpreter).

The procedure: a plane TOP from 3 manual hits, the front edge FORX and the left edge
FORY from 2 manual hits each, a 3-2-1 alignment (TOP, FORX, their intersection
FORO), then DCC hits on the back face at x = L/3 and 2L/3 and on the right face at
y = 2W/3 and W/3, one probe radius below the top, and the corner distances DIAG1,
DIAG2 and the diagonal angles SEA, SWA (degrees) between them and the x axis.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

import gmpc


@dataclass
class Alignment:
    rot: np.ndarray      # machine -> aligned rotation
    origin: np.ndarray   # FORO in machine coordinates
    forx: object         # LineFit in aligned 2-D coordinates
    fory: object
    radius: float


def align(machine) -> Alignment:
    """TOP, FORX, FORY from manual hits, and the 3-2-1 alignment they define."""
    top = gmpc.fit_plane(np.array([h.point for h in machine.manual_hits(3, "TOP")]))
    front = [h.point for h in machine.manual_hits(2, "FORX")]
    left = [h.point for h in machine.manual_hits(2, "FORY")]
    z = top.normal if top.normal[2] > 0 else -top.normal

    def project(p):
        return p - ((p - top.point) @ z) * z

    fx = [project(p) for p in front]
    fy = [project(p) for p in left]
    x = fx[-1] - fx[0]
    x /= np.linalg.norm(x)
    rot = np.vstack([x, np.cross(z, x), z])
    fx2 = np.array([(rot @ (p - top.point))[:2] for p in fx])
    fy2 = np.array([(rot @ (p - top.point))[:2] for p in fy])
    o2 = gmpc.intersect_lines(gmpc.fit_line(fx2), gmpc.fit_line(fy2))
    origin = top.point + rot.T @ np.array([o2[0], o2[1], 0.0])
    return Alignment(rot=rot, origin=origin, forx=gmpc.fit_line(fx2 - o2),
                     fory=gmpc.fit_line(fy2 - o2), radius=machine.select_tool("1").radius)


def corners(machine, al: Alignment, length=5.0, width=3.5, *, back_points=None):
    """DCC hits on the back and right faces, and DIAG1, DIAG2, SEA, SWA."""
    r = al.radius

    def dcc(x, y, approach):
        nominal = al.origin + al.rot.T @ np.array([x, y, -r])
        hit = machine.probe(nominal, al.rot.T @ np.array(approach, dtype=float), 0.5)
        return (al.rot @ (hit.point - al.origin))[:2]

    xs = back_points if back_points is not None else [2 * length / 3, length / 3]
    back = np.array([dcc(x, width, (0, -1, 0)) for x in xs])
    right = np.array([dcc(length, 2 * width / 3, (-1, 0, 0)),
                      dcc(length, width / 3, (-1, 0, 0))])
    p_x, p_y = gmpc.fit_line(back), gmpc.fit_line(right)
    sec = gmpc.intersect_lines(p_y, al.forx)
    nwc = gmpc.intersect_lines(al.fory, p_x)
    nec = gmpc.intersect_lines(p_x, p_y)
    d = nwc - sec
    return {"DIAG1": float(np.linalg.norm(nec)), "DIAG2": float(np.linalg.norm(d)),
            "SEA": 180.0 - math.degrees(math.atan2(d[1], d[0])),
            "SWA": math.degrees(math.atan2(nec[1], nec[0]))}


def appendix_a(machine, length=5.0, width=3.5):
    """One pass of the program: alignment, then the four corner results."""
    return corners(machine, align(machine), length, width)


def appendix_a_table(machine, length=5.0, width=3.5, *, repeats=20):
    """Table 4.1's rows: the first result, then the program's loop, which keeps the
    alignment and re-measures the back edge with 2, 3, ..., `repeats` points spaced
    (length - r)/n apart from one probe radius past the left end."""
    al = align(machine)
    rows = [corners(machine, al, length, width)]
    r = al.radius
    for inner in range(2, repeats + 1):
        step = (length - r) / inner
        rows.append(corners(machine, al, length, width,
                            back_points=[r + j * step for j in range(inner)]))
    return rows
