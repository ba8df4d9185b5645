"""Vessel equations of motion, independent of MuJoCo.

A :class:`VesselDynamics` maps the generalised state of a hull (the MuJoCo joint
coordinates ``q`` and body-frame velocities ``nu``) and its body-frame loads to
the model's accelerations.  :mod:`mjship.vessel` makes MuJoCo produce exactly
these accelerations; :func:`VesselDynamics.rhs` is the same model as a plain
ODE for ``scipy.integrate.solve_ivp``, the independent reference.

All functions accept a leading batch dimension: arrays of shape ``(..., n)``.
"""

from __future__ import annotations

import abc
import math

import numpy as np

from mjship.params import PlanarShipParams


class VesselDynamics(abc.ABC):
    """Equations of motion ``nu_dot = f(q, nu, tau, tau_env)`` of one hull type.

    Attributes
    ----------
    joints : tuple of str
        MuJoCo joint names, in ``qpos`` order (e.g. ``("x", "y", "yaw")``).
    q_names : tuple of str
        Symbols of the coordinates (e.g. ``("x", "y", "psi")``).
    nu_names : tuple of str
        Body-frame velocity names, in ``nu`` order (e.g. ``("u", "v", "r")``).
    actuators : tuple of str
        MuJoCo actuator names this model reads its inputs from.
    """

    joints: tuple[str, ...]
    q_names: tuple[str, ...]
    nu_names: tuple[str, ...]
    actuators: tuple[str, ...]

    @property
    def state_names(self) -> tuple[str, ...]:
        """Names of the measured state ``[q, nu]`` handed to controllers."""
        return self.q_names + self.nu_names

    @abc.abstractmethod
    def nu_from_qvel(self, q: np.ndarray, qvel: np.ndarray) -> np.ndarray:
        """Body-frame velocities ``nu`` from joint velocities, shape ``(..., nv)``."""

    @abc.abstractmethod
    def qvel_from_nu(self, q: np.ndarray, nu: np.ndarray) -> np.ndarray:
        """Joint velocities from body-frame velocities (kinematics ``eta_dot = J(eta) nu``)."""

    @abc.abstractmethod
    def qacc_from_nu_dot(self, q: np.ndarray, nu: np.ndarray, nu_dot: np.ndarray) -> np.ndarray:
        """Joint accelerations ``d/dt J(eta) nu`` given ``nu_dot``."""

    @abc.abstractmethod
    def tau_from_actuators(self, force: np.ndarray, q: np.ndarray, nu: np.ndarray) -> np.ndarray:
        """Body-frame generalised control load from the actuator forces ``(..., nu)``."""

    def qacc_from_state(self, q, qvel, force, tau_env=None):
        """Joint accelerations straight from joint state and actuator forces (one hull)."""
        nu = self.nu_from_qvel(q, qvel)
        tau = self.tau_from_actuators(force, q, nu)
        return self.qacc_from_nu_dot(q, nu, self.nu_dot(q, nu, tau, tau_env))

    @abc.abstractmethod
    def nu_dot(self, q: np.ndarray, nu: np.ndarray, tau: np.ndarray,
               tau_env: np.ndarray | None = None) -> np.ndarray:
        """Model acceleration ``M^-1 (tau + tau_env - C(nu) nu - D(nu) nu)``."""

    def rhs(self, t: float, z: np.ndarray, force_of_t, env_of_t=None) -> np.ndarray:
        """ODE right-hand side on ``z = [q, nu]`` for ``solve_ivp``.

        ``force_of_t(t)`` gives the actuator forces, ``env_of_t(t, q, nu)`` the
        body-frame environmental load (or ``None`` for calm water).
        """
        n = len(self.joints)
        q, nu = z[:n], z[n:]
        tau = self.tau_from_actuators(np.asarray(force_of_t(t), float), q, nu)
        tau_env = None if env_of_t is None else env_of_t(t, q, nu)
        return np.concatenate([self.qvel_from_nu(q, nu), self.nu_dot(q, nu, tau, tau_env)])


class PlanarShip(VesselDynamics):
    """Paper B eq. 1: ``q = [x, y, psi]``, ``nu = [u, v, r]``, inputs ``(Tu, Tr)``.

    ``x_dot = u cos psi - v sin psi``, ``y_dot = u sin psi + v cos psi``,
    ``psi_dot = r`` and

    ``m11 u_dot = m22 v r - d11 u + Tu``,
    ``m22 v_dot = -m11 u r - d22 v``,
    ``m33 r_dot = (m11 - m22) u v - d33 r + Tr``,

    with optional quadratic damping ``dii_q |w| w`` added to ``dii w``.
    """

    joints = ("x", "y", "yaw")
    q_names = ("x", "y", "psi")
    nu_names = ("u", "v", "r")
    actuators = ("surge", "yaw_moment")

    def __init__(self, params: PlanarShipParams):
        self.params = params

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
        return np.stack(_planar_qacc(c, s, xd, yd, r, nu_dot[..., 0], nu_dot[..., 1], nu_dot[..., 2]), axis=-1)

    def tau_from_actuators(self, force, q, nu):
        force = np.asarray(force, float)
        zero = np.zeros_like(force[..., 0])
        return np.stack([force[..., 0], zero, force[..., 1]], axis=-1)

    def nu_dot(self, q, nu, tau, tau_env=None):
        nu, tau = np.asarray(nu, float), np.asarray(tau, float)
        env = (0.0, 0.0, 0.0) if tau_env is None else np.moveaxis(np.asarray(tau_env, float), -1, 0)
        return np.stack(self._nu_dot(nu[..., 0], nu[..., 1], nu[..., 2], tau[..., 0], tau[..., 2],
                                     *env), axis=-1)

    def _nu_dot(self, u, v, r, tu, tr, fu, fv, fr):
        """Paper B eq. 1 on components (floats or arrays alike)."""
        p = self.params
        u_dot = (p.m22 * v * r - (p.d11 + p.d11q * abs(u)) * u + tu + fu) / p.m11
        v_dot = (-p.m11 * u * r - (p.d22 + p.d22q * abs(v)) * v + fv) / p.m22
        r_dot = ((p.m11 - p.m22) * u * v - (p.d33 + p.d33q * abs(r)) * r + tr + fr) / p.m33
        return u_dot, v_dot, r_dot

    def qacc_from_state(self, q, qvel, force, tau_env=None):
        """Fused ``qacc`` for one hull, on Python floats (the single-vessel hot path)."""
        c, s = math.cos(q[2]), math.sin(q[2])
        xd, yd, r = float(qvel[0]), float(qvel[1]), float(qvel[2])
        u, v = c * xd + s * yd, -s * xd + c * yd
        env = (0.0, 0.0, 0.0) if tau_env is None else tau_env
        ud, vd, rd = self._nu_dot(u, v, r, float(force[0]), float(force[1]), *env)
        return _planar_qacc(c, s, xd, yd, r, ud, vd, rd)


def _planar_qacc(c, s, xd, yd, r, ud, vd, rd):
    """``d/dt (R(psi) [u, v], r) = (R(psi) [u_dot, v_dot] + r [-y_dot, x_dot], r_dot)``."""
    return c * ud - s * vd - r * yd, s * ud + c * vd + r * xd, rd
