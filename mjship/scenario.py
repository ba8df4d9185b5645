"""Scenario files: TOML in, a ready-to-run closed loop out.

A scenario names everything a run needs::

    [scenario]     name, description, duration [s], timestep [s], control_period [s], seed
    [vessel]       model ("cybership"), params, scale (plant mismatch)
    [controller]   type ("linear_algebra", "schedule", ...) and its options
    [reference]    type ("eight", "sinusoid", "circle", "line") and its geometry
    [initial]      the initial state (angles in degrees), or on_reference = true
    [disturbance]  type ("none", "paper_b", "constant") and options; may be an array of tables

Every section is checked against the fields its type declares: an unknown key,
a wrong type or an out-of-range value is a :class:`ScenarioError` naming it.
What a type accepts lives with its builder in a registry (``VESSELS``,
``CONTROLLERS``, ``REFERENCES``, ``DISTURBANCES``): the choice is made once,
here, never in the step loop.
"""

from __future__ import annotations

import copy
import dataclasses
import math
import tomllib
from importlib import resources
from pathlib import Path
from typing import Any, Callable

import numpy as np

from controllers import CommandSchedule, LinearAlgebraController
from mjship import disturbances as dist
from mjship import references as refs
from mjship.hydro import PlanarShip
from mjship.params import PARAMETER_SETS, parameter_set
from mjship.schema import REQUIRED, Field, ScenarioError, positive, take
from mjship.simulate import Log, Plant, control_steps, model_path, simulate, substeps

SCENARIO_PACKAGE = "mjship.scenarios"


@dataclasses.dataclass
class Setup:
    """Everything one run needs, built from a scenario."""

    plant: Plant
    controller: Any
    reference: Any
    load: dist.EnvironmentLoad | None
    q0: np.ndarray
    nu0: np.ndarray
    limits: np.ndarray  # (nu,) actuator limits, for saturation statistics
    nominal: Any = None  # the model the controller was designed on


@dataclasses.dataclass(frozen=True)
class Registered:
    """A type of a scenario section: its fields and its builder."""

    fields: dict[str, Field]
    build: Callable
    doc: str = ""


# ----------------------------------------------------------------- vessels
@dataclasses.dataclass(frozen=True)
class VesselType:
    """How to build a plant and read its initial state from a scenario.

    ``build(section, timestep) -> (plant, nominal_params)``;
    ``initial(section, reference) -> (q0, nu0)`` reads the ``[initial]`` table.
    """

    fields: dict[str, Field]
    initial_fields: dict[str, Field]
    build: Callable
    initial: Callable


def _planar_initial(values: dict, reference) -> tuple[np.ndarray, np.ndarray]:
    if values.pop("on_reference"):
        if reference is None:
            raise ScenarioError("[initial].on_reference needs a [reference]")
        q0, nu0 = on_reference_state(reference)
        return q0, nu0
    q0 = np.array([values["x"], values["y"], math.radians(values["psi_deg"])])
    return q0, np.array([values["u"], values["v"], values["r"]])


def on_reference_state(reference, t: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Planar state exactly on the reference: its position, tangent heading, speed, turn rate."""
    pos = reference.position(t)
    return (np.array([pos[0], pos[1], float(reference.path_heading(t))]),
            np.array([float(reference.path_speed(t)), 0.0, float(reference.path_heading_rate(t))]))


def _build_cybership(section: dict, timestep: float):
    params = parameter_set(section["params"], scale=section["scale"])
    return Plant(model_path("cybership/scene.xml"), PlanarShip(params), timestep=timestep), params


PLANAR_INITIAL = {
    "on_reference": Field("bool", False, doc="start exactly on the reference"),
    "x": Field("float", 0.0, doc="[m]"), "y": Field("float", 0.0, doc="[m]"),
    "psi_deg": Field("float", 0.0, doc="heading [deg]"),
    "u": Field("float", 0.0, doc="surge [m/s]"), "v": Field("float", 0.0, doc="sway [m/s]"),
    "r": Field("float", 0.0, doc="yaw rate [rad/s]"),
}

VESSELS: dict[str, VesselType] = {
    "cybership": VesselType(
        fields={"model": Field("str"),
                "params": Field("str", "paper_b", choices=tuple(PARAMETER_SETS)),
                "scale": positive("multiply every hydrodynamic coefficient (paper B 4.3: 1.15)", 1.0)},
        initial_fields=PLANAR_INITIAL, build=_build_cybership, initial=_planar_initial),
}


# ------------------------------------------------------------- controllers
def _build_linear_algebra(c: dict, ctx: dict):
    p = c["integrators"]
    if c["roots"] is not None and c["k"] is not None:
        raise ScenarioError("[controller]: give roots or k (with gains), not both")
    gains_kw: dict
    if c["k"] is not None:
        if len(c["gains"]) != p:
            raise ScenarioError(f"[controller].gains: {p} integrators need {p} gains, got {len(c['gains'])}")
        gains_kw = {"k": c["k"], "integral_gains": c["gains"]}
    else:
        roots = c["roots"] if c["roots"] is not None else [0.9]
        if len(roots) == 1:
            roots = roots * (p + 1)
        if len(roots) != p + 1:
            raise ScenarioError(f"[controller].roots: {p} integrators need {p + 1} roots (or one), got {len(roots)}")
        if any(not 0 < r < 1 for r in roots):
            raise ScenarioError(f"[controller].roots: each root must lie in (0, 1), got {roots}")
        gains_kw = {"roots": roots}
    nominal = parameter_set(c["nominal"], scale=c["nominal_scale"])
    ctx["nominal"] = nominal
    try:
        return LinearAlgebraController(
            params=nominal, period=ctx["period"], taylor_order=c["taylor_order"], heading=c["heading"],
            integral_on=c["integral_on"], anti_windup=c["anti_windup"], limits=ctx["limits"], **gains_kw)
    except ValueError as err:
        raise ScenarioError(f"[controller]: {err}") from None


def _build_schedule(c: dict, ctx: dict):
    commands = c["commands"]
    if not isinstance(commands, list) or any(not isinstance(row, list) for row in commands):
        raise ScenarioError("[controller].commands: expected a list of [Tu, Tr] rows")
    try:
        return CommandSchedule(c["times"], commands, period=ctx["period"])
    except ValueError as err:
        raise ScenarioError(f"[controller]: {err}") from None


CONTROLLERS: dict[str, Registered] = {
    "linear_algebra": Registered({
        "type": Field("str"),
        "integrators": Field("int", 0, lambda v: 0 <= v <= 6, "must be 0..6", doc="p (C1: 0, C2: 1, C3: 2)"),
        "roots": Field("floats", None, doc="error-polynomial roots in (0, 1), one or p+1"),
        "k": Field("float", None, doc="gain k in (0, 1), instead of roots"),
        "gains": Field("floats", [], doc="K1..Kp with k"),
        "nominal": Field("str", "paper_b", choices=tuple(PARAMETER_SETS), doc="model the controller inverts"),
        "nominal_scale": positive("scale of the controller's model", 1.0),
        "taylor_order": Field("int", 1, choices=(0, 1, 2)),
        "heading": Field("str", "atan", choices=("atan", "atan2")),
        "integral_on": Field("str", "position", choices=("position", "all")),
        "anti_windup": Field("bool", False),
    }, _build_linear_algebra, "paper B's C1/C2/C3"),
    "schedule": Registered({
        "type": Field("str"),
        "times": Field("floats", doc="switch times [s], from 0"),
        "commands": Field("any", doc="[[Tu, Tr], ...] held from each switch time"),
    }, _build_schedule, "open-loop command schedule"),
}


# -------------------------------------------------------------- references
_ANGLE_FIELDS = {"heading", "start_heading"}  # radians inside, degrees in the file


def _reference_fields(cls) -> dict[str, Field]:
    out = {"type": Field("str")}
    for f in dataclasses.fields(cls):
        kind = {"float": "float", "int": "int"}.get(type(f.default).__name__, "floats")
        name = f.name + "_deg" if f.name in _ANGLE_FIELDS else f.name
        default = math.degrees(f.default) if f.name in _ANGLE_FIELDS else f.default
        out[name] = Field(kind, list(default) if kind == "floats" else default)
    return out


def _build_reference(cls):
    def build(values: dict):
        kwargs = {}
        for f in dataclasses.fields(cls):
            if f.name in _ANGLE_FIELDS:
                kwargs[f.name] = math.radians(values[f.name + "_deg"])
            elif isinstance(f.default, tuple):
                if len(values[f.name]) != len(f.default):
                    raise ScenarioError(f"[reference].{f.name}: expected {len(f.default)} numbers")
                kwargs[f.name] = tuple(values[f.name])
            else:
                kwargs[f.name] = values[f.name]
        return cls(**kwargs)
    return build


REFERENCES: dict[str, Registered] = {
    name: Registered(_reference_fields(cls), _build_reference(cls), cls.__doc__.splitlines()[0])
    for name, cls in refs.REFERENCES.items()
}


# ------------------------------------------------------------ disturbances
def _build_paper_b(values: dict, ctx: dict):
    return dist.PaperBDisturbance(ctx["plant_params"], hold=ctx["period"], scale=values["scale"])


def _build_constant(values: dict, ctx: dict):
    if len(values["force"]) != 3:
        raise ScenarioError("[disturbance].force: expected [X, Y, N]")
    return dist.ConstantLoad(values["force"], frame=values["frame"])


DISTURBANCES: dict[str, Registered] = {
    "none": Registered({"type": Field("str")}, lambda values, ctx: None, "calm water"),
    "paper_b": Registered({"type": Field("str"),
                           "scale": Field("floats", [0.005, 0.0025, 0.02], doc="x m11, m22, m33 rand")},
                          _build_paper_b, "paper B 4.4 non-zero-mean random loads"),
    "constant": Registered({"type": Field("str"), "force": Field("floats", doc="[X N, Y N, N N m]"),
                            "frame": Field("str", "body", choices=("body", "world"))},
                           _build_constant, "a steady load"),
}


# ------------------------------------------------------------------ top level
SCENARIO_FIELDS = {
    "name": Field("str"),
    "description": Field("str", ""),
    "duration": positive("[s]"),
    "timestep": positive("physics timestep [s]", 0.005),
    "control_period": positive("Ts [s]", 0.1),
    "seed": Field("int", 0, lambda v: v >= 0, "must be non-negative"),
}
SECTIONS = ("scenario", "vessel", "controller", "reference", "initial", "disturbance")
#: Top-level sections that plugin modules add: name -> validator(table), raising ScenarioError.
EXTRA_SECTIONS: dict[str, Callable[[Any], None]] = {}
#: Top-level sections that wrap the built controller (e.g. ``[observer]``):
#: name -> wrap(table, controller, ctx, loads) -> controller.
CONTROLLER_WRAPPERS: dict[str, Callable[..., Any]] = {}


def _typed(section: dict, registry: dict, where: str):
    if not isinstance(section, dict):
        raise ScenarioError(f"[{where}]: expected a table")
    kind = section.get("type")
    if kind is None:
        raise ScenarioError(f"[{where}].type: missing required key (one of {', '.join(registry)})")
    if kind not in registry:
        raise ScenarioError(f"[{where}].type: unknown type {kind!r} (known: {', '.join(registry)})")
    return registry[kind], take(section, registry[kind].fields, f"[{where}]")


@dataclasses.dataclass
class Scenario:
    """A validated scenario; :meth:`build` makes a fresh :class:`Setup` from it."""

    data: dict
    source: str = "<scenario>"

    def __post_init__(self):
        self.validate()

    @property
    def name(self) -> str:
        return self.data["scenario"]["name"]

    @property
    def settings(self) -> dict:
        return take(self.data.get("scenario"), SCENARIO_FIELDS, "[scenario]")

    def validate(self) -> None:
        """Check everything that can be checked without building MuJoCo models."""
        unknown = sorted(set(self.data) - set(SECTIONS) - set(EXTRA_SECTIONS))
        if unknown:
            raise ScenarioError(f"unknown section [{unknown[0]}] (known: {', '.join(SECTIONS)})")
        for required in ("scenario", "vessel", "controller"):
            if required not in self.data:
                raise ScenarioError(f"missing section [{required}]")
        s = self.settings
        try:
            substeps(s["timestep"], s["control_period"])
        except ValueError as err:
            raise ScenarioError(f"[scenario]: {err}") from None
        try:
            control_steps(s["duration"], s["control_period"])
        except ValueError as err:
            raise ScenarioError(f"[scenario].{err}") from None
        self._vessel_type()
        _typed(self.data["controller"], CONTROLLERS, "controller")
        if "reference" in self.data:
            _typed(self.data["reference"], REFERENCES, "reference")
        for table in self._disturbance_tables():
            _typed(table, DISTURBANCES, "disturbance")
        take(self.data.get("initial", {}), self._vessel_type()[0].initial_fields, "[initial]")
        for name, check in EXTRA_SECTIONS.items():
            if name in self.data:
                check(self.data[name])

    def _vessel_type(self):
        vessel = self.data["vessel"]
        if not isinstance(vessel, dict) or "model" not in vessel:
            raise ScenarioError(f"[vessel].model: missing required key (one of {', '.join(VESSELS)})")
        if vessel["model"] not in VESSELS:
            raise ScenarioError(f"[vessel].model: unknown vessel {vessel['model']!r} (known: {', '.join(VESSELS)})")
        vtype = VESSELS[vessel["model"]]
        return vtype, take(vessel, vtype.fields, "[vessel]")

    def _disturbance_tables(self) -> list:
        table = self.data.get("disturbance", [])
        return table if isinstance(table, list) else [table]

    def with_changes(self, section: str, **changes) -> "Scenario":
        """A copy with keys of one section replaced (``None`` removes a key)."""
        data = copy.deepcopy(self.data)
        table = data.setdefault(section, {})
        for key, value in changes.items():
            if value is None:
                table.pop(key, None)
            else:
                table[key] = value
        return Scenario(data, self.source)

    def build(self) -> Setup:
        """Build a fresh plant, controller, reference and load."""
        s = self.settings
        vtype, vessel = self._vessel_type()
        try:
            plant, plant_params = vtype.build(vessel, s["timestep"])
        except ValueError as err:
            raise ScenarioError(f"[vessel]: {err}") from None
        limits = np.maximum(np.abs(plant.vessel.index.ctrl_lo), np.abs(plant.vessel.index.ctrl_hi))
        ctx = {"period": s["control_period"], "limits": limits, "plant_params": plant_params,
               "plant": plant, "nominal": None, "vessel_model": vessel["model"]}
        reference = None
        if "reference" in self.data:
            rtype, rvalues = _typed(self.data["reference"], REFERENCES, "reference")
            try:
                reference = rtype.build(rvalues)
            except (TypeError, ValueError) as err:
                raise ScenarioError(f"[reference]: {err}") from None
        ctx["reference"] = reference
        ctype, cvalues = _typed(self.data["controller"], CONTROLLERS, "controller")
        controller = ctype.build(cvalues, ctx)
        loads = []
        for table in self._disturbance_tables():
            dtype, dvalues = _typed(table, DISTURBANCES, "disturbance")
            load = dtype.build(dvalues, ctx)
            if load is not None:
                loads.append(load)
        for name, wrap in CONTROLLER_WRAPPERS.items():
            if name in self.data:
                controller = wrap(self.data[name], controller, ctx, loads)
        load = loads[0] if len(loads) == 1 else (dist.SumOfLoads(loads) if loads else None)
        initial = take(self.data.get("initial", {}), vtype.initial_fields, "[initial]")
        q0, nu0 = vtype.initial(dict(initial), reference)
        return Setup(plant, controller, reference, load, q0, nu0, limits, ctx["nominal"])

    def run(self, *, progress=None) -> tuple[Log, Setup]:
        """Build and simulate; returns the log and the setup it ran."""
        setup = self.build()
        s = self.settings
        log = simulate(setup.plant, setup.controller, setup.reference, duration=s["duration"],
                       control_period=s["control_period"], q0=setup.q0, nu0=setup.nu0,
                       load=setup.load, seed=s["seed"], progress=progress)
        return log, setup


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario file (or a shipped scenario's name)."""
    path = resolve_scenario(path)
    try:
        with open(path, "rb") as fh:
            data = tomllib.load(fh)
    except tomllib.TOMLDecodeError as err:
        raise ScenarioError(f"{path}: not valid TOML: {err}") from None
    except OSError as err:
        raise ScenarioError(f"{path}: cannot read: {err.strerror}") from None
    try:
        return Scenario(data, str(path))
    except ScenarioError as err:
        raise ScenarioError(f"{path}: {err}") from None


def shipped_scenarios() -> dict[str, Path]:
    """Shipped scenario names and their files."""
    folder = resources.files(SCENARIO_PACKAGE)
    return {Path(str(f)).stem: Path(str(f)) for f in sorted(folder.iterdir(), key=lambda f: f.name)
            if f.name.endswith(".toml")}


def resolve_scenario(name_or_path: str | Path) -> Path:
    path = Path(name_or_path)
    if path.exists():
        return path
    shipped = shipped_scenarios()
    if str(name_or_path) in shipped:
        return shipped[str(name_or_path)]
    raise ScenarioError(f"no scenario file {str(name_or_path)!r} (shipped: {', '.join(shipped)})")


#: Modules that add vessel, controller, reference or disturbance types to the
#: registries above when imported (one per line).
PLUGIN_MODULES: list[str] = [
    "mjship.environment.plugin",
    "mjship.container_scenarios",
    "mjship.paper_a",
    "mjship.montecarlo",
    "mjship.observer_section",
]


def _load_plugins() -> None:
    import importlib
    for module in PLUGIN_MODULES:
        importlib.import_module(module)


_load_plugins()
