"""The CyberShip on the suite's ``station_keep`` task: the weathervaning keeper against paper B's C1.

Used by the sea-keeping report (:mod:`mjship.experiments.sea_keeping.report`, item 4).
"""

from __future__ import annotations

import numpy as np

SETTLE_STATION = 60.0  # s: station_keep counts as held if the reward stays > 0.9 after this


def station_keep_runs(seeds, controller: str, *, settle: float = SETTLE_STATION):
    """Rewards of ``controller`` ("weathervane" or "C1") on ``station_keep`` per seed, and held flags."""
    from mjship import suite
    from mjship.controllers.linear_algebra import LinearAlgebraController
    from mjship.controllers.station_keeping import WeathervaningStationKeeper
    from mjship.core.references import StraightLine
    from mjship.suite.base import controller_policy
    from mjship.vessels.cybership.params import parameter_set

    P = parameter_set("paper_b")
    rewards, held = [], []
    for seed in seeds:
        env = suite.load("cybership", "station_keep", task_kwargs={"random": seed})
        ts = env.reset()
        _, hi = env.task.limits(env.physics)
        if controller == "weathervane":
            ctl = WeathervaningStationKeeper(
                period=0.1,
                m11=P.m11,
                m33=P.m33,
                d11=P.d11,
                d33=P.d33,
                thrust_limit=float(hi[0]),
                moment_limit=float(hi[1]),
                heading=env.task._psi_target,
            )
            policy = controller_policy(env, ctl)
        else:
            ctl = LinearAlgebraController(params=P, period=0.1, roots=[0.98], heading="atan")
            policy = controller_policy(env, ctl, StraightLine(start=(0.0, 0.0), heading=0.0, speed=0.0))
        r, t = [], []
        while not ts.last():
            ts = env.step(policy(ts))
            r.append(float(ts.reward))
            t.append(env.physics.time())
        r, t = np.array(r), np.array(t)
        rewards.append(r)
        held.append(bool(np.min(r[t > settle + 1e-9]) > 0.9))
    return np.array(t), rewards, held
