"""Every example in the documentation runs as written and prints what it shows.

One harness for every page of docs/ and the README, and both kinds of block:

- ``console`` blocks: each ``$ gmpc ...`` line is run (through click's CliRunner) and
  its output compared exactly with the lines that follow it. A command shown without
  output must succeed; one whose output starts with ``Error:`` must fail with status 1.
- ``python`` blocks with ``>>>`` prompts: run as one doctest per page, so later blocks
  see the names that earlier ones defined.

A page runs top to bottom in its own scratch folder, where ``datasets/``, ``programs/``
and ``docs/`` point to the repository's: files a command writes (plots, CSV, QIF) land
there, and a later command of the same page can read them.
"""

from __future__ import annotations

import doctest
import re
import shlex
from pathlib import Path

import pytest
from click.testing import CliRunner

from gmpc.cli import cli

from ._support import DOCS, ROOT

PAGES = sorted(DOCS.glob("*.md")) + [ROOT / "README.md"]
_LINKED = ("datasets", "programs", "docs")


def console_examples(page: Path):
    """(command, expected output) for every ``$ `` line of the page's console blocks."""
    for block in re.findall(r"```console\n(.*?)```", page.read_text(), re.S):
        command, expected = None, []
        for line in block.splitlines():
            if line.startswith("$ "):
                if command is not None:
                    yield command, "\n".join(expected)
                command, expected = line[2:], []
            else:
                expected.append(line)
        if command is not None:
            yield command, "\n".join(expected)


def python_blocks(page: Path) -> list[str]:
    return [b for b in re.findall(r"```python\n(.*?)```", page.read_text(), re.S)
            if ">>>" in b]


CONSOLE = [(p, c, out) for p in PAGES for c, out in console_examples(p)]
PYTHON = [p for p in PAGES if python_blocks(p)]

_FOLDERS: dict[str, Path] = {}


@pytest.fixture
def page_folder(tmp_path_factory):
    """The scratch folder of a page, shared by all of its examples."""
    def get(page: Path) -> Path:
        if page.name not in _FOLDERS:
            folder = tmp_path_factory.mktemp(page.stem)
            for name in _LINKED:
                (folder / name).symlink_to(ROOT / name, target_is_directory=True)
            _FOLDERS[page.name] = folder
        return _FOLDERS[page.name]
    return get


def test_every_guide_has_tested_examples():
    with_examples = {p.name for p, _, _ in CONSOLE} | {p.name for p in PYTHON}
    without = {p.name for p in PAGES} - with_examples
    # the benchmark tables are measured by scripts, not shown as commands
    assert without <= {"benchmarks.md"}, without
    assert len(CONSOLE) >= 40


@pytest.mark.parametrize("page,command,expected", CONSOLE,
                         ids=[f"{p.name}:{c[:70]}" for p, c, _ in CONSOLE])
def test_console_example(page_folder, monkeypatch, page, command, expected):
    monkeypatch.chdir(page_folder(page))
    argv = shlex.split(command)
    assert argv[0] == "gmpc", f"{page.name}: console examples run gmpc, got {command!r}"
    result = CliRunner().invoke(cli, argv[1:])
    if expected.startswith("Error:"):
        assert result.exit_code == 1, result.output
    else:
        assert result.exit_code == 0, result.output
    if expected.strip():
        assert result.output.rstrip("\n") == expected


@pytest.mark.parametrize("page", PYTHON, ids=lambda p: p.name)
def test_python_examples(page_folder, monkeypatch, page):
    monkeypatch.chdir(page_folder(page))
    text = "\n".join(python_blocks(page))
    parser = doctest.DocTestParser()
    runner = doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE
                                   | doctest.ELLIPSIS)
    runner.run(parser.get_doctest(text, {}, page.name, str(page), 0))
    assert runner.summarize(verbose=False).failed == 0


# Pages written on other branches that the guide already links to. Remove an entry
# when its branch is merged: from then on its links are checked like any other.
ARRIVING = {"form-evaluation.md": "issue 3 (branch minzone)",
            "avail.md": "issue 6 (branch interpreter)"}


def test_pages_link_only_to_files_that_exist():
    missing = []
    for page in PAGES:
        for target in re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", page.read_text()):
            if "://" in target or (page.parent / target).exists():
                continue
            if target in ARRIVING:
                continue
            missing.append(f"{page.name} -> {target}")
    assert missing == []
    for name in ARRIVING:  # once the page is here, its entry must go
        assert not (DOCS / name).exists(), f"{name} has arrived: remove it from ARRIVING"

