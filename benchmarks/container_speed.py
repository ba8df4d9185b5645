"""Steps per second of the container ship and the linear plant in MuJoCo (open loop, one hull).

Run: python benchmarks/container_speed.py
"""

import math
import time

import numpy as np

from mjship.controllers.manoeuvre import RudderStep
from mjship.core.simulate import simulate
from mjship.vessels.container.dynamics import ContainerShip, LinearShip
from mjship.vessels.container.params import steering_machine
from mjship.vessels.container.plant import RudderPlant


def rate(dyn, hold, duration=600.0, h=0.05):
    plant = RudderPlant(dyn, timestep=h, shaft_rpm=70.0)
    ctl = RudderStep(rudder=math.radians(20), at=10.0, hold=hold, period=0.5)
    best_wall = best_cpu = 0.0
    for _ in range(3):
        t0, c0 = time.perf_counter(), time.process_time()
        simulate(plant, ctl, None, duration=duration, control_period=0.5, q0=np.zeros(4), nu0=[math.nan, 0, 0, 0])
        steps = duration / h
        best_wall = max(best_wall, steps / (time.perf_counter() - t0))
        best_cpu = max(best_cpu, steps / (time.process_time() - c0))
    return best_wall, best_cpu


if __name__ == "__main__":
    for name, dyn, hold in (
        ("container ship", ContainerShip(steering=steering_machine("imo_35")), [70.0]),
        ("linear A1", LinearShip("A1", steering=steering_machine("paper_a_2.3")), []),
    ):
        wall, cpu = rate(dyn, hold)
        print(f"{name:15s} {wall:9,.0f} steps/s wall, {cpu:9,.0f} steps/s of CPU time")
