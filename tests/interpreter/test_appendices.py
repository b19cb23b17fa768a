"""The thesis's programs on the simulated CMM (issue 6's acceptance).

References: Table 4.1 and 4.2 of the thesis (datasets/thesis/), and for a perfect
5.0 x 3.5 in block the exact values sqrt(5^2 + 3.5^2) = 6.1032778 and
atan(3.5/5) = 34.9920202 degrees.
"""

from __future__ import annotations

import csv
import math
import tomllib
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from gmpc.cli import cli
from gmpc.interpreter import load_program, run_program
from gmpc.simulator import setup_from_dict

ROOT = Path(__file__).resolve().parents[2]
PROGRAMS = ROOT / "programs"
THESIS = ROOT / "datasets" / "thesis"


def _table(name: str) -> dict[str, np.ndarray]:
    lines = [ln for ln in (THESIS / name).read_text().splitlines()
             if ln and not ln.startswith("#")]
    rows = list(csv.reader(lines))
    return {h: np.array([float(r[i]) for r in rows[1:]]) for i, h in enumerate(rows[0])}


def _perfect_block(origin, rotation) -> dict:
    return {
        "units": "inch", "seed": 5,
        "probe": {"name": "1", "radius": 0.0625, "noise": 0.0, "manual_scatter": 0.0},
        "placement": {"origin": list(origin), "rotation": rotation},
        "features": [{"name": "block", "type": "block", "length": 5.0, "width": 3.5,
                      "height": 0.75}],
        "operator": {"TOP": {"feature": "block", "face": "top"},
                     "FORX": {"feature": "block", "face": "front"},
                     "FORY": {"feature": "block", "face": "left"}},
        "answers": {"WID.SC2": 3.5, "LEN.SC2": 5.0},
    }


@pytest.fixture(scope="module")
def appendix_a():
    return load_program(PROGRAMS / "appendix_a_rectangle.avail")


@pytest.mark.parametrize("origin, rotation", [
    ((10.0, 8.0, -12.0), 0.0), ((3.0, 20.0, -5.0), 17.5), ((15.0, 15.0, -14.0), -42.0),
    ((12.0, 6.0, -3.0), 90.0), ((18.0, 25.0, -9.0), 151.0),
])
def test_appendix_a_is_exact_on_a_perfect_block_anywhere_on_the_table(appendix_a, origin,
                                                                      rotation):
    setup = setup_from_dict(_perfect_block(origin, rotation))
    res = run_program(appendix_a, setup.machine, answers=setup.answers)
    diag = math.hypot(5.0, 3.5)
    angle = math.degrees(math.atan2(3.5, 5.0))
    assert diag == pytest.approx(6.1032778, abs=5e-8)
    assert angle == pytest.approx(34.9920202, abs=5e-8)
    for name, ref, tol in (("DIAG1", diag, 1e-6), ("DIAG2", diag, 1e-6),
                           ("SEA", angle, 1e-6), ("SWA", angle, 1e-6)):
        values = res.values(name)
        assert len(values) == 20
        np.testing.assert_allclose(values, ref, rtol=0, atol=tol)


def test_appendix_a_with_noise_scatters_like_table_4_1(appendix_a):
    # In Table 4.1 the first repeats (2 to 6 points on the back edge) scatter more than
    # the last ones (16 to 20 points): the program's loop adds points each time.
    thesis = _table("table_4_1_rectangle_results.csv")
    base = tomllib.loads((PROGRAMS / "appendix_a_rectangle.toml").read_text())
    early, late, spread = [], [], []
    for seed in range(8):
        setup = setup_from_dict(base, seed=seed)
        res = run_program(appendix_a, setup.machine, answers=setup.answers)
        v = np.array(res.values("DIAG1"))
        early.append(np.std(v[1:6], ddof=1))
        late.append(np.std(v[15:20], ddof=1))
        spread.append(np.std(v, ddof=1))
    t = thesis["DIAG1"]
    assert np.std(t[1:6], ddof=1) > 5 * np.std(t[15:20], ddof=1)
    assert np.median(early) > 2 * np.median(late)
    # The overall spread is of the thesis's order (within a factor of 2).
    ratio = np.median(spread) / np.std(t, ddof=1)
    assert 0.5 < ratio < 2.0, ratio


def test_appendix_b_reproduces_table_4_2():
    prog = load_program(PROGRAMS / "appendix_b_circle.avail")
    base = tomllib.loads((PROGRAMS / "appendix_b_circle.toml").read_text())
    setup = setup_from_dict(base)
    res = run_program(prog, setup.machine, answers=setup.answers)
    thesis = _table("table_4_2_cast_results.csv")
    a, b, r = (np.array(res.values(n)) for n in "ABR")
    assert res.values("COUNT") == [float(n) for n in range(3, 21)]
    # The drift: A falls monotonically from about 1.0 at N = 4 toward the offset.
    assert np.all(np.diff(a[1:]) < 0) and a[1] == pytest.approx(1.0, abs=0.03)
    np.testing.assert_allclose(a, thesis["A"], atol=0.015)
    np.testing.assert_allclose(b[1:], thesis["B"][1:], atol=0.004)
    np.testing.assert_allclose(r, thesis["R"], atol=0.004)


def test_appendix_a_runs_with_no_flags_and_feeds_gmpc_stats(tmp_path, monkeypatch):
    monkeypatch.chdir(ROOT)
    runner = CliRunner()
    res = runner.invoke(cli, ["run", "programs/appendix_a_rectangle.avail"])
    assert res.exit_code == 0, res.output
    assert sum(ln.startswith("DIAG1 ") for ln in res.stdout.splitlines()) == 20
    table = tmp_path / "t41.csv"
    res = runner.invoke(cli, ["run", "programs/appendix_a_rectangle.avail", "--table",
                              str(table), "--report", str(tmp_path / "r.txt")])
    assert res.exit_code == 0, res.output
    header = table.read_text().splitlines()[0].split(",")
    assert {"DIAG1", "DIAG2", "SEA", "SWA"} <= set(header)
    assert len(table.read_text().splitlines()) == 21
    res = runner.invoke(cli, ["stats", str(table), "--column", "DIAG1", "--json"])
    assert res.exit_code == 0, res.output
    assert '"n": 20' in res.stdout or '"count": 20' in res.stdout
