"""``gmpc separate`` and ``gmpc simulate-admsys`` through click's CliRunner."""

from __future__ import annotations

import json

import numpy as np
from click.testing import CliRunner

from gmpc.cli import cli
from gmpc.separation import artefact_profile


def _simulate(tmp_path, *args):
    runner = CliRunner()
    out = tmp_path / "r.csv"
    res = runner.invoke(cli, ["simulate-admsys", "-o", str(out), *args])
    assert res.exit_code == 0, res.output
    return out


def test_forward_runs_report_the_parabola(tmp_path):
    path = _simulate(tmp_path, "--artefact", "artefact1")
    res = CliRunner().invoke(cli, ["separate", str(path), "--json", "--draws", "0"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.output)
    assert data["rank"] == 492 and data["unknowns"] == 535  # N = 23, M = 10, complete
    assert data["null_space"][0].startswith("a parabola in the profile, together with k_B")
    assert data["kB"] is None
    assert data["straightness"]["least_squares"] is None
    assert data["straightness"]["minimum_zone"] is None
    assert len(data["profile"]) == 25 and data["sigma"] > 0


def test_calibrated_measurement(tmp_path):
    part = _simulate(tmp_path, "--artefact", "artefact2", "--seed", "3")
    ref = tmp_path / "g.csv"
    prof = tmp_path / "gp.csv"
    runner = CliRunner()
    assert runner.invoke(cli, ["simulate-admsys", "--artefact", "granite", "--seed", "4",
                               "-o", str(ref), "--profile-output", str(prof)]).exit_code == 0
    res = runner.invoke(cli, ["separate", str(part), "--calibrate", str(ref),
                              "--reference-profile", str(prof), "--json", "--draws", "100"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.output)
    assert data["null_space"] == [] and data["determined"]
    assert len(data["kB"]) == 10
    # The simulated head: k_B - (k_A + k_C) / 2 = -7.5 - 8 = -15.5 um.
    assert abs(data["calibration"]["value"] + 15.5) < 4 * data["calibration"]["std"]
    lo, hi = data["straightness"]["least_squares_interval"]
    assert lo < np.ptp(artefact_profile("artefact2")) < hi
    assert data["straightness"]["minimum_zone"] <= data["straightness"]["least_squares"]
    assert len(data["band_2sigma"]["low"]) == 25


def test_reversed_runs_with_shared_kb(tmp_path):
    path = _simulate(tmp_path, "--reversed", "2")
    runner = CliRunner()
    free = json.loads(runner.invoke(cli, ["separate", str(path), "--json", "--draws",
                                          "0"]).output)
    assert not free["determined"]
    shared = runner.invoke(cli, ["separate", str(path), "--shared-kb", "--draws", "0"])
    assert shared.exit_code == 0
    assert "profile determined    yes" in shared.output
    assert "straightness LS" in shared.output


def test_errors_are_one_line(tmp_path):
    runner = CliRunner()
    res = runner.invoke(cli, ["separate", str(tmp_path / "missing.csv")])
    assert res.exit_code == 1 and "no such file" in res.output
    path = _simulate(tmp_path)
    res = runner.invoke(cli, ["separate", str(path), "--kb", "1", "--calibrate", str(path),
                              "--reference-profile", str(path)])
    assert res.exit_code == 1 and "either --kb or --calibrate" in res.output
    bad = tmp_path / "p.csv"
    bad.write_text("position,value\n0,1\n")
    res = runner.invoke(cli, ["separate", str(path), "--calibrate", str(path),
                              "--reference-profile", str(bad)])
    assert res.exit_code == 1 and "column 'profile' not found" in res.output
    assert "Traceback" not in res.output
