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

import copy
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
        """Measurement update with ``y``, then the time update; returns the a posteriori ``[xi1, xi2, eta, nu]``.

        ``y`` may be an array ``(n,)`` (a batch of vessels, one filter each): the state is then ``(4, n)``.
        """
        if isinstance(y, np.ndarray) and y.ndim:
            return self._update_batch(y)
        if self.x is None:
            self.reset(y)
        innov = float(y) - float(self.C @ self.x)
        if self.angle:
            innov = math.remainder(innov, 2 * math.pi)
        post = self.x + self.K * innov
        self.x = self.Phi @ post
        return post

    def _update_batch(self, y: np.ndarray) -> np.ndarray:
        if self.x is None:
            self.x = np.zeros((4,) + y.shape)
            self.x[2] = y
        innov = y - self.C @ self.x
        if self.angle:
            innov = innov - 2 * math.pi * np.round(innov / (2 * math.pi))
        post = self.x + np.multiply.outer(self.K, innov)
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

    def take(self, indices) -> "WaveObserver":
        """The observers of batch elements ``indices`` (their filter states), for a batch run that drops samples."""
        out = copy.copy(self)
        out.filters = {}
        for s, f in self.filters.items():
            g = copy.copy(f)
            if f.x is not None:
                if f.x.ndim != 2:
                    raise ValueError("take() needs a batch of observers (states of shape (4, n))")
                g.x = f.x[:, np.asarray(indices)]
            out.filters[s] = g
        return out

    def __call__(self, state) -> np.ndarray:
        """The low-frequency estimate of ``state`` (same layout), after one update with it.

        ``state`` may be a batch ``(n, len(state_names))``: one filter per vessel and channel.
        """
        state = np.asarray(state, float)
        est = state.copy()
        if state.ndim == 2:
            for s, f in self.filters.items():
                measured = state[:, self.index[s]]
                value = f.update(measured)[2]
                if s in self.ANGLES:
                    d = value - measured
                    value = measured + d - 2 * math.pi * np.round(d / (2 * math.pi))
                est[:, self.index[s]] = value
            return est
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

    def take(self, indices) -> "ObservedController":
        """The batch elements ``indices`` of both the observer and the controller (a batch run drops samples)."""
        take = getattr(self.observer, "take", None)
        if take is None:
            raise AttributeError("this observer cannot be split into batch elements")
        return ObservedController(take(indices), self.controller.take(indices), name=self.name)

    def __call__(self, t: float, state, reference=None):
        out = self.controller(t, self.observer(state), reference)
        command = getattr(self.observer, "command", None)
        if command is not None:  # a model-based observer: its model is driven by the command just given
            command(out)
        return out

    def __getattr__(self, name):
        if name in ("observer", "controller"):
            raise AttributeError(name)
        return getattr(self.controller, name)


def encounter_frequency(w0: float, speed_along: float, *, gravity: float = 9.80665, floor: float = 0.2) -> float:
    """Deep-water encounter frequency ``w0 - w0^2 U_along / g`` [rad/s] of waves of frequency ``w0``.

    ``speed_along`` is the ship's velocity component along the direction the waves
    travel towards (``u cos(beta - psi) + v sin(beta - psi)``, ``beta`` the wave
    direction, ``psi`` the heading): positive in a following sea (the waves are met
    less often), negative in a head sea.  In a following sea the encounter frequency
    can reach zero (the ship rides a crest); it is kept at or above ``floor * w0`` (and
    the result is ``|.|`` past the turning point) so the wave model stays oscillatory.
    """
    we = abs(w0 - w0 * w0 * speed_along / gravity)
    return max(we, floor * w0)


class EncounterWaveObserver(WaveObserver):
    """A :class:`WaveObserver` whose wave model follows the encounter frequency.

    The filters are retuned when the encounter frequency (:func:`encounter_frequency`
    at the low-frequency estimate's speed and heading, waves travelling towards
    ``direction`` [rad]) has moved by more than ``step`` (relative) since the last
    tuning; each filter keeps its state (the states mean the same at every frequency),
    and the steady-state gains are cached per tuned frequency (on a grid of relative
    spacing ``step``).  ``lf_bandwidth`` is fixed (default: a quarter of the peak
    frequency ``w0``).
    """

    def __init__(self, state_names, *, w0: float, direction: float, step: float = 0.02, gravity: float = 9.80665, **kw):
        if kw.get("lf_bandwidth") is None:
            kw["lf_bandwidth"] = w0 / 4.0
        super().__init__(state_names, w0=w0, **kw)
        names, aliases = tuple(state_names), dict(kw.get("aliases") or {})
        self._at = {s: names.index(aliases.get(s, s)) for s in ("psi", "u", "v") if aliases.get(s, s) in names}
        if not (math.isfinite(step) and 0 < step < 0.5):
            raise ValueError(f"step must lie in (0, 0.5), got {step}")
        self.w_peak, self.direction, self.step, self.gravity = float(w0), float(direction), float(step), gravity
        self._kw = dict(kw)
        self._cache: dict = {}
        self.w_encounter = float(w0)
        self._has_velocity = all(s in self._at for s in ("u", "v"))
        if not self._has_velocity and not all(s in self.filters for s in ("x", "y")):
            raise ValueError("the encounter frequency needs the measured u, v or the filtered x, y")

    def reset(self) -> None:
        super().reset()
        self._retune(self.w_peak)

    def _retune(self, w: float) -> None:
        grid = round(math.log(w / self.w_peak) / math.log1p(self.step))
        if grid not in self._cache:
            wg = self.w_peak * (1.0 + self.step) ** grid
            lf = self._kw["lf_bandwidth"]
            ratio = self._kw.get("wave_ratio", 1.0)
            zeta = self._kw.get("zeta") or 0.1
            gains = {}
            for s in self.filters:
                f = WaveFilter(
                    w0=wg,
                    zeta=zeta,
                    period=self.period,
                    sigma_w=ratio * wg,
                    sigma_b=lf * lf,
                    sigma_y=1.0,
                    angle=s in self.ANGLES,
                )
                gains[s] = (f.Phi, f.K)
            self._cache[grid] = (wg, gains)
        wg, gains = self._cache[grid]
        for s, f in self.filters.items():
            f.Phi, f.K = gains[s]
        self.w_encounter = wg

    def __call__(self, state) -> np.ndarray:
        est = super().__call__(state)
        psi = est[self._at["psi"]]
        if self._has_velocity:
            u, v = est[self._at["u"]], est[self._at["v"]]
        else:  # the low-frequency velocity from the position filters' rates, into the body frame
            dx, dy = self.filters["x"].x[3], self.filters["y"].x[3]
            u, v = dx * math.cos(psi) + dy * math.sin(psi), -dx * math.sin(psi) + dy * math.cos(psi)
        chi = self.direction - psi
        along = u * math.cos(chi) + v * math.sin(chi)
        w = encounter_frequency(self.w_peak, along, gravity=self.gravity)
        if abs(math.log(w / self.w_encounter)) > self.step:
            self._retune(w)
        return est


class ModelObserver:
    """Extended Kalman filter on the vessel's own manoeuvring model, a wave model and a bias.

    State (15): per degree of freedom ``x, y, psi`` the wave states ``xi_1, xi_2``
    (Fossen's 2nd-order model of the module doc at the encounter frequency), the
    low-frequency pose ``eta = [x, y, psi]``, velocity ``nu = [u, v, r]`` and a
    slowly varying world-frame bias acceleration ``b = [b_x, b_y, b_psi]`` (mean wave
    drift, wind, current: what the model does not know)::

        eta'  = R(psi) nu
        M nu' = tau - C(nu) nu - D(nu) nu + M [R(psi)^T b_xy, b_psi]      (paper B eq. 1 form)
        b'    = -b / T_b + w_b
        y     = eta + xi_2 + v                                          (x, y, psi measured)

    ``M = diag(m11, m22, m33)``, ``C(nu) nu = [-m22 v r, m11 u r, (m22 - m11) u v]``,
    ``D(nu) = diag(d11 + d11q |u|, ...)``.  The known command ``tau`` (:meth:`command`,
    called with the force the controller asked for, after the estimate) drives the model, so
    the low-frequency estimate does not lag the low-frequency motion when the model is
    right: the velocity is the model's, corrected only through the position innovations.
    The wave frequency is the encounter frequency of the peak ``w0`` at the estimate's
    speed and heading (waves travelling towards ``direction``; ``None``: ``w0`` itself).

    Parameters (noise intensities: continuous white noise, per sqrt(s))
    ----------
    state_names : the measured state's entries (``x, y, psi`` needed; ``u, v, r`` replaced if present).
    params : object with ``m11, m22, m33, d11, d22, d33`` (and optional ``d11q, d22q, d33q``).
    period : update period [s].
    w0 : wave peak frequency [rad/s]; zeta : wave model damping.
    wave_motion : RMS of the wave-frequency position [m]; wave_heading : of the heading [rad].
    position_noise [m], heading_noise [rad] : measurement noise std.
    accel_noise : model error on the body accelerations [m/s^2/sqrt(s)] (yaw: per metre of ``length``).
    bias_noise : bias random walk [m/s^2/sqrt(s)]; bias_time : T_b [s].
    tau_from_command : callable, the command -> ``[X, Y, N]`` (default ``[c0, 0, c1]``).
    length : a length [m] that turns yaw into metres for the default yaw noises.
    substeps : RK4 steps per period for the mean.
    """

    def __init__(
        self,
        state_names: Sequence[str],
        *,
        params,
        period: float,
        w0: float,
        zeta: float = 0.1,
        direction: float | None = None,
        wave_motion: float,
        wave_heading: float,
        position_noise: float,
        heading_noise: float,
        accel_noise: float,
        bias_noise: float,
        bias_time: float = 1000.0,
        length: float = 1.0,
        tau_from_command=None,
        gravity: float = 9.80665,
        substeps: int = 4,
    ):
        names = tuple(state_names)
        for s in ("x", "y", "psi"):
            if s not in names:
                raise ValueError(f"the model observer needs state {s!r}, not among {names}")
        for name, value in (
            ("period", period),
            ("w0", w0),
            ("wave_motion", wave_motion),
            ("wave_heading", wave_heading),
            ("position_noise", position_noise),
            ("heading_noise", heading_noise),
            ("accel_noise", accel_noise),
            ("bias_noise", bias_noise),
            ("bias_time", bias_time),
            ("length", length),
        ):
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be positive and finite, got {value}")
        if not 0 < zeta < 1:
            raise ValueError(f"zeta must lie in (0, 1), got {zeta}")
        self.index = {s: names.index(s) for s in ("x", "y", "psi", "u", "v", "r") if s in names}
        p = params
        self.m = np.array([p.m11, p.m22, p.m33], float)
        self.d = np.array([p.d11, p.d22, p.d33], float)
        self.dq = np.array([getattr(p, "d11q", 0.0), getattr(p, "d22q", 0.0), getattr(p, "d33q", 0.0)], float)
        self.period, self.w_peak, self.zeta = float(period), float(w0), float(zeta)
        self.direction, self.gravity, self.substeps = direction, float(gravity), int(substeps)
        self.bias_time = float(bias_time)
        self.tau_from_command = tau_from_command or (lambda c: np.array([c[0], 0.0, c[1]], float))
        wave_rms = np.array([wave_motion, wave_motion, wave_heading])
        self._wave_rms = wave_rms
        a_yaw = accel_noise / length
        b_yaw = bias_noise / length
        # white-noise intensities: wave (3), acceleration (3), bias (3)
        self._q_accel = np.array([accel_noise, accel_noise, a_yaw]) ** 2
        self._q_bias = np.array([bias_noise, bias_noise, b_yaw]) ** 2
        self.R = np.diag([position_noise**2, position_noise**2, heading_noise**2])
        H = np.zeros((3, 15))
        for i in range(3):
            H[i, 2 * i + 1] = 1.0
            H[i, 6 + i] = 1.0
        self.H = H
        self.reset()

    # -- model ----------------------------------------------------------------------------
    def _f(self, X, tau, we):
        """Continuous ``X'`` of the state (module-level model), ``tau`` body-frame ``[X, Y, N]``."""
        out = np.empty(15)
        w2, zw = we * we, 2.0 * self.zeta * we
        for i in range(3):
            x1, x2 = X[2 * i], X[2 * i + 1]
            out[2 * i], out[2 * i + 1] = x2, -w2 * x1 - zw * x2
        psi, u, v, r = X[8], X[9], X[10], X[11]
        c, s = math.cos(psi), math.sin(psi)
        out[6], out[7], out[8] = c * u - s * v, s * u + c * v, r
        m11, m22, m33 = self.m
        d11, d22, d33 = self.d + self.dq * np.abs(X[9:12])
        bx, by, bp = X[12], X[13], X[14]
        out[9] = (tau[0] + m22 * v * r - d11 * u) / m11 + (c * bx + s * by)
        out[10] = (tau[1] - m11 * u * r - d22 * v) / m22 + (-s * bx + c * by)
        out[11] = (tau[2] + (m11 - m22) * u * v - d33 * r) / m33 + bp
        out[12:15] = -X[12:15] / self.bias_time
        return out

    def jacobian(self, X, we):
        """``d X' / d X`` at ``X`` (analytic; the command enters additively)."""
        F = np.zeros((15, 15))
        w2, zw = we * we, 2.0 * self.zeta * we
        for i in range(3):
            F[2 * i, 2 * i + 1] = 1.0
            F[2 * i + 1, 2 * i], F[2 * i + 1, 2 * i + 1] = -w2, -zw
        psi, u, v, r = X[8], X[9], X[10], X[11]
        c, s = math.cos(psi), math.sin(psi)
        bx, by = X[12], X[13]
        F[6, 8], F[6, 9], F[6, 10] = -s * u - c * v, c, -s
        F[7, 8], F[7, 9], F[7, 10] = c * u - s * v, s, c
        F[8, 11] = 1.0
        m11, m22, m33 = self.m
        dd = self.d + 2.0 * self.dq * np.abs(X[9:12])  # d/dw (d w + dq |w| w)
        F[9, 8], F[9, 12], F[9, 13] = -s * bx + c * by, c, s
        F[9, 9], F[9, 10], F[9, 11] = -dd[0] / m11, m22 * r / m11, m22 * v / m11
        F[10, 8], F[10, 12], F[10, 13] = -c * bx - s * by, -s, c
        F[10, 9], F[10, 10], F[10, 11] = -m11 * r / m22, -dd[1] / m22, -m11 * u / m22
        F[11, 9], F[11, 10], F[11, 11], F[11, 14] = (m11 - m22) * v / m33, (m11 - m22) * u / m33, -dd[2] / m33, 1.0
        for i in range(12, 15):
            F[i, i] = -1.0 / self.bias_time
        return F

    def encounter(self, X) -> float:
        if self.direction is None:
            return self.w_peak
        chi = self.direction - X[8]
        along = X[9] * math.cos(chi) + X[10] * math.sin(chi)
        return encounter_frequency(self.w_peak, along, gravity=self.gravity)

    def _qc(self, we):
        sigma_w = self._wave_rms * math.sqrt(4.0 * self.zeta * we)  # Var(xi_2) = sigma_w^2 / (4 zeta we)
        Q = np.zeros(15)
        Q[[1, 3, 5]] = sigma_w**2
        Q[9:12] = self._q_accel
        Q[12:15] = self._q_bias
        return np.diag(Q)

    # -- filter ---------------------------------------------------------------------------
    def reset(self) -> None:
        self.X: np.ndarray | None = None
        self.P: np.ndarray | None = None
        self.w_encounter = self.w_peak
        self._posterior = None

    def _start(self, state):
        X = np.zeros(15)
        X[6:9] = [state[self.index[s]] for s in ("x", "y", "psi")]
        for j, s in enumerate(("u", "v", "r")):
            if s in self.index:
                X[9 + j] = state[self.index[s]]
        P = np.zeros((15, 15))
        for i in range(3):
            P[2 * i, 2 * i] = (self._wave_rms[i] / self.w_peak) ** 2
            P[2 * i + 1, 2 * i + 1] = self._wave_rms[i] ** 2
        P[6:9, 6:9] = self.R + np.diag(self._wave_rms**2)
        P[9:12, 9:12] = np.diag((self._wave_rms * self.w_peak) ** 2)
        P[12:15, 12:15] = np.diag(self._q_bias * self.bias_time / 2.0)  # the bias's stationary variance
        self.X, self.P = X, P

    def __call__(self, state) -> np.ndarray:
        """Measurement update with ``state``; returns it with ``x, y, psi, u, v, r`` replaced by the estimate."""
        state = np.asarray(state, float)
        if self.X is None:
            self._start(state)
        y = np.array([state[self.index[s]] for s in ("x", "y", "psi")])
        innov = y - self.H @ self.X
        innov[2] = math.remainder(innov[2], 2 * math.pi)
        PHt = self.P @ self.H.T
        S = self.H @ PHt + self.R
        K = np.linalg.solve(S, PHt.T).T
        self.X = self.X + K @ innov
        IKH = np.eye(15) - K @ self.H
        self.P = IKH @ self.P @ IKH.T + K @ self.R @ K.T  # Joseph form
        est = state.copy()
        est[self.index["x"]], est[self.index["y"]] = self.X[6], self.X[7]
        measured = float(state[self.index["psi"]])
        est[self.index["psi"]] = measured + math.remainder(self.X[8] - measured, 2 * math.pi)
        for j, s in enumerate(("u", "v", "r")):
            if s in self.index:
                est[self.index[s]] = self.X[9 + j]
        self._pending = True
        return est

    def command(self, command) -> None:
        """Time update over one period with the command the controller gave after the last estimate."""
        if self.X is None:
            return
        tau = np.asarray(self.tau_from_command(np.asarray(command, float)), float)
        we = self.encounter(self.X)
        self.w_encounter = we
        F = self.jacobian(self.X, we)
        h = self.period / self.substeps
        X = self.X
        for _ in range(self.substeps):
            k1 = self._f(X, tau, we)
            k2 = self._f(X + 0.5 * h * k1, tau, we)
            k3 = self._f(X + 0.5 * h * k2, tau, we)
            k4 = self._f(X + h * k3, tau, we)
            X = X + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        self.X = X
        Phi, Qd = discretise(F, np.eye(15), self._qc(we), self.period)
        self.P = Phi @ self.P @ Phi.T + Qd
        self.P = 0.5 * (self.P + self.P.T)

    def wave_motion(self) -> dict:
        """The latest wave components ``xi_2`` of ``x, y, psi``."""
        if self.X is None:
            return {"x": None, "y": None, "psi": None}
        return {"x": float(self.X[1]), "y": float(self.X[3]), "psi": float(self.X[5])}
