"""Test configuration: a deterministic Hypothesis profile and shared fixtures."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, settings

settings.register_profile(
    "gmpc",
    derandomize=True,
    max_examples=60,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.load_profile("gmpc")


@pytest.fixture
def rng():
    return np.random.default_rng(20261214)
