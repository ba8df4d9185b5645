"""The closed loop: plant (MuJoCo hull + environment) <-> controller, sampled at Ts.

The controller is called every control period ``Ts`` with the measured state;
its command is held (zero-order hold) over the ``Ts / dt`` physics steps in
between, during which the hydrodynamic and environmental loads are recomputed
at every step (the kernel and its timing: :mod:`mjship.core.loop`).
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Mapping
from pathlib import Path

import mujoco
import numpy as np

from mjship.controllers.base import has_float_path
from mjship.core.dynamics import Actuator, VesselDynamics
from mjship.core.engine import disable_idle_contacts, use_integrator
from mjship.core.hotpath import SampledReference
from mjship.core.loads import EnvironmentLoad
from mjship.core.loop import Clock, control_steps, run_periods, substeps, vessel_advance  # noqa: F401  (timing re-exported)
from mjship.core.references import Reference
from mjship.core.timer import untimed
from mjship.core.vessel import SimulationError, Vessel, check_warnings
from mjship.native.mjcf import load_model, load_spec  # noqa: F401  (load_spec: re-exported for the layers above)

MODELS_DIR = Path(__file__).resolve().parents[2] / "models_xml"


def model_path(relative: str) -> Path:
    """Path of a shipped MJCF file, e.g. ``"cybership/scene.xml"``."""
    path = MODELS_DIR / relative
    if not path.exists():  # installed as a package: models_xml is mjship.models_xml
        from importlib import resources

        path = Path(str(resources.files("mjship.models_xml").joinpath(relative)))
    if not path.exists():
        raise FileNotFoundError(f"no shipped model {relative!r}")
    return path


def direct_float_call(controller):
    """``controller.float_call`` where calling it is exactly calling ``controller`` on a list state
    (:func:`mjship.controllers.base.has_float_path`), else ``None`` (call the controller itself)."""
    return controller.float_call if has_float_path(controller) else None


class Plant:
    """A MuJoCo scene with one hull following ``dynamics``.

    Parameters
    ----------
    scene : MJCF file of the scene.
    dynamics : the hull's equations of motion.
    timestep : physics timestep [s] (overrides the scene's).

    ``model``, ``data`` and ``vessel`` are the Python reference path's until :meth:`use_integrator`
    puts the native hull in their place; the Python path's model is compiled when first asked
    for, so a plant that goes native at once (:meth:`mjship.scenario.scenario.Scenario.build`)
    compiles its scene once.
    """

    model: mujoco.MjModel
    data: mujoco.MjData
    vessel: Vessel

    def __init__(self, scene: str | Path, dynamics: VesselDynamics, *, timestep: float):
        self.scene = Path(scene)  # the MJCF, for renderers that add to the scene
        self.dynamics = dynamics
        self.timestep = timestep  # the Python path's and the native model's step
        self.native, self.integrator = False, "euler"  # the Python reference path

    def _python_path(self) -> None:
        """Compile the Python reference path: the scene without mjship's plugins, which this
        path's :class:`~mjship.core.vessel.Vessel` applies itself (``xfrc_applied``: the plugin a
        shipped hull declares is left out; use_integrator attaches it with this dynamics)."""
        model = load_model(self.scene, plugin=False)
        model.opt.timestep = self.timestep
        disable_idle_contacts(model)
        self.model, self.data = model, mujoco.MjData(model)
        self.vessel = self._python_vessel(self.model, self.data)

    def _python_vessel(self, model: mujoco.MjModel, data: mujoco.MjData) -> Vessel:
        return Vessel(model, data, self.dynamics)

    def __getattr__(self, name: str):
        # only reached while model/data/vessel are unset: the Python path, built on first use
        if name in ("model", "data", "vessel") and "scene" in self.__dict__:
            self._python_path()
            return self.__dict__[name]
        raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")

    def use_integrator(self, name: str) -> str:
        """``"rk4"``, ``"euler"`` or ``"auto"``: see :mod:`mjship.core.engine`."""
        return use_integrator(self, name)

    def reset(self, q, nu) -> None:
        mujoco.mj_resetData(self.model, self.data)
        self.vessel.set_state(q, nu)

    def measured_state(self) -> np.ndarray:
        """``[q, nu]`` in :attr:`VesselDynamics.state_names` order."""
        return np.concatenate([self.vessel.q, self.vessel.nu])


@dataclasses.dataclass
class Log:
    """A run, sampled at the control period; ``n`` rows.

    Attributes
    ----------
    t : (n,) time [s].
    state : (n, ns) measured state, columns ``state_names``.
    reference : (n, 2) reference position [m].
    command : (n, nu) controller command (before actuator limits).
    applied : (n, nu) actuator force after the actuator limits.
    actuator_info : unit and meaning of each actuator, by name (the dynamics' ``actuator_info``).
    """

    t: np.ndarray
    state: np.ndarray
    reference: np.ndarray
    command: np.ndarray
    applied: np.ndarray
    state_names: tuple[str, ...]
    actuator_names: tuple[str, ...]
    wall_time: float = 0.0
    actuator_info: Mapping[str, Actuator] = dataclasses.field(default_factory=dict)

    def column(self, name: str) -> np.ndarray:
        return self.state[:, self.state_names.index(name)]

    @property
    def position_error(self) -> np.ndarray:
        """(n,) distance to the reference position [m]."""
        return np.hypot(self.column("x") - self.reference[:, 0], self.column("y") - self.reference[:, 1])

    def summary(self, limits) -> dict:
        """Cost of paper B eq. 29, RMS/max/final position error and saturation."""
        err = self.position_error
        saturated = np.any(np.abs(self.command[:-1]) > np.asarray(limits), axis=1)
        return {
            "cost_eq29": float(np.mean(err**2)),
            "rms_position_error": float(np.sqrt(np.mean(err**2))),
            "max_position_error": float(err.max()),
            "final_position_error": float(err[-1]),
            "saturated_fraction": float(saturated.mean()) if len(saturated) else 0.0,
            "samples": int(len(err)),
            "wall_time_s": float(self.wall_time),
        }


def simulate(
    plant: Plant,
    controller,
    reference,
    *,
    duration: float,
    control_period: float,
    q0,
    nu0,
    load: EnvironmentLoad | None = None,
    seed: int = 0,
    progress=None,
    timer: bool | None = None,
) -> Log:
    """Run the closed loop for ``duration`` seconds and log it at the control period.

    ``load`` draws its randomness from ``numpy.random.default_rng(seed)``; a load
    with ``has_current`` also gives the world-frame current, which acts through
    the relative velocity (:mod:`mjship.core.dynamics`).
    Raises :class:`~mjship.core.vessel.SimulationError` when the physics blows up.
    The loop steps without MuJoCo's timer callback (``data.timer`` durations stay zero,
    :mod:`mjship.core.timer`) unless ``timer`` is true or ``MJSHIP_TIMER=1``.
    """
    model, data, vessel = plant.model, plant.data, plant.vessel
    clock = Clock.of(model.opt.timestep, control_period, duration)
    n_control = clock.periods
    with untimed(timer):  # (its mj_forward; the loop is run_periods' block: data.timer stays zero)
        plant.reset(q0, nu0)
    controller.reset()
    if load is not None:
        load.reset(np.random.default_rng(seed), duration)
    ns, nu_act = len(plant.dynamics.state_names), len(plant.dynamics.actuators)
    t_log = clock.times
    ref = np.asarray(reference.position(t_log), float) if reference is not None else np.full((n_control + 1, 2), np.nan)
    ctrl = data.ctrl[vessel.index.ctrl_slice]
    # plain floats for state, reference and command where the vessel offers its state as floats
    # (a native hull: mjship.core.hotpath); the reference is then tabulated at the control instants
    state_floats = getattr(vessel, "state_floats", None)
    if state_floats is None and getattr(controller, "float_state", False):  # a controller with a float path
        state_floats = lambda: plant.measured_state().tolist()  # noqa: E731
    plain = state_floats is not None
    measure = state_floats if state_floats is not None else plant.measured_state
    if plain and isinstance(reference, Reference):
        reference = SampledReference(reference, t_log[:-1], control_period)
    # a controller's own float path (``float_call``, controllers.base), called directly: one frame less
    call = (direct_float_call(controller) if plain else None) or controller
    # the log: one row a period, as tuples of floats (plain path) or arrays, stacked at the end
    states: list = []
    commands: list = []
    applied: list = []
    log_state, log_command, log_applied = states.append, commands.append, applied.append
    actuator_force = vessel.actuator_force
    # Vessel.actuator_force is ctrl (the command's floats) clamped to ctrlrange: formed once at the end
    clamp = type(vessel).actuator_force is Vessel.actuator_force
    ctrl_set = ctrl.__setitem__

    def sample(i: int, t: float) -> None:
        state = measure()
        log_state(tuple(state) if plain else state)
        command = call(t, state, reference)
        if not (plain and type(command) is list):  # a float path's command is a list already
            command = (
                command.tolist()
                if plain and type(command) is np.ndarray and command.shape == (nu_act,)
                else np.asarray(command, float)
            )
        finite = math.isfinite(sum(command)) if plain else bool(np.all(np.isfinite(command)))
        if not finite:  # (a sum is NaN when any term is NaN or when +inf meets -inf)
            raise SimulationError(f"controller returned a non-finite command {command} at t = {t:.6g} s")
        if plain and type(command) is list and len(command) == nu_act:
            command = tuple(command)  # (a controller may reuse its list)
            for k, c in enumerate(command):
                ctrl_set(k, c)
            log_command(command)
            if not clamp:
                log_applied(actuator_force())
            return
        row = np.zeros(nu_act)
        row[:] = command  # (broadcasts as the log's rows always did)
        log_command(row)
        ctrl[:] = command
        if not clamp:
            log_applied(actuator_force())

    warnings = data.warning.number  # a view of MuJoCo's warning counters
    warned = warnings.tolist

    def end_period(i: int, t_next: float) -> None:
        if any(warned()):  # any warning at all: is it one of the fatal ones?
            check_warnings(data, time=t_next)
        data.time = t_next  # no drift of the clock from summing dt

    started = time.perf_counter()
    run_periods(
        clock,
        sample=sample,
        advance=vessel_advance(vessel, load, model, data),
        end_period=end_period,
        progress=progress,
        timer=timer,
    )
    states.append(plant.measured_state())
    commands.append(commands[-1])
    states_arr = np.array(states, float).reshape(n_control + 1, ns)
    if not np.all(np.isfinite(states_arr)):
        raise SimulationError("the state became non-finite")
    commands_arr = np.array(commands, float).reshape(n_control + 1, nu_act)
    if clamp:  # min(max(c, lo), hi) of every row, as Vessel.actuator_force forms it (signed zeros too)
        lo, hi = vessel.index.ctrl_lo, vessel.index.ctrl_hi
        above = np.where(lo > commands_arr, lo, commands_arr)
        applied_arr = np.where(hi < above, hi, above)
    else:
        applied.append(applied[-1])
        applied_arr = np.array(applied, float).reshape(n_control + 1, nu_act)
    return Log(
        t_log,
        states_arr,
        ref,
        commands_arr,
        applied_arr,
        plant.dynamics.state_names,
        plant.dynamics.actuators,
        wall_time=time.perf_counter() - started,
        actuator_info=plant.dynamics.actuator_info,
    )
