"""The closed-loop runs behind ``mjship report paper-a``.

Each run is a heading (or route) experiment: a plant, a controller, a reference
and a steering machine.  Runs go through MuJoCo (the scenario machinery, the
container helper's rudder plants) when those vessel types are registered, and
every linear run is also done by the exact zero-order-hold simulation of
:func:`mjship.experiments.paper_a.analysis.simulate_linear`, the independent check of the MuJoCo plant.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from mjship.controllers.tytus import HarmonicSignal, cosine_heading, paper_five_state, ship_chain
from mjship.core.frames import wrap_angle
from mjship.experiments.paper_a.analysis import simulate_linear
from mjship.scenario.scenario import Scenario
from mjship.vessels.container.params import STEERING_MACHINES
from mjship.vessels.linear.models import MODELS

FIG7 = cosine_heading()  # paper A Fig. 7: -0.1 cos t + 0.1 [rad]
SCALED = cosine_heading(omega=0.05)  # the same, 20 times slower

#: The steering machines of the report's linear runs (paper A eq. (3): |delta| <= 35 deg,
#: |delta_dot| <= 2.3 or 4.6 deg/s; MSS: 10 deg, 5 deg/s; 1 s time constant, the spec's),
#: read from the container ship's presets; ``None``: an ideal servo.
SERVOS = {"ideal": None, **{name: STEERING_MACHINES[name] for name in ("paper_a_2.3", "paper_a_4.6", "mss")}}


@dataclasses.dataclass
class HeadingRun:
    """A logged heading run (control-period samples)."""

    label: str
    engine: str
    t: np.ndarray
    psi: np.ndarray
    psi_o: np.ndarray
    p: np.ndarray
    phi: np.ndarray
    demand: np.ndarray
    rudder: np.ndarray
    x: np.ndarray | None = None
    y: np.ndarray | None = None
    extra: dict = dataclasses.field(default_factory=dict)

    @property
    def error(self) -> np.ndarray:
        return wrap_angle(self.psi_o - self.psi)

    def late(self, fraction: float = 0.5) -> np.ndarray:
        return self.t >= self.t[-1] * (1 - fraction)

    def max_error(self, fraction: float = 0.5) -> float:
        return float(np.max(np.abs(self.error[self.late(fraction)])))

    def max_demand(self, fraction: float = 0.5) -> float:
        return float(np.max(np.abs(self.demand[self.late(fraction)])))


def zoh_servo(name: str):
    """The steering machine as an explicit-Euler step ``(demand, delta, h) -> delta``, or None."""
    spec = SERVOS[name]
    if spec is None:
        return None
    dmax, rmax, tc = spec.delta_max, spec.rate_max, spec.time_constant

    def step(demand, delta, h):
        c = min(max(demand, -dmax), dmax)
        return delta + h * min(max((c - delta) / tc, -rmax), rmax)

    return step


def linear_zoh(
    model: str,
    controller,
    reference: HarmonicSignal,
    *,
    servo: str,
    duration: float,
    period: float,
    label: str,
    servo_step: float = 0.005,
    x0=None,
) -> HeadingRun:
    """Exact ZOH run on paper A's model (paper frame, state ``[v, r, p, phi, psi]``).

    The steering machine is stepped every ``servo_step`` [s] (at most) within a period.
    """
    A, b = MODELS[model]
    servo_fn = zoh_servo(servo)
    sub = 1 if servo_fn is None else max(1, int(round(period / servo_step)))
    t, x, demand, rudder = simulate_linear(
        A, b, controller, reference, duration=duration, period=period, rudder=servo_fn, substeps=sub, x0=x0
    )
    return HeadingRun(label, "exact ZOH (scipy)", t, x[:, 4], reference(t), x[:, 2], x[:, 3], demand, rudder)


def scenario_run(
    vessel: dict,
    controller: dict,
    reference: dict,
    *,
    duration: float,
    period: float,
    timestep: float,
    initial: dict | None = None,
    label: str,
):
    """Run a scenario built in code; returns ``(log, setup)``."""
    data = {
        "scenario": {"name": label, "duration": duration, "timestep": timestep, "control_period": period},
        "vessel": vessel,
        "controller": controller,
        "reference": reference,
    }
    if initial:
        data["initial"] = initial
    return Scenario(data, f"<report: {label}>").run()


def heading_from_log(log, reference, *, label: str, engine: str = "MuJoCo") -> HeadingRun:
    psi_o = reference(log.t) if isinstance(reference, HarmonicSignal) else np.full(len(log.t), np.nan)
    col = log.column
    names = log.state_names
    return HeadingRun(
        label,
        engine,
        log.t,
        col("psi"),
        psi_o,
        col("p"),
        col("phi"),
        log.command[:, 0],
        col("delta") if "delta" in names else log.applied[:, 0],
        x=col("x"),
        y=col("y"),
    )


def chain(k: float = 1000.0, period: float = 0.01, **kw):
    return ship_chain(k=k, period=period, **kw)


def five_state(model: str, *, physical: bool, k: float = 1000.0, period: float = 0.01):
    A, b = MODELS[model]
    return paper_five_state(A, b, k=k, period=period, physical=physical)


def divergence_time(run: HeadingRun, threshold: float = 1.0) -> float | None:
    """First time [s] the heading error exceeds ``threshold`` [rad], or None."""
    big = np.nonzero(np.abs(run.psi_o - run.psi) > threshold)[0]
    return float(run.t[big[0]]) if len(big) else None
