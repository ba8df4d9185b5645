"""The vessel contract, in the style of dm_control's ``suite_test.py``: every registered vessel
(``mjship.vessels.names()``) keeps the promises the rest of mjship relies on, checked the same way
for each, from what the vessel itself declares (no per-vessel tables here):

* it ships a scenario, and the scenario runs and documents every ``log.csv`` column (unit, meaning);
* its MJCF loads in plain MuJoCo with ``mjship.plugin_library()`` (a process that imports only
  mujoco), with the plugin where the vessel's native hull ships one in the MJCF;
* its actuators are the ones its dynamics declare, with units, and their ``ctrlrange`` is the
  limits the vessel's parameters give (``VesselType.actuator_limits``) or, where the MJCF is the
  only place they are written, what plain MuJoCo reads from it;
* its render hints name hinges and propeller discs of its hull, turning about the right axes;
* its plant agrees with a ``solve_ivp`` of its equations (``VesselDynamics.rhs``, the numpy
  specification: independent of MuJoCo's coupling and integrator and of the C plugin, not a second
  formulation of the physics -- no vessel exposes one; test_hull.py's Fossen 6-DOF and the
  per-vessel tests hold those);
* where it has a suite domain: observations match the spec, rewards lie in [0, 1], episodes are
  deterministic for a seed.
"""

from __future__ import annotations

import functools
import importlib
import json
import os
import subprocess
import sys

import mujoco
import numpy as np
import pytest
from scipy.integrate import solve_ivp

import mjship
from mjship import native
from mjship.core.output import log_columns
from mjship.core.runfolder import UNDOCUMENTED, describe_columns
from mjship.core.simulate import simulate

VESSELS = mjship.vessels.names()
needs_native = pytest.mark.skipif(
    not native.available(quiet=True), reason=f"native hydrodynamics unavailable: {native.why_unavailable()}"
)


@functools.cache
def _scenarios(name: str) -> tuple[str, ...]:
    """The shipped scenarios of vessel ``name``, sorted."""
    return tuple(sorted(s for s in mjship.shipped_scenarios() if mjship.load_scenario(s).vessel()[1]["model"] == name))


def _scenario(name: str):
    return mjship.load_scenario(_scenarios(name)[0])


@functools.cache
def _built(name: str):
    """``(scenario, setup)`` of the vessel's first shipped scenario (read-only use: not simulated)."""
    scenario = _scenario(name)
    return scenario, scenario.build()


def _hull_root(model: mujoco.MjModel, dynamics) -> int:
    joint = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, dynamics.joints[0])
    return int(model.body_rootid[model.jnt_bodyid[joint]])


# ------------------------------------------------------------ the registry and scenarios
@pytest.mark.parametrize("name", VESSELS)
def test_vessel_is_registered_with_a_shipped_scenario(name):
    vessel = mjship.vessels.get(name)
    assert vessel.name == name and vessel.description
    assert _scenarios(name), f"{name}: no shipped scenario under mjship/scenario/files/"


def _check_columns(log) -> None:
    names = log_columns(log)[0]
    columns = describe_columns(names, log.actuator_info)
    assert list(columns) == names
    undocumented = [c for c, d in columns.items() if d["unit"] == UNDOCUMENTED[0] or not d["meaning"]]
    assert not undocumented, f"columns without a unit or meaning: {undocumented}"
    for a in log.actuator_names:  # both columns of an actuator carry its declared unit
        assert columns[a]["unit"] == columns[f"{a}_cmd"]["unit"] == log.actuator_info[a].unit


def _short_run(scenario_name: str):
    scenario = mjship.load_scenario(scenario_name)
    scenario = scenario.with_changes("scenario", duration=2 * scenario.settings["control_period"])
    log, _ = scenario.run()
    assert len(log.t) == 3  # two control periods ran
    return log


@pytest.mark.parametrize("name", VESSELS)
def test_shipped_scenario_runs_and_documents_every_column(name):
    """The vessel's first shipped scenario, two control periods: every column of log.csv has a unit
    and a meaning in columns.json (the actuators' from the vessel's dynamics)."""
    _check_columns(_short_run(_scenarios(name)[0]))


@pytest.mark.slow
@pytest.mark.parametrize("scenario_name", sorted(mjship.shipped_scenarios()))
def test_every_shipped_scenario_documents_every_column(scenario_name):
    """Every shipped scenario, two control periods (slow only because some builds design their
    controller first, ~5 s on a loaded 2-core machine)."""
    _check_columns(_short_run(scenario_name))


# ------------------------------------------------------------ the MJCF in plain MuJoCo
#: What a plain MuJoCo user runs: mujoco only (``-I``: not even the working directory on the path).
PLAIN = """
import json, sys
import mujoco

library, scenes = sys.argv[1], json.loads(sys.argv[2])
mujoco.mj_loadPluginLibrary(library)
out = {}
for scene in scenes:
    m = mujoco.MjModel.from_xml_path(scene)
    out[scene] = {
        "nq": m.nq, "nv": m.nv, "nplugin": m.nplugin,
        "actuators": [m.actuator(i).name for i in range(m.nu)],
        "ctrlrange": m.actuator_ctrlrange.tolist(), "ctrllimited": m.actuator_ctrllimited.tolist(),
    }
print(json.dumps({"models": out, "mjship": sorted(k for k in sys.modules if k.startswith("mjship"))}))
"""


@pytest.fixture(scope="module")
def plain_models() -> dict:
    """Every vessel's plant MJCF as plain MuJoCo loads it with mjship's plugin library (one process)."""
    if not native.available(quiet=True):
        pytest.skip(f"native hydrodynamics unavailable: {native.why_unavailable()}")
    scenes = sorted({str(_built(name)[1].plant.scene) for name in VESSELS})
    out = subprocess.run(
        [sys.executable, "-I", "-c", PLAIN, mjship.plugin_library(), json.dumps(scenes)],
        capture_output=True,
        text=True,
        timeout=300,
        env={k: v for k, v in os.environ.items() if k != "PYTHONPATH"},
    )
    assert out.returncode == 0, out.stderr
    result = json.loads(out.stdout)
    assert result["mjship"] == []  # no mjship code ran there
    return result["models"]


def _ships_plugin_in_mjcf(dynamics) -> bool:
    """Whether the vessel's native hull declares its plugin in the shipped MJCF (its ``MJCF``)."""
    return dynamics.native_hull is not None and hasattr(importlib.import_module(dynamics.native_hull), "MJCF")


@pytest.mark.parametrize("name", VESSELS)
def test_mjcf_loads_in_plain_mujoco_with_the_plugin_library(name, plain_models):
    _, setup = _built(name)
    plant, dyn = setup.plant, setup.plant.dynamics
    plain = plain_models[str(plant.scene)]
    assert (plain["nq"], plain["nv"]) == (plant.model.nq, plant.model.nv)
    assert set(dyn.actuators) <= set(plain["actuators"])
    if _ships_plugin_in_mjcf(dyn):
        assert plain["nplugin"] >= 1  # the hydrodynamics come with the file
    if mjship.vessels.get(name).actuator_limits is None:  # the MJCF is where the limits are written
        for a in dyn.actuators:
            i, j = plain["actuators"].index(a), mujoco.mj_name2id(plant.model, mujoco.mjtObj.mjOBJ_ACTUATOR, a)
            assert plain["ctrllimited"][i] == 1
            np.testing.assert_array_equal(plant.model.actuator_ctrlrange[j], plain["ctrlrange"][i])


# ------------------------------------------------------------ actuators and render hints
@pytest.mark.parametrize("name", VESSELS)
def test_actuators_are_the_declared_ones_within_the_declared_limits(name):
    scenario, setup = _built(name)
    vessel, model, dyn = mjship.vessels.get(name), setup.plant.model, setup.plant.dynamics
    assert dyn.actuators == tuple(dyn.actuator_info)  # names written once: the metadata's keys
    root = _hull_root(model, dyn)
    for a, info in dyn.actuator_info.items():
        assert info.unit and info.unit != UNDOCUMENTED[0] and info.meaning, a
        i = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, a)
        assert i >= 0, f"{a}: not an actuator of {setup.plant.scene}"
        assert model.actuator_ctrllimited[i] == 1, f"{a}: no ctrlrange"
        target = model.actuator_trnid[i, 0]
        body = (
            model.site_bodyid[target]
            if model.actuator_trntype[i] == mujoco.mjtTrn.mjTRN_SITE
            else model.jnt_bodyid[target]
        )
        assert model.body_rootid[body] == root, f"{a}: drives something outside the hull"
    if vessel.actuator_limits is not None:
        limits = vessel.actuator_limits(scenario.vessel()[1])
        assert set(limits) == set(dyn.actuators)
        for a, (lo, hi) in limits.items():
            i = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, a)
            np.testing.assert_allclose(model.actuator_ctrlrange[i], [lo, hi], rtol=1e-12, atol=0)


def _axis_in_body(model, data, body: int, world_axis) -> np.ndarray:
    return data.xmat[body].reshape(3, 3).T @ np.asarray(world_axis)


@pytest.mark.parametrize("name", VESSELS)
def test_render_hints_name_hinges_and_discs_of_the_hull(name):
    """A rudder turns about the hull's vertical (body z), a propeller about the shaft (body x); a
    propeller disc is a cylinder whose z axis is the shaft (the renderer draws its blades there)."""
    _, setup = _built(name)
    model, dyn = setup.plant.model, setup.plant.dynamics
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    root = _hull_root(model, dyn)
    hull = int(model.jnt_bodyid[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, dyn.joints[0])])
    hints = dyn.render_hints
    for joint, axis in ((hints.rudder_joint, 2), (hints.propeller_joint, 0)):
        if joint is None:
            continue
        j = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, joint)
        assert j >= 0 and model.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE, joint
        assert model.body_rootid[model.jnt_bodyid[j]] == root, joint
        in_body = _axis_in_body(model, data, hull, data.xaxis[j])
        assert abs(in_body[axis]) == pytest.approx(1.0, abs=1e-9), (joint, in_body)
    for geom in hints.propeller_geoms:
        g = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, geom)
        assert g >= 0 and model.geom_type[g] == mujoco.mjtGeom.mjGEOM_CYLINDER, geom
        assert model.body_rootid[model.geom_bodyid[g]] == root, geom
        shaft = _axis_in_body(model, data, hull, data.geom_xmat[g].reshape(3, 3)[:, 2])
        assert abs(shaft[0]) == pytest.approx(1.0, abs=1e-5), (geom, shaft)  # euler="0 1.5708 0": 1e-11


# ------------------------------------------------------------ dynamics vs solve_ivp
def _errors(scenario, duration: float, timestep: float) -> tuple[float, float, str]:
    """Largest position [m] and angle [rad] error of the vessel's plant (the scenario's integrator at
    ``timestep``), closed loop under the scenario's own controller and reference in calm water from
    the scenario's initial state turned 0.2 rad off (so that every controller steers), against DOP853 of ``dynamics.rhs`` driven by the logged applied forces held per control period
    (what the plant held); and the integrator."""
    scenario = scenario.with_changes("scenario", timestep=timestep, duration=duration)
    setup = scenario.build()
    plant, period = setup.plant, scenario.settings["control_period"]
    q0 = np.array(setup.q0, float)
    q0[plant.dynamics.q_names.index("psi")] += 0.2
    log = simulate(
        plant, setup.controller, setup.reference, duration=duration, control_period=period, q0=q0, nu0=setup.nu0
    )
    z, exact = log.state[0], [log.state[0]]
    for k in range(len(log.t) - 1):
        # rtol 1e-10: the reference's own error (~1e-10 of a ~100 m track) is far below every bound below
        sol = solve_ivp(
            plant.dynamics.rhs,
            (log.t[k], log.t[k + 1]),
            z,
            method="DOP853",
            rtol=1e-10,
            atol=1e-10,
            args=(lambda t, f=log.applied[k]: f,),
        )
        z = sol.y[:, -1]
        exact.append(z)
    exact = np.array(exact)
    err = log.state - exact
    n_q = len(plant.dynamics.q_names)
    turned = np.ptp(exact[:, plant.dynamics.q_names.index("psi")])
    assert np.hypot(*np.ptp(exact[:, :2], axis=0)) > 0 and turned > 0.01, turned  # it moved and turned
    return float(np.hypot(err[:, 0], err[:, 1]).max()), float(np.abs(err[:, 2:n_q]).max()), plant.integrator


@pytest.mark.parametrize("name", VESSELS)
@pytest.mark.parametrize("horizon", ["80 periods", pytest.param("120 s", marks=pytest.mark.slow)])
def test_plant_agrees_with_solve_ivp_of_its_equations(name, horizon):
    """RK4 (the default where the vessel has a native hull): issue 19's target, < 1 mm and < 1e-4 rad
    (over 120 s in the slow variant); Euler (the Python path): the error is first order, doubling
    the step doubles it (the band is the ratio's O(h) term: 2 + O(h); measured 1.98-2.07 for every
    vessel at its scenario's step)."""
    scenario = _scenario(name)
    dt, period = scenario.settings["timestep"], scenario.settings["control_period"]
    duration = 80 * period if horizon == "80 periods" else 120.0
    pos, ang, integrator = _errors(scenario, duration, dt)
    print(f"{name} ({integrator}, dt {dt:g} s, {duration:g} s): position {pos:.3g} m, angles {ang:.3g} rad")
    if integrator == "rk4":
        assert pos < 1e-3 and ang < 1e-4, (pos, ang)
    else:
        pos2, ang2, _ = _errors(scenario, duration, 2 * dt)
        assert 1.8 < pos2 / pos < 2.2 and 1.8 < ang2 / ang < 2.3, (pos, pos2, ang, ang2)


# ------------------------------------------------------------ the suite domain
def _suite_tasks() -> list:
    """``(vessel, task)`` for every task of every vessel that has a suite domain."""
    try:
        import dm_control  # noqa: F401
    except ImportError:
        return []
    return [
        pytest.param(n, t, id=f"{n}-{t}")
        for n in VESSELS
        if mjship.vessels.get(n).suite is not None
        for t in mjship.suite.TASKS_BY_DOMAIN[n]
    ]


def _episode(name: str, task: str, seed: int, steps: int = 5):
    """Rewards and observations of up to ``steps`` random actions (the policy seeded by ``seed``)."""
    env = mjship.suite.load(name, task, task_kwargs={"random": seed})
    spec, observation_spec = env.action_spec(), env.observation_spec()
    rng = np.random.RandomState(seed)
    ts, out = env.reset(), []
    while True:
        assert set(ts.observation) == set(observation_spec)
        for key, value in ts.observation.items():
            observation_spec[key].validate(value)  # shape and dtype as the spec says
        out.append((ts.reward, {k: np.array(v) for k, v in ts.observation.items()}))
        if ts.last() or len(out) > steps:
            return out
        ts = env.step(rng.uniform(spec.minimum, spec.maximum, spec.shape))


def test_every_vessel_with_a_suite_domain_has_tasks():
    with_domain = [n for n in VESSELS if mjship.vessels.get(n).suite is not None]
    pytest.importorskip("dm_control")
    assert {p.values[0] for p in _suite_tasks()} == set(with_domain)


@pytest.mark.parametrize("name,task", _suite_tasks())
def test_suite_domain_invariants(name, task):
    """Observations match the spec, rewards lie in [0, 1], and the same seed gives the same episode
    (bit for bit)."""
    first, again = _episode(name, task, seed=5), _episode(name, task, seed=5)
    assert len(first) > 2  # it stepped
    for (r1, o1), (r2, o2) in zip(first, again, strict=True):
        assert (r1 is None and r2 is None) or (0.0 <= r1 <= 1.0 and r1 == r2), (r1, r2)
        assert o1.keys() == o2.keys()
        for key in o1:
            np.testing.assert_array_equal(o1[key], o2[key], err_msg=key)
