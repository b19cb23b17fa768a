"""``gmpc gdt`` files: pattern callouts and orientation to a secondary datum."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

import gmpc
from gmpc.errors import ConfigError
from gmpc.gdt import evaluate_callouts

PLATE = Path(__file__).parents[2] / "datasets" / "gdt" / "plate"

_HEAD = f"""
units = "mm"
[features]
bottom = {{ kind = "plane", file = "{PLATE / 'bottom.csv'}" }}
left = {{ kind = "plane", file = "{PLATE / 'left.csv'}" }}
front = {{ kind = "plane", file = "{PLATE / 'front.csv'}" }}
hole1 = {{ kind = "hole", file = "{PLATE / 'hole1.csv'}" }}
hole2 = {{ kind = "hole", file = "{PLATE / 'hole2.csv'}" }}
hole3 = {{ kind = "hole", file = "{PLATE / 'hole3.csv'}" }}
hole4 = {{ kind = "hole", file = "{PLATE / 'hole4.csv'}" }}
[datums]
A = {{ feature = "bottom", outward = [0, 0, -1] }}
B = {{ feature = "left", outward = [-1, 0, 0] }}
C = {{ feature = "front", outward = [0, -1, 0] }}
"""

_HOLES = ("hole1", "hole2", "hole3", "hole4")
_NOMINALS = ([20, 20], [100, 20], [100, 60], [20, 60])


def _write(tmp_path, text: str, head: str = _HEAD) -> Path:
    p = tmp_path / "callouts.toml"
    p.write_text(head + text)
    return p


def _pattern(features=_HOLES, nominals=_NOMINALS, extra=""):
    return f"""
[[callouts]]
name = "HOLES"
type = "position"
features = {list(features)!r}
nominals = {[list(n) for n in nominals]!r}
tolerance = 0.5
modifier = "MMC"
size = [10.25, 10.5]
datums = ["A", "B", "C"]
{extra}"""


def test_a_pattern_gives_a_row_per_feature(tmp_path):
    rows = "".join(f"""
[[callouts]]
name = "P{i}"
type = "position"
feature = "{h}"
nominal = {list(n)!r}
tolerance = 0.5
modifier = "MMC"
size = [10.25, 10.5]
datums = ["A", "B", "C"]
""" for i, (h, n) in enumerate(zip(_HOLES, _NOMINALS, strict=True)))
    report = evaluate_callouts(_write(tmp_path, _pattern() + rows))
    assert report.names[:4] == tuple(f"HOLES/{h}" for h in _HOLES)
    assert [report.features[n] for n in report.names[:4]] == list(_HOLES)
    # A frame of three planes allows no datum shift: the pattern is each hole alone.
    for k in range(4):
        together, alone = report.results[k], report.results[4 + k]
        assert together.value == pytest.approx(alone.value, abs=1e-12)
        assert together.bonus == pytest.approx(alone.bonus, abs=1e-12)
        assert together.allowed == pytest.approx(alone.allowed, abs=1e-12)
        assert together.verdict == alone.verdict
        assert together.datum_shift == 0.0


@pytest.mark.parametrize("text, message", [
    (_pattern(features=("hole1",), nominals=([20, 20],)),
     "callouts[0].features: must name two or more features of [features]"),
    (_pattern(features=("hole1", "left"), nominals=([20, 20], [0, 0])),
     "callouts[0].features: a pattern's features must be all holes or all shafts, got "
     "hole, plane."),
    (_pattern(nominals=([20, 20],)),
     "callouts[0].nominals: must give one true position per feature (4), got [[20, 20]]."),
    (_pattern(features=("hole1", "hole1"), nominals=([20, 20], [20, 20])),
     "callouts[0].features: names a feature twice"),
    (_pattern(nominals=([20, 20], [100, 20], [100, 60], [20])),
     "callouts[0].nominals[3]"),
])
def test_bad_patterns(tmp_path, text, message):
    with pytest.raises(ConfigError, match=re.escape(message)):
        evaluate_callouts(_write(tmp_path, text))


def _grid(n=5):
    g = np.linspace(0.05, 0.95, n)
    return [a.ravel() for a in np.meshgrid(g, g)]


def test_orientation_to_a_secondary_datum(tmp_path):
    # A flat side face square to A but turned 0.0004 rad about A's normal: against A
    # alone its zone turns with it (width 0); with A|C the zone is fixed square to the
    # front and the face spans 0.0004 times its 54 mm along the front.
    u, v = _grid()
    files = {
        "bottom": np.column_stack([100 * u, 60 * v, 0 * u]),
        "front": np.column_stack([100 * u, 0 * u, 20 * v]),
        "side": np.column_stack([100 + 0.0004 * 60 * u, 60 * u, 20 * v]),
    }
    for name, pts in files.items():
        np.savetxt(tmp_path / f"{name}.csv", pts, delimiter=",", header="x,y,z",
                   comments="")
    head = """
units = "mm"
[features]
bottom = { kind = "plane", file = "bottom.csv" }
front = { kind = "plane", file = "front.csv" }
side = { kind = "plane", file = "side.csv" }
[datums]
A = { feature = "bottom", outward = [0, 0, -1] }
C = { feature = "front", outward = [0, -1, 0] }
"""
    text = "".join(f"""
[[callouts]]
name = "{name}"
type = "perpendicularity"
feature = "side"
tolerance = 0.02
datums = {refs!r}
""" for name, refs in (("FREE", ["A"]), ("FIXED", ["A", "C"])))
    report = evaluate_callouts(_write(tmp_path, text, head))
    free, fixed = report.results
    assert free.value == pytest.approx(0.0, abs=1e-12)
    assert fixed.value == pytest.approx(0.0004 * 54, abs=1e-12)
    assert fixed.datums == ("A", "C") and fixed.verdict == "nonconformance_proven"
    # The same as the Python call.
    frame = report.frames["A|C"]
    direct = gmpc.perpendicularity(files["side"], frame.A, secondary=frame.C)
    assert fixed.value == pytest.approx(direct.value, abs=1e-15)


def test_orientation_takes_at_most_two_datums(tmp_path):
    text = """
[[callouts]]
type = "perpendicularity"
feature = "left"
tolerance = 0.02
datums = ["A", "B", "C"]
"""
    with pytest.raises(ConfigError, match=re.escape(
            "callouts[0].datums: perpendicularity takes 1 to 2 datums here, got 3.")):
        evaluate_callouts(_write(tmp_path, text))
