"""Limit-aware gains of the Tytus chain ``delta -> r -> psi`` (paper A, Definition 1 and eq. 3).

Paper A's chain ``delta = k s ((r_o - r) + lambda (psi_o - psi))`` is epsilon-accurate
for every ``k`` in some interval ``[k1, k2)`` (Definition 1).  The paper takes
``k = 1000``; with its own steering machine (``|delta| <= 35 deg``,
``|delta_dot| <= 2.3 deg/s``) such a gain makes the rudder chatter between its
rate limits (a limit cycle).  This module computes the interval from the steering
machine and the reference instead:

* **lower bound** ``k1`` (accuracy): the linear closed loop (design model
  ``(A, b)``, first-order servo, one control period of delay) tracks the
  reference ``psi_o = amplitude cos(bandwidth t)`` with a heading error of at most
  ``accuracy`` [rad];
* **upper bound** ``k2`` (rate limit): no limit cycle through the servo's rate
  limiter is predicted by the describing-function test — the loop transfer
  ``L(jw)`` broken at the rate limiter never meets ``-1 / N(rho)``, ``N`` the
  describing function of a pure rate limiter (:func:`rate_limiter_df`),
  ``rho = R / (a w)`` — with a margin: ``|1 + N L| >= margin`` everywhere, and the
  linear loop itself is stable.

``lambda`` sets the heading loop's corner ``s = -lambda``; each candidate
``lambda`` of a grid gets its interval and the pair with the widest interval
(largest ``k2 / k1``) is picked, ``k = sqrt(k1 k2)`` (the geometric middle:
equal factors of accuracy and rate margin).  The reference's own rudder rate
(``bandwidth |delta_ref|``, ``delta_ref = amplitude / |psi/delta (j bandwidth)|``)
is checked against the rate limit: a reference faster than the machine can
steer is reported infeasible, whatever ``k``.

Pure numpy: nothing here imports mujoco or mjship.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

#: Frequencies [rad/s] of the describing-function and accuracy checks.
OMEGAS = np.logspace(-4, 1.5, 1500)


def rate_limiter_df(rho, samples: int = 2048, periods: int = 3) -> np.ndarray:
    """Describing function ``N(rho)`` of a pure rate limiter, ``rho = R / (a w)`` (complex).

    The input is ``a sin(w t)``; the output follows it at a rate of at most ``R``.
    ``rho >= 1``: the output is the input, ``N = 1``.  ``rho -> 0``: the output is a
    triangle wave of amplitude ``a pi rho / 2`` lagging 90 deg, ``N -> (4 rho / pi) e^{-j pi/2}``.
    Computed numerically: the limiter is stepped (``samples`` steps a period,
    normalised ``a = w = 1``) for ``periods`` periods from the input's mean, and the
    first Fourier harmonic of the last period relative to ``sin`` is returned.
    """
    rho = np.atleast_1d(np.asarray(rho, float))
    r = np.minimum(rho, 1.0)
    h = 2 * math.pi / samples
    theta = np.arange(periods * samples) * h
    x = np.sin(theta)
    z = np.zeros_like(r)
    last = np.empty((samples, len(r)))
    base = (periods - 1) * samples
    for j in range(periods * samples):
        z = z + np.clip(x[j] - z, -r * h, r * h)
        if j >= base:
            last[j - base] = z
    ph = theta[base:] - theta[base]
    out = 2.0 / samples * (np.exp(-1j * (ph + h))[None, :] @ last)[0] * 1j
    return np.where(rho >= 1.0, 1.0 + 0j, out)


_DF_CACHE: dict = {}


def _df_table(n: int = 160):
    """``(rho, N(rho))`` on a grid of ``rho`` in ``(0, 1)``, computed once."""
    if n not in _DF_CACHE:
        rho = np.concatenate([np.logspace(-3, -0.05, n), [0.95, 0.98, 0.995]])
        _DF_CACHE[n] = (rho, rate_limiter_df(rho))
    return _DF_CACHE[n]


def _freq(A, b, c, w) -> np.ndarray:
    """``c (jw I - A)^-1 b`` at the frequencies ``w``."""
    A, b, c = np.asarray(A, float), np.asarray(b, float), np.asarray(c, float)
    n = len(b)
    return np.array([c @ np.linalg.solve(1j * wi * np.eye(n) - A, b) for wi in w])


@dataclasses.dataclass(frozen=True)
class ChainDesign:
    """The outcome of :func:`design_chain` (every angle in rad, rates in rad/s, gains in rad/rad)."""

    k: float
    lam: float
    k_min: float
    k_max: float
    reference_rate: float
    rate_max: float
    delta_max: float
    bandwidth: float
    amplitude: float
    accuracy: float
    margin: float
    feasible: bool
    candidates: tuple

    def lines(self) -> list[str]:
        out = [
            f"limit-aware Tytus design: rudder <= {math.degrees(self.delta_max):.3g} deg, "
            f"rate <= {math.degrees(self.rate_max):.3g} deg/s; reference {math.degrees(self.amplitude):.3g} deg "
            f"at {self.bandwidth:.4g} rad/s, accuracy {math.degrees(self.accuracy):.3g} deg",
            f"  the reference alone needs {math.degrees(self.reference_rate):.3g} deg/s of rudder rate "
            f"({'within' if self.reference_rate <= self.rate_max else 'ABOVE'} the limit)",
        ]
        for lam, k1, k2 in self.candidates:
            span = f"[{k1:.4g}, {k2:.4g}]" if k1 <= k2 else f"empty (accuracy needs {k1:.4g}, rate allows {k2:.4g})"
            out.append(f"  lambda = {lam:.4g} 1/s: admissible k {span}")
        out.append(
            f"  picked lambda = {self.lam:.4g} 1/s, k = {self.k:.4g} "
            f"(admissible [{self.k_min:.4g}, {self.k_max:.4g}]{'' if self.feasible else ', NOT feasible'})"
        )
        return out

    def as_dict(self) -> dict:
        return {
            "k": self.k,
            "lam": self.lam,
            "k_min": self.k_min,
            "k_max": self.k_max,
            "reference_rate": self.reference_rate,
            "rate_max": self.rate_max,
            "delta_max": self.delta_max,
            "bandwidth": self.bandwidth,
            "amplitude": self.amplitude,
            "accuracy": self.accuracy,
            "margin": self.margin,
            "feasible": self.feasible,
            "candidates": [{"lam": c[0], "k_min": c[1], "k_max": c[2]} for c in self.candidates],
        }


class _Loop:
    """Frequency data of the chain on ``(A, b)`` over :data:`OMEGAS`."""

    def __init__(self, A, b, *, rudder_sign, time_constant, period, r_index=1, psi_index=4):
        n = len(b)
        self.A, self.b = np.asarray(A, float), np.asarray(b, float)
        self.Tr = _freq(A, b, np.eye(n)[r_index], OMEGAS)
        self.Tpsi = _freq(A, b, np.eye(n)[psi_index], OMEGAS)
        jw = 1j * OMEGAS
        self.lag = 1.0 / (time_constant * jw + 1.0) * np.exp(-jw * period)
        self.sign, self.tc, self.period = float(rudder_sign), float(time_constant), float(period)
        self.r_index, self.psi_index = r_index, psi_index

    def L(self, k, lam):
        """Loop transfer broken at the rudder: ``delta_c = -L delta``."""
        return k * self.sign * (self.Tr + lam * self.Tpsi) * self.lag

    def stable(self, k, lam) -> bool:
        """Closed-loop poles of the continuous loop with the servo lag (the delay's Pade-free check)."""
        n = len(self.b)
        K = np.zeros(n)
        K[self.r_index], K[self.psi_index] = k * self.sign, k * self.sign * lam
        # augmented state [x, delta]: delta_dot = (-K x - delta) / Tc
        Aa = np.zeros((n + 1, n + 1))
        Aa[:n, :n], Aa[:n, n] = self.A, self.b
        Aa[n, :n], Aa[n, n] = -K / self.tc, -1.0 / self.tc
        return bool(np.max(np.linalg.eigvals(Aa).real) < 0)

    def heading_error(self, k, lam, w):
        """``|e_psi / psi_o|`` at ``w``: the chain's references r_o = jw psi_o, psi_o."""
        i = int(np.argmin(np.abs(OMEGAS - w)))
        L = self.L(k, lam)[i]
        # psi = (Tpsi * lag * k s (jw + lam)) / (1 + L) psi_o  (r = jw psi for this chain)
        forward = k * self.sign * (1j * OMEGAS[i] + lam) * self.Tpsi[i] * self.lag[i]
        return abs(1.0 - forward / (1.0 + L))


def _margin(L, rho, df, rho_min) -> float:
    """``min |1 + N(rho) L(jw)|`` over the frequencies and the reachable ``rho >= rho_min(w)``.

    The servo saturates its command to ``+-delta_max`` first, so the rate limiter's
    input amplitude is at most ``delta_max``: at ``w`` only ``rho >= R / (w delta_max)``
    can occur (below ``w = R / delta_max`` the limiter cannot saturate at all).
    """
    d = np.abs(1.0 + np.outer(L, df))
    d = np.where(rho[None, :] >= rho_min[:, None], d, np.inf)
    return float(min(np.min(d), np.min(np.abs(1.0 + L))))


def design_chain(
    A,
    b,
    *,
    delta_max: float,
    rate_max: float,
    time_constant: float = 1.0,
    period: float = 0.1,
    bandwidth: float,
    amplitude: float = math.radians(10.0),
    accuracy: float | None = None,
    rudder_sign: float = -1.0,
    margin: float = 0.5,
    lams=None,
    k_grid=None,
) -> ChainDesign:
    """Admissible ``k`` range of the chain per ``lambda``, and the picked ``(k, lambda)``.

    Parameters
    ----------
    A, b : the linear design model on ``[v, r, p, phi, psi]`` (the plant's frame).
    delta_max, rate_max : the steering machine's angle [rad] and rate [rad/s] limits.
    time_constant : servo time constant [s] (> 0).
    period : control period [s] (entered as a pure delay).
    bandwidth : the reference's bandwidth [rad/s] (LOS: speed / distance).
    amplitude : the reference's heading amplitude at that frequency [rad].
    accuracy : the admissible heading error [rad] (default ``amplitude / 10``).
    margin : the least ``|1 + N L|`` (distance of the loop to the limit-cycle locus).
    """
    if not (rate_max > 0 and delta_max > 0 and time_constant > 0 and bandwidth > 0 and amplitude > 0):
        raise ValueError("delta_max, rate_max, time_constant, bandwidth and amplitude must be positive")
    if not math.isfinite(rate_max):
        raise ValueError("the rate-limit design needs a finite rudder rate limit")
    accuracy = amplitude / 10.0 if accuracy is None else float(accuracy)
    loop = _Loop(A, b, rudder_sign=rudder_sign, time_constant=time_constant, period=period)
    rho, df = _df_table()
    rho_min = np.minimum(1.0, rate_max / (OMEGAS * delta_max))
    lams = np.array([0.01, 0.02, 0.05, 0.1, 0.2, 0.5]) if lams is None else np.asarray(lams, float)
    k_grid = np.logspace(-1, 3.5, 91) if k_grid is None else np.asarray(k_grid, float)
    i_b = int(np.argmin(np.abs(OMEGAS - bandwidth)))
    ref_rate = float(bandwidth * amplitude / abs(loop.Tpsi[i_b]))
    candidates = []
    for lam in lams:
        accurate = [k for k in k_grid if loop.heading_error(k, lam, bandwidth) * amplitude <= accuracy]
        k1 = min(accurate) if accurate else math.inf
        ok = [k for k in k_grid if loop.stable(k, lam) and _margin(loop.L(k, lam), rho, df, rho_min) >= margin]
        # k2: the top of the contiguous admissible run that contains k1 (or the largest below it)
        k2 = 0.0
        for k in k_grid:
            if k in ok:
                k2 = k
            elif k2 and k > k1:
                break
            elif k > k1:
                break
        candidates.append((float(lam), float(k1), float(k2)))
    good = [c for c in candidates if c[1] <= c[2]]
    if good:
        lam, k1, k2 = max(good, key=lambda c: (c[2] / c[1], c[0]))
        k = math.sqrt(k1 * k2)
        feasible = ref_rate <= rate_max
    else:  # nothing is both accurate and cycle-free: the most cycle-free gain of the widest
        lam, k1, k2 = max(candidates, key=lambda c: c[2] / c[1] if c[1] > 0 else 0.0)
        k = k2 if k2 > 0 else float(k_grid[0])
        feasible = False
    return ChainDesign(
        k=float(k),
        lam=float(lam),
        k_min=float(k1),
        k_max=float(k2),
        reference_rate=ref_rate,
        rate_max=float(rate_max),
        delta_max=float(delta_max),
        bandwidth=float(bandwidth),
        amplitude=float(amplitude),
        accuracy=float(accuracy),
        margin=float(margin),
        feasible=bool(feasible),
        candidates=tuple(candidates),
    )
