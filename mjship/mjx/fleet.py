"""N hulls on MJX (planar or on a free joint), stepped with MuJoCo's RK4 scheme, the hull evaluated at every stage.

Why not ``mjx.step`` with RK4: MJX's ``rungekutta4`` re-runs the forward dynamics at each stage but
holds ``qfrc_applied`` (and so any hull force written into it once per step) constant over the four
stages, while the C plugin evaluates the hull at every stage (``mjship/native/hull.c``).  So this
module runs MuJoCo's RK4 itself (``mj_RungeKutta``: Butcher table ``c = (1/2, 1/2, 1)``, diagonal
``a = (1/2, 1/2, 1)``, ``b = (1/6, 1/3, 1/3, 1/6)``; qpos advanced by ``h`` times the weighted
velocity as ``mj_integratePos`` does: added for slide and hinge joints, the free joint's quaternion
turned by ``mju_quatIntegrate``), and at every stage:

* MJX computes what MuJoCo applies to the hull: kinematics, the actuators' transmission (a site's
  axis turns with the hull) and force (ctrl clamped to ``ctrlrange``, gain, bias), ``qfrc_actuator``;
* :func:`mjship.mjx.hull.qacc` gives the joints' acceleration from those loads and the state: the
  acceleration the C plugin makes MuJoCo's forward dynamics return (it sets the passive force to
  ``M qacc* + c - known``), so no mass matrix or bias force is formed here.

Tested on the JAX CPU device (``tests/mjx/``): planar hulls (CyberShip, Otter, supply vessel) and a
free-joint hull (the 6-DOF Otter) equal ``mujoco.mj_step`` with the C plugin to round-off over 120 s.
A free joint's stage positions follow MuJoCo 4.2's RK4, which turns each stage's body-frame angular
velocity by the stage's rotation before adding it (:meth:`MjxFleet.stage_velocity`).

Commands are held over ``steps`` physics steps (a control period).  The model is the hull's own:
its joints are the hull's (slide x, slide y, hinge z; or one free joint), as in every shipped vessel
on ``mjship.hull``.
"""

from __future__ import annotations

from functools import partial

import jax
import jax.numpy as jnp
import mujoco
import numpy as np
from mujoco import mjx
from mujoco.mjx._src import support as mjx_support

from mjship.core.hull import PLANAR_DOFS, HullModel
from mjship.mjx import hull as jhull


class MjxFleet:
    """Hulls on one MJX model (planar: qpos/qvel 3; free joint: qpos 7, qvel 6).

    ``plugin_model``: the compiled model carrying ``mjship.hull`` (what the C path steps; its hull
    body's inertial and plugin config are read by :meth:`HullModel.from_model`); ``plain_model``: the
    same MJCF without mjship's plugins (``mjship.native.mjcf.load_model(scene, plugin=False)``), put on
    the device by ``mjx.put_model``.  ``hulls``: one :class:`HullModel` per hull (the fleet's size),
    default one hull of ``plugin_model``'s own numbers shared by all (``n`` of them).
    """

    def __init__(self, plugin_model: mujoco.MjModel, plain_model: mujoco.MjModel, *, n: int = 1, hulls=None):
        if jnp.asarray(0.0).dtype != jnp.float64:
            raise ValueError("mjship.mjx needs float64: call mjship.mjx.hull.enable_x64() first")
        body = int(np.flatnonzero(plugin_model.body_plugin >= 0)[0]) if (plugin_model.body_plugin >= 0).any() else -1
        if body < 0:
            raise ValueError("the model carries no mjship.hull plugin")
        own = HullModel.from_model(plugin_model, body)
        self.dofs = own.dofs
        self.nq, self.nv = (3, 3) if own.dofs == PLANAR_DOFS else (7, 6)
        if plugin_model.nq != self.nq or plugin_model.nv != self.nv:
            raise ValueError("MjxFleet takes a model whose joints are one hull's only")
        for what in ("nq", "nv", "nu"):
            if getattr(plain_model, what) != getattr(plugin_model, what):
                raise ValueError(f"plain_model's {what} differs from plugin_model's")
        self.timestep = float(plugin_model.opt.timestep)
        plain_model.opt.timestep = self.timestep
        self.shared = hulls is None
        self.n = int(n) if hulls is None else len(hulls)
        self.params = jhull.params(own) if hulls is None else jhull.stack([jhull.params(h) for h in hulls])
        self.mx = mjx.put_model(plain_model)
        self._d0 = mjx.make_data(self.mx)
        self.nu = int(plugin_model.nu)

    def qacc(self, p, qpos, qvel, ctrl, current, xfrc=None):
        """One hull's joint acceleration at a stage (MJX loads, JAX hull); ``xfrc``: the model's
        ``xfrc_applied`` (nbody, 6), world wrenches at the bodies' centres of mass, held over the step as
        MuJoCo holds them (``J' xfrc`` at the stage's pose)."""
        m = self.mx
        d = self._d0.replace(qpos=qpos, qvel=qvel, ctrl=ctrl)
        d = mjx.kinematics(m, d)
        d = mjx.com_pos(m, d)
        d = mjx.transmission(m, d)
        d = d.tree_replace({"_impl.actuator_velocity": d._impl.actuator_moment @ qvel})  # as mjx.fwd_velocity
        d = mjx.fwd_actuation(m, d)
        qfrc = d.qfrc_actuator + d.qfrc_applied
        if xfrc is not None:
            qfrc = qfrc + mjx_support.xfrc_accumulate(m, d.replace(xfrc_applied=xfrc))
        return jhull.qacc(p, self.dofs, qpos, qvel, qfrc, current)

    def rk4(self, p, qpos, qvel, ctrl, current, xfrc=None):
        """One physics step of one hull, MuJoCo's RK4 (``mj_RungeKutta``, 4 stages); ``xfrc`` as :meth:`qacc`."""
        h, step, turn = self.timestep, self.integrate_pos, self.stage_velocity
        v1, a1 = qvel, self.qacc(p, qpos, qvel, ctrl, current, xfrc)
        u1 = v1
        v2 = qvel + h * 0.5 * a1
        q2 = step(qpos, 0.5 * u1, h)
        u2 = turn(v2, h * 0.5 * u1)
        a2 = self.qacc(p, q2, v2, ctrl, current, xfrc)
        v3 = qvel + h * 0.5 * a2
        q3 = step(qpos, 0.5 * u2, h)
        u3 = turn(v3, h * 0.5 * u2)
        a3 = self.qacc(p, q3, v3, ctrl, current, xfrc)
        v4 = qvel + h * a3
        q4 = step(qpos, u3, h)
        u4 = turn(v4, h * u3)
        a4 = self.qacc(p, q4, v4, ctrl, current, xfrc)
        du = u1 / 6 + u2 / 3 + u3 / 3 + u4 / 6
        da = a1 / 6 + a2 / 3 + a3 / 3 + a4 / 6
        return step(qpos, du, h), qvel + h * da

    def stage_velocity(self, qvel, turned):
        """The velocity a stage contributes to the position update.  Slide and hinge joints: ``qvel``.  A
        free joint's body-frame angular velocity ``w`` at a stage turned by the rotation vector ``Om``
        from the step's start enters as ``w + Om x w / 2 + Om x (Om x w) / 12`` (what MuJoCo 4.2's RK4 does, found
        by recording its stage states through ``mjcb_control``: equal to 1e-17; an earlier
        ``mj_RungeKutta`` source adds ``w`` as it is, which differs by ~1e-7 a 0.02 s Otter step)."""
        if self.dofs == PLANAR_DOFS:
            return qvel
        w, om = qvel[3:], turned[3:]
        return jnp.concatenate([qvel[:3], w + 0.5 * jnp.cross(om, w) + jnp.cross(om, jnp.cross(om, w)) / 12])

    def integrate_pos(self, qpos, qvel, h):
        """``mj_integratePos`` of the hull's joints: slide and hinge ``qpos + h qvel``; a free joint's
        position likewise and its quaternion by ``mju_quatIntegrate`` (normalised, then turned by the
        body-frame rotation vector ``h w``)."""
        if self.dofs == PLANAR_DOFS:
            return qpos + h * qvel
        pos = qpos[:3] + h * qvel[:3]
        norm = jnp.sqrt(qvel[3:] @ qvel[3:])
        small = norm < mujoco.mjMINVAL
        axis = jnp.where(small, jnp.array([1.0, 0.0, 0.0]), qvel[3:] / jnp.where(small, 1.0, norm))
        angle = h * jnp.where(small, 0.0, norm)
        turn = jnp.concatenate([jnp.cos(angle / 2)[None], axis * jnp.sin(angle / 2)])
        quat = qpos[3:] / jnp.sqrt(qpos[3:] @ qpos[3:])
        return jnp.concatenate([pos, jhull.quat_mul(quat, turn)])

    @partial(jax.jit, static_argnums=(0, 5))
    def run(self, qpos, qvel, ctrl, current, steps: int, xfrc=None):
        """Every hull through ``ctrl.shape[1]`` control periods of ``steps`` physics steps each.

        ``qpos`` (n, nq), ``qvel`` (n, nv); ``ctrl`` (n, periods, nu), held over each period; ``current``
        (n, 2) world [Vx, Vy] [m/s], held; ``xfrc`` (n, periods, nbody, 6) or None: the model's
        ``xfrc_applied`` [N, N m], held over each period as ``ctrl`` is (:meth:`qacc`).  Returns ``(qpos, qvel)``
        at every period's end, (n, periods, nq) and (n, periods, nv).
        """

        def one(p, q, v, u, c, x):
            def period(state, held):
                command, wrench = held

                def step(_, s):
                    return self.rk4(p, s[0], s[1], command, c, wrench)

                state = jax.lax.fori_loop(0, steps, step, state)
                return state, state

            _, (qs, vs) = jax.lax.scan(period, (q, v), (u, x))
            return qs, vs

        axes = (None if self.shared else 0, 0, 0, 0, 0, None if xfrc is None else 0)
        return jax.vmap(one, in_axes=axes)(self.params, qpos, qvel, ctrl, current, xfrc)


def vessel_steps(n: int, periods: int, steps: int) -> int:
    """Hull-steps of one :meth:`MjxFleet.run` (what vessel-steps/s counts)."""
    return int(n) * int(periods) * int(steps)


def as_device(*arrays):
    """Numpy arrays as float64 JAX arrays on the default device."""
    return tuple(jnp.asarray(np.asarray(a, float)) for a in arrays)
