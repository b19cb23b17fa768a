"""A design file given to `gmpc gdt`, or a callout file given to the design commands,
is refused with a message naming the command it is for (not its first bad key)."""

from __future__ import annotations

from pathlib import Path

import pytest
from click.testing import CliRunner

from gmpc.cli import cli
from gmpc.errors import ConfigError
from gmpc.gdt._callouts import evaluate_callouts
from gmpc.inspection._design_read import read_design

ROOT = Path(__file__).resolve().parents[2]
DESIGN = ROOT / "datasets" / "designs" / "cast_bore.toml"
CALLOUTS = ROOT / "datasets" / "gdt" / "plate.toml"


@pytest.mark.parametrize("command, file, right", [
    (["gdt"], DESIGN, "gmpc plan-inspection"),
    (["plan-inspection"], CALLOUTS, "gmpc gdt"),
    (["inspect", "--lot", "5"], CALLOUTS, "gmpc gdt"),
])
def test_cli_points_to_the_right_command(command, file, right):
    res = CliRunner().invoke(cli, [*command, str(file)])
    assert res.exit_code == 1, res.output
    assert f"`{right} {file}` instead" in res.stderr
    assert res.stderr.count("\n") == 1  # one sentence, no traceback


def test_python_loaders_refuse_the_other_kind():
    with pytest.raises(ConfigError, match=r"is a plan-inspection design file .*\[\[inspect\]\]"):
        evaluate_callouts(DESIGN)
    with pytest.raises(ConfigError, match=r"is a GD&T callout file .*\[\[callouts\]\]"):
        read_design(CALLOUTS)


def test_a_file_of_neither_kind_keeps_its_own_message(tmp_path):
    f = tmp_path / "other.toml"
    f.write_text('units = "mm"\n', encoding="utf-8")
    res = CliRunner().invoke(cli, ["gdt", str(f)])
    assert res.exit_code == 1
    assert "instead" not in res.stderr and str(f) in res.stderr
