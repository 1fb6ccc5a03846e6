"""Dryden turbulence and rotor vibration against independent expectations: the MIL-F-8785C
formulas written out here, the analytic spectra (Welch PSD), the variance, and calculus."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import integrate, signal

import snaphover as sh

FT = 0.3048


def mil_f_8785c(w20, height_m):
    """The low-altitude formulas with libm pow, in the standard's own units (ft)."""
    h = max(height_m / FT, 10.0)
    base = 0.177 + 0.000823 * h
    l_w, l_u = h * FT, h / base**1.2 * FT
    sigma_w = 0.1 * w20
    sigma_u = sigma_w / base**0.4
    return np.array([sigma_u, sigma_u, sigma_w]), np.array([l_u, l_u, l_w])


@pytest.mark.parametrize("height", [0.0, 1.0, 3.048, 10.0, 100.0, 300.0])
def test_intensities_and_scale_lengths_follow_the_standard(height):
    d = sh.Dryden(w20=5.0, height=height)
    sigma, length = mil_f_8785c(5.0, height)
    np.testing.assert_allclose(d.sigma, sigma, rtol=1e-13)
    np.testing.assert_allclose(d.scale_lengths, length, rtol=1e-13)
    assert d.model_height == pytest.approx(max(height, 10 * FT))


def test_paper_scenario_numbers():
    d = sh.Dryden(w20=5.0, height=1.0, airspeed=5.0)
    # 1 m is below 10 ft: L_w = 10 ft, sigma_w = 0.5 m/s, L_u = 75.6 ft, sigma_u = 0.98 m/s.
    assert d.scale_lengths[2] == pytest.approx(3.048)
    assert d.scale_lengths[0] == pytest.approx(23.05, abs=0.01)
    assert d.sigma[2] == pytest.approx(0.5)
    assert d.sigma[0] == pytest.approx(0.9815, abs=1e-4)
    assert d.convection_speed == 5.0


def test_convection_speed_is_max_of_airspeed_and_mean_wind():
    assert sh.Dryden(airspeed=2.0, mean_wind_ned=(6.0, 8.0, 0.0)).convection_speed == pytest.approx(10.0)
    assert sh.Dryden(airspeed=12.0, mean_wind_ned=(6.0, 8.0, 0.0)).convection_speed == 12.0
    assert sh.Dryden(airspeed=0.0, mean_wind_ned=(0.0, 3.0, 0.0)).convection_speed == 3.0


def test_analytic_psd_integrates_to_variance():
    d = sh.Dryden(w20=5.0, height=2.0, airspeed=3.0)
    for axis in range(3):
        total, _ = integrate.quad(lambda f, axis=axis: d.psd(f)[axis], 0, np.inf, limit=400)
        assert total == pytest.approx(d.sigma[axis] ** 2, rel=1e-6)


@pytest.mark.parametrize("dt", [0.01, 0.1, 0.5, 2.0])
def test_sample_std_matches_sigma_at_any_dt(dt):
    d = sh.Dryden(w20=5.0, height=1.0, airspeed=5.0, seed=3)
    # Long enough for ~2000 correlation times of the slowest axis (T_u = 4.6 s).
    n = int(max(2**17, 20000.0 / dt))
    x = d.sample(n, dt)
    np.testing.assert_allclose(x.std(axis=0), d.sigma, rtol=0.05)
    np.testing.assert_allclose(x.mean(axis=0), 0.0, atol=0.1 * d.sigma.max())


@pytest.mark.parametrize("airspeed, dt", [(50.0, 5.0), (500.0, 1.0)])
def test_steps_far_longer_than_the_time_constants_stay_exact(airspeed, dt):
    # dt / T up to ~1e4 (rates) and ~160 (w): samples become independent but keep sigma.
    d = sh.Dryden(airspeed=airspeed, seed=12)
    x = d.sample(100_000, dt, rates=True)
    assert np.all(np.isfinite(x))
    np.testing.assert_allclose(x.std(axis=0), np.concatenate([d.sigma, d.sigma_rates]), rtol=0.05)


def test_welch_psd_matches_dryden_spectra_within_1p5_db():
    d = sh.Dryden(w20=5.0, height=1.0, airspeed=5.0, seed=0)
    dt = 0.02  # 50 Hz: aliasing at 2 Hz is below 0.02 dB
    x = d.sample(2**20, dt)
    f, pxx = signal.welch(x, fs=1 / dt, nperseg=8192, axis=0)  # 255 Hann segments, 6 mHz bins
    band = (f >= 0.02) & (f <= 2.0)
    error_db = 10 * np.log10(pxx[band] / d.psd(f[band]))
    assert np.abs(error_db).max() < 1.5
    assert np.abs(error_db.mean(axis=0)).max() < 0.1  # no bias overall


def test_autocovariance_of_u_is_exponential():
    # H_u is a first-order lag: R_u(tau) = sigma_u^2 exp(-tau / T_u), exactly, at any dt.
    d = sh.Dryden(seed=4, height=1.0, airspeed=5.0)
    dt = 0.5
    u = d.sample(400_000, dt)[:, 0]
    t_u = d.time_constants[0]
    for lag in (1, 4, 10):
        r = np.mean(u[:-lag] * u[lag:]) / np.mean(u * u)
        assert r == pytest.approx(math.exp(-lag * dt / t_u), abs=0.02)


def test_autocovariance_of_v_and_w_is_the_dryden_lateral_form():
    # Dryden lateral/vertical correlation: R(tau) = sigma^2 exp(-tau/T) (1 - tau/(2 T)), T = L/V.
    d = sh.Dryden(seed=8, height=1.0, airspeed=5.0)
    dt = 0.25
    x = d.sample(400_000, dt)
    for axis, lags in ((1, (2, 8, 20, 40)), (2, (1, 2, 4))):
        series, t = x[:, axis], d.time_constants[axis]
        for lag in lags:
            tau = lag * dt
            r = np.mean(series[:-lag] * series[lag:]) / np.mean(series * series)
            assert r == pytest.approx(math.exp(-tau / t) * (1 - tau / (2 * t)), abs=0.03)


def test_same_seed_identical_different_seeds_uncorrelated():
    a = sh.Dryden(seed=1).sample(200_000, 0.05)
    b = sh.Dryden(seed=1).sample(200_000, 0.05)
    c = sh.Dryden(seed=2).sample(200_000, 0.05)
    assert np.array_equal(a, b)
    gen = sh.Dryden(seed=1).generator(0.05)
    first = gen.sample(1000)
    gen.reset()
    assert np.array_equal(gen.sample(1000), first)
    for axis in range(3):
        # 10 000 s of data, T_u = 4.6 s: the cross-correlation's standard error is ~0.02.
        assert abs(np.corrcoef(a[:, axis], c[:, axis])[0, 1]) < 0.1
    # the three axes are independent of each other too
    assert abs(np.corrcoef(a[:, 0], a[:, 1])[0, 1]) < 0.1


def test_ned_frame_follows_mean_wind_direction():
    still = sh.Dryden(seed=5)
    np.testing.assert_array_equal(still.sample(100, 0.01, frame="ned"), still.sample(100, 0.01))
    east = sh.Dryden(seed=5, mean_wind_ned=(0.0, 4.0, 0.0), airspeed=0.0)
    wind, ned = east.sample(500, 0.01), east.sample(500, 0.01, frame="ned")
    np.testing.assert_allclose(ned[:, 1], wind[:, 0], atol=1e-15)  # u along east
    np.testing.assert_allclose(ned[:, 0], -wind[:, 1], atol=1e-15)  # v to its right: south
    np.testing.assert_array_equal(ned[:, 2], wind[:, 2])
    gen = east.generator(0.01)
    assert np.array_equal(gen.step(), ned[0])


def test_zero_w20_gives_no_gusts():
    assert not np.any(sh.Dryden(w20=0.0).sample(1000, 0.01))


def test_fields_are_readable_and_configure_the_core():
    d = sh.Dryden(w20=3.0, height=2.0, airspeed=1.5, seed=9, mean_wind_ned=(1, 2, 0))
    assert (d.w20, d.height, d.airspeed, d.seed, d.mean_wind_ned) == (3.0, 2.0, 1.5, 9, (1.0, 2.0, 0.0))
    p = d.params
    assert (p.w20, p.height, p.airspeed, p.seed) == (3.0, 2.0, 1.5, 9)
    np.testing.assert_array_equal(p.mean_wind_ned, [1, 2, 0])
    assert d.replace(seed=10).seed == 10


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"w20": float("nan")}, "w20"),
        ({"w20": -1.0}, "w20"),
        ({"height": float("nan")}, "height"),
        ({"height": -0.5}, "height"),
        ({"height": 400.0}, "height"),
        ({"airspeed": float("nan")}, "airspeed"),
        ({"airspeed": -2.0}, "airspeed"),
        ({"airspeed": 0.0}, "convection speed"),
        ({"mean_wind_ned": (0.0, float("inf"), 0.0)}, "mean_wind_ned"),
        ({"seed": -1}, "seed"),
    ],
)
def test_bad_parameters_raise_value_error_naming_them(kwargs, name):
    with pytest.raises(ValueError, match=name):
        sh.Dryden(**kwargs)


@pytest.mark.parametrize("dt", [0.0, -0.01, float("nan"), float("inf")])
def test_bad_dt_raises(dt):
    with pytest.raises(ValueError, match="dt"):
        sh.Dryden().sample(10, dt)


def test_negative_n_raises_and_zero_is_empty():
    with pytest.raises(ValueError, match="n must be non-negative"):
        sh.Dryden().sample(-1, 0.01)
    assert sh.Dryden().sample(0, 0.01).shape == (0, 3)


# -- rotor vibration -------------------------------------------------------------------------


def test_default_vibration_is_2g_3g_at_the_hover_rotor_speed():
    # Standalone, the rotor frequency is the default vehicle's hover trim (docs/model.md § The H-610
    # and its parameters: T = m g at about 302 rad/s), one number with the closed loop's, not a
    # second copy of it.
    v = sh.Vibration()
    trim_speed = sh.Helicopter().trim_hover().rotor_speed
    assert 300.0 < trim_speed < 303.0
    f = trim_speed / (2 * math.pi)
    assert v.frequency() == pytest.approx(f)  # ~48.0 Hz
    assert sh.wind.hover_rotor_speed() == pytest.approx(trim_speed)
    np.testing.assert_allclose(v.amplitude(), np.array([2, 2, 3]) * 9.81 / (2 * math.pi * f) ** 2)
    assert v.frequency(rotor_speed=250.0) == pytest.approx(250.0 / (2 * math.pi))
    assert sh.Vibration(frequency_hz=30.0).frequency(rotor_speed=250.0) == 30.0
    assert sh.Vibration(frequency_hz=0).frequency_hz is None


@pytest.mark.parametrize("freq", [None, 20.0, 55.0])
def test_vibration_displacement_amplitude_and_second_derivative(freq):
    v = sh.Vibration(frequency_hz=freq, horizontal_phase=0.3, vertical_phase=-1.1)
    f = v.frequency()
    t = np.linspace(0.0, 3.0 / f, 30001)  # three periods, densely
    x = v.offset(t)
    assert x.shape == (t.size, 3)
    expected = np.array([2 * 9.81, 2 * 9.81, 3 * 9.81]) / (2 * math.pi * f) ** 2
    np.testing.assert_allclose(np.abs(x).max(axis=0), expected, rtol=1e-6)
    np.testing.assert_allclose(x.mean(axis=0), 0.0, atol=1e-3 * expected.max())
    # Second derivative by central differences equals the stated accelerations (2 g, 3 g).
    h = t[1] - t[0]
    accel = (x[2:] - 2 * x[1:-1] + x[:-2]) / h**2
    np.testing.assert_allclose(accel, v.acceleration(t[1:-1]), atol=1e-4 * 9.81)
    np.testing.assert_allclose(np.abs(accel).max(axis=0), [2 * 9.81, 2 * 9.81, 3 * 9.81], rtol=1e-4)
    # Rotating imbalance: the horizontal offset has constant magnitude (x, y in quadrature).
    np.testing.assert_allclose(np.hypot(x[:, 0], x[:, 1]), expected[0], rtol=1e-12)


def test_vibration_offset_is_vectorised_over_any_shape():
    v = sh.Vibration()
    t = np.arange(12.0).reshape(3, 4) * 1e-3
    out = v.offset(t)
    assert out.shape == (3, 4, 3)
    np.testing.assert_array_equal(out[1, 2], v.offset(t[1, 2]))
    assert v.offset(0.0).shape == (3,)


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"horizontal_accel": -1.0}, "horizontal_accel"),
        ({"vertical_accel": float("nan")}, "vertical_accel"),
        ({"frequency_hz": -5.0}, "frequency_hz"),
        ({"horizontal_phase": float("inf")}, "horizontal_phase"),
    ],
)
def test_bad_vibration_parameters_raise(kwargs, name):
    with pytest.raises(ValueError, match=name):
        sh.Vibration(**kwargs)
    with pytest.raises(ValueError, match="rotor_speed"):
        sh.Vibration().offset(0.0, rotor_speed=-3.0)
    with pytest.raises(ValueError, match="t must be finite"):
        sh.Vibration().offset([0.0, float("nan")])


# -- rotational gusts ------------------------------------------------------------------------


def mil_rate_psd_per_hz(d, f):
    """MIL-F-8785C rotational spectra written out independently (one-sided, per Hz)."""
    sigma, length = mil_f_8785c(d.w20, d.height)
    v, b = d.convection_speed, d.span
    w = 2 * np.pi * f
    phi_p = sigma[2] ** 2 / (v * length[2]) * 0.8 * (np.pi * length[2] / (4 * b)) ** (1 / 3) / (
        1 + (4 * b * w / (np.pi * v)) ** 2
    )
    velocity = d.psd(f)
    phi_q = (w / v) ** 2 / (1 + (4 * b * w / (np.pi * v)) ** 2) * velocity[..., 2]
    phi_r = (w / v) ** 2 / (1 + (3 * b * w / (np.pi * v)) ** 2) * velocity[..., 1]
    return np.stack([2 * np.pi * phi_p, phi_q, phi_r], axis=-1)


def test_rate_spectra_follow_the_standard_and_integrate_to_sigma():
    d = sh.Dryden(w20=5.0, height=2.0, airspeed=4.0, span=0.35)
    f = np.logspace(-3, 2, 200)
    np.testing.assert_allclose(d.psd_rates(f), mil_rate_psd_per_hz(d, f), rtol=1e-12)
    for axis in range(3):
        total, _ = integrate.quad(lambda x, axis=axis: d.psd_rates(x)[axis], 0, np.inf, limit=500)
        assert math.sqrt(total) == pytest.approx(d.sigma_rates[axis], rel=1e-6)


def test_rate_samples_match_sigma_and_welch_psd():
    d = sh.Dryden(w20=5.0, height=1.0, airspeed=5.0, seed=6)
    dt = 0.02
    x = d.sample(2**21, dt, rates=True)
    assert x.shape == (2**21, 6)
    np.testing.assert_array_equal(x[:1000, :3], d.sample(1000, dt))  # rates do not disturb u, v, w
    np.testing.assert_allclose(x[:, 3:].std(axis=0), d.sigma_rates, rtol=0.05)
    f, pxx = signal.welch(x[:, 3:], fs=1 / dt, nperseg=8192, axis=0)
    band = (f >= 0.02) & (f <= 2.0)
    # q_g rises as f^2 below its corner, so at 0.02 Hz the power folded down from around the
    # 50 Hz sampling rate matters: compare with the spectrum of the exact samples,
    # sum_k S(|f + k fs|), which is what a correct generator must produce.
    fb, fs = f[band], 1 / dt
    aliased = sum(d.psd_rates(np.abs(fb + k * fs)) for k in range(-400, 401))
    error_db = 10 * np.log10(pxx[band] / aliased)
    assert np.abs(error_db).max() < 1.5
    # Signs: q_g = +(s/V)/(1 + T s) w_g and r_g = -(s/V)/(1 + T s) v_g: q follows dw/dt, r -dv/dt.
    assert np.corrcoef(x[:, 4], np.gradient(x[:, 2], dt))[0, 1] > 0.2
    assert np.corrcoef(x[:, 5], np.gradient(x[:, 1], dt))[0, 1] < -0.2
    assert abs(np.corrcoef(x[:, 3], x[:, 2])[0, 1]) < 0.05  # p_g has its own noise


def test_bad_span_raises():
    for span in (0.0, -1.0, float("nan")):
        with pytest.raises(ValueError, match="span"):
            sh.Dryden(span=span)


def test_the_old_mean_wind_name_warns_and_still_works():
    with pytest.warns(DeprecationWarning, match="mean_wind_ned"):
        d = sh.Dryden(mean_wind=(1.0, 2.0, 0.0))
    assert d.mean_wind_ned == (1.0, 2.0, 0.0)
    with pytest.warns(DeprecationWarning, match="mean_wind_ned"):
        assert d.mean_wind == (1.0, 2.0, 0.0)
    with pytest.raises(TypeError, match="not both"):
        sh.Dryden(mean_wind=(1.0, 0.0, 0.0), mean_wind_ned=(1.0, 0.0, 0.0))


def test_dryden_and_vibration_hold_the_core_params_and_take_their_fields_by_name():
    # One home for the field lists: the constructors take exactly the C++ structs' fields.
    import inspect
    import pickle

    for cls, fields in ((sh.Dryden, sh.wind.DRYDEN_FIELDS), (sh.Vibration, sh.wind.VIBRATION_FIELDS)):
        keywords = [p.name for p in inspect.signature(cls).parameters.values()
                    if p.kind is p.POSITIONAL_OR_KEYWORD]
        assert keywords == list(fields)
    d = sh.Dryden(w20=3.0, seed=7, convection="airspeed")
    assert d.params.w20 == 3.0 and d.params.seed == 7 and d.params.convection == sh.GustConvection.airspeed
    assert d.replace(seed=8).seed == 8 and d.seed == 7 and d.replace() == d and hash(d.replace()) == hash(d)
    assert pickle.loads(pickle.dumps(d)) == d
    with pytest.raises(AttributeError):
        d.w20 = 1.0
    v = sh.Vibration(frequency_hz=0)
    assert v.frequency_hz is None and pickle.loads(pickle.dumps(v)) == v and v.params.frequency_hz == 0.0
