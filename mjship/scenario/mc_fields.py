"""The ``[montecarlo]`` table of a scenario file (its fields only, so that the scenario layer can check it)."""

from __future__ import annotations

import json

from mjship.core.schema import Field, ScenarioError, positive, take


def _integrators(value) -> bool:
    return isinstance(value, list) and value and all(isinstance(p, int) and 0 <= p <= 6 for p in value)


def _bools(value) -> bool:
    return isinstance(value, list) and value and all(isinstance(b, bool) for b in value)


def _range(value) -> bool:
    return value is None or (len(value) == 2 and 0 < value[0] < value[1])


#: The ``[montecarlo]`` table.
MC_FIELDS = {
    "integrators": Field("any", [0, 1, 2], _integrators, "must be a list of p in 0..6", doc="C1: 0, C2: 1, C3: 2"),
    "anti_windup": Field(
        "any", [False], _bools, "must be a list of true/false", doc="run every controller with each setting"
    ),
    "samples": Field("int", None, lambda v: v >= 1, "must be at least 1", doc="default: from eps, delta"),
    "eps": Field("float", 0.007, lambda v: 0 < v < 1, "must lie in (0, 1)", doc="accuracy (Tempo & Ishii)"),
    "delta": Field("float", 0.01, lambda v: 0 < v < 1, "must lie in (0, 1)", doc="1 - confidence"),
    "roots_range": Field(
        "floats",
        [0.5, 0.99],
        lambda v: len(v) == 2 and 0 < v[0] < v[1] < 1,
        "must be [a, b] with 0 < a < b < 1",
        doc="roots ~ U(a, b) (paper: 0.5, 0.99)",
    ),
    "plant_scale_range": Field(
        "floats",
        None,
        _range,
        "must be [lo, hi] with 0 < lo < hi",
        doc="sample the plant scale ~ U(lo, hi) instead of [vessel].scale",
    ),
    "sample_disturbance_seeds": Field("bool", False, doc="each sample its own disturbance seed"),
    "divergence_error": positive("position error [m] that flags a sample as diverged", 20.0),
    "max_speed": positive("speed [m/s] that flags a sample as diverged", 2.0),
    "chunk": Field(
        "int",
        None,
        lambda v: v >= 1,
        "must be at least 1",
        doc="samples per batch (default: at most 500, and at least 2 chunks per worker)",
    ),
    "trajectory_every": Field("int", 10, lambda v: v >= 1, "must be at least 1", doc="control periods"),
    "engine": Field(
        "str",
        "mujoco",
        choices=("mujoco", "mjx"),
        doc="the samples' physics: MuJoCo with the hull plugin, or MJX on a JAX device (mjship[mjx]; RK4)",
    ),
}


def take_montecarlo(table) -> dict:
    """The ``[montecarlo]`` table checked (:data:`MC_FIELDS`), with its defaults; each controller listed once.

    ``integrators = [1, 1]`` (or ``anti_windup = [false, false]``) would run the same controller twice
    into one table: refused, naming the key.
    """
    options = take(table, MC_FIELDS, "[montecarlo]")
    for key in ("integrators", "anti_windup"):
        value = options[key]
        twice = [v for i, v in enumerate(value) if v in value[:i]]
        if twice:
            raise ScenarioError(
                f"[montecarlo].{key}: {json.dumps(twice[0])} is listed twice (each controller runs once), "
                f"got {json.dumps(value)}"
            )
    return options


def check_montecarlo(table) -> None:
    take_montecarlo(table)
