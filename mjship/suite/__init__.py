"""dm_control-style task suite on the mjship vessels.

::

    from mjship import suite
    env = suite.load("cybership", "track_eight")
    time_step = env.reset()
    while not time_step.last():
        time_step = env.step(policy(time_step))

As in ``dm_control.suite``: ``load(domain_name, task_name, task_kwargs, environment_kwargs,
visualize_reward)``, the task lists ``ALL_TASKS``, ``BENCHMARKING``, ``EXTRA`` and
``TASKS_BY_DOMAIN``, one module per domain with a tagged registry ``SUITE``.  Environments
are ``dm_control.rl.control.Environment`` instances; ``task_kwargs`` go to the domain's task
factory (``time_limit``, ``random``, ``load``, ...).
"""

import collections
import functools

from mjship import vessels


@functools.cache
def _domains() -> dict:
    """Every registered vessel with a suite module is a domain of that name (imported on first use,
    so that a domain module may import :mod:`mjship.suite.base`)."""
    return {name: vessels.get(name).suite_module() for name in vessels.names() if vessels.get(name).suite}


def _get_tasks(tag):
    """``(domain, task)`` pairs, all of them (``tag=None``) or those tagged ``tag``."""
    result = []
    for domain_name in sorted(_domains()):
        domain = _domains()[domain_name]
        tasks = domain.SUITE if tag is None else domain.SUITE.tagged(tag)
        result.extend((domain_name, task_name) for task_name in tasks.keys())
    return tuple(result)


def _get_tasks_by_domain(tasks):
    result = collections.defaultdict(list)
    for domain_name, task_name in tasks:
        result[domain_name].append(task_name)
    return {k: tuple(v) for k, v in result.items()}


#: The task lists, computed on first access: ``ALL_TASKS`` (every ``(domain name, task name)``
#: pair), ``BENCHMARKING`` (actions in [-1, 1], rewards in [0, 1]), ``TRACKING``
#: (trajectory tracking), ``EXTRA`` (the others) and ``TASKS_BY_DOMAIN`` (``{domain: (tasks)}``).
_TASK_LISTS = {
    "ALL_TASKS": lambda: _get_tasks(tag=None),
    "BENCHMARKING": lambda: _get_tasks("benchmarking"),
    "TRACKING": lambda: _get_tasks("tracking"),
    "EXTRA": lambda: tuple(sorted(set(_get_tasks(None)) - set(_get_tasks("benchmarking")))),
    "TASKS_BY_DOMAIN": lambda: _get_tasks_by_domain(_get_tasks(None)),
}


def __getattr__(name):
    if name in _TASK_LISTS:
        value = globals()[name] = _TASK_LISTS[name]()
        return value
    raise AttributeError(f"module 'mjship.suite' has no attribute {name!r}")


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


def build_environment(domain_name, task_name, task_kwargs=None, environment_kwargs=None, visualize_reward=False):
    """Same as :func:`load`."""
    domains = _domains()
    if domain_name not in domains:
        raise ValueError(f"Domain {domain_name!r} does not exist (known: {', '.join(sorted(domains))}).")
    domain = domains[domain_name]
    if task_name not in domain.SUITE:
        raise ValueError(
            f"Level {task_name!r} does not exist in domain {domain_name!r} (known: {', '.join(domain.SUITE)})."
        )
    task_kwargs = dict(task_kwargs or {})
    if environment_kwargs is not None:
        task_kwargs["environment_kwargs"] = environment_kwargs
    env = domain.SUITE[task_name](**task_kwargs)
    env.task.visualize_reward = visualize_reward
    return env
