"""The worked examples in docs/planning.md, statistics.md and thesis-statistics.md are true.

Every ``$ gmpc ...`` line of a console block is run and its output compared exactly with
the lines that follow it; every Python block is run as a doctest. Both run from the
repository root, where the examples' relative paths point.
"""

from __future__ import annotations

import doctest
import re
import shlex

import pytest
from click.testing import CliRunner

from gmpc.cli import cli

from .._support import DOCS, ROOT

PAGES = ["planning.md", "statistics.md", "thesis-statistics.md"]


def console_examples(page: str):
    text = (DOCS / page).read_text()
    for block in re.findall(r"```console\n(.*?)```", text, re.S):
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


CASES = [(page, cmd, out) for page in PAGES for cmd, out in console_examples(page)]


def test_pages_have_examples():
    assert {page for page, _, _ in CASES} == set(PAGES)
    assert len(CASES) >= 20


@pytest.mark.parametrize("page,command,expected", CASES,
                         ids=[f"{p}:{c[:60]}" for p, c, _ in CASES])
def test_console_example(monkeypatch, page, command, expected):
    monkeypatch.chdir(ROOT)
    argv = shlex.split(command)
    assert argv[0] == "gmpc"
    result = CliRunner().invoke(cli, argv[1:])
    assert result.exit_code == 0, result.output
    assert result.output.rstrip("\n") == expected


@pytest.mark.parametrize("page", PAGES)
def test_python_examples(monkeypatch, page):
    monkeypatch.chdir(ROOT)
    text = (DOCS / page).read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert blocks
    # a page reads top to bottom: its blocks share one session
    test = doctest.DocTestParser().get_doctest("\n".join(blocks), {}, page, page, 0)
    runner = doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE)
    runner.run(test)
    assert runner.summarize(verbose=False).failed == 0
