"""Task-specific uncertainty by simulation, in the spirit of ISO/TS 15530-4.

A *task* is a measurement: it drives a machine and returns results. Repeating it with
every error source resampled (probe noise, roughness, operator hits, and any run-file
value written as a distribution or as ``"random"``) gives the distribution of each
result; its standard deviation is the task's standard uncertainty.
"""

from __future__ import annotations

import dataclasses
import math
import numbers
import time
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from .._progress import Progress
from .._results import Result, result
from .._validation import check_int, check_open_unit
from ..errors import InvalidInputError
from ._setup import Setup, load_setup, setup_from_dict

__all__ = ["monte_carlo", "MonteCarloResult"]


@result
class MonteCarloResult(Result):
    """The distributions of a task's results over repeated simulated runs.

    Attributes
    ----------
    runs : int
        Number of runs.
    samples : dict of str to numpy.ndarray
        Each result's values, one row per run (read-only).
    seed : int or None
        Entropy of the root seed; passing it as `rng` repeats the study.
    seconds : float
        Wall time of the study.
    """

    runs: int
    samples: dict = dataclasses.field(default_factory=dict, repr=False,
                                      metadata={"dict": False})
    seed: int | None = None
    seconds: float = 0.0

    _extra_dict = ("summary",)

    @property
    def names(self) -> tuple[str, ...]:
        """The result names, in the order the task returned them."""
        return tuple(self.samples)

    def _get(self, name: str) -> np.ndarray:
        if name not in self.samples:
            listed = ", ".join(repr(n) for n in self.samples)
            raise InvalidInputError(f"name ({name!r}) must be one of the task's results: "
                                    f"{listed}.")
        return self.samples[name]

    def mean(self, name: str) -> Any:
        """Mean of a result over the runs."""
        return _scalar(np.mean(self._get(name), axis=0))

    def uncertainty(self, name: str) -> Any:
        """Standard uncertainty of a result: its standard deviation over the runs."""
        x = self._get(name)
        if len(x) < 2:
            raise InvalidInputError("a standard uncertainty needs at least 2 runs, got 1.")
        return _scalar(np.std(x, axis=0, ddof=1))

    def interval(self, name: str, level: float = 0.95) -> tuple[Any, Any]:
        """The probabilistically symmetric coverage interval at `level`."""
        p = check_open_unit(level, name="level")
        x = self._get(name)
        lo, hi = np.quantile(x, [(1 - p) / 2, (1 + p) / 2], axis=0)
        return _scalar(lo), _scalar(hi)

    @property
    def summary(self) -> dict[str, dict[str, Any]]:
        """Per result: mean, standard uncertainty, 95 % interval and more.

        ``mean_se`` is the standard error of the mean, u / sqrt(runs), and
        ``uncertainty_se`` the Monte Carlo standard error of the uncertainty itself,
        u / sqrt(2 (runs - 1)).
        """
        out = {}
        for name in self.samples:
            entry: dict[str, Any] = {"mean": self.mean(name)}
            if self.runs >= 2:
                u = self.uncertainty(name)
                entry["uncertainty"] = u
                entry["mean_se"] = _scalar(np.asarray(u) / math.sqrt(self.runs))
                entry["uncertainty_se"] = _scalar(np.asarray(u) / math.sqrt(2 * (self.runs - 1)))
                entry["low95"], entry["high95"] = self.interval(name, 0.95)
            out[name] = entry
        return out


def _scalar(x: np.ndarray) -> Any:
    x = np.asarray(x)
    return float(x) if x.ndim == 0 else x


def monte_carlo(task: Callable[[Any], Any], *, runs: int = 100,
                rng: int | np.random.Generator | None = None,
                setup: Setup | dict | str | Path | None = None,
                progress: bool | None = None) -> MonteCarloResult:
    """Repeat a measurement task with resampled errors.

    Parameters
    ----------
    task : callable
        With `setup`, called as ``task(s)`` with a freshly resampled
        :class:`Setup` per run (drive ``s.machine``). Without it, called as
        ``task(generator)`` with an independent ``numpy.random.Generator`` per run.
        It returns a number, a mapping of names to numbers or arrays (nested
        mappings are flattened with dots), or a result object (its numeric fields).
    runs : int
        Number of runs (at least 1).
    rng : int, numpy.random.Generator or None
        Root of the per-run seeds: the same value repeats the study.
    setup : Setup, dict, str or pathlib.Path, optional
        The set-up to resample: a Setup, a parsed run file, or a run file's path.
    progress : bool or None
        Show a progress bar on stderr. None shows it only on a terminal, and only
        when the study is projected to take more than about three seconds.

    Returns
    -------
    MonteCarloResult

    Examples
    --------
    >>> import gmpc.simulator as sim
    >>> data = {"units": "mm", "probe": {"radius": 1.0, "noise": 0.001},
    ...         "features": [{"name": "p", "type": "plane", "size": [50, 50]}]}
    >>> def task(s):
    ...     return s.machine.probe([0, 0, 0], [0, 0, -1], 1.0).point[2]
    >>> mc = sim.monte_carlo(task, runs=400, rng=1, setup=data)
    >>> round(mc.uncertainty("value"), 4)
    0.001
    """
    runs = check_int(runs, name="runs", minimum=1)
    if not callable(task):
        raise InvalidInputError(f"task must be callable, got {type(task).__name__}.")
    if isinstance(rng, np.random.Generator):
        root = np.random.SeedSequence(int(rng.integers(2**63)))
    elif rng is None or (isinstance(rng, numbers.Integral) and not isinstance(rng, bool)):
        root = np.random.SeedSequence(None if rng is None else int(rng))
    else:
        raise InvalidInputError(f"rng must be an int, a numpy Generator or None, got "
                                f"{type(rng).__name__}.")
    base = _as_setup(setup)
    children = root.spawn(runs)
    bar = Progress(runs, "Monte Carlo", enabled=progress)
    t0 = time.perf_counter()
    columns: dict[str, list] = {}
    shapes: dict[str, tuple] = {}
    try:
        for i, child in enumerate(children):
            try:
                value = task(base.resample(child)) if base is not None else \
                    task(np.random.default_rng(child))
            except Exception as exc:
                exc.add_note(f"in Monte Carlo run {i} of {runs}")
                raise
            flat = _flatten(value)
            if not flat:
                raise InvalidInputError(
                    f"task returned no numeric result in run {i} (got "
                    f"{type(value).__name__}); return a number, a mapping or a result.")
            if i == 0:
                for k, v in flat.items():
                    columns[k], shapes[k] = [], np.shape(v)
            elif flat.keys() != columns.keys():
                raise InvalidInputError(
                    f"task returned results {sorted(flat)} in run {i}, but "
                    f"{sorted(columns)} in run 0; every run must return the same names.")
            for k, v in flat.items():
                if np.shape(v) != shapes[k]:
                    raise InvalidInputError(
                        f"task result {k!r} has shape {np.shape(v)} in run {i} but "
                        f"{shapes[k]} in run 0.")
                if not np.all(np.isfinite(v)):
                    raise InvalidInputError(
                        f"task result {k!r} is not finite in run {i} ({v!r}).")
                columns[k].append(v)
            bar.update(i + 1)
    finally:
        bar.close()
    samples = {}
    for k, vals in columns.items():
        arr = np.array(vals, dtype=float)
        arr.setflags(write=False)
        samples[k] = arr
    return MonteCarloResult(runs=runs, samples=samples, seed=int(root.entropy),
                            seconds=time.perf_counter() - t0)


def _as_setup(setup: Any) -> Setup | None:
    if setup is None or isinstance(setup, Setup):
        return setup
    if isinstance(setup, dict):
        return setup_from_dict(setup, seed=0)
    if isinstance(setup, str | Path):
        return load_setup(setup, seed=0)
    raise InvalidInputError(f"setup must be a Setup, a dict, a path or None, got "
                            f"{type(setup).__name__}.")


def _flatten(value: Any, prefix: str = "") -> dict[str, Any]:
    if isinstance(value, Result):
        value = value.to_dict()
    name = prefix or "value"
    if isinstance(value, bool) or value is None or isinstance(value, str):
        return {}
    if isinstance(value, numbers.Real):
        return {name: float(value)}
    if isinstance(value, Mapping):
        out: dict[str, Any] = {}
        for k, v in value.items():
            out.update(_flatten(v, f"{prefix}.{k}" if prefix else str(k)))
        return out
    if isinstance(value, np.ndarray | list | tuple):
        try:
            arr = np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            return {}
        return {name: arr} if arr.size else {}
    return {}
