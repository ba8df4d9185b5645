"""The plain-float paths of paper A's controllers equal their numpy paths.

A state given as a list of floats (the single-vessel loop's hot path) takes the float
path of the Tytus chain, of its reference (:meth:`HarmonicSignal.jet_floats`) and of the
LOS / ILOS guidance in front of it.  Each is checked against the numpy path — the
reference implementation — for random states and over whole closed-loop runs: equal to
1e-12, and bit for bit where no fused multiply-add can enter (numpy's BLAS ``dot`` and
its complex products fuse where the CPU has FMA; the float path rounds every product).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from mjship.controllers.ilos import IntegralLOS
from mjship.controllers.los import EnclosureLOS, GuidanceError, GuidedAutopilot, LookaheadLOS, Route
from mjship.controllers.tytus import HarmonicSignal, HeadingJet, cosine_heading, paper_five_state, ship_chain
from mjship.vessels.linear import models as linear_models

CONTAINER = ("x", "y", "psi", "phi", "u", "v", "p", "r", "delta", "n")
ROUTE = Route([[0, 0], [1000, 0], [1800, 600], [1800, 1600], [600, 2200]])


def _close(a, b, tol=1e-12):
    a, b = np.asarray(a, float), np.asarray(b, float)
    return np.all(np.abs(a - b) <= tol * np.maximum(1.0, np.abs(a)))


def _random_states(n, names, seed=0):
    rng = np.random.default_rng(seed)
    scale = {"x": 2e3, "y": 2e3, "psi": 4.0, "phi": 0.2, "u": 8.0, "v": 1.0, "p": 0.02, "r": 0.02}
    return rng.normal(0.0, [scale.get(s, 1.0) for s in names], (n, len(names)))


def test_harmonic_jet_floats_equal_the_complex_jet():
    rng = np.random.default_rng(1)
    for _ in range(50):
        m = int(rng.integers(1, 4))
        ref = HarmonicSignal(
            offset=rng.normal(),
            amplitudes=rng.normal(size=m),
            omegas=rng.uniform(0.01, 2.0, m),
            phases=rng.uniform(-math.pi, math.pi, m),
        )
        for t in rng.uniform(0, 2000, 10):
            for order in (0, 1, 2, 3):
                fast = ref.jet_floats(float(t), order)
                assert type(fast) is list and len(fast) == order + 1
                assert _close(ref.jet(t, order), fast)
            assert ref.value_floats(float(t)) == pytest.approx(float(ref(t)), rel=1e-12, abs=1e-12)
    # a cosine (real phasor) has no product to fuse: bit for bit
    ref = cosine_heading(amplitude=0.1, omega=0.05, offset=0.1)
    for t in np.arange(0.0, 600.0, 0.05).tolist():
        assert ref.jet_floats(t, 1) == ref.jet(t, 1).tolist()


@pytest.mark.parametrize("lam, roll", [(1.0, 0.0), (0.37, 0.0), (2.5, 0.8)])
def test_chain_float_path_equals_the_numpy_path(lam, roll):
    chain = ship_chain(k=150.0, lam=lam, roll_weight=roll, period=0.1, state_names=CONTAINER, extra_command=[70.0])
    refs = [cosine_heading(amplitude=0.3, omega=0.05, offset=0.1), HeadingJet((0.4, -0.002, 1e-4))]
    for i, s in enumerate(_random_states(500, CONTAINER)):
        t = 0.1 * i
        for ref in refs:
            slow, fast = chain(t, s, ref), chain(t, s.tolist(), ref)
            assert type(fast) is list and len(fast) == 2
            assert _close(slow, fast)
            if lam == 1.0 and not roll:  # the loop sum adds +-1 products: nothing to fuse
                assert slow.tolist() == fast
        # the guidance's entry: the jet handed directly
        assert chain.call_floats(t, s.tolist(), None, (0.4, -0.002)) == chain(t, s.tolist(), HeadingJet((0.4, -0.002)))
    # the heading error is wrapped on both paths (a heading 5 turns away is the same heading)
    s = np.zeros(len(CONTAINER))
    s[2] = 10 * math.pi + 0.01
    assert _close(chain(0.0, s, refs[0]), chain(0.0, s.tolist(), refs[0]))
    with pytest.raises(ValueError, match="derivatives"):
        chain(0.0, s.tolist(), HeadingJet((0.1,)))


@pytest.mark.parametrize("physical", [False, True])
def test_five_state_float_path_equals_the_numpy_path(physical):
    """Paper A's literal forms: dense measure rows (canonical) and rational reference images."""
    A, b = linear_models.MODELS["A1"]
    ctrl = paper_five_state(A, b, k=1000.0, period=0.01, physical=physical)
    ref = cosine_heading()
    for i, s in enumerate(_random_states(300, ("v", "r", "p", "phi", "psi"), seed=2) * 0.05):
        t = 0.01 * i
        assert _close(ctrl(t, s, ref), ctrl(t, s.tolist(), ref), 1e-11)


def _laws():
    return [
        LookaheadLOS(ROUTE, lookahead=250.0, switch_distance=40.0),
        IntegralLOS(ROUTE, lookahead=250.0, sigma=0.3, period=0.5, switch_distances=[30.0, 80.0, 10.0], band=400.0),
        EnclosureLOS(ROUTE, radius=400.0, outside="perpendicular"),
        EnclosureLOS(ROUTE, radius=400.0, outside="perpendicular", switch_distance=150.0),
    ]


def test_guidance_float_laws_equal_the_numpy_laws_along_a_wandering_track():
    """A random walk along the whole route (every leg switch, the ILOS integral, the enclosure's
    corner targets and its fallback far off the path), each law twice: numpy and floats."""
    rng = np.random.default_rng(4)
    s_along = np.cumsum(rng.uniform(0.0, 6.0, 1600))
    path = np.array([_on_route(s) for s in s_along])
    positions = path + np.cumsum(rng.normal(0.0, 8.0, path.shape), axis=0)
    velocities = rng.normal(0.0, 5.0, path.shape)
    for slow, fast in zip(_laws(), _laws()):
        legs, fallbacks = set(), 0
        for p, v in zip(positions, velocities):
            out = slow(p, tuple(v))
            psi_o, rate, e, leg, fallback = fast.guide_floats(*p.tolist(), *v.tolist())
            assert (psi_o, e, leg, fallback) == (out.psi_o, out.cross_track, out.leg, out.fallback)
            exact = not isinstance(slow, EnclosureLOS) or fallback  # numpy's rel @ rel may fuse
            assert rate == out.psi_o_rate if exact else rate == pytest.approx(out.psi_o_rate, rel=1e-12, abs=1e-15)
            legs.add(leg)
            fallbacks += fallback
        assert legs == set(range(ROUTE.legs))
        if isinstance(slow, IntegralLOS):
            assert slow.integral == fast.integral and slow.integral != 0.0
        if isinstance(slow, EnclosureLOS):
            assert 0 < fallbacks < len(positions)


def test_enclosure_float_law_raises_as_the_numpy_law():
    law = EnclosureLOS(ROUTE, radius=100.0)
    with pytest.raises(GuidanceError, match="farther than the enclosure"):
        law((500.0, 300.0), (1.0, 0.0))
    with pytest.raises(GuidanceError, match="farther than the enclosure"):
        law.guide_floats(500.0, 300.0, 1.0, 0.0)


def _on_route(s: float) -> np.ndarray:
    for j in range(ROUTE.legs):
        if s <= ROUTE.length[j] or j == ROUTE.legs - 1:
            return ROUTE.waypoints[j] + s * ROUTE.tangent[j]
        s -= ROUTE.length[j]
    raise AssertionError


def _closed_loop(controller, *, floats: bool, duration: float = 900.0, dt: float = 0.5):
    """A kinematic ship (first-order Nomoto yaw, rudder-driven sway) steered along ROUTE by
    ``controller``; the measured state is handed as a list (``floats``) or an array.
    Returns the commands and states of every call."""
    T, K, speed = 20.0, -0.05, 6.0  # [s], [1/s per rad of rudder] (b_r < 0), [m/s]
    x = np.zeros(len(CONTAINER))
    x[1], x[2], x[4], x[9] = -150.0, 0.4, speed, 70.0
    commands, states = [], []
    for i in range(round(duration / dt)):
        state = x.tolist() if floats else x.copy()
        command = controller(i * dt, state, None)
        delta = min(max(float(command[0]), -0.6), 0.6)
        psi, r = x[2], x[7]
        x[5] = 0.1 * delta * speed  # a little sway with the rudder: v enters the guidance's velocity
        x[0] += dt * (speed * math.cos(psi) - x[5] * math.sin(psi))
        x[1] += dt * (speed * math.sin(psi) + x[5] * math.cos(psi))
        x[2] += dt * r
        x[7] += dt * (K * delta - r) / T
        x[8] = delta
        commands.append(np.asarray(command, float))
        states.append(x.copy())
    return np.array(commands), np.array(states)


@pytest.mark.parametrize("law", range(4))
def test_guided_chain_closed_loop_floats_equal_numpy(law):
    """Whole closed-loop runs round the route: the float path's commands and trajectory are the
    numpy path's, to 1e-12 (bit for bit for the lookahead laws with lam = 1)."""
    runs = []
    for floats in (False, True):
        chain = ship_chain(
            k=2.0, lam=0.05 if law == 1 else 1.0, period=0.5, state_names=CONTAINER, extra_command=[70.0]
        )
        guided = GuidedAutopilot(_laws()[law], chain, state_names=CONTAINER)
        runs.append(_closed_loop(guided, floats=floats) + (guided.history,))
    (c0, s0, h0), (c1, s1, h1) = runs
    assert {leg for _, _, leg, _ in h0} == set(range(ROUTE.legs))  # the run goes round every corner
    assert [h[2:] for h in h0] == [h[2:] for h in h1]
    assert _close(c0, c1) and _close(s0, s1)
    if law == 0:
        assert np.array_equal(c0, c1) and np.array_equal(s0, s1)


def test_simulate_hands_the_container_chain_floats_and_matches_the_numpy_path():
    """The container ship's closed loop (ILOS + limit-aware chain, 30 s of container-ilos-route):
    simulate gives the controller a list, and the run equals the numpy path's to round-off."""
    from mjship.core.simulate import simulate
    from mjship.scenario.scenario import load_scenario

    scenario = load_scenario("container-ilos-route").with_changes("scenario", duration=30.0)
    s = scenario.settings
    logs, kinds = [], []
    for hide in (True, False):
        setup = scenario.build()
        controller = setup.controller

        class Probe:  # records the state type; ``hide`` makes it the numpy path's array
            period, reset = controller.period, controller.reset
            float_state = not hide

            def __call__(self, t, state, reference):
                kinds.append(type(state))
                return controller(t, np.asarray(state) if hide else state, reference)

        logs.append(
            simulate(
                setup.plant,
                Probe(),
                setup.reference,
                duration=s["duration"],
                control_period=s["control_period"],
                q0=setup.q0,
                nu0=setup.nu0,
                load=setup.load,
            )
        )
    assert kinds[0] is np.ndarray and kinds[-1] is list
    a, b = logs
    assert np.all(np.abs(a.state - b.state) <= 1e-12 * np.maximum(1.0, np.abs(a.state)))
    assert np.all(np.abs(a.command - b.command) <= 1e-12 * np.maximum(1.0, np.abs(a.command)))


@pytest.mark.parametrize("p", [0, 1, 2])
def test_paper_b_closed_loop_floats_equal_numpy(p):
    """C1/C2/C3 on the native CyberShip (``eight``, 60 s): the float path (lists, the tabulated
    reference) and the numpy path (arrays, ``reference.position``) run the same loop bit for bit."""
    from mjship.core.simulate import simulate
    from mjship.scenario.scenario import load_scenario

    scenario = load_scenario("eight").with_changes("scenario", duration=60.0)
    scenario = scenario.with_changes("controller", integrators=p, roots=[0.9] * (p + 1))
    s = scenario.settings
    logs, kinds = [], []
    for numpy_path in (True, False):
        setup = scenario.build()
        controller, reference = setup.controller, setup.reference

        def call(t, state, ref, controller=controller, numpy_path=numpy_path):
            kinds.append((type(state), type(ref).__name__))
            if numpy_path:
                return controller(t, np.array(state), reference)  # the scenario's own reference
            return controller(t, state, ref)

        call.period, call.reset = controller.period, controller.reset  # type: ignore[attr-defined]
        logs.append(
            simulate(
                setup.plant,
                call,
                reference,
                duration=s["duration"],
                control_period=s["control_period"],
                q0=setup.q0,
                nu0=setup.nu0,
            )
        )
    assert kinds[0] == (list, "SampledReference") and kinds[-1] == (list, "SampledReference")
    a, b = logs
    assert np.array_equal(a.state, b.state) and np.array_equal(a.command, b.command)
    assert np.max(a.position_error) < 0.5  # a tracking run, not a standstill
