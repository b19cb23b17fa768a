"""Tables (the CSV behind --csv) and the shared progress bar."""

from __future__ import annotations

import io

import numpy as np
import pytest

import gmpc
from gmpc import reports
from gmpc._progress import Progress
from gmpc.errors import InvalidInputError
from gmpc.io import read_table


def test_fit_table_round_trips_through_gmpc_reader(tmp_path):
    t = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    pts = np.column_stack([2 + np.cos(t), 3 + np.sin(t)]) * (1 + 0.01 * np.cos(2 * t))[:, None]
    fit = gmpc.fit_circle(pts, method="minimum_zone")
    path = tmp_path / "dev.csv"
    reports.fit_table(pts, fit).write(path)
    back = read_table(path)
    assert back.names == ["index", "x", "y", "deviation", "contact"]
    np.testing.assert_array_equal(back.column("index"), np.arange(8))
    np.testing.assert_allclose(back.column("x"), pts[:, 0], rtol=1e-9)
    np.testing.assert_allclose(back.column("deviation"), fit.deviations, rtol=1e-9,
                               atol=1e-15)
    roles = {c.index: (1 if c.role == "outer" else -1) for c in fit.contacts}
    assert {i: int(v) for i, v in enumerate(back.column("contact")) if v} == roles


def test_detection_curves_match_the_planner():
    curves = reports.detection_curves("line", defect_width=5, length=100, n_max=30)
    assert curves.names == ("n_points", "equal", "jittered", "random")
    for n in (1, 7, 19, 30):
        for layout in ("equal", "jittered", "random"):
            assert curves.column(layout)[n - 1] == gmpc.detection_probability(
                "line", n_points=n, layout=layout, defect_width=5, length=100)


def test_separation_table_holds_the_band():
    from gmpc.separation import AdmsysRig, ErrorModel, separate, simulate_admsys

    sim = simulate_admsys("granite", rig=AdmsysRig(reversed_runs=2), rng=3)
    res = separate(sim.readings, spacing=18_000, model=ErrorModel.complete().replace(v=1),
                   draws=20)
    table = reports.separation_table(res)
    np.testing.assert_array_equal(table.column("profile"), res.profile)
    np.testing.assert_allclose(table.column("high_2sigma") - table.column("low_2sigma"),
                               4 * res.profile_std)
    text = table.to_csv()
    assert text.startswith("# separated profile") and text.count("\n") == 2 + 25


def test_table_rejects_ragged_columns():
    with pytest.raises(InvalidInputError, match="one column of equal length per name"):
        reports.Table(names=("a", "b"), columns=([1, 2], [1]))
    with pytest.raises(InvalidInputError, match="must be one of the table's columns"):
        reports.Table(names=("a",), columns=([1.0],)).column("b")


class _Tty(io.StringIO):
    def isatty(self):
        return True


def test_progress_is_silent_off_a_terminal_and_for_short_work():
    pipe = io.StringIO()
    with Progress(10, "work", stream=pipe) as bar:
        for i in range(10):
            bar.update(i + 1)
    assert pipe.getvalue() == ""
    tty = _Tty()  # a terminal, but the work is over in microseconds
    with Progress(10, "work", stream=tty) as bar:
        for i in range(10):
            bar.update(i + 1)
    assert tty.getvalue() == ""


def test_forced_progress_draws_one_line():
    out = io.StringIO()
    with Progress(4, "Monte Carlo", enabled=True, stream=out) as bar:
        for i in range(4):
            bar.update(i + 1)
    text = out.getvalue()
    assert text.startswith("\rMonte Carlo ") and text.endswith("\n")
    assert "4/4 [" + "#" * 30 + "]" in text


def test_planner_per_trial_measure_reports_progress(capsys):
    from gmpc.planning import per_trial, simulate_detection

    def one(hits, defect, rng):
        return defect.contains(hits).astype(float)

    check = simulate_detection("circle", n_points=12, cone_angle=30, trials=50, rng=1,
                               measure=per_trial(one, progress=True))
    assert check.detection.successes == 50  # 12 equal hits always find 30 degrees
    assert "Monte Carlo trials 50/50" in capsys.readouterr().err


def test_simulator_monte_carlo_uses_the_shared_bar(capsys):
    import gmpc.simulator as sim

    mc = sim.monte_carlo(lambda g: float(g.normal()), runs=5, rng=2, progress=True)
    assert mc.runs == 5
    assert "Monte Carlo 5/5" in capsys.readouterr().err


def test_open_ended_progress_counts_after_three_seconds(monkeypatch):
    # A part program's step count is not known in advance: the bar shows the count
    # and the elapsed time, and only once the run has lasted about three seconds.
    import io

    import gmpc._progress as prog

    clock = iter([0.0, 1.0, 3.5, 3.7, 9.0])
    monkeypatch.setattr(prog.time, "perf_counter", lambda: next(clock))
    out = io.StringIO()
    bar = prog.Progress(None, "running p.avail: step", enabled=None, stream=out)
    bar.allowed = True  # as on a terminal
    bar.update(256)      # t = 1.0: too early
    assert out.getvalue() == ""
    bar.update(512)      # t = 3.5: shown
    bar.update(768)      # t = 3.7: redrawn (>= 0.1 s later)
    bar.close()
    text = out.getvalue()
    assert "running p.avail: step 512 ...     4 s" in text
    assert "step 768" in text and text.endswith("\n")


def test_run_program_reports_progress():
    from gmpc.interpreter import parse, run_program
    from gmpc.machine import DryRunMachine

    seen = []
    prog_text = "A.SC2 = CALCULATION/COPY; 0\nLOOP/TIMES; 600,1,1\n" \
                "A.SC2 = CALCULATION/ADD; A.SC2,1\nENDOF/LOOP;\n"
    res = run_program(parse(prog_text), DryRunMachine(), progress=seen.append)
    assert seen and all(s % 256 == 0 for s in seen) and seen[-1] <= res.steps
