"""Statistics for acceptance: intervals, tolerance factors, capability, decisions.

- :func:`mean_interval`: Student-t intervals and one-sided bounds for a mean (thesis §4.2);
- :func:`tolerance_factor`, :func:`tolerance_interval`: exact normal tolerance factors;
- :func:`capability`: Cp and Cpk with confidence intervals;
- :func:`conformance_decision`: ISO 14253-1's three-valued decision with guard bands;
- :func:`reference_interval`: the thesis's lot rule (§3.5.2, step 5);
- :func:`binomial_interval`: Clopper-Pearson and Wilson intervals for a proportion.
"""

from ._capability import Capability, capability
from ._decision import (
    Decision,
    ReferenceInterval,
    Verdict,
    conformance_decision,
    reference_interval,
)
from ._intervals import (
    MeanInterval,
    ProportionInterval,
    binomial_interval,
    mean_interval,
    mean_interval_from_summary,
)
from ._tolerance import ToleranceInterval, tolerance_factor, tolerance_interval

__all__ = [
    "mean_interval",
    "mean_interval_from_summary",
    "MeanInterval",
    "tolerance_factor",
    "tolerance_interval",
    "ToleranceInterval",
    "capability",
    "Capability",
    "conformance_decision",
    "Decision",
    "Verdict",
    "reference_interval",
    "ReferenceInterval",
    "binomial_interval",
    "ProportionInterval",
]
