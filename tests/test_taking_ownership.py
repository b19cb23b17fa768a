"""`taking_ownership`: hot-path constructors build the same results as the dataclass."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from gmpc._results import Contact, taking_ownership
from gmpc.geometry._results import CircleFit


def _fields(obj) -> list:
    out = []
    for f in dataclasses.fields(obj):
        v = getattr(obj, f.name)
        if isinstance(v, np.ndarray):
            v = v.tolist()
        elif isinstance(v, tuple) and v and dataclasses.is_dataclass(v[0]):
            v = [_fields(x) for x in v]  # results compare by identity
        out.append((f.name, v))
    return out


def _circle_args():
    dev = np.array([0.1, -0.2, 0.05])
    return dict(method="minimum_circumscribed", algorithm="a", n_points=3,
                center=np.array([1.0, 2.0]), radius=3.0, inner_radius=2.5,
                outer_radius=3.0, normal=None, form_error=0.5, deviations=dev, rms=0.1,
                arc_coverage=6.0, covariance=None, parameter_names=("x", "y", "r"),
                condition_number=1.0, iterations=2, certified=True,
                contacts=(Contact(index=0, role="outer", deviation=0.0),), notes=("n",))


def test_keyword_positional_and_fixed_constructors_agree():
    reference = CircleFit(**_circle_args())
    by_keyword = taking_ownership(CircleFit)(**_circle_args())
    order = ("n_points", "center", "radius", "deviations", "notes")
    args = _circle_args()
    fixed = {k: v for k, v in args.items() if k not in order}
    positional = taking_ownership(CircleFit, order=order, fixed=fixed)(
        *[args[k] for k in order])
    for made in (by_keyword, positional):
        assert type(made) is CircleFit
        assert _fields(made) == _fields(reference)
        assert not made.deviations.flags.writeable
        with pytest.raises(dataclasses.FrozenInstanceError):
            made.radius = 1.0  # type: ignore[misc]
    outer = taking_ownership(Contact, order=("index", "deviation"), fixed={"role": "outer"})
    assert _fields(outer(4, -0.5)) == _fields(Contact(index=4, role="outer", deviation=-0.5))


@pytest.mark.parametrize(("order", "fixed"), [
    (("index",), {"role": "outer"}),  # deviation named nowhere
    (("index", "deviation"), {"role": "outer", "index": 1}),  # index named twice
    (("index", "deviation", "role"), {"colour": "red"}),  # no such field
])
def test_constructors_refuse_an_order_that_misses_or_repeats_a_field(order, fixed):
    with pytest.raises(TypeError, match="Contact"):
        taking_ownership(Contact, order=order, fixed=fixed)
