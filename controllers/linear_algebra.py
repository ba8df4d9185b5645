"""Linear-algebra trajectory-tracking controller with p integral actions (paper B).

C1 (p = 0) is Serrano et al.'s controller (paper B section 2, eqs. 3-10); C2 (p = 1)
and C3 (p = 2) add integral actions (section 3, eqs. 14-25); any p works.

For each tracked variable ``w`` the controller asks the Euler-discretised model
to reach ``w_{n+1} = w_ref,{n+1} - k e_n + sum_j Kj Uj_{n+1}`` with
``e_n = w_ref,n - w_n``.  Writing ``Dw`` for ``w_{n+1} - w_n``:

    a = Dy/Ts - v cos psi,   b = Dx/Ts + v sin psi
    psi_ez = atan(a / b)                                    (eq. 6)
    u_ez   = a sin psi_ez + b cos psi_ez                    (eq. 7)
    r_ez   = (psi_ez,{n+1} - k (psi_ez,n - psi_n) - psi_n) / Ts     (eq. 8)
    Tu = m11 [ (u_ez,{n+1} - k (u_ez,n - u_n) - u_n)/Ts - (m22/m11) v r + (d11/m11) u ]
    Tr = m33 [ (r_ez,{n+1} - k (r_ez,n - r_n) - r_n)/Ts - ((m11-m22)/m33) u v + (d33/m33) r ]

``w_ez,{n+1}`` comes from a Taylor extrapolation of order 0, 1 or 2 (Remark 1).

Choices the paper leaves open, all explicit options here:

* ``heading="atan"`` is the paper's form (``u_ez`` may be negative: the ship backs
  up); ``"atan2"`` keeps ``u_ez >= 0`` and turns the ship instead.  Either way
  ``psi_ez`` is unwrapped to the branch nearest the measured heading.
* ``integral_on="position"`` integrates the x and y errors only (the placement
  that converges); ``"all"`` also integrates psi, u and r.
* ``anti_windup=False`` reproduces the paper; ``True`` freezes the integrators
  while the previous command was saturated (conditional integration).
"""

from __future__ import annotations

import copy
import math
from types import SimpleNamespace

import numpy as np

from .gains import gains_from_roots

_sin, _cos, _atan2, _floor = math.sin, math.cos, math.atan2, math.floor  # the float path's
_SCALAR_OPS = SimpleNamespace(sin=math.sin, cos=math.cos, atan2=math.atan2, floor=math.floor)
_ARRAY_OPS = SimpleNamespace(sin=np.sin, cos=np.cos, atan2=np.arctan2, floor=np.floor)

_CHANNELS = {"position": ("x", "y"), "all": ("x", "y", "psi", "u", "r")}
_HEADING_PERIOD = {"atan": math.pi, "atan2": 2.0 * math.pi}

# Taylor extrapolation w_{n+1} from [w_n, w_{n-1}, w_{n-2}] (Remark 1).
_TAYLOR = ((1.0,), (2.0, -1.0), (3.0, -3.0, 1.0))


class LinearAlgebraController:
    """Paper B's controller C_{p+1}: C1 for ``p = 0``, C2 for 1, C3 for 2, and so on.

    Parameters
    ----------
    params : nominal model (``m11, m22, m33`` [kg, kg, kg m^2], ``d11, d22, d33``).
    period : control period Ts [s].
    roots : (p+1,) desired error-polynomial roots inside the unit circle; or give
        ``k`` and ``integral_gains`` directly.  A batch of controllers takes
        roots of shape ``(p+1, n)``.
    taylor_order : 0, 1 or 2, the extrapolation of the sacrificed variables.
    heading : ``"atan"`` (paper) or ``"atan2"`` (forward only).
    integral_on : ``"position"`` (x, y) or ``"all"`` (x, y, psi, u, r).
    anti_windup : freeze the integrators while the command saturates.
    limits : (2,) actuator limits ``(Tu_max [N], Tr_max [N m])``, for anti-windup
        and for reporting saturation.
    """

    def __init__(
        self,
        *,
        params,
        period: float,
        roots=None,
        k=None,
        integral_gains=(),
        taylor_order: int = 1,
        heading: str = "atan",
        integral_on: str = "position",
        anti_windup: bool = False,
        limits=(np.inf, np.inf),
    ):
        if not (period > 0 and math.isfinite(period)):
            raise ValueError(f"control period must be positive and finite, got {period!r}")
        if taylor_order not in (0, 1, 2):
            raise ValueError(f"taylor_order must be 0, 1 or 2, got {taylor_order!r}")
        if heading not in _HEADING_PERIOD:
            raise ValueError(f"heading must be one of {sorted(_HEADING_PERIOD)}, got {heading!r}")
        if integral_on not in _CHANNELS:
            raise ValueError(f"integral_on must be one of {sorted(_CHANNELS)}, got {integral_on!r}")
        for name in ("m11", "m22", "m33", "d11", "d22", "d33"):
            value = getattr(params, name)
            if not math.isfinite(value) or value < 0 or (name[0] == "m" and value == 0):
                raise ValueError(f"model parameter {name} must be positive and finite, got {value!r}")
        self.period = float(period)
        self.params = params
        if roots is not None:
            if k is not None or len(integral_gains):
                raise ValueError("give either roots or (k, integral_gains), not both")
            k, integral_gains = _gains_for(np.asarray(roots, float), self.period)
        if k is None:
            raise ValueError("need roots or a gain k")
        self.k = np.asarray(k, float)
        self.integral_gains = np.asarray(integral_gains, float).reshape((-1,) + self.k.shape)
        if np.any((self.k <= 0) | (self.k >= 1)):
            raise ValueError(f"gain k must lie in (0, 1), got {k}")
        self.p = len(self.integral_gains)
        self.taylor_order = taylor_order
        self.heading = heading
        self.integral_on = integral_on
        self.channels = _CHANNELS[integral_on]
        self.anti_windup = bool(anti_windup)
        self.limits = np.asarray(limits, float)
        if self.anti_windup and not np.all(np.isfinite(self.limits)):
            raise ValueError("anti_windup needs finite actuator limits")
        self._period_heading = _HEADING_PERIOD[heading]
        self.reset()

    @property
    def name(self) -> str:
        return f"C{self.p + 1}"

    def reset(self) -> None:
        """Zero the integrators and forget the extrapolation history."""
        # plain-float copies for the single-vessel call (numpy on scalars costs microseconds)
        self._scalar_consts = (
            (float(self.k), self.integral_gains.tolist(), self.limits.tolist())
            if self.k.ndim == 0 and self.limits.shape == (2,)
            else None
        )
        prm = self.params  # the model's ratios of the last two lines of the law, formed as they are there
        self._law_consts = (
            prm.m11,
            prm.m22 / prm.m11,
            prm.d11 / prm.m11,
            prm.m33,
            (prm.m11 - prm.m22) / prm.m33,
            prm.d33 / prm.m33,
        )
        self._floats = self._scalar_consts is not None and self.integral_on == "position"  # a float path
        self._integrators = None  # {channel: [U1..Up]} (the float path's: from the start)
        self._history = {"psi": [], "u": [], "r": []}
        self._hists = (self._history["psi"], self._history["u"], self._history["r"])  # the float path's
        self._saturated = 0.0
        self.sacrificed = None  # (psi_ez, u_ez, r_ez) of the last call, for diagnosis
        self.float_call = self._float_path()

    def __getstate__(self):  # copy, deepcopy, pickle: the closure is rebuilt on the copy's own memory
        state = self.__dict__.copy()
        state["float_call"] = None
        return state

    def __setstate__(self, state):
        self.__dict__.update(state)
        self.float_call = self._float_path()

    def take(self, indices) -> "LinearAlgebraController":
        """The controllers of batch elements ``indices`` (shape ``(m,)``), with their memory.

        For a batch built from roots ``(p+1, n)``: the result behaves exactly as
        those ``m`` columns of this one would, integrators and extrapolation
        history included (used to drop diverged samples from a batch).
        """
        indices = np.asarray(indices)
        if self.k.ndim != 1:
            raise ValueError("take() needs a batch of controllers (gains of shape (n,))")
        pick = lambda value: value[..., indices] if isinstance(value, np.ndarray) and value.ndim else value
        out = copy.copy(self)
        out.k, out.integral_gains = self.k[indices], self.integral_gains[:, indices]
        if self._integrators is not None:
            out._integrators = {c: [pick(u) for u in states] for c, states in self._integrators.items()}
        out._history = {name: [pick(w) for w in values] for name, values in self._history.items()}
        out._hists = (out._history["psi"], out._history["u"], out._history["r"])  # its own, not this one's
        out._saturated = pick(self._saturated)
        return out

    # -- helpers -------------------------------------------------------------
    def _extrapolate(self, name, value):
        history = self._history[name]
        history.insert(0, value)
        del history[self.taylor_order + 1 :]
        coeffs = _TAYLOR[len(history) - 1]
        return sum(c * w for c, w in zip(coeffs, history))

    def _integral(self, channel, error, gate):
        """Advance ``U1..Up`` of ``channel`` with ``error`` and return ``sum Kj Uj_{n+1}``.

        ``gate`` is 1 to integrate and 0 to hold (anti-windup), per batch element.
        """
        if not self.p:
            return 0.0
        states = self._integrators[channel]
        source = error
        for j in range(self.p):
            states[j] = states[j] + gate * self.period * source
            source = states[j]
        return sum(self._K[j] * states[j] for j in range(self.p))

    def _unwrap(self, ops, angle, near):
        period = self._period_heading
        return angle + period * ops.floor((near - angle) / period + 0.5)

    # -- the law -------------------------------------------------------------
    def _call_general(self, t: float, state, reference) -> np.ndarray:
        """:meth:`__call__` on numpy (a batch, or a state that is not a list of floats)."""
        if type(state) is not list:
            state = np.asarray(state, float)
        scalar = type(state) is list or state.ndim == 1
        ops = _SCALAR_OPS if scalar else _ARRAY_OPS
        x, y, psi, u, v, r = (state if type(state) is list else state.tolist()) if scalar else np.moveaxis(state, -1, 0)
        ts, prm = self.period, self.params
        if scalar and self._scalar_consts is not None:
            (xr, yr), (xr1, yr1) = _point(reference, t), _point(reference, t + ts)
            k, self._K, limits = self._scalar_consts
        else:
            ref_now = np.asarray(reference.position(t), float)
            ref_next = np.asarray(reference.position(t + ts), float)
        if scalar and self._scalar_consts is None:  # one state, a batch of gains
            (xr, yr), (xr1, yr1) = ref_now.tolist(), ref_next.tolist()
            k = float(self.k)
            self._K = self.integral_gains.tolist()
        elif not scalar:
            xr, yr, xr1, yr1 = ref_now[..., 0], ref_now[..., 1], ref_next[..., 0], ref_next[..., 1]
            k = self.k
            self._K = list(self.integral_gains)
        if self._integrators is None:
            zero = 0.0 if scalar else np.zeros(np.broadcast_shapes(x.shape, self.k.shape))
            self._integrators = {c: [zero] * self.p for c in self.channels}
        integrate = 1.0 - self._saturated if self.anti_windup else 1.0
        ints = {c: 0.0 for c in _CHANNELS["all"]}

        ex, ey = xr - x, yr - y
        if "x" in self.channels:
            ints["x"] = self._integral("x", ex, integrate)
            ints["y"] = self._integral("y", ey, integrate)
        dx = xr1 - k * ex + ints["x"] - x
        dy = yr1 - k * ey + ints["y"] - y
        sin_psi, cos_psi = ops.sin(psi), ops.cos(psi)
        a = dy / ts - v * cos_psi
        b = dx / ts + v * sin_psi
        psi_ez = self._unwrap(ops, ops.atan2(a, b), psi)  # eq. 6, branch nearest psi
        u_ez = a * ops.sin(psi_ez) + b * ops.cos(psi_ez)  # eq. 7

        e_psi = psi_ez - psi
        if "psi" in self.channels:
            ints["psi"] = self._integral("psi", e_psi, integrate)
        r_ez = (self._extrapolate("psi", psi_ez) - k * e_psi + ints["psi"] - psi) / ts  # eq. 8

        e_u, e_r = u_ez - u, r_ez - r
        if "u" in self.channels:
            ints["u"] = self._integral("u", e_u, integrate)
            ints["r"] = self._integral("r", e_r, integrate)
        u_next = self._extrapolate("u", u_ez) - k * e_u + ints["u"]
        r_next = self._extrapolate("r", r_ez) - k * e_r + ints["r"]
        tu = prm.m11 * ((u_next - u) / ts - prm.m22 / prm.m11 * v * r + prm.d11 / prm.m11 * u)
        tr = prm.m33 * ((r_next - r) / ts - (prm.m11 - prm.m22) / prm.m33 * u * v + prm.d33 / prm.m33 * r)

        self.sacrificed = (psi_ez, u_ez, r_ez)
        if scalar and self._scalar_consts is not None:
            self._saturated = float(abs(tu) > limits[0] or abs(tr) > limits[1])
            return np.array([tu, tr])
        if scalar:
            command = np.array([tu, tr])
        else:
            command = np.stack(np.broadcast_arrays(tu, tr), axis=-1)
        saturated = np.any(np.abs(command) > self.limits, axis=-1)
        self._saturated = float(saturated) if scalar else saturated.astype(float)
        return command

    def __call__(self, t: float, state, reference):
        """Commands ``[Tu, Tr]`` (shape ``(2,)`` or ``(n, 2)``) for ``state = [x, y, psi, u, v, r]``.

        A list of floats (one vessel, ``integral_on="position"``) takes the float path
        (``float_call``, built by :meth:`_float_path`) and gets a list ``[Tu, Tr]``: the same
        operations in the same order as the general path (:meth:`_call_general`, so the same
        commands, bit for bit: ``tests/controllers/test_float_call.py``), without numpy,
        dictionaries or helper calls: the single-vessel loop's hot path.  A reference with a ``position_table`` (a dict from the
        control instants ``t`` and ``t + Ts`` to ``(x, y)`` tuples,
        :class:`mjship.core.hotpath.SampledReference`) is read from it; any other time goes to
        ``reference.position``.
        """
        if type(state) is list:
            call = self.float_call
            if call is not None:
                return call(t, state, reference)
        return self._call_general(t, state, reference)

    def _float_path(self):
        """The float path (:meth:`__call__` on a list of floats) as a closure over this controller's
        constants and memory (the integrator and history lists, which :meth:`_call_general` shares),
        or ``None`` where there is none (a batch of gains, ``integral_on="all"``).  Built by
        :meth:`reset`; a wrapper's float path calls it directly (one Python frame less)."""
        if not self._floats:
            return None
        ts, p, period, keep = self.period, self.p, self._period_heading, self.taylor_order + 1
        anti_windup, (k, gains, limits) = self.anti_windup, self._scalar_consts
        lim_u, lim_r = limits
        neg_u, neg_r = -lim_u, -lim_r
        m11, m22_m11, d11_m11, m33, m11_m22_m33, d33_m33 = self._law_consts
        sin, cos, atan2, floor, point, taylor = _sin, _cos, _atan2, _floor, _point, _taylor
        if self._integrators is None:
            self._integrators = {c: [0.0] * p for c in self.channels}
        integrators = self._integrators
        sx, sy = integrators["x"], integrators["y"]
        hp, hu, hr = self._hists
        g0 = gains[0] if p else None
        g1 = gains[1] if p > 1 else None
        table_of, table = None, {}  # the reference's table, looked up once per reference
        this = self

        def call(t, state, reference):
            nonlocal table_of, table
            x, y, psi, u, v, r = state
            if reference is not table_of:
                table_of, table = reference, getattr(reference, "position_table", None) or {}
            t1 = t + ts
            xr, yr = table.get(t) or point(reference, t)
            xr1, yr1 = table.get(t1) or point(reference, t1)
            ex, ey = xr - x, yr - y
            if p:
                step = (1.0 - this._saturated) * ts if anti_windup else ts  # (1.0 * ts is ts)
                if p == 1:  # C2: the loop below, once (sum() starts from int 0: 0 + g s is g s to the bit)
                    sx[0] = src_x = sx[0] + step * ex
                    sy[0] = src_y = sy[0] + step * ey
                    int_x, int_y = 0 + g0 * src_x, 0 + g0 * src_y
                elif p == 2:  # C3: twice
                    sx[0] = src_x = sx[0] + step * ex
                    sy[0] = src_y = sy[0] + step * ey
                    int_x, int_y = 0 + g0 * src_x, 0 + g0 * src_y
                    sx[1] = src_x = sx[1] + step * src_x
                    sy[1] = src_y = sy[1] + step * src_y
                    int_x += g1 * src_x
                    int_y += g1 * src_y
                else:
                    src_x, src_y, int_x, int_y = ex, ey, 0, 0  # sum() starts from int 0 too
                    for j in range(p):
                        sx[j] = src_x = sx[j] + step * src_x
                        sy[j] = src_y = sy[j] + step * src_y
                        int_x += gains[j] * src_x
                        int_y += gains[j] * src_y
                dx = xr1 - k * ex + int_x - x
                dy = yr1 - k * ey + int_y - y
            else:
                dx = xr1 - k * ex + 0.0 - x
                dy = yr1 - k * ey + 0.0 - y
            a = dy / ts - v * cos(psi)
            b = dx / ts + v * sin(psi)
            angle = atan2(a, b)
            psi_ez = angle + period * floor((psi - angle) / period + 0.5)  # eq. 6, branch nearest psi
            u_ez = a * sin(psi_ez) + b * cos(psi_ez)  # eq. 7
            # the Taylor extrapolations (_extrapolate), written out: histories newest first, shifted in place
            # (2 w0 + -1.0 h is 2 w0 - h to the bit: IEEE a - b is a + (-b), and -1.0 h is -h exactly)
            if keep == 2 and len(hp) == 2:  # the default order 1, past its first call
                h = hp[0]
                hp[1] = h
                hp[0] = psi_ez
                r_ez = (2.0 * psi_ez - h - k * (psi_ez - psi) + 0.0 - psi) / ts  # eq. 8
                h = hu[0]
                hu[1] = h
                hu[0] = u_ez
                u_next = 2.0 * u_ez - h - k * (u_ez - u) + 0.0
                h = hr[0]
                hr[1] = h
                hr[0] = r_ez
                r_next = 2.0 * r_ez - h - k * (r_ez - r) + 0.0
            else:
                r_ez = (taylor(hp, psi_ez, keep) - k * (psi_ez - psi) + 0.0 - psi) / ts  # eq. 8
                u_next = taylor(hu, u_ez, keep) - k * (u_ez - u) + 0.0
                r_next = taylor(hr, r_ez, keep) - k * (r_ez - r) + 0.0
            tu = m11 * ((u_next - u) / ts - m22_m11 * v * r + d11_m11 * u)
            tr = m33 * ((r_next - r) / ts - m11_m22_m33 * u * v + d33_m33 * r)
            this.sacrificed = (psi_ez, u_ez, r_ez)
            # |T| > L is T > L or T < -L, exactly (negation is exact; a NaN fails both, as |NaN| > L)
            this._saturated = 1.0 if tu > lim_u or tu < neg_u or tr > lim_r or tr < neg_r else 0.0
            return [tu, tr]

        return call


def _taylor(h: list, value: float, keep: int) -> float:
    """:meth:`LinearAlgebraController._extrapolate` on floats: ``h`` the history, ``keep`` its length."""
    if len(h) == keep:
        h.pop()
    h.insert(0, value)
    if len(h) == 1:
        return 1.0 * h[0]
    if len(h) == 2:
        return 2.0 * h[0] + -1.0 * h[1]
    return 3.0 * h[0] + -3.0 * h[1] + 1.0 * h[2]


def _point(reference, t: float):
    """``reference.position(t)`` as two floats (a reference may give a tuple directly)."""
    p = reference.position(t)
    return p if type(p) is tuple else tuple(np.asarray(p, float).tolist())


def _gains_for(roots: np.ndarray, ts: float):
    """Gains for one root set ``(p+1,)`` or a batch ``(p+1, n)``."""
    if roots.ndim == 1:
        return gains_from_roots(roots, ts)
    pairs = [gains_from_roots(roots[:, i], ts) for i in range(roots.shape[1])]
    k = np.array([pk for pk, _ in pairs])
    gains = np.stack([g for _, g in pairs], axis=1) if roots.shape[0] > 1 else np.zeros((0, len(k)))
    return k, gains
