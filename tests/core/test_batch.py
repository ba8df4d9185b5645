"""The batched closed loop on the engine fleet: batch == single runs, divergence flags, compaction."""

import math

import numpy as np
import pytest

from mjship.controllers import LinearAlgebraController
from mjship.core.batch_sim import simulate_batch
from mjship.core.engine_fleet import fleet_of_plants
from mjship.core.references import EightShape
from mjship.core.simulate import Plant, model_path, simulate
from mjship.environment.loads import ConstantLoad, PaperBDisturbance
from mjship.vessels.cybership.dynamics import PlanarShip
from mjship.vessels.cybership.params import LEFEBER, PAPER_B

SCENE = model_path("cybership/scene.xml")


def _fleet(params, timestep):
    """The Monte Carlo's fleet on the engine: hull ``i`` the single run's plant of ``params[i]`` (its own
    ``mjship.hull`` plugin) at RK4, rolled by mujoco.rollout (:class:`mjship.core.engine_fleet.EngineFleet`)."""
    return fleet_of_plants(lambda p: Plant(SCENE, PlanarShip(p), timestep=timestep), list(params), integrator="rk4")


def _single_plant(p, timestep):
    plant = Plant(SCENE, PlanarShip(p), timestep=timestep)
    plant.use_integrator("rk4")
    return plant


def test_batched_paper_b_disturbance_draws_each_samples_table_as_alone():
    params = [PAPER_B, PAPER_B.scaled(1.15), LEFEBER]
    seeds = [3, 99, 3]
    amp = np.stack([np.array((0.005, 0.0025, 0.02)) * [p.m11, p.m22, p.m33] for p in params])
    batch = PaperBDisturbance.batched(amp, hold=0.1, seeds=seeds)
    batch.reset(None, 20.0)
    for i, (p, seed) in enumerate(zip(params, seeds)):
        alone = PaperBDisturbance(p, hold=0.1)
        alone.reset(np.random.default_rng(seed), 20.0)
        for t in (0.0, 0.05, 0.1, 7.3, 19.99, 20.0):
            assert batch(t, None, None)[i].tolist() == list(alone(t, None, None))


def _eight_setup(n, roots, *, anti_windup=False):
    reference = EightShape(period=400.0)
    controller = LinearAlgebraController(
        params=PAPER_B, period=0.1, roots=roots, anti_windup=anti_windup, limits=(1.0, 1.0)
    )
    return reference, controller


def test_sample_in_a_batch_is_bit_identical_to_the_same_sample_in_another_batch():
    roots = np.array([[0.9, 0.7, 0.95, 0.6], [0.8, 0.99, 0.6, 0.75]])
    q0 = np.array([-1.0, -1.0, 0.3])
    kw = dict(duration=30.0, control_period=0.1, q0=q0, nu0=np.zeros(3), full=True)
    reference, controller = _eight_setup(4, roots)
    many = simulate_batch(_fleet([PAPER_B] * 4, 0.02), controller, reference, **kw)
    reference, controller = _eight_setup(1, roots[:, 2:3])
    one = simulate_batch(_fleet([PAPER_B], 0.02), controller, reference, **kw)
    np.testing.assert_array_equal(many.states[:, 2], one.states[:, 0])
    assert many.cost[2] == one.cost[0]


@pytest.mark.slow
def test_batch_equals_single_vessel_simulate_to_rounding():
    """Each sample of a batch against mjship.core.simulate.simulate on the single-hull scene.

    Each hull is the single run's own model (plugin, RK4, step) stepped by rollout; the batched
    controller's numpy atan2 may differ from math's by an ulp, so over 300 control periods of a
    stable closed loop the positions agree to round-off (1e-12 m).
    """
    roots = np.array([[0.9, 0.7, 0.95], [0.85, 0.99, 0.6]])
    scales = [1.0, 1.15, 0.9]
    q0, nu0 = np.array([-1.0, 0.5, 0.2]), np.array([0.05, 0.0, 0.0])
    reference = EightShape(period=400.0)
    params = [PAPER_B.scaled(s) if s != 1.0 else PAPER_B for s in scales]
    amp = np.stack([np.array((0.005, 0.0025, 0.02)) * [p.m11, p.m22, p.m33] for p in params])
    seeds = [5, 6, 7]
    ctrl = LinearAlgebraController(params=PAPER_B, period=0.1, roots=roots, limits=(1.0, 1.0), anti_windup=True)
    batch = simulate_batch(
        _fleet(params, 0.05),
        ctrl,
        reference,
        duration=30.0,
        control_period=0.1,
        q0=q0,
        nu0=nu0,
        load=PaperBDisturbance.batched(amp, hold=0.1, seeds=seeds),
        full=True,
    )
    for i in range(3):
        plant = _single_plant(params[i], 0.05)
        single_ctrl = LinearAlgebraController(
            params=PAPER_B, period=0.1, roots=roots[:, i], limits=(1.0, 1.0), anti_windup=True
        )
        log = simulate(
            plant,
            single_ctrl,
            reference,
            duration=30.0,
            control_period=0.1,
            q0=q0,
            nu0=nu0,
            load=PaperBDisturbance(params[i], hold=0.1),
            seed=seeds[i],
        )
        np.testing.assert_allclose(batch.states[:, i], log.state, rtol=0, atol=1e-12)
        np.testing.assert_allclose(batch.cost[i], log.summary((1.0, 1.0))["cost_eq29"], rtol=1e-12)
        np.testing.assert_allclose(batch.applied[:, i], log.applied, rtol=0, atol=1e-9)


def test_batched_controller_equals_scalar_controllers_with_anti_windup():
    """Replay a batch run's states to one scalar controller per sample: same commands."""
    rng = np.random.default_rng(4)
    n = 6
    roots = rng.uniform(0.5, 0.99, (3, n))
    reference, batch = _eight_setup(n, roots, anti_windup=True)
    run = simulate_batch(
        _fleet([PAPER_B] * n, 0.1),
        batch,
        reference,
        duration=30.0,
        control_period=0.1,
        q0=np.array([0.0, 0.0, math.pi / 4]),
        nu0=np.array([0.089, 0, 0]),
        full=True,
    )  # on the eight, which saturates some samples, not all
    saturated = np.any(np.abs(run.commands[:-1]) > 1.0, axis=2)  # (T-1, n)
    assert np.any(saturated.any(axis=1) & ~saturated.all(axis=1))  # the anti-windup gate differs across samples
    for i in range(n):
        single = LinearAlgebraController(
            params=PAPER_B, period=0.1, roots=roots[:, i], anti_windup=True, limits=(1.0, 1.0)
        )
        replay = np.array([single(t, state, reference) for t, state in zip(run.t[:-1], run.states[:-1, i])])
        np.testing.assert_allclose(replay, run.commands[:-1, i], rtol=1e-10, atol=1e-12)


def test_diverging_samples_are_flagged_and_frozen_while_the_rest_carry_on():
    # (this and the next two: physics steps of 0.1 s, one a control period: what they test is the loop)
    roots = np.full((2, 4), 0.9)
    params = [PAPER_B] * 4
    # sample 3: a 3 N head-on load beats the 1 N thruster: the ship is pushed off and lost
    load = ConstantLoad(np.array([[0, 0, 0], [0, 0, 0], [0, 0, 0], [-3.0, 0, 0]]))
    reference, controller = _eight_setup(4, roots)
    kw = dict(duration=60.0, control_period=0.1, nu0=np.zeros(3), divergence_error=5.0, full=True)
    q0 = np.tile([0.0, 0.0, 0.4636], (4, 1))
    q0[1, 0] = np.nan  # sample 1: a non-finite state from the start
    result = simulate_batch(_fleet(params, 0.1), controller, reference, load=load, q0=q0, **kw)
    assert result.diverged.tolist() == [False, True, False, True]
    assert result.reason.tolist() == ["", "non-finite", "", "error"]
    assert np.isnan(result.cost[[1, 3]]).all() and np.isfinite(result.cost[[0, 2]]).all()
    # a 2 N net push on 19 kg * 1.0 (m11) with damping: |x| reaches 5 m after ~ sqrt(2*5*19/2) ~ 10 s
    assert 5.0 < result.diverged_at[3] < 20.0
    assert result.diverged_at[1] == 0.0
    reference, controller = _eight_setup(1, roots[:, :1])
    alone = simulate_batch(_fleet([PAPER_B], 0.1), controller, reference, q0=q0[0], **kw)
    np.testing.assert_array_equal(result.states[:, 0], alone.states[:, 0])
    np.testing.assert_array_equal(result.states[:, 2], alone.states[:, 0])
    frozen = result.states[int(result.diverged_at[3] / 0.1) + 1 :, 3]
    assert np.all(frozen == frozen[0])


@pytest.mark.slow
def test_dropping_diverged_samples_from_the_fleet_changes_nothing():
    roots = np.array([[0.9, 0.6, 0.95, 0.7, 0.8], [0.85, 0.99, 0.6, 0.9, 0.75]])
    load = ConstantLoad(np.array([[0, 0, 0], [-3.0, 0, 0], [0, 0, 0], [0, 3.0, 0], [-3.0, 0, 0]]))
    runs = []
    for compact_below in (0.0, 0.5, 0.9):
        reference, controller = _eight_setup(5, roots)
        runs.append(
            simulate_batch(
                _fleet([PAPER_B] * 5, 0.1),
                controller,
                reference,
                load=load,
                duration=40.0,
                control_period=0.1,
                q0=np.array([0.0, 0.0, math.pi / 4]),
                nu0=np.array([0.089, 0, 0]),
                divergence_error=3.0,
                full=True,
                compact_below=compact_below,
            )
        )
    assert runs[0].diverged.tolist() == [False, True, False, True, True]
    for run in runs[1:]:
        np.testing.assert_array_equal(run.error, runs[0].error)
        np.testing.assert_array_equal(run.states, runs[0].states)
        np.testing.assert_array_equal(run.diverged_at, runs[0].diverged_at)


def test_a_shared_gain_controller_runs_a_batch_and_is_never_split():
    # one k for all samples: the controller cannot be split, so flagged samples stay frozen in the fleet
    load = ConstantLoad(np.array([[0, 0, 0], [-3.0, 0, 0], [-3.0, 0, 0]]))
    controller = LinearAlgebraController(params=PAPER_B, period=0.1, roots=[0.9, 0.9], limits=(1.0, 1.0))
    kw = dict(
        duration=30.0,
        control_period=0.1,
        q0=np.array([0.0, 0.0, math.pi / 4]),
        nu0=np.array([0.089, 0, 0]),
        divergence_error=3.0,
    )
    shared = simulate_batch(_fleet([PAPER_B] * 3, 0.1), controller, EightShape(period=400.0), load=load, **kw)
    reference, per_sample = _eight_setup(3, np.full((2, 3), 0.9))
    split = simulate_batch(_fleet([PAPER_B] * 3, 0.1), per_sample, reference, load=load, **kw)
    assert shared.diverged.tolist() == [False, True, True]
    np.testing.assert_array_equal(shared.error, split.error)
