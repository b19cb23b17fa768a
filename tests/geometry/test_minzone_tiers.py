"""Small minimum-zone fits on both tiers: numpy, and compiled kernels (`_minzone_kernels`).

The compiled tier runs the numpy algorithm step for step and hands every branch it
does not have back to numpy, so both must return the same zone, contacts and
certificate. Tolerance (stated in docs/form-evaluation.md): the zone widths agree to
ZONE_ULP ulp of the coordinate size (|centre| + R) times the condition number of the
contacts' system; the worst measured on the sets below is in the comment.
"""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

import gmpc
from gmpc.geometry import _tiers

EPS = float(np.finfo(np.float64).eps)
# Measured worst, in units of eps * size * condition, on 600 sets of each kind (the
# same generator and seeds): 0.20 noisy circles, 0.04 partial arcs, 0.04 clusters,
# 0.05 outliers, 0.08 random discs, 0.95 ellipses, 0.35 two-lobe profiles.
ZONE_ULP = 4.0
KINDS = ("noisy_circle", "partial_arc", "clusters", "outliers", "random_disc",
         "ellipse", "two_lobe")
SETS_PER_KIND = 250
# Kinds the kernel settles by itself nearly always (near-round data); on strongly
# non-round data its annulus test rarely suffices, and numpy's search decides.
NEAR_ROUND = ("noisy_circle", "two_lobe")


def small_set(kind: str, rng: np.random.Generator) -> np.ndarray:
    """A random set of 5 to 150 points of one kind of issue 12, section 1."""
    n = int(rng.integers(5, 151))
    th = rng.uniform(0, 2 * np.pi, n)
    if kind == "noisy_circle":
        r = 1 + rng.uniform(1e-5, 1e-2) * rng.normal(size=n)
    elif kind == "partial_arc":
        th = rng.uniform(0, rng.uniform(np.radians(30), 2 * np.pi), n)
        r = 1 + rng.uniform(1e-4, 0.5) * rng.normal(size=n)
    elif kind == "clusters":
        m = int(rng.integers(2, 6))
        th = rng.uniform(0, 2 * np.pi, m)[rng.integers(m, size=n)] + 0.2 * rng.normal(size=n)
        r = 1 + 0.1 * rng.normal(size=n)
    elif kind == "outliers":
        r = 1 + 1e-3 * rng.normal(size=n)
        j = rng.integers(n, size=int(rng.integers(1, 4)))
        r[j] *= rng.uniform(0.3, 2.0, j.size)
    elif kind == "random_disc":
        r = np.sqrt(rng.uniform(0, 1, n))
    elif kind == "ellipse":
        ratio = rng.uniform(1.001, 3.0)
        pts = np.column_stack([ratio * np.cos(th), np.sin(th)])
        return _place(pts, rng)
    else:
        r = 1 + 0.2 * np.cos(2 * th) + rng.uniform(0, 0.15) * np.cos(th) \
            + 1e-3 * rng.normal(size=n)
    return _place(np.column_stack([r * np.cos(th), r * np.sin(th)]), rng)


def _place(pts: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    size = 10 ** rng.uniform(0, 2)
    a = rng.uniform(0, 2 * np.pi)
    rot = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    return size * pts @ rot.T + rng.uniform(-500, 500, 2)


def on_tier(mode: str, call):
    """Run `call` with the minimum-zone fits forced to one tier ("never"/"always")."""
    saved = _tiers._mode
    _tiers._mode = mode
    try:
        return call()
    finally:
        _tiers._mode = saved


def _both(pts):
    def fit():
        try:
            return gmpc.fit_circle(pts, method="minimum_zone")
        except gmpc.GmpcError as exc:  # the same error on both tiers
            return type(exc).__name__
    return on_tier("never", fit), on_tier("always", fit)


def _compiled_answers(pts) -> bool:
    """Whether the compiled kernel settled the set itself (no hand-back to numpy)."""
    from gmpc.geometry import _minzone_circle_kernels, _minzone_kernels

    status, _, _, q, c0, tol = _minzone_circle_kernels.circle_frame(np.ascontiguousarray(pts))
    return status == 0 and _minzone_kernels.circle_zone(q, c0, tol)[0] == 0


@pytest.mark.parametrize("kind", KINDS)
def test_tiers_agree_on_random_small_sets(kind):
    rng = np.random.default_rng(KINDS.index(kind) + 7700)
    worst, settled = 0.0, 0
    for _ in range(SETS_PER_KIND):
        pts = small_set(kind, rng)
        a, b = _both(pts)
        if isinstance(a, str):
            assert a == b
            continue
        settled += _compiled_answers(pts)
        size = float(np.abs(a.center).max()) + a.outer_radius
        cond = max(a.condition_number, b.condition_number)
        err = abs(a.form_error - b.form_error) / (EPS * size * cond)
        worst = max(worst, err)
        assert err <= ZONE_ULP, (kind, err)
        assert a.certified == b.certified
        assert np.abs(a.center - b.center).max() <= ZONE_ULP * EPS * size * cond * 1e3
        if a.certified:
            # The same contacts, in the same order (by point index).
            assert [(c.index, c.role) for c in a.contacts] == \
                [(c.index, c.role) for c in b.contacts]
    print(f"{kind}: worst {worst:.2f} eps*size*cond, compiled settled {settled}")
    if kind in NEAR_ROUND:
        assert settled >= 0.9 * SETS_PER_KIND


def _fresh(script: str, mode: str | None = None) -> list[str]:
    env = {k: v for k, v in os.environ.items() if k != "GMPC_COMPILED"}
    if mode is not None:
        env["GMPC_COMPILED"] = mode
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                         env=env)
    assert out.returncode == 0, out.stderr[-2000:]
    return out.stdout.split()


_SETS = """
import numpy as np
rng = np.random.default_rng(0)
t = rng.uniform(0, 2 * np.pi, 100)
ring = np.column_stack([40 * np.cos(t) + 3, 40 * np.sin(t) - 2]) + 1e-3 * rng.normal(size=(100, 2))
x = np.linspace(0, 50, 100)
line = np.column_stack([x, 1e-3 * np.sin(x / 7) + 5e-4 * rng.normal(size=100)])
xy = rng.uniform(0, 100, (100, 2))
plate = np.column_stack([xy, 2e-3 * np.sin(xy[:, 1] / 9) + 5e-4 * rng.normal(size=100)])
"""


def test_small_minimum_zone_fits_and_a_cli_fit_do_not_load_the_compiler(tmp_path):
    csv = tmp_path / "ring.csv"
    rng = np.random.default_rng(1)
    t = rng.uniform(0, 2 * np.pi, 100)
    np.savetxt(csv, np.column_stack([10 * np.cos(t), 10 * np.sin(t)])
               + 1e-3 * rng.normal(size=(100, 2)), delimiter=",")
    script = ("import sys, gmpc\n" + _SETS +
              "for _ in range(3):\n"
              "    gmpc.fit_circle(ring, method='minimum_zone')\n"
              "    gmpc.fit_line(line, method='minimum_zone')\n"
              "    gmpc.fit_plane(plate, method='minimum_zone')\n"
              "from click.testing import CliRunner\n"
              "from gmpc.cli import cli\n"
              f"r = CliRunner().invoke(cli, ['fit', 'circle', {str(csv)!r}, '-m', "
              "'minimum-zone'])\n"
              "print(r.exit_code, 'numba' in sys.modules)\n")
    assert _fresh(script) == ["0", "False"]


_SWITCH = """
import sys, gmpc
from gmpc.geometry import _minzone_small, _tiers
# Budgets scaled down, the cold-cache ones too: a fresh clone (CI) has no cache yet.
_tiers.SWITCH_COST_FRESH = _tiers.SWITCH_COST_COLD = _minzone_small.COLD_CIRCLE = 0.05
""" + _SETS + """
first = gmpc.fit_circle(ring, method="minimum_zone")
while _tiers._spent < 0.05:
    assert "numba" not in sys.modules
    gmpc.fit_circle(ring, method="minimum_zone")
assert "numba" not in sys.modules
after = gmpc.fit_circle(ring, method="minimum_zone")
print("numba" in sys.modules, repr(first.form_error), repr(after.form_error),
      first.certified and after.certified, after.condition_number)
"""


def test_the_minimum_zone_switch_follows_the_rule_and_keeps_the_zone():
    loaded, w0, w1, certified, cond = _fresh(_SWITCH)
    assert loaded == "True" and certified == "True"
    # The same points before (numpy) and after (compiled) the switch; size |c| + R = 43.
    assert abs(float(w0) - float(w1)) <= ZONE_ULP * EPS * 43.0 * float(cond)
    assert _fresh(_SWITCH.replace('assert "numba" not in sys.modules\nafter',
                                  'after'), "never")[0] == "False"


FLAT_KINDS = ("straight", "bowed", "outliers", "plate", "tilted_plate", "plate_outliers")


def flat_set(kind: str, rng: np.random.Generator) -> np.ndarray:
    """A random line (2-D) or plate (3-D) profile of 4 to 150 points."""
    n = int(rng.integers(4, 151))
    noise = 10 ** rng.uniform(-5, -1)
    if kind in ("straight", "bowed", "outliers"):
        x = np.sort(rng.uniform(0, 50, n))
        z = noise * rng.normal(size=n)
        if kind == "bowed":
            z += rng.uniform(1e-3, 0.5) * (x / 25 - 1) ** 2
        if kind == "outliers":
            z[rng.integers(n, size=2)] += rng.choice([-1, 1], 2) * 20 * noise
        pts = np.column_stack([x, z])
        a = rng.uniform(-0.5, 0.5)
        rot = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
        return pts @ rot.T + rng.uniform(-500, 500, 2)
    xy = rng.uniform(0, 100, (n, 2))
    z = noise * rng.normal(size=n) + 1e-3 * np.sin(xy[:, 1] / 9)
    if kind == "tilted_plate":
        z += rng.uniform(-0.3, 0.3) * xy[:, 0] + rng.uniform(-0.3, 0.3) * xy[:, 1]
    if kind == "plate_outliers":
        z[rng.integers(n, size=2)] += rng.choice([-1, 1], 2) * 20 * noise
    return np.column_stack([xy, z]) + rng.uniform(-500, 500, 3)


def _flat_both(pts):
    fit = gmpc.fit_line if pts.shape[1] == 2 else gmpc.fit_plane

    def run():
        try:
            return fit(pts, method="minimum_zone")
        except gmpc.GmpcError as exc:
            return type(exc).__name__
    return on_tier("never", run), on_tier("always", run)


@pytest.mark.parametrize("kind", FLAT_KINDS)
def test_straightness_and_flatness_tiers_agree(kind):
    from gmpc.geometry import _minzone_flat_kernels  # noqa: F401  (loads numba)

    from ._minzone_cases import brute_flatness, brute_straightness

    rng = np.random.default_rng(FLAT_KINDS.index(kind) + 8800)
    worst = 0.0
    for _ in range(SETS_PER_KIND):
        pts = flat_set(kind, rng)
        a, b = _flat_both(pts)
        if isinstance(a, str):
            assert a == b
            continue
        size = float(np.abs(pts).max())
        cond = max(a.condition_number, b.condition_number)
        err = abs(a.form_error - b.form_error) / (EPS * size * cond)
        worst = max(worst, err)
        assert err <= ZONE_ULP, (kind, err)
        assert a.certified == b.certified
        assert [(c.index, c.role) for c in a.contacts] == \
            [(c.index, c.role) for c in b.contacts]
        if pts.shape[0] <= 14:
            # Exhaustive enumeration of every zone through the points' pairs/triples,
            # in raw coordinates (its own rounding is about eps * size).
            best = (brute_straightness if pts.shape[1] == 2 else brute_flatness)(pts)
            assert abs(b.form_error - best) <= 1e-9 * best + 256 * EPS * size
    print(f"{kind}: worst {worst:.2f} eps*size*cond")


def test_each_kernel_family_waits_for_its_own_cold_cache(monkeypatch):
    # The minimum-zone families share the account of small fits with least squares,
    # but switch on their own: a cold cache of theirs waits for the compile budget even
    # when least squares has already switched.
    monkeypatch.setattr(_tiers, "_mode", "auto")
    monkeypatch.setattr(_tiers, "_switched", True)
    monkeypatch.setattr(_tiers, "_families", {})
    monkeypatch.setattr(_tiers, "_family_warm", {"_minzone_kernels": False})
    monkeypatch.setattr(_tiers, "_spent", _tiers.SWITCH_COST_FRESH + 0.01)
    assert _tiers.use_compiled()  # least squares, already switched
    assert not _tiers.use_compiled("_minzone_kernels")
    monkeypatch.setattr(_tiers, "_spent", _tiers.SWITCH_COST_COLD)
    assert _tiers.use_compiled("_minzone_kernels")
    # A family with a longer compile waits for its own figure.
    monkeypatch.setattr(_tiers, "_families", {})
    assert not _tiers.use_compiled("_minzone_kernels", cold=35.0)
    monkeypatch.setattr(_tiers, "_spent", 35.0)
    assert _tiers.use_compiled("_minzone_kernels", cold=35.0)
    monkeypatch.setattr(_tiers, "_families", {})
    monkeypatch.setattr(_tiers, "_family_warm", {"_minzone_kernels": True})
    monkeypatch.setattr(_tiers, "_spent", _tiers.SWITCH_COST_FRESH + 0.01)
    assert _tiers.use_compiled("_minzone_kernels")
    monkeypatch.setattr(_tiers, "_spent", 0.0)
    monkeypatch.setattr(_tiers, "_families", {})
    assert not _tiers.use_compiled("_minzone_kernels")
    monkeypatch.setattr(_tiers, "_mode", "never")
    monkeypatch.setattr(_tiers, "_families", {"_minzone_kernels": True})
    assert not _tiers.use_compiled("_minzone_kernels")


def test_circles_in_space_agree_on_both_tiers():
    # 3-D input is projected onto its least-squares plane (numpy), then the same kernel.
    rng = np.random.default_rng(9900)
    for _ in range(60):
        flat = small_set("noisy_circle", rng)
        pts = np.column_stack([flat, 1e-4 * rng.normal(size=flat.shape[0])])
        q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
        pts = pts @ q.T
        a = on_tier("never", lambda pts=pts: gmpc.fit_circle(pts, method="minimum_zone"))
        b = on_tier("always", lambda pts=pts: gmpc.fit_circle(pts, method="minimum_zone"))
        size = float(np.abs(a.center).max()) + a.outer_radius
        cond = max(a.condition_number, b.condition_number)
        assert abs(a.form_error - b.form_error) <= ZONE_ULP * EPS * size * cond
        assert a.certified == b.certified
        assert [(c.index, c.role) for c in a.contacts] == \
            [(c.index, c.role) for c in b.contacts]
