"""Form-error plots: straightness profile, polar roundness chart, flatness map.

Each function fits what it shows through :mod:`gmpc.geometry`, draws on a fresh Agg
figure, optionally saves it (PNG or SVG by suffix) and returns the figure. Artists
that carry data have a ``gid`` (``"data"``, ``"mz-upper"``, ...) so that tests and
users can read back exactly what was drawn.
"""

from __future__ import annotations

import math
import os
from typing import Any

import numpy as np

from .._validation import as_points
from ..errors import InvalidInputError
from ._figure import COLORS, deviation_scale, new_figure, save_figure

__all__ = ["plot_straightness", "plot_roundness", "plot_flatness"]


def _fmt(value: float) -> str:
    return f"{value:.4g}"


def _line_in_frame(point, direction, origin, axis, normal, u0, u_ends):
    """(u, v) of a line's points at the two ends u_ends of the (axis, normal) frame."""
    q = np.asarray(point) - origin
    du, dv = float(direction @ axis), float(direction @ normal)
    uq, vq = float(q @ axis) - u0, float(q @ normal)
    t = (np.asarray(u_ends) - uq) / du
    return np.asarray(u_ends, dtype=float), vq + t * dv


def plot_straightness(points: Any, *, unit: str = "mm", title: str | None = None,
                      path: str | os.PathLike[str] | None = None) -> Any:
    """Straightness profile with its least-squares and minimum-zone lines.

    The style of seed 001's Fig. 2: the profile drawn along the least-squares line,
    its deviations magnified on the vertical axis, with the least-squares line, the
    minimum-zone (Chebyshev) mid-line and the two parallel lines of the minimum zone,
    the least-squares envelope, and the contact points that define the zone.

    Parameters
    ----------
    points : array_like, shape (n, 2)
        The profile points in the plane of the line.
    unit : str
        The unit of the coordinates, for the axis labels; millimetre data have their
        deviations shown in micrometres.
    title : str, optional
        The plot title (default: the two straightness values).
    path : str or path-like, optional
        Write the figure there (``.png`` or ``.svg``).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from ..geometry import fit_line

    pts = as_points(points, dims=(2,), min_points=3, feature="straightness plot")
    ls = fit_line(pts)
    mz = fit_line(pts, method="minimum_zone")
    factor, dev_unit = deviation_scale(unit)
    # micrometre profiles (a separation's) are hundreds of mm long: positions in mm
    x_scale, x_unit = (1e-3, "mm") if unit in ("um", "\u00b5m") else (1.0, unit)
    axis, normal = ls.direction, ls.normal
    u_all = (pts - ls.point) @ axis
    u0 = float(u_all.min())
    u = u_all - u0
    v = ls.deviations
    ends = [0.0, float(u.max())]
    xe = [e * x_scale for e in ends]

    fig = new_figure(7.5, 5.0)
    ax = fig.add_subplot()
    ax.plot(u * x_scale, v * factor, "-o", color=COLORS["data"], ms=3.5, lw=0.8,
            label=f"profile ({ls.n_points} points)", gid="data")
    ax.plot(xe, [0.0, 0.0], color=COLORS["least_squares"], lw=1.6,
            label="least-squares line", gid="ls-line")
    for side, value in (("upper", v.max()), ("lower", v.min())):
        ax.plot(xe, [value * factor] * 2, ":", color=COLORS["least_squares"], lw=1.0,
                label="least-squares envelope" if side == "upper" else None,
                gid=f"ls-{side}")
    half = 0.5 * mz.form_error
    n_mz = mz.normal if float(mz.normal @ normal) >= 0 else -mz.normal
    _, mid = _line_in_frame(mz.point, mz.direction, ls.point, axis, normal, u0, ends)
    ax.plot(xe, mid * factor, "--", color=COLORS["minimum_zone"], lw=1.4,
            label="minimum-zone (Chebyshev) line", gid="mz-line")
    for sign, side in ((1.0, "upper"), (-1.0, "lower")):
        _, vv = _line_in_frame(mz.point + sign * half * n_mz, mz.direction, ls.point,
                               axis, normal, u0, ends)
        ax.plot(xe, vv * factor, "-", color=COLORS["minimum_zone"], lw=1.0,
                label="minimum zone" if side == "upper" else None, gid=f"mz-{side}")
    idx = [c.index for c in mz.contacts]
    if idx:
        ax.plot(u[idx] * x_scale, v[idx] * factor, "o", mfc="none", mec=COLORS["minimum_zone"],
                ms=9, mew=1.5, ls="none", label="contact points", gid="contacts")
    ax.set_xlabel(f"position along the line ({x_unit})")
    ax.set_ylabel(f"deviation from the least-squares line ({dev_unit})")
    ax.set_title(title or (f"Straightness: minimum zone {_fmt(mz.form_error * factor)} "
                           f"{dev_unit}, least squares {_fmt(ls.form_error * factor)} "
                           f"{dev_unit}"), fontsize=11)
    ax.grid(True, lw=0.4, alpha=0.5)
    ax.margins(x=0.02, y=0.12)
    fig.legend(loc="outside lower center", ncols=3, fontsize=8, frameon=False)
    save_figure(fig, path)
    return fig


def _plane_frame(normal: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """An in-plane basis (e1, e2) with e1 as close to x as the plane allows."""
    n = normal / np.linalg.norm(normal)
    ref = np.eye(3)[0] if abs(n[0]) < 0.9 else np.eye(3)[1]
    e1 = ref - (ref @ n) * n
    e1 /= np.linalg.norm(e1)
    return e1, np.cross(n, e1)


def _circle_radii(center: np.ndarray, radius: float, theta: np.ndarray) -> np.ndarray:
    """Distance from the origin to a circle (centre `center`) along each angle."""
    dirs = np.column_stack([np.cos(theta), np.sin(theta)])
    proj = dirs @ center
    return proj + np.sqrt(np.maximum(radius**2 - center @ center + proj**2, 0.0))


def plot_roundness(points: Any, *, unit: str = "mm", title: str | None = None,
                   path: str | os.PathLike[str] | None = None) -> Any:
    """Polar roundness chart: magnified radial deviations with the LS, MZ, MIC and MCC.

    The radial scale shows the deviation from the least-squares radius, magnified;
    each reference circle is drawn exactly along the rays from the least-squares
    centre (a circle whose centre is off by e appears as a limacon, as on a roundness
    instrument's chart). A point lies inside a circle exactly when it is drawn inside
    its curve.

    Parameters
    ----------
    points : array_like, shape (n, 2) or (n, 3)
        Points around the circle (3-D points are taken in their least-squares plane).
    unit : str
        The unit of the coordinates; millimetre data have their deviations in
        micrometres.
    title : str, optional
        The plot title (default: the roundness by each criterion).
    path : str or path-like, optional
        Write the figure there (``.png`` or ``.svg``).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.ticker import MaxNLocator

    from ..geometry import fit_circle

    pts = as_points(points, min_points=4, feature="roundness plot")
    fits = {m: fit_circle(pts, method=m) for m in
            ("least_squares", "minimum_zone", "maximum_inscribed", "minimum_circumscribed")}
    ls = fits["least_squares"]
    frame = None if ls.normal is None else _plane_frame(ls.normal)

    def to2(p):
        """In-plane coordinates about the LS centre (3-D points use the LS plane)."""
        q = np.atleast_2d(np.asarray(p) - ls.center)
        return q if frame is None else np.column_stack([q @ frame[0], q @ frame[1]])

    xy = to2(pts)
    theta = np.arctan2(xy[:, 1], xy[:, 0]) % (2 * math.pi)
    r = np.hypot(xy[:, 0], xy[:, 1])
    order = np.argsort(theta, kind="stable")
    grid = np.union1d(np.linspace(0.0, 2 * math.pi, 721), theta)
    factor, dev_unit = deviation_scale(unit)

    curves: dict[str, list[tuple[str, float]]] = {
        "least_squares": [("least squares (LS)", ls.radius)],
        "minimum_zone": [("minimum zone (MZ)", fits["minimum_zone"].outer_radius),
                         ("", fits["minimum_zone"].inner_radius)],
        "maximum_inscribed": [("maximum inscribed (MIC)",
                               fits["maximum_inscribed"].radius)],
        "minimum_circumscribed": [("minimum circumscribed (MCC)",
                                   fits["minimum_circumscribed"].radius)],
    }
    devs = {"data": (r - ls.radius) * factor}
    for m, entries in curves.items():
        c = to2(fits[m].center)[0]
        for k, (_, radius) in enumerate(entries):
            devs[f"{m}-{k}"] = (_circle_radii(c, radius, grid) - ls.radius) * factor
    lo = min(float(d.min()) for d in devs.values())
    hi = max(float(d.max()) for d in devs.values())
    span = max(hi - lo, 1e-12 * max(ls.radius * factor, 1.0))
    hole = 0.6 * span  # the chart's inner circle: the lowest deviation sits here

    def radial(d):
        return d - lo + hole

    # A fixed layout: constrained layout does not settle around polar tick labels.
    fig = new_figure(8.0, 6.2, layout=None)
    ax = fig.add_axes((0.07, 0.12, 0.56, 0.74), projection="polar")
    styles = {"least_squares": "-", "minimum_zone": "--", "maximum_inscribed": "-.",
              "minimum_circumscribed": ":"}
    for m, entries in curves.items():
        for k, (label, _) in enumerate(entries):
            ax.plot(grid, radial(devs[f"{m}-{k}"]), styles[m], color=COLORS[m], lw=1.3,
                    label=label or None, gid=f"{m}-{k}")
    closed = np.append(order, order[0])
    # A trace joins a few points; with many noisy ones it turns into a hairball.
    trace = "-" if ls.n_points <= 120 else "none"
    ax.plot(theta[closed], radial(devs["data"][closed]), ls=trace, color=COLORS["data"],
            lw=0.8, marker="o", ms=2.5 if trace == "-" else 1.8,
            label=f"profile ({ls.n_points} points)", gid="data")
    mz = fits["minimum_zone"]
    idx = [c.index for c in mz.contacts]
    if idx:
        ax.plot(theta[idx], radial(devs["data"][idx]), "o", mfc="none",
                mec=COLORS["minimum_zone"], ms=9, mew=1.5, ls="none",
                label="MZ contact points", gid="contacts")
    ticks = [t for t in MaxNLocator(nbins=4).tick_values(lo, hi) if lo <= t <= hi]
    ax.set_rticks([radial(t) for t in ticks], labels=[f"{t:g}" for t in ticks])
    ax.set_rlim(0.0, radial(hi) + 0.05 * span)
    ax.set_rlabel_position(100.0)
    ax.tick_params(axis="y", labelsize=8)
    for label in ax.get_yticklabels():  # readable over the curves
        label.set_bbox({"facecolor": "white", "edgecolor": "none", "alpha": 0.8, "pad": 1})
        label.set_zorder(5)
    ax.grid(True, lw=0.4, alpha=0.6)
    fig.suptitle(title or (
        f"Roundness: MZ {_fmt(mz.form_error * factor)}, LS {_fmt(ls.form_error * factor)}, "
        f"MIC {_fmt(fits['maximum_inscribed'].form_error * factor)}, MCC "
        f"{_fmt(fits['minimum_circumscribed'].form_error * factor)} {dev_unit}"),
        fontsize=11, y=0.975)
    fig.text(0.5, 0.025, f"radial scale: deviation from the LS radius {ls.radius:.6g} "
             f"{unit}, in {dev_unit}; angle about the LS centre, in degrees", fontsize=9,
             ha="center", va="bottom")
    fig.legend(loc="center right", fontsize=8, frameon=False, bbox_to_anchor=(0.99, 0.5))
    save_figure(fig, path)
    return fig


def plot_flatness(points: Any, *, unit: str = "mm", title: str | None = None,
                  path: str | os.PathLike[str] | None = None) -> Any:
    """Flatness map: the heights over the face, coloured across the minimum zone.

    In the spirit of seed 001's Fig. 4 (the graph of the measured surface), drawn as
    a filled contour map of each point's height above the minimum-zone mid-plane. The
    colour scale spans exactly the zone, from its lower to its upper plane, and the
    contact points that define the zone are marked.

    Parameters
    ----------
    points : array_like, shape (n, 3)
        The measured points (at least 4, not all on one line).
    unit : str
        The unit of the coordinates; millimetre data have their heights in
        micrometres.
    title : str, optional
        The plot title (default: both flatness values).
    path : str or path-like, optional
        Write the figure there (``.png`` or ``.svg``).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.tri import Triangulation

    from ..geometry import fit_plane

    pts = as_points(points, dims=(3,), min_points=4, feature="flatness plot")
    ls = fit_plane(pts)
    mz = fit_plane(pts, method="minimum_zone")
    factor, dev_unit = deviation_scale(unit)
    e1, e2 = _plane_frame(mz.normal)
    x, y = pts @ e1, pts @ e2
    h = mz.deviations * factor
    half = 0.5 * mz.form_error * factor
    try:
        tri = Triangulation(x, y)
    except (ValueError, RuntimeError) as exc:
        raise InvalidInputError(
            f"points: a flatness map needs points spread over the face, not on one line "
            f"({exc})."
        ) from None
    horizontal = abs(float(mz.normal[2])) > math.cos(math.radians(5.0))
    names = ("x", "y") if horizontal else ("u", "v")

    fig = new_figure(7.5, 5.4)
    ax = fig.add_subplot()
    levels = np.linspace(-half, half, 11) if half > 0 else 11
    cs = ax.tricontourf(tri, h, levels=levels, cmap="viridis", vmin=-half, vmax=half)
    cs.set_gid("surface")
    ax.tricontour(tri, h, levels=levels, colors="k", linewidths=0.3, alpha=0.5)
    ax.plot(x, y, ".", color="k", ms=3, ls="none", label=f"points ({mz.n_points})",
            clip_on=False, gid="data")
    for role, marker in (("upper", "^"), ("lower", "v")):
        idx = [c.index for c in mz.contacts if c.role == role]
        if idx:
            ax.plot(x[idx], y[idx], marker, mfc="w", mec="k", ms=8, ls="none",
                    clip_on=False, label=f"contact, {role} plane", gid=f"contacts-{role}")
    bar = fig.colorbar(cs, ax=ax, shrink=0.95)
    # Five ticks from the lower to the upper plane: the bar's ends are the zone.
    bar.set_ticks(np.linspace(-half, half, 5), labels=[f"{t:.3g}" for t in
                                                        np.linspace(-half, half, 5)])
    bar.set_label(f"height above the minimum-zone mid-plane ({dev_unit})")
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel(f"{names[0]} ({unit})")
    ax.set_ylabel(f"{names[1]} ({unit})")
    ax.set_title(title or (f"Flatness: minimum zone {_fmt(mz.form_error * factor)} "
                           f"{dev_unit}, least squares {_fmt(ls.form_error * factor)} "
                           f"{dev_unit}"), fontsize=11, pad=12)
    fig.legend(loc="outside lower center", ncols=3, fontsize=8, frameon=False)
    save_figure(fig, path)
    return fig
