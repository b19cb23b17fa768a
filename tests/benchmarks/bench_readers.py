"""Reading point files: gmpc.io.read_points against numpy.loadtxt on the same files.

Goal (issue 15, section 2): 1e6 rows read in under 1 s. Each file holds 1e6 points of
three coordinates with 6 decimals (about 1 um resolution at 500 mm), written in a
dialect CMMs and spreadsheets use; gmpc finds the dialect from the content, the
baseline is told it. Every timed row asserts that the values read are the values
written (to their 6 decimals) and that the shape is (1e6, 3).

Run: ``python tests/benchmarks/bench_readers.py``
"""

from __future__ import annotations

import io
import os
import sys
import tempfile
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from gmpc.io import read_points, read_table  # noqa: E402
from tests.benchmarks._report import (  # noqa: E402
    machine_line,
    markdown_table,
    median_time,
    write_section,
)

N = 1_000_000
DIALECTS = {
    "comma, header": (",", ".", "x,y,z\n"),
    "tab, no header": ("\t", ".", ""),
    "semicolon, decimal comma, preamble": (";", ",", "Part: bore\nUnit: mm\nX;Y;Z\n"),
    "white space, comments": (" ", ".", "# exported 2026-12-16\n# x y z\n"),
}


def _write(folder: Path, name: str, pts: np.ndarray, delim: str, decimal: str,
           head: str) -> Path:
    buf = io.StringIO()
    np.savetxt(buf, pts, fmt="%.6f", delimiter=delim)
    body = buf.getvalue()
    if decimal == ",":
        body = body.replace(".", ",")
    path = folder / f"{name.split(',')[0]}.csv"  # a .csv name whatever the dialect
    path.write_text(head + body)
    return path


def _baseline(path: Path, delim: str, decimal: str, skip: int):
    def read():
        if decimal == ",":
            text = path.read_text().replace(",", ".")
            return np.loadtxt(io.StringIO(text), delimiter=delim, skiprows=skip)
        return np.loadtxt(path, delimiter=None if delim == " " else delim, skiprows=skip)
    return read


def main() -> None:
    rng = np.random.default_rng(15)
    pts = np.round(rng.uniform(-500, 500, size=(N, 3)), 6)
    rows = []
    load = os.getloadavg()[0]
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        for name, (delim, decimal, head) in DIALECTS.items():
            path = _write(folder, name, pts, delim, decimal, head)
            got = read_points(path)
            assert got.shape == (N, 3)
            np.testing.assert_array_equal(got, pts)  # the 6 decimals, read exactly back
            skip = head.count("\n") if not head.startswith("#") else 0
            base = _baseline(path, delim, decimal, skip)
            np.testing.assert_array_equal(base(), pts)
            t_gmpc = median_time(lambda p=path: read_points(p), repeat=5, min_time=0.0)
            t_base = median_time(base, repeat=5, min_time=0.0)
            table = read_table(path)
            np.testing.assert_array_equal(table.column(table.names[1]), pts[:, 1])
            t_table = median_time(lambda p=path, c=table.names[1]: read_table(p).column(c),
                                  repeat=5, min_time=0.0)
            size = path.stat().st_size / 1e6
            rows.append([name, f"{size:.0f}", f"{t_gmpc:.2f}", f"{t_table:.2f}",
                         f"{t_base:.2f}", f"{t_gmpc / t_base:.2f}x",
                         "yes" if max(t_gmpc, t_table) < 1.0 else "no"])
            print(name, f"gmpc {t_gmpc:.3f} s, loadtxt {t_base:.3f} s", flush=True)
    body = f"""## Reading point files (`gmpc.io.read_points`)

`tests/benchmarks/bench_readers.py`. 1e6 points of three coordinates with 6 decimals,
each file under a `.csv` name whatever its dialect; gmpc sniffs the dialect (delimiter,
decimal mark, header, preamble) from the content, numpy's `loadtxt` is told it (and, for
decimal commas, given the text with commas replaced). Every row asserts that both read
back exactly the values written. "Table, one column" is `read_table(path).column(name)`,
what `gmpc stats`, `accept --column`, `tolerance-interval` and `capability` read.
Medians of 5 reads.

{markdown_table(["dialect", "file (MB)", "gmpc points (s)", "gmpc table, one column (s)",
                 "numpy.loadtxt (s)", "points / loadtxt", "under 1 s"], rows)}

Goal (issue 15): 1e6 rows in under 1 s. Measured on {machine_line()}, load average
{load:.1f} at the start; the machine is shared, so read the ratios. gmpc sniffs the
first 200 lines, hands the body to pandas' C parser (`read_csv`, `engine="c"`, exact
float64) with the dialect found, and falls back to its line-by-line reader only to
name a bad line. Tables go the same way: their columns of numbers are parsed to
float64 and their text columns kept as text.
"""
    write_section("readers", body)


if __name__ == "__main__":
    main()
