"""Why C1-C3 saturate all the time when they invert paper B's printed damping on Lefeber's plant.

The hull is held on a reference that moves along x, so the sacrificed heading is 0 and only
the heading/yaw-rate loop acts: ``m33 r' = Tr - d33 r`` integrated exactly over each control
period (zero-order hold, closed form). Inverting the plant's own d33 = 1 the heading error
shrinks about as fast as the law asks (k = 0.883 per period, on its Euler model); inverting
d33 = 10 (README, "What we found reproducing paper B") the controller's yaw-rate feedback
m33 (1 - k)/Ts = 4.9 kg m^2/s is smaller than the d33 excess it feeds forward (9), and the
heading loop, still stable here, slows to about 0.986 per period. Pure Python floats: the
bounds hold on any numpy/mujoco version.
"""

import math

from mjship.controllers.linear_algebra import LinearAlgebraController
from mjship.vessels.cybership.params import PARAMETER_SETS


class _AlongX:
    def position(self, t):
        return (0.1 * t, 0.0)


def _heading_after(nominal: str, steps: int = 200) -> float:
    plant, ts = PARAMETER_SETS["lefeber"], 0.1
    ctrl = LinearAlgebraController(params=PARAMETER_SETS[nominal], period=ts, k=0.883)  # C1, Table 1
    a = math.exp(-plant.d33 / plant.m33 * ts)
    psi, r = 0.01, 0.0
    for n in range(steps):
        t = n * ts
        _, tr = ctrl(t, [0.1 * t, 0.0, psi, 0.0, 0.0, r], _AlongX())
        r_ss = tr / plant.d33  # exact solution of m33 r' = Tr - d33 r with Tr held
        psi += r_ss * ts + (r - r_ss) * (1 - a) * plant.m33 / plant.d33
        r = r_ss + (r - r_ss) * a
    return psi


def _rate(nominal: str) -> float:
    """The heading error's decay per control period, from 10 s to 20 s (past the transient)."""
    return (abs(_heading_after(nominal, 200)) / abs(_heading_after(nominal, 100))) ** (1 / 100)


def test_matched_d33_heading_error_decays_near_k():
    assert 0.883 - 0.01 < _rate("lefeber") < 0.93  # measured 0.914: k on the Euler model, the plant exact


def test_printed_d33_on_lefeber_plant_slows_the_heading_loop():
    assert 0.98 < _rate("paper_b") < 1.0  # measured 0.986: 6.5x the matched time constant
