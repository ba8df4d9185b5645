"""The ``[observer]`` scenario section: a wave filter between the measured state and the controller.

::

    [observer]
    type = "wave_filter"     # controllers.observer.WaveObserver (Kalman filter + 2nd-order wave model)
    peak_period = 9.0        # [s]; default: the Tp of the scenario's [[disturbance]] waves
    zeta = 0.1               # wave model damping
    lf_bandwidth = 1.5       # [rad/s] the low-frequency motion is followed up to here (default w0 / 4)
    wave_ratio = 1.0         # wave noise / measurement noise, per w0
    channels = ["x", "y", "psi", "u", "v", "r"]   # the states filtered (default: those measured)

Without a ``peak_period`` and without waves in the scenario the section is an
error (there is nothing to tune the filter to).

Declares the section only (:data:`FIELDS`, :func:`check`, :func:`wrap`);
:mod:`mjship.scenario.registry` lists it, and :meth:`Scenario.build
<mjship.scenario.scenario.Scenario.build>` applies :func:`wrap` to the built controller.
"""

from __future__ import annotations

import math

from mjship.controllers.observer import ObservedController, WaveObserver
from mjship.core.schema import Field, ScenarioError, positive, take

FIELDS = {
    "type": Field("str", "wave_filter", choices=("wave_filter",)),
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


def check(table) -> None:
    take(table, FIELDS, "[observer]")


def _peak_period(values: dict, loads) -> float:
    if values["peak_period"] is not None:
        return values["peak_period"]
    tps = []
    stack = list(loads)
    while stack:
        load = stack.pop()
        stack.extend(getattr(load, "loads", []) or [])
        if getattr(load, "tp", None) is not None:
            tps.append(float(load.tp))
    if not tps:
        raise ScenarioError("[observer].peak_period: missing (the scenario has no waves to tune the filter to)")
    return tps[0]


def wrap(table, controller, ctx, loads):
    """The built ``controller`` fed the wave filter's estimate (``loads``: the scenario's, for the waves' Tp)."""
    values = take(table, FIELDS, "[observer]")
    tp = _peak_period(values, loads)
    try:
        observer = WaveObserver(
            ctx["plant"].dynamics.state_names,
            w0=2 * math.pi / tp,
            zeta=values["zeta"],
            period=ctx["period"],
            lf_bandwidth=values["lf_bandwidth"],
            wave_ratio=values["wave_ratio"],
            channels=values["channels"],
        )
    except ValueError as err:
        raise ScenarioError(f"[observer]: {err}") from None
    return ObservedController(observer, controller)
