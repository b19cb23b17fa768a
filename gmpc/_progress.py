"""One progress bar for long work: Monte Carlo studies, long programs, big benchmarks.

The bar is a single line on stderr, redrawn at most ten times a second. By default it
appears only when stderr is a terminal and the work is projected to take more than
about three seconds, so pipes, log files and tests stay quiet.
"""

from __future__ import annotations

import sys
import time
from typing import IO

__all__ = ["Progress"]

# Below these the bar stays hidden unless forced: short work needs no bar.
_MIN_SPENT = 0.5
_MIN_PROJECTED = 3.0
_REDRAW = 0.1
_WIDTH = 30


class Progress:
    """A one-line progress bar: ``label  done/total [####....]  12 s left``.

    Parameters
    ----------
    total : int or None
        Units of work (runs, trials, statements, ...); at least 1. None when the
        total is not known in advance (a part program's steps): the line then shows
        the count and the elapsed time, once the work has lasted about three seconds.
    label : str
        What is counted, shown at the start of the line.
    enabled : bool or None
        True forces the bar, False silences it, None (the default) shows it only on a
        terminal and only for work projected to last more than about three seconds.
    stream : file-like, optional
        Where to draw (default ``sys.stderr``).

    Examples
    --------
    >>> with Progress(100, "Monte Carlo", enabled=False) as bar:
    ...     for i in range(100):
    ...         bar.update(i + 1)
    """

    def __init__(self, total: int | None, label: str = "progress", *,
                 enabled: bool | None = None, stream: IO[str] | None = None) -> None:
        self.total = None if total is None else max(int(total), 1)
        self.label = label
        self.stream = sys.stderr if stream is None else stream
        if enabled is None:
            self.allowed = bool(getattr(self.stream, "isatty", lambda: False)())
            self.forced = False
        else:
            self.allowed = self.forced = bool(enabled)
        self.shown = False
        self.t0 = time.perf_counter()
        self.last = 0.0

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def update(self, done: int) -> None:
        """Record that `done` units of the total are finished."""
        if not self.allowed or done <= 0:
            return
        now = time.perf_counter()
        spent = now - self.t0
        if self.total is None:
            if not self.shown and not self.forced and spent < _MIN_PROJECTED:
                return
            self.shown = True
            if now - self.last < _REDRAW:
                return
            self.last = now
            self.stream.write(f"\r{self.label} {done} ... {spent:5.0f} s")
            self.stream.flush()
            return
        if not self.shown:
            projected = spent / done * self.total
            if not self.forced and (spent < _MIN_SPENT or projected < _MIN_PROJECTED):
                return
            self.shown = True
        if now - self.last < _REDRAW and done < self.total:
            return
        self.last = now
        fill = int(_WIDTH * min(done, self.total) / self.total)
        left = spent / done * max(self.total - done, 0)
        self.stream.write(f"\r{self.label} {done:>{len(str(self.total))}}/{self.total} "
                          f"[{'#' * fill}{'.' * (_WIDTH - fill)}] {left:5.0f} s left")
        self.stream.flush()

    def close(self) -> None:
        """End the line if the bar was drawn."""
        if self.shown:
            self.stream.write("\n")
            self.stream.flush()
            self.shown = False
