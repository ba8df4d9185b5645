"""Cost of the environment models per physics step, alone and in a closed loop.

Run: python benchmarks/environment_speed.py
"""

import math
import time

import numpy as np

from mjship.environment import Current, ProjectedAreaCoefficients, Waves, Wind
from mjship.scenario.scenario import load_scenario
from mjship.vessels.cybership.hull import CYBERSHIP


def per_call(load, n=20_000):
    """Best of 3, microseconds per ``load(t, q, nu)`` (and ``current``) call."""
    load.reset(np.random.default_rng(0), 100.0)
    q, nu = np.array([0.3, -0.2, 0.4]), np.array([0.1, 0.01, 0.02])
    best = math.inf
    for _ in range(3):
        t0 = time.perf_counter()
        for i in range(n):
            load(i * 0.005, q, nu)
            if load.has_current:
                load.current(i * 0.005, q)
        best = min(best, (time.perf_counter() - t0) / n)
    return best * 1e6


def loop(name, duration=100.0, calm=False):
    scenario = load_scenario(name)
    scenario.data["scenario"]["duration"] = duration
    if calm:
        scenario.data.pop("disturbance")
    log, _ = scenario.run()
    steps = duration / scenario.settings["timestep"]
    return steps / log.wall_time


if __name__ == "__main__":
    print(f"current (Gauss-Markov): {per_call(Current(speed=0.02, speed_std=0.005, direction_std=0.1)):.1f} us/call")
    print(
        f"wind + Harris gusts (200 harmonics): "
        f"{per_call(Wind(speed=1.1, coefficients=ProjectedAreaCoefficients(CYBERSHIP), gusts='harris')):.1f} us/call"
    )
    for n in (50, 100, 200):
        print(f"waves, {n} harmonics: {per_call(Waves(hs=0.027, tp=0.82, hull=CYBERSHIP, n_components=n)):.1f} us/call")
    for name in ("cybership-eight-moderate-sea", "container-course-rough-sea"):
        print(f"{name}: {loop(name):,.0f} steps/s (calm: {loop(name, calm=True):,.0f} steps/s)")
