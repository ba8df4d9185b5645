"""Manoeuvre metrics against independent computations; scenario and CLI errors."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from mjship.cli.main import main
from mjship.controllers.manoeuvre import ZigZag
from mjship.metrics import manoeuvres
from mjship.scenario.scenario import Scenario, ScenarioError, load_scenario
from mjship.vessels.container.dynamics import ContainerShip
from mjship.vessels.container.params import steering_machine

N_RPM = 70.0
PSI_Z = math.radians(10.0)


def ode_zigzag(dyn, *, duration: float, period: float, execute: float, commands=None):
    """The sampled zig-zag loop on solve_ivp; heading extrema from the event psi_dot = 0 (exact).

    ``commands`` (one row per control period) replaces the zig-zag controller.
    """
    ctl = ZigZag(
        rudder=PSI_Z, heading=PSI_Z, heading_index=2, yaw_sign=dyn.yaw_sign, at=execute, hold=[N_RPM], period=period
    )
    z = np.array([0, 0, 0, 0, dyn.steady_speed(N_RPM), 0, 0, 0, 0, N_RPM], float)
    names = dyn.state_names
    extrema, ts, psis = [], [], []

    def yaw_rate(t, z, *_):
        return z[7] * math.cos(z[3])

    for k in range(int(round(duration / period))):
        t0 = k * period
        command = ctl(t0, z) if commands is None else commands[k]
        sol = solve_ivp(
            dyn.rhs,
            (t0, t0 + period),
            z,
            method="DOP853",
            rtol=1e-10,
            atol=1e-10,
            events=yaw_rate,
            args=(lambda t, c=command: c,),
        )
        ts.append(t0)
        psis.append(z[names.index("psi")])
        extrema += [float(e[2]) for e in sol.y_events[0]] if sol.t_events[0].size else []
        z = sol.y[:, -1]
    return np.array(ts), np.array(psis), extrema


@pytest.mark.slow
def test_zigzag_overshoot_from_the_log_equals_the_ode_extrema():
    """10/10 zig-zag: overshoots from the MuJoCo log vs the exact heading extrema of solve_ivp."""
    execute, duration = 20.0, 300.0
    dyn = ContainerShip(steering=steering_machine("imo_35"))
    t, psi, extrema = ode_zigzag(dyn, duration=duration, period=0.5, execute=execute)
    exact = [abs(e) - PSI_Z for e in extrema if abs(e) > PSI_Z]
    assert len(exact) >= 2
    # The metric on the sampled ODE heading recovers the exact extrema (extraction alone).
    ode_metrics = manoeuvres.zigzag(t, psi, execute=execute, heading=PSI_Z)
    np.testing.assert_allclose(ode_metrics["overshoot_deg"][:2], np.degrees(exact[:2]), atol=2e-3)
    # The MuJoCo run of the same scenario (h = 0.05 s): its reversals fall on control samples, which
    # a heading error of O(h) can move by one period, so the reference replays the logged commands.
    sc = (
        load_scenario("container-zigzag-10-10")
        .with_changes("scenario", duration=duration, timestep=0.05)  # the h of the comment (its own is 0.1 s)
        .with_changes("controller", at=execute)
    )
    log, setup = sc.run()
    mj = manoeuvres.from_log(log, kind="zigzag", execute=execute, heading=PSI_Z)
    _, _, replay = ode_zigzag(dyn, duration=duration, period=0.5, execute=execute, commands=log.command)
    exact = [abs(e) - PSI_Z for e in replay if abs(e) > PSI_Z]
    print("overshoot exact", np.degrees(exact[:2]), "MuJoCo", mj["overshoot_deg"][:2])
    np.testing.assert_allclose(mj["overshoot_deg"][:2], np.degrees(exact[:2]), atol=0.01)


def test_turning_circle_metrics_of_an_exact_circle():
    """A track that turns on a circle of radius R at once: advance = transfer = R, tactical diameter = 2R."""
    R, w = 400.0, -0.01  # clockwise
    t = np.linspace(0, 1500, 30001)
    psi = w * t
    x, y = R * np.sin(-psi), -R * (1 - np.cos(psi))
    m = manoeuvres.turning_circle(t, x, y, psi, execute=0.0, phi=np.full_like(t, -0.02), r=np.full_like(t, w))
    assert m["direction"] == "starboard"
    assert m["advance_m"] == pytest.approx(R, rel=1e-6) and m["transfer_m"] == pytest.approx(R, rel=1e-6)
    assert m["tactical_diameter_m"] == pytest.approx(2 * R, rel=1e-6)
    assert m["steady_turning_diameter_m"] == pytest.approx(2 * R, rel=1e-9)
    assert m["steady_heel_outward_deg"] == pytest.approx(math.degrees(0.02))
    with pytest.raises(ValueError, match="540 deg"):
        manoeuvres.turning_circle(t[:10000], x[:10000], y[:10000], psi[:10000], execute=0.0)


def test_shipped_turning_circle_reports_its_metrics(tmp_path):
    out = tmp_path / "tc"
    assert main(["manoeuvre", "container-turning-circle", "--out", str(out)]) == 0
    m = json.loads((out / "summary.json").read_text())["manoeuvre"]
    # A starboard turn: the ship heels outward (to port) and the tactical diameter exceeds the transfer.
    assert m["direction"] == "starboard" and m["steady_heel_outward_deg"] > 0
    assert m["tactical_diameter_m"] > m["transfer_m"] > 0 and m["advance_m"] > 0
    assert (out / "manoeuvre.png").exists() and (out / "log.csv").exists()


BASE = {
    "scenario": {"name": "t", "duration": 10.0, "timestep": 0.05, "control_period": 0.5},
    "vessel": {"model": "container"},
    "controller": {"type": "rudder_step"},
}


@pytest.mark.parametrize(
    "section, key, value, message",
    [
        ("vessel", "steering", "fast", "[vessel].steering"),
        ("vessel", "n_rpm", -5.0, "[vessel].n_rpm"),
        ("vessel", "rudder_time_constant", 0.0, "cannot have a finite rate limit"),
        ("vessel", "rudder_time_constant", 0.01, "time constant"),
        ("controller", "rudder_deg", 0.0, "[controller].rudder_deg"),
        ("initial", "phi_deg", "x", "[initial].phi_deg"),
        ("initial", "u", -1.0, "[initial].u"),
    ],
)
def test_bad_scenario_values_name_the_key(section, key, value, message):
    data = json.loads(json.dumps(BASE))
    data.setdefault(section, {})[key] = value
    with pytest.raises(ScenarioError) as err:
        Scenario(data).build()
    assert message in str(err.value)


def test_zigzag_on_a_ship_without_a_rudder_is_a_clear_error(tmp_path):
    data = json.loads(json.dumps(BASE))
    data["vessel"] = {"model": "cybership"}
    data["controller"] = {"type": "zigzag"}
    with pytest.raises(ScenarioError, match="rudder ship"):
        Scenario(data).build()
    out = tmp_path / "bad"
    assert main(["manoeuvre", "eight", "--out", str(out)]) == 2
    assert not out.exists()


def test_same_scenario_same_log_bit_for_bit():
    sc = load_scenario("linear-a1-zigzag-10-10").with_changes("scenario", duration=120.0)
    a, _ = sc.run()
    b, _ = sc.run()
    assert np.array_equal(a.state, b.state) and np.array_equal(a.command, b.command)
