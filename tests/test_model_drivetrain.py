"""The DC-motor drivetrain (docs/model.md § Drivetrain), checked against physics.

The fuselage feels the motor's reaction Q_m, the rotor (inertia I_r, speed Omega relative to
the fuselage) obeys I_r (Omega' - r') = Q_m - Q_mr, and the ESC turns the rotor-speed command
into the voltage V = k Omega_c + R_m Q_hover(Omega_c) / k. Each expectation below is derived
here from those equations and the rotor theory of docs/model.md § Rotor thrust and inflow,
independently of the C++.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.optimize

import snaphover as sh

DT = 1e-3


def _hover_rotor(params: sh.HelicopterParams):
    """Independent blade-element/momentum rotor at mu = 0 (docs/model.md § Rotor thrust and
    inflow): Q_mr(Omega, w_air) and T(Omega, w_air), w_air the body-z air speed (positive
    descending)."""
    R, rho = params.rotor_radius, params.air_density
    sigma = params.blades * params.blade_chord / (math.pi * R)
    a_sigma = params.lift_slope * sigma
    scale = rho * math.pi * R**4

    def coefficients(omega: float, w_air: float):
        mu_z = w_air / (omega * R)
        c0, c1 = a_sigma * params.blade_pitch / 6.0, a_sigma / 4.0
        # lambda = C_T / (2 |lambda - mu_z|), C_T = c0 + c1 (mu_z - lambda): normal working state.
        f = lambda lam: 2.0 * lam * abs(lam - mu_z) - (c0 + c1 * (mu_z - lam))  # noqa: E731
        lam = scipy.optimize.brentq(f, max(mu_z, 0.0) + 1e-12, 1.0, xtol=1e-15)
        ct = c0 + c1 * (mu_z - lam)
        cq = ct * (lam - mu_z) + sigma * params.profile_drag / 8.0
        return ct, cq

    def torque(omega: float, w_air: float = 0.0) -> float:
        return coefficients(omega, w_air)[1] * scale * R * omega**2

    def thrust(omega: float, w_air: float = 0.0) -> float:
        return coefficients(omega, w_air)[0] * scale * omega**2

    return torque, thrust


def _motor(params: sh.HelicopterParams):
    """R_m from the time-constant rule of docs/model.md § Drivetrain about the weight-carrying
    hover, the ESC and Q_m."""
    torque, thrust = _hover_rotor(params)
    omega_h = scipy.optimize.brentq(lambda w: thrust(w) - params.mass * params.gravity, 50.0, 1000.0, xtol=1e-12)
    damping = 2.0 * torque(omega_h) / omega_h  # dQ_hover/dOmega (Q ~ Omega^2 at mu = mu_z = 0)
    k = params.motor_constant
    r_m = k * k / (params.rotor_inertia / params.rotor_speed_tau - damping)

    def voltage(command: float) -> float:
        return min(max(k * command + r_m * torque(command) / k, 0.0), params.battery_voltage)

    def motor_torque(volts: float, omega: float) -> float:
        return k * (volts - k * omega) / r_m

    return r_m, voltage, motor_torque


def test_motor_resistance_and_hover_current_as_the_model_states():
    params = sh.HelicopterParams()
    assert params.drivetrain == "dc_motor"
    r_m, voltage, _ = _motor(params)
    heli = sh.Helicopter(params)
    assert heli.constants.motor_resistance == pytest.approx(r_m, rel=1e-6)
    assert r_m == pytest.approx(0.34, abs=0.01)  # docs/model.md § Drivetrain: 0.343 ohm
    trim = heli.trim_hover()
    heli.reset(trim)
    out = heli.rotor_outputs()
    # "hover then draws about 1.2 A at 3.4 V"
    assert out.motor_current == pytest.approx(1.2, abs=0.05)
    assert out.motor_voltage == pytest.approx(3.4, abs=0.05)
    assert out.motor_voltage == pytest.approx(voltage(trim.controls.rotor_speed), rel=1e-9)
    # In calm hover the motor's torque is the rotor's: Omega settles at its command.
    assert out.shaft_torque == pytest.approx(out.torque, rel=1e-9)
    assert trim.state.rotor_speed == pytest.approx(trim.controls.rotor_speed, rel=1e-12)


def test_drivetrain_choice_is_validated_and_round_trips():
    params = sh.HelicopterParams(drivetrain="ideal")
    assert params.drivetrain == "ideal" and params.to_dict()["drivetrain"] == "ideal"
    with pytest.raises(ValueError, match="dc_motor"):
        params.drivetrain = "hydraulic"
    assert params.drivetrain == "ideal"  # unchanged after the refusal
    with pytest.raises(ValueError, match="rotor_speed_tau"):
        sh.HelicopterParams(rotor_speed_tau=2.0)  # longer than the rotor's own aerodynamic time constant
    assert math.isnan(sh.Helicopter(params).constants.motor_resistance)


def test_yaw_angular_momentum_is_conserved_without_aerodynamics_or_tail():
    # No air, no tail, no gravity: the motor's torque acts between rotor and fuselage only, so
    # Izz r + I_r (r - Omega) (the rotor turns counter-clockwise seen from above) cannot change.
    params = sh.HelicopterParams(aerodynamics=False, gravity=0.0)
    heli = sh.Helicopter(params)
    state = heli.resting_on_ground()
    state.rates_body = np.array([0.0, 0.0, 0.7])
    state.rotor_speed = 150.0
    heli.reset(state, sh.Controls(0.0, 0.0, 320.0, 0.0))
    hist = heli.run(10_000, sh.Controls(0.0, 0.0, 320.0, 0.0))
    r, omega = hist["r"], hist["rotor_speed"]
    momentum = params.izz * r + params.rotor_inertia * (r - omega)
    assert omega[-1] > 1.5 * omega[0]  # the motor did spin the rotor up ...
    assert abs(r[-1] - r[0]) > 10.0  # ... and the fuselage reacted
    assert np.max(np.abs(momentum - momentum[0])) < 1e-9


def _controller_for_step(params, trim, rotor_offset: float, feedforward: bool, command_lag: float = 0.0):
    """A controller whose height PID is a pure gain holding a constant rotor-speed offset, and
    whose yaw PID is off: what the tail does is the yaw feedforward alone (or nothing)."""
    heli = sh.Helicopter(params)
    config = sh.ControllerConfig.default().with_trim(trim, heli.linearize(trim), params)
    config.height = sh.PidGains(kp=1.0, ki=0.0, kd=0.0, output_limit=math.inf)
    config.yaw = sh.PidGains(kp=0.0, ki=0.0, kd=0.0)
    if not feedforward:
        config.trim.tail_per_rotor_speed = 0.0
        config.trim.tail_feedforward_inertia = 0.0
    config.rotor_command_lag = command_lag
    return sh.CascadedController(config)


def _fly_rotor_step(params, offset: float, feedforward: bool, seconds: float = 1.0, command_lag: float = 0.0):
    heli = sh.Helicopter(params)
    trim = heli.trim_hover()
    heli.reset(trim)
    ctl = _controller_for_step(params, trim, offset, feedforward, command_lag)
    rows = []
    for i in range(int(round(seconds / DT))):
        s = heli.state
        c = ctl.update_inner(s.euler, s.rates_body, offset if i > 0 else 0.0, 0.0, 0.0, DT)
        heli.step(c)
        out = heli.rotor_outputs()
        s = heli.state
        rows.append((heli.time, s.rotor_speed, s.rates_body[2], s.euler[2], out.torque, s.tail_thrust))
    return trim, np.array(rows)


def test_rotor_speed_step_follows_one_time_constant_and_the_feedforward_cancels_the_spin_up_reaction():
    params = sh.HelicopterParams()
    offset = 0.01 * 301.58  # a 1 % rotor-speed command step at t = 1 ms
    trim, run = _fly_rotor_step(params, offset, feedforward=True)
    t, omega = run[:, 0], run[:, 1]
    # Expected: delay Td, then the servo lag tau_a and the rotor's tau in series:
    # Omega - Omega_0 = dOmega [1 - (tau e^{-s/tau} - tau_a e^{-s/tau_a}) / (tau - tau_a)], s = t - t0 - Td.
    t0, td, tau_a = DT, params.servo_delay, params.servo_tau

    def model(t_, tau):
        s = np.clip(t_ - t0 - td, 0.0, None)
        return offset * (1.0 - (tau * np.exp(-s / tau) - tau_a * np.exp(-s / tau_a)) / (tau - tau_a))

    (tau_fit,), _ = scipy.optimize.curve_fit(model, t, omega - trim.state.rotor_speed, p0=[0.08])
    assert tau_fit == pytest.approx(params.rotor_speed_tau, rel=0.05)
    # Without the feedforward the fuselage yaws with the reaction of spinning the rotor up
    # (I_r Omega') and the extra main-rotor torque; with it (tail thrust k W + (I_r / l_tr) dW/dt,
    # led by the tail-motor lag) it stays within a tenth of that.
    _, bare = _fly_rotor_step(params, offset, feedforward=False)
    swing = np.ptp(bare[:, 3])
    assert swing > math.radians(2.0)
    assert np.ptp(run[:, 3]) < 0.1 * swing


def test_a_rotor_command_lag_equal_to_the_tail_lag_lets_the_feedforward_cancel_large_steps():
    # A 10 % step (30 rad/s). The motor's reaction follows the voltage at once, the tail thrust
    # through its motor lag: without a lag on the command the feedforward must lead by a second
    # derivative of the command, which the tail servo's position and rate limits clip, so it
    # removes far less of the swing than for a small step; with the tail's lag on the rotor-speed
    # command (ControllerConfig.rotor_command_lag = tail_rotor_tau) the two arrive together and
    # the feedforward needs no lead at all.
    params = sh.HelicopterParams()
    offset = 30.0
    _, bare = _fly_rotor_step(params, offset, feedforward=False, seconds=0.6)
    _, led = _fly_rotor_step(params, offset, feedforward=True, seconds=0.6)
    _, lagged = _fly_rotor_step(params, offset, feedforward=True, seconds=0.6, command_lag=params.tail_rotor_tau)
    swing = np.ptp(bare[:, 3])
    assert np.ptp(lagged[:, 3]) < 0.05 * swing
    assert np.ptp(led[:, 3]) > 0.1 * swing  # the clipped lead


def test_fuselage_yaw_obeys_the_angular_momentum_balance_during_a_rotor_step():
    # (Izz + I_r) r - I_r Omega changes only by the integral of Q_mr - l_tr Y_tr: the fuselage's
    # yaw is the reaction to the rotor's spin-up plus the net aerodynamic torque.
    params = sh.HelicopterParams()
    _, run = _fly_rotor_step(params, 0.01 * 301.58, feedforward=False, seconds=0.6)
    t, omega, r, torque, tail = run[:, 0], run[:, 1], run[:, 2], run[:, 4], run[:, 5]
    momentum = (params.izz + params.rotor_inertia) * r - params.rotor_inertia * omega
    net = torque - params.tail_arm * tail
    integral = np.concatenate([[0.0], np.cumsum(0.5 * (net[1:] + net[:-1]) * np.diff(t))])
    change = momentum - momentum[0]
    assert np.max(np.abs(change)) > 1e-5  # a real exchange of momentum
    assert np.max(np.abs(change - integral)) < 1e-3 * np.max(np.abs(change))


@pytest.mark.parametrize("w_air", [0.5, -0.5])
def test_vertical_gust_steps_the_rotor_torque_at_once_and_the_body_torque_through_the_drivetrain(w_air):
    # A step of vertical air speed w_air (body z, + descending through the air) at constant
    # ESC voltage. The fuselage is made very stiff in yaw (Izz = 1 kg m^2) so that the shaft
    # balance I_r Omega' = Q_m - Q_mr is alone; the air speed is held exactly by wind that
    # follows the vehicle's own motion.
    params = sh.HelicopterParams(izz=1.0)
    heli = sh.Helicopter(params)
    trim = heli.trim_hover()
    heli.reset(trim)
    torque, _ = _hover_rotor(params)
    _, voltage, motor_torque = _motor(params)
    v0 = voltage(trim.controls.rotor_speed)
    before = heli.rotor_outputs()

    def wind_for(state):
        phi, theta, psi = state.euler
        rx = np.array([[1, 0, 0], [0, math.cos(phi), -math.sin(phi)], [0, math.sin(phi), math.cos(phi)]])
        ry = np.array([[math.cos(theta), 0, math.sin(theta)], [0, 1, 0], [-math.sin(theta), 0, math.cos(theta)]])
        rz = np.array([[math.cos(psi), -math.sin(psi), 0], [math.sin(psi), math.cos(psi), 0], [0, 0, 1]])
        rot = rz @ ry @ rx  # body -> NED (docs/model.md § Frames and signs)
        return rot @ (np.asarray(state.velocity_body) - np.array([0.0, 0.0, w_air]))

    heli.step(trim.controls, wind_for(heli.state))
    first = heli.rotor_outputs()
    omega_1 = heli.state.rotor_speed
    # Q_mr steps at once to the new inflow's torque; Q_m moves only as Omega does.
    assert first.torque == pytest.approx(torque(omega_1, w_air), rel=1e-3)  # air held to O(dt) within the step
    assert abs(first.torque - before.torque) > 0.004 * before.torque  # at constant Omega: dQ/dw ~ 1 %/(0.5 m/s)
    assert abs(first.shaft_torque - before.shaft_torque) < 0.01 * abs(first.torque - before.torque)
    series = []
    for _ in range(1500):
        heli.step(trim.controls, wind_for(heli.state))
        out = heli.rotor_outputs()
        series.append((heli.state.rotor_speed, out.shaft_torque, out.torque))
    omega, q_m, q_mr = np.array(series).T
    # The steady state of the equations of docs/model.md § Drivetrain: k (V - k Omega) / R_m =
    # Q_mr(Omega, w_air).
    omega_ss = scipy.optimize.brentq(lambda w: motor_torque(v0, w) - torque(w, w_air), 100.0, 600.0, xtol=1e-10)
    assert (omega_ss - trim.state.rotor_speed) * w_air < 0  # more load (descending): the rotor droops
    assert omega[-1] == pytest.approx(omega_ss, rel=1e-5)
    assert q_m[-1] == pytest.approx(torque(omega_ss, w_air), rel=1e-4)
    assert q_mr[-1] == pytest.approx(q_m[-1], rel=1e-4)
    # Monotone approach of the body torque (no overshoot beyond 1 % of the change).
    change = q_m[-1] - before.shaft_torque
    assert np.all((q_m - before.shaft_torque) / change < 1.01)


def test_trim_is_the_same_state_for_both_drivetrains_and_the_esc_command_absorbs_a_wind():
    for wind in ((0.0, 0.0, 0.0), (2.0, -1.0, 0.3)):
        trims = {d: sh.Helicopter(sh.HelicopterParams(drivetrain=d)).trim_hover(wind_ned=wind)
                 for d in ("dc_motor", "ideal")}
        a, b = trims["dc_motor"], trims["ideal"]
        assert a.residual < 1e-8 and b.residual < 1e-8
        assert np.allclose(a.state.euler, b.state.euler, atol=1e-12)
        assert a.state.rotor_speed == pytest.approx(b.state.rotor_speed, rel=1e-12)
        assert a.state.tail_thrust == pytest.approx(b.state.tail_thrust, rel=1e-10)
        if wind == (0.0, 0.0, 0.0):
            assert a.controls.rotor_speed == pytest.approx(a.state.rotor_speed, rel=1e-12)
        else:  # forward flight changes the torque: the ESC command differs from the speed
            assert abs(a.controls.rotor_speed - a.state.rotor_speed) > 0.01
