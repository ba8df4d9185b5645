"""Tytus feedback: high-gain state feedback through a chain of stages (paper A, sections 3-4).

The plant is written as a chain ``P = Pn(...P2(P1))``: the stage outputs
``x_i = P_i(x_{i-1})`` (``x_0 = u``, the control) are the "state variables".  A
reference generator turns the reference output ``y_o = x_on`` into the reference
stage outputs ``chi_o = [x_o1 ... x_on]`` through the inverse stages,
``x_o(i-1) = P_i^-1(x_oi)``, and the control is

    u = k * sum_i  s_i w_i e_i,        e_i = x_oi - x_i                  (paper A eq. 6)

with a high gain ``k`` (the paper uses 1000), weights ``w_i`` (the paper: all 1)
and ``s_i`` the sign of the high-frequency gain of ``P_i ... P_1``: the paper's
formula has no sign, which is only right when every such gain is positive.

Every loop is linear here: a stage transfer ``P_i(s)`` is a :class:`Rational`,
and the reference of loop ``i`` is ``x_oi = R_i(s) y_o`` with ``R_n = 1``,
``R_(i-1) = R_i / P_i``.  When every ``R_i`` is a polynomial in ``s`` (inverse
stages that only differentiate, e.g. an integrator), ``x_oi`` is a combination of
derivatives of ``y_o`` and any reference with a ``jet(t, order)`` works
(:class:`HeadingJet`, a guidance law's output).  Otherwise the reference must be
a :class:`HarmonicSignal`, whose image through a rational operator is exact.

The ship default (:func:`ship_chain`) is the chain ``delta -> r -> psi``:
``delta = -k ((r_o - r) + lambda (psi_o - psi))``, the minus because the rudder
of paper A's models turns the ship to negative yaw rate (``b_r < 0``), with an
optional roll-rate term ``p_o = 0``.  :func:`linear_loops` builds the loops of
any set of measured outputs of a linear plant ``(A, b)``, such as the paper's
literal equal-weight five-state version (:func:`canonical_states`), which is
unstable (see :mod:`mjship.experiments.paper_a.analysis`, ``design_check``).

Pure numpy: nothing here imports mujoco or mjship.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Mapping, Sequence

import numpy as np

#: Paper A's linear-model state order ``[v, r, p, phi, psi]``.
SHIP_STATES = ("v", "r", "p", "phi", "psi")


def _trim(p) -> np.ndarray:
    """Polynomial coefficients (highest power first) without leading zeros."""
    p = np.atleast_1d(np.asarray(p, float))
    scale = np.max(np.abs(p)) if p.size else 0.0
    nz = np.nonzero(np.abs(p) > 1e-12 * scale)[0]
    return p[nz[0] :] if len(nz) else np.zeros(1)


@dataclasses.dataclass(frozen=True)
class Rational:
    """A rational transfer function ``num(s) / den(s)`` (coefficients highest power first)."""

    num: tuple
    den: tuple

    def __post_init__(self):
        num, den = _trim(self.num), _trim(self.den)
        if not np.any(den):
            raise ValueError("a transfer function needs a non-zero denominator")
        object.__setattr__(self, "num", tuple(num / den[0]))
        object.__setattr__(self, "den", tuple(den / den[0]))

    def __call__(self, s):
        return np.polyval(self.num, s) / np.polyval(self.den, s)

    def __mul__(self, other: "Rational") -> "Rational":
        return Rational(np.polymul(self.num, other.num), np.polymul(self.den, other.den))

    def inverse(self) -> "Rational":
        if not np.any(self.num):
            raise ValueError("the zero operator has no inverse")
        return Rational(self.den, self.num)

    @property
    def is_polynomial(self) -> bool:
        return len(self.den) == 1

    @property
    def is_zero(self) -> bool:
        return not np.any(self.num)

    @property
    def relative_degree(self) -> int:
        return len(self.den) - len(self.num)

    @property
    def hf_gain(self) -> float:
        """High-frequency gain: ``lim s^rho P(s)`` as ``s -> inf``, ``rho`` the relative degree."""
        return float(self.num[0] / self.den[0])


ZERO = Rational((0.0,), (1.0,))
ONE = Rational((1.0,), (1.0,))
INTEGRATOR = Rational((1.0,), (1.0, 0.0))


# ------------------------------------------------------------------ references
class HarmonicSignal:
    """``y(t) = offset + sum_j amplitude_j cos(omega_j t + phase_j)``, exact under linear operators.

    Parameters
    ----------
    offset : constant part (e.g. [rad] for a heading).
    amplitudes, omegas, phases : (m,) cosine terms; ``omegas`` [rad/s] > 0.
    """

    def __init__(self, *, offset: float = 0.0, amplitudes=(), omegas=(), phases=None):
        self.offset = float(offset)
        self.omegas = np.atleast_1d(np.asarray(omegas, float))
        amplitudes = np.atleast_1d(np.asarray(amplitudes, float))
        phases = np.zeros_like(amplitudes) if phases is None else np.atleast_1d(np.asarray(phases, float))
        if not (len(amplitudes) == len(self.omegas) == len(phases)):
            raise ValueError("amplitudes, omegas and phases need the same length")
        if np.any(self.omegas <= 0) or not np.all(np.isfinite(self.omegas)):
            raise ValueError(f"omegas must be positive and finite, got {self.omegas}")
        self.phasors = amplitudes * np.exp(1j * phases)  # y = offset + Re sum c_j e^{i w_j t}

    @classmethod
    def _from_phasors(cls, offset, phasors, omegas) -> "HarmonicSignal":
        out = cls(offset=offset, amplitudes=np.abs(phasors), omegas=omegas, phases=np.angle(phasors))
        out.phasors = np.asarray(phasors, complex)
        return out

    def jet(self, t: float, order: int) -> np.ndarray:
        """``[y(t), y'(t), ..., y^(order)(t)]``, shape ``(order+1,)``."""
        m = np.arange(order + 1)[:, None]
        terms = self.phasors * (1j * self.omegas) ** m * np.exp(1j * self.omegas * t)
        out = np.real(terms.sum(axis=1))
        out[0] += self.offset
        return out

    def jet_floats(self, t: float, order: int) -> list[float]:
        """:meth:`jet` on Python floats (the single-vessel hot path), equal to round-off.

        ``Re(c (i w)^m e^(i w t)) = Re(c (i w)^m) cos(w t) - Im(c (i w)^m) sin(w t)``, the
        coefficients ``c (i w)^m`` formed once, by numpy, as :meth:`jet` forms them.
        """
        cache = self.__dict__.get("_jet_cache")
        if cache is None or cache[0] is not self.phasors or cache[1] is not self.omegas or cache[2] != order:
            coef = self.phasors * (1j * self.omegas) ** np.arange(order + 1)[:, None]
            terms = [(w, [(c.real, c.imag) for c in col]) for w, col in zip(self.omegas.tolist(), coef.T.tolist())]
            cache = self._jet_cache = (self.phasors, self.omegas, order, terms)
        out = [0.0] * (order + 1)
        for j, (w, coefs) in enumerate(cache[3]):
            wt = w * t
            c, s = math.cos(wt), math.sin(wt)
            for m, (re, im) in enumerate(coefs):
                value = re * c - im * s
                out[m] = value if j == 0 else out[m] + value
        out[0] += self.offset
        return out

    def value_floats(self, t: float) -> float:
        """``y(t)`` for one time on Python floats (:meth:`__call__`'s value to round-off)."""
        return self.jet_floats(t, 0)[0]

    def __call__(self, t):
        t = np.asarray(t, float)
        return self.offset + np.real(np.exp(1j * np.multiply.outer(t, self.omegas)) @ self.phasors)

    def through(self, op: Rational) -> "HarmonicSignal":
        """The forced (steady-state) image ``op(s) y`` of this signal."""
        offset = 0.0
        if self.offset != 0.0:
            if op.is_zero:
                offset = 0.0
            elif np.polyval(op.den, 0.0) == 0.0:
                raise ValueError("a constant offset through an operator with a pole at s = 0 is unbounded")
            else:
                offset = self.offset * float(op(0.0))
        return HarmonicSignal._from_phasors(offset, self.phasors * op(1j * self.omegas), self.omegas)

    def heading(self, t):
        """Heading reference ``psi_o(t)`` [rad]."""
        return self(t)

    def heading_rate(self, t):
        """``d psi_o / dt`` [rad/s]."""
        t = np.asarray(t, float)
        return np.real(np.exp(1j * np.multiply.outer(t, self.omegas)) @ (1j * self.omegas * self.phasors))

    def max_abs(self) -> float:
        """An upper bound of ``|y(t)|``: ``|offset| + sum |amplitude_j|`` (exact for one term)."""
        return abs(self.offset) + float(np.sum(np.abs(self.phasors)))


def cosine_heading(*, amplitude: float = 0.1, omega: float = 1.0, offset: float = 0.1) -> HarmonicSignal:
    """Paper A Fig. 7's ``psi_o(t) = -amplitude cos(omega t) + offset`` [rad], omega [rad/s].

    The paper's reference is ``amplitude = offset = 0.1 rad``, ``omega = 1 rad/s``;
    a smaller ``omega`` is the same reference slowed down in time (``t -> omega t``).
    """
    return HarmonicSignal(offset=offset, amplitudes=[-amplitude], omegas=[omega])


@dataclasses.dataclass(frozen=True)
class HeadingJet:
    """A reference known only now: ``[psi_o, dpsi_o/dt, ...]`` (e.g. from a guidance law)."""

    values: tuple

    def jet(self, t: float, order: int) -> np.ndarray:
        if order >= len(self.values):
            raise ValueError(f"this reference has {len(self.values) - 1} derivatives, {order} were needed")
        return np.asarray(self.values[: order + 1], float)


# ------------------------------------------------------------------ loops
@dataclasses.dataclass(frozen=True)
class Stage:
    """One stage ``x_i = P_i(x_{i-1})`` of a chain.

    Attributes
    ----------
    name : symbol of the stage output (``"r"``).
    measure : ``{state name: coefficient}``, ``x_i`` as a combination of measured states.
    transfer : ``P_i(s)`` from the previous stage output (from ``u`` for the first).
    angle : the output is an angle: its error is wrapped to ``(-pi, pi]``.
    """

    name: str
    measure: Mapping[str, float]
    transfer: Rational
    angle: bool = False


@dataclasses.dataclass(frozen=True)
class Loop:
    """One error term ``s w e = s w (x_o - x)`` of the control; ``x_o = reference(s) y_o``."""

    name: str
    measure: Mapping[str, float]
    reference: Rational
    sign: float
    weight: float = 1.0
    angle: bool = False


def chain_loops(stages: Sequence[Stage], weights: Sequence[float] | None = None) -> list[Loop]:
    """The loops of a chain: references by the inverse stages, signs from the HF gains.

    ``R_n = 1``, ``R_(i-1) = R_i P_i^-1``; ``s_i = sign(hf_gain(P_i ... P_1))``.
    """
    n = len(stages)
    if n == 0:
        raise ValueError("a chain needs at least one stage")
    weights = [1.0] * n if weights is None else list(weights)
    if len(weights) != n:
        raise ValueError(f"{n} stages need {n} weights, got {len(weights)}")
    refs = [ONE] * n
    for i in range(n - 1, 0, -1):
        refs[i - 1] = refs[i] * stages[i].transfer.inverse()
    loops, sign = [], 1.0
    for stage, ref, w in zip(stages, refs, weights):
        sign *= math.copysign(1.0, stage.transfer.hf_gain)
        loops.append(Loop(stage.name, dict(stage.measure), ref, sign, float(w), stage.angle))
    return loops


class TytusController:
    """``u = k sum_i s_i w_i (x_oi - x_i)``, the command ``[u, *extra_command]``.

    Parameters
    ----------
    loops : the error terms (:func:`chain_loops`, :func:`linear_loops`).
    k : the high gain [units of u per unit of error].
    period : control period Ts [s].
    state_names : names of the measured state vector's entries, shape ``(ns,)``.
    aliases : ``{symbol: state name}`` where the plant names a loop's symbol
        differently (e.g. ``{"psi": "yaw"}``).
    extra_command : commands appended after ``u`` for the plant's other actuators
        (e.g. a constant shaft speed).
    name : label for logs and plots.

    The state may carry a batch dimension: ``(ns,)`` or ``(m, ns)``.  The reference
    is a :class:`HarmonicSignal`, or anything with ``jet(t, order)`` when every loop
    reference is a polynomial operator.
    """

    def __init__(
        self,
        loops: Sequence[Loop],
        *,
        k: float,
        period: float,
        state_names: Sequence[str] = SHIP_STATES,
        aliases: Mapping[str, str] | None = None,
        extra_command: Sequence[float] = (),
        name: str = "tytus",
    ):
        if not (math.isfinite(k) and k > 0):
            raise ValueError(f"k must be positive and finite, got {k}")
        if not (math.isfinite(period) and period > 0):
            raise ValueError(f"period must be positive, got {period}")
        self.loops = list(loops)
        self.k, self.period, self.name = float(k), float(period), name
        self.state_names = tuple(state_names)
        self.aliases = dict(aliases or {})
        self.measure = np.array([measure_vector(lp.measure, self.state_names, self.aliases) for lp in self.loops])
        self.gains = np.array([lp.sign * lp.weight for lp in self.loops])  # s_i w_i
        self.angle = np.array([lp.angle for lp in self.loops])
        self.extra_command = np.asarray(extra_command, float)
        live = [lp.reference for lp in self.loops if not lp.reference.is_zero]
        self.jet_mode = all(r.is_polynomial for r in live)
        self.order = max((len(r.num) - 1 for r in live), default=0)
        # jet mode: x_o = J @ [y, y', ..., y^(order)]
        self.jet_matrix = np.zeros((len(self.loops), self.order + 1))
        for i, lp in enumerate(self.loops):
            if lp.reference.is_polynomial and not lp.reference.is_zero:
                c = np.asarray(lp.reference.num) / lp.reference.den[0]
                self.jet_matrix[i, : len(c)] = c[::-1]
        self._images: tuple | None = None
        # plain-float copies for the single-vessel call (numpy on scalars costs microseconds):
        # per loop (state index or None, measure row, jet index or None, jet row, s_i w_i, angle)
        self._float_loops = [
            (*_pick(row), *_pick(jet_row), gain, angle)
            for row, jet_row, gain, angle in zip(
                self.measure.tolist(), self.jet_matrix.tolist(), self.gains.tolist(), self.angle.tolist()
            )
        ]
        self._extra_floats = self.extra_command.tolist()
        one_hot = all(j is not None and (m is not None or not jr) for j, _, m, jr, _, _ in self._float_loops)
        self._picks = [(j, m, g, a) for j, _, m, _, g, a in self._float_loops] if one_hot and self.jet_mode else None

    def reset(self) -> None:
        """The controller is static; only the cached reference images are dropped."""
        self._images = None

    def feedback_row(self, state_names: Sequence[str] = SHIP_STATES) -> np.ndarray:
        """``K`` with ``u = -K x + (reference terms)``, ``x`` the loop symbols ``state_names`` (no aliases)."""
        rows = np.array([measure_vector(lp.measure, state_names) for lp in self.loops])
        return self.k * self.gains @ rows

    def reference_outputs(self, t: float, reference) -> np.ndarray:
        """``chi_o(t)``, the reference stage outputs, shape ``(n_loops,)``."""
        if self.jet_mode:
            return self.jet_matrix @ reference.jet(t, self.order)
        if not isinstance(reference, HarmonicSignal):
            raise TypeError("loops with rational reference operators need a HarmonicSignal reference")
        if self._images is None or self._images[0] is not reference:
            self._images = (
                reference,
                [None if lp.reference.is_zero else reference.through(lp.reference) for lp in self.loops],
            )
        return np.array([0.0 if im is None else float(im(t)) for im in self._images[1]])

    def __call__(self, t: float, state, reference) -> np.ndarray:
        if type(state) is list:
            return self.call_floats(t, state, reference)
        state = np.asarray(state, float)
        x = state @ self.measure.T  # (..., n_loops)
        e = self.reference_outputs(t, reference) - x
        e = np.where(self.angle, np.remainder(e + math.pi, 2 * math.pi) - math.pi, e)
        u = self.k * (e @ self.gains)
        extra = np.broadcast_to(self.extra_command, u.shape + self.extra_command.shape)
        return np.concatenate([np.asarray(u)[..., None], extra], axis=-1)

    #: simulate may hand this controller its measured state as a list of floats
    float_state = True

    def call_floats(self, t: float, state: list, reference, jet=None) -> list[float]:
        """:meth:`__call__` for one vessel on Python floats: the command as a list.

        ``state`` is a list of floats; ``jet``, when given, is ``[y_o, y_o', ...]`` in
        place of the reference's (a guidance law's output).  The same operations as
        the numpy path, in the same order, save that numpy forms the loop sum
        ``e @ (s w)`` and the reference's complex products with fused multiply-adds
        where the CPU has them: equal to round-off (``tests/controllers/test_fast_paths.py``).
        """
        if jet is None:
            if not self.jet_mode:
                return self._images_call(t, state, reference)
            if type(reference) is HeadingJet:
                jet = reference.values
            elif isinstance(reference, HarmonicSignal):
                jet = reference.jet_floats(t, self.order)
            else:
                jet = reference.jet(t, self.order).tolist()
        if len(jet) <= self.order:
            raise ValueError(f"this reference has {len(jet) - 1} derivatives, {self.order} were needed")
        total, pi = 0.0, math.pi
        picks = self._picks
        if picks is not None:  # every loop one measured state and one reference derivative (or none)
            for j, m, gain, angle in picks:
                e = (jet[m] if m is not None else 0.0) - state[j]
                if angle:
                    e = (e + pi) % _TWO_PI - pi
                total += e * gain  # from 0.0, as BLAS's dot (0.0 + -0.0 is 0.0)
            return [self.k * total, *self._extra_floats]
        for j, row, m, jet_row, gain, angle in self._float_loops:
            e = (jet[m] if m is not None else _dot(jet_row, jet)) - (state[j] if j is not None else _dot(row, state))
            if angle:
                e = (e + pi) % _TWO_PI - pi
            total += e * gain
        return [self.k * total, *self._extra_floats]

    def _images_call(self, t: float, state: list, reference) -> list[float]:
        """:meth:`call_floats` for loops with rational reference operators (images of a harmonic reference)."""
        total = 0.0
        for (j, row, _, _, gain, angle), x_o in zip(self._float_loops, self._image_floats(t, reference)):
            e = x_o - (state[j] if j is not None else _dot(row, state))
            if angle:
                e = (e + math.pi) % _TWO_PI - math.pi
            total += e * gain
        return [self.k * total, *self._extra_floats]

    def _image_floats(self, t: float, reference) -> list[float]:
        """``chi_o(t)`` of the rational-operator loops on floats (:meth:`reference_outputs`)."""
        if self._images is None or self._images[0] is not reference:
            self.reference_outputs(0.0, reference)  # checks the reference, caches its images
        return [0.0 if im is None else im.value_floats(t) for im in self._images[1]]


_TWO_PI = 2 * math.pi


def _pick(row: list) -> tuple:
    """``(j, None)`` for a row that picks entry ``j`` (a single 1), else ``(None, [(j, c) ...])``."""
    live = [(j, c) for j, c in enumerate(row) if c != 0.0]
    return (live[0][0], None) if len(live) == 1 and live[0][1] == 1.0 else (None, live)


def _dot(row, values) -> float:
    """``c @ values`` for the sparse row ``[(j, c) ...]`` (0 for an empty one)."""
    total = 0.0
    for j, c in row:
        total += c * values[j]
    return total


def measure_vector(
    measure: Mapping[str, float], state_names: Sequence[str], aliases: Mapping[str, str] | None = None
) -> np.ndarray:
    """The row ``c`` with ``x_i = c @ state``; ``aliases`` maps symbols to state names."""
    names = tuple(state_names)
    row = np.zeros(len(names))
    for symbol, coef in measure.items():
        name = (aliases or {}).get(symbol, symbol)
        if name not in names:
            raise ValueError(f"measured state {name!r} is not among {names}")
        row[names.index(name)] += coef
    return row


# ------------------------------------------------------------ linear plants
def output_transfer(A, b, c) -> Rational:
    """``c (sI - A)^-1 b`` via ``c adj(sI - A) b = det(sI - A + b c) - det(sI - A)``."""
    A, b, c = np.asarray(A, float), np.asarray(b, float), np.asarray(c, float)
    den, closed = np.poly(A), np.poly(A - np.outer(b, c))
    num = closed - den
    # the difference cancels: what is left below the round-off of its terms is zero
    num[np.abs(num) < 1e3 * np.finfo(float).eps * max(np.max(np.abs(closed)), np.max(np.abs(den)))] = 0.0
    return Rational(num, den)


def reduce(r: Rational, *, tol: float = 1e-7) -> Rational:
    """Cancel the common roots of numerator and denominator (``|z - p| < tol (1 + |p|)``)."""
    zeros, poles = list(np.roots(r.num)), list(np.roots(r.den))
    gain = r.num[0] / r.den[0]
    for z in list(zeros):
        if not poles:
            break
        d = np.abs(np.asarray(poles) - z)
        j = int(np.argmin(d))
        if d[j] < tol * (1 + abs(poles[j])):
            zeros.remove(z)
            poles.pop(j)
    return Rational(gain * np.real(np.poly(zeros)) if zeros else [gain], np.real(np.poly(poles)) if poles else [1.0])


def linear_loops(
    A,
    b,
    outputs: Sequence[Mapping[str, float]],
    y: Mapping[str, float],
    *,
    names: Sequence[str] | None = None,
    weights: Sequence[float] | None = None,
    angles: Sequence[bool] | None = None,
    state_names: Sequence[str] = SHIP_STATES,
) -> list[Loop]:
    """Loops for the outputs ``x_i = c_i x`` of ``x_dot = A x + b u`` tracking ``y_o`` (``y = c_y x``).

    ``x_oi = (T_i / T_y)(s) y_o`` with ``T_i = c_i (sI - A)^-1 b``: the chain's
    inverse stages composed; ``s_i = sign(hf_gain(T_i))``.
    """
    n = len(outputs)
    names = [f"x{i + 1}" for i in range(n)] if names is None else list(names)
    weights = [1.0] * n if weights is None else list(weights)
    angles = [False] * n if angles is None else list(angles)
    t_y = output_transfer(A, b, measure_vector(y, state_names))
    loops = []
    for name, m, w, ang in zip(names, outputs, weights, angles):
        t_i = output_transfer(A, b, measure_vector(m, state_names))
        ref = reduce(Rational(np.polymul(t_i.num, t_y.den), np.polymul(t_i.den, t_y.num)))
        loops.append(Loop(name, dict(m), ref, math.copysign(1.0, t_i.hf_gain), float(w), ang))
    return loops


def canonical_states(A, b, state_names: Sequence[str] = SHIP_STATES) -> list[dict[str, float]]:
    """The controllable-canonical coordinates ``[w, w', ..., w^(n-1)]`` of paper A eq. (22)-(23).

    ``w = delta / det(sI - A)``: each ``w^(j) = t A^j x`` with ``t`` the last row of
    the inverse controllability matrix.  Returns one ``measure`` per coordinate.
    """
    A, b = np.asarray(A, float), np.asarray(b, float)
    n = len(b)
    ctrb = np.column_stack([np.linalg.matrix_power(A, i) @ b for i in range(n)])
    t = np.linalg.solve(ctrb.T, np.eye(n)[-1])
    rows = [t @ np.linalg.matrix_power(A, j) for j in range(n)]
    return [dict(zip(state_names, row)) for row in rows]


def ship_chain(
    *,
    k: float = 1000.0,
    lam: float = 1.0,
    rudder_sign: float = -1.0,
    roll_weight: float = 0.0,
    roll_sign: float | None = None,
    period: float,
    state_names: Sequence[str] = SHIP_STATES,
    aliases: Mapping[str, str] | None = None,
    extra_command: Sequence[float] = (),
    name: str = "tytus-chain",
) -> TytusController:
    """The ship default, the chain ``delta -> r -> psi`` (``P1`` rudder-to-yaw-rate, ``P2 = 1/s``).

    ``delta = k rudder_sign ((r_o - r) + lam (psi_o - psi)) + k roll_sign roll_weight (0 - p)``,
    ``r_o = dpsi_o/dt``.  ``rudder_sign`` is the sign of the rudder's high-frequency
    yaw-rate gain (paper A's models: ``b_r < 0`` -> -1); ``roll_sign`` defaults to it
    (paper A: ``b_p < 0`` too).  Only the sign of ``P1`` enters the control, so the
    stage is stood for by ``rudder_sign / s``.
    """
    if rudder_sign not in (-1.0, 1.0, -1, 1):
        raise ValueError(f"rudder_sign must be +1 or -1, got {rudder_sign}")
    stages = [
        Stage("r", {"r": 1.0}, Rational((float(rudder_sign),), (1.0, 0.0))),
        Stage("psi", {"psi": 1.0}, INTEGRATOR, angle=True),
    ]
    loops = chain_loops(stages, [1.0, lam])
    if roll_weight:
        sign = float(rudder_sign if roll_sign is None else roll_sign)
        loops.append(Loop("p", {"p": 1.0}, ZERO, sign, float(roll_weight)))
    return TytusController(
        loops, k=k, period=period, state_names=state_names, aliases=aliases, extra_command=extra_command, name=name
    )


def paper_five_state(
    A,
    b,
    *,
    k: float = 1000.0,
    period: float,
    state_names: Sequence[str] = SHIP_STATES,
    aliases: Mapping[str, str] | None = None,
    heading: str = "psi",
    physical: bool = False,
    name: str | None = None,
) -> TytusController:
    """Paper A's literal version: equal weights on five states, ``u = k sum e_i``.

    ``physical=False`` uses the canonical states ``u, u', ..., u''''`` of eqs. (22)-(23)
    (the paper's Figs. 4-6); ``True`` the physical ``[v, r, p, phi, psi]``.  The
    paper's sum has no sign: every ``s_i`` is +1 here, as printed.  Both loops are
    unstable at high gain (``mjship.experiments.paper_a.analysis.design_check``).
    """
    model_names = SHIP_STATES
    if physical:
        outputs = [{s: 1.0} for s in model_names]
        names = list(model_names)
    else:
        outputs = canonical_states(A, b, model_names)
        names = ["u", "u'", "u''", "u'''", "u''''"]
    loops = linear_loops(A, b, outputs, {heading: 1.0}, names=names, state_names=model_names)
    loops = [dataclasses.replace(lp, sign=1.0) for lp in loops]
    return TytusController(
        loops,
        k=k,
        period=period,
        state_names=state_names,
        aliases=aliases,
        name=name or ("paper-5-physical" if physical else "paper-5-canonical"),
    )
