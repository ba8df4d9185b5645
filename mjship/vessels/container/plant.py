"""The rudder ships in MuJoCo: hull, steering machine and shaft, all applied exactly.

The hull joints follow the ship model as in :mod:`mjship.core.vessel`, with one
refinement: the joint accelerations are chosen so that MuJoCo's semi-implicit
Euler step is exactly the body-frame step ``nu_{k+1} = nu_k + h nu_dot_k``
(:meth:`~mjship.vessels.container.dynamics.RudderShip.step_qacc`), so the kinematics
``qvel = J(q) nu`` hold at every step instead of drifting at O(h).  The
rudder and propeller are hinge joints on child bodies whose motion is the
machinery model's:

* **rudder** — its hinge angle is the rudder angle ``delta`` [rad].  The
  ``rudder`` actuator takes the command ``delta_c`` (clamped to the steering
  machine's angle limit by its ``ctrlrange``); each physics step the joint is
  given the acceleration that makes MuJoCo's semi-implicit Euler step
  ``delta_{k+1} = delta_k + h * delta_dot(delta_k, delta_c)`` (forward Euler of
  the servo ODE).  An ideal servo puts the rudder at the command.
* **propeller** — its hinge rate is the shaft speed, ``n = qvel * 60 / (2 pi)``
  [rpm]; the ``shaft`` actuator takes ``n_c`` [rpm] (clamped to ``n_max``) and
  the joint is given ``n_dot`` of the shaft model.  The linear plant has no
  shaft: its propeller turns at a fixed speed, for show.

All joint accelerations are set together before one ``mj_inverse``, so the
generalised forces ``qfrc = qfrc_inverse - qfrc_actuator`` reproduce every one
of them (the MuJoCo masses of rudder and propeller are compensated like the
hull's).  The hull's part is written as the world-frame wrench at the hull's
centre of mass in ``xfrc_applied`` (:meth:`~mjship.core.vessel.Vessel.wrench_from_qfrc`,
``J' w = qfrc`` on the hull dofs); the rudder and propeller hinges, children of
the hull that such a wrench does not reach, keep theirs in ``qfrc_applied``.  The machinery states are appended to the measured state:
``[x, y, psi, phi, u, v, p, r, delta(, n)]``.
"""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np

from mjship.core.simulate import Plant, model_path
from mjship.core.vessel import SimulationError, Vessel
from mjship.vessels.container.dynamics import RudderShip

_RPM = 60.0 / (2.0 * math.pi)  # rpm per rad/s
#: Propeller speed of the linear plant's MuJoCo hull [rpm], for show only (no shaft model).
LINEAR_PROPELLER_RPM = 80.0


def _joint(model: mujoco.MjModel, name: str) -> tuple[int, int]:
    jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)
    if jid < 0:
        raise ValueError(f"model has no joint {name!r} (a rudder ship needs 'rudder' and 'propeller')")
    return int(model.jnt_qposadr[jid]), int(model.jnt_dofadr[jid])


def _set_ctrlrange(model: mujoco.MjModel, name: str, limit: float) -> None:
    aid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, name)
    if aid < 0:
        raise ValueError(f"model has no actuator {name!r}")
    if math.isfinite(limit):
        model.actuator_ctrllimited[aid] = 1
        model.actuator_ctrlrange[aid] = (-limit, limit)
    else:
        model.actuator_ctrllimited[aid] = 0


def check_timestep(dynamics: RudderShip, timestep: float) -> None:
    """``ValueError`` where ``timestep`` exceeds the steering machine's time constant."""
    steering = dynamics.steering
    if not steering.ideal and timestep > steering.time_constant:
        raise ValueError(
            f"timestep {timestep:g} s exceeds the steering machine's time "
            f"constant {steering.time_constant:g} s (forward Euler would be inaccurate)"
        )


class RudderVessel(Vessel):
    """A 4-DOF rudder ship in an MjModel, with its rudder and propeller joints.

    Parameters
    ----------
    model, data : MuJoCo model and data holding the hull.
    dynamics : a :class:`~mjship.vessels.container.dynamics.RudderShip`.
    prefix : name prefix of the hull's joints and actuators.
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, dynamics: RudderShip, *, prefix: str = ""):
        _set_ctrlrange(model, prefix + "rudder", dynamics.steering.delta_max)
        shaft = getattr(dynamics, "shaft", None)
        if shaft is not None:
            _set_ctrlrange(model, prefix + "shaft", shaft.n_max)
        super().__init__(model, data, dynamics, prefix=prefix)
        self.rudder_q, self.rudder_dof = _joint(model, prefix + "rudder")
        self.propeller_q, self.propeller_dof = _joint(model, prefix + "propeller")
        check_timestep(dynamics, model.opt.timestep)
        self._shaft = shaft

    # -- state ---------------------------------------------------------------
    @property
    def machinery(self) -> list[float]:
        """``[delta]`` [rad] or ``[delta, n]`` [rad, rpm]."""
        delta = float(self.data.qpos[self.rudder_q])
        if self._shaft is None:
            return [delta]
        return [delta, float(self.data.qvel[self.propeller_dof]) * _RPM]

    def set_state(self, q, nu) -> None:
        """Place the hull at ``q`` with velocity ``nu``; ``nu`` may carry the machinery state after it.

        ``nu`` of length 4 keeps the rudder amidships and (nonlinear ship) needs
        the shaft speed: pass ``[u, v, p, r, delta, n]``.
        """
        nu = np.asarray(nu, float)
        names = self.dynamics.machinery_names
        if len(nu) not in (4, 4 + len(names)):
            raise ValueError(f"initial velocity needs [u, v, p, r] or [u, v, p, r, {', '.join(names)}], got {nu}")
        machinery = nu[4:] if len(nu) > 4 else np.zeros(len(names))
        d = self.data
        d.qpos[self.rudder_q] = machinery[0]
        d.qvel[self.rudder_dof] = 0.0
        rpm = machinery[1] if self._shaft is not None else LINEAR_PROPELLER_RPM
        d.qvel[self.propeller_dof] = rpm / _RPM
        super().set_state(q, nu[:4])

    # -- loads ---------------------------------------------------------------
    def apply_loads(self, tau_env=None, current=None) -> None:
        m, d, ix = self.model, self.data, self.index
        dyn: RudderShip = self.dynamics
        if current is not None and not dyn.supports_current:
            raise ValueError(f"{type(dyn).__name__} does not model ocean currents (supports_current is False)")
        h = m.opt.timestep
        command = self.actuator_force()
        machinery = self.machinery
        if dyn.steering.ideal:
            d.qpos[self.rudder_q] = machinery[0] = dyn.steering.saturate(command[0])
            rudder_acc = -d.qvel[self.rudder_dof] / h
        else:
            rudder_acc = (dyn.steering.rate(machinery[0], command[0]) - d.qvel[self.rudder_dof]) / h
        prop_acc = 0.0 if self._shaft is None else self._shaft.rate(machinery[1], command[1]) / _RPM
        qacc = dyn.step_qacc(d.qpos[ix.qpos_slice], d.qvel[ix.dof_slice], machinery, tau_env, h, current)
        if not math.isfinite(sum(qacc) + rudder_acc + prop_acc):
            raise SimulationError(f"non-finite model acceleration at t = {d.time:.6g} s")
        d.qacc[ix.dof_slice] = qacc
        d.qacc[self.rudder_dof] = rudder_acc
        d.qacc[self.propeller_dof] = prop_acc
        mujoco.mj_inverse(m, d)  # qfrc_inverse does not depend on xfrc_applied
        mujoco.mj_fwdActuation(m, d)
        hull, rudder, prop = ix.dof_slice, self.rudder_dof, self.propeller_dof
        # The hull's load as the world wrench at its centre of mass (the design's channel); the
        # machinery joints, children of the hull, get none of it and keep their own joint forces.
        d.xfrc_applied[self.body] = self.wrench_from_qfrc(d.qfrc_inverse[hull] - d.qfrc_actuator[hull])
        d.qfrc_applied[rudder] = d.qfrc_inverse[rudder] - d.qfrc_actuator[rudder]
        d.qfrc_applied[prop] = d.qfrc_inverse[prop] - d.qfrc_actuator[prop]


class RudderPlant(Plant):
    """A MuJoCo scene with one rudder ship; the measured state ends with the machinery state.

    Parameters
    ----------
    scene : MJCF file of the scene (default: the container ship's).
    dynamics : a :class:`~mjship.vessels.container.dynamics.ContainerShip` or :class:`~mjship.vessels.container.dynamics.LinearShip`.
    timestep : physics timestep [s].
    shaft_rpm : shaft speed [rpm] used where an initial state leaves ``n`` as NaN.
    """

    def __init__(
        self, dynamics: RudderShip, *, timestep: float, scene: str | Path | None = None, shaft_rpm: float | None = None
    ):
        check_timestep(dynamics, timestep)  # now, not when the Python path's model is first compiled
        super().__init__(scene or model_path("container/scene.xml"), dynamics, timestep=timestep)
        self.shaft_rpm = shaft_rpm

    def _python_vessel(self, model: mujoco.MjModel, data: mujoco.MjData) -> RudderVessel:
        return RudderVessel(model, data, self.dynamics)

    def initial_velocity(self, nu) -> np.ndarray:
        """``[u, v, p, r, delta(, n)]`` with NaN entries resolved.

        A missing or NaN ``delta`` is 0; a NaN ``n`` is :attr:`shaft_rpm`; a NaN
        ``u`` is the steady ahead speed at ``n`` (nonlinear ship) or the linear
        model's speed.
        """
        dyn = self.dynamics
        nu = np.asarray(nu, float).copy()
        full = np.full(4 + len(dyn.machinery_names), np.nan)
        full[: len(nu)] = nu
        if np.isnan(full[4]):
            full[4] = 0.0
        shaft = getattr(dyn, "shaft", None)
        if shaft is not None:
            if np.isnan(full[5]):
                if self.shaft_rpm is None:
                    raise ValueError("initial shaft speed n is missing and the plant has no shaft_rpm")
                full[5] = self.shaft_rpm
            if np.isnan(full[0]):
                full[0] = dyn.steady_speed(full[5])
        elif np.isnan(full[0]):
            full[0] = dyn.speed
        if np.isnan(full).any():
            raise ValueError(f"initial velocity has undetermined entries: {full}")
        return full

    def reset(self, q, nu) -> None:
        """Start at ``q`` with ``nu = [u, v, p, r(, delta(, n))]`` (:meth:`initial_velocity`)."""
        mujoco.mj_resetData(self.model, self.data)
        self.vessel.set_state(q, self.initial_velocity(nu))

    def measured_state(self) -> np.ndarray:
        """``[x, y, psi, phi, u, v, p, r, delta(, n)]``, in ``dynamics.state_names`` order."""
        v = self.vessel
        return np.concatenate([v.q, v.nu, v.machinery])
