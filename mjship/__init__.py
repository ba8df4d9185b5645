"""mjship: marine-vessel simulation on MuJoCo and ship trajectory-tracking control.

The public API (loaded on first use, so ``import mjship`` imports neither MuJoCo's
renderer nor matplotlib)::

    import mjship
    scenario = mjship.load_scenario("eight")        # a shipped name or a TOML path
    log, setup = scenario.run()                     # the logged run and what it ran
    summary = scenario.summary(log, setup)          # summary.json, as `mjship run` writes it
    mjship.vessels.names(), mjship.vessels.get("container")
    log = mjship.simulate(plant, controller, reference, duration=..., control_period=..., q0=..., nu0=...)
    env = mjship.suite.load("cybership", "track_eight")   # dm_control environment (needs dm_control)
    run = mjship.load_run("out/")                   # a run folder read back: log, summary, columns
    mujoco.mj_loadPluginLibrary(mjship.plugin_library())  # then the shipped MJCF load in plain MuJoCo
    mjship.__version__
"""

from __future__ import annotations

import importlib
import warnings as _warnings
from typing import TYPE_CHECKING, Any

# A MUJOCO_GL the user set is checked before any mjship module imports mujoco (a bad value
# would make `import mujoco` fail); none is chosen here: the backend is chosen at the first
# render (mjship.render.backend).  mjship.core.gl is standard library only.
from mjship.core import gl as _gl

_gl.check_user_choice()
# ... and MuJoCo's GLFW context (glfw and libglfw) is loaded when a context is made, not by `import mujoco`
_gl.defer_glfw()

# glfw warns when it is imported (by dm_control, or MuJoCo's viewer) and finds no display:
# "GLFWError: (65550) X11: The DISPLAY environment variable is missing".  Importing is not opening
# a window; where mjship does open one (`mjship view`) it reports a missing display itself.
_warnings.filterwarnings("ignore", message=r".*The DISPLAY environment variable is missing", module="glfw")

if TYPE_CHECKING:
    from mjship import suite, vessels
    from mjship._version import __version__ as __version__
    from mjship.core.engine import plugin_library
    from mjship.core.runfolder import RunFolderError, load_run
    from mjship.core.schema import ScenarioError
    from mjship.core.simulate import Log, Plant, simulate
    from mjship.core.vessel import SimulationError
    from mjship.scenario.scenario import Scenario, Setup, load_scenario, shipped_scenarios

#: public name -> (module, attribute or None for the module itself)
_LAZY: dict[str, tuple[str, str | None]] = {
    "load_scenario": ("mjship.scenario.scenario", "load_scenario"),
    "shipped_scenarios": ("mjship.scenario.scenario", "shipped_scenarios"),
    "Scenario": ("mjship.scenario.scenario", "Scenario"),
    "Setup": ("mjship.scenario.scenario", "Setup"),
    "ScenarioError": ("mjship.core.schema", "ScenarioError"),
    "SimulationError": ("mjship.core.vessel", "SimulationError"),
    "simulate": ("mjship.core.simulate", "simulate"),
    "Plant": ("mjship.core.simulate", "Plant"),
    "Log": ("mjship.core.simulate", "Log"),
    "load_run": ("mjship.core.runfolder", "load_run"),
    "plugin_library": ("mjship.core.engine", "plugin_library"),
    "RunFolderError": ("mjship.core.runfolder", "RunFolderError"),
    "vessels": ("mjship.vessels", None),
    "suite": ("mjship.suite", None),
}

__all__ = [
    "Log",
    "Plant",
    "RunFolderError",
    "Scenario",
    "ScenarioError",
    "Setup",
    "SimulationError",
    "load_run",
    "load_scenario",
    "plugin_library",
    "shipped_scenarios",
    "simulate",
    "suite",
    "vessels",
]


def __getattr__(name: str) -> Any:
    if name == "__version__":  # read from the installed distribution when asked (mjship._version)
        from mjship import _version

        return _version.version()
    if name not in _LAZY:
        raise AttributeError(f"module 'mjship' has no attribute {name!r}")
    module, attribute = _LAZY[name]
    value = importlib.import_module(module)
    return value if attribute is None else getattr(value, attribute)


assert sorted(__all__) == sorted(_LAZY)


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY) | {"__version__"})
