"""Form plots in space: the developed cylinder and the sphere's latitude-longitude map.

Each function fits what it shows through :mod:`gmpc.geometry` (or takes the fit),
draws on a fresh Agg figure, optionally saves it (PNG or SVG by suffix) and returns the
figure. Artists that carry data have a ``gid`` (``"surface"``, ``"data"``,
``"contacts-outer"``, ...) so that tests and users can read back what was drawn.
"""

from __future__ import annotations

import os
from typing import Any

import numpy as np

from .._validation import as_points, check_option
from ..errors import InvalidInputError
from ._figure import deviation_scale, new_figure, save_figure

__all__ = ["plot_cylindricity", "plot_sphericity"]

_METHODS = ("minimum_zone", "least_squares", "maximum_inscribed", "minimum_circumscribed")
_SHORT = {"minimum_zone": "MZ", "least_squares": "LS", "maximum_inscribed": "MIC",
          "minimum_circumscribed": "MCC"}


def _frame(axis: np.ndarray) -> tuple[np.ndarray, str]:
    """Rows (e1, e2, axis), e1 along the input's x projected normal to `axis`.

    Near the x axis (where that projection is short) y is used instead; both cannot be
    short at once. Returns the rows and the name of the direction, for the labels.
    """
    k, name = (0, "+x") if abs(float(axis[0])) < 0.8 else (1, "+y")
    e1 = np.eye(3)[k] - axis[k] * axis
    e1 /= np.linalg.norm(e1)
    return np.vstack([e1, np.cross(axis, e1), axis]), name


def _prepare(kind: str, points, fit, method: str, unit: str, *, min_points: int):
    """(points, the fit, the least-squares fit, deviation factor and unit)."""
    from .. import geometry

    pts = as_points(points, dims=(3,), min_points=min_points, feature=f"{kind} map")
    method = check_option(method, name="method", choices=_METHODS)
    func = getattr(geometry, f"fit_{kind}")
    if fit is None:
        fit = func(pts, method=method)
    elif fit.n_points != pts.shape[0]:
        raise InvalidInputError(f"fit was made to {fit.n_points} points, but points holds "
                                f"{pts.shape[0]}; pass the points the fit was made to.")
    ls = fit if fit.method == "least_squares" else func(pts)
    return (pts, fit, ls) + deviation_scale(unit)


def _map(fig, ax, x, y, dev, half, *, periodic: float | None, dev_unit: str, label: str,
         x_scale: float = 1.0):
    """Filled contours of `dev` over (x, y), the colour scale spanning -half..half.

    The mesh is built with x multiplied by `x_scale`, which makes lengths along x and y
    comparable (degrees of angle to millimetres of arc on a cylinder): in a mesh
    stretched along x every triangle is a sliver, and the border-sliver mask below
    would eat through the whole map.
    """
    from matplotlib.tri import TriAnalyzer, Triangulation

    xs, ys, ds = x, y, dev
    if periodic is not None:
        # Copies a period to each side so that the seam is drawn like any other place.
        xs = np.concatenate([x - periodic, x, x + periodic])
        ys = np.concatenate([y, y, y])
        ds = np.concatenate([dev, dev, dev])
    try:
        mesh = Triangulation(xs * x_scale, ys)
    except (ValueError, RuntimeError) as exc:
        raise InvalidInputError(f"points: a deviation map needs points spread over the "
                                f"surface ({exc}).") from None
    # Slivers along the edges of the point set would smear colour across the border.
    mask = TriAnalyzer(mesh).get_flat_tri_mask(min_circle_ratio=0.02, rescale=False)
    if periodic is not None:
        mask |= _across_gaps(xs[mesh.triangles], x, y, periodic)
    tri = Triangulation(xs, ys, triangles=mesh.triangles, mask=mask)
    levels = np.linspace(-half, half, 13) if half > 0 else 13
    cs = ax.tricontourf(tri, ds, levels=levels, cmap="RdBu_r", vmin=-half, vmax=half)
    cs.set_gid("surface")
    ax.tricontour(tri, ds, levels=levels, colors="k", linewidths=0.25, alpha=0.4)
    bar = fig.colorbar(cs, ax=ax, shrink=0.95)
    ticks = np.linspace(-half, half, 5)
    bar.set_ticks(ticks, labels=[f"{t:.3g}" for t in ticks])
    bar.set_label(f"{label} ({dev_unit})")
    return cs


def _across_gaps(tx: np.ndarray, x: np.ndarray, y: np.ndarray, period: float) -> np.ndarray:
    """Triangles (vertex x in rows of `tx`) that bridge an unmeasured band of angles.

    A band counts as unmeasured when no point lies in it over more than six times the
    points' mean spacing on the developed surface (a half-bore's open side); colour
    interpolated across it would show deviations nobody measured.
    """
    u = np.unique(np.mod(x, period))
    gaps = np.diff(np.append(u, u[0] + period))
    spacing = np.sqrt(period * max(float(np.ptp(y)), 1e-300) / x.shape[0])
    big = np.flatnonzero(gaps > max(6.0 * spacing, period / 36.0))
    lo, hi = tx.min(axis=1), tx.max(axis=1)
    out = np.zeros(tx.shape[0], dtype=bool)
    for k in big:
        for shift in (-2.0 * period, -period, 0.0, period, 2.0 * period):
            out |= (lo <= u[k] + shift) & (hi >= u[k] + gaps[k] + shift)
    return out


def _finish(fig, ax, what, fit, ls, factor, dev_unit, unit, title, path):
    """Title (both form values and the radius), legend, save."""
    ax.set_title(title or (f"{what}: {_SHORT[fit.method]} {fit.form_error * factor:.4g} "
                           f"{dev_unit}, LS {ls.form_error * factor:.4g} {dev_unit}; "
                           f"radius {fit.radius:.6g} {unit}"), fontsize=11, pad=10)
    fig.legend(loc="outside lower center", ncols=3, fontsize=8, frameon=False)
    save_figure(fig, path)
    return fig


def _contacts(ax, fit, x, y):
    for role, marker in (("outer", "^"), ("inner", "v")):
        idx = [c.index for c in fit.contacts if c.role == role]
        if idx:
            ax.plot(x[idx], y[idx], marker, mfc="w", mec="k", ms=8, ls="none",
                    clip_on=False, label=f"contact, {role} surface", gid=f"contacts-{role}")


def plot_cylindricity(points: Any, *, method: str = "minimum_zone", fit: Any = None,
                      unit: str = "mm", title: str | None = None,
                      path: str | os.PathLike[str] | None = None) -> Any:
    """The developed (unrolled) cylinder: radial deviation over angle and height.

    The surface is cut along a generator and laid flat: the horizontal axis is the
    angle around the fitted axis, the vertical axis the position along it, and the
    colour each point's radial deviation from the reference radius (for the minimum
    zone, the mid-radius), on a scale that spans the zone from the inner to the outer
    cylinder. Contact points are marked.

    Parameters
    ----------
    points : array_like, shape (n, 3)
        The measured points.
    method : str
        The association criterion whose axis the map is drawn about (default the
        minimum zone); ignored when `fit` is given.
    fit : CylinderFit, optional
        A fit already made to `points`.
    unit : str
        The unit of the coordinates; millimetre data have deviations in micrometres.
    title : str, optional
        The plot title (default: the criterion's cylindricity and least squares').
    path : str or path-like, optional
        Write the figure there (``.png`` or ``.svg``).

    Returns
    -------
    matplotlib.figure.Figure
    """
    pts, fit, ls, factor, dev_unit = _prepare("cylinder", points, fit, method, unit,
                                              min_points=6)
    rot, zero = _frame(fit.axis)
    loc = (pts - fit.point) @ rot.T
    ang = np.degrees(np.arctan2(loc[:, 1], loc[:, 0])) % 360.0
    z = loc[:, 2]
    mid = 0.5 * (fit.inner_radius + fit.outer_radius)
    dev = (fit.deviations + fit.radius - mid) * factor
    half = 0.5 * fit.form_error * factor

    fig = new_figure(8.0, 5.0)
    ax = fig.add_subplot()
    _map(fig, ax, ang, z, dev, half, periodic=360.0, dev_unit=dev_unit,
         label="radial deviation from the mid-radius", x_scale=np.radians(fit.radius))
    ax.plot(ang, z, ".", color="k", ms=2.5, ls="none", label=f"points ({fit.n_points})",
            gid="data")
    _contacts(ax, fit, ang, z)
    ax.set_xlim(0.0, 360.0)
    pad = 0.03 * max(float(np.ptp(z)), 1e-300)  # room for the markers on the end rows
    ax.set_ylim(float(z.min()) - pad, float(z.max()) + pad)
    ax.set_xticks(np.arange(0, 361, 45))
    ax.set_xlabel(f"angle around the axis, from {zero} (degrees)")
    ax.set_ylabel(f"position along the axis ({unit})")
    return _finish(fig, ax, "Cylindricity", fit, ls, factor, dev_unit, unit, title, path)


def plot_sphericity(points: Any, *, method: str = "minimum_zone", fit: Any = None,
                    unit: str = "mm", title: str | None = None,
                    path: str | os.PathLike[str] | None = None) -> Any:
    """The sphere's deviation map over latitude and longitude.

    Each point's radial deviation from the reference radius (for the minimum zone, the
    mid-radius) over its longitude and latitude about the fitted centre, on a colour
    scale that spans the zone. Points around the whole sphere are mapped in the input's
    axes (latitude from the x-y plane); a cap is mapped with its centre at latitude 0,
    longitude 0, so that it fills the middle of the map. Contact points are marked.

    Parameters
    ----------
    points : array_like, shape (n, 3)
        The measured points.
    method : str
        The criterion whose centre the map is drawn about (default the minimum zone);
        ignored when `fit` is given.
    fit : SphereFit, optional
        A fit already made to `points`.
    unit, title, path
        As for :func:`plot_cylindricity`.

    Returns
    -------
    matplotlib.figure.Figure
    """
    pts, fit, ls, factor, dev_unit = _prepare("sphere", points, fit, method, unit,
                                              min_points=5)
    d = pts - fit.center
    u = d / np.linalg.norm(d, axis=1)[:, None]
    mean = u.mean(axis=0)
    if float(np.linalg.norm(mean)) > 0.5:
        # A cap: its mean direction becomes latitude 0, longitude 0.
        e1 = mean / np.linalg.norm(mean)
        rot, _ = _frame(e1)
        rot = np.vstack([rot[2], rot[0], rot[1]])
        where = "cap centred at latitude 0, longitude 0"
    else:
        rot = np.eye(3)
        where = "input axes"
    v = u @ rot.T
    lon = np.degrees(np.arctan2(v[:, 1], v[:, 0]))
    lat = np.degrees(np.arcsin(np.clip(v[:, 2], -1.0, 1.0)))
    mid = 0.5 * (fit.inner_radius + fit.outer_radius)
    dev = (fit.deviations + fit.radius - mid) * factor
    half = 0.5 * fit.form_error * factor
    whole = where == "input axes"

    fig = new_figure(8.0, 4.8 if whole else 6.0)
    ax = fig.add_subplot()
    _map(fig, ax, lon, lat, dev, half, periodic=360.0 if whole else None,
         dev_unit=dev_unit, label="radial deviation from the mid-radius")
    ax.plot(lon, lat, ".", color="k", ms=2.5, ls="none", label=f"points ({fit.n_points})",
            gid="data")
    _contacts(ax, fit, lon, lat)
    if whole:
        ax.set_xlim(-180.0, 180.0)
        ax.set_ylim(-90.0, 90.0)
        ax.set_xticks(np.arange(-180, 181, 45))
        ax.set_yticks(np.arange(-90, 91, 30))
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel(f"longitude (degrees; {where})")
    ax.set_ylabel("latitude (degrees)")
    return _finish(fig, ax, "Sphericity", fit, ls, factor, dev_unit, unit, title, path)

