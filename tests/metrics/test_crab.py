"""The heading a sway-free hull must hold on a path (its zero dynamics) against closed forms and
against closed-loop MuJoCo runs."""

import math

import numpy as np
import pytest

from mjship.core.frames import wrap_angle_upper as wrap
from mjship.core.references import Circle, StraightLine
from mjship.environment import Current
from mjship.environment.loads import ConstantLoad, SumOfLoads
from mjship.metrics.crab import path_following_heading, water_course
from mjship.vessels.cybership.params import LEFEBER, PAPER_B


def _current(speed, direction):
    load = Current(speed=speed, direction=direction)
    load.reset(np.random.default_rng(0), 100.0)
    return load


@pytest.mark.parametrize("params", [PAPER_B, LEFEBER], ids=lambda p: p.name)
def test_straight_leg_in_a_current_closes_on_the_water_course_as_sin_e0_exp(params):
    """No side load, a straight leg: e = chi_w - psi obeys e_dot = -a tan(e), a = d22 / (m22 - m11),
    so sin e(t) = sin e(0) exp(-a t) exactly; the steady heading is the water course."""
    ref = StraightLine(start=(0.0, 0.0), heading=0.3, speed=0.1)
    load = _current(0.03, math.radians(120.0))
    chi = float(water_course(ref, [0.0], load)[0])
    assert chi == pytest.approx(
        math.atan2(
            0.1 * math.sin(0.3) - 0.03 * math.sin(math.radians(120.0)),
            0.1 * math.cos(0.3) - 0.03 * math.cos(math.radians(120.0)),
        ),
        abs=1e-15,
    )
    t = np.linspace(0.0, 20.0, 201)
    e0 = 0.6
    psi = path_following_heading(params, ref, t, load=load, psi0=chi - e0)
    a = params.d22 / (params.m22 - params.m11)
    expected = chi - np.arcsin(math.sin(e0) * np.exp(-a * t))
    np.testing.assert_allclose(psi, expected, atol=1e-7)


def test_constant_side_load_gives_the_closed_form_crab_angle():
    """A steady body-frame side force Y on a straight leg: v_r = Y / d22, so
    psi = chi_w - asin(Y / (d22 |w|))."""
    ref = StraightLine(start=(0.0, 0.0), heading=-1.0, speed=0.08)
    side = 0.25  # N to port
    load = SumOfLoads([_current(0.01, math.radians(90.0)), ConstantLoad([0.0, side, 0.0], frame="body")])
    t = np.linspace(0.0, 60.0, 61)
    psi = path_following_heading(LEFEBER, ref, t, load=load)
    w = np.asarray(ref.velocity(0.0)) - [0.0, 0.01]
    expected = math.atan2(w[1], w[0]) - math.asin(side / (LEFEBER.d22 * math.hypot(*w)))
    assert psi[-1] == pytest.approx(expected, abs=1e-9)


@pytest.mark.parametrize("direction", [1, -1])
def test_steady_turn_drift_angle_is_the_closed_form(direction):
    """Calm water, a circle at speed U, radius R: the steady sway row -m11 u r - d22 v = 0 gives
    tan(psi - chi) = m11 r / d22 with r = +-U / R: the bow points into the turn."""
    ref = Circle(start=(0.0, 0.0), radius=1.0, speed=0.1, direction=direction)
    t = np.linspace(0.0, 40.0, 41)
    psi = path_following_heading(LEFEBER, ref, t)
    r = direction * 0.1 / 1.0
    drift = math.atan(LEFEBER.m11 * r / LEFEBER.d22)
    err = wrap(psi - ref.path_heading(t))
    # Lefeber's damping: the heading settles within a few (m22 - m11) / d22 = 1.6 s.
    assert err[-1] == pytest.approx(drift, abs=1e-7)
    assert abs(drift) > math.radians(10.0)  # not the tangent


def test_a_hull_that_cannot_reach_the_path_bow_first_is_refused():
    ref = StraightLine(start=(0.0, 0.0), heading=0.0, speed=0.05)
    with pytest.raises(ValueError, match="surge speed through the water"):
        # a following current as fast as the path: the hull does not move through the water
        path_following_heading(LEFEBER, ref, np.linspace(0.0, 5.0, 6), load=_current(0.05, 0.0))
    swapped = LEFEBER.__class__(**{**LEFEBER.as_dict(), "name": "swapped", "m11": 40.0})
    with pytest.raises(ValueError, match="is not above m11"):
        path_following_heading(swapped, ref, np.linspace(0.0, 5.0, 6))


@pytest.mark.parametrize("waves", [False, True], ids=["current+wind", "current+wind+waves"])
def test_closed_loop_c2_on_the_eight_holds_the_path_following_heading(waves):
    """Paper B's C2 in MuJoCo on the moderate-sea eight keeps the hull on the path, so its heading is
    the zero-dynamics heading computed by scipy from the same loads (low-frequency part), not the
    tangent.  With waves the model-based observer is in the loop and the hull moves at wave frequency
    about it (a fraction of a degree)."""
    from mjship.experiments.sea_keeping.report import MODEL_OBSERVER, _scenario

    sc = _scenario("cybership-eight-moderate-sea", duration=100.0, observer=MODEL_OBSERVER if waves else None)
    if not waves:
        sc.data["disturbance"] = [d for d in sc.data["disturbance"] if d["type"] != "waves"]
    log, setup = sc.run()
    psi = path_following_heading(
        setup.plant.dynamics.params, setup.reference, log.t, load=setup.load, psi0=float(log.column("psi")[0])
    )
    sim = log.column("psi")
    tangent = setup.reference.path_heading(log.t)
    gap = np.sqrt(np.mean(wrap(sim - psi) ** 2))
    crab = np.sqrt(np.mean(wrap(tangent - psi) ** 2))
    assert gap < (math.radians(2.0) if waves else math.radians(0.1))
    assert crab > 5 * gap  # the crab is real: far more than the controller's own heading error
