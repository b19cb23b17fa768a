"""Benchmark support: timing with medians, and writing tables into docs/benchmarks.md.

Benchmarks are scripts, not tests (pytest does not collect ``bench_*.py``). Each one
measures its baseline in the same run, reports medians and ratios, and replaces its own
section of ``docs/benchmarks.md``, delimited by ``<!-- bench:NAME -->`` markers.
"""

from __future__ import annotations

import os
import platform
import re
import statistics
import time
from collections.abc import Callable
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DOC = ROOT / "docs" / "benchmarks.md"


def median_time(func: Callable[[], object], *, repeat: int = 5, min_time: float = 0.2,
                warmup: int = 1) -> float:
    """Median wall time of one call, in seconds.

    Each sample runs `func` as many times as fit in `min_time` (at least once), so
    fast calls are not dominated by timer resolution.
    """
    for _ in range(warmup):
        func()
    t0 = time.perf_counter()
    func()
    once = max(time.perf_counter() - t0, 1e-9)
    loops = max(1, int(min_time / once))
    samples = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(loops):
            func()
        samples.append((time.perf_counter() - t0) / loops)
    return statistics.median(samples)


def progress(items, label: str):
    """Iterate over `items` with gmpc's progress bar on stderr (terminals only)."""
    from gmpc._progress import Progress

    items = list(items)
    with Progress(len(items), label) as bar:
        for i, item in enumerate(items):
            yield item
            bar.update(i + 1)


def machine_line() -> str:
    """One line describing where the numbers were measured."""
    return (f"{platform.machine()}, {os.cpu_count()} cores, Python "
            f"{platform.python_version()}, {platform.system()} {platform.release()}")


def markdown_table(header: list[str], rows: list[list[object]]) -> str:
    """A GitHub-flavoured markdown table."""
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(out)


def write_section(name: str, body: str) -> None:
    """Replace (or append) the section `name` of docs/benchmarks.md."""
    start, end = f"<!-- bench:{name} -->", f"<!-- /bench:{name} -->"
    text = DOC.read_text() if DOC.exists() else "# Benchmarks\n"
    block = f"{start}\n{body.strip()}\n{end}"
    pattern = re.compile(re.escape(start) + r".*?" + re.escape(end), re.S)
    if pattern.search(text):
        text = pattern.sub(lambda _: block, text)
    else:
        text = text.rstrip() + "\n\n" + block + "\n"
    DOC.write_text(text)
