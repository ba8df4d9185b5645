"""Suite episodes as mjship logs: plots, summaries and videos of what an agent did.

``plant, log = rollout(env, policy)`` runs one episode and returns an
:class:`mjship.core.simulate.Log` sampled at the control period (state, goal position, commands)
with a plant-like view of the environment's physics: the pair that mjship's plots and the
renderer of ``mjship.render`` take (``ShipRenderer(plant, log).render(t)`` gives the frame at
time ``t``; for ``track_route``, pass the route's waypoints as its ``path``).
"""

from __future__ import annotations

import dataclasses
import time
from typing import Any, Callable

import mujoco
import numpy as np
from dm_control.rl import control

from mjship.core.simulate import Log
from mjship.core.vessel import Vessel


@dataclasses.dataclass(frozen=True)
class EpisodePlant:
    """What a :class:`mjship.core.simulate.Plant` offers, for a suite environment's physics.

    Attributes
    ----------
    model, data : the raw ``mujoco.MjModel`` / ``MjData`` of the environment.
    dynamics : the hull's equations of motion.
    vessel : the hull's coupling (``vessel.index`` addresses its joints and actuators).
    """

    model: mujoco.MjModel
    data: mujoco.MjData
    dynamics: Any
    vessel: Vessel


def rollout(env: control.Environment, policy: Callable, *, max_steps: int | None = None) -> tuple[EpisodePlant, Log]:
    """Run one episode of ``env`` under ``policy(time_step) -> action`` and log it.

    Returns ``(plant, log)``: ``log`` has one row per control step plus the initial one,
    ``log.reference`` is the task's goal position (the ``target`` marker; NaN for tasks whose
    goal is a heading only, ``task.position_goal = False``), ``log.command``
    the actuator commands and ``log.applied`` the forces after the actuator limits, both
    in physical units.  ``max_steps`` ends the episode early.
    """
    physics = env.physics
    vessel = physics.vessel
    position_goal = getattr(env.task, "position_goal", True)
    ctrl = vessel.index.ctrl_slice
    t, states, targets, commands, applied = [], [], [], [], []

    def record():
        t.append(physics.time())
        states.append(physics.state_vector())
        targets.append(physics.target_position() if position_goal else np.full(2, np.nan))
        commands.append(physics.data.ctrl[ctrl].copy())
        applied.append(physics.actuator_force())

    started = time.perf_counter()
    ts = env.reset()
    record()
    steps = 0
    while not ts.last() and (max_steps is None or steps < max_steps):
        ts = env.step(policy(ts))
        steps += 1
        record()
    commands[0] = commands[1] if len(commands) > 1 else commands[0]  # the command held over step 0
    applied[0] = applied[1] if len(applied) > 1 else applied[0]
    log = Log(
        np.array(t),
        np.array(states),
        np.array(targets),
        np.array(commands),
        np.array(applied),
        tuple(vessel.dynamics.state_names),
        tuple(vessel.dynamics.actuators),
        wall_time=time.perf_counter() - started,
        actuator_info=vessel.dynamics.actuator_info,
    )
    return EpisodePlant(physics.model.ptr, physics.data.ptr, vessel.dynamics, vessel), log
