"""The polar roundness chart: magnified radial deviations with the reference circles.

Artists that carry data have a ``gid`` (``"data"``, ``"minimum_zone-0"``, ...) so that
tests and users can read back exactly what was drawn.
"""

from __future__ import annotations

import math
import os
import textwrap
from typing import Any

import numpy as np

from .._validation import as_points, check_positive
from ..errors import GmpcError
from ._figure import COLORS, deviation_scale, new_figure, plane_frame, save_figure

__all__ = ["plot_roundness"]

_ABBR = {"least_squares": "LS", "minimum_zone": "MZ", "maximum_inscribed": "MIC",
         "minimum_circumscribed": "MCC"}
_NAMES = {"least_squares": "least squares (LS)", "minimum_zone": "minimum zone (MZ)",
          "maximum_inscribed": "maximum inscribed (MIC)",
          "minimum_circumscribed": "minimum circumscribed (MCC)"}
_STYLES = {"least_squares": "-", "minimum_zone": "--", "maximum_inscribed": "-.",
           "minimum_circumscribed": ":"}
# Arcs narrower than this are drawn as a sector of the chart, not the whole circle.
_SECTOR_BELOW = math.radians(300.0)


def _fmt(values: list[float]) -> list[str]:
    """Four significant digits of the largest value, and as many decimals for all."""
    big = max((abs(v) for v in values if math.isfinite(v)), default=0.0)
    decimals = max(0, 3 - math.floor(math.log10(big))) if big > 0 else 0
    return [f"{v + 0.0:.{decimals}f}" for v in values]


def _circle_radii(center: np.ndarray, radius: float, theta: np.ndarray) -> np.ndarray:
    """Distance from the origin to a circle (centre `center`) along each angle."""
    dirs = np.column_stack([np.cos(theta), np.sin(theta)])
    proj = dirs @ center
    return proj + np.sqrt(np.maximum(radius**2 - center @ center + proj**2, 0.0))


def _arc(theta: np.ndarray) -> tuple[float, float]:
    """(start, span) of the smallest arc holding every angle, in radians."""
    t = np.sort(theta % (2 * math.pi))
    gaps = np.diff(np.append(t, t[0] + 2 * math.pi))
    k = int(np.argmax(gaps))
    start = float(t[(k + 1) % t.size])
    return start, 2 * math.pi - float(gaps[k])


def _fits(pts: np.ndarray) -> tuple[dict[str, Any], list[str]]:
    """The reference circles that exist for these points, and why the others are missing.

    Least squares always exists. MIC and MCC are roundness references only for points
    around more than half the circle (on a shorter arc the MCC is the circle on the
    chord); MZ needs no more than the points give. A reference that cannot be computed
    is left out and said why, rather than failing the whole chart.
    """
    from ..geometry import fit_circle

    ls = fit_circle(pts)
    fits, notes = {"least_squares": ls}, []
    arc = math.degrees(ls.arc_coverage)
    for m in ("minimum_zone", "maximum_inscribed", "minimum_circumscribed"):
        if m != "minimum_zone" and ls.arc_coverage < math.pi:
            notes.append(f"{_ABBR[m]} not drawn: it needs points around more than half "
                         f"the circle, and they cover {arc:.0f}\u00b0.")
            continue
        try:
            fits[m] = fit_circle(pts, method=m)
        except GmpcError as exc:
            notes.append(f"{_ABBR[m]} not drawn: {exc}")
    return fits, notes


def plot_roundness(points: Any, *, unit: str = "mm", tolerance: float | None = None,
                   title: str | None = None,
                   path: str | os.PathLike[str] | None = None) -> Any:
    """Polar roundness chart: magnified radial deviations with the LS, MZ, MIC and MCC.

    The radial scale shows the deviation from the least-squares radius, magnified;
    each reference circle is drawn exactly along the rays from the least-squares
    centre (a circle whose centre is off by e appears as a limacon, as on a roundness
    instrument's chart). A point lies inside a circle exactly when it is drawn inside
    its curve. The radial scale is a ruler below the chart, along its 0-degree ray, so
    that no label covers the data. Points on a partial arc are drawn on a sector of
    the chart, with the references that exist for them: MIC and MCC need points
    around more than half the circle, and a reference that cannot be computed is
    named in a note instead.

    Parameters
    ----------
    points : array_like, shape (n, 2) or (n, 3)
        Points around the circle (3-D points are taken in their least-squares plane).
    unit : str
        The unit of the coordinates; millimetre data have their deviations in
        micrometres.
    tolerance : float, optional
        A roundness tolerance t (same unit as the points): drawn as its zone, two
        circles t apart about the minimum-zone centre and mid radius.
    title : str, optional
        The plot title (default: the roundness by each criterion).
    path : str or path-like, optional
        Write the figure there (``.png`` or ``.svg``).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.ticker import FuncFormatter, MaxNLocator

    pts = as_points(points, min_points=4, feature="roundness plot")
    if tolerance is not None:
        tolerance = check_positive(tolerance, name="tolerance")
    fits, notes = _fits(pts)
    ls = fits["least_squares"]
    frame = None if ls.normal is None else plane_frame(ls.normal)

    def to2(p):
        """In-plane coordinates about the LS centre (3-D points use the LS plane)."""
        q = np.atleast_2d(np.asarray(p) - ls.center)
        return q if frame is None else np.column_stack([q @ frame[0], q @ frame[1]])

    xy = to2(pts)
    start, span_angle = _arc(np.arctan2(xy[:, 1], xy[:, 0]))
    sector = span_angle < _SECTOR_BELOW
    margin = max(0.05 * span_angle, math.radians(3.0)) if sector else 0.0
    # a sector starts within -180 to 180 degrees, so that its labels read naturally
    t_lo = (start - margin + math.pi) % (2 * math.pi) - math.pi if sector else 0.0
    t_hi = t_lo + span_angle + 2 * margin if sector else 2 * math.pi
    # angles in [t_lo, t_lo + 2 pi): a sector's curves are sampled only where it is drawn
    theta = t_lo + (np.arctan2(xy[:, 1], xy[:, 0]) - t_lo) % (2 * math.pi)
    r = np.hypot(xy[:, 0], xy[:, 1])
    order = np.argsort(theta, kind="stable")
    grid = np.union1d(np.linspace(t_lo, t_hi, 721), theta)
    factor, dev_unit = deviation_scale(unit)

    curves: dict[str, list[tuple[str, np.ndarray, float]]] = {}
    for m, fit in fits.items():
        radii = [fit.radius] if m != "minimum_zone" else [fit.outer_radius, fit.inner_radius]
        curves[m] = [(_NAMES[m] if k == 0 else "", to2(fit.center)[0], rad)
                     for k, rad in enumerate(radii)]
    if tolerance is not None:
        mz = fits.get("minimum_zone")
        c = to2(mz.center if mz is not None else ls.center)[0]
        mid = 0.5 * (mz.outer_radius + mz.inner_radius) if mz is not None else ls.radius
        curves["tolerance"] = [(f"tolerance zone t = {tolerance:g} {unit}", c,
                                mid + 0.5 * tolerance), ("", c, mid - 0.5 * tolerance)]
    devs = {"data": (r - ls.radius) * factor}
    for m, entries in curves.items():
        for k, (_, c, radius) in enumerate(entries):
            devs[f"{m}-{k}"] = (_circle_radii(c, radius, grid) - ls.radius) * factor
    lo = min(float(d.min()) for d in devs.values())
    hi = max(float(d.max()) for d in devs.values())
    span = max(hi - lo, 1e-12 * max(ls.radius * factor, 1.0))
    hole = 0.6 * span  # the chart's inner circle: the lowest deviation sits here

    def radial(d):
        return np.asarray(d) - lo + hole

    # A fixed layout: constrained layout does not settle around polar tick labels.
    fig = new_figure(8.0, 6.6, layout=None)
    ax = fig.add_axes((0.05, 0.2, 0.58, 0.68), projection="polar")
    if sector:
        ax.set_thetamin(math.degrees(t_lo))
        ax.set_thetamax(math.degrees(t_hi))
        ax.xaxis.set_major_formatter(FuncFormatter(
            lambda x, _: f"{round(math.degrees(x)) % 360:g}\u00b0"))
    if "tolerance" in curves:
        ax.fill_between(grid, radial(devs["tolerance-1"]), radial(devs["tolerance-0"]),
                        color=COLORS["tolerance"], alpha=0.15, lw=0,
                        gid="tolerance-zone")
        for k, (label, _, _) in enumerate(curves["tolerance"]):
            ax.plot(grid, radial(devs[f"tolerance-{k}"]), "-", color=COLORS["tolerance"],
                    lw=0.9, label=label or None, gid=f"tolerance-{k}")
    for m, entries in curves.items():
        if m == "tolerance":
            continue
        for k, (label, _, _) in enumerate(entries):
            ax.plot(grid, radial(devs[f"{m}-{k}"]), _STYLES[m], color=COLORS[m], lw=1.3,
                    label=label or None, gid=f"{m}-{k}")
    closed = order if sector else np.append(order, order[0])
    # A trace joins a few points; with many noisy ones it turns into a hairball.
    trace = "-" if ls.n_points <= 120 else "none"
    ax.plot(theta[closed], radial(devs["data"][closed]), ls=trace, color=COLORS["data"],
            lw=0.8, marker="o", ms=2.5 if trace == "-" else 1.8,
            label=f"profile ({ls.n_points} points)", gid="data")
    mz = fits.get("minimum_zone")
    idx = [c.index for c in mz.contacts] if mz is not None else []
    if idx:
        ax.plot(theta[idx], radial(devs["data"][idx]), "o", mfc="none",
                mec=COLORS["minimum_zone"], ms=9, mew=1.5, ls="none",
                label="MZ contact points", gid="contacts")
    ticks = [t for t in MaxNLocator(nbins=4).tick_values(lo, hi) if lo <= t <= hi]
    ax.set_rticks([float(radial(t)) for t in ticks])
    ax.set_yticklabels([])  # the ruler below carries the radial scale, off the data
    ax.set_rlim(0.0, float(radial(hi)) + 0.05 * span)
    ax.grid(True, lw=0.4, alpha=0.6)
    _ruler(fig, ax, ticks, radial, sector=sector,
           label=f"deviation from the LS radius R = {ls.radius:.6g} {unit} ({dev_unit})")

    shown = [m for m in ("minimum_zone", "least_squares", "maximum_inscribed",
                         "minimum_circumscribed") if m in fits]
    values = ", ".join(f"{_ABBR[m]} {text}" for m, text in zip(
        shown, _fmt([fits[m].form_error * factor for m in shown]), strict=True))
    arc = "" if not sector else f" ({math.degrees(ls.arc_coverage):.0f}\u00b0 arc)"
    fig.suptitle(title or f"Roundness{arc}: {values} {dev_unit}", fontsize=11, y=0.975)
    caption = ["angle about the LS centre (degrees)"] + notes
    fig.text(0.02, 0.015, "\n".join(textwrap.fill(c, 120) for c in caption), fontsize=8,
             ha="left", va="bottom", gid="caption")
    fig.legend(loc="center right", fontsize=8, frameon=False, bbox_to_anchor=(0.99, 0.55))
    save_figure(fig, path)
    return fig


def _ruler(fig: Any, ax: Any, ticks: list[float], radial: Any, *, sector: bool,
           label: str) -> None:
    """The radial scale as a ruler along the chart's 0-degree ray, below the chart.

    A circle of radius r is tangent to the vertical x = r, so each tick sits straight
    below the point where its ring crosses the 0-degree ray. A sector without that ray
    keeps the scale on its own edge instead.
    """
    if sector:
        ax.set_yticklabels([f"{t:g}" for t in ticks])
        ax.tick_params(axis="y", labelsize=8)
        ax.text(0.5, -0.08, label, transform=ax.transAxes, ha="center", va="top",
                fontsize=9, gid="radial-label")
        return
    fig.canvas.draw()  # the polar disc's place is known once drawn
    box = ax.get_window_extent()
    inv = fig.transFigure.inverted()
    radius = 0.5 * min(box.width, box.height)
    (cx, cy), (ex, _) = inv.transform([(box.x0 + 0.5 * box.width,
                                        box.y0 + 0.5 * box.height),
                                       (box.x0 + 0.5 * box.width + radius, 0)])
    bottom = inv.transform([(0, box.y0 + 0.5 * box.height - radius)])[0][1]
    rax = fig.add_axes((cx, bottom - 0.06, ex - cx, 1e-3))
    rax.set_xlim(0.0, ax.get_rmax())
    rax.set_xticks([float(radial(t)) for t in ticks], labels=[f"{t:g}" for t in ticks])
    rax.tick_params(axis="x", labelsize=8)
    rax.set_yticks([])
    for side in ("left", "right", "top"):
        rax.spines[side].set_visible(False)
    rax.set_xlabel(label, fontsize=9)
    rax.set_gid("radial-scale")
