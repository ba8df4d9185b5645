"""What a calm-water run costs to start (issue 20): the modules it imports and the models it compiles.

Facts, not timings (the wall time is ``benchmarks/bench_startup.py``'s, on a machine it can
measure): a run of ``eight`` imports neither scipy nor matplotlib nor a GL backend, and a scenario
build compiles one MjModel, the one the plant runs.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import mujoco
import pytest

import mjship
from mjship.core import gl

ROOT = Path(__file__).resolve().parents[2]

#: Modules a calm-water run has no use for: scipy (waves' and wind's spectra integrate with it),
#: matplotlib (figures), a GL library (glfw, PyOpenGL) or one of MuJoCo's GL backends.
#: (``mujoco.rendering.classic``, its renderer and backend chooser, is imported by ``import mujoco``
#: itself; with the stand-in below it loads no GL library.)
UNWANTED = ("scipy", "matplotlib", "glfw", "OpenGL", "mujoco.egl", "mujoco.osmesa", "mujoco.cgl", "mjship.render")

RUN = """
import json, sys
import mjship
log, setup = mjship.load_scenario("eight").with_changes("scenario", duration=1.0).run()
glfw = sys.modules.get("mujoco.glfw")
print(json.dumps({
    "loaded": sorted(m for m in sys.modules if m.split(".")[0] in ("scipy", "matplotlib", "glfw", "OpenGL")
                     or m.startswith(("mujoco.egl", "mujoco.osmesa", "mujoco.cgl", "mjship.render"))),
    "glfw_stand_in": glfw is not None and getattr(glfw, "_mjship_deferred", False),
    "rows": len(log.t), "t_end": float(log.t[-1]),
}))
"""


def test_a_calm_water_run_imports_no_scipy_matplotlib_or_gl():
    """In a fresh process with ``MUJOCO_GL`` unset (a user's run: MuJoCo would pick GLFW), ``import
    mjship`` and a run of ``eight`` load none of :data:`UNWANTED`; MuJoCo's GLFW context is mjship's
    stand-in (:func:`mjship.core.gl.defer_glfw`)."""
    env = {k: v for k, v in os.environ.items() if k != "MUJOCO_GL"}
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT), *filter(None, [env.get("PYTHONPATH")])])
    out = subprocess.run([sys.executable, "-c", RUN], capture_output=True, text=True, env=env, check=True)
    facts = json.loads(out.stdout.strip().splitlines()[-1])
    assert facts["loaded"] == []
    assert facts["glfw_stand_in"] is (sys.platform.startswith("linux"))
    assert (facts["rows"], facts["t_end"]) == (11, 1.0)  # it ran: 10 control periods of 0.1 s, logged


@pytest.mark.parametrize("name", ["eight", "otter-eight", "container-turning-circle", "paper-b-4.3-sinusoid"])
def test_a_scenario_build_compiles_one_model_the_plants(monkeypatch, name):
    """Every way MuJoCo compiles (an MjSpec's ``compile``; ``to_xml``, which compiles the spec it
    writes; an MjModel from XML) is counted during ``Scenario.build``: one compile, and the model it
    made is the plant's (the native model carries the plugin; the Python path is never compiled)."""
    made: list = []

    def counted(owner, attribute, wrap=staticmethod):
        original = getattr(owner, attribute)

        def call(*args, **kwargs):
            out = original(*args, **kwargs)
            made.append(out if isinstance(out, mujoco.MjModel) else attribute)
            return out

        monkeypatch.setattr(owner, attribute, call if wrap is None else wrap(call))

    counted(mujoco.MjSpec, "compile", wrap=None)
    counted(mujoco.MjSpec, "to_xml", wrap=None)
    for attribute in ("from_xml_string", "from_xml_path", "from_binary_path"):
        counted(mujoco.MjModel, attribute)
    setup = mjship.load_scenario(name).build()
    assert len(made) == 1 and made[0] is setup.plant.model
    if setup.plant.native:
        assert setup.plant.model.nplugin == 1


def test_the_deferred_glfw_context_becomes_the_real_class(monkeypatch):
    """Making a context through the stand-in (or a subclass of it, as MuJoCo's renderer forms) makes
    one of the real class, its ``__init__`` run with the arguments, the subclass's methods kept."""

    class Real:
        def __init__(self, width, height):
            self.size = (width, height)

        def free(self):
            return "real"

    monkeypatch.setattr(gl, "real_glfw_context", lambda: Real)

    class Owned(gl._DeferredGLFWContext):
        def free(self):
            return "owned"

    for cls, freed in ((gl._DeferredGLFWContext, "real"), (Owned, "owned")):
        context = cls(64, 48)
        assert isinstance(context, Real) and isinstance(context, cls)
        assert context.size == (64, 48) and context.free() == freed
