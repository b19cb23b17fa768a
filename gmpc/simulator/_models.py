"""The probe and machine models of the simulated CMM, and how the run file sets them.

Each model is independent and neutral by default: a perfect probe of the given radius,
perfect axes, 20 degC everywhere, unlimited travel. Motion defaults (speeds,
accelerations, approach distance) only affect the cycle-time estimate.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .._config import Table
from .._results import Result, result
from ..errors import InvalidInputError, MachineError

__all__ = [
    "ProbeModel",
    "GeometricErrors",
    "Motion",
    "TimeLog",
    "ISO_ERROR_KEYS",
    "COMPENSATION_MODES",
    "read_probe",
    "read_errors",
    "read_motion",
    "read_thermal",
]

COMPENSATION_MODES = ("approach", "normal", "none")

# ISO 230-1 names: E<error direction><moving axis>; A, B, C are rotations about X, Y, Z.
ISO_ERROR_KEYS = tuple(f"E{e}{axis}" for axis in "XYZ" for e in "XYZABC")
SQUARENESS_KEYS = ("squareness_xy", "squareness_xz", "squareness_yz")


@dataclass(frozen=True)
class ProbeModel:
    """A touch-trigger probe.

    Attributes
    ----------
    name : str
        The tip name that :meth:`SimulatedCMM.select_tool` accepts.
    radius : float
        Mechanical ball radius: the ball touches the surface offset by it.
    effective_radius : float
        The radius the controller compensates with (as qualified on a sphere).
    pretravel, pretravel_z : float
        Mean pre-travel for horizontal and vertical hits.
    lobing_order, lobing_amplitude, lobing_phase : int, float, float
        Direction-dependent pre-travel in the XY plane,
        ``amplitude * cos(order * azimuth + phase)`` (phase in radians).
    noise, tangential_noise : float
        1-sigma repeatability along the normal and in each tangential direction.
    compensation : str
        ``"approach"`` (along the approach vector: cosine error on oblique hits),
        ``"normal"`` (along the true surface normal) or ``"none"`` (ball centre).
    stylus : numpy.ndarray
        Offset of the ball centre from the ram's reference point (for Abbe errors).
    manual_scatter : float
        Extra 1-sigma scatter of operator (manual) hits along the normal.
    """

    name: str
    radius: float
    effective_radius: float
    pretravel: float = 0.0
    pretravel_z: float = 0.0
    lobing_order: int = 3
    lobing_amplitude: float = 0.0
    lobing_phase: float = 0.0
    noise: float = 0.0
    tangential_noise: float = 0.0
    compensation: str = "approach"
    stylus: np.ndarray = field(default_factory=lambda: np.zeros(3))
    manual_scatter: float = 0.0

    def pretravel_along(self, a: np.ndarray) -> float:
        """Pre-travel for a hit travelling along the unit vector `a`."""
        horiz = 1.0 - float(a[2]) ** 2
        xy = self.pretravel
        if self.lobing_amplitude:
            az = math.atan2(float(a[1]), float(a[0]))
            xy += self.lobing_amplitude * math.cos(self.lobing_order * az + self.lobing_phase)
        return xy * horiz + self.pretravel_z * (1.0 - horiz)


def read_probe(t: Table, *, units_scale: float) -> ProbeModel:
    """Read ``[probe]``."""
    radius = t.real("radius", positive=True)
    pre = t.real("pretravel", default=0.0, nonnegative=True)
    pre_z = t.real("pretravel_z", default=pre, nonnegative=True)
    lob = t.table("lobing", default=None)
    order, amp, phase = 3, 0.0, 0.0
    if lob is not None:
        order = lob.integer("order", default=3, minimum=1)
        amp = lob.real("amplitude", default=0.0)
        phase = lob.angle("phase", default=0.0, random=True)
        lob.close()
    if abs(amp) > pre:
        raise t.fail("lobing", f"amplitude ({abs(amp):g}) must not exceed the mean "
                     f"pre-travel 'pretravel' ({pre:g}), since pre-travel cannot be negative.")
    # As if qualified on a sphere with equatorial hits: horizontal hits come out unbiased.
    eff = t.real("effective_radius", default=radius - pre, positive=True)
    if eff > 1.5 * radius:
        raise t.fail("effective_radius", f"must be close to the ball radius ({radius:g}), "
                     f"got {eff:g}.")
    return ProbeModel(
        name=t.string("name", default="1"),
        radius=radius,
        effective_radius=eff,
        pretravel=pre,
        pretravel_z=pre_z,
        lobing_order=order,
        lobing_amplitude=amp,
        lobing_phase=phase,
        noise=t.real("noise", default=0.0, nonnegative=True),
        tangential_noise=t.real("tangential_noise", default=0.0, nonnegative=True),
        compensation=t.choice("compensation", COMPENSATION_MODES, default="approach"),
        stylus=t.vector("stylus", 3, default=[0.0, 0.0, 0.0]),
        manual_scatter=t.real("manual_scatter", default=0.0, nonnegative=True),
    )


def _rodrigues(v: np.ndarray) -> np.ndarray:
    """Rotation matrix of the rotation vector `v` (exact, for small or large angles)."""
    theta = float(np.linalg.norm(v))
    k = np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])
    if theta < 1e-8:
        return np.eye(3) + k + 0.5 * (k @ k)
    return np.eye(3) + math.sin(theta) / theta * k + (1 - math.cos(theta)) / theta**2 * (k @ k)


@dataclass(frozen=True)
class GeometricErrors:
    """The 21-parameter rigid-body error model of a moving-bridge CMM.

    The kinematic chain runs table -> Y carriage (bridge) -> X carriage -> Z ram ->
    stylus. Each axis ``i`` at scale reading ``s`` is displaced by the translation
    errors ``(EXi, EYi, EZi)(s)`` and turned by the rotation errors
    ``(EAi, EBi, ECi)(s)`` (radians, about X, Y and Z), each a polynomial in ``s``
    with ascending coefficients; the rotations act about the carriage's reference
    point, so they carry the lever arm of everything further down the chain and of
    the stylus offset (Abbe errors). The axes are out of square by three small angles
    (radians): positive ``squareness_xy`` closes the angle between +X and +Y, and
    ``squareness_xz``/``squareness_yz`` lean +Z towards +X/+Y. `scale` multiplies
    every scale reading (thermal expansion of the scales).
    """

    coefficients: dict = field(default_factory=dict)
    squareness: tuple[float, float, float] = (0.0, 0.0, 0.0)
    stylus: np.ndarray = field(default_factory=lambda: np.zeros(3))
    scale: float = 1.0

    @property
    def enabled(self) -> bool:
        """Whether the model changes anything."""
        return (self.scale != 1.0 or any(self.squareness)
                or any(np.any(c) for c in self.coefficients.values()))

    def _poly(self, key: str, s: float) -> float:
        c = self.coefficients.get(key)
        if c is None or len(c) == 0:
            return 0.0
        return float(np.polynomial.polynomial.polyval(s, c))

    def _axes(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        sxy, sxz, syz = self.squareness
        ex = np.array([1.0, 0.0, 0.0])
        ey = np.array([math.sin(sxy), math.cos(sxy), 0.0])
        ez = np.array([math.sin(sxz), math.sin(syz), 1.0])
        ez[2] = math.sqrt(max(1.0 - ez[0] ** 2 - ez[1] ** 2, 0.0))
        return ex, ey, ez

    def _carriage(self, axis: str, s: float) -> tuple[np.ndarray, np.ndarray]:
        delta = np.array([self._poly(f"E{e}{axis}", s) for e in "XYZ"])
        rot = _rodrigues(np.array([self._poly(f"E{e}{axis}", s) for e in "ABC"]))
        return delta, rot

    def actual(self, reported: np.ndarray) -> np.ndarray:
        """Where the ball centre really is when the controller reports `reported`."""
        q = np.asarray(reported, dtype=float) - self.stylus
        x, y, z = q * self.scale
        ex, ey, ez = self._axes()
        dx, rx = self._carriage("X", x)
        dy, ry = self._carriage("Y", y)
        dz, rz = self._carriage("Z", z)
        ram = z * ez + dz + rz @ self.stylus
        xcar = x * ex + dx + rx @ ram
        return y * ey + dy + ry @ xcar

    def reported(self, actual: np.ndarray) -> np.ndarray:
        """The controller's reading when the ball centre is really at `actual`."""
        target = np.asarray(actual, dtype=float)
        rep = target.copy()
        for _ in range(50):
            step = target - self.actual(rep)
            rep = rep + step
            if float(np.max(np.abs(step))) <= 1e-15 * (1.0 + float(np.max(np.abs(target)))):
                break
        return rep


def read_errors(t: Table | None, *, stylus: np.ndarray, scale: float) -> GeometricErrors:
    """Read ``[machine.errors]``."""
    coeffs = {}
    square = (0.0, 0.0, 0.0)
    if t is not None:
        for key in ISO_ERROR_KEYS:
            if t.has(key):
                coeffs[key] = t.real_list(key)
        square = tuple(t.real(k, default=0.0) for k in SQUARENESS_KEYS)
        for k, v in zip(SQUARENESS_KEYS, square, strict=True):
            if abs(v) > 0.01:
                raise t.fail(k, f"must be a small angle in radians (|value| <= 0.01), got {v!r}.")
        t.allow(ISO_ERROR_KEYS)
        t.close()
    return GeometricErrors(coefficients=coeffs, squareness=square,  # type: ignore[arg-type]
                           stylus=np.asarray(stylus, dtype=float), scale=scale)


@result
class TimeLog(Result):
    """Where the simulated machine spent its time (seconds)."""

    moving: float
    probing: float
    manual: float
    points: int
    manual_points: int

    _extra_dict = ("total",)

    @property
    def total(self) -> float:
        """Total cycle time."""
        return self.moving + self.probing + self.manual


@dataclass(frozen=True)
class Motion:
    """Axis limits and speeds, and the cycle time they imply.

    Moves are straight lines. Along a line the path speed and acceleration are the
    largest that keep every axis within its own limits; each move follows a
    trapezoidal (or triangular) speed profile from rest to rest.

    Attributes
    ----------
    limits : (3, 2) array or None
        Lower and upper ball-centre positions per axis (machine coordinates).
    speed, acceleration : (3,) array
        Per-axis maxima (units/s, units/s^2).
    probing_speed : float
        Speed of the final approach and search (units/s).
    approach_distance, retract_distance : float
        Where probing starts before the nominal point, and how far the probe backs
        off after a hit.
    dwell : float
        Seconds per touch (deceleration, trigger, settle).
    manual_time : float
        Seconds per operator hit.
    """

    limits: np.ndarray | None
    speed: np.ndarray
    acceleration: np.ndarray
    probing_speed: float
    approach_distance: float
    retract_distance: float
    dwell: float
    manual_time: float

    def __post_init__(self) -> None:
        # a zero speed or acceleration would divide by zero in move_time (issue 15, 7)
        for name in ("speed", "acceleration"):
            v = np.asarray(getattr(self, name), dtype=float)
            if v.shape != (3,) or not np.all(np.isfinite(v)) or np.any(v <= 0):
                raise InvalidInputError(f"{name} must be three positive finite per-axis "
                                        f"values, got {np.asarray(v).tolist()}.")
        if not (math.isfinite(self.probing_speed) and self.probing_speed > 0):
            raise InvalidInputError(f"probing_speed must be positive and finite, got "
                                    f"{self.probing_speed!r}.")
        for name in ("approach_distance", "retract_distance", "dwell", "manual_time"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0):
                raise InvalidInputError(f"{name} must be zero or positive and finite, got "
                                        f"{v!r}.")

    def check(self, point: np.ndarray, what: str) -> None:
        """Raise MachineError if `point` lies outside the axis limits."""
        if self.limits is None:
            return
        for i, axis in enumerate("XYZ"):
            lo, hi = self.limits[i]
            v = float(point[i])
            if not lo <= v <= hi:
                raise MachineError(
                    f"the {what} {np.round(point, 6).tolist()} is outside the {axis} travel "
                    f"[{lo:g}, {hi:g}] of the machine."
                )

    def move_time(self, p0: np.ndarray, p1: np.ndarray) -> float:
        """Seconds for a straight positioning move from rest to rest."""
        delta = [float(b) - float(a) for a, b in zip(p0, p1, strict=True)]
        d = math.sqrt(sum(x * x for x in delta))
        if d == 0.0:
            return 0.0
        v = acc = math.inf
        for x, vmax, amax in zip(delta, self.speed, self.acceleration, strict=True):
            if x:
                share = abs(x) / d
                v, acc = min(v, float(vmax) / share), min(acc, float(amax) / share)
        return trapezoid_time(d, v, acc)

    def probe_time(self, travel: float) -> float:
        """Seconds for a probing move of `travel` at probing speed, plus the dwell."""
        return max(travel, 0.0) / self.probing_speed + self.dwell

    def plan_time(self, nominals, approaches, *, radius: float, start=None):
        """Estimate the cycle time of probing `nominals` along `approaches`.

        Each point costs a straight move to its approach point, a probing move of
        `approach_distance` (the surface is assumed at the nominal point), the dwell
        and a retract; this is what the simulated CMM spends on a perfect part.

        Parameters
        ----------
        nominals, approaches : (n, 3) array_like
            The planned points and unit directions of travel (machine coordinates).
        radius : float
            The effective tip radius.
        start : array_like, optional
            Where the ball centre starts (default: at the first approach point).

        Returns
        -------
        TimeLog
        """
        from .._validation import as_points

        pts = as_points(nominals, name="nominals", dims=(3,))
        dirs = as_points(approaches, name="approaches", dims=(3,))
        if len(dirs) != len(pts):
            raise InvalidInputError(f"approaches must have one row per nominal point "
                                    f"({len(pts)}), got {len(dirs)}.")
        norms = np.linalg.norm(dirs, axis=1)
        if np.any(norms == 0):
            raise InvalidInputError("approaches must be non-zero vectors.")
        dirs = dirs / norms[:, None]
        pos = None if start is None else np.asarray(start, dtype=float)
        moving = probing = 0.0
        for p, a in zip(pts, dirs, strict=True):
            approach_point = p - a * (radius + self.approach_distance)
            if pos is not None:
                moving += self.move_time(pos, approach_point)
            probing += self.probe_time(self.approach_distance)
            centre = p - a * radius
            pos = centre - self.retract_distance * a
            moving += self.move_time(centre, pos)
        return TimeLog(moving=moving, probing=probing, manual=0.0, points=len(pts),
                       manual_points=0)


def trapezoid_time(d: float, v: float, acc: float) -> float:
    """Time to travel `d` from rest to rest with top speed `v` and acceleration `acc`."""
    if d <= v * v / acc:
        return 2.0 * math.sqrt(d / acc)
    return d / v + v / acc


def read_motion(t: Table | None, *, units_scale: float) -> Motion:
    """Read the motion keys of ``[machine]`` (defaults are given in mm and converted)."""
    s = units_scale  # mm -> file units

    def per_axis(key: str, default_mm: float) -> np.ndarray:
        if t is None or not t.has(key):
            return np.full(3, default_mm * s)
        value = t.raw(key)
        if isinstance(value, list):
            out = t.vector(key, 3)
        else:
            out = np.full(3, t.real(key))
        if np.any(out <= 0):
            raise t.fail(key, f"must be positive, got {np.asarray(out).tolist()}.")
        return out

    def pos(key: str, default: float, *, time: bool = False, zero_ok: bool = False) -> float:
        if t is None:
            return default if time else default * s
        dflt = default if time else default * s
        return t.real(key, default=dflt, nonnegative=zero_ok, positive=not zero_ok)

    limits = None
    if t is not None and t.has("limits"):
        lt = t.table("limits")
        limits = np.empty((3, 2))
        for i, axis in enumerate("xyz"):
            pair = lt.vector(axis, 2, default=[-math.inf, math.inf]) if lt.has(axis) \
                else np.array([-math.inf, math.inf])
            if not pair[0] < pair[1]:
                raise lt.fail(axis, f"must be [lower, upper] with lower < upper, got "
                              f"{pair.tolist()}.")
            limits[i] = pair
        lt.close()
    approach = pos("approach_distance", 2.0, zero_ok=True)
    return Motion(
        limits=limits,
        speed=per_axis("speed", 200.0),
        acceleration=per_axis("acceleration", 500.0),
        probing_speed=pos("probing_speed", 3.0),
        approach_distance=approach,
        retract_distance=(t.real("retract_distance", default=approach, nonnegative=True)
                          if t is not None else approach),
        dwell=pos("dwell", 0.15, time=True, zero_ok=True),
        manual_time=pos("manual_time", 5.0, time=True, zero_ok=True),
    )


@dataclass(frozen=True)
class Thermal:
    """Temperatures (degC) and expansion coefficients (1/K) of the part and scales."""

    part_temperature: float = 20.0
    part_expansion: float = 11.5e-6
    scale_temperature: float = 20.0
    scale_expansion: float = 0.0
    reference: float = 20.0

    @property
    def part_scale(self) -> float:
        """Linear size factor of the part relative to the reference temperature."""
        return 1.0 + self.part_expansion * (self.part_temperature - self.reference)

    @property
    def scale_factor(self) -> float:
        """True displacement per scale unit."""
        return 1.0 + self.scale_expansion * (self.scale_temperature - self.reference)


def read_thermal(t: Table | None) -> Thermal:
    """Read ``[thermal]``."""
    if t is None:
        return Thermal()

    def temp(key: str) -> float:
        v = t.real(key, default=20.0)
        if not -50.0 <= v <= 150.0:
            raise t.fail(key, f"must be a temperature in degC within [-50, 150], got {v!r}.")
        return v

    out = Thermal(
        part_temperature=temp("part_temperature"),
        part_expansion=t.real("part_expansion", default=11.5e-6, below=1e-3),
        scale_temperature=temp("scale_temperature"),
        scale_expansion=t.real("scale_expansion", default=0.0, below=1e-3),
    )
    t.close()
    return out

