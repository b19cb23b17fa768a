"""The Python examples in README.md and docs/*.md run and print what they show."""

from __future__ import annotations

import doctest
import re

import pytest

from ._support import DOCS, ROOT


def _blocks(path):
    return [b for b in re.findall(r"```python\n(.*?)```", path.read_text(), re.S)
            if ">>>" in b]


PAGES = [p for p in sorted(DOCS.glob("*.md")) + [ROOT / "README.md"] if _blocks(p)]


def test_the_guides_have_examples():
    assert {"README.md", "least-squares.md"} <= {p.name for p in PAGES}


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_python_examples(page, monkeypatch):
    monkeypatch.chdir(ROOT)
    # One doctest per page, so later examples see the names earlier ones defined.
    text = "\n".join(_blocks(page))
    parser = doctest.DocTestParser()
    runner = doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE
                                   | doctest.ELLIPSIS)
    runner.run(parser.get_doctest(text, {}, page.name, str(page), 0))
    assert runner.summarize(verbose=False).failed == 0
