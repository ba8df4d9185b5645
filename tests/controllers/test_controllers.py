"""Paper B's linear-algebra controllers: gains, error polynomials, tracking, integral action."""

import numpy as np
import pytest

from mjship.controllers import LinearAlgebraController, gains_from_roots, roots_from_gains
from mjship.controllers.gains import error_polynomial
from mjship.core.references import Sinusoid, StraightLine
from mjship.scenario.scenario import Scenario, load_scenario
from mjship.vessels.cybership.params import PAPER_B

TS = 0.1


def test_gains_match_paper_b_eq_30_and_31():
    rng = np.random.default_rng(0)
    for _ in range(20):
        r1, r2, r3 = rng.uniform(0.5, 0.99, 3)
        k, (K1,) = gains_from_roots([r1, r2], TS)
        assert k == pytest.approx(r1 * r2, rel=1e-12)
        assert K1 == pytest.approx((1 + r1 * r2 - r1 - r2) / TS, rel=1e-9, abs=1e-12)
        k, (K1, K2) = gains_from_roots([r1, r2, r3], TS)
        s2 = r1 * r2 + r1 * r3 + r2 * r3
        assert k == pytest.approx(r1 * r2 * r3, rel=1e-12)
        assert K1 == pytest.approx((2 * r1 * r2 * r3 + 1 - s2) / TS, rel=1e-9, abs=1e-10)
        assert K2 == pytest.approx((1 - r1 - r2 - r3 - r1 * r2 * r3 + s2) / TS**2, rel=1e-8, abs=1e-8)


@pytest.mark.parametrize(
    "roots", [[0.7], [0.9, 0.6], [0.8, 0.55, 0.95], [0.9, 0.5, 0.7, 0.6], [0.8, 0.6 + 0.2j, 0.6 - 0.2j]]
)
def test_general_p_polynomial_has_the_requested_roots(roots):
    k, gains = gains_from_roots(roots, TS)
    np.testing.assert_allclose(np.sort_complex(roots_from_gains(k, gains, TS)), np.sort_complex(roots), atol=1e-7)
    np.testing.assert_allclose(error_polynomial(k, gains, TS), np.poly(roots).real, atol=1e-12)


def test_bad_roots_are_rejected():
    with pytest.raises(ValueError, match="unit circle"):
        gains_from_roots([1.2], TS)
    with pytest.raises(ValueError, match="conjugate"):
        gains_from_roots([0.5, 0.3 + 0.1j], TS)


@pytest.mark.parametrize("roots", [[0.8], [0.8, 0.6], [0.8, 0.6, 0.7], [0.9, 0.5, 0.7, 0.6]])
def test_closed_loop_error_recursion_has_the_requested_roots(roots):
    """With ideal inner loops (the ship realises psi_ez and u_ez, the premise of eq. 6/7), the x
    error sequence obeys a linear recurrence; fitted from the data alone, its roots must be the
    requested ones.  This probes the controller's integrators and inversion, not gains.py."""
    controller = LinearAlgebraController(params=PAPER_B, period=TS, roots=roots, taylor_order=0)
    reference = StraightLine(speed=0.1, heading=0.3)
    state = np.array([-0.4, 0.3, 0.3, 0.1, 0.02, 0.0])
    errors = []
    for n in range(40):
        t = n * TS
        errors.append(reference.position(t)[0] - state[0])
        controller(t, state, reference)
        psi_ez, u_ez, _ = controller.sacrificed
        x, y, psi, _, v, _ = state
        # Euler step with u cos(psi), u sin(psi) realised as u_ez cos(psi_ez), u_ez sin(psi_ez)
        state = state.copy()
        state[0] = x + TS * (u_ez * np.cos(psi_ez) - v * np.sin(psi))
        state[1] = y + TS * (u_ez * np.sin(psi_ez) + v * np.cos(psi))
    e = np.array(errors)
    order = len(roots)
    hankel = np.array([e[i : i + order] for i in range(len(e) - order)])
    coeffs, *_ = np.linalg.lstsq(hankel, e[order:], rcond=None)
    fitted = np.roots(np.concatenate([[1.0], -coeffs[::-1]]))
    np.testing.assert_allclose(np.sort_complex(fitted), np.sort_complex(roots), atol=1e-6)


def _run(reference: dict, integrators: int, *, duration=200.0, disturbance=None, params="paper_b"):
    data = load_scenario("eight").with_changes("controller", integrators=integrators, roots=[0.9], nominal=params).data
    data["scenario"]["duration"] = duration
    data["vessel"]["params"] = params
    data["reference"] = reference
    if disturbance:
        data["disturbance"] = disturbance
    log, _ = Scenario(data).run()
    return log.position_error


def test_c1_tracks_nominal_straight_line_exactly():
    assert _run({"type": "line", "heading_deg": 30.0}, 0).max() < 1e-9


def test_tracking_nominal_sinusoid_from_an_on_trajectory_start():
    """On a curved path C1's residual comes from extrapolating the sacrificed variables
    (~5e-5 m); the integral actions bring C2 and C3 to ~1e-6 m."""
    c1, c2, c3 = (_run({"type": "sinusoid"}, p).max() for p in (0, 1, 2))
    assert c1 < 1e-4
    assert c2 < 3e-6 and c3 < 3e-6


@pytest.mark.slow
def test_constant_disturbance_c1_keeps_an_offset_c2_c3_remove_it():
    """A steady load: C1 settles at a millimetre offset.  The load acts through the velocity
    loops, which the x/y integrators see partly as a ramp; C2 shrinks the offset ~30x, C3's
    second integrator removes it (measured: 2.6e-3, 9.4e-5, 4e-6 m)."""
    load = {"type": "constant", "force": [0.1, 0.05, 0.01], "frame": "world"}
    final = {p: _run({"type": "line"}, p, duration=600.0, disturbance=load)[-100:] for p in (0, 1, 2)}
    assert final[0].min() > 1e-3
    assert np.ptp(final[0]) < 1e-6  # a steady offset, not a transient
    assert final[1].max() < final[0].min() / 20
    assert final[2].max() < final[0].min() / 200


def test_batch_call_equals_single_calls():
    rng = np.random.default_rng(1)
    states = rng.normal(0, 0.3, (5, 6)) + [1, 1, 0, 0.1, 0, 0]
    roots = rng.uniform(0.6, 0.95, (3, 5))
    batch = LinearAlgebraController(params=PAPER_B, period=TS, roots=roots, anti_windup=True, limits=(1, 1))
    reference = Sinusoid()
    singles = [
        LinearAlgebraController(params=PAPER_B, period=TS, roots=roots[:, i], anti_windup=True, limits=(1, 1))
        for i in range(5)
    ]
    for n in range(5):
        out = batch(n * TS, states, reference)
        for i, c in enumerate(singles):
            np.testing.assert_allclose(out[i], c(n * TS, states[i], reference), rtol=1e-12, atol=1e-12)
        states = states + 0.01


def test_anti_windup_freezes_the_integrators_while_saturated():
    c = LinearAlgebraController(params=PAPER_B, period=TS, roots=[0.9, 0.9], anti_windup=True, limits=(1, 1))
    far = np.array([-10.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    c(0.0, far, StraightLine())  # saturates: the next call must not integrate
    before = list(c._integrators["x"])
    c(TS, far, StraightLine())
    assert c._integrators["x"] == before


def test_atan2_form_never_asks_to_back_up():
    c = LinearAlgebraController(params=PAPER_B, period=TS, roots=[0.9], heading="atan2")
    behind = np.array([5.0, 0.0, 0.0, 0.0, 0.0, 0.0])  # the reference is behind the ship
    c(0.0, behind, StraightLine())
    assert c.sacrificed[1] >= 0
    c = LinearAlgebraController(params=PAPER_B, period=TS, roots=[0.9], heading="atan")
    c(0.0, behind, StraightLine())
    assert c.sacrificed[1] < 0  # the paper's form reverses


def test_single_call_budget_is_recorded_by_the_benchmark():
    """Timing lives in benchmarks/ (not in unit tests); here only that the call is pure and repeatable."""
    c = LinearAlgebraController(params=PAPER_B, period=TS, roots=[0.9, 0.9, 0.9])
    s = np.array([0.1, 0.2, 0.3, 0.1, 0.0, 0.01])
    first = [c(n * TS, s, Sinusoid()) for n in range(3)]
    c.reset()
    again = [c(n * TS, s, Sinusoid()) for n in range(3)]
    np.testing.assert_array_equal(first, again)
