"""Parallelism, perpendicularity and angularity (ISO 1101 clauses 18.9 to 18.11).

Each value is the size of the smallest zone of the standard's shape whose orientation is
fixed relative to the datum: the width of two parallel planes, or the diameter of a
cylinder (the diameter modifier, for lines and axes). Where the datum leaves the zone a
rotation (a plane perpendicular to a datum plane turns about the datum's normal), the
narrowest zone over that rotation is found exactly (see ``_zones``): minimum zone with the
orientation constrained.

The angle between the zone's direction (normal of the planes, axis of the cylinder) and
the datum's direction (a plane's normal, an axis) is, for a basic angle alpha:

==================  ==============  ===========  ==================  ==============
toleranced          zone            datum        parallel / perp.    angular
==================  ==============  ===========  ==================  ==============
plane               two planes      plane        0 / 90              alpha
plane               two planes      axis         90 / 0              90 - alpha
line or axis        two planes      plane        0 / 90              alpha
line or axis        two planes      axis         90 / 0              (not defined)
line or axis        cylinder        plane        (not defined) / 0   90 - alpha
line or axis        cylinder        axis         0 / (not defined)   alpha
==================  ==============  ===========  ==================  ==============

An angle of 0 fixes the zone; any other leaves it one rotation about the datum direction,
unless a second datum (`secondary`, the next compartment of the feature control frame)
fixes that rotation too: the zone's planes are then also perpendicular to the secondary
datum plane (or contain the secondary axis), and the value is the width along one fixed
normal.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .._validation import as_points, check_option, check_positive
from ..errors import InvalidInputError
from ._axis import derived_axis
from ._common import angle_value, as_datum, tolerance_result, uncertainty_value
from ._results import Zone
from ._zones import basis_for, circle_zone, width_along, width_on_cone

__all__ = ["parallelism", "perpendicularity", "angularity", "ORIENTED_FEATURES"]

ORIENTED_FEATURES = ("plane", "line", "hole", "shaft")
_HALF = 0.5 * math.pi


def _gamma(kind: str, feature: str, datum_kind: str, diameter: bool,
           alpha: float) -> float:
    """The angle between the zone's direction and the datum's (see the module table)."""
    name = {"parallelism": "parallel", "perpendicularity": "perpendicular"}.get(kind)
    if feature == "plane" or not diameter:
        if datum_kind == "plane":
            return {"parallel": 0.0, "perpendicular": _HALF}.get(name, alpha)
        if name is None and feature != "plane":
            raise InvalidInputError(
                "angularity of a line or axis to a datum axis needs diameter=True (a "
                "cylindrical zone).")
        return {"parallel": _HALF, "perpendicular": 0.0}.get(name, _HALF - alpha)
    if datum_kind == "plane":
        if name == "parallel":
            raise InvalidInputError(
                "parallelism of a line or axis to a datum plane has a zone of two "
                "parallel planes: use diameter=False.")
        return 0.0 if name == "perpendicular" else _HALF - alpha
    if name == "perpendicular":
        raise InvalidInputError(
            "perpendicularity of a line or axis to a datum axis has a zone of two "
            "parallel planes: use diameter=False.")
    return 0.0 if name == "parallel" else alpha


def _toleranced(points: Any, feature: str, axis: str, sections: Any):
    """The points the zone must hold, the feature's own direction, and notes."""
    from ..geometry import fit_line, fit_plane

    if feature == "plane":
        pts = as_points(points, dims=(3,), min_points=3, feature="plane")
        return pts, np.asarray(fit_plane(pts).normal), None, ()
    if feature == "line":
        pts = as_points(points, dims=(3,), min_points=2, feature="line")
        return pts, np.asarray(fit_line(pts).direction), None, ()
    pts = as_points(points, dims=(3,), min_points=6, feature=feature)
    ax = derived_axis(pts, method=axis, sections=sections)
    return ax.points, ax.direction, ax, (ax.note,)


def _secondary_normal(d: np.ndarray, s: np.ndarray, gamma: float, own: np.ndarray,
                      label: str) -> np.ndarray:
    """The zone normal at `gamma` to `d` and perpendicular to `s` (the secondary datum).

    Of the two such normals (mirror images about `d`), the one nearer the feature's own
    normal `own`: the zone turned as the feature nominally is.
    """
    if abs(float(d @ s)) > 1e-9:
        raise InvalidInputError(f"secondary datum {label} must be perpendicular to the "
                                "datum (two datums of one reference frame are).")
    w = np.cross(s, d)
    w /= np.linalg.norm(w)
    if float(own @ d) < 0:
        own = -own
    if float(own @ w) < 0:
        w = -w
    return math.cos(gamma) * d + math.sin(gamma) * w


def _orientation(kind: str, points: Any, datum: Any, *, feature: str, alpha: float,
                 tolerance: Any, diameter: bool, axis: str, sections: Any,
                 uncertainty: Any, coverage_factor: float, secondary: Any = None):
    datum = as_datum(datum)
    second = None if secondary is None else as_datum(secondary)
    if second is not None and diameter:
        raise InvalidInputError("secondary applies to a zone of two parallel planes "
                                "(diameter=False): a cylindrical zone has no turn to fix.")
    feature = check_option(feature, name="feature", choices=ORIENTED_FEATURES)
    if feature == "plane" and diameter:
        raise InvalidInputError("diameter=True (a cylindrical zone) applies to lines and "
                                "axes, not to a plane.")
    tol = None if tolerance is None else check_positive(tolerance, name="tolerance")
    u_exp = uncertainty_value(uncertainty)
    cf = check_positive(coverage_factor, name="coverage_factor")
    gamma = _gamma(kind, feature, datum.kind, diameter, alpha)
    pts, own, _, notes = _toleranced(points, feature, axis, sections)
    d = datum.direction
    if diameter:
        if gamma != 0.0:
            raise InvalidInputError(
                f"{kind} with a cylindrical zone at {math.degrees(gamma):.6g} degrees to "
                f"datum {datum.label} leaves the zone free to turn about it; this is not "
                "supported: give the zone of two parallel planes (diameter=False).")
        u, v = basis_for(d)
        c = pts.mean(axis=0)
        q = pts - c
        centre, dia, contacts, certified = circle_zone(np.column_stack([q @ u, q @ v]))
        point = c + centre[0] * u + centre[1] * v
        rel = q - (centre[0] * u + centre[1] * v)
        dist = np.linalg.norm(rel - np.outer(rel @ d, d), axis=1)
        zone = Zone(shape="cylinder", size=dia, point=point, direction=d)
        return tolerance_result(
            characteristic=kind, feature=feature, value=dia, tolerance=tol, zone=zone,
            deviations=dist, contacts=contacts, datums=(datum.label,),
            certified=certified, uncertainty=u_exp, coverage_factor=cf,
            algorithm="smallest circle around the projections along the zone's axis",
            notes=notes)
    if gamma == 0.0:
        pz = width_along(pts, d)
    elif second is not None:
        ref = own
        if feature != "plane":
            # A line's zone normal lies across it: its own "normal" for the choice of
            # the mirror image is the component of the secondary's cross product.
            ref = np.cross(second.direction, own)
        pz = width_along(pts, _secondary_normal(d, second.direction, gamma, ref,
                                                second.label))
    else:
        ref = own
        if feature != "plane":
            # The zone's planes contain the line: its normal is across the line, in
            # the plane of the line and the datum direction.
            t = own if float(own @ d) >= 0 else -own
            ref = d - float(d @ t) * t
            ref = None if float(np.linalg.norm(ref)) < 1e-9 else ref / np.linalg.norm(ref)
        pz = width_on_cone(pts, d, gamma, reference=ref)
        notes = notes + pz.notes
    c = pts.mean(axis=0)
    point = c + (pz.mid - float(c @ pz.normal)) * pz.normal
    zone = Zone(shape="two_planes", size=pz.width, point=point, direction=pz.normal)
    return tolerance_result(
        characteristic=kind, feature=feature, value=pz.width, tolerance=tol, zone=zone,
        deviations=pz.deviations, contacts=pz.contacts,
        datums=(datum.label,) + (() if second is None else (second.label,)),
        certified=pz.certified, algorithm=pz.algorithm, notes=notes,
        uncertainty=u_exp, coverage_factor=cf)


_DOC = """
    Parameters
    ----------
    points : (n, 3) array_like
        The points measured on the toleranced feature: a plane, a line (the points of
        the line itself, such as an edge or an already derived axis), or the surface
        of a hole or shaft, whose axis is derived from them.
    datum : Datum
        The datum plane or axis, for example ``frame.A`` from :func:`datum_frame`.{extra}
    secondary : Datum, optional
        A second datum of the same frame, perpendicular to `datum`, that fixes the
        zone's turn about `datum`'s direction: the zone's planes are also perpendicular
        to a secondary datum plane (contain a secondary axis). For example the line
        elements of a side face measured in a section parallel to the top A,
        perpendicular to datum B: ``perpendicularity(line, frame.B, feature="line",
        secondary=frame.A)``. Two planes only.
    feature : str
        ``"plane"``, ``"line"``, ``"hole"`` or ``"shaft"``.
    tolerance : float, optional
        The tolerance (zone width or diameter); without it there is no decision.
    diameter : bool
        The diameter modifier: a cylindrical zone (lines and axes only).
    axis : str
        For a hole or shaft: ``"median_line"`` (default: ISO 1101's extracted median
        line, the least-squares centres of its cross-sections) or ``"least_squares"``
        (the least-squares cylinder's axis).
    sections : array_like of int, optional
        For a hole or shaft: the cross-section of each point; by default the points
        are grouped by their position along the axis.
    uncertainty : float, optional
        The expanded uncertainty U of the value, for the ISO 14253-1 decision.
    coverage_factor : float
        k with U = k u (default 2).

    Returns
    -------
    ToleranceResult
"""


def parallelism(points: Any, datum: Any, *, feature: str = "plane",
                tolerance: float | None = None, diameter: bool = False,
                axis: str = "median_line", sections: Any = None,
                uncertainty: float | None = None, coverage_factor: float = 2.0,
                secondary: Any = None):
    return _orientation("parallelism", points, datum, feature=feature, alpha=0.0,
                        tolerance=tolerance, diameter=diameter, axis=axis,
                        sections=sections, uncertainty=uncertainty,
                        coverage_factor=coverage_factor, secondary=secondary)


def perpendicularity(points: Any, datum: Any, *, feature: str = "plane",
                     tolerance: float | None = None, diameter: bool = False,
                     axis: str = "median_line", sections: Any = None,
                     uncertainty: float | None = None, coverage_factor: float = 2.0,
                secondary: Any = None):
    return _orientation("perpendicularity", points, datum, feature=feature,
                        alpha=_HALF, tolerance=tolerance, diameter=diameter, axis=axis,
                        sections=sections, uncertainty=uncertainty,
                        coverage_factor=coverage_factor, secondary=secondary)


def angularity(points: Any, datum: Any, *, angle: float, feature: str = "plane",
               tolerance: float | None = None, diameter: bool = False,
               axis: str = "median_line", sections: Any = None,
               uncertainty: float | None = None, coverage_factor: float = 2.0,
                secondary: Any = None):
    return _orientation("angularity", points, datum, feature=feature,
                        alpha=angle_value(angle), tolerance=tolerance, diameter=diameter,
                        axis=axis, sections=sections, uncertainty=uncertainty,
                        coverage_factor=coverage_factor, secondary=secondary)


parallelism.__doc__ = """Parallelism of a plane, line or axis to a datum plane or axis.

    The value is the width of the narrowest two parallel planes parallel to the datum
    (a plane, or a line to a datum plane), or containing the datum's direction (to a
    datum axis, turned about it), that hold the feature; with ``diameter=True``, the
    diameter of the narrowest cylinder parallel to a datum axis.
""" + _DOC.format(extra="")

perpendicularity.__doc__ = """Perpendicularity of a plane, line or axis to a datum plane or axis.

    The value is the width of the narrowest two parallel planes perpendicular to the
    datum (turned about a datum plane's normal to the narrowest), or with
    ``diameter=True`` the diameter of the narrowest cylinder along a datum plane's
    normal, that holds the feature.

    Examples
    --------
    A face 40 mm tall leaning 0.02 mm out of square with the datum plane A:

    >>> import numpy as np
    >>> import gmpc
    >>> g = np.linspace(0, 1, 5)
    >>> u, v = [a.ravel() for a in np.meshgrid(g, g)]
    >>> A = gmpc.datum(np.column_stack([80 * u, 50 * v, 0 * u]), label="A",
    ...                outward=[0, 0, -1])
    >>> face = np.column_stack([0.02 * v, 50 * u, 40 * v])
    >>> res = gmpc.perpendicularity(face, A, tolerance=0.05)
    >>> round(res.value, 12), res.verdict
    (0.02, 'conformance_proven')
""" + _DOC.format(extra="")

angularity.__doc__ = """Angularity of a plane, line or axis to a datum plane or axis.

    The value is the width of the narrowest two parallel planes inclined at the basic
    `angle` to the datum (free to turn about the datum direction) that hold the feature,
    or with ``diameter=True`` the diameter of a cylinder at that angle to a datum axis
    when its orientation is fixed.
""" + _DOC.format(extra="""
    angle : float
        The basic angle between the feature and the datum, in radians (0 to pi/2).""")
