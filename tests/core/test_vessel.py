"""The exact MuJoCo coupling: MuJoCo's acceleration equals the model's, every step."""

import mujoco
import numpy as np
import pytest

from mjship import native
from mjship.core.simulate import Plant, load_model, model_path
from mjship.core.vessel import SimulationError, check_warnings
from mjship.vessels.cybership.dynamics import PlanarShip
from mjship.vessels.cybership.params import LEFEBER, PAPER_B, PlanarShipParams

SCENE = model_path("cybership/scene.xml")


@pytest.mark.parametrize("params", [PAPER_B, LEFEBER, PAPER_B.scaled(1.15)], ids=lambda p: p.name)
def test_mujoco_acceleration_equals_model_acceleration(params):
    """Sway added mass equals the rigid mass (ratio 1.0): feeding back last step's
    acceleration would diverge; the inverse-dynamics coupling is exact."""
    plant = Plant(SCENE, PlanarShip(params), timestep=0.005)
    rng = np.random.default_rng(0)
    plant.reset([1.0, -2.0, 0.7], [0.2, -0.05, 0.1])
    dyn = plant.dynamics
    for _ in range(200):
        plant.data.ctrl[:] = rng.uniform(-1.5, 1.5, 2)
        q, nu = plant.vessel.q, plant.vessel.nu
        force = np.clip(plant.data.ctrl, -1, 1)
        expected = dyn.qacc_from_nu_dot(q, nu, dyn.nu_dot(q, nu, dyn.tau_from_actuators(force, q, nu)))
        plant.vessel.step()
        np.testing.assert_allclose(plant.data.qacc, expected, rtol=1e-12, atol=1e-14)
        # MuJoCo's own actuators applied the clamped forces the model used
        np.testing.assert_allclose(plant.data.actuator_force, force, rtol=0, atol=0)


def test_fused_fast_path_equals_array_path():
    dyn = PlanarShip(PAPER_B.scaled(1.3))
    rng = np.random.default_rng(2)
    for _ in range(50):
        q, nu, f, env = rng.normal(size=3), rng.normal(size=3), rng.normal(size=2), rng.normal(size=3)
        qvel = dyn.qvel_from_nu(q, nu)
        slow = dyn.qacc_from_nu_dot(q, nu, dyn.nu_dot(q, nu, dyn.tau_from_actuators(f, q, nu), env))
        np.testing.assert_allclose(dyn.qacc_from_state(q, qvel, f, tuple(env)), slow, rtol=1e-13, atol=1e-15)
        np.testing.assert_allclose(dyn.nu_from_qvel(q, qvel), nu, rtol=1e-13, atol=1e-15)


def test_quadratic_damping_enters_with_abs():
    p = PlanarShipParams(name="q", m11=19, m22=35.2, m33=4.2, d11=4, d22=1, d33=10, d11q=2.0)
    dyn = PlanarShip(p)
    for u in (-0.3, 0.3):
        ud = dyn.nu_dot([0, 0, 0], [u, 0, 0], [0, 0, 0])[0]
        assert ud == pytest.approx(-(4 * u + 2.0 * abs(u) * u) / 19)


@pytest.mark.parametrize("field,value", [("m11", -19.0), ("d22", -1.0), ("m33", float("nan")), ("m22", 0.0)])
def test_invalid_parameters_raise_a_clear_error(field, value):
    kwargs = dict(name="bad", m11=19, m22=35.2, m33=4.2, d11=4, d22=1, d33=10)
    kwargs[field] = value
    with pytest.raises(ValueError, match=field):
        PlanarShipParams(**kwargs)


def test_blow_up_is_detected_not_silently_reset():
    plant = Plant(SCENE, PlanarShip(PAPER_B), timestep=0.005)
    plant.reset([0, 0, 0], [0, 0, 0])
    plant.data.qvel[0] = 1e300  # MuJoCo would reset the state and carry on
    with pytest.raises(SimulationError):
        for _ in range(3):
            plant.vessel.step()


def test_check_warnings_reads_badqacc():
    plant = Plant(SCENE, PlanarShip(PAPER_B), timestep=0.005)
    plant.data.warning[mujoco.mjtWarning.mjWARN_BADQACC].number = 1
    with pytest.raises(SimulationError, match="BADQACC"):
        check_warnings(plant.data)


@pytest.mark.parametrize("plugin", [False, True], ids=["without the plugin", "with the plugin"])
def test_every_scene_loads_and_steps_without_warnings(plugin):
    """Every shipped scene, as the Python path loads it (mjship's plugins left out) and as a plain MuJoCo
    user does (the plugins a hull declares, with the library loaded)."""
    if plugin and not native.available(quiet=True):
        pytest.skip(f"native hydrodynamics unavailable: {native.why_unavailable()}")
    scenes = sorted(model_path("").glob("*/scene.xml"))
    assert scenes
    for scene in scenes:
        model = load_model(scene, plugin=plugin)
        data = mujoco.MjData(model)
        mujoco.mj_resetDataKeyframe(model, data, 0) if model.nkey else None
        for _ in range(500):
            mujoco.mj_step(model, data)
        assert not data.warning.number.any(), f"{scene}: warnings {data.warning.number}"
        # every element that code looks up by name has a name
        for j in range(model.njnt):
            assert mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j), f"{scene}: unnamed joint {j}"
        for a in range(model.nu):
            assert mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_ACTUATOR, a), f"{scene}: unnamed actuator {a}"
