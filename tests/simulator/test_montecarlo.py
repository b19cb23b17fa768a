"""monte_carlo: reproducible resampling, result collection, progress and bad tasks."""

from __future__ import annotations

import math

import numpy as np
import pytest

import gmpc
import gmpc.simulator as sim
from gmpc.errors import InvalidInputError, SurfaceNotFoundError

from ._helpers import probe_circle, run_file

PLANE = {"name": "p", "type": "plane", "size": [50.0, 50.0]}


def _z(setup):
    return setup.machine.probe([0.0, 0.0, 0.0], [0, 0, -1], 1.0).point[2]


def test_same_rng_repeats_the_study_and_runs_are_independent():
    data = run_file(PLANE, probe={"noise": 0.01})
    a = sim.monte_carlo(_z, runs=50, rng=7, setup=data)
    b = sim.monte_carlo(_z, runs=50, rng=7, setup=data)
    c = sim.monte_carlo(_z, runs=50, rng=8, setup=data)
    np.testing.assert_array_equal(a.samples["value"], b.samples["value"])
    assert not np.array_equal(a.samples["value"], c.samples["value"])
    assert len(np.unique(a.samples["value"])) == 50
    assert a.seed == 7
    # a Generator works as the root too
    d = sim.monte_carlo(_z, runs=5, rng=np.random.default_rng(1), setup=data)
    assert d.runs == 5


def test_results_from_mappings_arrays_and_result_objects():
    def task(rng):
        return {"x": float(rng.normal()), "vec": rng.normal(size=3),
                "nested": {"y": 2.0, "label": "ignored"}}

    mc = sim.monte_carlo(task, runs=20, rng=3)
    assert mc.names == ("x", "vec", "nested.y")
    assert mc.samples["vec"].shape == (20, 3)
    assert mc.mean("nested.y") == 2.0 and mc.uncertainty("nested.y") == 0.0
    assert isinstance(mc.uncertainty("vec"), np.ndarray)
    with pytest.raises(ValueError):
        mc.samples["x"][0] = 1.0  # read-only
    lo, hi = mc.interval("x", 0.9)
    assert lo < mc.mean("x") < hi
    summary = mc.to_dict()["summary"]
    assert set(summary["x"]) == {"mean", "uncertainty", "mean_se", "uncertainty_se",
                                  "low95", "high95"}
    assert summary["x"]["uncertainty_se"] == pytest.approx(
        mc.uncertainty("x") / math.sqrt(38), rel=1e-12)
    fits = sim.monte_carlo(
        lambda s: gmpc.fit_circle(np.array([h.point for h in probe_circle(
            s, (0.0, 0.0), 10.0, 5, z=-2.0, inner=True)])),
        runs=3, rng=1, setup=run_file({"name": "b", "type": "bore", "center": [0, 0],
                                       "radius": 10.0, "depth": 5.0}))
    assert {"radius", "form_error", "center"} <= set(fits.names)
    np.testing.assert_allclose(fits.samples["radius"], 10.0, atol=1e-12)


def test_setup_from_a_path_and_resample(tmp_path):
    setup = sim.load_setup("thesis-block")
    again = setup.resample(setup.seed)
    p1 = [h.point for h in setup.machine.manual_hits(3, "TOP")]
    p2 = [h.point for h in again.machine.manual_hits(3, "TOP")]
    np.testing.assert_array_equal(p1, p2)
    mc = sim.monte_carlo(lambda s: s.machine.manual_hits(1, "TOP")[0].point[2], runs=4,
                         rng=2, setup=sim.example_path("thesis-block"))
    assert mc.samples["value"].shape == (4,)


def test_bad_tasks_are_reported():
    with pytest.raises(InvalidInputError, match="task must be callable"):
        sim.monte_carlo(3, runs=2)
    with pytest.raises(InvalidInputError, match="runs must be at least 1, got 0"):
        sim.monte_carlo(lambda rng: 1.0, runs=0)
    with pytest.raises(InvalidInputError, match=r"task returned no numeric result in run 0"):
        sim.monte_carlo(lambda rng: "text", runs=2)
    with pytest.raises(InvalidInputError, match=r"task result 'value' is not finite in run 0"):
        sim.monte_carlo(lambda rng: math.nan, runs=2)
    flip = iter([{"a": 1.0}, {"b": 1.0}])
    with pytest.raises(InvalidInputError, match=r"returned results \['b'\] in run 1, but "
                       r"\['a'\] in run 0"):
        sim.monte_carlo(lambda rng: next(flip), runs=2)
    with pytest.raises(InvalidInputError, match="rng must be an int"):
        sim.monte_carlo(lambda rng: 1.0, runs=2, rng="seed")
    with pytest.raises(InvalidInputError, match=r"name \('z'\) must be one of"):
        sim.monte_carlo(lambda rng: 1.0, runs=2).mean("z")


def test_machine_errors_propagate_with_the_run_number():
    data = run_file(PLANE)
    with pytest.raises(SurfaceNotFoundError) as info:
        sim.monte_carlo(lambda s: s.machine.probe([0, 0, 5.0], [0, 0, -1], 1.0).point[2],
                        runs=3, setup=data)
    assert "in Monte Carlo run 0 of 3" in info.value.__notes__


def test_progress_bar_only_when_asked_or_on_a_terminal(capsys):
    sim.monte_carlo(lambda rng: 1.0, runs=3, progress=None)
    assert capsys.readouterr().err == ""  # pytest's stderr is not a terminal
    sim.monte_carlo(lambda rng: 1.0, runs=3, progress=True)
    err = capsys.readouterr().err
    assert err.startswith("\rMonte Carlo 1/3 [") and err.endswith("s left\n")
    assert "3/3 [" + "#" * 30 + "]" in err
    sim.monte_carlo(lambda rng: 1.0, runs=3, progress=False)
    assert capsys.readouterr().err == ""
