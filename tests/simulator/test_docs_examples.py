"""The run-file examples in docs/simulator.md are valid TOML, and full ones load."""

from __future__ import annotations

import re
import tomllib

import pytest

import gmpc.simulator as sim
from tests._support import DOCS

BLOCKS = re.findall(r"```toml\n(.*?)```", (DOCS / "simulator.md").read_text(), re.S)


def test_the_page_has_examples():
    assert len(BLOCKS) >= 8


@pytest.mark.parametrize("index", range(len(BLOCKS)))
def test_toml_examples(index):
    data = tomllib.loads(BLOCKS[index])
    if "units" in data:  # a complete run file
        setup = sim.setup_from_dict(data)
        assert setup.part.features
