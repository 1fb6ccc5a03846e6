"""The gust conditions the paper leaves unstated, each a setting, against independent
expectations: the Dryden spectra at the convection speed (Welch PSD), the MIL-F-8785C formulas
at the chosen height floor, a gust that is zero where it is switched off, and the delay of the
rotor-speed and tail channels read off the servo response."""
from __future__ import annotations

import numpy as np
import pytest
from scipy import signal

import snaphover as sh
from snaphover import _core

FT = 0.3048


def welch_ratio(x, d, dt, band=(0.02, 5.0)):
    """Median over a band of the Welch PSD of x over the analytic PSD of Dryden d, per axis."""
    f, p = signal.welch(x, fs=1.0 / dt, nperseg=8192, axis=0)
    keep = (f > band[0]) & (f < band[1])
    return np.median(p[keep] / d.psd(f[keep]), axis=0)


@pytest.mark.parametrize("speed", [0.5, 2.0, 5.0])
def test_airspeed_convection_has_the_dryden_spectrum_at_that_speed(speed):
    # Started at another speed and set to `speed`: the series is Dryden's at V = speed (the
    # analytic PSD of a fixed-speed model), and its variance stays sigma^2.
    dt = 0.01
    g = sh.Dryden(convection="airspeed", airspeed=3.0, seed=4).generator(dt)
    g.set_convection_speed(speed)
    assert g.convection_speed == speed
    x = g.sample(400_000)
    fixed = sh.Dryden(airspeed=speed)
    np.testing.assert_allclose(welch_ratio(x, fixed, dt), 1.0, atol=0.08)
    np.testing.assert_allclose(x.std(axis=0), fixed.sigma, rtol=0.1)


def test_a_speed_change_keeps_the_field_and_its_variance():
    # The frozen field crossed faster: across the change the vertical gust moves as the field
    # does over one step of distance, 5 m/s * 0.01 s = 5 cm (the increment's std is
    # sigma_w sqrt(2 (1 - rho)), rho(xi) = (1 - xi / (2 L_w)) exp(-xi / L_w), the Dryden
    # lateral-form autocorrelation), not a fresh draw (sqrt(2) sigma_w); and the variance after
    # it is sigma^2.
    dt, seeds = 0.01, range(300)
    d = sh.Dryden(convection="airspeed", airspeed=0.5)
    steps = []
    for seed in seeds:
        g = d.replace(seed=seed).generator(dt)
        before = g.sample(500)
        g.set_convection_speed(5.0)
        after = g.sample(1)
        steps.append((before[-1], after[0]))
    steps = np.array(steps)
    xi, length = 5.0 * dt, d.scale_lengths[2]
    rho = (1.0 - xi / (2.0 * length)) * np.exp(-xi / length)
    expected = d.sigma[2] * np.sqrt(2.0 * (1.0 - rho))
    assert np.std(steps[:, 1, 2] - steps[:, 0, 2]) == pytest.approx(expected, rel=0.15)
    np.testing.assert_allclose(steps[:, 1].std(axis=0), d.sigma, rtol=0.15)


def test_the_floor_holds_and_fixed_convection_refuses_a_speed():
    g = sh.Dryden(convection="airspeed", airspeed_floor=0.7).generator(0.01)
    g.set_convection_speed(0.0)
    assert g.convection_speed == 0.7
    with pytest.raises(ValueError, match="convection speed"):
        g.set_convection_speed(float("nan"))
    with pytest.raises(ValueError, match="fixed"):
        sh.Dryden().generator(0.01).set_convection_speed(1.0)
    with pytest.raises(ValueError, match="airspeed_floor"):
        sh.Dryden(convection="airspeed", airspeed_floor=0.0)
    with pytest.raises(ValueError, match="convection"):
        sh.Dryden(convection="slow")


@pytest.mark.parametrize("floor, expected_ft", [(0.0, 1.0 / FT), (6.096, 20.0), (3.048, 10.0)])
def test_model_height_floor_sets_scale_lengths_and_intensities(floor, expected_ft):
    # MIL-F-8785C low altitude at the floored height h (ft): L_w = h, L_u = h / (0.177 +
    # 0.000823 h)^1.2, sigma_u = sigma_w / (0.177 + 0.000823 h)^0.4, written out here.
    d = sh.Dryden(w20=5.0, height=1.0, min_model_height=floor)
    h = expected_ft
    base = 0.177 + 0.000823 * h
    np.testing.assert_allclose(d.scale_lengths, [h / base**1.2 * FT, h / base**1.2 * FT, h * FT], rtol=1e-12)
    np.testing.assert_allclose(d.sigma, [0.5 / base**0.4, 0.5 / base**0.4, 0.5], rtol=1e-12)
    with pytest.raises(ValueError, match="model height"):
        sh.Dryden(height=0.0, min_model_height=0.0)


@pytest.mark.parametrize("off", ["vertical_gusts", "horizontal_gusts"])
def test_a_gust_switched_off_is_zero_and_the_others_unchanged(off):
    on = sh.Dryden(seed=7).sample(5000, dt=0.001, rates=True)
    cut = sh.Dryden(seed=7, **{off: False}).sample(5000, dt=0.001, rates=True)
    zero, same = ([2], [0, 1]) if off == "vertical_gusts" else ([0, 1], [2])
    assert not cut[:, zero].any()
    np.testing.assert_array_equal(cut[:, same], on[:, same])
    np.testing.assert_array_equal(cut[:, 3:], on[:, 3:])


def short_2d(**settings):
    return sh.scenarios.get("snapshot-2d", seed=1, overrides={"duration": 2.0, **settings})


def test_closed_loop_convection_follows_the_airspeed_a_frame_late():
    # The airspeed |v - mean wind| from the truth telemetry, one frame earlier (the most frames
    # the 40 ms delay lets the loop draw ahead, less one), floored: the speed the gusts of each
    # frame were convected at. Catches a convection speed not fed from the vehicle, a wrong lag
    # (overlap and serial would then differ too), or the floor not applied.
    mean = np.array([0.5, -0.3, 0.0])
    r = short_2d(**{"wind.convection": "airspeed", "wind.airspeed_floor": 0.6, "wind.mean_wind_ned": mean}).run()
    assert r.ok, r.status
    airspeed = np.linalg.norm(r.velocity - mean, axis=1)
    expected = np.maximum(np.r_[airspeed[0], airspeed[:-1]], 0.6)
    np.testing.assert_allclose(r.gust_convection_speed, expected, rtol=1e-12)
    assert expected.max() > 1.5 and (expected == 0.6).any()  # both regimes were exercised
    serial = short_2d(**{"wind.convection": "airspeed", "wind.airspeed_floor": 0.6, "wind.mean_wind_ned": mean,
                         "overlap_render": False}).run()
    for name in r:
        np.testing.assert_array_equal(r[name], serial[name], err_msg=name)


def test_closed_loop_fixed_convection_reports_its_speed_and_no_wind_none():
    r = short_2d().run()
    np.testing.assert_array_equal(r.gust_convection_speed, 5.0)
    assert np.isnan(short_2d(wind_enabled=False).run().gust_convection_speed).all()


def test_closed_loop_wind_has_no_vertical_gust_when_it_is_off():
    # The wind the dynamics fly through (telemetry, each frame's first step): the mean wind's
    # down component exactly, while the horizontal gusts stay those of the default run.
    on = short_2d(**{"wind.mean_wind_ned": [0.0, 0.0, 0.2]}).run()
    off = short_2d(**{"wind.mean_wind_ned": [0.0, 0.0, 0.2], "wind.vertical_gusts": False}).run()
    np.testing.assert_array_equal(off.wind[:, 2], 0.2)
    assert np.abs(on.wind[:, 2] - 0.2).max() > 0.05
    np.testing.assert_array_equal(off.wind[:, :2], on.wind[:, :2])


def servo_response(delay_rotor_and_tail):
    p = sh.HelicopterParams(delay_rotor_and_tail=delay_rotor_and_tail)
    heli = _core.Helicopter(p)
    trim = heli.trim_hover()
    heli.reset(trim)
    command = _core.Controls()
    command.d_lon, command.d_lat = trim.controls.d_lon + 0.01, trim.controls.d_lat + 0.01
    command.rotor_speed, command.tail_thrust = trim.controls.rotor_speed + 10.0, trim.controls.tail_thrust + 0.01
    moved = []
    for _ in range(60):
        heli.step(command, np.zeros(3))
        out, fill = heli.state.servo, trim.controls
        servo = np.array([out.d_lon - fill.d_lon, out.d_lat - fill.d_lat, out.rotor_speed - fill.rotor_speed,
                          out.tail_thrust - fill.tail_thrust])
        moved.append(np.abs(servo) > 1e-12)
    first = np.argmax(np.array(moved), axis=0)  # the first step each servo output moves
    return first


def test_rotor_and_tail_delay_switch():
    # The servo outputs start to move on the step their command leaves the delay line: after
    # 40 steps with the 40 ms delay on 1 ms steps, on the first step without it. The cyclic keeps its delay.
    delayed = servo_response(True)
    direct = servo_response(False)
    assert list(delayed) == [40, 40, 40, 40]
    assert list(direct) == [40, 40, 0, 0]
