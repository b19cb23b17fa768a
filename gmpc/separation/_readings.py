"""Three-probe readings: the in-memory form, and the CSV format of ``gmpc separate``.

CSV columns (a header row is required; ``#`` comments are allowed)::

    run, direction, position, SA, SB, SC[, setup]

``run`` is any label (one per run), ``direction`` is ``forward`` or ``backward``,
``position`` runs 1..N along the part (sensor B on profile point ``position``),
``SA``, ``SB``, ``SC`` are the readings (um) and the optional ``setup`` is ``normal``
or ``reversed``. Rows may come in any order; each run must hold every position once.
"""

from __future__ import annotations

import csv
import io
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from .._results import Result, result
from .._validation import check_option
from ..errors import InvalidInputError

__all__ = ["ThreeProbeReadings", "make_readings", "read_readings", "write_readings",
           "as_reading_array", "readings_csv"]

_DIRECTIONS = ("forward", "backward")
_SETUPS = ("normal", "reversed")
_REQUIRED = ("run", "direction", "position", "SA", "SB", "SC")


@result
class ThreeProbeReadings(Result):
    """Readings of sensors A, B, C over M runs of N positions.

    Attributes
    ----------
    values : numpy.ndarray
        Shape (M, N, 3): S_A, S_B, S_C at each run and position, in the order of the
        positions along the part (not the order in which they were visited).
    setup : tuple of str
        ``"normal"`` or ``"reversed"`` per run.
    direction : tuple of str
        ``"forward"`` or ``"backward"`` per run. The model does not depend on it (each
        run has its own robot error); it is kept for reports.
    runs : tuple of str
        The run labels.
    """

    values: np.ndarray
    setup: tuple[str, ...]
    direction: tuple[str, ...]
    runs: tuple[str, ...]

    @property
    def n_runs(self) -> int:
        """M."""
        return int(self.values.shape[0])

    @property
    def n_positions(self) -> int:
        """N."""
        return int(self.values.shape[1])


def as_reading_array(readings: Any, *, name: str = "readings") -> np.ndarray:
    """Readings as a finite float array of shape (M, N, 3); (N, 3) means one run."""
    if isinstance(readings, ThreeProbeReadings):
        return np.array(readings.values, dtype=float)
    try:
        arr = np.array(readings, dtype=np.float64)
    except (TypeError, ValueError):
        raise InvalidInputError(
            f"{name} must be an array of numbers of shape (M, N, 3), got "
            f"{type(readings).__name__}."
        ) from None
    if arr.ndim == 2:
        arr = arr[None]
    if arr.ndim != 3 or arr.shape[2] != 3 or arr.shape[1] < 1 or arr.shape[0] < 1:
        raise InvalidInputError(
            f"{name} must have shape (M, N, 3) (runs, positions, sensors A B C), got "
            f"{tuple(np.shape(readings))}."
        )
    bad = ~np.isfinite(arr)
    if bad.any():
        j, i, q = (int(v) for v in np.argwhere(bad)[0])
        raise InvalidInputError(
            f"{name} must be finite, but run {j + 1}, position {i + 1}, sensor "
            f"{'ABC'[q]} is {float(arr[j, i, q])}."
        )
    return arr


def make_readings(values: Any, *, setup: Sequence[str] | None = None,
                  direction: Sequence[str] | None = None,
                  runs: Sequence[str] | None = None) -> ThreeProbeReadings:
    """Build :class:`ThreeProbeReadings` from an (M, N, 3) array, checking every field."""
    arr = as_reading_array(values, name="values")
    m = arr.shape[0]

    def per_run(seq, label, choices, default):
        if seq is None:
            return (default,) * m
        seq = list(seq)
        if len(seq) != m:
            raise InvalidInputError(f"{label} must give one value per run ({m}), "
                                    f"got {len(seq)}.")
        return tuple(check_option(v, name=label, choices=choices) for v in seq)

    labels = tuple(str(r) for r in runs) if runs is not None else tuple(
        str(j + 1) for j in range(m))
    if len(labels) != m:
        raise InvalidInputError(f"runs must give one label per run ({m}), got {len(labels)}.")
    return ThreeProbeReadings(
        values=arr,
        setup=per_run(setup, "setup", _SETUPS, "normal"),
        direction=per_run(direction, "direction", _DIRECTIONS, "forward"),
        runs=labels,
    )


def read_readings(path: str | os.PathLike[str]) -> ThreeProbeReadings:
    """Read three-probe readings from a CSV file (see the module docstring for columns).

    Raises
    ------
    InvalidInputError
        For a missing column, a bad cell, a position outside 1..N, a repeated or missing
        position, runs of different lengths or a run whose direction or set-up changes;
        the message names the file and, where there is one, the line.
    """
    from ..io import read_table

    table = read_table(path)
    names = {n.lower(): n for n in table.names}
    missing = [c for c in _REQUIRED if c.lower() not in names]
    if missing:
        listed = ", ".join(table.names)
        raise InvalidInputError(
            f"{path}: column {missing[0]!r} not found; readings need the columns "
            f"{', '.join(_REQUIRED)} (and optionally setup), got {listed}."
        )
    if len(table) == 0:
        raise InvalidInputError(f"{path}: the file holds no readings.")
    run_cells = table.text_column(names["run"])
    dir_cells = table.text_column(names["direction"])
    set_cells = table.text_column(names["setup"]) if "setup" in names else None
    position = table.column(names["position"])
    sensors = np.column_stack([table.column(names[c.lower()]) for c in ("SA", "SB", "SC")])

    order: list[str] = []
    rows_of: dict[str, list[int]] = {}
    for r, label in enumerate(run_cells):
        label = label.strip()
        if label not in rows_of:
            order.append(label)
            rows_of[label] = []
        rows_of[label].append(r)

    def run_value(label, cells, choices, what):
        value = None
        for r in rows_of[label]:
            try:
                v = check_option(cells[r], name=what, choices=choices)
            except InvalidInputError:
                raise InvalidInputError(
                    f"{path}, line {table.lines[r]}: {what} is {cells[r]!r}; expected "
                    f"{' or '.join(choices)}."
                ) from None
            if value is None:
                value = v
            elif v != value:
                raise InvalidInputError(
                    f"{path}, line {table.lines[r]}: run {label!r} changes {what} from "
                    f"{value!r} to {v!r}; a run has one {what}."
                )
        return value

    n = None
    values = []
    directions, setups = [], []
    for label in order:
        rows = rows_of[label]
        if n is None:
            n = len(rows)
        elif len(rows) != n:
            raise InvalidInputError(
                f"{path}: run {label!r} has {len(rows)} positions but run {order[0]!r} "
                f"has {n}; every run must cover the same positions."
            )
        block = np.full((n, 3), np.nan)
        for r in rows:
            p = position[r]
            if not float(p).is_integer() or not 1 <= p <= n:
                raise InvalidInputError(
                    f"{path}, line {table.lines[r]}: position {p:g} is not an integer in "
                    f"1..{n} (the run has {n} positions)."
                )
            k = int(p) - 1
            if not np.isnan(block[k, 0]):
                raise InvalidInputError(
                    f"{path}, line {table.lines[r]}: run {label!r} repeats position {int(p)}."
                )
            block[k] = sensors[r]
        values.append(block)
        directions.append(run_value(label, dir_cells, _DIRECTIONS, "direction"))
        setups.append(run_value(label, set_cells, _SETUPS, "setup")
                      if set_cells is not None else "normal")
    return ThreeProbeReadings(values=np.array(values), setup=tuple(setups),
                              direction=tuple(directions), runs=tuple(order))


def readings_csv(readings: ThreeProbeReadings, *, digits: int = 4) -> str:
    """The CSV text of `readings`, rows in the order each run visited the positions."""
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(["run", "direction", "position", "SA", "SB", "SC", "setup"])
    n = readings.n_positions
    for j, label in enumerate(readings.runs):
        order = range(n) if readings.direction[j] == "forward" else range(n - 1, -1, -1)
        for i in order:
            writer.writerow([label, readings.direction[j], i + 1,
                             *(f"{v:.{digits}f}" for v in readings.values[j, i]),
                             readings.setup[j]])
    return out.getvalue()


def write_readings(path: str | os.PathLike[str], readings: ThreeProbeReadings, *,
                   digits: int = 4) -> None:
    """Write `readings` as CSV in the format :func:`read_readings` reads."""
    Path(path).write_text(readings_csv(readings, digits=digits))
