"""The suite's plain-float reward and reference helpers equal dm_control's and mjship's array versions."""

from __future__ import annotations

import math

import numpy as np
import pytest
from dm_control.utils import rewards

from mjship.core import references
from mjship.suite import scalar


@pytest.mark.parametrize(
    "kwargs",
    [
        dict(bounds=(0.0, 0.1), margin=1.0),
        dict(bounds=(0.0, 0.25), margin=math.pi / 2),
        dict(margin=0.1),
        dict(margin=1.0, value_at_margin=0.0, sigmoid="quadratic"),
        dict(bounds=(-0.2, 0.3), margin=0.0),
    ],
)
def test_tolerance_equals_dm_control(kwargs):
    for x in np.concatenate([np.linspace(-3, 3, 601), [0.1, 0.25, -0.2, 0.3, 1.0, -1.0]]).tolist():
        assert scalar.tolerance(x, **kwargs) == pytest.approx(
            float(rewards.tolerance(x, **kwargs)), rel=4e-16, abs=1e-300
        )


@pytest.mark.parametrize(
    "ref", [references.EightShape(), references.Circle(), references.Sinusoid(), references.StraightLine()]
)
def test_reference_point_equals_the_array_methods(ref):
    for t in np.linspace(0.0, 500.0, 77).tolist():
        for order, method in enumerate((ref.position, ref.velocity, ref.acceleration)):
            assert scalar.reference_point(ref, t, order) == tuple(np.asarray(method(t)).tolist())
