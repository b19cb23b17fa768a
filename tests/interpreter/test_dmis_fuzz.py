"""Mutated DMIS programs: whatever the text, the interpreter reports diagnostics or a
located ProgramError, never another exception, and every run ends well inside the time
that its step limit allows.

The default is 100 mutants of each shipped DMIS program; ``GMPC_DMIS_FUZZ=5000`` runs
5 000 of each (10 000 in all, the figure docs/dmis.md reports).
"""

from __future__ import annotations

import os
import time
from pathlib import Path

import numpy as np
import pytest

from gmpc.errors import ProgramError
from gmpc.interpreter import check, parse, run_program
from gmpc.simulator import load_setup

from ._mutate import mutate

ROOT = Path(__file__).resolve().parents[2]
N = int(os.environ.get("GMPC_DMIS_FUZZ", "100"))
MAX_STEPS = 4000
# A run of MAX_STEPS steps on the simulated CMM takes well under a second of CPU time;
# a mutant that took longer would mean that some statement escapes the step limit. CPU
# time, because the machine is shared: wall time measures the other jobs too.
MAX_SECONDS = 2.0
_TOKENS = list("(),/=$'+-*.0 \n") + [
    "F(", "FA(X)", "DAT(A)", "ENDMES", "ENDDO", "ENDIF", "ELSE", "DO/PASS,1,3",
    "MEAS/PLANE,F(DATA),3", "PTMEAS/CART,0,0,0,0,0,1", "-1", "1E999", ".GT.", "**",
    "JUMPTO/(X)", "(X)", "DECL/LOCAL,INTGR,Q", "GOTO/0,0,-1000", "$$", "ENDFIL",
    "OUTPUT/TA(POS1)", "T(", "MODE/MAN", "PRCOMP/OFF", "UNITS/INCH,ANGRAD"]


def fuzz(name: str, n: int, seed: int) -> dict:
    text = (ROOT / "programs" / name).read_text()
    setup = load_setup((ROOT / "programs" / name).with_suffix(".toml"))
    # One run of the program itself first: the first probe imports scipy.optimize, which
    # is no cost of any mutant.
    run_program(parse(text, dialect="dmis"), setup.machine, device_files=False)
    rng = np.random.default_rng(seed)
    outcomes = {"diagnosed": 0, "ran": 0, "stopped": 0, "slowest": 0.0}
    for _ in range(n):
        mutant = mutate(text, rng, _TOKENS)
        diags = check(mutant, path="mutant.dmi", dialect="dmis")
        if any(d.severity == "error" for d in diags):
            outcomes["diagnosed"] += 1
            d = next(d for d in diags if d.severity == "error")
            assert d.line >= 1 and d.column >= 1 and d.code.startswith("E"), d
            continue
        start = time.process_time()
        try:
            run_program(parse(mutant, dialect="dmis"), setup.machine, max_steps=MAX_STEPS,
                        device_files=False)
            outcomes["ran"] += 1
        except ProgramError as err:
            assert err.line is not None and err.code.startswith("E"), err
            outcomes["stopped"] += 1
        outcomes["slowest"] = max(outcomes["slowest"], time.process_time() - start)
    return outcomes


@pytest.mark.parametrize("name, seed", [("prismatic_block.dmi", 20261216),
                                        ("appendix_a_rectangle.dmi", 16)],
                         ids=["block", "appendix_a"])
def test_dmis_mutants_never_escape_and_never_overrun(name, seed):
    out = fuzz(name, N, seed)
    assert out["diagnosed"] > 0 and out["ran"] + out["stopped"] > 0, out
    assert out["slowest"] < MAX_SECONDS, out
