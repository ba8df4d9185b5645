"""Wind against its physics: gust spectra and statistics, relative-wind loads, drift of a hull."""

import math

import numpy as np
import pytest
from scipy import integrate, signal
from scipy.optimize import brentq
from scipy.special import gamma as G

from mjship.controllers import CommandSchedule
from mjship.core.simulate import Plant, model_path, simulate
from mjship.environment import BlendermannCoefficients, ProjectedAreaCoefficients, Wind, spectra
from mjship.environment.hull import RHO_AIR
from mjship.vessels.container.hull import CONTAINER
from mjship.vessels.cybership.dynamics import PlanarShip
from mjship.vessels.cybership.hull import CYBERSHIP
from mjship.vessels.cybership.params import PAPER_B


def test_harris_spectrum_total_variance_closed_form():
    """int_0^inf S_Harris df = 4 kappa U^2 int_0^inf (2 + x^2)^(-5/6) dx
    = 4 kappa U^2 2^(-1/3) sqrt(pi) Gamma(1/3) / (2 Gamma(5/6))."""
    u = 12.0
    total = integrate.quad(lambda f: spectra.harris(f, mean_speed=u), 0, np.inf, limit=400)[0]
    closed = 4 * spectra.HARRIS_KAPPA * u**2 * 2 ** (-1 / 3) * math.sqrt(math.pi) * G(1 / 3) / (2 * G(5 / 6))
    assert total == pytest.approx(closed, rel=1e-6)


def test_norsok_spectrum_total_variance_closed_form():
    """With x = fh: int S df = A / c int_0^inf (1 + x^n)^(-5/(3n)) dx, the integral Gamma(1/n) Gamma(m - 1/n) / (n Gamma(m))."""
    u, z = 15.0, 25.0
    n, m = spectra.NORSOK_EXPONENT, 5 / (3 * spectra.NORSOK_EXPONENT)
    amp = spectra.NORSOK_AMPLITUDE * (u / 10) ** 2 * (z / 10) ** 0.45
    c = spectra.NORSOK_FREQ_SCALE * (z / 10) ** (2 / 3) * (u / 10) ** -0.75
    closed = amp / c * G(1 / n) * G(m - 1 / n) / (n * G(m))
    s = lambda f: spectra.norsok(f, mean_speed=u, height=z)  # noqa: E731
    total = sum(integrate.quad(s, a, b, limit=400)[0] for a, b in ((0, 1e-3), (1e-3, 1.0), (1.0, np.inf)))
    assert total == pytest.approx(closed, rel=1e-5)


def _record_variance_std(h, duration):
    """Std of a record's mean of x^2 about sum a^2/2 over the random phases (see test_environment_waves)."""
    a, w = h.amplitude, h.omega
    sinc2 = lambda x: np.sinc(x * duration / (2 * math.pi)) ** 2  # noqa: E731
    var = np.sum((a**2 / 2) ** 2 * np.sinc(w * duration / math.pi) ** 2 / 2)
    i, j = np.triu_indices(len(a), 1)
    var += np.sum((a[i] * a[j]) ** 2 * (sinc2(w[i] - w[j]) + sinc2(w[i] + w[j])) / 2)
    return math.sqrt(var)


@pytest.mark.parametrize("kind", ["harris", "norsok"])
def test_gust_variance_and_spectrum_match_the_requested_spectrum(kind):
    speed, band, n, duration, fs = 10.0, (2e-3, 0.5), 400, 6 * 3600.0, 2.0
    wind = Wind(
        speed=speed,
        direction=0.3,
        coefficients=ProjectedAreaCoefficients(CYBERSHIP),
        gusts=kind,
        gust_band=band,
        n_gusts=n,
    )
    wind.reset(np.random.default_rng(21), duration)
    t = np.arange(0.0, duration, 1 / fs)
    gust = np.concatenate([wind.wind_speed(chunk) for chunk in np.array_split(t, 30)]) - speed
    assert gust.min() > -speed  # never clipped at zero here, so gust is the pure harmonic sum
    s = wind.gust_spectrum
    in_band = integrate.quad(s, *band, limit=400)[0]
    total = integrate.quad(s, 0, band[0], limit=200)[0] + in_band + integrate.quad(s, band[1], np.inf, limit=400)[0]
    # Stated sampling error: harmonic placement (std over bins) and the finite record (as for waves).
    df = (band[1] - band[0]) / n
    fine = s(np.linspace(*band, n * 100).reshape(n, 100))
    std = math.hypot(math.sqrt(np.sum(df**2 * fine.var(axis=1))), _record_variance_std(wind._gust, duration))
    assert 4 * std < 0.05 * in_band
    assert np.var(gust) == pytest.approx(in_band, abs=4 * std)
    print(f"{kind}: sigma {math.sqrt(np.var(gust)):.3f} m/s; the band holds {in_band / total:.1%} of the variance")
    # Welch (scipy.signal): energies in frequency bands follow S(f) to 8 %.
    f, pxx = signal.welch(gust, fs=fs, nperseg=8192)
    step = f[1] - f[0]
    for a, b in ((0.004, 0.02), (0.02, 0.08), (0.08, 0.3)):
        sel = (f >= a) & (f < b)
        expected = integrate.quad(s, f[sel][0] - step / 2, f[sel][-1] + step / 2, limit=200)[0]
        assert np.sum(pxx[sel]) * step == pytest.approx(expected, rel=0.08), (kind, a, b)


def test_no_wind_no_load_even_for_a_moving_hull():
    for coefficients in (ProjectedAreaCoefficients(CYBERSHIP), BlendermannCoefficients(CONTAINER)):
        calm = Wind(speed=0.0, direction=1.0, coefficients=coefficients, gusts="harris")
        calm.reset(np.random.default_rng(0), 100.0)
        assert calm(3.0, (1.0, 2.0, 0.4), (0.2, 0.05, 0.01)) == (0.0, 0.0, 0.0)
    # Without the still-air subtraction a hull moving with the air feels nothing either.
    wind = Wind(speed=3.0, direction=0.5, coefficients=ProjectedAreaCoefficients(CYBERSHIP), subtract_still_air=False)
    psi = 0.2
    vx, vy = 3 * math.cos(0.5), 3 * math.sin(0.5)
    u, v = math.cos(psi) * vx + math.sin(psi) * vy, -math.sin(psi) * vx + math.cos(psi) * vy
    assert wind(0.0, (0, 0, psi), (u, v, 0.0)) == (0.0, 0.0, 0.0)


def test_head_and_beam_wind_on_a_hull_at_rest():
    """X = -rho/2 V^2 A_F c_x (wind from ahead), Y = -rho/2 V^2 A_L c_y (wind towards -y): the air pushes downwind."""
    coefficients = ProjectedAreaCoefficients(CYBERSHIP)
    speed = 4.0
    head = Wind(speed=speed, direction=math.pi, coefficients=coefficients)
    x, y, n = head(0.0, (0, 0, 0), (0, 0, 0))
    assert x == pytest.approx(-0.5 * RHO_AIR * speed**2 * CYBERSHIP.frontal_area * coefficients.cx, rel=1e-12)
    assert y == pytest.approx(0.0, abs=1e-12) and n == pytest.approx(0.0, abs=1e-12)
    beam = Wind(speed=speed, direction=-math.pi / 2, coefficients=coefficients)
    x, y, n = beam(0.0, (0, 0, 0), (0, 0, 0))
    assert y == pytest.approx(-0.5 * RHO_AIR * speed**2 * CYBERSHIP.lateral_area * coefficients.cy, rel=1e-12)
    assert abs(x) < 1e-12 and abs(n) < 1e-12
    # The load turns with the hull: headed into that wind (psi = 90 deg) it is a head wind.
    x90, y90, _ = beam(0.0, (0, 0, math.pi / 2), (0, 0, 0))
    assert x90 == pytest.approx(-0.5 * RHO_AIR * speed**2 * CYBERSHIP.frontal_area * coefficients.cx, rel=1e-12)


def test_blendermann_coefficients_published_values_and_symmetry():
    """Blendermann (1994) container ship: C_X(0) = -CD_l,AF(0) = -0.55, C_Y(90 deg) = CD_t = 0.90,
    C_N(90 deg) = s_L / L_oa * CD_t; C_Y and C_N odd, C_X even in gamma."""
    c = BlendermannCoefficients(CONTAINER)
    assert c.coefficients(0.0)[0] == pytest.approx(-0.55)
    assert c.coefficients(math.pi)[0] == pytest.approx(0.55)
    cx, cy, cn = c.coefficients(math.pi / 2)
    assert cy == pytest.approx(0.90) and cn == pytest.approx(CONTAINER.wind_centroid_x / CONTAINER.length * 0.90)
    assert abs(cx) < 1e-15
    for g in np.linspace(0.1, 3.0, 9):
        a, b = c.coefficients(g), c.coefficients(-g)
        assert a[0] == pytest.approx(b[0]) and a[1] == pytest.approx(-b[1]) and a[2] == pytest.approx(-b[2])
    assert c.heel_lever == pytest.approx(1.4 * CONTAINER.wind_centroid_height)


@pytest.mark.slow
def test_unpowered_hull_drifts_downwind_at_the_speed_where_damping_balances_the_wind():
    """Beam wind on the CyberShip at rest: steady sway v solves d22 v = Y(v) (brentq), with
    Y(v) = -rho/2 A_L c_y [(V + v)^2 + v^2] (relative wind minus still air)."""
    speed = 1.5
    coefficients = ProjectedAreaCoefficients(CYBERSHIP)
    wind = Wind(speed=speed, direction=-math.pi / 2, coefficients=coefficients)
    # The steady state of MuJoCo's Euler step is the ODE's equilibrium whatever the step: a coarse one is fine.
    plant = Plant(model_path("cybership/scene.xml"), PlanarShip(PAPER_B), timestep=0.02)
    log = simulate(
        plant,
        CommandSchedule([0.0], [[0.0, 0.0]], period=0.1),
        None,
        duration=400.0,
        control_period=0.1,
        q0=[0, 0, 0],
        nu0=[0, 0, 0],
        load=wind,
    )
    k = 0.5 * RHO_AIR * CYBERSHIP.lateral_area * coefficients.cy
    v_ss = brentq(lambda v: PAPER_B.d22 * v + k * ((speed + v) ** 2 + v**2), -speed, 0.0, xtol=1e-15)
    # Sway time constant m22 / d22 = 35 s: after 400 s the transient is e^-11 of it.
    assert log.column("v")[-1] == pytest.approx(v_ss, rel=1e-4)
    assert abs(log.column("psi")[-1]) < 1e-9 and abs(log.column("u")[-1]) < 1e-9


def test_same_seed_same_gusts():
    a = Wind(speed=8.0, coefficients=ProjectedAreaCoefficients(CYBERSHIP), gusts="norsok")
    b = Wind(speed=8.0, coefficients=ProjectedAreaCoefficients(CYBERSHIP), gusts="norsok")
    a.reset(np.random.default_rng(3), 10.0)
    b.reset(np.random.default_rng(3), 10.0)
    t = np.linspace(0, 100, 11)
    assert np.array_equal(a.wind_speed(t), b.wind_speed(t))
    with pytest.raises(ValueError, match="unknown gust spectrum"):
        Wind(speed=8.0, coefficients=ProjectedAreaCoefficients(CYBERSHIP), gusts="davenport")
