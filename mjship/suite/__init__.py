"""dm_control-style task suite on the mjship vessels.

```python
from mjship import suite
env = suite.load("cybership", "track_eight")
time_step = env.reset()
while not time_step.last():
    time_step = env.step(policy(time_step))
```

As in ``dm_control.suite``: ``load(domain_name, task_name, task_kwargs, environment_kwargs,
visualize_reward)``, the task lists ``ALL_TASKS``, ``BENCHMARKING``, ``EXTRA`` and
``TASKS_BY_DOMAIN``, one module per domain with a tagged registry ``SUITE``.  Environments
are ``dm_control.rl.control.Environment`` instances; ``task_kwargs`` go to the domain's task
factory (``time_limit``, ``random``, ``load``, ...).
"""

import collections
import inspect

from mjship.suite import container, cybership
from mjship.vessels.otter import suite as otter  # the lead moves domains into the vessel registry

# Every imported module with a SUITE is a domain.
_DOMAINS = {name: module for name, module in dict(locals()).items()
            if inspect.ismodule(module) and hasattr(module, "SUITE")}


def _get_tasks(tag):
    """``(domain, task)`` pairs, all of them (``tag=None``) or those tagged ``tag``."""
    result = []
    for domain_name in sorted(_DOMAINS):
        domain = _DOMAINS[domain_name]
        tasks = domain.SUITE if tag is None else domain.SUITE.tagged(tag)
        result.extend((domain_name, task_name) for task_name in tasks.keys())
    return tuple(result)


def _get_tasks_by_domain(tasks):
    result = collections.defaultdict(list)
    for domain_name, task_name in tasks:
        result[domain_name].append(task_name)
    return {k: tuple(v) for k, v in result.items()}


#: Every ``(domain name, task name)`` pair.
ALL_TASKS = _get_tasks(tag=None)
#: Tasks with actions in [-1, 1] and rewards in [0, 1], for benchmarking agents.
BENCHMARKING = _get_tasks("benchmarking")
#: Trajectory-tracking tasks.
TRACKING = _get_tasks("tracking")
EXTRA = tuple(sorted(set(ALL_TASKS) - set(BENCHMARKING)))
#: ``{domain name: (task names)}``.
TASKS_BY_DOMAIN = _get_tasks_by_domain(ALL_TASKS)


def load(domain_name, task_name, task_kwargs=None, environment_kwargs=None, visualize_reward=False):
    """An environment of the suite: ``suite.load("cybership", "track_eight")``.

    Parameters
    ----------
    domain_name : a domain, e.g. ``"cybership"``.
    task_name : a task of that domain, e.g. ``"track_eight"``.
    task_kwargs : keyword arguments of the task factory (``time_limit``, ``random``, ...).
    environment_kwargs : keyword arguments of ``dm_control.rl.control.Environment``.
    visualize_reward : colour the target marker by the reward in rendered frames.

    Raises
    ------
    ValueError : unknown domain or task.
    """
    return build_environment(domain_name, task_name, task_kwargs, environment_kwargs, visualize_reward)


def build_environment(domain_name, task_name, task_kwargs=None, environment_kwargs=None,
                      visualize_reward=False):
    """Same as :func:`load`."""
    if domain_name not in _DOMAINS:
        raise ValueError(f"Domain {domain_name!r} does not exist (known: {', '.join(sorted(_DOMAINS))}).")
    domain = _DOMAINS[domain_name]
    if task_name not in domain.SUITE:
        raise ValueError(f"Level {task_name!r} does not exist in domain {domain_name!r} "
                         f"(known: {', '.join(domain.SUITE)}).")
    task_kwargs = dict(task_kwargs or {})
    if environment_kwargs is not None:
        task_kwargs["environment_kwargs"] = environment_kwargs
    env = domain.SUITE[task_name](**task_kwargs)
    env.task.visualize_reward = visualize_reward
    return env
