"""Every plot is drawn, written as PNG and SVG, read back, and checked.

Checks: the zone lines bound the plotted data (read back from the figure's artists,
compared with gmpc's fits computed independently here), the axes carry labels with
units, and no text is clipped by the figure edge or overlaps another text.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from lxml import etree
from matplotlib.image import imread

import gmpc
from gmpc import reports
from gmpc.errors import InvalidInputError
from gmpc.io import read_table

from .._support import DATASETS
from ._figcheck import artist, has_unit, layout_problems, visible_texts


def straightness_points():
    # A wavy, tilted 400 mm profile with 23 points 18 mm apart (seed 001's set-up),
    # deviations of some tens of um.
    rng = np.random.default_rng(3)
    x = np.linspace(0.0, 396.0, 23)
    y = 0.03 * np.sin(x / 60.0) + 4e-5 * x + 0.004 * rng.standard_normal(23)
    return np.column_stack([x, y])


def roundness_points():
    rng = np.random.default_rng(5)
    t = np.linspace(0, 2 * np.pi, 90, endpoint=False)
    r = 25 + 0.004 * np.cos(3 * t) + 0.002 * np.cos(5 * t + 1) + 8e-4 * rng.standard_normal(90)
    return np.column_stack([3 + r * np.cos(t), 4 + r * np.sin(t)])


def flatness_points():
    # seed 001's 500 x 300 mm granite plate, a few um of form
    rng = np.random.default_rng(7)
    x, y = np.meshgrid(np.linspace(0, 500, 11), np.linspace(0, 300, 7))
    z = 0.004 * np.sin(x / 160) * np.cos(y / 120) + 0.001 * rng.standard_normal(x.shape)
    return np.column_stack([x.ravel(), y.ravel(), z.ravel()])


def read_back(fig, tmp_path, name):
    """Write PNG and SVG, open both, and return the PNG pixels."""
    png, svg = tmp_path / f"{name}.png", tmp_path / f"{name}.svg"
    fig.savefig(png, dpi=100)
    fig.savefig(svg)
    pixels = imread(png)
    w, h = fig.get_size_inches() * 100
    assert pixels.shape[:2] == (round(h), round(w))
    assert pixels[..., :3].std() > 0.05  # not a blank canvas
    root = etree.parse(str(svg)).getroot()
    assert root.tag == "{http://www.w3.org/2000/svg}svg"
    return pixels


def check_labels(ax):
    for label in (ax.get_xlabel(), ax.get_ylabel()):
        assert has_unit(label), label


def test_straightness_zone_bounds_the_profile(tmp_path):
    pts = straightness_points()
    fig = reports.plot_straightness(pts, path=tmp_path / "s.png")
    read_back(fig, tmp_path, "straightness")
    assert (tmp_path / "s.png").stat().st_size > 10_000
    ax = fig.axes[0]
    check_labels(ax)
    assert layout_problems(fig) == []
    u, v = artist(fig, "data").get_data()
    mz = gmpc.fit_line(pts, method="minimum_zone")
    ls = gmpc.fit_line(pts)
    um = 1000.0
    np.testing.assert_allclose(v, ls.deviations * um, rtol=0, atol=1e-9)
    tol = 1e-9 * mz.form_error * um
    lines = {}
    for side in ("upper", "lower"):
        xs, ys = artist(fig, f"mz-{side}").get_data()
        lines[side] = np.interp(u, xs, ys)
    assert np.all(v <= lines["upper"] + tol) and np.all(v >= lines["lower"] - tol)
    # the zone touches its contact points, and its width is the fit's zone width
    cu, cv = artist(fig, "contacts").get_data()
    gap = np.minimum(np.abs(cv - np.interp(cu, u, lines["upper"])),
                     np.abs(cv - np.interp(cu, u, lines["lower"])))
    assert np.all(gap <= tol)
    cos = abs(float(mz.direction @ ls.direction))
    np.testing.assert_allclose(lines["upper"] - lines["lower"], mz.form_error * um / cos,
                               rtol=1e-9)
    # the least-squares envelope holds the data and is at least as wide (MZ <= LS)
    top = artist(fig, "ls-upper").get_data()[1][0]
    bottom = artist(fig, "ls-lower").get_data()[1][0]
    assert bottom <= v.min() and v.max() <= top
    assert top - bottom >= mz.form_error * um * (1 - 1e-12)


def test_roundness_circles_bound_the_profile(tmp_path):
    pts = roundness_points()
    fig = reports.plot_roundness(pts)
    read_back(fig, tmp_path, "roundness")
    assert layout_problems(fig) == []
    theta, r = artist(fig, "data").get_data()

    def curve(gid):
        t, rr = artist(fig, gid).get_data()
        # the curves are sampled at every data angle, so this look-up is exact
        return np.interp(theta, t, rr)

    tol = 1e-9
    assert np.all(r <= curve("minimum_zone-0") + tol)
    assert np.all(r >= curve("minimum_zone-1") - tol)
    assert np.all(r <= curve("minimum_circumscribed-0") + tol)
    assert np.all(r >= curve("maximum_inscribed-0") - tol)
    # the contact points lie on the MZ circles
    ct, cr = artist(fig, "contacts").get_data()
    on = np.minimum(np.abs(cr - np.interp(ct, *artist(fig, "minimum_zone-0").get_data())),
                    np.abs(cr - np.interp(ct, *artist(fig, "minimum_zone-1").get_data())))
    assert np.all(on <= 1e-6)
    # the angle is in degrees; the radial scale is a ruler in um below the chart, so
    # that no label covers the data
    caption = " ".join(t.get_text() for t in fig.texts)
    assert "(degrees)" in caption
    assert all(t.get_text().endswith("\u00b0") for t in fig.axes[0].get_xticklabels())
    check_ruler(fig, unit="\u00b5m")
    assert texts_over_data(fig) == []


def check_ruler(fig, *, unit):
    """The ruler's ticks lie straight below their rings' crossings of the 0-degree ray."""
    polar = fig.axes[0]
    ruler = next(a for a in fig.axes if a.get_gid() == "radial-scale")
    assert ruler.get_xlabel().endswith(f"({unit})") and has_unit(ruler.get_xlabel())
    assert [t.get_text() for t in polar.get_yticklabels()] == [""] * len(polar.get_yticks())
    rings = np.asarray(polar.get_yticks(), dtype=float)
    np.testing.assert_allclose(ruler.get_xticks(), rings, rtol=1e-12)
    x_ruler = ruler.transData.transform(np.column_stack([rings, 0 * rings]))[:, 0]
    x_ring = polar.transData.transform(np.column_stack([0 * rings, rings]))[:, 0]
    np.testing.assert_allclose(x_ruler, x_ring, atol=0.5)  # pixels


def texts_over_data(fig):
    """Texts whose boxes cover a plotted data point."""
    renderer = fig.canvas.get_renderer()
    xy = artist(fig, "data")
    pixels = xy.get_transform().transform(np.column_stack(xy.get_data()))
    over = []
    for t, bb in visible_texts(fig):
        inside = ((pixels[:, 0] > bb.x0) & (pixels[:, 0] < bb.x1) & (pixels[:, 1] > bb.y0)
                  & (pixels[:, 1] < bb.y1))
        if inside.any():
            over.append(t.get_text())
    del renderer
    return over


def arc_points(degrees=60.0, n=30):
    rng = np.random.default_rng(3)
    t = np.radians(np.linspace(0.0, degrees, n))
    r = 20 + 0.002 * rng.standard_normal(n)
    return np.column_stack([5 + r * np.cos(t), -3 + r * np.sin(t)])


def test_roundness_of_a_partial_arc_draws_what_exists(tmp_path):
    pts = arc_points()
    fig = reports.plot_roundness(pts, path=tmp_path / "arc.png")
    assert layout_problems(fig) == []
    gids = {a.get_gid() for a in fig.findobj() if a.get_gid()}
    assert {"least_squares-0", "minimum_zone-0", "minimum_zone-1", "data"} <= gids
    assert not any(g.startswith(("maximum_inscribed", "minimum_circumscribed")) for g in gids)
    caption = artist(fig, "caption").get_text()
    assert "MIC not drawn" in caption and "MCC not drawn" in caption and "60\u00b0" in caption
    theta, r = artist(fig, "data").get_data()
    t, outer = artist(fig, "minimum_zone-0").get_data()
    _, inner = artist(fig, "minimum_zone-1").get_data()
    assert np.all(r <= np.interp(theta, t, outer) + 1e-9)
    assert np.all(r >= np.interp(theta, t, inner) - 1e-9)
    # a sector of the chart holds the arc, with a margin
    polar = fig.axes[0]
    lo, hi = np.radians(polar.get_thetamin()), np.radians(polar.get_thetamax())
    assert lo < theta.min() and theta.max() < hi and hi - lo < np.radians(80)
    assert "60\u00b0 arc" in fig.texts[0].get_text() or "60\u00b0 arc" in fig._suptitle.get_text()
    assert texts_over_data(fig) == []


def test_fit_plot_of_a_partial_arc_succeeds(tmp_path):
    from click.testing import CliRunner

    from gmpc.cli import cli

    data = tmp_path / "arc.csv"
    np.savetxt(data, arc_points(), delimiter=",", header="x,y", comments="")
    r = CliRunner().invoke(cli, ["fit", "circle", str(data), "-m", "minimum-zone", "--plot",
                                 str(tmp_path / "arc.png")])
    assert r.exit_code == 0, r.output
    assert imread(tmp_path / "arc.png").shape[0] > 100


def test_roundness_tolerance_zone():
    pts = roundness_points()
    mz = gmpc.fit_circle(pts, method="minimum_zone")
    for t, holds in ((1.2 * mz.form_error, True), (0.5 * mz.form_error, False)):
        fig = reports.plot_roundness(pts, tolerance=t)
        assert layout_problems(fig) == []
        theta, r = artist(fig, "data").get_data()
        grid, outer = artist(fig, "tolerance-0").get_data()
        _, inner = artist(fig, "tolerance-1").get_data()
        inside = (r <= np.interp(theta, grid, outer) + 1e-9) & \
            (r >= np.interp(theta, grid, inner) - 1e-9)
        # a zone t wide about the MZ centre holds the profile exactly when MZ <= t
        assert bool(inside.all()) is holds
        # the zone is t wide: concentric circles about the MZ centre, 25 mm radius, seen
        # from the LS centre a few um away, are t apart to (offset / radius) ** 2
        np.testing.assert_allclose(outer - inner, 1000 * t, rtol=1e-6)
        labels = [h.get_label() for h in fig.legends[0].legend_handles]
        assert f"tolerance zone t = {t:g} mm" in labels
    with pytest.raises(InvalidInputError, match="tolerance"):
        reports.plot_roundness(pts, tolerance=-1.0)


def test_inch_data_never_say_in_in():
    pts = roundness_points() / 25.4
    fig = reports.plot_roundness(pts, unit="in", tolerance=0.0004)
    assert layout_problems(fig) == []
    check_ruler(fig, unit="\u00b5in")
    texts = [t.get_text() for t, _ in visible_texts(fig)]
    texts += [h.get_label() for h in fig.legends[0].legend_handles]
    assert not any(re.search(r"\bin in\b", t) for t in texts), texts


def test_roundness_of_3d_points_uses_their_plane(tmp_path):
    path = DATASETS / "nist" / "nist_l2_circle2d_cir2d06.csv"
    from gmpc.io import read_points

    pts = read_points(path)
    fig = reports.plot_roundness(pts, path=tmp_path / "c.svg")
    assert layout_problems(fig) == []
    theta, r = artist(fig, "data").get_data()
    t, outer = artist(fig, "minimum_zone-0").get_data()
    assert np.all(r <= np.interp(theta, t, outer) + 1e-9)


def test_flatness_colours_span_the_zone(tmp_path):
    pts = flatness_points()
    fig = reports.plot_flatness(pts)
    read_back(fig, tmp_path, "flatness")
    assert layout_problems(fig) == []
    ax, bar = fig.axes[0], fig.axes[1]
    check_labels(ax)
    assert has_unit(bar.get_ylabel())
    mz = gmpc.fit_plane(pts, method="minimum_zone")
    half = 500.0 * mz.form_error  # um
    surface = artist(fig, "surface")
    np.testing.assert_allclose(surface.get_clim(), (-half, half), rtol=1e-12)
    heights = mz.deviations * 1000.0
    # a triangulated surface through the points, coloured by their own heights
    np.testing.assert_allclose(surface.get_array(), heights, rtol=0, atol=1e-12)
    check_bar_and_markers(fig)
    assert np.all(np.abs(heights) <= half * (1 + 1e-9))
    x, y = artist(fig, "data").get_data()
    # a level plate keeps x and y (to the plane's tilt, 1e-5 rad, times the heights)
    np.testing.assert_allclose(np.column_stack([x, y]), pts[:, :2], atol=1e-6)
    for role, sign in (("upper", 1), ("lower", -1)):
        cx, cy = artist(fig, f"contacts-{role}").get_data()
        idx = [int(np.argmin(np.hypot(x - a, y - b))) for a, b in zip(cx, cy, strict=True)]
        assert len(idx) >= 1
        assert np.allclose(heights[idx], sign * half, atol=1e-9 * half)


def check_bar_and_markers(fig):
    """The colour bar is as tall as the map, and every marker is drawn whole inside it."""
    fig.canvas.draw()
    ax, bar = fig.axes[0], fig.axes[1]
    box, bar_box = ax.get_window_extent(), bar.get_window_extent()
    assert abs(bar_box.y0 - box.y0) < 1.0 and abs(bar_box.y1 - box.y1) < 1.0
    for a in ax.get_lines():
        if a.get_gid() not in ("data", "contacts-upper", "contacts-lower"):
            continue
        half = 0.5 * a.get_markersize() * fig.dpi / 72 + a.get_markeredgewidth()
        px = a.get_transform().transform(np.column_stack(a.get_data()))
        assert np.all(px[:, 0] - half >= box.x0) and np.all(px[:, 0] + half <= box.x1)
        assert np.all(px[:, 1] - half >= box.y0) and np.all(px[:, 1] + half <= box.y1)


def test_flatness_of_sparse_points_is_a_triangulated_surface(tmp_path):
    rng = np.random.default_rng(40)
    uv = rng.uniform(0, 1, (40, 2)) * [200, 120]
    z = 0.003 * np.sin(uv[:, 0] / 50) + 0.002 * (uv[:, 1] / 120) ** 2 \
        + 0.0005 * rng.standard_normal(40)
    pts = np.column_stack([uv, z])
    fig = reports.plot_flatness(pts)
    read_back(fig, tmp_path, "sparse")
    assert layout_problems(fig) == []
    surface = artist(fig, "surface")
    assert type(surface).__name__ == "TriMesh"  # Gouraud-shaded triangles, not contours
    mz = gmpc.fit_plane(pts, method="minimum_zone")
    np.testing.assert_allclose(surface.get_array(), mz.deviations * 1000, atol=1e-12)
    check_bar_and_markers(fig)


def test_separation_band_and_reference(tmp_path):
    from gmpc.separation import AdmsysRig, ErrorModel, separate, simulate_admsys

    sim = simulate_admsys("artefact1", rig=AdmsysRig(reversed_runs=2), rng=1)
    res = separate(sim.readings, spacing=18_000, model=ErrorModel.complete().replace(v=1),
                   draws=50)
    fig = reports.plot_separation(res, reference=sim.profile, reference_label="true")
    read_back(fig, tmp_path, "separation")
    assert layout_problems(fig) == []
    check_labels(fig.axes[0])
    x, p = artist(fig, "data").get_data()
    np.testing.assert_allclose(x, res.positions / 1000.0)
    np.testing.assert_allclose(p, res.profile)
    band = artist(fig, "band").get_paths()[0].vertices
    low, high = res.band(2.0)
    assert band[:, 1].min() == pytest.approx(low.min()) and \
        band[:, 1].max() == pytest.approx(high.max())
    _, ref = artist(fig, "reference").get_data()
    m = np.arange(ref.size)
    assert abs(np.polyfit(m, ref, 1)).max() < 1e-9  # drawn about its LS line
    # the simulation's true profile lies inside the 2-sigma band almost everywhere
    inside = np.mean((ref >= low) & (ref <= high))
    assert inside >= 0.9


def test_repeated_measurements_thesis_figure_4_1(tmp_path):
    diag1 = read_table(DATASETS / "thesis" / "table_4_1_rectangle_results.csv").column("DIAG1")
    fig = reports.plot_repeated(diag1, name="DIAG1", unit="in")
    read_back(fig, tmp_path, "repeated")
    assert layout_problems(fig) == []
    ax = fig.axes[0]
    assert has_unit(ax.get_ylabel())  # x is a count: measurement number
    x, y = artist(fig, "data").get_data()
    np.testing.assert_array_equal(x, np.arange(1, 21))
    # thesis Table 4.1, printed: mean 6.104095, 95 % interval (6.10384, 6.10435)
    mean = artist(fig, "mean").get_data()[1][0]
    assert round(mean, 6) == 6.104095
    bx, band = artist(fig, "interval").get_data()
    assert (round(min(band), 5), round(max(band), 5)) == (6.10384, 6.10435)
    # the interval of the mean is a bar beside the values, not a band across them
    assert bx[0] == bx[1] > x.max()
    assert not [a for a in fig.findobj() if a.get_gid() == "band"]
    # the formula is under a short title, inside the figure
    assert "t(0.975, 19) = 2.0930" in artist(fig, "formula").get_text()
    assert len(ax.get_title()) < 60
    assert all(float(t) <= 20 for t in ax.get_xticks())  # no tick under the bar


def test_repeated_with_specification_and_control_limits(tmp_path):
    diag1 = read_table(DATASETS / "thesis" / "table_4_1_rectangle_results.csv").column("DIAG1")
    fig = reports.plot_repeated(diag1, name="DIAG1", unit="in", lower=6.102, upper=6.106,
                                lcl=6.1025, ucl=6.1057)
    read_back(fig, tmp_path, "limits")
    assert layout_problems(fig) == []
    x, y = artist(fig, "data").get_data()
    for gid, value in (("lower", 6.102), ("upper", 6.106), ("lcl", 6.1025), ("ucl", 6.1057)):
        lx, ly = artist(fig, gid).get_data()
        assert list(ly) == [value, value] and lx[0] < x.min() and lx[1] > x.max()
    ymin, ymax = fig.axes[0].get_ylim()
    assert ymin < 6.102 and ymax > 6.106
    labels = [h.get_label() for h in fig.legends[0].legend_handles]
    assert "lower specification limit 6.102 in" in labels
    assert "upper control limit 6.1057 in" in labels
    with pytest.raises(InvalidInputError, match=r"lower \(6.106\) must be below upper"):
        reports.plot_repeated(diag1, lower=6.106, upper=6.102)


def test_repeated_one_sided_bound_thesis_table_4_2(tmp_path):
    t = read_table(DATASETS / "thesis" / "table_4_2_cast_results.csv")
    fig = reports.plot_repeated(t.column("R"), x=t.column("N"), side="upper", name="R",
                                unit="in", x_label="number of points N")
    assert layout_problems(fig) == []
    bound = artist(fig, "interval").get_data()[1][1]
    # independent: mean + t(0.95, 17) s / sqrt(18) from the rows, by scipy directly
    from scipy import stats

    r = t.column("R")
    expected = r.mean() + stats.t.ppf(0.95, 17) * r.std(ddof=1) / math.sqrt(18)
    assert bound == pytest.approx(expected, rel=1e-14)
    # the thesis printed 1.5373768 with t rounded to 1.740: the same to 1e-6
    assert abs(bound - 1.5373768) < 1e-6


def test_detection_curves_and_plan(tmp_path):
    plan = gmpc.plan_points("circle", cone_angle=30, accept_rate=0.01, defect_rate=0.05)
    fig = reports.plot_detection("circle", plan=plan, cone_angle=30)
    read_back(fig, tmp_path, "detection")
    assert layout_problems(fig) == []
    ax = fig.axes[0]
    assert "N" in ax.get_xlabel() and "probability" in ax.get_ylabel()
    n, p = artist(fig, "layout-equal").get_data()
    # thesis §3.1.2: equal spacing finds a 30 degree defect for certain from N = 12
    assert p[list(n).index(12)] == 1.0 and p[list(n).index(11)] < 1.0
    _, pr = artist(fig, "layout-random").get_data()
    np.testing.assert_allclose(pr, 1 - (1 - 30 / 360) ** n, rtol=1e-12)
    pn, pp = artist(fig, "plan").get_data()
    assert (pn[0], pp[0]) == (plan.n_points, plan.detection_probability)


def test_plane_detection_curves_are_probabilities():
    fig = reports.plot_detection("plane", defect_area=100, face=(100, 60), n_max=20)
    assert layout_problems(fig) == []
    for name in ("grid", "hammersley", "random"):
        _, p = artist(fig, f"layout-{name}").get_data()
        p = p[np.isfinite(p)]
        assert np.all((p >= 0) & (p <= 1))


@pytest.mark.parametrize("bad,match", [
    ("plot.pdf", "must end in .png or .svg"),
    ("no_such_folder/plot.png", "does not exist"),
])
def test_bad_plot_paths(tmp_path, monkeypatch, bad, match):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(InvalidInputError, match=match):
        reports.plot_straightness(straightness_points(), path=bad)


def test_bad_plot_input():
    with pytest.raises(InvalidInputError, match=r"shape \(n, 2\)"):
        reports.plot_straightness(flatness_points())
    with pytest.raises(InvalidInputError, match="result must be a SeparationResult"):
        reports.plot_separation([1, 2, 3])
    with pytest.raises(InvalidInputError, match="x must hold 3 finite values"):
        reports.plot_repeated([1.0, 2.0, 3.0], x=[1, 2])
    with pytest.raises(InvalidInputError, match="feature"):
        reports.plot_detection("sphere", cone_angle=30)


def test_import_gmpc_does_not_load_matplotlib_or_lxml():
    import subprocess
    import sys

    code = ("import sys, gmpc, gmpc.reports; "
            "print('matplotlib' in sys.modules, 'lxml' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, env={"PYTHONPATH": str(DATASETS.parent)})
    assert out.stdout.split() == ["False", "False"]



def _decimals(text: str) -> list[int]:
    return [len(m.group(1)) for m in re.finditer(r"\d\.(\d+)", text)]


def test_titles_and_formulas_keep_equal_decimals():
    # issue 15, section 8: the values one line compares carry the same decimals.
    # Roundness about 500 uin in inches: MZ 489.0, not "MZ 489" beside "LS 497.1".
    fig = reports.plot_roundness(roundness_points() / 25.4, unit="in")
    title = fig._suptitle.get_text()
    values = re.findall(r"(?:MZ|LS|MIC|MCC) ([\d.]+)", title)
    assert len(values) == 4 and len({len(v.split(".")[1]) for v in values}) == 1, title
    # the two ends of the interval: (9.99915, 10.00611), never (9.999148, 10.00611)
    from gmpc.stats import mean_interval_from_summary

    formula = mean_interval_from_summary(10.00263, 0.009325488, 30).formula
    ends = formula.rsplit("= ", 1)[1]
    assert ends == "(9.99915, 10.00611)" and len(set(_decimals(ends))) == 1
