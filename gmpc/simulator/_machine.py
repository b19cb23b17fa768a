"""The simulated CMM: a virtual part on the table, probed through the machine models."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._limits import current_budget
from .._validation import as_vector, check_int
from ..errors import MachineError, SurfaceNotFoundError
from ..machine import Hit, ToolInfo, probe_arguments
from ._features import Bore, Boss, Feature, Touch
from ._models import GeometricErrors, Motion, ProbeModel, TimeLog

__all__ = ["Part", "OperatorTarget", "SimulatedCMM"]


class Part:
    """The virtual part: its features (part frame) and its pose on the table.

    A part point ``p`` sits at ``origin + rotation @ (scale * p)`` in machine
    coordinates; `scale` is the thermal size factor of the part.
    """

    def __init__(self, features: Sequence[Feature], *, origin: np.ndarray,
                 rotation: np.ndarray, scale: float = 1.0) -> None:
        self.features = tuple(features)
        self.origin = np.asarray(origin, dtype=float)
        self.rotation = np.asarray(rotation, dtype=float)
        self.scale = float(scale)
        self._holes = tuple(f for f in self.features if not f.additive)
        self._by_name = {f.name: f for f in self.features}
        for boss in self.features:
            if isinstance(boss, Boss):
                for bore in self._holes:
                    if isinstance(bore, Bore) and abs(bore.top - boss.top) < 1e-9 and \
                            np.allclose(bore.center, boss.center, atol=1e-9):
                        boss.hole_radius = max(boss.hole_radius, bore.radius)

    def feature(self, name: str) -> Feature:
        """The feature called `name`."""
        return self._by_name[name]

    def to_machine(self, p: np.ndarray) -> np.ndarray:
        """Part-frame point -> machine coordinates."""
        return self.origin + self.rotation @ (self.scale * np.asarray(p, dtype=float))

    def to_part(self, m: np.ndarray) -> np.ndarray:
        """Machine coordinates -> part-frame point."""
        return self.rotation.T @ (np.asarray(m, dtype=float) - self.origin) / self.scale

    def dir_to_machine(self, v: np.ndarray) -> np.ndarray:
        """Part-frame direction -> machine direction."""
        return self.rotation @ np.asarray(v, dtype=float)

    def dir_to_part(self, v: np.ndarray) -> np.ndarray:
        """Machine direction -> part-frame direction."""
        return self.rotation.T @ np.asarray(v, dtype=float)

    def removed(self, point: np.ndarray, *, ignore: str | None = None) -> bool:
        """Whether a part-frame point lies in a hole cut by some bore."""
        pts = np.asarray(point, dtype=float)[None, :]
        return any(bool(h.removes(pts)[0]) for h in self._holes if h.name != ignore)

    def first_touch(self, c0: np.ndarray, a: np.ndarray, r: float, t_max: float,
                    z: float) -> Touch | None:
        """The first contact of a ball moving from c0 along a (part frame)."""
        found: list[Touch] = []
        for f in self.features:
            found += f.touch(c0, a, r, t_max, z)
        found.sort(key=lambda c: c.t)
        for touch in found:
            if touch.additive and self._holes:
                pts = touch.foot[None, :]
                if any(bool(h.removes(pts)[0]) for h in self._holes):
                    continue  # this bit of the surface has been drilled away
            return touch
        return None


@dataclass(frozen=True)
class OperatorTarget:
    """How the simulated operator takes manual hits for one program label.

    Attributes
    ----------
    label : str
        The program's name for the feature (``TOP``, ``FORX``, ...).
    feature, face : str
        What the operator touches.
    band : (float, float) or None
        Depth range below the top (side faces, bores, bosses) or elevation range in
        radians (spheres); None for the default.
    order : str or None
        The hit order (None: the face's natural order).
    scatter : float or None
        Extra 1-sigma scatter along the normal (None: ``[probe].manual_scatter``).
    margin : float
        Fraction of the face kept clear at its ends.
    points, approaches : (n, 3) arrays or None
        Fixed aim points and travel directions (part frame), instead of random spots.
    """

    label: str
    feature: str
    face: str | None
    band: tuple[float, float] | None = None
    order: str | None = None
    scatter: float | None = None
    margin: float = 0.1
    points: np.ndarray | None = None
    approaches: np.ndarray | None = None


def _where_to_edit(source: str) -> str:
    """Where a user changes the set-up: the run file, never a file inside gmpc itself."""
    path = Path(str(source))
    shipped = Path(__file__).resolve().parent / "parts"
    try:
        is_shipped = path.suffix == ".toml" and path.resolve().parent == shipped
    except OSError:
        is_shipped = False
    if is_shipped:
        return (f"in your own copy of the shipped part {path.stem} (gmpc part show "
                f"{path.stem} prints where it is; use the copy with --part)")
    return f"in {source}"


def _tangents(n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    ref = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    t1 = np.cross(n, ref)
    t1 /= np.linalg.norm(t1)
    return t1, np.cross(n, t1)


class SimulatedCMM:
    """A coordinate measuring machine in software, implementing :class:`gmpc.machine.Machine`.

    Build it with :func:`gmpc.simulator.load_setup` (or ``setup_from_dict``), which
    reads the part, the probe and the machine models from a run file.

    Probing follows I++ DME's ``PtMeas``: the ball centre starts `approach_distance`
    plus the effective tip radius before the nominal point and travels along the
    approach vector until the ball touches the part, or until its leading point is
    `search_distance` past the nominal point (then :class:`SurfaceNotFoundError`).
    Moves are not checked for collisions.

    Attributes
    ----------
    units : str
        ``"inch"`` or ``"mm"``.
    part : Part
        The virtual part.
    probe_model : ProbeModel
    motion : Motion
    errors : GeometricErrors
    """

    def __init__(self, *, units: str, part: Part, probe: ProbeModel, motion: Motion,
                 errors: GeometricErrors, operator: dict[str, OperatorTarget],
                 noise_rng: np.random.Generator, operator_rng: np.random.Generator,
                 source: str = "the run file") -> None:
        self.units = units
        self.part = part
        self.probe_model = probe
        self.motion = motion
        self.errors = errors
        self._operator = {k.upper(): v for k, v in operator.items()}
        self._noise = noise_rng
        self._oper_rng = operator_rng
        self._source = source
        self._where = _where_to_edit(source)
        self._pos = self._home()
        self._moving = self._probing = self._manual = 0.0
        self._points = self._manual_points = 0

    def _home(self) -> np.ndarray:
        lim = self.motion.limits
        if lim is None:
            return np.zeros(3)
        home = np.where(np.isfinite(lim[:, 1]), lim[:, 1], 0.0)
        return np.clip(home, lim[:, 0], lim[:, 1])

    # -- the Machine protocol ------------------------------------------------------
    def position(self) -> np.ndarray:
        """The current ball-centre position (machine coordinates)."""
        return self._pos.copy()

    def select_tool(self, name: str) -> ToolInfo:
        """Make the tip `name` active; the simulated CMM carries one tip."""
        tip = self.probe_model.name
        if str(name).strip().lower() != tip.lower():
            raise MachineError(f"the machine has no tool {name!r}; its only tip is {tip!r} "
                               f"([probe].name {self._where}).")
        return ToolInfo(name=tip, radius=self.probe_model.effective_radius)

    def move_to(self, point: Sequence[float]) -> None:
        """Move the ball centre to `point` in a straight line."""
        p = as_vector(point, name="point", size=3)
        self.motion.check(p, "target of the move")
        self._moving += self.motion.move_time(self._pos, p)
        self._pos = p

    def probe(self, nominal: Sequence[float], approach: Sequence[float],
              search_distance: float) -> Hit:
        """Probe near `nominal` travelling along `approach` (see the class notes)."""
        p, a, search = probe_arguments(nominal, approach, search_distance)
        r_eff = self.probe_model.effective_radius
        start = p - a * (r_eff + self.motion.approach_distance)
        travel = self.motion.approach_distance + search
        self.motion.check(start, "approach point")
        self.motion.check(start + travel * a, "end of the search")
        self._moving += self.motion.move_time(self._pos, start)
        self._pos = start
        found, z = self._touch(start, a, travel)
        if found is None:
            self._probing += self.motion.probe_time(travel)
            self._moving += self.motion.move_time(start + travel * a, start)
            raise SurfaceNotFoundError(
                f"surface not found: nothing within search_distance {search:g} past the "
                f"nominal point {np.round(p, 6).tolist()} along {np.round(a, 6).tolist()}."
            )
        centre, normal, label = found
        return self._record(centre, normal, a, p, z, start=start, label=label)

    def manual_hits(self, n: int, target: str) -> list[Hit]:
        """Take `n` operator hits on the feature that ``[operator]`` gives for `target`.

        The hits land at random spots on the face, in its natural order (see the
        documentation of ``[operator]``), with the probe's noise plus the operator's
        extra scatter.
        """
        n = check_int(n, name="n", minimum=1)
        current_budget().check_points(n, what=f"{n:,} manual hits")
        spec = self._operator.get(str(target).upper())
        if spec is None:
            known = ", ".join(sorted(self._operator)) or "none"
            raise MachineError(
                f"the simulated operator has no instructions for manual hits on "
                f"{target!r}: add {str(target).upper()} = {{ feature = ..., face = ... }} "
                f"to [operator] {self._where} (labels there: {known})."
            )
        feature = self.part.feature(spec.feature)
        spots = self._spots(spec, feature, n)
        scatter = (self.probe_model.manual_scatter if spec.scatter is None
                   else spec.scatter)
        clearance = max(2.0 * self.motion.approach_distance, 3.0 * self.probe_model.radius)
        hits = []
        for i, (aim, app) in enumerate(spots):
            point = self.part.to_machine(aim)
            a = self.part.dir_to_machine(app)
            a = a / np.linalg.norm(a)
            start = point - a * (self.probe_model.effective_radius + clearance)
            found, z = self._touch(start, a, 2.0 * clearance)
            if found is None:
                where = spec.feature + (f".{spec.face}" if spec.face else "")
                raise MachineError(
                    f"manual hit {i + 1} of {n} for {spec.label!r} found no surface near "
                    f"{where}; check the operator's depth for {spec.label} {self._where}."
                )
            centre, normal, label = found
            extra = scatter * float(self._noise.standard_normal())
            hit = self._record(centre, normal, a, None, z, start=None, label=label,
                               extra=extra)
            hits.append(hit)
        self._manual += n * self.motion.manual_time
        self._manual_points += n
        return hits

    # -- clock -----------------------------------------------------------------------
    @property
    def time(self) -> TimeLog:
        """Cycle time so far, split into moving, probing and manual time."""
        return TimeLog(moving=self._moving, probing=self._probing, manual=self._manual,
                       points=self._points, manual_points=self._manual_points)

    @property
    def elapsed(self) -> float:
        """Total simulated seconds since the machine was built (or reset)."""
        return self._moving + self._probing + self._manual

    def reset_clock(self) -> None:
        """Zero the cycle-time counters."""
        self._moving = self._probing = self._manual = 0.0
        self._points = self._manual_points = 0

    # -- internals -------------------------------------------------------------------
    def _spots(self, spec: OperatorTarget, feature: Feature, n: int):
        if spec.points is not None:
            if n > len(spec.points):
                raise MachineError(
                    f"the program asks for {n} manual hits on {spec.label!r}, but "
                    f"[operator].{spec.label}.points {self._where} lists only "
                    f"{len(spec.points)}."
                )
            return list(zip(spec.points[:n], spec.approaches[:n], strict=True))
        r = self.probe_model.radius
        for _ in range(100):
            spots = feature.spots(spec.face, n, self._oper_rng, r=r, band=spec.band,
                                  order=spec.order, margin=spec.margin)
            if not any(self.part.removed(s.point, ignore=feature.name) for s in spots):
                return [(s.point, s.approach) for s in spots]
        raise MachineError(
            f"the simulated operator could not place {n} manual hits for {spec.label!r} "
            f"on {spec.feature} clear of its holes; give explicit points {self._where}."
        )

    def _touch(self, start: np.ndarray, a: np.ndarray, travel: float):
        """Contact along a commanded straight path: ((centre, normal, label), draws)."""
        z = self._noise.standard_normal(4)
        errs = self.errors
        if errs.enabled:
            a0 = errs.actual(start)
            seg = errs.actual(start + travel * a) - a0
            length = float(np.linalg.norm(seg))
            da = seg / length
        else:
            a0, da, length = start, a, travel
        part = self.part
        k = part.scale
        touch = part.first_touch(part.to_part(a0), part.dir_to_part(da),
                                 self.probe_model.radius / k, length / k, float(z[0]))
        if touch is None:
            return None, z
        centre = part.to_machine(touch.centre)
        normal = part.dir_to_machine(touch.normal)
        if errs.enabled:
            centre = errs.reported(centre)
        label = touch.feature + (f".{touch.face}" if touch.face else "")
        return (centre, normal, label), z

    def _record(self, centre, normal, a, nominal, z, *, start, label, extra=0.0) -> Hit:
        pm = self.probe_model
        pre = pm.pretravel_along(a)
        c = centre + pre * a
        if pm.noise or extra:
            c = c + (pm.noise * float(z[1]) + extra) * normal
        if pm.tangential_noise:
            t1, t2 = _tangents(normal)
            c = c + pm.tangential_noise * (float(z[2]) * t1 + float(z[3]) * t2)
        if pm.compensation == "approach":
            point = c + pm.effective_radius * a
        elif pm.compensation == "normal":
            point = c - pm.effective_radius * normal
        else:
            point = c
        if start is not None:
            self._probing += self.motion.probe_time(float((c - start) @ a))
        retract = c - self.motion.retract_distance * a
        self._moving += self.motion.move_time(c, retract)
        self._pos = retract
        self._points += 1
        return Hit(point=point, normal=normal, nominal=point if nominal is None else nominal,
                   approach=a, centre=c, compensated=pm.compensation != "none",
                   feature=label)

