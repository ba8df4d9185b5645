"""Gains of the linear-algebra controller with p integral actions from error-polynomial roots.

With ``e_n = w_ref,n - w_n`` and the integrators ``U1_{n+1} = U1_n + Ts e_n``,
``Uj_{n+1} = Uj_n + Ts U(j-1)_{n+1}`` (paper B section 3), the controller asks for
``e_{n+1} = k e_n - sum_j Kj Uj_{n+1}``.  In the z domain
``Uj = Ts^j z^(j-1) e / (z-1)^j``, so the error obeys the polynomial of degree p+1

    P(z) = (z - k) (z - 1)^p + sum_{j=1..p} Kj Ts^j z^j (z - 1)^(p-j)

(p = 1: paper B eq. 30; p = 2: eq. 31).  ``P`` is affine in ``(k, K1..Kp)``, so the
gains that place its roots are the solution of a (p+1) x (p+1) linear system.
"""

from __future__ import annotations

import numpy as np
from numpy.polynomial import polynomial as P


def _basis(p: int, ts: float) -> tuple[np.ndarray, np.ndarray]:
    """Coefficients (ascending powers) of P's constant part and of its gain columns."""
    zm1 = [-1.0, 1.0]  # z - 1
    z = [0.0, 1.0]
    base = P.polymul(z, P.polypow(zm1, p))
    cols = [-P.polypow(zm1, p)]
    for j in range(1, p + 1):
        cols.append(ts**j * P.polymul(P.polypow(z, j), P.polypow(zm1, p - j)))
    width = p + 2
    pad = lambda c: np.pad(c, (0, width - len(c)))
    return pad(base), np.stack([pad(c) for c in cols], axis=1)


def error_polynomial(k: float, gains, ts: float) -> np.ndarray:
    """Monic error polynomial, descending powers (``numpy.roots`` order), shape ``(p+2,)``."""
    gains = np.atleast_1d(np.asarray(gains, float))
    base, cols = _basis(len(gains), ts)
    return (base + cols @ np.concatenate([[k], gains]))[::-1]


def gains_from_roots(roots, ts: float) -> tuple[float, np.ndarray]:
    """``(k, [K1..Kp])`` whose error polynomial has exactly ``roots`` (``p = len(roots) - 1``).

    Roots must lie strictly inside the unit circle; complex roots must come in
    conjugate pairs so that the gains are real.
    """
    roots = np.atleast_1d(np.asarray(roots, complex))
    if roots.ndim != 1 or len(roots) < 1:
        raise ValueError("need at least one root")
    if not np.all(np.isfinite(roots)):
        raise ValueError(f"roots must be finite, got {roots}")
    if np.any(np.abs(roots) >= 1.0):
        raise ValueError(f"roots must lie inside the unit circle, got {roots}")
    if ts <= 0 or not np.isfinite(ts):
        raise ValueError(f"control period must be positive, got {ts}")
    target = np.poly(roots)[::-1]  # ascending, monic
    if np.max(np.abs(target.imag)) > 1e-12:
        raise ValueError(f"complex roots must come in conjugate pairs, got {roots}")
    p = len(roots) - 1
    base, cols = _basis(p, ts)
    solution = np.linalg.solve(cols[: p + 1], target.real[: p + 1] - base[: p + 1])
    return float(solution[0]), solution[1:]


def roots_from_gains(k: float, gains, ts: float) -> np.ndarray:
    """Roots of the error polynomial of ``(k, gains)``."""
    return np.roots(error_polynomial(k, gains, ts))


#: Paper B Table 1: the Monte Carlo minimum-cost gains ``(k, [K1..Kp])`` per number
#: of integrators p (C2: p = 1, C3: p = 2), read as printed.  Read literally they
#: place the error-polynomial roots at (0.970, 0.911) for C2 and (0.995, 0.977,
#: 0.908) for C3, all inside the unit circle.  C1 (p = 0) is not tuned by the
#: paper; it uses C2's k.
PAPER_B_TABLE1 = {0: (0.883, ()), 1: (0.883, (0.027,)), 2: (0.8827, (0.0269, 0.0011))}
