"""Each Gymnasium id's documentation table, generated from the built environment and the vessel's data.

As Gymnasium's MuJoCo envs document themselves (``gymnasium/envs/mujoco/half_cheetah_v5.py``): the action
space (each actuator, its unit and ``ctrlrange``, the space's bounds), the observation space (each element,
its unit, the space's bounds), the reward (its terms and their floors), the starting state, the episode end
(termination, truncation, ``max_episode_steps``), the arguments and the version history.  Nothing here is a
copy of a number: the actuators, units and ranges are the vessel's (its dynamics' ``actuator_info``, the
MJCF's ``ctrlrange``), the bounds the spaces' own, the reward floors the task's ``REWARD_FLOORS``, the
defaults the task factory's signature, the episode the spec's.  What is written here is what each observation
key means (the tasks build them; :data:`OBSERVATION_KEYS`).

``python -m mjship.gym.docs > docs/environments.md`` writes the page of the documentation site
(tests/gym/test_gym_docs.py checks it is up to date and that every table matches its env's spaces).
"""

from __future__ import annotations

import inspect
import math
import re
import sys

from mjship import vessels
from mjship.core.runfolder import COLUMNS
from mjship.gym.fleet import vector_tasks

#: What each observation key of the suite's tasks holds: ``(meaning, elements)``, each element
#: ``(symbol, unit)``; ``None`` for the elements: one per body velocity of the hull (its physics'
#: ``velocity_names`` or its dynamics' ``nu_names``, units of ``log.csv``'s columns) or per reward term (``reward_terms``).
OBSERVATION_KEYS: dict[str, tuple[str, list[tuple[str, str]] | None]] = {
    "position_error": (
        "target minus hull position, body frame",
        [("e_surge", "m"), ("e_sway", "m")],
    ),
    "heading_error": (
        "target minus hull heading e_psi, as (sin, cos)",
        [("sin e_psi", "-"), ("cos e_psi", "-")],
    ),
    "velocity": ("body-frame velocities of the hull", None),
    "reference_velocity": (
        "the reference's velocity in the body frame, and its path's turn rate",
        [("u_ref", "m/s"), ("v_ref", "m/s"), ("turn rate", "rad/s")],
    ),
    "roll": ("roll angle", [("phi", COLUMNS["phi"][0])]),
    "attitude": ("heave (z up) and the zyx roll and pitch angles", [(n, COLUMNS[n][0]) for n in ("z", "phi", "theta")]),
    "attitude_rates": ("heave, roll and pitch rates, body frame", [(n, COLUMNS[n][0]) for n in ("w", "p", "q")]),
    "rudder_angle": ("rudder angle (steering machine state)", [("delta", COLUMNS["delta"][0])]),
    "cross_track_error": ("cross-track error to the leg, positive left of it", [("e", "m")]),
    "leg_heading_error": (
        "the leg's angle minus the hull heading, as (sin, cos)",
        [("sin", "-"), ("cos", "-")],
    ),
    "reward_terms": ("the reward terms (observe_reward_terms=True)", None),
}

#: The SuiteEnv arguments beside the task factory's.
ENV_ARGUMENTS = (
    ("render_mode", "None, 'rgb_array', 'depth_array' or 'human'"),
    ("width, height", "rendered frame size [px] (480, 360)"),
    ("camera", "'chase' or 'top' ('chase')"),
)

#: Factory parameters not offered through Gymnasium (``reset(seed=...)`` seeds; dm_control's own).
HIDDEN_ARGUMENTS = ("random", "environment_kwargs")


def _number(x: float) -> str:
    return "-inf" if x == -math.inf else "inf" if x == math.inf else f"{x:.6g}"


def markdown(text: str) -> str:
    """A docstring's reST inline markup as Markdown: roles (``:class:`` and the like) dropped, double backquotes
    made single."""
    return re.sub(r":\w+:`~?([^`]+)`", r"`\1`", text).replace("``", "`")


def _task_paragraphs(task) -> tuple[list[str], list[str]]:
    """The task class docstring's paragraphs on the episode's start, and its sentences on the reward."""
    doc = inspect.getdoc(type(task)) or ""
    start, reward = [], []
    for p in [" ".join(p.split()) for p in doc.split("\n\n") if p.strip()][1:]:
        before, mark, after = p.partition("Reward ``")
        if mark:
            reward.append(markdown(mark + after))
        if ("start" in before.lower() or "draws" in before.lower()) and not before.startswith("What"):
            start.append(markdown(before.strip()))
    return start, reward


def observation_rows(env) -> list[tuple[int, str, str, str]]:
    """``[(index, key, element, unit)]`` of the flat observation of ``env`` (a :class:`mjship.gym.SuiteEnv`)."""
    from mjship.gym.env import observation_layout

    dm = env.dm_env
    dynamics = env.physics.vessel.dynamics
    rows = []
    for key, part in observation_layout(dm.observation_spec()):
        _, elements = OBSERVATION_KEYS[key]
        if elements is None and key == "velocity":
            names = getattr(env.physics, "velocity_names", dynamics.nu_names)  # a free hull's: its planar three
            elements = [(name, COLUMNS[name][0]) for name in names]
        elif elements is None:  # reward_terms
            elements = [(name, "-") for name in dm.task.reward_terms(env.physics)]
        indices = range(part.start, part.stop)
        if len(elements) != len(indices):
            raise ValueError(f"observation {key!r}: {len(indices)} elements, the table knows {len(elements)}")
        rows.extend((i, key, symbol, unit) for i, (symbol, unit) in zip(indices, elements))
    return rows


def action_rows(env) -> list[tuple[int, str, str, str, float, float]]:
    """``[(index, actuator, meaning, unit, ctrl low, ctrl high)]`` of ``env``'s action, in action order."""
    task, physics = env.dm_env.task, env.physics
    info = physics.vessel.dynamics.actuator_info
    lo, hi = task.limits(physics)
    return [
        (i, name, info[name].meaning, info[name].unit, float(lo[i]), float(hi[i]))
        for i, name in enumerate(task.actuators)
    ]


def describe(env_id: str) -> str:
    """The documentation table of ``env_id`` (Markdown)."""
    import gymnasium as gym

    spec = gym.spec(env_id)
    env = gym.make(env_id, disable_env_checker=True).unwrapped
    try:
        return _describe(env_id, spec, env)
    finally:
        env.close()


def _describe(env_id, spec, env) -> str:
    domain, task_name = spec.kwargs["domain"], spec.kwargs["task"]
    dm, task = env.dm_env, env.dm_env.task
    factory = vessels.get(domain).suite_module().SUITE[task_name]
    params = inspect.signature(factory).parameters
    start, reward_text = _task_paragraphs(task)
    out = [f"## `{env_id}`", ""]
    summary = (inspect.getdoc(factory) or "").split("\n\n")[0]
    out += [markdown(" ".join(summary.split())), ""]
    out += [f"`suite.load({domain!r}, {task_name!r})` through `mjship.gym.SuiteEnv`."]
    if (domain, task_name) in vector_tasks():
        out += ["Vector entry point: `gym.make_vec(id, num_envs=N, vectorization_mode='vector_entry_point')`, the"]
        out += ["fleet `mjship.gym.TrackVectorEnv` with these spaces batched."]
        out += ["With `engine='mjx'` (`mjship[mjx]`): `mjship.gym.mjx_vector.MjxTrackVectorEnv`, every step on the"]
        out += ["JAX device (physics, observation, reward, autoreset), its arrays device arrays."]
    out += [""]

    # actions
    act = env.action_space
    out += ["### Action space", ""]
    out += [f"`Box({_number(act.low.min())}, {_number(act.high.max())}, {act.shape}, {act.dtype})`: each element"]
    out += ["maps linearly onto the actuator's `ctrlrange` (-1: low, 1: high); clipped to [-1, 1].", ""]
    out += ["| index | actuator | command | unit | ctrl low | ctrl high | action low | action high |"]
    out += ["|---|---|---|---|---|---|---|---|"]
    for i, name, meaning, unit, lo, hi in action_rows(env):
        out += [
            f"| {i} | `{name}` | {meaning} | {unit} | {_number(lo)} | {_number(hi)} | "
            f"{_number(act.low[i])} | {_number(act.high[i])} |"
        ]
    out += [""]

    # observations
    obs = env.observation_space
    out += ["### Observation space", ""]
    out += [f"`Box({obs.shape}, {obs.dtype})`: the task's observation keys flattened in order (the physics is float64;"]
    out += ["`env.unwrapped.observation64` is the observation before the float32 cast).", ""]
    out += ["| index | key | element | unit | low | high |", "|---|---|---|---|---|---|"]
    for i, key, symbol, unit in observation_rows(env):
        out += [f"| {i} | `{key}` | {symbol} | {unit} | {_number(obs.low[i])} | {_number(obs.high[i])} |"]
    out += [""]
    for key in dm.observation_spec():
        out += [f"- `{key}`: {OBSERVATION_KEYS[key][0]}"]
    out += [""]

    # reward
    floors = task.REWARD_FLOORS
    out += ["### Reward", ""]
    formula = " * ".join(f"({_number(f)} + {name}) / {_number(f + 1)}" if f else name for name, f in floors.items())
    out += [f"`reward = {formula}`, each term in [0, 1] (so is the reward). A term of floor 0 is necessary;"]
    out += [
        "one of floor f scales the reward between f / (f + 1) and 1. Every term is in `info` as `reward_<term>`.",
        "",
    ]
    out += ["| term | floor | reward without it |", "|---|---|---|"]
    for name, f in floors.items():
        out += [f"| `{name}` | {_number(f)} | x {_number(f / (f + 1))} |"]
    out += [""]
    out += reward_text + [""] if reward_text else []

    # starting state
    out += ["### Starting state", ""]
    out += start
    drawn = [
        f"`{n}={params[n].default!r}`"
        for n in params
        if n.endswith("_noise") or n in ("offset", "change_min", "change_max")
    ]
    if drawn:
        out += ["", "Defaults: " + ", ".join(drawn) + "."]
    out += [""]

    # episode end
    period, limit = dm.control_timestep(), task.time_limit
    out += ["### Episode end", ""]
    out += [
        "- **terminated**: the physics fails (a non-finite state or a MuJoCo instability) or the action is not finite;",
        "  reward 0, the last finite observation, the reason in `info['physics_error']`.",
        f"- **truncated**: at `time_limit` = {_number(limit)} s, {spec.max_episode_steps} control steps of "
        f"{_number(period)} s (`max_episode_steps` = {spec.max_episode_steps} on the spec).",
        "",
    ]

    # arguments
    out += ["### Arguments", ""]
    out += [f"`gym.make({env_id!r}, **kwargs)` takes the task factory's keyword arguments:", ""]
    out += ["| argument | default |", "|---|---|"]
    for name, p in params.items():
        if name not in HIDDEN_ARGUMENTS:
            default = "required" if p.default is inspect.Parameter.empty else f"`{p.default!r}`"
            out += [f"| `{name}` | {default} |"]
    for name, what in ENV_ARGUMENTS:
        out += [f"| `{name}` | {what} |"]
    out += [""]

    # versions
    module = vessels.get(domain).suite_module()
    out += ["### Version history", ""]
    out += [f"- v0 (mjship 0.1.0, the `{domain}` suite domain's VERSION = {module.VERSION}): the first release;"]
    out += ["  float32 action and observation spaces (Gymnasium's MuJoCo actions; SB3's observations)."]
    out += [""]
    return "\n".join(out)


def page(describe=describe) -> str:
    """``docs/environments.md``: every registered id's table (``describe(id)``: :func:`describe`)."""
    import mjship.gym

    head = [
        "# Gymnasium environments",
        "",
        "Generated by `python -m mjship.gym.docs > docs/environments.md` from the environments themselves (the",
        "vessels' actuators and limits, the spaces, the tasks' reward floors and defaults); tests/gym/test_gym_docs.py",
        "checks it is up to date. Ids: " + ", ".join(f"`{i}`" for i in mjship.gym.ENV_IDS) + ".",
        "",
    ]
    return "\n".join(head) + "\n" + "\n".join(describe(i) for i in mjship.gym.ENV_IDS)


if __name__ == "__main__":
    sys.stdout.write(page())
