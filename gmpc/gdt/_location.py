"""Coaxiality, concentricity and symmetry (ISO 1101 clauses 18.13 and 18.14)."""

from __future__ import annotations

from typing import Any

import numpy as np

from .._results import Contact
from .._validation import as_points, check_option, check_positive
from ..errors import InvalidInputError
from ._axis import derived_axis
from ._common import as_datum, tolerance_result, uncertainty_value, unit
from ._results import Zone
from ._zones import basis_for

__all__ = ["coaxiality", "concentricity", "symmetry"]

def coaxiality(points: Any, datum: Any, *, feature: str = "hole",
               tolerance: float | None = None, axis: str = "median_line",
               sections: Any = None, uncertainty: float | None = None,
               coverage_factor: float = 2.0):
    """Coaxiality of a hole's or shaft's axis (or a line) with a datum axis.

    The value is the diameter of the smallest cylinder coaxial with the datum axis that
    holds the toleranced axis: twice the largest distance of its derived points (the
    extracted median line's section centres, or the least-squares axis's ends) from the
    datum axis.

    Parameters
    ----------
    points : (n, 3) array_like
        The surface points of the hole or shaft, or the points of a line.
    datum : Datum
        A datum axis (``frame.A`` of a hole or shaft datum).
    feature : str
        ``"hole"``, ``"shaft"`` or ``"line"``.
    tolerance, axis, sections, uncertainty, coverage_factor
        As for :func:`perpendicularity`.

    Returns
    -------
    ToleranceResult
    """
    datum = _axis_datum(datum, "coaxiality")
    feature = check_option(feature, name="feature", choices=("hole", "shaft", "line"))
    if feature == "line":
        pts = as_points(points, dims=(3,), min_points=2, feature="line")
        derived, notes = pts, ()
    else:
        pts = as_points(points, dims=(3,), min_points=6, feature=feature)
        ax = derived_axis(pts, method=axis, direction=datum.direction, sections=sections)
        derived, notes = ax.points, (ax.note,)
    return _about_axis("coaxiality", feature, derived, datum, tolerance, notes,
                       uncertainty, coverage_factor, shape="cylinder")


def _axis_datum(datum: Any, what: str):
    datum = as_datum(datum)
    if datum.kind != "axis":
        raise InvalidInputError(f"{what} needs a datum axis (a hole or shaft datum); "
                                f"datum {datum.label} is a plane.")
    return datum


def _about_axis(kind, feature, derived, datum, tolerance, notes, uncertainty,
                coverage_factor, *, shape):
    tol = None if tolerance is None else check_positive(tolerance, name="tolerance")
    d = datum.direction
    rel = derived - datum.point
    perp = rel - np.outer(rel @ d, d)
    dist = np.linalg.norm(perp, axis=1)
    k = int(np.argmax(dist))
    value = 2.0 * float(dist[k])
    zone = Zone(shape=shape, size=value, point=np.asarray(datum.point), direction=d)
    return tolerance_result(
        characteristic=kind, feature=feature, value=value, tolerance=tol, zone=zone,
        deviations=dist, contacts=(Contact(index=k, role="outer",
                                           deviation=float(dist[k])),),
        datums=(datum.label,), certified=True, notes=notes,
        algorithm="largest distance of the derived points from the datum axis",
        uncertainty=uncertainty_value(uncertainty),
        coverage_factor=check_positive(coverage_factor, name="coverage_factor"))


def concentricity(points: Any, datum: Any, *, tolerance: float | None = None,
                  sections: Any = None, uncertainty: float | None = None,
                  coverage_factor: float = 2.0):
    """Concentricity of a circle's centre with a datum axis (ISO 1101, a cross-section).

    Each cross-section perpendicular to the datum axis (the points grouped by their
    position along it, or by `sections`) gives the centre of its least-squares circle;
    the value is twice the largest distance of those centres from the datum axis.
    ASME Y14.5-2009's concentricity of median points is a different definition and is
    not computed.

    Parameters
    ----------
    points : (n, 3) array_like
        Points of one or more circles (cross-sections) of the toleranced feature.
    datum : Datum
        A datum axis.
    tolerance, sections, uncertainty, coverage_factor
        As for :func:`coaxiality`.

    Returns
    -------
    ToleranceResult
    """
    from ..geometry import fit_circle
    from ._axis import _sections

    datum = _axis_datum(datum, "concentricity")
    pts = as_points(points, dims=(3,), min_points=3, feature="circle")
    d = datum.direction
    u, v = basis_for(d)
    q = pts - datum.point
    t = q @ d
    labels = _sections(t, sections, float(np.ptp(pts, axis=0).max()))
    centres = []
    for s in range(int(labels.max()) + 1):
        sel = q[labels == s]
        if sel.shape[0] < 3:
            raise InvalidInputError(f"section {s} has {sel.shape[0]} points; a circle "
                                    "needs at least 3.")
        fit = fit_circle(np.column_stack([sel @ u, sel @ v]))
        centres.append(datum.point + fit.center[0] * u + fit.center[1] * v
                       + float((sel @ d).mean()) * d)
    notes = (f"the centres of the least-squares circles of {len(centres)} cross-sections "
             "perpendicular to the datum axis",)
    return _about_axis("concentricity", "circle", np.vstack(centres), datum, tolerance,
                       notes, uncertainty, coverage_factor, shape="circle")


def symmetry(points: Any, datum: Any, *, opposite: Any = None,
             feature: str = "median_surface", axis: Any = None, tolerance: float | None = None,
             uncertainty: float | None = None, coverage_factor: float = 2.0):
    """Symmetry about a datum plane (ISO 1101): of a median surface or a circle's centre.

    With ``feature="median_surface"`` the median points are the midpoints of opposed
    pairs: ``points[i]`` on one face and ``opposite[i]`` on the other. With
    ``feature="circle"`` the derived point is the centre of the least-squares circle of
    the points seen along `axis` (a bore's or boss's cross-section). The value is the
    width of the two planes symmetric about the datum plane that hold the derived
    points: twice the largest distance from it.

    Parameters
    ----------
    points : (n, 3) array_like
        The points of one face (with `opposite`), or of one circle.
    datum : Datum
        The datum plane (for example the median plane of a width datum feature from
        :func:`width_datum`, or a datum plane of the frame).
    opposite : (n, 3) array_like, optional
        For a median surface (required): the paired points of the other face.
    feature : str
        ``"median_surface"`` (default) or ``"circle"``.
    axis : (3,) array_like, optional
        For a circle (required): the normal of its plane (for example the primary
        datum's direction, ``frame.A.direction``).
    tolerance, uncertainty, coverage_factor
        As for :func:`perpendicularity`.

    Returns
    -------
    ToleranceResult
    """
    datum = as_datum(datum)
    if datum.kind != "plane":
        raise InvalidInputError(f"symmetry needs a datum plane; datum {datum.label} is "
                                "an axis.")
    feature = check_option(feature, name="feature", choices=("median_surface", "circle"))
    if feature == "circle":
        mid, note = _circle_centre(points, opposite, axis)
    else:
        if axis is not None:
            raise InvalidInputError("axis applies to feature='circle'; a median surface "
                                    "is given by paired points (opposite=).")
        if opposite is None:
            raise InvalidInputError("opposite is required for a median surface: the "
                                    "paired points of the other face.")
        a = as_points(points, dims=(3,), min_points=1)
        b = as_points(opposite, name="opposite", dims=(3,), min_points=1)
        if a.shape != b.shape:
            raise InvalidInputError(
                f"opposite must pair each of the {a.shape[0]} points with one point of "
                f"the other face, got {b.shape[0]}.")
        mid = 0.5 * (a + b)
        note = f"{a.shape[0]} median points, midpoints of the paired points"
    dev = (mid - datum.point) @ datum.direction
    k = int(np.argmax(np.abs(dev)))
    value = 2.0 * float(np.abs(dev[k]))
    tol = None if tolerance is None else check_positive(tolerance, name="tolerance")
    zone = Zone(shape="two_planes", size=value, point=np.asarray(datum.point),
                direction=np.asarray(datum.direction))
    return tolerance_result(
        characteristic="symmetry", feature=feature, value=value, tolerance=tol,
        zone=zone, deviations=dev,
        contacts=(Contact(index=k, role="outer", deviation=float(dev[k])),),
        datums=(datum.label,), certified=True,
        algorithm="largest distance of the "
                  f"{'centre' if feature == 'circle' else 'median points'} from the datum plane",
        notes=(note,), uncertainty=uncertainty_value(uncertainty),
        coverage_factor=check_positive(coverage_factor, name="coverage_factor"))


def _circle_centre(points: Any, opposite: Any, axis: Any) -> tuple[np.ndarray, str]:
    """The least-squares centre of a circle's points seen along `axis`, as a (1, 3) row."""
    from ..geometry import fit_circle

    if opposite is not None:
        raise InvalidInputError("opposite applies to a median surface; a circle's "
                                "symmetry takes its own points only.")
    if axis is None:
        raise InvalidInputError("axis is required for feature='circle': the normal of the "
                                "circle's plane, e.g. frame.A.direction.")
    n = unit(axis, name="axis")
    pts = as_points(points, dims=(3,), min_points=3, feature="circle")
    u, v = basis_for(n)
    c = pts.mean(axis=0)
    fit = fit_circle(np.column_stack([(pts - c) @ u, (pts - c) @ v]))
    centre = c + float(fit.center[0]) * u + float(fit.center[1]) * v
    return centre[None, :], "the centre of the least-squares circle of the points"
