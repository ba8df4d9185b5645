"""Design models of the container ship (and the linear ships) for the limit-aware controllers.

:func:`linear_design_model` linearises a rudder ship's hull about its straight,
steady run (central differences of the hull's ``nu_dot``) on paper A's state
``[v, r, p, phi, psi]`` in mjship's frame; :func:`auto_chain_design` feeds it, the
steering machine and a reference bandwidth to
:func:`mjship.controllers.tytus_design.design_chain` (``k = "auto"`` in a scenario).
"""

from __future__ import annotations

import math

import numpy as np

from mjship.controllers.tytus_design import ChainDesign, design_chain


def linear_design_model(dynamics, *, n_rpm: float | None = None, step: float = 1e-6):
    """``(A, b, U0)``: ``x_dot = A x + b delta`` on ``[v, r, p, phi, psi]`` (mjship frame), speed U0 [m/s].

    A linear ship (:mod:`mjship.vessels.linear`, its own ``A``, ``b``) returns its own model; a hull with a
    shaft is linearised at the steady speed of ``n_rpm``.
    """
    if getattr(dynamics, "A", None) is not None:
        return np.asarray(dynamics.A, float), np.asarray(dynamics.b, float), float(dynamics.speed)
    if n_rpm is None:
        raise ValueError("a hull with a shaft needs the shaft speed to linearise at")
    u0 = dynamics.steady_speed(n_rpm)

    def f(x, delta):
        v, r, p, phi, _ = x
        q = np.array([0.0, 0.0, 0.0, phi])
        nu = np.array([u0, v, p, r])
        ud, vd, pd, rd = dynamics.nu_dot(q, nu, np.array([delta, n_rpm]))
        return np.array([vd, rd, pd, p, r * math.cos(phi)])

    x0 = np.zeros(5)
    A = np.zeros((5, 5))
    for j in range(5):
        e = np.zeros(5)
        e[j] = step
        A[:, j] = (f(x0 + e, 0.0) - f(x0 - e, 0.0)) / (2 * step)
    b = (f(x0, step) - f(x0, -step)) / (2 * step)
    return A, b, u0


def auto_chain_design(
    dynamics,
    *,
    period: float,
    bandwidth: float | None = None,
    distance: float | None = None,
    amplitude: float = math.radians(10.0),
    n_rpm: float | None = None,
    rudder_sign: float = -1.0,
) -> ChainDesign:
    """The limit-aware chain design for ``dynamics``' steering machine.

    The reference bandwidth is ``bandwidth`` [rad/s] or, for LOS guidance, the
    speed over the guidance distance ``U0 / distance`` [m].
    """
    A, b, u0 = linear_design_model(dynamics, n_rpm=n_rpm)
    steering = dynamics.steering
    if bandwidth is None:
        if distance is None:
            raise ValueError("auto design needs the reference bandwidth or the guidance distance")
        bandwidth = u0 / distance
    tc = steering.time_constant if steering.time_constant > 0 else 0.1
    return design_chain(
        A,
        b,
        delta_max=steering.delta_max,
        rate_max=steering.rate_max,
        time_constant=tc,
        period=period,
        bandwidth=bandwidth,
        amplitude=amplitude,
        rudder_sign=rudder_sign,
    )


def turning_trajectory(
    dynamics, *, rudder: float, n_rpm: float | None = None, duration: float = 900.0, samples: int = 9001
):
    """A turning circle of ``dynamics`` from the steady straight run: ``(t, x, y, psi)`` (scipy).

    The rudder command ``rudder`` [rad] is given at ``t = 0`` through the ship's
    steering machine (its angle and rate limits and lag: the reach is in the data).
    """
    import scipy.integrate

    u0 = dynamics.steady_speed(n_rpm) if n_rpm is not None else float(dynamics.speed)
    nm = len(dynamics.machinery_names)
    z0 = np.zeros(8 + nm)
    z0[4] = u0
    command = [rudder] + ([n_rpm] if nm > 1 else [])
    if nm > 1:
        z0[9] = n_rpm
    t = np.linspace(0.0, duration, samples)
    sol = scipy.integrate.solve_ivp(
        lambda _t, z: dynamics.rhs(_t, z, lambda _s: command),
        (0.0, duration),
        z0,
        t_eval=t,
        rtol=1e-8,
        atol=1e-8,
        max_step=1.0,
    )
    return sol.t, sol.y[0], sol.y[1], sol.y[2]


def wheel_over_distances(dynamics, route, *, rudder: float, n_rpm: float | None = None) -> np.ndarray:
    """Wheel-over distance [m] of every inner waypoint of ``route`` (:mod:`mjship.controllers.wheel_over`)."""
    from mjship.controllers.wheel_over import route_wheel_over, turn_data

    t, x, y, psi = turning_trajectory(dynamics, rudder=rudder, n_rpm=n_rpm)
    return route_wheel_over(route, turn_data(t, x, y, psi))
