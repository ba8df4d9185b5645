"""Linear analysis of paper A's plants and of Tytus loops on them.

For a linear plant ``x_dot = A x + b delta`` (paper A's A1/A2,
:mod:`mjship.vessels.linear.models`): eigenvalues, transfer functions to each state at
full precision (``scipy.signal``), controllability, and why paper A's printed
eq. (20) is wrong (:func:`eq20_check`).  :func:`design_check` reports, for a
:class:`mjship.controllers.tytus.TytusController` on such a plant, the closed-loop poles
and Theorem 2's per-stage condition ``inf_{Re s >= 0} |1/k + s_i P_i(s)|``, and
warns when the loop is unstable.  :func:`simulate_linear` is the exact
zero-order-hold simulation of a controller on the plant (an independent check of
the MuJoCo linear plant), :func:`fit_poles` recovers continuous poles from a
sampled response.
"""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np
import scipy.linalg
import scipy.optimize
import scipy.signal

from mjship.controllers.tytus import SHIP_STATES, Rational, measure_vector, reduce

#: Paper A eq. (20) as printed: psi/delta of A1 with coefficients rounded to 4 decimals.
EQ20_NUM = (-0.005, -0.0003, -0.0001, 0.0)
EQ20_DEN = (1.0, 0.2585, 0.0274, 0.0059, -0.0001, 0.0)


class UnstableLoopWarning(UserWarning):
    """A designed closed loop has a pole in the closed right half-plane."""


def eigenvalues(A) -> np.ndarray:
    """Eigenvalues of ``A`` [1/s], sorted by real part, shape ``(n,)``."""
    ev = np.linalg.eigvals(np.asarray(A, float))
    return ev[np.lexsort((ev.imag, ev.real))]


def markov_transfer(A, b, c) -> Rational:
    """``c (sI - A)^-1 b = n(s) / a(s)`` with ``n`` from the Markov parameters ``c A^i b``:
    ``n_(i+1) = sum_j a_j c A^(i-j) b`` (``a = det(sI - A)``).  A coefficient below its own round-off
    bound (``1e3 eps sum_j |a_j| |c| |A^(i-j) b|``) is zero: the canonical rows of paper A's
    five-state loops make most of them vanish exactly, and ``ss2tf``'s difference of two
    characteristic polynomials left junk there (1e-12 against 1) that became spurious poles at
    +2.8e11 1/s of the stage transfers.
    """
    A, b, c = np.asarray(A, float), np.asarray(b, float), np.asarray(c, float)
    n = len(b)
    a = np.poly(A)
    markov, scale, v = [], [], b
    for _ in range(n):
        markov.append(float(c @ v))
        scale.append(float(np.linalg.norm(c) * np.linalg.norm(v)))
        v = A @ v
    num = np.array([sum(a[j] * markov[i - j] for j in range(i + 1)) for i in range(n)])
    bound = np.array([sum(abs(a[j]) * scale[i - j] for j in range(i + 1)) for i in range(n)])
    num[np.abs(num) <= 1e3 * np.finfo(float).eps * bound] = 0.0
    return Rational(num, a)


def closed_loop_poles(A, b, K) -> np.ndarray:
    """Poles [1/s] of ``x_dot = (A - b K) x``, sorted by real part, shape ``(n,)``.

    The roots of ``det(sI - A + b K) = a(s) + K adj(sI - A) b``, with ``a(s) = det(sI - A)``
    and the numerator from the Markov parameters ``K A^i b`` (the same identity
    ``n_(i+1) = sum_j a_j K A^(i-j) b`` as the transfer functions'), not ``eig(A - b K)``.
    At paper A's high gains (``|K|`` up to 4e9 on the five-state loops) ``eig`` is
    ill-conditioned: Bauer-Fike bounds its error by ``cond(V) eps |b K|`` (cond(V) ~ 1e5 here:
    up to 1e-1), and it moved a pole by 2.9e-3 between LAPACK builds, where this route
    stays within 1e-8 of the closed form ``a(s) + k (1 + s + ... + s^4)`` of the canonical loop.
    """
    A, b, K = np.asarray(A, float), np.asarray(b, float), np.asarray(K, float)
    n = len(b)
    a = np.poly(A)
    markov, v = [], b
    for _ in range(n):
        markov.append(float(K @ v))
        v = A @ v
    num = [sum(a[j] * markov[i - j] for j in range(i + 1)) for i in range(n)]
    ev = np.roots(a + np.concatenate([[0.0], num]))
    return ev[np.lexsort((ev.imag, ev.real))]


def transfer_functions(A, b, outputs=SHIP_STATES) -> dict[str, Rational]:
    """``x_i(s) / delta(s)`` for every state named in ``outputs``, at full precision.

    ``scipy.signal.ss2tf`` on ``(A, b, e_i)``, then the pole-zero cancellations of
    the non-minimal realisation removed (e.g. the heading integrator in ``r/delta``).
    """
    A, b = np.asarray(A, float), np.asarray(b, float)
    out = {}
    for name in outputs:
        c = measure_vector({name: 1.0}, SHIP_STATES)[None, :]
        num, den = scipy.signal.ss2tf(A, b[:, None], c, np.zeros((1, 1)))
        out[name] = reduce(Rational(num[0], den))
    return out


def zpk(tf: Rational) -> tuple[np.ndarray, np.ndarray, float]:
    """Zeros, poles and gain of a transfer function (``scipy.signal.tf2zpk``)."""
    z, p, k = scipy.signal.tf2zpk(tf.num, tf.den)
    return z, p, float(k)


def controllability(A, b) -> tuple[int, np.ndarray]:
    """Rank of ``[b, Ab, ..., A^(n-1) b]`` and its singular values (descending)."""
    A, b = np.asarray(A, float), np.asarray(b, float)
    ctrb = np.column_stack([np.linalg.matrix_power(A, i) @ b for i in range(len(b))])
    return int(np.linalg.matrix_rank(ctrb)), np.linalg.svd(ctrb, compute_uv=False)


def eq20_check(A, b) -> dict:
    """Paper A eq. (20) against A1's heading transfer function at full precision.

    Returns the full-precision and printed numerators/denominators, the poles of
    each after cancelling common roots, and whether the printed one lost the
    heading integrator (its numerator ends in ``... s``, which cancels the ``s``
    of the denominator).
    """
    full = transfer_functions(A, b, ("psi",))["psi"]
    printed = Rational(EQ20_NUM, EQ20_DEN)
    printed_reduced = reduce(printed)
    return {
        "full": full,
        "printed": printed,
        "printed_reduced": printed_reduced,
        "full_poles": np.sort(np.roots(full.den)),
        "printed_poles": np.sort(np.roots(printed_reduced.den)),
        "integrator_lost": not np.any(np.isclose(np.roots(printed_reduced.den), 0.0, atol=1e-9)),
        "full_unstable_pole": float(np.max(np.roots(full.den).real)),
        "printed_unstable_pole": float(np.max(np.roots(printed_reduced.den).real)),
    }


# ------------------------------------------------------------ design check
@dataclasses.dataclass
class StageCheck:
    """Theorem 2 on one stage: ``inf_{Re s >= 0} |1/k + s_i P_i(s)|`` (0 when it fails)."""

    name: str
    transfer: Rational  # P_i = T_i / T_(i-1), from the previous stage output
    sign: float  # sign of P_i's high-frequency gain
    infimum: float
    holds: bool
    #: The largest real part of a zero of ``1/k + s_i P_i`` (the roots of ``den + k s_i num``; -inf: none):
    #: the verdict's margin.  It holds iff this is < 0, and a verdict is decided only when it is far from 0
    #: compared with round-off (``|Re| > 1e-9`` here, against ~1e-12 rounding of the polynomial roots).
    rightmost_zero: float = -np.inf

    @property
    def verdict(self) -> str:
        """``"ok"``/``"fails"`` with its margin, e.g. ``"ok: zeros at Re <= -0.053"``."""
        z = self.rightmost_zero
        if abs(z) <= 1e-9:
            return f"undecided: a zero at Re = {z:.1e}, within round-off of the axis"
        where = "no zeros" if z == -np.inf else f"zeros at Re <= {z:.3g}"
        return f"ok: {where}" if self.holds else f"fails: a zero at Re = {z:+.3g}"


@dataclasses.dataclass
class DesignCheck:
    """Closed-loop poles of ``u = -K x + ...`` and the per-stage Theorem 2 conditions."""

    k: float
    poles: np.ndarray
    stages: list[StageCheck]

    @property
    def stable(self) -> bool:
        return bool(np.all(self.poles.real < 0))

    @property
    def max_real_pole(self) -> float:
        return float(np.max(self.poles.real))

    def lines(self) -> list[str]:
        out = [
            f"k = {self.k:g}: closed-loop poles " + ", ".join(_fmt(p) for p in self.poles),
            f"loop {'stable' if self.stable else 'UNSTABLE'} (max Re = {self.max_real_pole:+.4g} 1/s)",
        ]
        for st in self.stages:
            out.append(f"  stage {st.name}: inf |1/k + s P(s)| = {st.infimum:.4g} ({'holds' if st.holds else 'fails'})")
        return out


def _fmt(p: complex) -> str:
    return f"{p.real:.4g}" if abs(p.imag) < 1e-12 else f"{p.real:.4g}{p.imag:+.4g}j"


def rightmost_zero(P: Rational, k: float, sign: float = 1.0) -> float:
    """The largest real part of a zero of ``1/k + sign P(s)``: of a root of ``den + k sign num`` (``P``
    reduced, so a common factor of ``num`` and ``den`` is no zero); ``-inf`` where there is none."""
    closed = np.polyadd(np.asarray(P.den), k * sign * np.asarray(P.num))
    if len(np.trim_zeros(closed, "f")) <= 1:
        return -np.inf
    return float(np.roots(closed).real.max())


def theorem2_infimum(P: Rational, k: float, sign: float = 1.0) -> float:
    """``inf_{Re s >= 0} |1/k + sign P(s)|``.

    ``f = 1/k + sign P`` is meromorphic; if it has no zero in the closed right
    half-plane, ``1/f`` is analytic there and, by the maximum modulus principle,
    the infimum is taken on the imaginary axis (or at infinity).  Zeros of ``f``
    are the roots of ``den + k sign num``.
    """
    if rightmost_zero(P, k, sign) >= -1e-12:
        return 0.0

    def mag(logw):
        return abs(1.0 / k + sign * P(1j * 10.0**logw))

    grid = np.linspace(-6, 6, 2401)
    vals = np.array([mag(w) for w in grid])
    i = int(np.argmin(vals))
    best = vals[i]
    lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, len(grid) - 1)]
    res = scipy.optimize.minimize_scalar(mag, bounds=(lo, hi), method="bounded", options={"xatol": 1e-10})
    best = min(best, float(res.fun), abs(1.0 / k + sign * P(0.0)) if np.polyval(P.den, 0.0) != 0 else np.inf)
    if P.relative_degree >= 0:  # the value at s -> infinity
        best = min(best, abs(1.0 / k + sign * (P.hf_gain if P.relative_degree == 0 else 0.0)))
    return float(best)


def design_check(A, b, controller, *, state_names=SHIP_STATES, warn: bool = True) -> DesignCheck:
    """Closed-loop poles of ``controller`` on ``x_dot = A x + b u`` and Theorem 2 per stage.

    The stage transfers are ``P_i = T_i / T_(i-1)``, ``T_i = c_i (sI - A)^-1 b`` the
    transfer from ``u`` to loop ``i``'s output (``T_0 = 1``), signed by their
    high-frequency gain.  Loops with a zero reference (``p_o = 0``) are regulated
    outputs, not chain stages, and get no Theorem 2 line.  Warns
    (:class:`UnstableLoopWarning`) when a closed-loop pole has ``Re >= 0``.
    """
    A, b = np.asarray(A, float), np.asarray(b, float)
    K = controller.feedback_row(state_names)
    poles = closed_loop_poles(A, b, K)
    stages, previous = [], Rational((1.0,), (1.0,))
    for loop in controller.loops:
        if loop.reference.is_zero:
            continue
        t_i = reduce(markov_transfer(A, b, measure_vector(loop.measure, state_names)))
        P = reduce(Rational(np.polymul(t_i.num, previous.den), np.polymul(t_i.den, previous.num)))
        sign = float(np.sign(P.hf_gain)) or 1.0
        inf = theorem2_infimum(P, controller.k, sign)
        stages.append(StageCheck(loop.name, P, sign, inf, inf > 0, rightmost_zero(P, controller.k, sign)))
        previous = t_i
    check = DesignCheck(controller.k, poles, stages)
    if warn and not check.stable:
        warnings.warn(
            f"{getattr(controller, 'name', 'controller')}: closed loop unstable, pole at "
            f"{_fmt(poles[np.argmax(poles.real)])} 1/s",
            UnstableLoopWarning,
            stacklevel=2,
        )
    return check


# ------------------------------------------------------------ simulation
def simulate_linear(
    A,
    b,
    controller,
    reference,
    *,
    duration: float,
    period: float,
    x0=None,
    state_names=SHIP_STATES,
    rudder=None,
    substeps: int = 1,
):
    """Exact zero-order-hold simulation of ``controller`` on ``x_dot = A x + b delta``.

    The controller is called every ``period``; the plant advances exactly,
    ``x+ = Phi x + Gamma delta`` (``Phi = e^{A h}``), over ``substeps`` steps of
    ``h = period / substeps`` with the rudder held over each.  Without ``rudder`` the
    rudder is at the demand; otherwise ``rudder(demand, delta, h) -> delta`` steps a
    steering machine after each substep (the hull sees the rudder at the step's start).
    Returns ``t (n+1,)``, ``x (n+1, 5)``, the demand and the rudder at the samples ``(n+1,)``.
    """
    A, b = np.asarray(A, float), np.asarray(b, float)
    n = int(round(duration / period))
    ns = len(b)
    h = period / substeps
    M = scipy.linalg.expm(np.block([[A, b[:, None]], [np.zeros((1, ns + 1))]]) * h)
    Phi, Gamma = M[:ns, :ns], M[:ns, ns]
    idx = [state_names.index(s) for s in SHIP_STATES]
    t = np.arange(n + 1) * period
    x = np.zeros((n + 1, ns))
    x[0] = 0.0 if x0 is None else x0
    demand, applied = np.zeros(n + 1), np.zeros(n + 1)
    controller.reset()
    delta, xi = 0.0, x[0].copy()
    state = np.zeros(len(state_names))
    for i in range(n):
        state[idx] = xi
        demand[i] = float(controller(t[i], state, reference)[0])
        if rudder is None:
            delta = demand[i]
        applied[i] = delta
        for _ in range(substeps):
            xi = Phi @ xi + Gamma * delta
            if rudder is not None:
                delta = rudder(demand[i], delta, h)
        x[i + 1] = xi
    demand[-1], applied[-1] = demand[-2], applied[-2]
    return t, x, demand, applied


def ideal_state(A, b, reference, t: float = 0.0, *, output: int = 4) -> np.ndarray:
    """The forced open-loop state whose ``output`` follows the harmonic ``reference`` exactly.

    Each phasor ``c`` at ``omega`` needs the rudder phasor ``c / G(j omega)``,
    ``G = e_out (j omega I - A)^-1 b``; the state is ``(j omega I - A)^-1 b`` times it.
    A constant offset is carried by the heading (a free integrator), shape ``(n,)``.
    """
    A, b = np.asarray(A, float), np.asarray(b, float)
    x = np.zeros(len(b))
    x[output] = reference.offset
    for c, w in zip(reference.phasors, reference.omegas):
        g = np.linalg.solve(1j * w * np.eye(len(b)) - A, b)
        x += np.real(g * (c / g[output]) * np.exp(1j * w * t))
    return x


def fit_poles(x: np.ndarray, h: float) -> np.ndarray:
    """Continuous poles of a linear autonomous response sampled every ``h`` seconds.

    Least squares ``X1 = Phi X0`` over all samples (rows of ``x``, or several runs
    stacked as ``(runs, n, ns)``), then ``log(eig Phi) / h``.
    """
    x = np.asarray(x, float)
    runs = x if x.ndim == 3 else x[None]
    X0 = np.concatenate([r[:-1] for r in runs]).T
    X1 = np.concatenate([r[1:] for r in runs]).T
    Phi = X1 @ np.linalg.pinv(X0)
    ev = np.log(np.linalg.eigvals(Phi).astype(complex)) / h
    return ev[np.lexsort((ev.imag, ev.real))]
