"""Every command of docs/tutorial-gmpc.md prints what the page shows.

The commands run in a scratch folder that links to the repository's datasets, so the
programs and sidecars they write stay out of the tree. Each ``$ gmpc ...`` line's
standard output is compared exactly with the lines that follow it.
"""

from __future__ import annotations

import re
import shlex

import pytest
from click.testing import CliRunner

from gmpc.cli import cli

from .._support import DOCS, ROOT

PAGE = DOCS / "tutorial-gmpc.md"


def _examples():
    for block in re.findall(r"```console\n(.*?)```", PAGE.read_text(), re.S):
        lines = block.rstrip("\n").splitlines()
        assert lines[0].startswith("$ gmpc ")
        yield lines[0][2:], "\n".join(lines[1:])


def test_the_tutorial_shows_every_step():
    commands = [c.split()[1] for c, _ in _examples()]
    assert commands.count("plan-inspection") == 2 and commands.count("inspect") == 2
    assert {"check", "run"} <= set(commands)


def test_tutorial_commands(tmp_path, monkeypatch):
    (tmp_path / "datasets").symlink_to(ROOT / "datasets")
    monkeypatch.chdir(tmp_path)
    runner = CliRunner()
    for command, expected in _examples():  # in order: later commands use earlier files
        result = runner.invoke(cli, shlex.split(command)[1:])
        assert result.exit_code == 0, (command, result.output)
        assert result.stdout.rstrip("\n") == expected, command


@pytest.mark.parametrize("name", ["design-file.md", "tutorial-gmpc.md"])
def test_the_pages_are_linked_from_the_guide(name):
    assert f"({name})" in (DOCS / "index.md").read_text()
