"""Result types of the GD&T evaluations: datums, frames, zones, tolerance results."""

from __future__ import annotations

from typing import Any

import numpy as np

from .._results import Contact, Result, result

__all__ = ["DatumFeature", "Datum", "DatumFrame", "Zone", "ToleranceResult"]


@result
class DatumFeature(Result):
    """A measured datum feature, before a datum is established from it.

    Made by :func:`gmpc.gdt.datum_feature`; :func:`gmpc.gdt.datum_frame` establishes
    the datum with the constraints of its place in the frame.

    Attributes
    ----------
    label : str
        The datum letter, ``"A"``, ``"B"``, ...
    feature : str
        ``"plane"``, ``"hole"`` (an internal cylinder) or ``"shaft"`` (external).
    points : numpy.ndarray
        The measured points (n, 3).
    method : str
        The association: ``"minimax"`` (planes) or ``"maximum_inscribed"`` (holes)
        or ``"minimum_circumscribed"`` (shafts), or ``"least_squares"``.
    outward : numpy.ndarray or None
        A plane's nominal outward normal (pointing away from the material).
    axis : numpy.ndarray or None
        A cylinder's nominal axis direction, if given.
    location : numpy.ndarray or None
        The datum feature's basic location in the frame (a clocking hole's centre).
    modifier : str or None
        ``"MMB"`` or ``"LMB"`` (a material boundary), or None (RMB).
    boundary : float or None
        The diameter of that boundary.
    """

    label: str
    feature: str
    points: np.ndarray
    method: str
    outward: np.ndarray | None = None
    axis: np.ndarray | None = None
    location: np.ndarray | None = None
    modifier: str | None = None
    boundary: float | None = None


@result
class Datum(Result):
    """An established datum: a plane or an axis, with the contacts that define it.

    Attributes
    ----------
    label : str
        The datum letter.
    kind : str
        ``"plane"`` or ``"axis"`` (established by :func:`datum_frame`); also
        ``"line"`` and ``"point"`` (given, see :meth:`from_geometry`).
    feature : str
        The datum feature: ``"plane"``, ``"hole"`` or ``"shaft"``; for a given datum,
        what it was (e.g. ``"CIRCLE"``).
    method : str
        The association used.
    precedence : str
        ``"primary"``, ``"secondary"`` or ``"tertiary"``.
    constraint : str
        The orientation or location constraint applied, e.g. ``"perpendicular to A"``.
    point : numpy.ndarray
        A point of the datum plane or axis (machine coordinates).
    direction : numpy.ndarray or None
        For a plane, its outward unit normal (away from the material); for an axis or
        a line, its unit direction; for a point, None or a direction it carries (a
        circle's normal).
    size : float or None
        For a hole or shaft, the diameter of the associated cylinder.
    form_error : float
        The largest distance of the datum feature's points from the datum (planes), or
        the radial spread of its points about the datum axis (cylinders).
    deviations : numpy.ndarray
        Each point's signed distance from the datum: planes, along the outward normal
        (0 at the high points, negative into the material); cylinders, radial distance
        minus the datum radius.
    contacts : tuple of Contact
        The points that define the datum: ``"high"`` (on the datum plane or the
        cylinder) and ``"low"`` (at the largest distance, for minimax planes).
    n_points : int
        Number of points of the datum feature.
    certified : bool
        Whether the association's optimality condition was checked and holds.
    algorithm : str
        How it was computed.
    notes : tuple of str
        Remarks, such as why it is not certified.
    """

    label: str
    kind: str
    feature: str
    method: str
    precedence: str
    constraint: str
    point: np.ndarray
    direction: np.ndarray
    size: float | None
    form_error: float
    deviations: np.ndarray
    contacts: tuple[Contact, ...]
    n_points: int
    certified: bool
    algorithm: str
    modifier: str | None = None
    boundary: float | None = None
    notes: tuple[str, ...] = ()

    @classmethod
    def from_geometry(cls, kind: str, point: Any, direction: Any = None, *, label: str,
                      feature: str | None = None) -> Datum:
        """A datum given by its geometry, associated elsewhere (by a part program's fit).

        For :func:`frame_from_datums`. `kind` is ``"plane"`` (`direction` its outward
        normal), ``"axis"`` or ``"line"`` (`direction` along it) or ``"point"``
        (`direction` optional). It carries no points: ``n_points`` is 0 and
        ``form_error`` NaN.
        """
        from ..errors import InvalidInputError

        if kind not in ("plane", "axis", "line", "point"):
            raise InvalidInputError(f"kind must be one of 'plane', 'axis', 'line', 'point', "
                                    f"got {kind!r}.")
        p = np.array(point, dtype=np.float64)
        if p.shape != (3,) or not np.isfinite(p).all():
            raise InvalidInputError(f"point must be a finite 3-vector, got {point!r}.")
        d = None
        if direction is not None:
            d = np.array(direction, dtype=np.float64)
            n = float(np.sqrt(d @ d)) if d.shape == (3,) else 0.0
            if not (n > 0 and np.isfinite(n)):
                raise InvalidInputError(f"direction must be a finite non-zero 3-vector, "
                                        f"got {direction!r}.")
            if abs(n - 1.0) > 4e-16:  # unit to rounding: kept as given, bit for bit
                d = d / n
        elif kind != "point":
            raise InvalidInputError(f"direction is required for a {kind} datum.")
        return cls(label=label, kind=kind, feature=feature or kind, method="given",
                   precedence="", constraint="none", point=p, direction=d, size=None,
                   form_error=float("nan"), deviations=np.zeros(0), contacts=(),
                   n_points=0, certified=False, algorithm="given (associated elsewhere)")


@result
class DatumFrame(Result):
    """A datum reference frame: a coordinate system set by up to three datums.

    Part (frame) coordinates q of a machine point p are ``q = rotation @ (p - origin)``:
    the rows of `rotation` are the frame's x, y and z axes in machine coordinates.

    Attributes
    ----------
    datums : tuple of Datum
        The primary, secondary and tertiary datums that were given.
    origin : numpy.ndarray
        The frame's origin in machine coordinates.
    rotation : numpy.ndarray
        (3, 3) rotation; rows are the unit x, y, z axes (right-handed).
    axes : str
        Which frame axis each datum set, e.g. ``"zxy"``: the primary's direction is z,
        the one that fixes the rotation about it is x.
    free : tuple of str
        The degrees of freedom the datums leave free, among ``"tx", "ty", "tz", "rx",
        "ry", "rz"`` (translations along and rotations about the frame axes).
    shift : dict
        For datum features referenced at a material boundary (MMB/LMB): the label's
        allowed translation (radius of the shift, input units), for the position
        evaluation.
    notes : tuple of str
        How each datum was used.
    """

    datums: tuple[Datum, ...]
    origin: np.ndarray
    rotation: np.ndarray
    axes: str
    free: tuple[str, ...]
    shift: dict
    notes: tuple[str, ...] = ()

    def __getattr__(self, name: str) -> Any:
        # frame.A, frame.B, ...: the datum with that label.
        if len(name) <= 3 and name[:1].isupper():
            for d in object.__getattribute__(self, "datums"):
                if d.label == name:
                    return d
        raise AttributeError(f"DatumFrame has no attribute or datum {name!r}.")

    def __getitem__(self, label: str) -> Datum:
        for d in self.datums:
            if d.label == label:
                return d
        from ..errors import InvalidInputError

        have = ", ".join(d.label for d in self.datums)
        raise InvalidInputError(f"the frame has no datum {label!r}; it has {have}.")

    @property
    def labels(self) -> tuple[str, ...]:
        """The datum labels in precedence order."""
        return tuple(d.label for d in self.datums)

    @property
    def primary(self) -> Datum:
        """The primary datum."""
        return self.datums[0]

    @property
    def matrix(self) -> np.ndarray:
        """The 4 x 4 homogeneous transform from machine to frame coordinates."""
        m = np.eye(4)
        m[:3, :3] = self.rotation
        m[:3, 3] = -self.rotation @ self.origin
        return m

    def to_frame(self, points: Any) -> np.ndarray:
        """Machine coordinates -> frame (part) coordinates; (n, 3) or (3,)."""
        p = np.asarray(points, dtype=np.float64)
        return (p - self.origin) @ self.rotation.T

    def from_frame(self, points: Any) -> np.ndarray:
        """Frame (part) coordinates -> machine coordinates; (n, 3) or (3,)."""
        q = np.asarray(points, dtype=np.float64)
        return q @ self.rotation + self.origin

    def direction_from_frame(self, v: Any) -> np.ndarray:
        """A direction given in frame coordinates, in machine coordinates."""
        return np.asarray(v, dtype=np.float64) @ self.rotation


@result
class Zone(Result):
    """The smallest tolerance zone of the required shape, orientation and location.

    Attributes
    ----------
    shape : str
        ``"two_planes"``, ``"two_lines"``, ``"cylinder"``, ``"circle"``, ``"sphere"``,
        ``"box"`` or ``"profile"`` (a band about the nominal surface or line).
    size : float
        Its width (two planes, two lines, profile) or diameter (cylinder, circle,
        sphere); for a box, the largest of `widths`.
    point : numpy.ndarray
        A point of its median plane or axis, or its centre (machine coordinates).
    direction : numpy.ndarray or None
        The planes' normal or the cylinder's axis (machine coordinates); for a line
        profile, the normal of its section planes.
    widths : numpy.ndarray or None
        For a box: the width needed along each frame axis.
    """

    shape: str
    size: float
    point: np.ndarray
    direction: np.ndarray | None = None
    widths: np.ndarray | None = None


@result
class ToleranceResult(Result):
    """The evaluation of one geometrical tolerance (one feature control frame).

    Attributes
    ----------
    characteristic : str
        ``"parallelism"``, ``"perpendicularity"``, ``"angularity"``, ``"position"``,
        ``"coaxiality"``, ``"concentricity"``, ``"symmetry"``, ``"profile_surface"`` or
        ``"profile_line"``.
    feature : str
        What was toleranced: ``"plane"``, ``"line"``, ``"hole"``, ``"shaft"``,
        ``"point"``, ``"surface"``, ...
    value : float
        The measured value: the size of the smallest zone of the right shape,
        orientation and location that holds the toleranced feature.
    tolerance : float or None
        The stated tolerance (for a box zone, the largest stated width).
    bonus : float
        The extra tolerance from a material modifier (MMC, LMC), from the feature's
        actual size; 0 without one.
    datum_shift : float
        The extra tolerance granted by a datum feature referenced at a material
        boundary (diameter of the allowed shift), 0 without one.
    allowed : float or None
        tolerance + bonus + datum_shift, the limit the value is decided against.
    zone : Zone
        The zone itself.
    deviations : numpy.ndarray
        Signed deviation of each toleranced point (or derived point: section
        centres, median points) from the zone's median, in input units.
    contacts : tuple of Contact
        The points that fix the zone's size.
    datums : tuple of str
        The datum references, in precedence order.
    modifier : str or None
        ``"MMC"``, ``"LMC"`` or None.
    size : float or None
        The feature's actual size used for the bonus (mating or minimum-material
        envelope diameter).
    decision : Decision or None
        The ISO 14253-1 decision against `allowed`, with the `uncertainty` given (a
        zero uncertainty when none was given); None without a tolerance.
    certified : bool
        Whether the zone was proven the smallest (see `notes` for the scope).
    algorithm : str
        How the zone was computed.
    notes : tuple of str
        What was computed, and any caveat.
    """

    characteristic: str
    feature: str
    value: float
    tolerance: float | None
    bonus: float
    datum_shift: float
    allowed: float | None
    zone: Zone
    deviations: np.ndarray
    contacts: tuple[Contact, ...]
    datums: tuple[str, ...]
    modifier: str | None
    size: float | None
    decision: Any
    certified: bool
    algorithm: str
    notes: tuple[str, ...] = ()

    _extra_dict = ("verdict",)

    @property
    def verdict(self) -> str | None:
        """The decision's verdict as text (``"conformance_proven"``, ...), or None."""
        return None if self.decision is None else self.decision.verdict.value

    @property
    def conforms(self) -> bool | None:
        """True when conformance is proven, False when nonconformance is, else None."""
        if self.decision is None:
            return None
        v = self.decision.verdict.value
        if v == "conformance_proven":
            return True
        if v == "nonconformance_proven":
            return False
        return None
