"""dm-control suite actions: the spec is enforced, bad actions and blow-ups are PhysicsErrors."""

from __future__ import annotations

import numpy as np
import pytest
from dm_control.rl.control import PhysicsError

from mjship import suite
from mjship.environment.loads import EnvironmentLoad


@pytest.fixture(params=[("cybership", "track_eight", 2), ("container", "course_keep", 1)], ids=lambda p: p[0])
def env_n(request):
    domain, task, n = request.param
    return suite.load(domain, task, task_kwargs={"time_limit": 5.0, "random": 0}), n


def test_bounds_are_arrays_of_the_action_shape(env_n):
    env, n = env_n
    spec = env.action_spec()
    assert spec.shape == (n,)
    assert isinstance(spec.minimum, np.ndarray) and isinstance(spec.maximum, np.ndarray)
    np.testing.assert_array_equal(spec.minimum, -np.ones(n))
    np.testing.assert_array_equal(spec.maximum, np.ones(n))


def _bad_shapes(n):
    return [np.zeros(n + 1), np.zeros((1, n)), 0.5] + ([np.zeros(1)] if n > 1 else [np.zeros(0)])


def test_wrong_shape_is_a_value_error_naming_the_spec_and_stores_nothing(env_n):
    env, n = env_n
    env.reset()
    for action in _bad_shapes(n):
        before = env.physics.data.ctrl.copy()
        with pytest.raises(ValueError, match=rf"expected BoundedArray\(shape=\({n},\)"):
            env.step(action)
        np.testing.assert_array_equal(env.physics.data.ctrl, before)


@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf])
def test_non_finite_action_is_a_physics_error_and_reset_recovers(env_n, value):
    env, n = env_n
    env.reset()
    before = env.physics.data.ctrl.copy()
    action = np.zeros(n)
    action[0] = value
    with pytest.raises(PhysicsError, match="non-finite action"):
        env.step(action)
    assert np.all(np.isfinite(env.physics.data.ctrl))
    np.testing.assert_array_equal(env.physics.data.ctrl, before)
    ts = env.reset()
    assert ts.first()
    ts = env.step(np.zeros(n))
    assert all(np.all(np.isfinite(v)) for v in ts.observation.values())


def test_physics_blow_up_is_a_physics_error_and_reset_recovers():
    class Sometimes(EnvironmentLoad):
        bad = True

        def __call__(self, t, q, nu):
            return (float("nan") if self.bad else 0.0, 0.0, 0.0)

    load = Sometimes()
    env = suite.load("cybership", "track_eight", task_kwargs={"time_limit": 2.0, "load": load, "random": 1})
    env.reset()
    with pytest.raises(PhysicsError, match="non-finite"):
        env.step([0.0, 0.0])
    load.bad = False
    ts = env.reset()
    for _ in range(3):
        ts = env.step([0.1, -0.1])
    assert all(np.all(np.isfinite(v)) for v in ts.observation.values())
    assert 0.0 <= ts.reward <= 1.0
