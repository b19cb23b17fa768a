"""How many points: the thesis's error-cone rule (§3.1.2), generalised, and the filter rule."""

from __future__ import annotations

import math
import warnings
from typing import Any

from .._limits import current_budget
from .._results import Result, result
from .._validation import (
    check_finite_real,
    check_int,
    check_option,
    check_positive,
    check_probability,
)
from ..errors import InvalidInputError, UnreliableResultWarning
from ._detection import (
    DETERMINISTIC,
    MIN_POINTS,
    HitModel,
    Spec,
    check_layout,
    count_law,
    default_layout,
    hit_model,
    make_spec,
)
from ._layouts import grid_points

__all__ = ["PointPlan", "plan_points", "FilterPlan", "filter_rule_points"]

_FEATURE_WORD = {"circle": "circle", "line": "line", "plane": "plane"}
# Searches stop here: beyond it a plan is not a plan (shapely laws are also slow there).
_MAX_POINTS = {"circle": 10_000_000, "line": 10_000_000, "plane": 20_000}


@result
class PointPlan(Result):
    """How many hits a feature needs to find its smallest defect, and what they achieve.

    Attributes
    ----------
    feature : str
        ``"circle"``, ``"line"`` or ``"plane"``.
    layout : str
        Where the hits go (see :func:`plan_points`).
    n_points : int
        The number of hits.
    detection_probability : float
        P, the probability that the hits find the defect (dropped uniformly on the
        feature): at least one hit lands on it and clears the threshold.
    target_probability : float or None
        The P asked for: 1 - accept_rate/defect_rate, a given target, or 1 (certain
        detection); None when `n_points` was given.
    accept_rate, defect_rate : float or None
        alpha, the defect rate accepted on average, and beta, the expected rate of
        defective parts from production.
    escape_rate : float or None
        beta (1 - P), the expected rate of defective parts that pass; None without beta.
    hit_detection_probability : float
        q, the chance that one hit on the defect clears the threshold (1 without depth).
    false_alarm_probability : float
        The chance that a perfect part raises at least one false alarm:
        1 - (1 - p)^N with p = Phi(-threshold/noise) per hit.
    defect : str
        The defect planned for, in words.
    depth, noise, threshold : float or None
        The defect depth, the probe noise (standard deviation) and the threshold.
    formula : str
        The rule used, with the numbers filled in.
    notes : tuple of str
        Adjustments made (for example a count raised to the fewest that define the
        feature).
    """

    feature: str
    layout: str
    n_points: int
    detection_probability: float
    target_probability: float | None
    accept_rate: float | None
    defect_rate: float | None
    escape_rate: float | None
    hit_detection_probability: float
    false_alarm_probability: float
    defect: str
    depth: float | None
    noise: float | None
    threshold: float | None
    formula: str
    notes: tuple[str, ...] = ()

    _extra_dict = ("miss_probability",)

    @property
    def miss_probability(self) -> float:
        """1 - P: the chance that a defective part passes this inspection."""
        return 1.0 - self.detection_probability


def _law_text(spec: Spec, layout: str, model: HitModel) -> str:
    f = spec.feature
    if f == "circle":
        text = {
            "equal": "P = min(1, t), t = N Theta/360 (equal spacing, random phase)",
            "inclusive": "P = min(1, (N - 1) Theta/360) (inclusive 0-360 sweep: the last "
                         "hit repeats the first)",
            "jittered": "P = t - t^3/6 for t <= 1, 1 - (2 - t)^3/6 for 1 <= t <= 2, 1 "
                        "beyond (t = N Theta/360; one uniform hit per cell)",
            "random": "P = 1 - (1 - Theta/360)^N (independent uniform hits)",
        }[layout]
    elif f == "line":
        text = {
            "equal": "P = |U_i [x_i - w, x_i] n [0, L - w]| / (L - w), exact for hits at "
                     "x_i = (i + 1/2) L/N",
            "inclusive": "P = |U_i [x_i - w, x_i] n [0, L - w]| / (L - w), exact for hits "
                         "at x_i = i L/(N - 1)",
            "jittered": "P = 1 - (1/(L - w)) int prod_j (1 - a_j(u)) du, exact (a_j: the "
                        "share of cell j the defect covers; one uniform hit per cell)",
            "random": "P = 1 - (1 - w/L)^N (independent uniform hits)",
        }[layout]
    else:
        if layout == "random":
            text = "P = 1 - (1 - a/A)^N (independent uniform hits)"
        else:
            text = (f"P = area(U_i (x_i + D) n F-D) / area(F-D), exact for the {layout} "
                    "hits x_i (D: the defect; F-D: where its centre can lie)")
    if model.depth is not None:
        text += (f"; with depth, P = 1 - G(1 - q), G(z) = E[z^K] for the K hits on the "
                 f"defect and q = Phi((depth - threshold)/noise) = {model.on_defect:.6g}")
    return text


def _single_hit_share(spec: Spec) -> float:
    if spec.feature == "circle":
        return spec.fraction
    if spec.feature == "line":
        return min(1.0, spec.defect_width / (spec.length - spec.defect_width))
    return min(1.0, spec.defect_area / spec.placements.area)


def _search(p_of, lo: int, target: float, cap: int) -> int | None:
    """Smallest n >= lo with p_of(n) >= target, by doubling then bisection."""
    tol = 1e-12  # P equal to the target up to rounding meets it
    if p_of(lo) >= target - tol:
        return lo
    good = lo
    while True:
        bad = good
        good = min(cap, 2 * good)
        if p_of(good) >= target - tol:
            break
        if good == cap:
            return None
    while good - bad > 1:
        mid = (good + bad) // 2
        if p_of(mid) >= target - tol:
            good = mid
        else:
            bad = mid
    return good


def _rates(accept_rate: Any, defect_rate: Any, target_probability: Any,
           n_points: Any) -> tuple[float | None, float | None, float | None]:
    alpha = None if accept_rate is None else check_probability(accept_rate,
                                                               name="accept_rate")
    beta = None if defect_rate is None else check_probability(defect_rate,
                                                              name="defect_rate")
    if alpha is not None and beta is None:
        raise InvalidInputError(
            f"accept_rate ({accept_rate!r}) needs defect_rate, the expected rate of "
            "defective parts, beside it."
        )
    if beta is not None and beta == 0.0:
        raise InvalidInputError("defect_rate must be positive, got 0.")
    if alpha is not None and alpha > beta:
        raise InvalidInputError(
            f"accept_rate ({accept_rate!r}) must not exceed defect_rate ({defect_rate!r}): "
            "inspection cannot leave more defective parts than production makes."
        )
    target = None
    if target_probability is not None:
        target = check_finite_real(target_probability, name="target_probability")
        if not 0.0 < target <= 1.0:
            raise InvalidInputError(
                f"target_probability must lie in (0, 1], got {target_probability!r}."
            )
        if alpha is not None:
            raise InvalidInputError(
                "give either target_probability or accept_rate with defect_rate, not both."
            )
    if alpha is not None:
        target = 1.0 - alpha / beta
    if target is None and n_points is None:
        target = 1.0
    return alpha, beta, target


def _g(x: float) -> str:
    return f"{x:.6g}"


def plan_points(feature: str = "circle", *, cone_angle: float | None = None,
                defect_width: float | None = None, length: float | None = None,
                defect_area: float | None = None, face: Any = None,
                defect_shape: str = "disk", accept_rate: float | None = None,
                defect_rate: float | None = None, target_probability: float | None = None,
                n_points: int | None = None, layout: str | None = None,
                depth: float | None = None, noise: float | None = None,
                threshold: float | None = None, min_points: int | None = None) -> PointPlan:
    """How many points to probe so that the smallest defect is found (thesis §3.1.2).

    The thesis's rule for a circle with equally spaced hits: a defect spanning the
    cone angle Theta_min is found with probability P = N Theta_min/360, so
    N >= 360/Theta_min makes detection certain; accepting an average defect rate alpha
    out of a production defect rate beta needs P >= 1 - alpha/beta, that is
    N = ceil((360/Theta_min)(1 - alpha/beta)). The same reasoning is applied, with
    the exact P of each layout, to lines, planes, defect depth against probe noise and
    any target probability.

    Parameters
    ----------
    feature : {"circle", "line", "plane"}
        The feature inspected.
    cone_angle : float
        Circle: the defect's angular width Theta_min, in degrees (0 < Theta <= 360),
        as the thesis writes it.
    defect_width, length : float
        Line: the defect's width w on a line of length L.
    defect_area : float
        Plane: the defect's area a.
    face : shapely Polygon, (width, height) or (n, 2) outline
        Plane: the face, holes allowed.
    defect_shape : {"disk", "square"}
        Plane: the defect's shape.
    accept_rate, defect_rate : float, optional
        alpha and beta, 0 <= alpha <= beta <= 1, beta > 0. They set the target
        P = 1 - alpha/beta; beta alone gives the escape rate of a plan.
    target_probability : float, optional
        The detection probability to reach, in (0, 1], instead of alpha and beta.
    n_points : int, optional
        Evaluate this many hits instead of choosing a number.
    layout : str, optional
        Circle: ``"equal"`` (default), ``"inclusive"`` (AUTO/CIR over 0-360, whose
        last hit repeats the first), ``"jittered"``, ``"random"``. Line: ``"equal"``
        (cell centres, default), ``"inclusive"`` (both ends), ``"jittered"``,
        ``"random"``. Plane: ``"hammersley"`` (default), ``"halton"``, ``"grid"``,
        ``"random"``.
    depth, noise, threshold : float, optional
        The defect's depth delta_min, the probe's noise sigma and the threshold a hit's
        deviation must clear (default 3 sigma).
    min_points : int, optional
        The fewest hits to return; default the fewest that define the feature
        (circle 3, line 2, plane 3).

    Returns
    -------
    PointPlan

    Raises
    ------
    InvalidInputError
        For a cone angle outside (0, 360], alpha > beta, a target that no number of
        hits reaches (certain detection with random hits or with probe noise), and
        other bad input.

    Examples
    --------
    >>> plan = plan_points("circle", cone_angle=5, accept_rate=0.01, defect_rate=0.05)
    >>> plan.n_points, round(plan.detection_probability, 4), round(plan.escape_rate, 5)
    (58, 0.8056, 0.00972)
    >>> plan_points("circle", cone_angle=5).n_points
    72
    """
    spec = make_spec(feature, cone_angle=cone_angle, defect_width=defect_width,
                     length=length, defect_area=defect_area, face=face,
                     defect_shape=defect_shape)
    model = hit_model(depth, noise, threshold)
    layout = check_layout(spec, layout or default_layout(spec.feature))
    alpha, beta, target = _rates(accept_rate, defect_rate, target_probability, n_points)
    fewest = MIN_POINTS[spec.feature] if min_points is None else check_int(
        min_points, name="min_points", minimum=1)
    if layout == "inclusive":
        fewest = max(fewest, 2)
    z = 1.0 - model.on_defect
    cache: dict[int, tuple[float, int]] = {}

    def evaluate(n: int) -> tuple[float, int]:
        if n not in cache:
            law, actual = count_law(spec, layout, n)
            cache[n] = (1.0 - law(z), actual)
        return cache[n]

    notes: list[str] = []
    if n_points is not None:
        n_param = check_int(n_points, name="n_points", minimum=1)
        if layout == "inclusive" and n_param < 2:
            raise InvalidInputError(
                f"n_points must be at least 2 for the inclusive layout, got {n_param}."
            )
        current_budget().check_points(n_param, what=f"a plan of n_points ({n_param})")
        p, n = evaluate(n_param)
        if n != n_param:
            warnings.warn(f"n_points ({n_param}) cannot be kept by the {layout} layout on "
                          f"this face: it places {n} points, and the plan is for those.",
                          UnreliableResultWarning, stacklevel=2)
        formula = f"{_law_text(spec, layout, model)}; N = {n} gives P = {_g(p)}"
        if target is not None and p < target - 1e-12:
            notes.append(f"P = {_g(p)} falls short of the target {_g(target)}.")
    else:
        if model.on_defect == 0.0:
            raise InvalidInputError(
                f"a defect of depth {model.depth!r} never clears the threshold "
                f"{model.threshold!r} without probe noise, so no number of points finds it."
            )
        if target >= 1.0 and (model.on_defect < 1.0 or
                              (layout == "random" and spec.fraction < 1.0)):
            why = ("independent random hits" if model.on_defect == 1.0 else
                   f"a hit on the defect finds it only with probability "
                   f"{model.on_defect:.4g}")
            raise InvalidInputError(
                f"detection cannot be certain with {why}; give target_probability, or "
                "accept_rate with defect_rate."
            )
        cap = min(_MAX_POINTS[spec.feature], current_budget().max_points)
        # Union bound: P(N) <= N q c1, c1 the largest share of the defect's placements
        # one hit can catch; so N >= target/(q c1), and beyond the cap means unreachable.
        bound = target / (model.on_defect * _single_hit_share(spec)) * (1.0 - 1e-9)
        start = max(fewest, math.ceil(bound)) if bound < cap else None
        found = None if start is None else _search(lambda n: evaluate(n)[0], start,
                                                   target, cap)
        if found is None:
            raise InvalidInputError(
                f"no {layout} layout of up to {cap} points reaches detection probability "
                f"{_g(target)} for {spec.describe()}."
            )
        p, n = evaluate(found)
        formula = _plan_text(spec, layout, model, alpha, beta, target, n, p, fewest)
        if found == fewest and fewest > 1 and min_points is None:
            raw = _search(lambda k: evaluate(k)[0], 1, target, cap)
            if raw is not None and raw < fewest:
                notes.append(f"the rule gives N = {raw}; raised to {fewest}, the fewest hits "
                             f"that define a {spec.feature}.")
        if layout in DETERMINISTIC[spec.feature] and spec.feature != "circle":
            notes.append("P is not always monotone in N for fixed layouts; N is where "
                         "doubling and bisection first reach the target.")
    if spec.feature == "plane" and layout == "grid":
        notes.append(f"the grid has {n} nodes on the face.")
    fa = 1.0 - (1.0 - model.false_alarm) ** n
    if fa > 0.5:
        warnings.warn(f"the plan rejects a perfect part with probability {_g(fa)} (each of "
                      f"its {n} hits reads more than threshold ({_g(model.threshold)}) from "
                      f"noise alone with probability {_g(model.false_alarm)}), so its "
                      "verdicts are meaningless: raise the threshold or reduce the noise.",
                      UnreliableResultWarning, stacklevel=2)
    return PointPlan(
        feature=spec.feature, layout=layout, n_points=int(n), detection_probability=p,
        target_probability=target, accept_rate=alpha, defect_rate=beta,
        escape_rate=None if beta is None else beta * (1.0 - p),
        hit_detection_probability=model.on_defect, false_alarm_probability=fa,
        defect=spec.describe(), depth=model.depth,
        noise=None if model.depth is None else model.noise, threshold=model.threshold,
        formula=formula, notes=tuple(notes))


def _plan_text(spec: Spec, layout: str, model: HitModel, alpha: float | None,
               beta: float | None, target: float, n: int, p: float, fewest: int) -> str:
    if spec.feature == "circle" and layout == "equal" and model.depth is None:
        theta = spec.cone_angle
        if alpha is not None:
            x = 360.0 / theta * (1.0 - alpha / beta)
            head = (f"N = ceil((360/Theta_min)(1 - alpha/beta)) = ceil((360/{_g(theta)})"
                    f"(1 - {_g(alpha)}/{_g(beta)})) = ceil({_g(x)})")
        elif target >= 1.0:
            x = 360.0 / theta
            head = f"N = ceil(360/Theta_min) = ceil(360/{_g(theta)}) = ceil({_g(x)})"
        else:
            x = 360.0 / theta * target
            head = (f"N = ceil((360/Theta_min) P) = ceil((360/{_g(theta)}) {_g(target)}) = "
                    f"ceil({_g(x)})")
        return f"{head} = {max(math.ceil(x - 1e-9), 0)}; P = min(1, N Theta/360) = {_g(p)}"
    goal = "1 (certain detection)" if target >= 1.0 else _g(target)
    return (f"smallest N >= {fewest} with P(N) >= {goal}, where {_law_text(spec, layout, model)}"
            f"; N = {n} gives P = {_g(p)}")


# --- the filter-based rule -------------------------------------------------------------

_STANDARDS = {
    "circle": "ISO 12181-2 (roundness): at least 7 points per cut-off undulation",
    "line": "ISO 12780-2 (straightness): sampling interval at most lambda_c/7",
    "plane": "ISO 12781-2 (flatness): sampling interval at most lambda_c/7",
}


@result
class FilterPlan(Result):
    """Points from the filter rule: at least 7 points per cut-off of the profile filter.

    Attributes
    ----------
    feature : str
        ``"circle"``, ``"line"`` or ``"plane"``.
    n_points : int
        The number of points.
    upr : float or None
        Circle: the filter's cut-off in undulations per revolution.
    cutoff : float or None
        Line and plane: the cut-off wavelength lambda_c.
    spacing : float
        The sampling interval: degrees on a circle, length units on lines and planes.
    points_per_cutoff : int
        The points per cut-off (7 in the standards).
    formula : str
        The rule with the numbers filled in.
    standard : str
        Where the rule comes from.
    """

    feature: str
    n_points: int
    upr: float | None
    cutoff: float | None
    spacing: float
    points_per_cutoff: int
    formula: str
    standard: str


def filter_rule_points(feature: str, *, upr: float | None = None,
                       cutoff: float | None = None, length: float | None = None,
                       face: Any = None, points_per_cutoff: int = 7) -> FilterPlan:
    """The alternative, filter-based rule for the number of points.

    Form is evaluated after a profile filter; the standards ask for at least seven
    points per cut-off so that the filter sees what it passes: N >= 7 UPR points round
    a circle (50 UPR: 350 points), and a spacing of at most lambda_c/7 along lines and
    over faces. This rule is about resolving form, not about finding a localised
    defect; use :func:`plan_points` for that.

    Parameters
    ----------
    feature : {"circle", "line", "plane"}
        The feature.
    upr : float
        Circle: the cut-off in undulations per revolution (ISO 12181-2 lists 15, 50,
        150, 500 and 1500).
    cutoff : float
        Line and plane: the cut-off wavelength lambda_c (ISO lists 0.25, 0.8, 2.5, 8 mm
        and so on), in the units of `length` or `face`.
    length : float
        Line: its length.
    face : shapely Polygon, (width, height) or (n, 2) outline
        Plane: the face; the points form a square grid of pitch lambda_c/7 on it.
    points_per_cutoff : int
        7 in the standards.

    Returns
    -------
    FilterPlan

    Examples
    --------
    >>> filter_rule_points("circle", upr=50).n_points
    350
    """
    feature = check_option(feature, name="feature", choices=("circle", "line", "plane"))
    k = check_int(points_per_cutoff, name="points_per_cutoff", minimum=1)
    standard = _STANDARDS[feature] if k == 7 else f"{k} points per cut-off (user choice)"
    if feature == "circle":
        if cutoff is not None or length is not None or face is not None:
            raise InvalidInputError("a circle's filter rule takes upr, not cutoff, length "
                                    "or face.")
        if upr is None:
            raise InvalidInputError("upr (undulations per revolution) is required for a "
                                    "circle.")
        u = check_positive(upr, name="upr")
        current_budget().check_points(k * u, what=f"the filter rule for upr ({_g(u)})")
        n = math.ceil(k * u - 1e-9)
        return FilterPlan(feature=feature, n_points=n, upr=u, cutoff=None,
                          spacing=360.0 / n, points_per_cutoff=k,
                          formula=f"N = {k} x UPR = {k} x {_g(u)} = {n}", standard=standard)
    if upr is not None:
        raise InvalidInputError(f"upr applies to circles; a {feature} takes cutoff.")
    if cutoff is None:
        raise InvalidInputError(f"cutoff (the wavelength lambda_c) is required for a {feature}.")
    lc = check_positive(cutoff, name="cutoff")
    pitch = lc / k
    if feature == "line":
        if face is not None:
            raise InvalidInputError("face applies to planes; a line takes length.")
        if length is None:
            raise InvalidInputError("length is required for a line.")
        L = check_positive(length, name="length")
        current_budget().check_points(L / pitch, what=f"the filter rule for cutoff "
                                                      f"({_g(lc)}) on length ({_g(L)})")
        intervals = max(1, math.ceil(L / pitch - 1e-9))
        n = intervals + 1
        return FilterPlan(feature=feature, n_points=n, upr=None, cutoff=lc,
                          spacing=L / intervals, points_per_cutoff=k,
                          formula=(f"N = ceil(L/(lambda_c/{k})) + 1 = ceil({_g(L)}/"
                                   f"{_g(pitch)}) + 1 = {n}"),
                          standard=standard)
    if length is not None:
        raise InvalidInputError("length applies to lines; a plane takes face.")
    if face is None:
        raise InvalidInputError("face is required for a plane.")
    pts = grid_points(face, spacing=pitch)
    return FilterPlan(feature=feature, n_points=int(pts.shape[0]), upr=None, cutoff=lc,
                      spacing=pitch, points_per_cutoff=k,
                      formula=(f"square grid of pitch lambda_c/{k} = {_g(pitch)} on the face:"
                               f" {pts.shape[0]} nodes"),
                      standard=standard)

