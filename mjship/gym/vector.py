"""A Gymnasium ``VectorEnv`` of a suite tracking task on a fleet of hulls stepped on the engine.

``gymnasium.make_vec("mjship/CyberShip-TrackCircle-v0", num_envs=1024,
vectorization_mode="vector_entry_point")`` (or ``mjship/Otter-TrackEight-v0``; after
``import mjship.gym``) or :class:`TrackVectorEnv` directly.  Every sub-environment is the single
environment :class:`mjship.gym.SuiteEnv` of the same task, on the same model and step (see
:mod:`mjship.gym.fleet`), with the same task keyword arguments (``load=`` a current, wind or waves too):

* ``reset(seed=s)`` seeds sub-environment ``i`` with ``s + i`` (a list: one seed each), the
  single environment's ``reset(seed=s + i)``; ``reset()`` continues each one's random stream;
* autoreset ``NEXT_STEP`` (Gymnasium's default): the step after a sub-environment ended
  returns its first observation of a new episode, reward 0, neither terminated nor truncated;
* ``terminated`` on a physics failure of that hull only, or a non-finite action in its row
  (reward 0, its last finite observation, as :class:`mjship.gym.SuiteEnv` does; never clipped),
  ``truncated`` at the time limit;
* any non-negative integer is a seed, as in Gymnasium (``2**32`` or more: :func:`mjship.gym.env.task_random`);
* observations and actions are ``float32`` (:data:`mjship.gym.env.SPACE_DTYPE`), the single environment's
  spaces batched; the physics and the rewards stay ``float64`` (``fleet.obs`` is the ``float64`` observation
  the returned one is cast from);
* ``info`` after a step: ``"time"`` [s] and every reward term flat as ``"reward_<term>"`` (the single
  environment's ``info`` keys), ``(num_envs,)`` arrays with Gymnasium's ``"_<key>"`` masks, False for a
  sub-environment that failed or restarted at this step (its values mean nothing there).
"""

from __future__ import annotations

import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from mjship.gym.env import SPACE_DTYPE, action_box, observation_box
from mjship.gym.fleet import TrackFleet


def _single_spaces(fleet: TrackFleet):
    """The single environment's observation and action spaces (those of :class:`mjship.gym.SuiteEnv`)."""
    single = fleet.single
    return observation_box(single.observation_spec()), action_box(single.action_spec())


def check_modes(render_mode, autoreset_mode) -> None:
    """Refuse (``ValueError``, one line) a render mode, and an autoreset mode other than ``NEXT_STEP``: what the
    fleets' vector environments (this module's and :mod:`mjship.gym.mjx_vector`'s) do not do."""
    if render_mode is not None:
        raise ValueError("the vector environment does not render; render a SuiteEnv of the same task")
    if autoreset_mode is not None:
        mode = autoreset_mode.value if isinstance(autoreset_mode, AutoresetMode) else str(autoreset_mode)
        if mode != AutoresetMode.NEXT_STEP.value:
            raise ValueError(
                f"autoreset_mode {mode!r} is not implemented: the fleet resets an ended sub-environment at its "
                f"next step ({AutoresetMode.NEXT_STEP.value!r}, Gymnasium's default)"
            )


class TrackVectorEnv(VectorEnv):
    """``num_envs`` episodes of a suite tracking task stepped together.

    Parameters
    ----------
    num_envs : fleet size.
    domain : ``"cybership"``, ``"otter"`` or a vessel as data (``"supply"``; default: the first offering the
        task or reference, the CyberShip); task : its tracking task, or reference : ``"circle"`` (the default
        task), ``"eight"`` or ``"sine"`` (the CyberShip's; the Otter's ``"eight"``; a vessel as data's
        ``"circle"`` and ``"eight"``).
    **fleet_kwargs : ``threads``, ``shard``, ``fast_timer`` (no result depends on them) and the task's keyword arguments:
        ``time_limit`` [s], ``control_timestep`` [s], ``physics_timestep`` [s], ``params``,
        ``position_noise`` [m], ``heading_noise`` [rad], ``load``, ``observe_reward_terms``
        (:class:`~mjship.gym.fleet.TrackFleet`).
    """

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": []}

    def __init__(
        self,
        num_envs: int,
        *,
        domain: str | None = None,
        task: str | None = None,
        reference: str | None = None,
        render_mode: str | None = None,
        autoreset_mode: AutoresetMode | str | None = None,
        **fleet_kwargs,
    ):
        check_modes(render_mode, autoreset_mode)
        self.fleet = TrackFleet(num_envs, domain=domain, task=task, reference=reference, **fleet_kwargs)
        self.num_envs = self.fleet.n
        self.single_observation_space, self.single_action_space = _single_spaces(self.fleet)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.render_mode = None
        self._restart = None

    def reset(self, *, seed=None, options=None):
        if seed is not None:
            seeds = (
                [int(seed) + i for i in range(self.num_envs)]
                if isinstance(seed, (int, np.integer))
                else [int(s) for s in seed]
            )
            super().reset(seed=seeds[0])
            self.fleet.seed(seeds)
        self.fleet.reset()
        self._restart = np.zeros(self.num_envs, bool)
        return self.fleet.obs.astype(SPACE_DTYPE), {}

    def step(self, actions):
        if self._restart is None:
            raise RuntimeError("call reset() before step()")
        fleet, restart = self.fleet, self._restart
        reward, failed, timed_out = fleet.step(actions)
        if restart.any():
            fleet.reset(restart)
            reward[restart] = 0.0
        terminated = failed & ~restart
        truncated = timed_out & ~restart & ~terminated
        self._restart = terminated | truncated
        valid = ~(failed | restart)
        info = {"time": fleet.time(), "_time": valid.copy()}
        for name, value in fleet.last_terms.items():
            if name != "reward":
                info[f"reward_{name}"], info[f"_reward_{name}"] = np.array(value, float), valid.copy()
        return fleet.obs.astype(SPACE_DTYPE), reward, terminated, truncated, info

    def close_extras(self, **kwargs):
        fleet = getattr(self, "fleet", None)  # absent when the constructor refused its arguments
        if fleet is not None:
            fleet.close()
