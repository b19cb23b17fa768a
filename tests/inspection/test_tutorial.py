"""docs/tutorial-gmpc.md walks every step (tests/test_docs.py runs its commands)."""

from __future__ import annotations

from .._support import DOCS
from ..test_docs import console_examples


def test_the_tutorial_shows_every_step():
    commands = [c.split()[1] for c, _ in console_examples(DOCS / "tutorial-gmpc.md")]
    assert commands.count("plan-inspection") == 2 and commands.count("inspect") == 2
    assert {"check", "run"} <= set(commands)


def test_the_pages_are_linked_from_the_guide():
    index = (DOCS / "index.md").read_text()
    assert "(design-file.md)" in index and "(tutorial-gmpc.md)" in index
