"""Gymnasium environments of the mjship suite, registered on import.

```python
import gymnasium as gym
import mjship.gym  # registers mjship/CyberShip-TrackEight-v0, ...

env = gym.make("mjship/CyberShip-TrackCircle-v0", render_mode="rgb_array")
obs, info = env.reset(seed=0)
vec = gym.make_vec("mjship/CyberShip-TrackCircle-v0", num_envs=1024, vectorization_mode="vector_entry_point")
```

``gym.make("mjship.gym:mjship/CyberShip-TrackCircle-v0")`` imports this module itself
(Gymnasium 1.x has no plugin entry points).  One id per task of :data:`mjship.suite.ALL_TASKS`
(:data:`ENV_IDS`); the tracking tasks of :data:`VECTOR_TASKS` (the CyberShip's and the Otter's) also
have a vector entry point, the fleet of :mod:`mjship.gym.vector`.  Version ``v0`` is the suite domains' ``VERSION = 1``.
"""

from __future__ import annotations

import functools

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


def make_env(domain: str, task: str, **kwargs) -> SuiteEnv:
    """:class:`SuiteEnv` of a suite task (``gym.make`` calls this)."""
    return SuiteEnv(domain, task, **kwargs)


def make_vector_env(num_envs: int, *, domain: str, task: str, **kwargs) -> TrackVectorEnv:
    """:class:`TrackVectorEnv` (``gym.make_vec(..., vectorization_mode="vector_entry_point")``)."""
    return TrackVectorEnv(num_envs, domain=domain, task=task, **kwargs)


def register_all() -> tuple[str, ...]:
    """Register every suite task with Gymnasium (idempotent); return the ids."""
    ids = []
    for domain, task in suite.ALL_TASKS:
        name = env_id(domain, task)
        ids.append(name)
        if name in gym.registry:
            continue
        vector = None
        if (domain, task) in VECTOR_TASKS:
            vector = functools.partial(make_vector_env, domain=domain, task=task)
        gym.register(
            name,
            entry_point=functools.partial(make_env, domain, task),
            vector_entry_point=vector,
            disable_env_checker=False,
            order_enforce=True,
        )
    return tuple(ids)


#: Every registered id, in :data:`mjship.suite.ALL_TASKS` order.
ENV_IDS = register_all()

__all__ = ["ENV_IDS", "BatchEnvironment", "SuiteEnv", "TrackFleet", "TrackVectorEnv", "env_id", "register_all"]
