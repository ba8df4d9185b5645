"""Waves against their physics: spectra, the realised sea, Froude-Krylov loads, encounter, drift."""

import math

import numpy as np
import pytest
from scipy import integrate, optimize, signal

from mjship.environment import HullGeometry, Waves, spectra
from mjship.environment.hull import RHO_WATER
from mjship.vessels.cybership.hull import CYBERSHIP

G = spectra.GRAVITY


def test_pierson_moskowitz_and_jonswap_have_m0_hs2_over_16_and_peak_at_tp():
    hs, tp = 3.0, 9.0
    wp = 2 * math.pi / tp
    for name, s in (
        ("pm", lambda w: spectra.pierson_moskowitz(w, hs=hs, tp=tp)),
        ("jonswap", lambda w: spectra.jonswap(w, hs=hs, tp=tp, gamma=3.3)),
    ):
        m0 = integrate.quad(s, 0, wp, limit=200)[0] + integrate.quad(s, wp, np.inf, limit=200)[0]
        assert m0 == pytest.approx(hs**2 / 16, rel=1e-6), name
        w = np.linspace(0.5 * wp, 2 * wp, 200_001)
        assert w[np.argmax(s(w))] == pytest.approx(wp, rel=1e-4), name


@pytest.mark.parametrize("gamma", [1.0, 2.0, 3.3, 5.0])
def test_jonswap_normalisation_matches_dnv_approximation(gamma):
    """DNV-RP-C205: A_gamma ~ 1 - 0.287 ln(gamma), a fit (it is 1.8 % off at gamma = 7)."""
    assert spectra.jonswap_normalisation(gamma) == pytest.approx(1 - 0.287 * math.log(gamma), rel=5e-3)


def _record(waves, duration, dt):
    t = np.arange(0.0, duration, dt)
    return t, np.concatenate([waves.elevation(0.0, 0.0, chunk) for chunk in np.array_split(t, 20)])


def _record_variance_std(h, duration):
    """Std of a record's time-averaged zeta^2 about sum a^2/2, over the random phases.

    zeta^2 = sum_i a_i^2/2 (1 + cos 2 theta_i) + sum_{i<j} a_i a_j [cos(theta_i - theta_j) + cos(theta_i + theta_j)];
    the time average of cos(w t + phi) over T is sinc(w T/2) cos(...), of variance sinc^2(w T/2)/2 over phi.
    """
    a, w = h.amplitude, h.omega
    sinc2 = lambda x: np.sinc(x * duration / (2 * math.pi)) ** 2  # noqa: E731  (sin(xT/2) / (xT/2))^2
    var = np.sum((a**2 / 2) ** 2 * np.sinc(w * duration / math.pi) ** 2 / 2)
    i, j = np.triu_indices(len(a), 1)
    pair = (a[i] * a[j]) ** 2
    var += np.sum(pair * (sinc2(w[i] - w[j]) + sinc2(w[i] + w[j])) / 2)
    return math.sqrt(var)


def test_realised_elevation_variance_is_hs2_over_16_and_its_spectrum_peaks_at_tp():
    hs, tp, duration, dt = 2.0, 8.0, 3 * 3600.0, 0.25
    waves = Waves(hs=hs, tp=tp, direction=0.7, hull=CYBERSHIP, n_components=400)
    waves.reset(np.random.default_rng(5), duration)
    t, zeta = _record(waves, duration, dt)
    m0 = hs**2 / 16
    # Sampling error, stated: (1) the band leaves out < 0.2 % of m0 (quadrature); (2) sum S(w_i) dw with w_i
    # uniform in each bin is unbiased for the band integral, std = sqrt(sum dw^2 Var_bin S); (3) the record's
    # variance scatters about sum a^2/2 by _record_variance_std. Tolerance: truncation + 4 combined std.
    lo, hi = waves.band
    inside = integrate.quad(waves.spectrum, lo, hi, limit=400, points=[2 * math.pi / tp])[0]
    truncation = m0 - inside
    assert 0 <= truncation < 0.002 * m0
    edges = np.linspace(lo, hi, waves.n_components + 1)
    dw = edges[1] - edges[0]
    fine = waves.spectrum(np.linspace(lo, hi, 400 * 200).reshape(400, 200))
    std_bins = math.sqrt(np.sum(dw**2 * fine.var(axis=1)))
    std_record = _record_variance_std(waves.components, duration)
    tol = truncation + 4 * math.hypot(std_bins, std_record)
    assert tol < 0.035 * m0  # about 0.2 % + 4 x 0.4-0.6 %
    assert np.var(zeta) == pytest.approx(m0, abs=tol)
    # Welch periodogram (scipy.signal, 1024-sample segments: df = 0.0039 Hz, ~3 % of fp): its highest bin is
    # the one at 1/Tp or a neighbour, and a least-squares JONSWAP fit to it recovers Tp to 1 %.
    f, pxx = signal.welch(zeta, fs=1 / dt, nperseg=1024)
    df = f[1] - f[0]
    assert abs(f[np.argmax(pxx)] - 1 / tp) <= df * (1 + 1e-9)
    s_f = lambda x, h=hs, p=tp: 2 * math.pi * spectra.jonswap(2 * math.pi * x, hs=h, tp=p, gamma=3.3)  # noqa: E731
    sel = (f > 0.4 / tp) & (f < 2.4 / tp)
    (hs_fit, tp_fit), _ = optimize.curve_fit(lambda x, h, p: s_f(x, h, p), f[sel], pxx[sel], p0=(0.7 * hs, 0.8 * tp))
    assert tp_fit == pytest.approx(tp, rel=0.01)
    assert hs_fit == pytest.approx(hs, rel=0.03)
    # ... and its shape follows S(w): band energies agree to 8 % (each band holds 30-60 harmonics).
    for a, b in ((0.05, 0.105), (0.105, 0.145), (0.145, 0.3)):
        band = (f >= a) & (f < b)
        welch_energy = np.sum(pxx[band]) * df
        expected = integrate.quad(s_f, f[band][0] - df / 2, f[band][-1] + df / 2, limit=200)[0]
        assert welch_energy == pytest.approx(expected, rel=0.08), (a, b)


def test_pierson_moskowitz_sea_variance():
    waves = Waves(hs=1.0, tp=6.0, hull=CYBERSHIP, spectrum="pierson_moskowitz", n_components=300)
    waves.reset(np.random.default_rng(1), 3600.0)
    assert waves.components.variance == pytest.approx(1 / 16, rel=0.01)


def _single(k_target, *, hull=CYBERSHIP, hs=0.02):
    w = math.sqrt(k_target * G)
    waves = Waves(hs=hs, tp=2 * math.pi / w, hull=hull, n_components=1, band=(w * 0.999, w * 1.001))
    waves.reset(np.random.default_rng(0), 1.0)
    return waves


def _numeric_froude_krylov(waves, t, x, y, psi):
    """Integrate the undisturbed pressure over the box's wetted vertical faces (scipy dblquad)."""
    h = waves.components
    a, w, eps, k = h.amplitude[0], h.omega[0], h.phase[0], waves._k[0]
    hull, beta = waves.hull, waves.direction
    L, B, T = hull.length, hull.beam, hull.box_draft
    chi = beta - psi
    kx, ky = k * math.cos(chi), k * math.sin(chi)
    theta = w * t - k * (x * math.cos(beta) + y * math.sin(beta)) + eps

    def p(xi, eta, z):
        return RHO_WATER * G * a * math.exp(k * z) * math.cos(theta - kx * xi - ky * eta)

    q = lambda f, lo, hi: integrate.dblquad(f, -T, 0.0, lo, hi, epsabs=1e-12, epsrel=1e-10)[0]  # noqa: E731
    # dblquad integrates f(inner, outer): inner over [lo, hi] (a face coordinate), outer z over [-T, 0].
    fx = q(lambda s, z: p(-L / 2, s, z) - p(L / 2, s, z), -B / 2, B / 2)
    fy = q(lambda s, z: p(s, -B / 2, z) - p(s, B / 2, z), -L / 2, L / 2)
    n_side = q(lambda s, z: s * (p(s, -B / 2, z) - p(s, B / 2, z)), -L / 2, L / 2)
    n_end = q(lambda s, z: -s * (p(-L / 2, s, z) - p(L / 2, s, z)), -B / 2, B / 2)
    return fx, fy, n_side + n_end


@pytest.mark.parametrize("k", [0.05, 2.0, 9.0, 30.0])
def test_froude_krylov_closed_form_matches_pressure_integration(k):
    waves = _single(k)
    rng = np.random.default_rng(int(k * 10))
    for _ in range(4):
        t, x, y = rng.uniform(0, 10), rng.uniform(-3, 3), rng.uniform(-3, 3)
        psi = rng.uniform(-math.pi, math.pi)
        fx, fy, fk, fn = waves.wrench(t, x, y, psi)
        ex, ey, en = _numeric_froude_krylov(waves, t, x, y, psi)
        scale = RHO_WATER * G * waves.components.amplitude[0] * CYBERSHIP.length * CYBERSHIP.box_draft
        np.testing.assert_allclose(
            [fx, fy, fn / CYBERSHIP.length], [ex, ey, en / CYBERSHIP.length], atol=1e-9 * scale, rtol=1e-7
        )
    # Head and beam seas: the symmetric terms vanish.
    assert waves.wrench(1.3, 0.0, 0.0, waves.direction)[1] == pytest.approx(0.0, abs=1e-12 * scale)
    assert waves.wrench(1.3, 0.0, 0.0, waves.direction - math.pi / 2)[0] == pytest.approx(0.0, abs=1e-12 * scale)


def test_long_wave_sway_force_is_displaced_mass_times_fluid_acceleration():
    """k -> 0: Y -> rho nabla a_y, the displaced mass times the fluid's sway acceleration.

    The orbital velocity along the body y axis is ``w a sin(chi) cos(theta)``, its
    acceleration ``-g k a sin(chi) sin(theta)`` (deep water, ``w^2 = g k``).
    """
    waves = _single(1e-3)
    h = waves.components
    chi = 0.6
    psi = waves.direction - chi
    for t in (0.0, 7.0, 31.0):
        theta = h.omega[0] * t + h.phase[0]
        expected = -RHO_WATER * CYBERSHIP.volume * G * waves._k[0] * h.amplitude[0] * math.sin(chi) * math.sin(theta)
        assert waves.wrench(t, 0.0, 0.0, psi)[1] == pytest.approx(expected, rel=2e-3)


def test_a_moving_hull_feels_the_encounter_frequency():
    """Forward speed U in waves at relative heading chi: w_e = w - k U cos(chi)."""
    waves = _single(2.0)
    w, k = waves.components.omega[0], waves._k[0]
    speed = 0.6
    for chi in (math.radians(150.0), math.radians(30.0)):
        psi = waves.direction - chi
        t = np.arange(0.0, 600.0, 0.05)
        x, y = speed * math.cos(psi) * t, speed * math.sin(psi) * t
        fx = np.array([waves.wrench(ti, xi, yi, psi)[0] for ti, xi, yi in zip(t, x, y)])
        crossings = np.count_nonzero(np.signbit(fx[1:]) != np.signbit(fx[:-1]))
        w_e = abs(w - k * speed * math.cos(chi))
        assert math.pi * crossings / t[-1] == pytest.approx(w_e, rel=0.01)


def test_mean_drift_force():
    """Time-averaged load = C_d rho g m0 (L |sin chi| + B |cos chi|) along the wave direction."""
    hull = HullGeometry("box", length=100.0, beam=20.0, volume=100 * 20 * 6.0, frontal_area=1, lateral_area=1)
    waves = Waves(hs=3.0, tp=9.0, direction=0.0, hull=hull, n_components=200, drift_coefficient=0.6)
    waves.reset(np.random.default_rng(2), 7200.0)
    chi = math.radians(60.0)
    t = np.arange(0.0, 7200.0, 0.5)
    loads = np.array([waves.wrench(ti, 0.0, 0.0, -chi) for ti in t])
    m0 = waves.components.variance
    drift = 0.6 * RHO_WATER * G * m0 * (100 * math.sin(chi) + 20 * math.cos(chi))
    first_order = Waves(hs=3.0, tp=9.0, direction=0.0, hull=hull, n_components=200)
    first_order.reset(np.random.default_rng(2), 7200.0)
    fo = np.array([first_order.wrench(ti, 0.0, 0.0, -chi) for ti in t])
    np.testing.assert_allclose(
        loads[:, :2] - fo[:, :2], [[drift * math.cos(chi), drift * math.sin(chi)]] * len(t), rtol=1e-9
    )
    # The first-order part averages out: its record mean is within 3 % of the drift force's size.
    assert abs(fo[:, 1].mean()) < 0.03 * drift
    # The low-frequency part of the sea is this drift alone, as a load in the planar frame.
    closed = (drift * math.cos(chi), drift * math.sin(chi))
    np.testing.assert_allclose(waves.drift_wrench(-chi)[:2], closed, rtol=1e-12)
    assert waves.drift_wrench(-chi)[2:] == (0.0, 0.0)
    lf = waves.low_frequency()
    np.testing.assert_allclose(lf(123.4, (5.0, -7.0, -chi), (1.0, 0.0, 0.0)), [*closed, 0.0], rtol=1e-12)
    assert first_order.drift_wrench(-chi) == (0.0, 0.0, 0.0, 0.0)


def test_calm_sea_gives_no_load_and_a_flat_surface():
    waves = Waves(hs=0.0, tp=5.0, direction=1.0, hull=CYBERSHIP, drift_coefficient=1.0)
    waves.reset(np.random.default_rng(0), 10.0)
    assert waves(1.0, (0.3, 0.2, 0.1), (0.1, 0.0, 0.0)) == (0.0, 0.0, 0.0)
    assert np.all(waves.elevation(np.linspace(0, 5, 7), 1.0, 2.0) == 0.0)


def test_same_seed_same_sea_and_elevation_broadcasts():
    a = Waves(hs=1.0, tp=7.0, hull=CYBERSHIP)
    b = Waves(hs=1.0, tp=7.0, hull=CYBERSHIP)
    a.reset(np.random.default_rng(9), 10.0)
    b.reset(np.random.default_rng(9), 10.0)
    x, y = np.meshgrid(np.linspace(-5, 5, 4), np.linspace(-2, 2, 3))
    za, zb = a.elevation(x, y, 3.0), b.elevation(x, y, 3.0)
    assert za.shape == (3, 4) and np.array_equal(za, zb)
    assert a.wrench(2.0, 0.1, 0.2, 0.3) == b.wrench(2.0, 0.1, 0.2, 0.3)
    # The surface travels towards the wave direction: zeta(x + c dt, t + dt) for a single harmonic.
    one = _single(1.0)
    c = one.components.omega[0] / one._k[0]
    assert one.elevation(c * 2.0, 0.0, 2.0) == pytest.approx(one.elevation(0.0, 0.0, 0.0), abs=1e-12)
