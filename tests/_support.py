"""Helpers shared by the tests: repository paths and dataset loaders."""

from __future__ import annotations

import csv
import re
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
DATASETS = ROOT / "datasets"
PROGRAMS = ROOT / "programs"
DOCS = ROOT / "docs"


def load_csv(path: Path) -> tuple[list[str], np.ndarray]:
    """Header and numeric rows of a '#'-commented CSV file."""
    lines = [ln for ln in path.read_text().splitlines() if ln and not ln.startswith("#")]
    rows = list(csv.reader(lines))
    return rows[0], np.array([[float(v) for v in r] for r in rows[1:]])


def nist_reference(path: Path) -> dict[str, np.ndarray | float]:
    """Parse the '# reference:' line of a NIST set into its numbers."""
    line = next(ln for ln in path.read_text().splitlines() if ln.startswith("# reference:"))
    body = line.split(":", 2)[2]
    groups = {}
    for key in ("centre", "point on plane", "point on line", "unit normal",
                "direction cosines", "plane normal", "diameter"):
        m = re.search(re.escape(key) + r"=\(?([-0-9.eE, ]+)\)?", body)
        if m:
            vals = [float(v) for v in m.group(1).split(",") if v.strip()]
            groups[key] = np.array(vals) if len(vals) > 1 else vals[0]
    return groups


def loads_numba(code: str) -> bool:
    """Whether running `code` in a fresh interpreter, with gmpc's default choice of
    compiled kernels (no GMPC_COMPILED setting), leaves numba imported."""
    import os
    import subprocess
    import sys

    probe = code + "\nimport sys\nprint('numba' in sys.modules)\n"
    env = {k: v for k, v in os.environ.items() if k != "GMPC_COMPILED"}
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                         check=True, env=env)
    return out.stdout.strip() == "True"
