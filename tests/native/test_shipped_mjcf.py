"""The shipped CyberShip and Otter MJCF declare the hull plugin: a plain MuJoCo user who loads the library
(``mjship.plugin_library()``) gets mjship's dynamics with no other mjship code; mjship itself loads them
without the plugin (the Python path) or replaces it with the scenario's parameter set."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

import mujoco
import numpy as np
import pytest

import mjship
from mjship import native
from mjship.core.hull import PLUGIN, plugin_config
from mjship.core.simulate import Plant, load_model, load_spec, model_path
from mjship.native.mjcf import model_with_plugin
from mjship.vessels.cybership.dynamics import PlanarShip
from mjship.vessels.cybership.native import planar_hull_model
from mjship.vessels.cybership.params import LEFEBER, PAPER_B, parameter_set
from mjship.vessels.otter.dynamics import OtterDynamics
from mjship.vessels.otter.native import otter_hull_model
from mjship.vessels.otter.params import SCENE as OTTER_SCENE
from mjship.vessels.otter.params import otter_params

pytestmark = pytest.mark.skipif(
    not native.available(quiet=True), reason=f"native hydrodynamics unavailable: {native.why_unavailable()}"
)

CYBERSHIP_SCENE = model_path("cybership/scene.xml")

#: What a plain MuJoCo user writes: only mujoco and numpy (``-I``: not even the working directory on the path).
PLAIN = """
import json, sys
import mujoco
import numpy as np

library, scene, ctrl, duration = sys.argv[1], sys.argv[2], json.loads(sys.argv[3]), float(sys.argv[4])
if library:
    mujoco.mj_loadPluginLibrary(library)
try:
    model = mujoco.MjModel.from_xml_path(scene)
except ValueError as err:
    print(json.dumps({"error": str(err)}))
    sys.exit(0)
data = mujoco.MjData(model)
data.ctrl[:] = ctrl
mujoco.mj_step(model, data, round(duration / model.opt.timestep))
print(json.dumps({
    "qvel": data.qvel.tolist(), "time": data.time, "timestep": model.opt.timestep, "nplugin": model.nplugin,
    "mjship": sorted(m for m in sys.modules if m.startswith("mjship")),
}))
"""


def _plain(library: str, scene, ctrl, duration: float) -> dict:
    out = subprocess.run(
        [sys.executable, "-I", "-c", PLAIN, library, str(scene), json.dumps(list(ctrl)), str(duration)],
        capture_output=True,
        text=True,
        timeout=300,
        env={k: v for k, v in os.environ.items() if k != "PYTHONPATH"},
    )
    assert out.returncode == 0, out.stderr
    result = json.loads(out.stdout)
    assert result.get("mjship", []) == []  # no mjship code ran there
    return result


def _library() -> str:
    """The library's path as a user gets it: a process that imports mjship and prints it."""
    out = subprocess.run(
        [sys.executable, "-c", "import mjship; print(mjship.plugin_library())"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert out.returncode == 0, out.stderr
    path = out.stdout.strip()
    assert path == mjship.plugin_library() and os.path.exists(path)
    return path


def _without_plugin(scene, tmp_path) -> str:
    """The scene as one file with mjship's plugin left out, for the comparison."""
    path = tmp_path / f"{scene.parent.name}_without_plugin.xml"
    path.write_text(load_spec(scene, plugin=False).to_xml())
    return str(path)


def test_plain_mujoco_loads_the_cybership_with_paper_b_dynamics(tmp_path):
    """mj_loadPluginLibrary + MjModel.from_xml_path(scene.xml) + mj_step, nothing else: the steady surge
    speed under a constant thrust is paper B's closed form Tu/d11 and the yaw rate Tr/d33; the transient
    is u(t) = Tu/d11 (1 - exp(-d11 t/m11)) within the scene's Euler step error.  Without the plugin the
    hull just accelerates."""
    library = _library()
    tu, tr = 1.0, 0.6
    surge = _plain(library, CYBERSHIP_SCENE, [tu, 0.0], 120.0)
    assert surge["nplugin"] == 1 and surge["time"] == pytest.approx(120.0)
    u, v, r = surge["qvel"]
    assert u == pytest.approx(tu / PAPER_B.d11, rel=1e-9) and v == 0.0 and r == 0.0
    transient = _plain(library, CYBERSHIP_SCENE, [tu, 0.0], 30.0)
    closed = tu / PAPER_B.d11 * (1.0 - np.exp(-PAPER_B.d11 * 30.0 / PAPER_B.m11))
    # explicit Euler's error on u' = (Tu - d11 u)/m11 at h = 0.005 s: ~ Tu/d11 e^(-d11 t/m11) t h (d11/m11)^2 / 2 = 1.5e-6
    assert abs(transient["qvel"][0] - closed) < 5e-6
    yaw = _plain(library, CYBERSHIP_SCENE, [0.0, tr], 30.0)
    assert yaw["qvel"] == pytest.approx([0.0, 0.0, tr / PAPER_B.d33], rel=1e-9, abs=1e-12)
    # the shipped file needs the library: MuJoCo refuses it without; without the plugin, no damping
    assert "mjship.hull" in _plain("", CYBERSHIP_SCENE, [tu, 0.0], 1.0)["error"]
    free = _plain("", _without_plugin(CYBERSHIP_SCENE, tmp_path), [tu, 0.0], 120.0)
    assert free["nplugin"] == 0 and free["qvel"][0] > 20 * tu / PAPER_B.d11


def test_plain_mujoco_loads_the_otter_with_its_dynamics(tmp_path):
    """Equal constant thrusts T on the two propellers: the steady surge speed is the model's 2 T / d11
    (its surge damping is linear, the cross-flow drag acts on sway and yaw, and the Coriolis terms vanish
    at v = r = 0); sway and yaw stay at rest.  Without the plugin the hull just accelerates."""
    library, dynamics, thrust = _library(), OtterDynamics(otter_params()), 50.0
    scene = model_path(OTTER_SCENE)
    out = _plain(library, scene, [thrust, thrust], 30.0)
    assert out["nplugin"] == 1
    u, v, r = out["qvel"]
    assert u == pytest.approx(2 * thrust / float(dynamics.d[0]), rel=1e-9)
    assert abs(v) < 1e-12 and abs(r) < 1e-12
    free = _plain("", _without_plugin(scene, tmp_path), [thrust, thrust], 30.0)
    assert free["nplugin"] == 0 and free["qvel"][0] > 10 * u


@pytest.mark.parametrize(
    ("scene", "build", "dynamics", "body"),
    [
        ("cybership/scene.xml", planar_hull_model, PlanarShip(PAPER_B), "cybership"),
        (OTTER_SCENE, otter_hull_model, OtterDynamics(otter_params()), "otter"),
    ],
    ids=["cybership", "otter"],
)
def test_the_shipped_config_is_the_default_run_time_model(scene, build, dynamics, body):
    """The plugin as the file declares it (what a plain MuJoCo user gets) and mjship's run-time model of the
    default parameters give the same config and the same accelerations at random states and inputs."""
    shipped = load_model(model_path(scene), plugin=True)
    run_time = build(model_path(scene), dynamics)
    assert shipped.nplugin == run_time.nplugin == 1
    assert plugin_config(shipped, 0) == plugin_config(run_time, 0)
    b = mujoco.mj_name2id(shipped, mujoco.mjtObj.mjOBJ_BODY, body)
    assert shipped.body_plugin[b] == 0
    a, c = mujoco.MjData(shipped), mujoco.MjData(run_time)
    rng = np.random.default_rng(3)
    for _ in range(10):
        qpos, qvel = rng.uniform(-2, 2, 3), rng.uniform(-0.6, 0.6, 3)
        ctrl = rng.uniform(shipped.actuator_ctrlrange[:, 0], shipped.actuator_ctrlrange[:, 1])
        for m, d in ((shipped, a), (run_time, c)):
            d.qpos[:], d.qvel[:], d.ctrl[:] = qpos, qvel, ctrl
            mujoco.mj_forward(m, d)
        np.testing.assert_allclose(a.qacc, c.qacc, rtol=1e-12, atol=1e-12)


def test_a_run_replaces_the_declared_plugin_with_its_parameter_set():
    """model_with_plugin on a shipped file (or on a spec that carries the plugin) puts the scenario's set
    in place of the declared one: one instance, one <extension> declaration."""
    for params in (LEFEBER, parameter_set("paper_b", scale=1.15)):
        expected = plugin_config(planar_hull_model(CYBERSHIP_SCENE, PlanarShip(params)), 0)
        assert expected != plugin_config(load_model(CYBERSHIP_SCENE, plugin=True), 0)
        for scene in (CYBERSHIP_SCENE, load_spec(CYBERSHIP_SCENE, plugin=True)):
            model = planar_hull_model(scene, PlanarShip(params))
            assert model.nplugin == 1 and plugin_config(model, 0) == expected
    spec = load_spec(CYBERSHIP_SCENE, plugin=True)
    model = model_with_plugin(spec, body="cybership", plugin=PLUGIN, config={"damping": "1 2 0 0 0 3"})
    assert model.nplugin == 1 and plugin_config(model, 0) == {"damping": "1 2 0 0 0 3"}


def test_the_python_path_loads_the_shipped_files_without_the_plugin():
    """The Python reference path applies the whole load itself: the plugin is left out (else it would count
    twice); the model is the scene's otherwise."""
    for scene in ("cybership/scene.xml", "cybership/scene_dp.xml", OTTER_SCENE):
        spec = load_spec(model_path(scene), plugin=False)
        root = ET.fromstring(spec.to_xml())
        assert root.find("extension") is None and not list(root.iter("plugin"))
        model, shipped = spec.compile(), load_model(model_path(scene), plugin=True)
        assert model.nplugin == 0 and (model.nq, model.nu, model.nbody) == (shipped.nq, shipped.nu, shipped.nbody)
        np.testing.assert_array_equal(model.body_mass, shipped.body_mass)
    plant = Plant(CYBERSHIP_SCENE, PlanarShip(PAPER_B), timestep=0.005)
    assert plant.model.nplugin == 0 and not plant.native
    assert plant.use_integrator("rk4") == "rk4" and plant.model.nplugin == 1
