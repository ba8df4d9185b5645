"""Paper A's linear models, the Tytus controller and its design check (physics facts)."""

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import solve_ivp

from mjship.controllers.tytus import HarmonicSignal, cosine_heading, paper_five_state, ship_chain
from mjship.experiments.paper_a.analysis import (
    UnstableLoopWarning,
    controllability,
    design_check,
    eigenvalues,
    eq20_check,
    fit_poles,
    transfer_functions,
)
from mjship.vessels.linear.models import A1, A2, B1, B2

R, PSI = 1, 4  # state indices in [v, r, p, phi, psi]


def _sorted(z):
    z = np.asarray(z, complex)
    return z[np.lexsort((z.imag, z.real))]


def test_eigenvalues_match_hand_values():
    # /work/shared/papers/README.md, computed independently
    assert_allclose(
        eigenvalues(A1), _sorted([0, 0.009464, -0.247857, -0.010053 + 0.157779j, -0.010053 - 0.157779j]), atol=2e-6
    )
    assert_allclose(
        eigenvalues(A2), _sorted([0, -1.231e-4, -0.235449, -0.036364 + 0.233680j, -0.036364 - 0.233680j]), atol=2e-6
    )


@pytest.mark.parametrize("A, b", [(A1, B1), (A2, B2)])
def test_transfer_functions_match_markov_parameters(A, b):
    """r/delta = n(s)/d(s) with d = det(sI - A4) (4 states without psi) and, by hand,
    n_1 = c b, n_2 = c A b + a_1 c b, n_3 = c A^2 b + a_1 c A b + a_2 c b, ..."""
    tfs = transfer_functions(A, b)
    A4, b4, c = A[:4, :4], b[:4], np.eye(4)[R]
    a = np.poly(A4)  # [1, a1, a2, a3, a4]
    markov = [c @ np.linalg.matrix_power(A4, i) @ b4 for i in range(4)]
    n_hand = [sum(a[j] * markov[i - j] for j in range(i + 1)) for i in range(4)]
    assert_allclose(tfs["r"].den, a, rtol=1e-10, atol=1e-14)
    assert_allclose(tfs["r"].num, n_hand, rtol=1e-8, atol=1e-14)
    # DC gain of yaw rate per rudder: -c A4^-1 b (A4 invertible: no pole at 0 without psi)
    assert_allclose(tfs["r"](0.0), -c @ np.linalg.solve(A4, b4), rtol=1e-9)
    # heading = integral of yaw rate; roll rate = d/dt roll
    for s in (0.3j, 0.05 + 0.2j, 2.0):
        assert_allclose(tfs["psi"](s), tfs["r"](s) / s, rtol=1e-9)
        assert_allclose(tfs["p"](s), s * tfs["phi"](s), rtol=1e-9)
    assert tfs["r"].hf_gain == pytest.approx(b[R])  # rudder sign: b_r < 0
    assert controllability(A, b)[0] == 5


def test_eq20_rounding_breaks_the_transfer_function():
    chk = eq20_check(A1, B1)
    assert chk["full_unstable_pole"] == pytest.approx(0.009464, abs=2e-6)
    assert chk["printed_unstable_pole"] == pytest.approx(0.0156, abs=1e-4)
    assert chk["integrator_lost"]  # the spurious s in the numerator cancels the heading integrator
    assert np.any(np.isclose(chk["full_poles"], 0.0, atol=1e-12))


def test_design_check_passes_the_chain_with_the_quoted_poles():
    chk = design_check(A1, B1, ship_chain(k=1000.0, lam=1.0, period=0.01))
    assert chk.stable and all(st.holds for st in chk.stages)
    assert_allclose(
        chk.poles, _sorted([-3.92429, -1.27064, -0.048751, -0.0074085 + 0.167958j, -0.0074085 - 0.167958j]), rtol=1e-4
    )
    assert design_check(A2, B2, ship_chain(k=1000.0, period=0.01)).stable


@pytest.mark.parametrize("A, b", [(A1, B1), (A2, B2)])
def test_design_check_flags_the_equal_weight_five_state_loops(A, b):
    with pytest.warns(UnstableLoopWarning):
        canon = design_check(A, b, paper_five_state(A, b, k=1e4, period=0.01))
    # In the canonical coordinates w = delta / a(s) the loop is u = -k (w + w' + ... + w^(4)), so
    # the closed loop's characteristic polynomial is, in closed form, a(s) + k (1 + s + ... + s^4).
    # Its coefficients are ~1e4 and its roots well separated: np.roots gets them to ~1e-12, and the
    # Markov-parameter route of design_check carries |K| ~ 4e9 through cancellations to ~1e4 (a
    # relative 1e-16 * 4e9 / 1e4 = 4e-11 per coefficient, 3e-9 measured): 1e-7 bounds both.
    exact = np.roots(np.polyadd(np.poly(A), 1e4 * np.ones(5)))
    assert_allclose(_sorted(canon.poles), _sorted(exact), rtol=1e-10, atol=1e-7)
    # k -> inf: four poles -> roots of q = 1 + s + ... + s^4, two of them at 0.309 +- 0.951j. At
    # finite k they sit |a(s)| / (k |q'(s)|) away, to first order: 3.1e-5 at k = 1e4 for both models.
    roots = np.roots([1, 1, 1, 1, 1])
    finite = canon.poles[np.abs(canon.poles) < 10]
    first_order = np.abs(np.polyval(np.poly(A), roots)) / (1e4 * np.abs(np.polyval(np.polyder(np.ones(5)), roots)))
    assert first_order.max() < 1e-4
    assert_allclose(_sorted(finite), _sorted(roots), atol=2 * first_order.max())
    assert not canon.stable and any(not st.holds for st in canon.stages)
    with pytest.warns(UnstableLoopWarning):
        phys = design_check(A, b, paper_five_state(A, b, k=1000.0, period=0.01, physical=True))
    assert 0.004 < phys.max_real_pole < 0.006  # the slow divergence near +0.005 1/s


def _closed_loop_rhs(A, b, ctrl, ref):
    def rhs(t, x):
        return A @ x + b * ctrl(t, x, ref)[0]

    return rhs


def test_simulated_closed_loop_poles_match_the_analytic_ones():
    """Poles fitted from solve_ivp responses (5 initial states) = eig(A - b K)."""
    ctrl = ship_chain(k=1000.0, period=0.01)
    ref = HarmonicSignal(offset=0.0)
    h, n = 0.05, 400
    runs = []
    for x0 in np.eye(5) * np.array([0.5, 0.01, 0.01, 0.05, 0.1]):
        sol = solve_ivp(
            _closed_loop_rhs(A1, B1, ctrl, ref),
            (0, h * n),
            x0,
            method="LSODA",
            t_eval=np.arange(n + 1) * h,
            rtol=1e-11,
            atol=1e-13,
        )
        runs.append(sol.y.T)
    fitted = fit_poles(np.array(runs), h)
    analytic = design_check(A1, B1, ctrl).poles
    assert_allclose(fitted, analytic, rtol=1e-3, atol=2e-5)


def _ideal_state(A, b, ref: HarmonicSignal, t):
    """Open-loop state that follows ref exactly (phasors, by hand): X = (jwI - A)^-1 b D."""
    x = np.zeros((len(np.atleast_1d(t)), 5))
    x[:, PSI] = ref.offset
    for c, w in zip(ref.phasors, ref.omegas):
        g = np.linalg.solve(1j * w * np.eye(5) - A, b)  # state per unit rudder phasor
        d = c / g[PSI]
        x += np.real(np.outer(np.exp(1j * w * np.atleast_1d(t)), g * d))
    return x


def test_reference_generator_reproduces_the_ideal_trajectory():
    ref = cosine_heading()
    ideal = _ideal_state(A1, B1, ref, [0.0, 0.7, 2.0])
    for ctrl in (ship_chain(period=0.01), paper_five_state(A1, B1, period=0.01)):
        for t, x in zip([0.0, 0.7, 2.0], ideal):
            xo = ctrl.reference_outputs(t, ref)
            assert_allclose(xo, ctrl.measure @ x, rtol=1e-6, atol=1e-12 + 1e-9 * np.max(np.abs(xo)))
            assert abs(ctrl(t, x, ref)[0]) < 1e-6 * ctrl.k * (1e-6 + np.max(np.abs(xo)))  # no error, no push


def test_batch_states_give_batch_commands():
    ctrl = ship_chain(period=0.01)
    states = np.random.default_rng(0).normal(size=(4, 5))
    batch = ctrl(1.0, states, cosine_heading())
    assert batch.shape == (4, 1)
    assert_allclose(batch[:, 0], [ctrl(1.0, s, cosine_heading())[0] for s in states], rtol=1e-13)


@pytest.mark.slow
def test_tracking_error_falls_as_one_over_k():
    """Fig. 7's reference on the unconstrained A1 plant: max |psi_o - psi| ~ 1/k."""
    ref = cosine_heading()
    t_eval = np.linspace(10.0, 10.0 + 4 * np.pi, 800)
    peaks = []
    for k in (100.0, 1000.0, 10000.0):
        ctrl = ship_chain(k=k, period=0.01)
        sol = solve_ivp(
            _closed_loop_rhs(A1, B1, ctrl, ref),
            (0, t_eval[-1]),
            _ideal_state(A1, B1, ref, 0.0)[0],
            method="Radau",
            t_eval=t_eval,
            rtol=1e-9,
            atol=1e-12,
        )
        peaks.append(np.max(np.abs(ref(sol.t) - sol.y[PSI])))
    ratios = np.array(peaks[:-1]) / np.array(peaks[1:])
    assert np.all((ratios > 7) & (ratios < 13)), (peaks, ratios)


@pytest.mark.parametrize(
    "num, den, k, sign",
    [
        ((1.0,), (1.0, 0.0), 50.0, 1.0),  # integrator: inf = 1/k at s -> infinity
        ((1.0, 2.0), (1.0, 0.5, 4.0), 3.0, 1.0),  # lightly damped stable stage
        ((-0.005, -3.18e-4), (1.0, 0.25, 0.03), 1000.0, -1.0),
    ],
)
def test_theorem2_infimum_against_a_brute_force_search(num, den, k, sign):
    from mjship.controllers.tytus import Rational
    from mjship.experiments.paper_a.analysis import theorem2_infimum

    P = Rational(num, den)
    re = np.concatenate([[0.0], np.geomspace(1e-4, 1e3, 120)])
    im = np.concatenate([-np.geomspace(1e3, 1e-4, 150), [0.0], np.geomspace(1e-4, 1e3, 150)])
    s = re[:, None] + 1j * im[None, :]
    s = s[s != 0]  # the integrator's pole
    brute = np.min(np.abs(1.0 / k + sign * P(s)))
    value = theorem2_infimum(P, k, sign)
    assert value <= brute * (1 + 1e-9)
    assert value == pytest.approx(brute, rel=0.02)


def test_theorem2_infimum_is_zero_when_the_stage_loop_has_a_right_half_plane_root():
    from mjship.controllers.tytus import Rational
    from mjship.experiments.paper_a.analysis import theorem2_infimum

    # 1/2 - 1/(s + 1) vanishes at s = 1
    assert theorem2_infimum(Rational((1.0,), (1.0, 1.0)), 2.0, -1.0) == 0.0


def test_theorem2_verdict_carries_its_margin_from_closed_forms():
    """The verdict's margin is the largest real part of a zero of ``1/k + P``, against closed forms:
    ``P = 1/(s - 1)``: ``s = 1 - k`` (holds by 999 at k = 1000, though P itself is unstable);
    ``P = 1/(s + 1)^3``: ``(s + 1)^3 = -k``, ``s = -1 + k^(1/3) e^(i pi/3)``, Re = -1 + 5 = +4 (fails);
    ``P = (s + a)/(s (s + a))`` with a = 1e-9: the common factor is no zero (1/s's: ``s = -k``);
    ``P = s`` (a derivative stage): ``s = -1/k``."""
    from mjship.controllers.tytus import Rational
    from mjship.experiments.paper_a.analysis import StageCheck, reduce, rightmost_zero, theorem2_infimum

    k = 1000.0
    assert rightmost_zero(Rational((1.0,), (1.0, -1.0)), k) == pytest.approx(1.0 - k, rel=1e-12)
    cubic = Rational((1.0,), (1.0, 3.0, 3.0, 1.0))
    assert rightmost_zero(cubic, k) == pytest.approx(-1.0 + k ** (1 / 3) * 0.5, rel=1e-9)
    assert theorem2_infimum(cubic, k) == 0.0
    a = 1e-9
    cancelled = reduce(Rational((1.0, a), np.polymul((1.0, 0.0), (1.0, a))))
    assert rightmost_zero(cancelled, k) == pytest.approx(-k, rel=1e-6)
    derivative = Rational((1.0, 0.0), (1.0,))
    assert rightmost_zero(derivative, k) == pytest.approx(-1.0 / k, rel=1e-12)
    ok = StageCheck("u'", derivative, 1.0, theorem2_infimum(derivative, k), True, rightmost_zero(derivative, k))
    assert ok.verdict == "ok: zeros at Re <= -0.001"
    fails = StageCheck("u", cubic, 1.0, 0.0, False, rightmost_zero(cubic, k))
    assert fails.verdict == "fails: a zero at Re = +4"
    edge = StageCheck("x", cubic, 1.0, 0.0, False, 3e-13)
    assert edge.verdict.startswith("undecided: a zero at Re = 3.0e-13")
