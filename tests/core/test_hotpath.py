"""The plain-float closed loop equals the numpy one: same references, same commands, bit for bit."""

from __future__ import annotations

import numpy as np

from mjship.controllers import LinearAlgebraController
from mjship.core.hotpath import SampledReference, planar_state
from mjship.core.references import EightShape, Sinusoid
from mjship.vessels.cybership.params import parameter_set


def test_sampled_reference_is_the_reference_bit_for_bit():
    ref = Sinusoid(start=(3.0, 1.0), speed=0.1, amplitude=1.0, wavelength=20.0)
    times = np.arange(500) * 0.1
    sampled = SampledReference(ref, times, 0.1)
    for t in times.tolist()[::7]:
        for when in (t, t + 0.1):
            assert sampled.position(when) == tuple(np.asarray(ref.position(when)).tolist())
    # off the table it is still the reference; other methods pass through
    assert np.array_equal(sampled.position(0.123), ref.position(0.123))
    assert sampled.path_heading(1.0) == ref.path_heading(1.0)


def test_planar_state_is_the_body_frame_velocity():
    psi = 0.7
    xd, yd = 0.1 * np.cos(psi) - 0.02 * np.sin(psi), 0.1 * np.sin(psi) + 0.02 * np.cos(psi)
    assert np.allclose(
        planar_state([1.0, 2.0, psi], [xd, yd, 0.03]), [1.0, 2.0, psi, 0.1, 0.02, 0.03], rtol=0, atol=1e-15
    )


def test_controller_float_path_equals_the_numpy_path():
    """C1-C3 (with and without anti-windup) fed lists and a tabulated reference give the
    numpy-path commands exactly, along a trajectory that saturates."""
    ref = EightShape()
    times = np.arange(300) * 0.1
    sampled = SampledReference(ref, times, 0.1)
    rng = np.random.default_rng(3)
    near = np.column_stack(
        [
            ref.position(times),
            ref.path_heading(times),
            ref.path_speed(times),
            np.zeros(300),
            ref.path_heading_rate(times),
        ]
    )
    # measurement noise that saturates the commands now and then (Ts = 0.1 s amplifies it)
    states = near + rng.normal(0, 1.0, (300, 6)) * [1e-4, 1e-4, 1e-4, 1e-5, 1e-5, 1e-5]
    saturated = calls = 0
    for p, aw, order in ((0, False, 1), (1, False, 0), (2, False, 2), (2, True, 1), (1, True, 2)):
        a, b = (
            LinearAlgebraController(
                params=parameter_set("paper_b"),
                period=0.1,
                roots=[0.9] * (p + 1),
                anti_windup=aw,
                limits=(1.0, 1.0),
                taylor_order=order,
            )
            for _ in range(2)
        )
        for t, s in zip(times, states):
            slow = a(t, s, ref)
            fast = b(float(t), s.tolist(), sampled)
            assert np.array_equal(slow, fast), (p, aw, t)
            assert a._saturated == b._saturated
            saturated += a._saturated
            calls += 1
    assert 0 < saturated < calls  # both branches of the saturation test are exercised
