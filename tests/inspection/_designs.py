"""Design files and dicts shared by the inspection tests."""

from __future__ import annotations

import copy
import functools
import tomllib
from pathlib import Path

from gmpc.inspection import design_from_dict, plan_inspection

HERE = Path(__file__).parent
ROOT = HERE.parent.parent
QUICK = HERE / "designs" / "quick_bore.toml"
CAST = ROOT / "datasets" / "designs" / "cast_bore.toml"
BLOCK = ROOT / "datasets" / "designs" / "thesis_block.toml"


def quick_dict() -> dict:
    """A fresh copy of the quick bore design, for edits."""
    return copy.deepcopy(_quick())


@functools.cache
def _quick() -> dict:
    return tomllib.loads(QUICK.read_text())


@functools.cache
def quick_plan(runs: int = 20):
    """The quick bore's plan (computed once per test session)."""
    return plan_inspection(design_from_dict(quick_dict(), path=QUICK), runs=runs)


def perfect_dict() -> dict:
    """The quick bore with no noise, no scatter and no process deviations."""
    d = quick_dict()
    d["probe"]["noise"] = 0.0
    d["probe"]["manual_scatter"] = 0.0
    d["process"] = {"defect_rate": 0.0}
    d["reliability"] = {"detection_probability": 0.9}
    d["inspect"][0]["points"] = 7
    return d
