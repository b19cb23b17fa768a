"""Small exact machines for the interpreter's tests.

They implement the Machine protocol with analytic geometry (no noise, no ball
geometry beyond reporting the centre r behind the contact), so every number a program
prints has a known answer. The simulated CMM (gmpc.simulator) is tested on its own.
"""

from __future__ import annotations

import math

import numpy as np

from gmpc.errors import SurfaceNotFoundError
from gmpc.machine import Hit, ToolInfo

PRE_TRAVEL = 0.5  # the search starts this far before the nominal point


def _rot_z(deg: float) -> np.ndarray:
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


class _Base:
    def __init__(self, *, units: str, tip_radius: float) -> None:
        self.units = units
        self.tip = ToolInfo(name="1", radius=tip_radius)
        self.pos = np.zeros(3)
        self.moves: list[np.ndarray] = []
        self.probes: list[tuple[np.ndarray, np.ndarray, float]] = []
        self.manual_log: list[tuple[int, str]] = []

    def move_to(self, point) -> None:
        self.pos = np.asarray(point, dtype=float)
        self.moves.append(self.pos.copy())

    def select_tool(self, name: str) -> ToolInfo:
        return self.tip

    def position(self) -> np.ndarray:
        return self.pos.copy()

    def _hit(self, p: np.ndarray, n: np.ndarray, approach: np.ndarray) -> Hit:
        centre = p - self.tip.radius * approach
        self.pos = centre
        return Hit(point=p, normal=n, nominal=p, approach=approach, centre=centre)

    def probe(self, nominal, approach, search_distance) -> Hit:
        nominal = np.asarray(nominal, dtype=float)
        a = np.asarray(approach, dtype=float)
        a = a / np.linalg.norm(a)
        self.probes.append((nominal.copy(), a.copy(), float(search_distance)))
        best = None
        for t, n in self._intersections(nominal - PRE_TRAVEL * a, a):
            if t <= PRE_TRAVEL + search_distance and (best is None or t < best[0]):
                best = (t, n)
        if best is None:
            raise SurfaceNotFoundError(
                f"no surface within {search_distance:g} of {nominal.round(6).tolist()}.")
        p = nominal + (best[0] - PRE_TRAVEL) * a
        return self._hit(p, best[1], a)


class BlockMachine(_Base):
    """A rectangular block: front-left-top corner at `origin`, rotated about Z.

    x runs along the length, y along the width, the top face is at z = origin z.
    MANUAL hits: TOP (3 on the top face), FORX (2 on the front face, left to right),
    FORY (2 on the left face, front to back).
    """

    def __init__(self, *, length: float = 5.0, width: float = 3.5, height: float = 1.0,
                 origin=(0.0, 0.0, 0.0), rotation: float = 0.0, units: str = "inch",
                 tip_radius: float = 0.0625, manual_map: dict[str, str] | None = None,
                 rng: int = 7) -> None:
        super().__init__(units=units, tip_radius=tip_radius)
        self.L, self.W, self.H = length, width, height
        self.R = _rot_z(rotation)
        self.o = np.asarray(origin, dtype=float)
        self.rng = np.random.default_rng(rng)
        self.manual_map = manual_map or {"TOP": "top", "FORX": "front", "FORY": "left"}

    def to_machine(self, q) -> np.ndarray:
        return self.o + self.R @ np.asarray(q, dtype=float)

    def _faces(self):
        L, W, H = self.L, self.W, self.H
        # (outward normal, a point, in-face bounds as (axis, lo, hi) pairs), part frame
        return [
            (np.array([0, 0, 1.0]), np.array([0, 0, 0.0]), [(0, 0, L), (1, 0, W)]),
            (np.array([0, -1.0, 0]), np.array([0, 0, 0.0]), [(0, 0, L), (2, -H, 0)]),
            (np.array([0, 1.0, 0]), np.array([0, W, 0.0]), [(0, 0, L), (2, -H, 0)]),
            (np.array([-1.0, 0, 0]), np.array([0, 0, 0.0]), [(1, 0, W), (2, -H, 0)]),
            (np.array([1.0, 0, 0]), np.array([L, 0, 0.0]), [(1, 0, W), (2, -H, 0)]),
        ]

    def _intersections(self, start, a):
        s = self.R.T @ (start - self.o)
        d = self.R.T @ a
        for n, p0, bounds in self._faces():
            den = float(d @ n)
            if den >= 0:
                continue
            t = float((p0 - s) @ n) / den
            if t < 0:
                continue
            q = s + t * d
            if all(lo - 1e-9 <= q[ax] <= hi + 1e-9 for ax, lo, hi in bounds):
                yield t, self.R @ n

    def manual_hits(self, n: int, target: str) -> list[Hit]:
        self.manual_log.append((n, target))
        face = self.manual_map.get(target.upper())
        if face is None:
            raise SurfaceNotFoundError(f"no manual position for {target!r}.")
        L, W, H = self.L, self.W, self.H
        u = np.sort(self.rng.uniform(0.15, 0.85, n))
        out = []
        for i in range(n):
            if face == "top":
                t = 2 * math.pi * i / n
                q = np.array([L / 2 + 0.35 * L * math.cos(t), W / 2 + 0.35 * W * math.sin(t),
                              0.0])
                nrm = np.array([0, 0, 1.0])
            elif face == "front":
                q = np.array([u[i] * L, 0.0, -H * self.rng.uniform(0.2, 0.8)])
                nrm = np.array([0, -1.0, 0])
            else:
                q = np.array([0.0, u[i] * W, -H * self.rng.uniform(0.2, 0.8)])
                nrm = np.array([-1.0, 0, 0])
            p = self.to_machine(q)
            nm = self.R @ nrm
            out.append(Hit(point=p, normal=nm, nominal=p, approach=-nm,
                           centre=p + self.tip.radius * nm))
        return out


class BoreMachine(_Base):
    """A flat top face at z = 0 with a cylindrical bore of radius `radius` at `centre`.

    MANUAL hits: TOP (3 on the top face around the bore), FORO (3 on the bore wall).
    """

    def __init__(self, *, centre=(10.0, 5.0), radius: float = 1.52, depth: float = 1.0,
                 units: str = "inch", tip_radius: float = 0.0625,
                 manual_angles=(10.0, 130.0, 250.0)) -> None:
        super().__init__(units=units, tip_radius=tip_radius)
        self.c = np.asarray(centre, dtype=float)
        self.r = radius
        self.depth = depth
        self.manual_angles = manual_angles

    def _intersections(self, start, a):
        # The bore wall, seen from inside: the exit root of |xy(s + t a) - c| = r.
        w = start[:2] - self.c
        d = a[:2]
        A = float(d @ d)
        if A > 1e-15:
            B = 2 * float(w @ d)
            C = float(w @ w) - self.r ** 2
            disc = B * B - 4 * A * C
            if disc >= 0:
                t = (-B + math.sqrt(disc)) / (2 * A)
                q = start + t * a
                if t >= 0 and -self.depth <= q[2] <= 0:
                    n = np.append(self.c - q[:2], 0.0)
                    yield t, n / np.linalg.norm(n)
        # The top face, from above, outside the bore.
        if a[2] < 0:
            t = -start[2] / a[2]
            q = start + t * a
            if t >= 0 and np.linalg.norm(q[:2] - self.c) >= self.r:
                yield t, np.array([0, 0, 1.0])

    def manual_hits(self, n: int, target: str) -> list[Hit]:
        self.manual_log.append((n, target))
        out = []
        for i in range(n):
            t = math.radians(self.manual_angles[i % len(self.manual_angles)])
            if target.upper() == "TOP":
                q = np.array([*(self.c + (self.r + 0.5 + 0.1 * i) * np.array(
                    [math.cos(t), math.sin(t)])), 0.0])
                nrm = np.array([0, 0, 1.0])
            elif target.upper() == "FORO":
                q = np.array([*(self.c + self.r * np.array([math.cos(t), math.sin(t)])),
                              -0.3])
                nrm = np.array([-math.cos(t), -math.sin(t), 0.0])
            else:
                raise SurfaceNotFoundError(f"no manual position for {target!r}.")
            out.append(Hit(point=q, normal=nrm, nominal=q, approach=-nrm,
                           centre=q + self.tip.radius * nrm))
        return out
