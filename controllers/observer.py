"""Wave filtering: a Kalman filter that separates low-frequency motion from first-order wave motion.

Each filtered degree of freedom (the world-frame ``x``, ``y`` and the heading
``psi``) is modelled as low-frequency motion plus Fossen's (2011, sec. 8.2)
second-order linear wave-response model::

    xi_1' = xi_2
    xi_2' = -w0^2 xi_1 - 2 zeta w0 xi_2 + sigma_w w_1       (wave: xi_2 = s / (s^2 + 2 zeta w0 s + w0^2) w_1)
    eta'  = nu
    nu'   = sigma_b w_2                                     (low frequency: a random-walk velocity)
    y     = eta + xi_2 + v                                  (measurement, noise std sigma_y)

``w0`` is the wave peak frequency (``2 pi / Tp``, or the encounter frequency),
``zeta`` the wave model's damping (about 0.1); ``eta`` stands for any measured
channel (a position, the heading or a body velocity).  The filter is the steady-state
discrete Kalman filter of this model at the control period (the Riccati
recursion run to convergence; Van Loan's discretisation of the noise), so the
low-frequency estimate ``eta`` carries no first-order wave motion: the filter
has a notch at ``w0``.

:class:`WaveObserver` runs one such filter per degree of freedom on a measured
state vector (``x, y, psi`` and the measured body velocities ``u, v, r``) and
returns the same vector with those entries replaced by their low-frequency
estimates; other entries pass through.  :class:`ObservedController` puts it between the
measurement and any controller.

Pure numpy: nothing here imports mujoco or mjship.
"""

from __future__ import annotations

import math
from typing import Mapping, Sequence

import numpy as np


def expm(M: np.ndarray) -> np.ndarray:
    """Matrix exponential by scaling and squaring with a 20-term Taylor series (small, well-scaled matrices)."""
    M = np.asarray(M, float)
    norm = np.max(np.sum(np.abs(M), axis=1)) if M.size else 0.0
    s = max(0, int(math.ceil(math.log2(norm))) + 1) if norm > 0.5 else 0
    A = M / (2.0**s)
    out, term = np.eye(len(M)), np.eye(len(M))
    for k in range(1, 21):
        term = term @ A / k
        out = out + term
    for _ in range(s):
        out = out @ out
    return out


def wave_model(w0: float, zeta: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Continuous ``(A, G, C)`` of one degree of freedom, state ``[xi_1, xi_2, eta, nu]``."""
    A = np.array(
        [[0.0, 1.0, 0.0, 0.0], [-w0 * w0, -2.0 * zeta * w0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0], [0.0, 0.0, 0.0, 0.0]]
    )
    G = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 0.0], [0.0, 1.0]])
    C = np.array([0.0, 1.0, 1.0, 0.0])
    return A, G, C


def discretise(A, G, Qc, h):
    """``(Phi, Qd)`` of ``x' = A x + G w``, ``E[w w^T] = Qc delta``, over ``h`` (Van Loan)."""
    n = len(A)
    M = np.zeros((2 * n, 2 * n))
    M[:n, :n], M[:n, n:], M[n:, n:] = -A, G @ Qc @ G.T, A.T
    E = expm(M * h)
    Phi = E[n:, n:].T
    return Phi, Phi @ E[:n, n:]


def steady_kalman_gain(Phi, Qd, C, R, *, tol: float = 1e-12, max_iter: int = 200000) -> tuple[np.ndarray, np.ndarray]:
    """Steady-state gain ``K`` (measurement update ``x += K (y - C x)``) and a priori covariance ``P``."""
    P = Qd.copy() + np.eye(len(Phi)) * 1e-9
    for _ in range(max_iter):
        S = float(C @ P @ C) + R
        K = P @ C / S
        Pu = P - np.outer(K, C @ P)
        Pn = Phi @ Pu @ Phi.T + Qd
        if np.max(np.abs(Pn - P)) <= tol * max(1.0, np.max(np.abs(P))):
            P = Pn
            break
        P = Pn
    S = float(C @ P @ C) + R
    return P @ C / S, P


class WaveFilter:
    """One degree of freedom: steady-state Kalman filter of the model in the module doc.

    Parameters
    ----------
    w0 : wave (peak or encounter) frequency [rad/s] > 0.
    zeta : wave model damping [-] (default 0.1).
    period : time between updates [s].
    sigma_w : wave process noise intensity [unit / s^0.5 ...] (sets the wave motion's size).
    sigma_b : low-frequency velocity noise intensity (sets how fast the LF estimate may move).
    sigma_y : measurement noise std [unit].
    angle : the measurement is an angle (innovations wrapped to (-pi, pi]).
    """

    def __init__(
        self,
        *,
        w0: float,
        zeta: float = 0.1,
        period: float,
        sigma_w: float,
        sigma_b: float,
        sigma_y: float,
        angle: bool = False,
    ):
        for name, value in (
            ("w0", w0),
            ("period", period),
            ("sigma_w", sigma_w),
            ("sigma_b", sigma_b),
            ("sigma_y", sigma_y),
        ):
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be positive and finite, got {value}")
        if not 0 < zeta < 1:
            raise ValueError(f"zeta must lie in (0, 1), got {zeta}")
        self.w0, self.zeta, self.period, self.angle = float(w0), float(zeta), float(period), bool(angle)
        A, G, C = wave_model(w0, zeta)
        self.A, self.C = A, np.array([0.0, 1.0, 1.0, 0.0])
        self.Phi, self.Qd = discretise(A, G, np.diag([sigma_w**2, sigma_b**2]), period)
        self.K, self.P = steady_kalman_gain(self.Phi, self.Qd, self.C, sigma_y**2)
        self.x: np.ndarray | None = None

    def reset(self, y0: float | None = None, rate0: float = 0.0) -> None:
        self.x = None if y0 is None else np.array([0.0, 0.0, float(y0), float(rate0)])

    def update(self, y: float) -> np.ndarray:
        """Measurement update with ``y``, then the time update; returns the a posteriori ``[xi1, xi2, eta, nu]``."""
        if self.x is None:
            self.reset(y)
        innov = float(y) - float(self.C @ self.x)
        if self.angle:
            innov = math.remainder(innov, 2 * math.pi)
        post = self.x + self.K * innov
        self.x = self.Phi @ post
        return post

    def frequency_response(self, w) -> np.ndarray:
        """``eta_post / y`` of the filter at the frequencies ``w`` [rad/s] (steady state, discrete)."""
        w = np.atleast_1d(np.asarray(w, float))
        n = len(self.Phi)
        # x+ = Phi (I - K C) x + Phi K y ;  eta_post = e3 ((I - K C) x + K y)
        F = self.Phi @ (np.eye(n) - np.outer(self.K, self.C))
        g = self.Phi @ self.K
        c = np.eye(n)[2] @ (np.eye(n) - np.outer(self.K, self.C))
        d = self.K[2]
        z = np.exp(1j * w * self.period)
        return np.array([c @ np.linalg.solve(zi * np.eye(n) - F, g) + d for zi in z])


class WaveObserver:
    """Low-frequency state of a measured vessel state (module doc).

    Every filtered channel (``x, y, psi`` and, where measured, the body velocities
    ``u, v, r``) gets its own :class:`WaveFilter`: in a sea the first-order wave
    motion shows mostly in the velocities (the positions move ``1 / w0`` times
    less), so the velocities are filtered as measured, not differentiated.  The
    filter gains depend on noise *ratios* only: ``sigma_y = 1``, the
    low-frequency velocity noise ``sigma_b = lf_bandwidth^2`` (the low-frequency
    part is followed up to about ``lf_bandwidth`` [rad/s]) and the wave noise
    ``sigma_w = wave_ratio w0`` (how much of the motion near ``w0`` is wave).

    Parameters
    ----------
    state_names : names of the measured state entries (must hold ``x, y, psi``).
    w0, zeta, period : the wave model and the update period.
    lf_bandwidth : [rad/s] (default ``w0 / 4``).
    wave_ratio : [-] (default 1).
    channels : which states to filter (default: those of ``x, y, psi, u, v, r`` present).
    aliases : ``{symbol: state name}`` for differently named entries.
    """

    ANGLES = ("psi",)

    def __init__(
        self,
        state_names: Sequence[str],
        *,
        w0: float,
        zeta: float = 0.1,
        period: float,
        lf_bandwidth: float | None = None,
        wave_ratio: float = 1.0,
        channels: Sequence[str] | None = None,
        aliases: Mapping[str, str] | None = None,
    ):
        names, aliases = tuple(state_names), dict(aliases or {})
        lf = w0 / 4.0 if lf_bandwidth is None else float(lf_bandwidth)
        if not (math.isfinite(lf) and lf > 0):
            raise ValueError(f"lf_bandwidth must be positive, got {lf_bandwidth}")
        if not (math.isfinite(wave_ratio) and wave_ratio > 0):
            raise ValueError(f"wave_ratio must be positive, got {wave_ratio}")
        for s in ("x", "y", "psi"):
            if aliases.get(s, s) not in names:
                raise ValueError(f"the wave observer needs state {aliases.get(s, s)!r}, not among {names}")
        wanted = ("x", "y", "psi", "u", "v", "r") if channels is None else tuple(channels)
        self.index = {}
        for s in wanted:
            key = aliases.get(s, s)
            if key in names:
                self.index[s] = names.index(key)
            elif channels is not None:
                raise ValueError(f"observer channel {key!r} is not among {names}")
        self.filters = {
            s: WaveFilter(
                w0=w0,
                zeta=zeta,
                period=period,
                sigma_w=wave_ratio * w0,
                sigma_b=lf * lf,
                sigma_y=1.0,
                angle=s in self.ANGLES,
            )
            for s in self.index
        }
        self.w0, self.lf_bandwidth, self.period = float(w0), lf, float(period)

    def reset(self) -> None:
        for f in self.filters.values():
            f.reset()

    def wave_motion(self) -> dict:
        """The latest a posteriori wave component ``xi_2`` of every channel."""
        return {s: (None if f.x is None else float(f.x[1])) for s, f in self.filters.items()}

    def __call__(self, state) -> np.ndarray:
        """The low-frequency estimate of ``state`` (same layout), after one update with it."""
        state = np.asarray(state, float)
        est = state.copy()
        for s, f in self.filters.items():
            measured = float(state[self.index[s]])
            value = f.update(measured)[2]
            # an angle keeps the measurement's branch (a logged heading may be continuous, not wrapped)
            est[self.index[s]] = measured + math.remainder(value - measured, 2 * math.pi) if s in self.ANGLES else value
        return est


class ObservedController:
    """``controller(t, observer(state), reference)``: a controller fed the observer's estimate.

    Every other attribute (``guidance``, ``autopilot``, ``period`` ...) is the controller's.
    """

    def __init__(self, observer: WaveObserver, controller, *, name: str | None = None):
        self.observer, self.controller = observer, controller
        self.name = name or f"{getattr(controller, 'name', type(controller).__name__)} + wave filter"

    def reset(self) -> None:
        self.observer.reset()
        self.controller.reset()

    def __call__(self, t: float, state, reference=None):
        return self.controller(t, self.observer(state), reference)

    def __getattr__(self, name):
        if name in ("observer", "controller"):
            raise AttributeError(name)
        return getattr(self.controller, name)
