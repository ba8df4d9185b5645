"""What every surface hull on slide-x, slide-y and yaw-hinge joints shares.

The kinematics of such a hull do not depend on its parameters: ``q = [x, y, psi]``
in the world frame, ``nu = [u, v, r]`` in the body frame, ``eta_dot = R(psi) nu``.
:class:`PlanarHull` gives a :class:`~mjship.core.dynamics.VesselDynamics` those
maps; :data:`PLANAR_INITIAL` and :func:`planar_initial` read such a hull's
``[initial]`` scenario table.  A vessel's own package adds its kinetics
(``nu_dot``) and parameters.
"""

from __future__ import annotations

import math

import numpy as np

from mjship.core.dynamics import VesselDynamics
from mjship.core.schema import Field, ScenarioError, angle_deg


def planar_qacc(c, s, xd, yd, r, ud, vd, rd):
    """``d/dt (R(psi) [u, v], r) = (R(psi) [u_dot, v_dot] + r [-y_dot, x_dot], r_dot)``.

    ``c, s = cos psi, sin psi``; floats or arrays alike.
    """
    return c * ud - s * vd - r * yd, s * ud + c * vd + r * xd, rd


class PlanarHull(VesselDynamics):
    """The kinematics of a hull on joints ``x``, ``y``, ``yaw`` (``q = [x, y, psi]``, ``nu = [u, v, r]``)."""

    joints = ("x", "y", "yaw")
    q_names = ("x", "y", "psi")
    nu_names = ("u", "v", "r")

    def nu_from_qvel(self, q, qvel):
        q, qvel = np.asarray(q), np.asarray(qvel)
        c, s = np.cos(q[..., 2]), np.sin(q[..., 2])
        xd, yd = qvel[..., 0], qvel[..., 1]
        return np.stack([c * xd + s * yd, -s * xd + c * yd, qvel[..., 2]], axis=-1)

    def qvel_from_nu(self, q, nu):
        q, nu = np.asarray(q), np.asarray(nu)
        c, s = np.cos(q[..., 2]), np.sin(q[..., 2])
        u, v = nu[..., 0], nu[..., 1]
        return np.stack([c * u - s * v, s * u + c * v, nu[..., 2]], axis=-1)

    def qacc_from_nu_dot(self, q, nu, nu_dot):
        q, nu, nu_dot = np.asarray(q), np.asarray(nu), np.asarray(nu_dot)
        c, s = np.cos(q[..., 2]), np.sin(q[..., 2])
        u, v, r = nu[..., 0], nu[..., 1], nu[..., 2]
        xd, yd = c * u - s * v, s * u + c * v
        return np.stack(planar_qacc(c, s, xd, yd, r, nu_dot[..., 0], nu_dot[..., 1], nu_dot[..., 2]), axis=-1)

    def current_in_body(self, q, current):
        q, current = np.asarray(q, float), np.asarray(current, float)
        c, s = np.cos(q[..., 2]), np.sin(q[..., 2])
        vx, vy = current[..., 0], current[..., 1]
        return np.stack(np.broadcast_arrays(c * vx + s * vy, -s * vx + c * vy, 0.0 * vx), axis=-1)


#: The ``[initial]`` table of a planar hull.
PLANAR_INITIAL = {
    "on_reference": Field("bool", False, doc="start exactly on the reference"),
    "x": Field("float", 0.0, doc="[m]"),
    "y": Field("float", 0.0, doc="[m]"),
    "psi_deg": angle_deg("heading [deg]"),
    "u": Field("float", 0.0, doc="surge [m/s]"),
    "v": Field("float", 0.0, doc="sway [m/s]"),
    "r": Field("float", 0.0, doc="yaw rate [rad/s]"),
}


def on_reference_state(reference, t: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Planar state exactly on the reference: its position, tangent heading, speed, turn rate."""
    pos = reference.position(t)
    return (
        np.array([pos[0], pos[1], float(reference.path_heading(t))]),
        np.array([float(reference.path_speed(t)), 0.0, float(reference.path_heading_rate(t))]),
    )


def planar_initial(values: dict, reference) -> tuple[np.ndarray, np.ndarray]:
    """``(q0, nu0)`` from a validated :data:`PLANAR_INITIAL` table (degrees in, radians out)."""
    if values.pop("on_reference"):
        if reference is None:
            raise ScenarioError("[initial].on_reference needs a [reference]")
        return on_reference_state(reference)
    q0 = np.array([values["x"], values["y"], math.radians(values["psi_deg"])])
    return q0, np.array([values["u"], values["v"], values["r"]])
