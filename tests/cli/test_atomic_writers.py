"""Every writer of issue 15, section 7b, under a file-size limit: no truncated file.

The issue found that with a file-size limit (``ulimit -f``) each writer left a truncated
output. Each command below runs in a child process whose files may not grow past 300
bytes, an output too small for any of them. The command must fail with exit status 1
and a message naming the output, leave an existing output as it was, and leave no
temporary file behind.
"""

from __future__ import annotations

import resource
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
LIMIT = 300  # bytes; every output below is larger

# (arguments, the output); the output exists beforehand unless it is a --program
CASES = [
    (["run", "appendix_b_circle.avail", "--json", "out.json"], "out.json"),
    (["run", "appendix_b_circle.avail", "--report", "out.txt"], "out.txt"),
    (["run", "appendix_b_circle.avail", "--trace", "out.jsonl"], "out.jsonl"),
    (["fit", "circle", "c.csv", "--csv", "out.csv"], "out.csv"),
    (["fit", "circle", "c.csv", "--plot", "out.png"], "out.png"),
    (["fit", "circle", "c.csv", "--tolerance", "0.1", "--qif", "out.qif"], "out.qif"),
    (["inspect", "d.toml", "--lot", "50", "--report", "out.txt"], "out.txt"),
    (["plan-inspection", "d.toml", "--runs", "20", "--program", "new.avail"], "new.avail"),
    (["simulate-admsys", "-o", "out.csv"], "out.csv"),
]


def _limit() -> None:
    resource.setrlimit(resource.RLIMIT_FSIZE, (LIMIT, LIMIT))


@pytest.mark.slow
@pytest.mark.parametrize(("args", "output"), CASES,
                         ids=[" ".join(a[:1] + a[-2:-1]) for a, _ in CASES])
def test_a_write_that_fails_leaves_no_partial_file(tmp_path, args, output):
    for name in ("appendix_b_circle.avail", "appendix_b_circle.toml"):
        shutil.copy(ROOT / "programs" / name, tmp_path)
    shutil.copy(ROOT / "datasets" / "nist" / "nist_l2_circle2d_cir2d01.csv",
                tmp_path / "c.csv")
    shutil.copy(ROOT / "datasets" / "designs" / "cast_bore.toml", tmp_path / "d.toml")
    target = tmp_path / output
    before = b"an earlier report\n"
    if not output.startswith("new"):
        target.write_bytes(before)
    files = sorted(p.name for p in tmp_path.iterdir())
    proc = subprocess.run([sys.executable, "-m", "gmpc", *args], cwd=tmp_path,
                          preexec_fn=_limit, capture_output=True, text=True,
                          # No bytecode and no numba cache: Python would write them
                          # truncated under the limit, numba would fail on a fresh clone.
                          env={"PATH": "/usr/bin:/bin", "MPLBACKEND": "Agg",
                               "PYTHONDONTWRITEBYTECODE": "1", "NUMBA_DISABLE_JIT": "1",
                               "MPLCONFIGDIR": str(tmp_path / ".mpl"),
                               "PYTHONPATH": str(ROOT)}, timeout=300)
    assert proc.returncode == 1, proc.stderr
    assert f"Error: {output}: File too large" in proc.stderr
    if output.startswith("new"):
        assert not target.exists()
    else:
        assert target.read_bytes() == before
    left = sorted(p.name for p in tmp_path.iterdir() if p.name != ".mpl")
    # a --program's sidecar is written after the program, so it is never reached
    assert left == files, "a temporary or partial file was left behind"
