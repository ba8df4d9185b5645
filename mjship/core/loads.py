"""The interface of an environmental load on the hull, as body-frame generalised forces.

A load model is built once, ``reset(rng, duration)`` at the start of a run (it
draws all its randomness there, from the run's seeded generator, so a run is
reproducible bit for bit), and called as ``load(t, q, nu) -> tau_env`` with the
body-frame load ``[X, Y, N]`` [N, N, N m] every physics step.

A load with ``has_current = True`` also describes an ocean current:
``load.current(t, q) -> [Vx, Vy]`` [m/s] in the world frame, which the vessel
model uses through the relative velocity ``nu - nu_c`` (not as a force).  The
closed loops of the core take any :class:`EnvironmentLoad`; the wind, wave and
current models are in :mod:`mjship.environment`.
"""

from __future__ import annotations

import abc

import numpy as np


class EnvironmentLoad(abc.ABC):
    """Base of every environmental load model.

    ``needs_state`` is False for loads that ignore ``(q, nu)``; the simulator
    then passes ``None`` and skips forming them.
    """

    needs_state = True
    has_current = False
    #: True where the load puts no force on the hull and its current (if any) is the same at every time
    #: and state (calm water, a constant current alone): a native hull's loop then writes it once a
    #: control period instead of before every physics step (:func:`mjship.core.loop.vessel_advance`).
    constant_flow = False

    def reset(self, rng: np.random.Generator | None, duration: float) -> None:
        """Draw what the run needs from ``rng``; default: nothing.  (``None`` for a batched load,
        which draws from its own per-hull seeds.)"""

    def take(self, indices) -> EnvironmentLoad:
        """A batched load's load of hulls ``indices`` only (a fleet dropping diverged hulls)."""
        raise NotImplementedError(f"{type(self).__name__} is not a batched load")

    def current(self, t: float, q):
        """World-frame current velocity ``[Vx, Vy]`` [m/s], or ``None`` (no current)."""
        return None

    def low_frequency(self) -> EnvironmentLoad:
        """The part of this load a low-frequency (manoeuvring) model sees: the load less its
        wave-frequency oscillation (Fossen's separation of low- and wave-frequency motion).  Default:
        the whole load; :class:`~mjship.environment.waves.Waves` keeps only its mean drift."""
        return self

    @abc.abstractmethod
    def __call__(self, t: float, q, nu):
        """Body-frame load ``[X, Y, N]`` at time ``t`` for the hull state ``(q, nu)``."""
