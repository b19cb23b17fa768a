"""The Python examples of docs/form-evaluation.md run and print what the page says."""

from __future__ import annotations

import doctest
import re

from .._support import DOCS


def test_form_evaluation_examples():
    text = (DOCS / "form-evaluation.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert len(blocks) >= 3
    # One namespace for the whole page, as a reader would type it.
    test = doctest.DocTestParser().get_doctest("\n".join(blocks), {}, "form-evaluation.md",
                                               "form-evaluation.md", 0)
    runner = doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE)
    runner.run(test)
    assert runner.summarize(verbose=False).failed == 0
