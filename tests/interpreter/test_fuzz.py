"""Mutated programs: whatever the text, the interpreter reports diagnostics or a
located ProgramError, and never lets another exception escape."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from gmpc.errors import ProgramError
from gmpc.interpreter import check, parse, run_program

from ._machines import BlockMachine, BoreMachine
from ._mutate import mutate

ROOT = Path(__file__).resolve().parents[2]
_CHARS = list("{}!,;/-.[]=09E \n") + ["SC1", "LOOP", "DONE/;", "ENDOF/LOOP;", "-1", "1E999"]


def _mutate(text: str, rng: np.random.Generator) -> str:
    return mutate(text, rng, _CHARS)


def _seeds():
    return [
        ("appendix_a_rectangle.avail", lambda: BlockMachine(),
         {"WID.SC2": 3.5, "LEN.SC2": 5.0}),
        ("appendix_b_circle.avail", lambda: BoreMachine(centre=(3.0, 3.0), radius=1.52),
         {"THETA.SC2": 199.6, "ZONE.SC1": 0.2}),
    ]


@pytest.mark.parametrize("name, machine, answers", _seeds(), ids=["appendix_a", "appendix_b"])
def test_mutants_never_escape_as_unexpected_exceptions(name, machine, answers):
    text = (ROOT / "programs" / name).read_text()
    rng = np.random.default_rng(20261214)
    outcomes = {"diagnosed": 0, "ran": 0, "stopped": 0}
    for _ in range(80):
        mutant = _mutate(text, rng)
        diags = check(mutant, path="mutant.avail")
        if any(d.severity == "error" for d in diags):
            outcomes["diagnosed"] += 1
            d = next(d for d in diags if d.severity == "error")
            assert d.line >= 1 and d.column >= 1 and d.code.startswith("E")
            continue
        try:
            run_program(parse(mutant), machine(), answers=answers, max_steps=4000)
            outcomes["ran"] += 1
        except ProgramError as err:
            assert err.line is not None and err.code.startswith("E")
            outcomes["stopped"] += 1
    # The mutants exercise both the binder's and the executor's paths.
    assert outcomes["diagnosed"] > 0 and outcomes["ran"] + outcomes["stopped"] > 0, outcomes
