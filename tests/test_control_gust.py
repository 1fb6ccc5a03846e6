"""Rotor-load gust feedforward (control/rotor_load.hpp): the observer's thrust and torque
against the helicopter model's own rotor solution and the hover numbers of
docs/model.md § The H-610 and its parameters, and what the feedforward does to a vertical gust
step."""
from __future__ import annotations

import json

import numpy as np
import pytest

import snaphover as sh
from snaphover import control, scenarios


@pytest.fixture(scope="module")
def hover():
    heli = sh.Helicopter()
    trim = heli.trim_hover(1.0)
    heli.reset(trim)
    return heli, trim


def test_hover_thrust_coefficient_matches_spec():
    model = control.RotorLoadModel()
    # docs/model.md § The H-610 and its parameters: hover C_T = 0.00298, induced velocity 2.04 m/s
    # at 302 rad/s.
    ct = model.axial_thrust_coefficient(0.0)
    assert ct == pytest.approx(0.00298, rel=0.01)
    assert model.thrust(ct, 302.0) == pytest.approx(0.981, rel=0.01)
    # Momentum theory: lambda = sqrt(C_T / 2) in hover, v_i = lambda Omega R.
    assert np.sqrt(ct / 2) * 302.0 * 0.175 == pytest.approx(2.04, rel=0.01)
    # Climbing (mu_z < 0) unloads the fixed-pitch rotor, descending loads it.
    assert model.axial_thrust_coefficient(-0.02) < ct < model.axial_thrust_coefficient(0.02)


@pytest.mark.parametrize("w_air", [-1.0, -0.4, 0.3, 0.8])
@pytest.mark.parametrize("rotor_speed", [260.0, 302.0, 340.0])
def test_observer_reads_the_model_rotor_from_the_accelerometer(hover, w_air, rotor_speed):
    # The model solves the inflow iteratively with the full force vector; the observer has only
    # the body-z specific force and the rotor speed and uses the closed-form hover relations.
    heli, trim = hover
    state = trim.state
    state.rotor_speed = rotor_speed
    heli.reset(state, trim.controls)
    wind = np.array([0.0, 0.0, -w_air])  # vertical air speed through the disc w_air (down +)
    model = control.RotorLoadModel(heli.params)
    f_z = heli.specific_force_body(wind)[2]
    truth = heli.rotor_outputs(wind)
    ct = model.thrust_coefficient(f_z, rotor_speed)
    assert ct == pytest.approx(truth.thrust_coefficient, rel=2e-3)
    assert model.torque(model.torque_coefficient(ct), rotor_speed) == pytest.approx(truth.torque, rel=5e-3)
    # The thrust the observer expects for that axial flow (here all of it the vehicle's own).
    mu_z = w_air * np.cos(trim.roll) / (rotor_speed * heli.params.rotor_radius)
    assert model.axial_thrust_coefficient(mu_z) == pytest.approx(truth.thrust_coefficient, rel=5e-3)


def test_calm_hover_gives_no_correction():
    c = control.ControllerConfig.default()
    g = c.gust
    g.yaw = g.height = True
    c.gust = g
    heli = sh.Helicopter()
    trim = heli.trim_hover(1.0)
    heli.reset(trim)
    ctl = control.CascadedController(c.with_trim(trim, heli.linearize(trim), heli.params), control.RotorLoadModel(heli.params))
    f_z = heli.specific_force_body()[2]
    for _ in range(50):
        ctl.observe_rotor_load(f_z, trim.controls.rotor_speed, 0.0, 1e-3)
    u = ctl.update_inner(np.array([trim.roll, trim.pitch, 0.0]), np.zeros(3), 0.0, 0.0, 0.0, 1e-3)
    assert u.rotor_speed == pytest.approx(trim.controls.rotor_speed, abs=1e-3)
    assert u.tail_thrust == pytest.approx(trim.controls.tail_thrust, abs=1e-6)


def _updraft_peaks(config, params, on):
    # A 0.5 m/s updraft from t = 1 s (a 0.1 s raised-cosine rise: an instant step through the
    # lead would ask the rotor speed for more than its servo's 5000 rad/s^2), truth feedback.
    t = np.arange(4000) * 1e-3
    rise = np.clip((t - 1.0) / 0.1, 0.0, 1.0)
    wind = np.zeros((4000, 3))
    wind[:, 2] = -0.5 * (0.5 - 0.5 * np.cos(np.pi * rise))
    c = config.copy()
    g = c.gust
    g.yaw, g.height = on
    c.gust = g
    h = control.fly_truth(c, 4.0, wind=wind, params=params)
    assert h.finite, h.status
    d = h.to_dict()
    return np.abs(np.unwrap(d["psi"])).max(), np.abs(-np.asarray(d["z"]) - 1.0).max()


def test_yaw_feedforward_cuts_the_heading_response_to_an_updraft_step():
    # Catches: a gust torque estimate with the wrong sign or scale, or a correction that does
    # not reach the tail. The feedback alone needs the heading error to grow before it pushes
    # back; the feedforward reads the torque itself and acts after the actuator delay, so it
    # must remove more than half of the excursion. The scenarios' gains, default (DC) vehicle.
    c = scenarios.scenario_controller()
    params = sh.HelicopterParams()
    off = _updraft_peaks(c, params, (False, False))
    on = _updraft_peaks(c, params, (True, False))
    assert off[0] > 2 * on[0], (off, on)
    assert off[0] > 0.005  # the step is a real disturbance without it (0.3 deg)


def test_height_feedforward_cuts_the_height_response_to_an_updraft_step():
    # Catches: a gust thrust estimate with the wrong sign or scale, or a rotor-speed correction
    # with the wrong sign. On the ideal drivetrain (with the DC motor its fast rotor-speed
    # corrections yaw the fuselage, so the scenarios leave it off): more than half of the
    # height excursion removed, for the same reason as the yaw correction.
    params = sh.HelicopterParams(drivetrain="ideal")
    c = control.ControllerConfig.default()
    g = c.gust
    g.height_lead, g.height_lag = 0.1, 0.03
    c.gust = g
    off = _updraft_peaks(c, params, (False, False))
    on = _updraft_peaks(c, params, (False, True))
    assert off[1] > 2 * on[1], (off, on)
    assert off[1] > 0.02  # 2 cm without it


def test_gust_settings_validate_and_round_trip():
    c = control.ControllerConfig.default()
    assert not c.gust.yaw and not c.gust.height  # the package default: off
    g = c.gust
    g.yaw_lag = -0.1
    c.gust = g
    with pytest.raises(ValueError, match="gust.yaw_lag"):
        c.validate()
    s = scenarios.scenario_controller()
    data = json.loads(s.to_json())
    assert data["gust"]["yaw"] is scenarios.SCENARIO_GAINS["gust.yaw"]
    assert data["gust"]["height"] is scenarios.SCENARIO_GAINS["gust.height"]
    back = control.ControllerConfig.from_dict(data)
    assert back.to_dict() == s.to_dict()
    with pytest.raises(ValueError, match="gust.yaw must be true or false"):
        control.ControllerConfig.from_dict({"gust": {"yaw": 1}})
    with pytest.raises(ValueError, match="unknown field"):
        control.ControllerConfig.from_dict({"gust": {"lead": 0.1}})
    with pytest.raises(ValueError, match="rotor_speed"):
        ctl = control.CascadedController(s)
        ctl.observe_rotor_load(-9.81, 0.0, 0.0, 1e-3)
    model = control.RotorLoadModel()
    with pytest.raises(ValueError, match="rotor_speed"):
        model.thrust_coefficient(-9.81, 0.0)
    with pytest.raises(ValueError, match="specific_force_z"):
        model.thrust_coefficient(float("nan"), 300.0)
    with pytest.raises(ValueError, match="mass"):
        control.RotorLoadModel(sh.HelicopterParams(mass=-0.1))


def test_with_gains_applies_dotted_keys_and_refuses_unknown_ones():
    base = control.ControllerConfig.default()
    c = scenarios.with_gains(base, {"yaw.kp": 0.02, "gust.yaw_lead": 0.07, "rotor_command_lag": 0.01})
    assert (c.yaw.kp, c.gust.yaw_lead, c.rotor_command_lag) == (0.02, 0.07, 0.01)
    assert base.yaw.kp != 0.02  # a copy: the input is left alone
    for bad in ({"yaw.kpp": 1.0}, {"nope": 1.0}, {"a.b.c": 1.0}, {"to_dict": 1.0}):
        with pytest.raises(ValueError, match="unknown controller setting"):
            scenarios.with_gains(base, bad)
    with pytest.raises(ValueError, match="kp"):
        scenarios.with_gains(base, {"yaw.kp": -1.0})
