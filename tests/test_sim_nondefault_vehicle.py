"""A non-default helicopter in the closed loop: the controller's operating point and yaw
feedforward come from the model by one mapping (ControllerTrim::from_model, C++), used by the
closed loop and by Python's ControllerTrim.from_trim / fly_truth alike."""
from __future__ import annotations

import math

import numpy as np
import pytest

import snaphover as sh
from snaphover import scenarios

# The example: a longer tail arm and a slower rotor. Both change the yaw feedforward (tail
# thrust per rad/s of rotor speed ~ 1 / tail_arm, its lag = rotor_speed_tau). With the DC motor a
# 0.2 s rotor needs R_m = 0.94 ohm (the rule of docs/model.md § Drivetrain), and its hover alone
# takes 4.15 V: a two-cell battery gives it the authority to climb.
PARAMS = dict(tail_arm=0.17 * 1.3, rotor_speed_tau=0.2, battery_voltage=8.4)


def _params(drivetrain: str) -> sh.HelicopterParams:
    return sh.HelicopterParams(drivetrain=drivetrain, **PARAMS)


def _height_step(params, from_model: bool, feedforward: bool = True):
    # Truth feedback, calm, a 0.2 m height step at t = 0.5 s, 3 s.
    s = scenarios.snapshot_2d(camera_enabled=False, horizontal_source="truth", initial_velocity_ned=[0.0, 0.0, 0.0],
                              wind_enabled=False, vibration_enabled=False, duration=3.0)
    s.config.helicopter = params
    controller = sh.ControllerConfig.default()
    if from_model:
        s.config.controller_trim_from_model = True
    else:
        heli = sh.Helicopter(params)
        trim = heli.trim_hover()
        controller = controller.with_trim(trim, heli.linearize(trim), params)
        s.config.controller_trim_from_model = False
    if not feedforward:
        s.config.controller_trim_from_model = False
        heli = sh.Helicopter(params)
        trim = heli.trim_hover()
        controller = controller.with_trim(trim, heli.linearize(trim), params)
        controller.trim.tail_per_rotor_speed = 0.0
        controller.trim.tail_feedforward_inertia = 0.0
    s.config.controller = controller
    s.config.climb_rate = 0.5  # the reference ramps to the new height at 0.5 m/s
    s.config.events = [sh.Event(0.5, sh.EventKind.height_target, 1.2)]
    return s.run()


@pytest.mark.parametrize("drivetrain", ["dc_motor", "ideal"])
def test_the_loop_and_python_map_a_changed_vehicle_to_the_same_controller(drivetrain):
    # Catches: a second, partial copy of the model -> controller mapping (the defect: the loop
    # copied six trim fields and kept the default vehicle's feedforward). The loop deriving the
    # trim itself and Python handing it ControllerTrim.from_trim's result must fly identically.
    params = _params(drivetrain)
    a = _height_step(params, from_model=True)
    b = _height_step(params, from_model=False)
    assert a.ok and b.ok, (a.status, b.status)
    for name in ("position", "euler", "rotor_speed", "command"):
        np.testing.assert_array_equal(a[name], b[name], err_msg=name)


def test_from_trim_follows_the_changed_vehicle():
    # Independent expectations: the steady feedforward is the torque slope over the tail arm,
    # dQ/dOmega / l_tr, with dQ/dOmega = 2 Q / Omega at hover (Q ~ Omega^2); the lead-lag's lag
    # is the rotor-speed time constant, its lead the tail-motor lag; the spin-up term I_r / l_tr.
    params = _params("dc_motor")
    heli = sh.Helicopter(params)
    trim = heli.trim_hover()
    heli.reset(trim)
    torque = heli.rotor_outputs().torque
    t = sh.ControllerTrim.from_trim(trim, heli.linearize(trim), params)
    assert t.tail_per_rotor_speed == pytest.approx(2 * torque / trim.state.rotor_speed / params.tail_arm, rel=1e-3)
    assert t.tail_feedforward_tau == params.rotor_speed_tau == 0.2
    assert t.tail_feedforward_lead == params.tail_rotor_tau
    assert t.tail_feedforward_inertia == pytest.approx(params.rotor_inertia / params.tail_arm, rel=1e-12)
    assert t.rotor_speed == trim.controls.rotor_speed and t.measured_rotor_speed == trim.state.rotor_speed


def test_a_changed_vehicle_climbs_without_yawing():
    # Catches: a feedforward fitted to the default vehicle on another one (the defect measured a
    # 36 deg heading swing in this step). The feedforward cancels the main-rotor torque and the
    # drivetrain's reaction that the climb's rotor-speed change brings; it must remove at least
    # three quarters of the heading swing that the same step gives without it.
    params = _params("dc_motor")
    with_ff = _height_step(params, from_model=True)
    without = _height_step(params, from_model=False, feedforward=False)
    assert with_ff.ok, with_ff.status
    assert np.abs(with_ff.height[-10:] - 1.2).max() < 0.02  # the climb itself happened
    swing = math.degrees(np.ptp(np.unwrap(with_ff.euler[:, 2])))
    bare = math.degrees(np.ptp(np.unwrap(without.euler[:, 2]))) if without.ok else math.inf
    assert swing < 0.25 * bare, (swing, bare)


@pytest.mark.parametrize("seed", [0, 1])
def test_the_height_filter_takes_gravity_from_the_vehicle(seed):
    # The 3D loop's height filter integrates the accelerometer's specific force plus gravity
    # (eq 11-12): it must be the vehicle's. On a 3.71 m/s^2 planet the height estimate holds
    # the 2 cm rms bound as on Earth (in calm air: in gusts the lighter-loaded rotor swings the
    # height twice as much, and the estimate's error grows with the swing). Catches a filter on
    # standard gravity (then the estimate is off by metres: 6.1 m/s^2 integrated twice).
    for gravity in (9.81, 3.71):
        r = scenarios.snapshot_3d(seed=seed, overrides={"helicopter.gravity": gravity, "duration": 6.0,
                                                        "wind_enabled": False}).run()
        assert r.ok, r.status
        assert r.summary()["height_estimate_rms_error"] < 0.02, gravity
