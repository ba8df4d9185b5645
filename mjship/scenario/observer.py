"""The ``[observer]`` scenario section: a wave filter between the measured state and the controller.

::

    [observer]
    type = "wave_filter"     # controllers.observer.WaveObserver (Kalman filter + 2nd-order wave model)
    peak_period = 9.0        # [s]; default: the Tp of the scenario's [[disturbance]] waves
    frequency = "encounter"  # tune to the encounter frequency at the estimated speed and heading ("peak": to 2 pi / Tp)
    wave_direction_deg = 90  # [deg] the waves travel towards (default: the scenario's waves')
    zeta = 0.1               # wave model damping
    lf_bandwidth = 1.5       # [rad/s] the low-frequency motion is followed up to here (default w0 / 4)
    wave_ratio = 1.0         # wave noise / measurement noise, per w0
    channels = ["x", "y", "psi", "u", "v", "r"]   # the states filtered (default: those measured)

``type = "model"`` is :class:`~mjship.controllers.observer.ModelObserver`: an extended
Kalman filter whose low-frequency part is the controller's own planar model
(``[controller].nominal``, else the vessel's design model) driven by the command,
plus the wave model at the encounter frequency and a slowly varying bias; it reads
``peak_period``, ``frequency``, ``wave_direction_deg``, ``zeta`` and::

    wave_motion = 0.001      # [m] RMS wave-frequency position of the hull (default Hs / 4 of the waves)
    wave_heading_deg = 0.15  # [deg] RMS wave-frequency heading (default wave_motion / (L / 2), in degrees)
    position_noise = 0.002   # [m] measurement noise std (default 2 wave_motion)
    heading_noise_deg = 2.0  # [deg] (default 13.3 wave_heading_deg)
    accel_noise = 1e-5       # [m/s^2/sqrt(s)] model error (default 1.7e-4 wave_motion w0^2)
    bias_noise = 1e-5        # [m/s^2/sqrt(s)] bias random walk (default 1.7e-4 wave_motion w0^2)

The defaults keep the ratios of the values above, tuned on paper B's C2 on the CyberShip
eight in the moderate sea (``mjship report sea-keeping``): measurement noise well above
the wave motion, so the model carries the estimate between slow corrections (C2
amplifies any wave motion left in its input; see the report).

Without a ``peak_period`` and without waves in the scenario the section is an
error (there is nothing to tune the filter to).

Declares the section only (:data:`FIELDS`, :func:`check`, :func:`wrap`);
:mod:`mjship.scenario.registry` lists it, and :meth:`Scenario.build
<mjship.scenario.scenario.Scenario.build>` applies :func:`wrap` to the built controller.
"""

from __future__ import annotations

import math

import numpy as np

from mjship.controllers.observer import EncounterWaveObserver, ModelObserver, ObservedController, WaveObserver
from mjship.core.schema import Field, ScenarioError, positive, take

FIELDS = {
    "type": Field("str", "wave_filter", choices=("wave_filter", "model")),
    "frequency": Field("str", "encounter", choices=("encounter", "peak")),
    "wave_direction_deg": Field(
        "float",
        None,
        lambda v: math.isfinite(v),
        "must be finite",
        doc="[deg] the direction the waves travel towards (default: the scenario's waves')",
    ),
    "wave_motion": Field("float", None, lambda v: v > 0, "must be positive", doc="[m] RMS wave-frequency position"),
    "wave_heading_deg": Field("float", None, lambda v: v > 0, "must be positive", doc="[deg] RMS wave heading"),
    "position_noise": Field("float", None, lambda v: v > 0, "must be positive", doc="[m] position noise std"),
    "heading_noise_deg": Field("float", None, lambda v: v > 0, "must be positive", doc="[deg] heading noise std"),
    "accel_noise": Field("float", None, lambda v: v > 0, "must be positive", doc="[m/s^2/sqrt(s)] model error"),
    "bias_noise": Field("float", None, lambda v: v > 0, "must be positive", doc="[m/s^2/sqrt(s)] bias walk"),
    "peak_period": Field(
        "float",
        None,
        lambda v: v > 0,
        "must be positive",
        doc="wave peak period Tp [s] the filter is tuned to (default: the scenario's waves)",
    ),
    "zeta": Field("float", 0.1, lambda v: 0 < v < 1, "must lie in (0, 1)", doc="wave model damping"),
    "lf_bandwidth": Field(
        "float",
        None,
        lambda v: v > 0,
        "must be positive",
        doc="[rad/s] low-frequency bandwidth of the filter (default w0 / 4)",
    ),
    "wave_ratio": positive("wave noise over measurement noise [-]", 1.0),
    "channels": Field(
        "any",
        None,
        lambda v: isinstance(v, list) and all(isinstance(c, str) for c in v) and v,
        "must be a non-empty list of state names",
        doc="states to filter (default x, y, psi, u, v, r)",
    ),
}


#: Keys that only one observer type reads (a key for the other type is refused, not ignored).
MODEL_ONLY = ("wave_motion", "wave_heading_deg", "position_noise", "heading_noise_deg", "accel_noise", "bias_noise")
FILTER_ONLY = ("lf_bandwidth", "wave_ratio", "channels")


def _values(table) -> dict:
    """The section's values, refusing a key the chosen type (or frequency) does not read."""
    values = take(table, FIELDS, "[observer]")
    unread = FILTER_ONLY if values["type"] == "model" else MODEL_ONLY
    for key in unread:
        if key in table:
            raise ScenarioError(f'[observer].{key}: not read by type = "{values["type"]}"')
    if values["frequency"] == "peak" and "wave_direction_deg" in table:
        raise ScenarioError('[observer].wave_direction_deg: not read with frequency = "peak"')
    return values


def check(table) -> None:
    _values(table)


def _waves(loads) -> list:
    out, stack = [], list(loads)
    while stack:
        load = stack.pop()
        stack.extend(getattr(load, "loads", []) or [])
        if getattr(load, "tp", None) is not None:
            out.append(load)
    return out


def _peak_period(values: dict, loads) -> float:
    if values["peak_period"] is not None:
        return values["peak_period"]
    waves = _waves(loads)
    if not waves:
        raise ScenarioError("[observer].peak_period: missing (the scenario has no waves to tune the filter to)")
    return float(waves[0].tp)


def _direction(values: dict, loads) -> float | None:
    """The wave direction [rad] for the encounter frequency (``None``: tune to the peak)."""
    if values["frequency"] == "peak":
        return None
    if values["wave_direction_deg"] is not None:
        return math.radians(values["wave_direction_deg"])
    waves = _waves(loads)
    if not waves:
        raise ScenarioError(
            '[observer].wave_direction_deg: missing (no waves in the scenario; give it or frequency = "peak")'
        )
    return float(waves[0].direction)


def _model_observer(values, ctx, loads, w0, direction):
    params = ctx.get("nominal") or ctx.get("plant_params")
    if params is None or not all(hasattr(params, n) for n in ("m11", "m22", "m33", "d11", "d22", "d33")):
        raise ScenarioError('[observer].type: "model" needs a planar design model (m11 ... d33); this vessel has none')
    waves = _waves(loads)
    wave = values["wave_motion"]
    if wave is None:
        if not waves:
            raise ScenarioError("[observer].wave_motion: missing (no waves in the scenario to take Hs / 4 from)")
        wave = float(waves[0].hs) / 4.0
    heading = values["wave_heading_deg"]
    if heading is None:
        if not waves:
            raise ScenarioError("[observer].wave_heading_deg: missing (no waves in the scenario to size it from)")
        heading = math.degrees(wave / (waves[0].hull.length / 2.0))
    length = waves[0].hull.length / 2.0 if waves else 1.0
    accel = 1.7e-4 * wave * w0 * w0 if values["accel_noise"] is None else values["accel_noise"]
    bias = 1.7e-4 * wave * w0 * w0 if values["bias_noise"] is None else values["bias_noise"]
    plant = ctx["plant"]
    lo, hi = np.asarray(plant.vessel.index.ctrl_lo, float), np.asarray(plant.vessel.index.ctrl_hi, float)
    dyn = plant.dynamics
    zero = np.zeros(3)

    def tau_from_command(command):  # the force the hull gets: the command clipped to the actuators' range
        return dyn.tau_from_actuators(np.clip(command, lo, hi), zero, zero)

    return ModelObserver(
        dyn.state_names,
        params=params,
        period=ctx["period"],
        w0=w0,
        zeta=values["zeta"],
        direction=direction,
        wave_motion=wave,
        wave_heading=math.radians(heading),
        position_noise=2.0 * wave if values["position_noise"] is None else values["position_noise"],
        heading_noise=math.radians(
            heading * 13.3 if values["heading_noise_deg"] is None else values["heading_noise_deg"]
        ),
        accel_noise=accel,
        bias_noise=bias,
        length=length,
        tau_from_command=tau_from_command,
    )


def _filter_kwargs(values: dict, w0: float, period: float) -> dict:
    """A wave filter's settings from the section's ``values`` (single vessel and batch alike)."""
    return dict(
        w0=w0,
        zeta=values["zeta"],
        period=period,
        lf_bandwidth=values["lf_bandwidth"],
        wave_ratio=values["wave_ratio"],
        channels=values["channels"],
    )


def wrap(table, controller, ctx, loads):
    """The built ``controller`` fed the observer's estimate (``loads``: the scenario's, for the waves)."""
    values = _values(table)
    tp = _peak_period(values, loads)
    direction = _direction(values, loads)
    w0 = 2 * math.pi / tp
    try:
        if values["type"] == "model":
            observer = _model_observer(values, ctx, loads, w0, direction)
        else:
            kw = _filter_kwargs(values, w0, ctx["period"])
            state_names = ctx["plant"].dynamics.state_names
            observer = (
                WaveObserver(state_names, **kw)
                if direction is None
                else EncounterWaveObserver(state_names, direction=direction, **kw)
            )
    except ScenarioError:
        raise
    except ValueError as err:
        raise ScenarioError(f"[observer]: {err}") from None
    return ObservedController(observer, controller)


def wrap_batch(table, controller, *, state_names, period: float):
    """:func:`wrap` for a batch of vessels (the Monte Carlo's fleet: states ``(n, ...)``, no batched waves).

    Only the peak-tuned wave filter has a batched version: it needs ``peak_period`` (the batch's
    loads hold no waves) and ``frequency = "peak"``.
    """
    values = take(table, FIELDS, "[observer]")
    if values["type"] != "wave_filter":
        raise ScenarioError(f'[observer].type: {values["type"]!r} has no batched version (batched: "wave_filter")')
    if values["frequency"] != "peak":
        raise ScenarioError('[observer].frequency: a batch run tunes the filter to the peak only; write "peak"')
    if values["peak_period"] is None:
        raise ScenarioError("[observer].peak_period: missing (a batch run has no waves to tune the filter to)")
    _values(table)  # and no key the batched filter would ignore
    try:
        observer = WaveObserver(state_names, **_filter_kwargs(values, 2 * math.pi / values["peak_period"], period))
    except ValueError as err:
        raise ScenarioError(f"[observer]: {err}") from None
    return ObservedController(observer, controller)
