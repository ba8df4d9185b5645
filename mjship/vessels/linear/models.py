"""Paper A's linearised roll-sway-yaw container-ship models (Blanke & Jensen 1997).

State ``x = [v, r, p, phi, psi]`` (sway [m/s], yaw rate [rad/s], roll rate
[rad/s], roll [rad], heading [rad]), input the rudder angle ``delta`` [rad],
outputs ``p`` and ``psi``.  ``x_dot = A x + b delta``.  Note the rudder sign:
positive ``delta`` gives a negative yaw rate (``b_r < 0``).

Paper A eq. (1) "A1" is open-loop unstable (eigenvalue +0.009464); eq. (2)
"A2" is the parameter-tuned, stable model.  Eq. (20) of the paper is A1's
transfer function rounded to 4 decimals, which breaks it: always derive
transfer functions from ``(A, b)`` at full precision.
"""

from __future__ import annotations

import numpy as np

STATE_NAMES = ("v", "r", "p", "phi", "psi")

#: Paper A eq. (1).
A1 = np.array(
    [
        [-0.0122, -4.4802, -0.0300, -0.0256, 0.0],
        [-0.0012, -0.2211, -0.0062, -0.0009, 0.0],
        [0.0025, -0.6504, -0.0252, -0.0282, 0.0],
        [0.0, 0.0, 1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0, 0.0],
    ]
)
B1 = np.array([0.1315, -0.0050, -0.0043, 0.0, 0.0])

#: Paper A eq. (2).
A2 = np.array(
    [
        [-0.0115, -3.2325, -0.1112, -0.0694, 0.0],
        [-0.0010, -0.2216, -0.0066, -0.0010, 0.0],
        [0.0037, 0.0960, -0.0752, -0.0552, 0.0],
        [0.0, 0.0, 1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0, 0.0],
    ]
)
B2 = np.array([0.1217, -0.0050, -0.0103, 0.0, 0.0])

MODELS = {"A1": (A1, B1), "A2": (A2, B2)}
