"""Gymnasium environments of the mjship suite, registered on import.

::

    import gymnasium as gym
    import mjship.gym  # registers mjship/CyberShip-TrackEight-v0, ...

    env = gym.make("mjship/CyberShip-TrackCircle-v0", render_mode="rgb_array")
    obs, info = env.reset(seed=0)
    vec = gym.make_vec("mjship/CyberShip-TrackCircle-v0", num_envs=1024, vectorization_mode="vector_entry_point")

``gym.make("mjship.gym:mjship/CyberShip-TrackCircle-v0")`` imports this module itself
(Gymnasium 1.x has no plugin entry points).  One id per task of :data:`mjship.suite.ALL_TASKS`
(:data:`ENV_IDS`); the tracking tasks of :data:`VECTOR_TASKS` (the CyberShip's, the Otter's and every
vessel as data's ``track_circle`` / ``track_eight``) also
have a vector entry point, the fleet of :mod:`mjship.gym.vector`.  Version ``v0`` is the suite domains' ``VERSION = 1``.
"""

from __future__ import annotations

import inspect
import warnings

try:
    import gymnasium as gym
except ImportError:
    raise ImportError("mjship.gym needs Gymnasium: pip install 'mjship[gym]'") from None

from mjship import suite, vessels
from mjship.gym.env import SuiteEnv
from mjship.gym.fleet import BatchEnvironment, TrackFleet, vector_tasks
from mjship.gym.vector import TrackVectorEnv

#: Domain name -> the id's vessel part (each suite domain's ``GYM_NAME``, through the vessel registry).
VESSELS = {domain: vessels.get(domain).suite_module().GYM_NAME for domain in suite.TASKS_BY_DOMAIN}
#: Tracking tasks the fleet (vector entry point) implements: ``(domain, task)`` -> reference
#: (each suite domain's ``GYM_VECTOR_TASKS``).
VECTOR_TASKS = vector_tasks()


def env_id(domain: str, task: str) -> str:
    """``("cybership", "track_eight")`` -> ``"mjship/CyberShip-TrackEight-v0"``."""
    return f"mjship/{VESSELS[domain]}-{''.join(w.capitalize() for w in task.split('_'))}-v0"


def _factory_defaults(domain: str, task: str) -> tuple[float, float]:
    """The task factory's default ``(time_limit, control_timestep)`` [s], read from its signature (no env built)."""
    params = inspect.signature(vessels.get(domain).suite_module().SUITE[task]).parameters
    return float(params["time_limit"].default), float(params["control_timestep"].default)


def default_episode_steps(domain: str, task: str) -> int:
    """Agent steps in a default episode of the task: ``time_limit / control_timestep`` (the spec's
    ``max_episode_steps``)."""
    time_limit, period = _factory_defaults(domain, task)
    return round(time_limit / period)


def _requested_steps(domain: str, task: str, kwargs: dict) -> int:
    time_limit, period = _factory_defaults(domain, task)
    return round(float(kwargs.get("time_limit", time_limit)) / float(kwargs.get("control_timestep", period)))


def make_env(domain: str, task: str, **kwargs) -> SuiteEnv:
    """:class:`SuiteEnv` of a suite task (``gym.make`` calls this, with the spec's ``domain`` and ``task``).

    ``gym.make`` wraps it in ``TimeLimit(max_episode_steps)``, the spec's default episode
    (:func:`default_episode_steps`); a ``time_limit`` or ``control_timestep`` that makes the episode longer needs
    ``max_episode_steps`` to match, or the wrapper truncates it first: a warning says so.
    """
    steps, default = _requested_steps(domain, task, kwargs), default_episode_steps(domain, task)
    if steps > default:
        warnings.warn(
            f"{env_id(domain, task)}: time_limit/control_timestep give {steps} steps an episode, the spec's "
            f"max_episode_steps is {default}: unless gym.make was given max_episode_steps={steps} (or None), "
            "its TimeLimit wrapper truncates the episode first",
            stacklevel=2,
        )
    return SuiteEnv(domain, task, **kwargs)


def make_vector_env(
    num_envs: int, *, domain: str, task: str, max_episode_steps: int | None = None, engine: str = "mujoco", **kwargs
):
    """:class:`TrackVectorEnv` of a tracking task (``gym.make_vec(..., vectorization_mode="vector_entry_point")``).

    ``max_episode_steps`` (``make_vec`` passes the spec's) sets the episode length in agent steps where no
    ``time_limit`` [s] is given; a ``time_limit`` overrides the spec's default, and a ``max_episode_steps``
    of its own that disagrees with it is refused.  ``engine="mjx"``: the same task with every step on the JAX
    device (:class:`mjship.gym.mjx_vector.MjxTrackVectorEnv`, device arrays; ``pip install 'mjship[mjx]'``).
    """
    if engine not in ("mujoco", "mjx"):
        raise ValueError(f"engine must be 'mujoco' or 'mjx', got {engine!r}")
    if max_episode_steps is not None:
        if not (isinstance(max_episode_steps, int) and max_episode_steps > 0):
            raise ValueError(f"max_episode_steps must be a positive integer, got {max_episode_steps!r}")
        steps = _requested_steps(domain, task, kwargs)
        if "time_limit" not in kwargs:
            period = float(kwargs.get("control_timestep", _factory_defaults(domain, task)[1]))
            kwargs["time_limit"] = max_episode_steps * period
        elif steps != max_episode_steps and max_episode_steps != default_episode_steps(domain, task):
            raise ValueError(
                f"max_episode_steps={max_episode_steps} disagrees with time_limit={kwargs['time_limit']!r} s "
                f"({steps} steps): give one of them"
            )
    if engine == "mjx":
        from mjship.mjx import missing

        if missing():
            raise ImportError(missing())
        from mjship.gym.mjx_vector import MjxTrackVectorEnv

        return MjxTrackVectorEnv(num_envs, domain=domain, task=task, **kwargs)
    return TrackVectorEnv(num_envs, domain=domain, task=task, **kwargs)


def register_all() -> tuple[str, ...]:
    """Register every suite task with Gymnasium (idempotent); return the ids."""
    ids = []
    for domain, task in suite.ALL_TASKS:
        name = env_id(domain, task)
        ids.append(name)
        if name in gym.registry:
            continue
        gym.register(
            name,
            entry_point="mjship.gym:make_env",
            vector_entry_point="mjship.gym:make_vector_env" if (domain, task) in VECTOR_TASKS else None,
            max_episode_steps=default_episode_steps(domain, task),
            kwargs={"domain": domain, "task": task},
            disable_env_checker=False,
            order_enforce=True,
        )
    return tuple(ids)


#: Every registered id, in :data:`mjship.suite.ALL_TASKS` order.
ENV_IDS = register_all()

__all__ = [
    "ENV_IDS",
    "BatchEnvironment",
    "SuiteEnv",
    "TrackFleet",
    "TrackVectorEnv",
    "env_id",
    "default_episode_steps",
    "register_all",
]
