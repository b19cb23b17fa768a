"""Every example in the documentation runs as written and prints what it shows.

One harness for every page of docs/ and the README, and both kinds of block:

- ``console`` blocks: each ``$ gmpc ...`` line is run (through click's CliRunner) and
  its output compared exactly with the lines that follow it. A command shown without
  output must succeed; one whose output starts with ``Error:`` must fail with status 1;
  ``$ echo $?`` shows the status of the command before it.
  The shell features the pages use are honoured: wildcards, ``2>/dev/null``,
  ``> FILE`` and ``| head -N``.
- ``python`` blocks with ``>>>`` prompts: run as one doctest per page, so later blocks
  see the names that earlier ones defined.

A page runs top to bottom in its own scratch folder, where ``datasets/``, ``programs/``
and ``docs/`` point to the repository's: files a command writes (plots, CSV, QIF) land
there, and a later command of the same page can read them.
"""

from __future__ import annotations

import doctest
import glob
import re
import shlex
from pathlib import Path

import pytest
from click.testing import CliRunner

from gmpc.cli import cli

from ._support import DOCS, ROOT


@pytest.fixture(autouse=True)
def _as_a_fresh_command(monkeypatch):
    """Each example runs as a fresh `gmpc` command would: no small-fit time spent yet,
    so on the tier a user's single command gets (gmpc/geometry/_tiers.py), whatever
    the tests before it fitted in this process."""
    from gmpc.geometry import _tiers

    monkeypatch.setattr(_tiers, "_spent", 0.0)
    monkeypatch.setattr(_tiers, "_switched", False)
    monkeypatch.setattr(_tiers, "_families", {})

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


def run_console(command: str) -> tuple[int, str]:
    """Run one console line: ``gmpc ...`` with ``2>/dev/null``, ``> FILE``, ``| head -N``.

    Returns the exit status and what a terminal would show.
    """
    stages = command.split(" | ")
    argv = shlex.split(stages[0])
    assert argv[0] == "gmpc", f"console examples run gmpc, got {command!r}"
    drop_stderr = "2>/dev/null" in argv
    argv = [a for a in argv if a != "2>/dev/null"]
    # the shell expands wildcards before gmpc sees them
    argv = [m for a in argv for m in (sorted(glob.glob(a)) or [a] if "*" in a else [a])]
    target = None
    if ">" in argv:
        k = argv.index(">")
        target, argv = argv[k + 1], argv[:k]
    result = CliRunner().invoke(cli, argv[1:])
    shown = "" if drop_stderr else result.stderr
    if target is not None:
        Path(target).write_text(result.stdout)
    else:
        shown = result.output if not drop_stderr else result.stdout
    for stage in stages[1:]:
        words = shlex.split(stage)
        assert words[0] == "head" and words[1].startswith("-"), f"unsupported {stage!r}"
        shown = "\n".join(shown.splitlines()[:int(words[1][1:])])
    return result.exit_code, shown


_LAST_STATUS: dict[str, int] = {}


@pytest.mark.parametrize("page,command,expected", CONSOLE,
                         ids=[f"{p.name}:{c[:70]}" for p, c, _ in CONSOLE])
def test_console_example(page_folder, monkeypatch, page, command, expected):
    monkeypatch.chdir(page_folder(page))
    if command == "echo $?":  # the exit status of the page's previous command
        assert expected == str(_LAST_STATUS[page.name])
        return
    status, shown = run_console(command)
    _LAST_STATUS[page.name] = status
    if not expected.strip():
        assert status == 0, shown  # shown without output: it must simply succeed
        return
    # with output shown, the output is the check; status 1 is a deliberate outcome
    # (an error message, a program check that found errors), and so are the verdicts
    # 3 (not proven) and 4 (nonconforming, lot rejected); 2 and 70 never are
    assert status in (0, 1, 3, 4), shown
    if expected.startswith("Error:"):
        assert status == 1, shown
    assert shown.rstrip("\n") == expected


@pytest.mark.parametrize("page", PYTHON, ids=lambda p: p.name)
def test_python_examples(page_folder, monkeypatch, page):
    monkeypatch.chdir(page_folder(page))
    text = "\n".join(python_blocks(page))
    parser = doctest.DocTestParser()
    runner = doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE
                                   | doctest.ELLIPSIS)
    runner.run(parser.get_doctest(text, {}, page.name, str(page), 0))
    assert runner.summarize(verbose=False).failed == 0


def test_pages_link_only_to_files_that_exist():
    missing = []
    for page in PAGES:
        for target in re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", page.read_text()):
            if "://" in target or (page.parent / target).exists():
                continue
            missing.append(f"{page.name} -> {target}")
    assert missing == []

