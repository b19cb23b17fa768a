"""Bad run files: each gets one ConfigError naming the file, the key and what was expected."""

from __future__ import annotations

import copy
import re

import pytest

import gmpc.simulator as sim
from gmpc.errors import ConfigError, InvalidInputError, MachineError

GOOD = """\
units = "inch"
[probe]
radius = 0.0625
noise = 0.0
seed = 1
[[features]]
name = "block"
type = "block"
length = 5.0
width = 3.5
height = 1.0
origin = [0.0, 0.0, 0.0]
rotation = 0.0
[[features]]
name = "bore"
type = "bore"
center = [2.5, 1.75]
radius = 1.2
depth = 0.8
[operator]
TOP  = { feature = "block", face = "top" }
FORX = { feature = "block", face = "front" }
FORY = { feature = "block", face = "left" }
FORO = { feature = "bore" }
[answers]
"WID.SC2" = 3.5
"""


def _load(tmp_path, text):
    path = tmp_path / "part.toml"
    path.write_text(text)
    return sim.load_setup(path), path


def test_the_issue_example_loads(tmp_path):
    setup, path = _load(tmp_path, GOOD)
    assert setup.units == "inch"
    assert setup.answers == {"WID.SC2": 3.5}
    assert setup.path == path
    assert setup.seed == 1
    assert [f.name for f in setup.part.features] == ["block", "bore"]
    assert set(setup.operator) == {"TOP", "FORX", "FORY", "FORO"}


def _data():
    import tomllib

    return tomllib.loads(GOOD)


def _edit(fn):
    def make():
        d = _data()
        fn(d)
        return d
    return make


CASES = [
    # (edit, key, message)
    (_edit(lambda d: d.update(unit="mm")), "unit",
     "is not a known key here; did you mean 'units'?"),
    (_edit(lambda d: d.pop("units")), "units", "is required but missing."),
    (_edit(lambda d: d.update(units="cm")), "units", "must be one of 'inch', 'mm', got 'cm'."),
    (_edit(lambda d: d["features"][1].update(radius=-1.2)), "features[1].radius",
     "must be positive, got -1.2."),
    (_edit(lambda d: d["features"][1].update(radius=0.05)), "features[1].radius",
     "must be larger than the probe radius (0.0625) so that the ball fits in the bore, "
     "got 0.05."),
    (_edit(lambda d: d["features"][1].update(radiuss=1.0)), "features[1].radiuss",
     "is not a known key here; did you mean 'radius'?"),
    (_edit(lambda d: d["features"][0].update(type="cube")), "features[0].type",
     "must be one of 'block', 'plane', 'bore', 'boss', 'sphere', 'mesh', got 'cube'."),
    (_edit(lambda d: d["features"][0].update(length="5")), "features[0].length",
     "must be a number, got '5'."),
    (_edit(lambda d: d["features"][0].update(origin=[0, 0])), "features[0].origin",
     "must be an array of 3 numbers, got [0, 0]."),
    (_edit(lambda d: d["features"][1].update(name="block")), "features[1].name",
     "repeats the feature name 'block' of features[0]."),
    (_edit(lambda d: d["probe"].update(radius=0)), "probe.radius", "must be positive, got 0.0."),
    (_edit(lambda d: d["probe"].update(compensation="vector")), "probe.compensation",
     "must be one of 'approach', 'normal', 'none', got 'vector'."),
    (_edit(lambda d: d["probe"].update(noise={"value": 0.0, "sd": 1})), "probe.noise",
     "got keys ['sd', 'value']."),
    (_edit(lambda d: d["probe"].update(noise={"value": 0.0})), "probe.noise",
     "a distribution must give exactly one of 'sigma' (normal) or 'half_width' (uniform) "
     "beside 'value', got keys ['value']."),
    (_edit(lambda d: d["probe"].update(lobing={"amplitude": 0.001})), "probe.lobing",
     "amplitude (0.001) must not exceed the mean pre-travel 'pretravel' (0), since "
     "pre-travel cannot be negative."),
    (_edit(lambda d: d.update(seed=2)), "seed",
     "disagrees with probe.seed (1); give the seed once."),
    (_edit(lambda d: d["probe"].update(seed=-3)), "probe.seed",
     "must be a non-negative integer, got -3."),
    (_edit(lambda d: d["operator"]["TOP"].update(feature="blok")), "operator.TOP.feature",
     "names no feature: got 'blok', the features are 'block', 'bore'."),
    (_edit(lambda d: d["operator"]["FORX"].update(face="frnt")), "operator.FORX.face",
     "must be one of 'top', 'bottom', 'front', 'back', 'left', 'right', got 'frnt'."),
    (_edit(lambda d: d["operator"]["FORX"].update(order="ccw")), "operator.FORX.order",
     "must be one of 'left-to-right', 'right-to-left', got 'ccw'."),
    (_edit(lambda d: d["operator"]["FORY"].update(depth=1.5)), "operator.FORY.depth",
     "must lie within [0, 1] (the height of the left), as a number or [shallowest, "
     "deepest], got 1.5."),
    (_edit(lambda d: d["operator"].update(top={"feature": "block", "face": "top"})),
     "operator.top", "repeats the label 'TOP' (labels are case-insensitive)."),
    (_edit(lambda d: d["answers"].update({"LEN.SC2": "five"})), "answers.LEN.SC2",
     "must be a number, got 'five'."),
    (_edit(lambda d: d.update(machine={"limits": {"x": [10, 0]}})), "machine.limits.x",
     "must be [lower, upper] with lower < upper, got [10.0, 0.0]."),
    (_edit(lambda d: d.update(machine={"errors": {"EXX": ["a"]}})), "machine.errors.EXX[0]",
     "must be a number, got 'a'."),
    (_edit(lambda d: d.update(machine={"errors": {"EQX": [1e-6]}})), "machine.errors.EQX",
     "is not a known key here"),
    (_edit(lambda d: d.update(thermal={"part_temperature": 400})), "thermal.part_temperature",
     "must be a temperature in degC within [-50, 150], got 400.0."),
    (_edit(lambda d: d["features"][0].update(faces={"front": {"tilt": [1, 0]}})),
     "features[0].faces.front.tilt",
     "is for the top and bottom faces; side faces take 'squareness' and 'taper'."),
    (_edit(lambda d: d["features"][0].update(faces={"side": {}})), "features[0].faces.side",
     "is not a block face; the faces are 'top', 'bottom', 'front', 'back', 'left', 'right'."),
    (_edit(lambda d: d["features"][0].update(faces={"right": {"squareness": 30}})),
     "features[0].faces.right.squareness", "must be within +-20 degrees, got 30."),
    (_edit(lambda d: d["features"][1].update(defects=[{"depth": 0.01}])),
     "features[1].defects[0]",
     "a defect needs exactly one of 'angle' (cone angle, degrees) or 'width' (arc "
     "length), got keys ['depth']."),
    (_edit(lambda d: d["features"][1].update(defects=[{"angle": 10, "depth": 0.01,
                                                       "profile": "square"}])),
     "features[1].defects[0].profile",
     "must be one of 'cosine', 'flat', 'triangle', got 'square'."),
    (_edit(lambda d: d["features"][1].update(lobes=[{"order": 0, "amplitude": 1e-3}])),
     "features[1].lobes[0].order", "must be at least 1, got 0."),
    # 1.2 - 1.5 tan(38 deg) = 0.02807163
    (_edit(lambda d: d["features"][1].update(taper=38.0, depth=1.5)), "features[1].taper",
     "narrows the bore to radius 0.0280716 at its bottom, which is not larger than the "
     "probe radius (0.0625)."),
    (_edit(lambda d: d.update(features=[])), "features",
     "must hold at least one [[features]] table."),
    (_edit(lambda d: d.update(features=[{"name": "m", "type": "mesh", "file": "nope.stl"}])),
     "features[0].file", "names no readable file"),
]


@pytest.mark.parametrize("make,key,message", CASES, ids=[c[1] for c in CASES])
def test_each_bad_key_names_file_key_and_expectation(tmp_path, make, key, message):
    data = make()
    with pytest.raises(ConfigError) as info:
        sim.setup_from_dict(data, path=tmp_path / "part.toml")
    err = info.value
    assert err.path == str(tmp_path / "part.toml")
    assert err.key == key
    assert message in err.detail, err.detail
    assert str(err).startswith(f"{tmp_path / 'part.toml'}: {key}: ")


def test_toml_syntax_and_missing_files(tmp_path):
    with pytest.raises(ConfigError, match=r"part\.toml: is not valid TOML"):
        _load(tmp_path, GOOD + "\nbroken = [\n")
    with pytest.raises(ConfigError, match=re.escape("missing.toml: no such run file.")):
        sim.load_setup(tmp_path / "missing.toml")
    with pytest.raises(ConfigError, match=re.escape("thesis-blok: no such run file (shipped "
                                                    "parts: thesis-block, thesis-cast, "
                                                    "thesis-tube).")):
        sim.load_setup("thesis-blok")


def test_unknown_key_hint_lists_the_known_keys(tmp_path):
    data = _data()
    data["probe"]["radious"] = 1
    with pytest.raises(ConfigError) as info:
        sim.setup_from_dict(data)
    assert "did you mean 'radius'?" in str(info.value)
    assert "'noise'" in str(info.value) and "'compensation'" in str(info.value)


def test_manual_hits_on_an_unknown_label_names_the_label_and_file(tmp_path):
    setup, path = _load(tmp_path, GOOD)
    with pytest.raises(MachineError, match=re.escape(
            f"the simulated operator has no instructions for manual hits on 'CIR1': add "
            f"CIR1 = {{ feature = ..., face = ... }} to [operator] in {path} (labels there: "
            "FORO, FORX, FORY, TOP).")):
        setup.machine.manual_hits(3, "CIR1")
    # labels are matched case-insensitively
    assert len(setup.machine.manual_hits(2, "forx")) == 2


def test_manual_hits_beyond_listed_points(tmp_path):
    data = _data()
    data["operator"]["PTS"] = {"feature": "block", "face": "top",
                               "points": [[0.5, 0.5, 0.0], [4.5, 0.5, 0.0]],
                               "approach": [0, 0, -1]}
    setup = sim.setup_from_dict(data, path="part.toml")
    hits = setup.machine.manual_hits(2, "PTS")
    assert [round(h.point[0], 9) for h in hits] == [0.5, 4.5]
    with pytest.raises(MachineError, match=r"asks for 3 manual hits on 'PTS', but "
                       r"\[operator\]\.PTS\.points in part\.toml lists only 2"):
        setup.machine.manual_hits(3, "PTS")


def test_seed_argument_validation():
    with pytest.raises(InvalidInputError, match=r"seed must be a non-negative integer or "
                       r"None, got 'x'\."):
        sim.setup_from_dict(_data(), seed="x")
    with pytest.raises(InvalidInputError, match=r"data must be a dict"):
        sim.setup_from_dict([1, 2])


def test_answers_accept_quoted_and_dotted_names(tmp_path):
    setup, _ = _load(tmp_path, GOOD + 'LEN.SC2 = 5.0\nZ = { value = 1.0, sigma = 0.0 }\n')
    assert setup.answers == {"WID.SC2": 3.5, "LEN.SC2": 5.0, "Z": 1.0}


def test_data_is_not_modified():
    data = _data()
    before = copy.deepcopy(data)
    sim.setup_from_dict(data)
    assert data == before
