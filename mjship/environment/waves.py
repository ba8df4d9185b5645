"""Long-crested irregular waves: a sea state, its surface, and first-order wave loads.

Sea state
---------
A JONSWAP (Hs, Tp, gamma) or Pierson-Moskowitz (Hs, Tp) spectrum, realised as
``n`` deep-water harmonics (:func:`mjship.environment.spectra.draw_harmonics`)
travelling *towards* ``beta`` (world frame, from x towards y)::

    zeta(x, y, t) = sum_i a_i cos(theta_i),
    theta_i = w_i t - k_i (x cos beta + y sin beta) + eps_i,   k_i = w_i^2 / g.

:meth:`Waves.elevation` gives this surface anywhere; a renderer can make the
water follow the same sea state the hull feels.

First-order loads
-----------------
Froude-Krylov loads on a box with the hull's length L, beam B and displaced
volume (draft ``T = nabla / (L B)``), integrated in closed form over its
wetted faces from the undisturbed linear pressure
``p = rho g a e^{k z} cos(theta - k_x xi - k_y eta)`` (``xi, eta`` body
coordinates; ``k_x = k cos chi``, ``k_y = k sin chi``, ``chi = beta - psi``)::

    Z = (1 - e^{-k T}) / k
    X = -rho g a Z B sinc(k_y B/2) 2 sin(k_x L/2) sin(theta)
    Y = -rho g a Z L sinc(k_x L/2) 2 sin(k_y B/2) sin(theta)
    N = rho g a Z [B^2 sin(k_x L/2) h(k_y B/2) - L^2 sin(k_y B/2) h(k_x L/2)] cos(theta)
    h(x) = (cos x - sin(x)/x) / x

summed over the harmonics, with ``theta`` taken at the hull's instantaneous
position: evaluating the phase there is what makes each harmonic act at its
encounter frequency ``w - k U cos chi``.  Diffraction and radiation are left
out (the hull's added mass and damping are in its manoeuvring model).  In
long waves ``Y -> -rho nabla g k a sin chi sin(theta)``: the displaced mass
times the fluid acceleration.  The roll moment is Froude's effective-slope
moment ``K = heel_sign GM Y`` — the restoring moment ``rho g nabla GM`` times
the effective wave slope ``Y / (rho g nabla)``.

Mean drift (optional) is the short-wave limit of a wall-sided hull scaled by
a coefficient ``C_d`` in [0, 1] (1: full reflection; Faltinsen 1990, ch. 5):
``F = C_d rho g m0 (L |sin chi| + B |cos chi|)`` along the wave direction,
``m0 = sum a_i^2 / 2``.
"""

from __future__ import annotations

import math

import numpy as np

from mjship.environment import spectra
from mjship.environment.hull import PLANAR, RHO_WATER, HullGeometry, VesselFrame
from mjship.environment.loads import EnvironmentLoad

WAVE_SPECTRA = ("jonswap", "pierson_moskowitz")


def _sinc_and_h(x: np.ndarray, sin_x: np.ndarray, cos_x: np.ndarray, x_min, x_max, xp=np):
    """``sinc(x) = sin(x)/x`` and ``h(x) = (cos x - sin(x)/x) / x`` (``~ -x/3`` near 0).

    With ``x = a l / 2``: ``int_{-l/2}^{l/2} xi e^{-i a xi} d xi = i F(a)``,
    ``F(a) = l cos(a l/2)/a - 2 sin(a l/2)/a^2 = (l^2 / 2) h(a l / 2)``.
    ``x_min``, ``x_max`` bound ``|x|`` (they pick the branch without a per-element test; None: not known,
    each element tested, as under ``jax.jit``).  Series below ``|x| = 1e-2``: truncation error < 1e-13 relative.
    """
    if x_min is not None and x_min >= 1e-2:
        sinc = sin_x / x
        return sinc, (cos_x - sinc) / x
    x2 = x * x
    series = 1.0 - x2 / 6.0 + x2 * x2 / 120.0, x * (-1.0 / 3.0 + x2 / 30.0)
    if x_max is not None and x_max < 1e-2:
        return series
    small = xp.abs(x) < 1e-2
    safe = xp.where(small, 1.0, x)
    sinc = xp.where(small, series[0], sin_x / safe)
    return sinc, xp.where(small, series[1], (cos_x - sinc) / safe)


def sea_tables(omega, amplitude, phase, *, hull: HullGeometry, rho: float, xp=np) -> dict:
    """What :meth:`Waves.wrench` needs of a drawn sea, from its harmonics (``(..., n)`` arrays; a leading axis:
    one sea a hull): ``omega``, ``amplitude``, ``phase``, the wave numbers ``k = omega^2 / g`` [1/m], ``rga`` =
    ``rho g a (1 - e^{-k T}) / k`` (the pressure's depth integral over the draft T) [N/m], ``half_l`` and ``half_b``
    = ``k L / 2`` and ``k B / 2``, and ``m0 = sum a^2 / 2`` [m^2].  ``xp``: numpy or jax.numpy."""
    k = omega**2 / spectra.GRAVITY
    z = (1.0 - xp.exp(-k * hull.box_draft)) / k  # depth integral of e^{kz} [m]
    return dict(
        omega=omega,
        amplitude=amplitude,
        phase=phase,
        k=k,
        rga=rho * spectra.GRAVITY * amplitude * z,  # [N/m^2 * m]
        half_l=k * hull.length / 2.0,
        half_b=k * hull.beam / 2.0,
        m0=0.5 * xp.sum(amplitude**2, axis=-1),
        # pi/2 added to the second three of the six phases: one sine call gives their sines and cosines
        quarter=xp.concatenate((xp.zeros(3 * k.shape[-1]), xp.full(3 * k.shape[-1], math.pi / 2))),
    )


def first_order_wrench(sea: dict, t, x, y, psi, *, direction: float, hull: HullGeometry, xp=np, bounded=True):
    """Body-frame ``(X, Y, N)`` [N, N, N m] of the first-order Froude-Krylov loads of one drawn sea
    (:func:`sea_tables`) on the hull at ``(x, y, psi)`` and time ``t`` (the module docstring's closed forms).
    ``xp``: numpy (one hull, :meth:`Waves.wrench`) or jax.numpy (one hull under ``jax.vmap``); ``bounded``: the
    tables' ``half_l``/``half_b`` are sorted, so their ends bound the sinc's argument (numpy's branch choice)."""
    n = sea["k"].shape[-1]
    chi = direction - psi
    c, s = (math.cos(chi), math.sin(chi)) if xp is np else (xp.cos(chi), xp.sin(chi))  # one float: libm's
    theta = sea["omega"] * t - sea["k"] * (x * math.cos(direction) + y * math.sin(direction)) + sea["phase"]
    half_x, half_y = sea["half_l"] * c, sea["half_b"] * s  # k_x L/2, k_y B/2
    # One sine call for sin/cos of the three phases (the per-step hot path).
    trig = xp.sin(xp.concatenate((half_x, half_y, theta, half_x, half_y, theta)) + sea["quarter"])
    trig = trig.reshape(2, 3, n)
    (sx, sy, sin_t), (cx, cy, cos_t) = trig
    ac, as_ = abs(c), abs(s)
    lx = (ac * sea["half_l"][0], ac * sea["half_l"][-1]) if bounded else (None, None)
    ly = (as_ * sea["half_b"][0], as_ * sea["half_b"][-1]) if bounded else (None, None)
    sinc_x, h_x = _sinc_and_h(half_x, sx, cx, *lx, xp)
    sinc_y, h_y = _sinc_and_h(half_y, sy, cy, *ly, xp)
    rga, length, beam = sea["rga"], hull.length, hull.beam
    big_x = -2.0 * beam * ((rga * sinc_y * sx) @ sin_t)
    big_y = -2.0 * length * ((rga * sinc_x * sy) @ sin_t)
    big_n = (rga * (beam * beam * sx * h_y - length * length * sy * h_x)) @ cos_t
    return big_x, big_y, big_n


class Waves(EnvironmentLoad):
    """A long-crested irregular sea and its first-order (and mean drift) loads on a hull.

    Parameters
    ----------
    hs : significant wave height Hs [m] (0: calm).
    tp : peak period Tp [s].
    direction : direction the waves travel towards [rad], world frame.
    hull : the hull's dimensions (length, beam, volume, GM).
    spectrum : ``"jonswap"`` or ``"pierson_moskowitz"``.
    gamma : JONSWAP peak enhancement (ignored for Pierson-Moskowitz).
    n_components : number of harmonics.
    band : frequency band [rad/s]; default: the band holding 99.8 % of m0.
    drift_coefficient : C_d of the mean drift force (0: off).
    frame : the hull's frame (default: the planar vessel).
    water_density : [kg/m^3].
    """

    def __init__(
        self,
        *,
        hs: float,
        tp: float,
        direction: float = 0.0,
        hull: HullGeometry,
        spectrum: str = "jonswap",
        gamma: float = 3.3,
        n_components: int = 100,
        band: tuple[float, float] | None = None,
        drift_coefficient: float = 0.0,
        frame: VesselFrame = PLANAR,
        water_density: float = RHO_WATER,
    ):
        if not (math.isfinite(hs) and hs >= 0):
            raise ValueError(f"Hs must be a non-negative finite number, got {hs!r}")
        if not (math.isfinite(tp) and tp > 0):
            raise ValueError(f"Tp must be positive, got {tp!r}")
        if spectrum not in WAVE_SPECTRA:
            raise ValueError(f"unknown wave spectrum {spectrum!r} (known: {', '.join(WAVE_SPECTRA)})")
        if not (math.isfinite(gamma) and gamma >= 1):
            raise ValueError(f"JONSWAP gamma must be >= 1, got {gamma!r}")
        if n_components < 1:
            raise ValueError(f"n_components must be at least 1, got {n_components!r}")
        if not (0 <= drift_coefficient <= 1):
            raise ValueError(f"drift_coefficient must lie in [0, 1], got {drift_coefficient!r}")
        self.hs, self.tp, self.direction, self.hull = float(hs), float(tp), float(direction), hull
        self.spectrum_name, self.gamma, self.n_components = spectrum, float(gamma), int(n_components)
        self.drift_coefficient, self.frame, self.rho = float(drift_coefficient), frame, float(water_density)
        self.band = (
            band if band is not None else spectra.spectrum_band(self.spectrum, peak=2 * math.pi / tp, fraction=0.998)
        )
        self._cb, self._sb = math.cos(self.direction), math.sin(self.direction)
        self._components = None

    # -- the sea state ------------------------------------------------------------------
    def spectrum(self, omega, xp=np):
        """The sea's one-sided spectrum ``S(omega)`` [m^2 s/rad] (``xp``: numpy or jax.numpy)."""
        if self.spectrum_name == "pierson_moskowitz":
            return spectra.pierson_moskowitz(omega, hs=self.hs, tp=self.tp, xp=xp)
        return spectra.jonswap(omega, hs=self.hs, tp=self.tp, gamma=self.gamma, xp=xp)

    def reset(self, rng, duration):
        h = spectra.draw_harmonics(rng, self.spectrum, band=self.band, n=self.n_components)
        self._components = h
        self._sea = sea_tables(h.omega, h.amplitude, h.phase, hull=self.hull, rho=self.rho)
        self._omega, self._amp, self._phase, self._k = h.omega, h.amplitude, h.phase, self._sea["k"]
        self._m0 = h.variance

    @property
    def components(self) -> spectra.Harmonics:
        """The harmonics of this run (after :meth:`reset`)."""
        self._require()
        return self._components

    def _require(self):
        if self._components is None:
            raise RuntimeError("Waves.reset(rng, duration) must be called first (it draws the sea state)")

    def elevation(self, x, y, t):
        """Surface elevation ``zeta(x, y, t)`` [m] (arrays broadcast together; z up from the mean level).

        The function a renderer calls to make the water surface follow this sea
        state (the same harmonics the hull feels).
        """
        self._require()
        x, y, t = np.broadcast_arrays(*(np.asarray(a, float) for a in (x, y, t)))
        along = x * self._cb + y * self._sb
        theta = np.multiply.outer(t, self._omega) - np.multiply.outer(along, self._k) + self._phase
        return np.cos(theta) @ self._amp

    # -- loads ----------------------------------------------------------------------------
    def wrench(self, t: float, x: float, y: float, psi: float) -> tuple[float, float, float, float]:
        """Body-frame ``(X, Y, K, N)`` [N, N, N m, N m] on the hull at ``(x, y, psi)`` and time ``t``."""
        self._require()
        if self.hs == 0.0:
            return 0.0, 0.0, 0.0, 0.0
        hull = self.hull
        big_x, big_y, big_n = map(
            float, first_order_wrench(self._sea, t, x, y, psi, direction=self.direction, hull=hull)
        )
        big_k = self.frame.heel_sign() * hull.metacentric_height * big_y if self.frame.has_roll else 0.0
        if self.drift_coefficient:
            chi = self.direction - psi
            drift_x, drift_y = self._drift(math.cos(chi), math.sin(chi))
            big_x, big_y = big_x + drift_x, big_y + drift_y
        return big_x, big_y, big_k, big_n

    def _drift(self, c: float, s: float, m0=None) -> tuple[float, float]:
        """Mean drift ``(X, Y)`` [N] for ``cos, sin`` of the wave direction relative to the bow, of the drawn sea's
        ``m0`` (default this run's; a device sea's, :func:`sea_tables`)."""
        hull = self.hull
        m0 = self._m0 if m0 is None else m0
        drift = self.drift_coefficient * self.rho * spectra.GRAVITY * m0 * (hull.length * abs(s) + hull.beam * abs(c))
        return drift * c, drift * s

    def drift_wrench(self, psi: float) -> tuple[float, float, float, float]:
        """The mean (second-order) part of :meth:`wrench` alone: body-frame ``(X, Y, 0, 0)`` [N] at heading
        ``psi`` (the slowly varying load a low-frequency model sees; zero without ``drift_coefficient``)."""
        self._require()
        if self.hs == 0.0 or not self.drift_coefficient:
            return 0.0, 0.0, 0.0, 0.0
        chi = self.direction - psi
        return (*self._drift(math.cos(chi), math.sin(chi)), 0.0, 0.0)

    def __call__(self, t, q, nu):
        x, y, psi = self.frame.pose(q)
        return self.frame.select(*self.wrench(t, x, y, psi))

    def low_frequency(self) -> EnvironmentLoad:
        """This sea's mean drift alone (:meth:`drift_wrench`), as a load (the first-order wave force
        moves the hull at wave frequency about its low-frequency motion and is left out)."""
        return _MeanDrift(self)


class _MeanDrift(EnvironmentLoad):
    """The mean drift of a :class:`Waves` (its :meth:`~Waves.drift_wrench`), as a load."""

    def __init__(self, waves: Waves):
        self.waves = waves

    def __call__(self, t, q, nu):
        return self.waves.frame.select(*self.waves.drift_wrench(self.waves.frame.pose(q)[2]))
