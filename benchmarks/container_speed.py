"""Steps per second of the container ship and the linear plant in MuJoCo (open loop, one hull).

Run: python benchmarks/container_speed.py
"""

import math
import time

import numpy as np

from controllers.manoeuvre import RudderStep
from mjship.container import ContainerShip, LinearShip
from mjship.container_params import steering_machine
from mjship.container_plant import RudderPlant
from mjship.simulate import simulate


def rate(dyn, hold, duration=600.0, h=0.05):
    plant = RudderPlant(dyn, timestep=h, shaft_rpm=70.0)
    ctl = RudderStep(rudder=math.radians(20), at=10.0, hold=hold, period=0.5)
    best = 0.0
    for _ in range(3):
        t0 = time.perf_counter()
        simulate(plant, ctl, None, duration=duration, control_period=0.5, q0=np.zeros(4), nu0=[math.nan, 0, 0, 0])
        best = max(best, duration / h / (time.perf_counter() - t0))
    return best


if __name__ == "__main__":
    print(f"container ship: {rate(ContainerShip(steering=steering_machine('imo_35')), [70.0]):,.0f} steps/s")
    print(f"linear A1:      {rate(LinearShip('A1', steering=steering_machine('paper_a_2.3')), []):,.0f} steps/s")
