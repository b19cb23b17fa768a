"""The Monte Carlo check: drop a defect at random, sample it with a layout, count finds.

The check is built from two pluggable pieces so that it can run through a simulated
CMM as well as through the ideal model here:

- a *sampler* ``sampler(rng, trials) -> hits`` gives each trial's hit positions: shape
  (trials, N) of angles in radians (circle) or positions along the line, or
  (trials, N, 2) points on the face;
- a *measure* ``measure(hits, defects, rng) -> deviations`` gives each hit's measured
  deviation into the material, shape (trials, N). The ideal measure reads the defect's
  depth (1 for a purely geometric defect) on the defect and 0 elsewhere, plus
  N(0, noise^2). :func:`per_trial` adapts a one-part-at-a-time measure.

A trial *finds* the defect when a hit on it reads more than the threshold, and *flags*
the part when any hit does (false alarms included). Each rate is compared with its
formula through a binomial confidence interval.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
import shapely

from .._results import Result, result
from .._validation import check_int, check_open_unit
from ..errors import InvalidInputError
from ._detection import (
    DETERMINISTIC,
    Spec,
    check_hits,
    check_layout,
    count_law,
    default_layout,
    hit_model,
    layout_hits,
    make_spec,
)
from ._layouts import random_face_points

__all__ = [
    "Defects",
    "SimulationComparison",
    "compare_with_simulation",
    "DetectionCheck",
    "simulate_detection",
    "per_trial",
]


@result
class Defects(Result):
    """A batch of defects dropped at random, one per trial.

    Attributes
    ----------
    feature : str
        ``"circle"``, ``"line"`` or ``"plane"``.
    location : numpy.ndarray
        Circle: the start angle of each defect's arc (radians), shape (trials,); line:
        the start of each defect, shape (trials,); plane: each defect's centre, shape
        (trials, 2).
    size : float
        Circle: the arc's angular width (radians); line: the width w; plane: the disk's
        radius or the square's half side.
    shape : str or None
        Plane: ``"disk"`` or ``"square"`` (axis-aligned).
    depth : float
        The deviation a hit on the defect reads (1 for a geometric defect).
    """

    feature: str
    location: np.ndarray
    size: float
    shape: str | None
    depth: float

    def __len__(self) -> int:
        return int(self.location.shape[0])

    def __getitem__(self, i: int) -> Defects:
        return Defects(feature=self.feature, location=self.location[i:i + 1],
                       size=self.size, shape=self.shape, depth=self.depth)

    def contains(self, hits: Any) -> np.ndarray:
        """Which hits lie on the defect.

        `hits` has shape (trials, N) (or (trials, N, 2) on a face), one row per
        defect; for a single defect (``len == 1``) it may also be (N,) or (N, 2).
        """
        h = np.asarray(hits, dtype=np.float64)
        batch_ndim = 3 if self.feature == "plane" else 2
        loc = self.location if h.ndim == batch_ndim else self.location[0]
        if h.ndim == batch_ndim:
            loc = loc[:, None]
        if self.feature == "circle":
            return np.mod(h - loc, 2.0 * math.pi) < self.size
        if self.feature == "line":
            return (h >= loc) & (h <= loc + self.size)
        d = h - loc
        if self.shape == "square":
            return (np.abs(d[..., 0]) <= self.size) & (np.abs(d[..., 1]) <= self.size)
        return np.hypot(d[..., 0], d[..., 1]) <= self.size


def _drop(spec: Spec, trials: int, rng: np.random.Generator, depth: float) -> Defects:
    if spec.feature == "circle":
        return Defects(feature="circle", location=rng.random(trials) * 2.0 * math.pi,
                       size=math.radians(spec.cone_angle), shape=None, depth=depth)
    if spec.feature == "line":
        top = spec.length - spec.defect_width
        return Defects(feature="line", location=rng.random(trials) * top,
                       size=spec.defect_width, shape=None, depth=depth)
    # plane: centres uniform where the true disk or square lies wholly on the face,
    # tested directly (not through the eroded polygon the formula uses)
    face = spec.face
    if spec.defect_shape == "disk":
        size = math.sqrt(spec.defect_area / math.pi)
    else:
        size = math.sqrt(spec.defect_area) / 2.0
    x0, y0, x1, y1 = face.bounds
    lo, span = np.array([x0, y0]), np.array([x1 - x0, y1 - y0])
    fill = spec.placements.area / float(span[0] * span[1])
    out = np.empty((0, 2))
    while out.shape[0] < trials:
        c = lo + span * rng.random((int(1.3 * (trials - out.shape[0]) / fill) + 64, 2))
        if spec.defect_shape == "disk":
            ok = shapely.contains_xy(face, c[:, 0], c[:, 1])
            ok[ok] = shapely.distance(face.boundary, shapely.points(c[ok])) >= size
        else:
            ok = shapely.contains(face, shapely.box(c[:, 0] - size, c[:, 1] - size,
                                                    c[:, 0] + size, c[:, 1] + size))
        out = np.vstack([out, c[ok]])
    return Defects(feature="plane", location=out[:trials], size=size,
                   shape=spec.defect_shape, depth=depth)


def _default_sampler(spec: Spec, layout: str | None, n: int,
                     hits: np.ndarray | None) -> Callable[[np.random.Generator, int], Any]:
    if hits is not None or layout in DETERMINISTIC[spec.feature]:
        fixed = hits if hits is not None else layout_hits(spec, layout, n)
        return lambda rng, trials: np.broadcast_to(fixed, (trials, *fixed.shape))
    k = np.arange(n)
    if spec.feature == "plane":  # random on the face
        def face_sampler(rng, trials):
            pts = random_face_points(spec.face, trials * n, rng=rng)
            return pts.reshape(trials, n, 2)
        return face_sampler
    scale = 2.0 * math.pi if spec.feature == "circle" else spec.length
    if layout == "jittered":
        return lambda rng, trials: scale * (k + rng.random((trials, n))) / n
    return lambda rng, trials: scale * rng.random((trials, n))


def _ideal_measure(noise: float):
    def measure(hits, defects: Defects, rng: np.random.Generator) -> np.ndarray:
        dev = defects.depth * defects.contains(hits).astype(np.float64)
        if noise > 0:
            dev = dev + noise * rng.standard_normal(dev.shape)
        return dev
    return measure


def per_trial(func: Callable[[np.ndarray, Defects, np.random.Generator], Any], *,
              progress: bool | None = None):
    """Adapt a one-part measure ``func(hits, defect, rng) -> deviations`` to batches.

    `hits` is one trial's hit positions, `defect` a one-defect :class:`Defects`, and
    the result one deviation per hit. One part at a time can be slow (for example
    through a simulated CMM), so a progress bar counts the trials on stderr:
    `progress` None shows it only on a terminal for work longer than a few seconds,
    True forces it and False silences it.
    """
    from .._progress import Progress

    def measure(hits, defects: Defects, rng: np.random.Generator) -> np.ndarray:
        rows = []
        with Progress(len(defects), "Monte Carlo trials", enabled=progress) as bar:
            for i in range(len(defects)):
                rows.append(np.asarray(func(hits[i], defects[i], rng), dtype=np.float64))
                bar.update(i + 1)
        return np.stack(rows)
    return measure


@result
class SimulationComparison(Result):
    """A predicted probability against a simulated rate.

    Attributes
    ----------
    predicted : float
        The formula's probability.
    successes, trials : int
        The simulated counts.
    observed : float
        successes / trials.
    confidence : float
        The level of the Clopper-Pearson interval.
    low, high : float
        The interval for the simulated probability.
    consistent : bool
        Whether `predicted` lies inside [low, high].
    """

    predicted: float
    successes: int
    trials: int
    observed: float
    confidence: float
    low: float
    high: float
    consistent: bool


def compare_with_simulation(predicted: float, successes: int, trials: int, *,
                            confidence: float = 0.99) -> SimulationComparison:
    """Whether a predicted probability lies in the binomial interval of a simulation.

    Parameters
    ----------
    predicted : float
        The formula's probability, in [0, 1].
    successes, trials : int
        The simulation's counts.
    confidence : float
        The level of the Clopper-Pearson interval (0.99 by default). When many
        comparisons are made at once, about 1 - confidence of them fail by chance;
        use a family-wise level such as 1 - 0.01/m for m comparisons.

    Returns
    -------
    SimulationComparison
    """
    from .._validation import check_probability
    from ..stats import binomial_interval  # scipy.stats loads only when needed

    predicted = check_probability(predicted, name="predicted")
    iv = binomial_interval(successes, trials, confidence=confidence)
    return SimulationComparison(predicted=predicted, successes=iv.successes,
                                trials=iv.trials, observed=iv.proportion,
                                confidence=iv.confidence, low=iv.low, high=iv.high,
                                consistent=iv.contains(predicted))


@result
class DetectionCheck(Result):
    """A Monte Carlo check of a detection formula.

    Attributes
    ----------
    feature, layout : str
        What was simulated (layout ``"hits"`` for given hit positions).
    n_points, trials : int
        Hits per trial and number of trials.
    threshold : float
        The reading a hit must exceed.
    detection : SimulationComparison
        The defect found (a hit on it clears the threshold) against
        :func:`detection_probability`.
    flagging : SimulationComparison
        The part flagged (any hit clears the threshold, false alarms included) against
        1 - (1 - p)^N G((1 - q)/(1 - p)).
    """

    feature: str
    layout: str
    n_points: int
    trials: int
    threshold: float
    detection: SimulationComparison
    flagging: SimulationComparison

    _extra_dict = ("consistent",)

    @property
    def consistent(self) -> bool:
        """Both comparisons are consistent."""
        return self.detection.consistent and self.flagging.consistent


def simulate_detection(feature: str, *, n_points: int | None = None,
                       layout: str | None = None, hits: Any = None,
                       cone_angle: float | None = None, defect_width: float | None = None,
                       length: float | None = None, defect_area: float | None = None,
                       face: Any = None, defect_shape: str = "disk",
                       depth: float | None = None, noise: float | None = None,
                       threshold: float | None = None, trials: int = 10_000,
                       confidence: float = 0.99, rng: Any = None,
                       sampler: Callable | None = None,
                       measure: Callable | None = None) -> DetectionCheck:
    """Check the detection formula by simulation.

    Each trial drops the defect uniformly on the feature (wholly on it), takes the
    layout's hits (fresh ones for the jittered and random layouts) and reads each hit
    through `measure`.

    Parameters
    ----------
    feature, n_points, layout, hits, cone_angle, defect_width, length, defect_area, face, \
defect_shape, depth, noise, threshold
        As in :func:`detection_probability`.
    trials : int
        Number of simulated parts.
    confidence : float
        The level of the binomial intervals.
    rng : int, numpy.random.Generator or None
        The randomness.
    sampler : callable, optional
        ``sampler(rng, trials)`` returning hit positions (see the module notes);
        replaces the layout's own.
    measure : callable, optional
        ``measure(hits, defects, rng)`` returning deviations of shape (trials, N),
        for example a simulated CMM's; default the ideal reading.

    Returns
    -------
    DetectionCheck
    """
    spec = make_spec(feature, cone_angle=cone_angle, defect_width=defect_width,
                     length=length, defect_area=defect_area, face=face,
                     defect_shape=defect_shape)
    model = hit_model(depth, noise, threshold)
    trials = check_int(trials, name="trials", minimum=1)
    confidence = check_open_unit(confidence, name="confidence")
    gen = np.random.default_rng(rng)
    if (hits is None) == (n_points is None):
        raise InvalidInputError("simulate_detection needs exactly one of n_points and hits.")
    if hits is not None:
        if layout is not None:
            raise InvalidInputError("layout does not apply when hits are given.")
        fixed = check_hits(spec, hits)
        law, n = count_law(spec, None, None, fixed)
        layout_name = "hits"
    else:
        fixed = None
        layout_name = check_layout(spec, layout or default_layout(spec.feature))
        n_req = check_int(n_points, name="n_points",
                          minimum=2 if layout_name == "inclusive" else 1)
        law, n = count_law(spec, layout_name, n_req)
    q, fa = model.on_defect, model.false_alarm
    predicted = 1.0 - law(1.0 - q)
    predicted_flag = 1.0 - (1.0 - fa) ** n * law((1.0 - q) / (1.0 - fa)) if fa < 1 else 1.0
    thr = 0.0 if model.threshold is None else model.threshold

    defects = _drop(spec, trials, gen, 1.0 if model.depth is None else model.depth)
    take = sampler or _default_sampler(spec, None if fixed is not None else layout_name,
                                       n, fixed)
    h = np.asarray(take(gen, trials), dtype=np.float64)
    want = (trials, n, 2) if spec.feature == "plane" else (trials, n)
    if h.shape != want:
        raise InvalidInputError(f"sampler must return hits of shape {want}, got {h.shape}.")
    read = measure or _ideal_measure(model.noise)
    dev = np.asarray(read(h, defects, gen), dtype=np.float64)
    if dev.shape != (trials, n):
        raise InvalidInputError(
            f"measure must return deviations of shape {(trials, n)}, got {dev.shape}."
        )
    if not np.isfinite(dev).all():
        raise InvalidInputError("measure returned deviations that are not finite.")
    over = dev > thr
    found = int(np.count_nonzero(np.any(over & defects.contains(h), axis=1)))
    flagged = int(np.count_nonzero(np.any(over, axis=1)))
    return DetectionCheck(
        feature=spec.feature, layout=layout_name, n_points=int(n), trials=trials,
        threshold=thr,
        detection=compare_with_simulation(min(1.0, max(0.0, predicted)), found, trials,
                                          confidence=confidence),
        flagging=compare_with_simulation(min(1.0, max(0.0, predicted_flag)), flagged,
                                         trials, confidence=confidence),
    )
