"""The C++ PID and cascaded controller: the discrete law, anti-windup, limits, the sign
conventions on the paper's linear models (eq 7/8; docs/model.md § Trim and linearisation),
configuration JSON and bad input."""
from __future__ import annotations

import collections
import json
import math

import numpy as np
import pytest
import scipy.linalg

import snaphover as sh

DT = 1e-3


# --- PID law ------------------------------------------------------------------------------
def test_proportional_integral_derivative_terms_follow_the_discrete_law():
    pid = sh.Pid(sh.PidGains(kp=2.0, ki=3.0, kd=0.5))
    errors = [0.1, 0.3, -0.2, 0.05]
    integral = 0.0
    previous = None
    for e in errors:
        integral += e * DT
        rate = 0.0 if previous is None else (e - previous) / DT
        expected = 2.0 * e + 3.0 * integral + 0.5 * rate
        assert pid.update(e, DT) == pytest.approx(expected, rel=1e-12)
        previous = e


def test_measured_rate_is_the_derivative_input_and_is_low_passed():
    tau = 0.01
    pid = sh.Pid(sh.PidGains(kd=1.0, tau_d=tau))
    # A step in the measured rate: the backward-Euler first-order filter gives
    # D_n = 1 - (tau / (tau + dt))^n.
    for n in range(1, 50):
        out = pid.update(0.0, 1.0, DT)
        assert out == pytest.approx(1.0 - (tau / (tau + DT)) ** n, rel=1e-12)
    # And a continuous-time check: after 5 tau the filter is within 1 % of the input.
    assert out > 0.99


def test_no_derivative_kick_with_measured_rate():
    pid = sh.Pid(sh.PidGains(kp=1.0, kd=10.0))
    pid.update(0.0, 0.0, DT)
    # A reference step changes the error but not the measured rate: only the P term jumps.
    assert pid.update(1.0, 0.0, DT) == pytest.approx(1.0)


def test_output_limit_and_conditional_integration_prevent_windup():
    gains = sh.PidGains(kp=1.0, ki=10.0, output_limit=0.5)
    pid = sh.Pid(gains)
    for _ in range(5000):  # 5 s of a large error: saturated throughout
        assert pid.update(2.0, DT) == pytest.approx(0.5)
    assert pid.saturated
    # The integrator stopped when the output saturated, so it holds about 0.05/ki... not 10 s.
    assert pid.integral < 0.01
    # When the error reverses, the output leaves the limit at once (no wind-up to unwind).
    assert pid.update(-0.2, DT) < 0.0


def test_integral_limit_clamps_the_integral_contribution():
    pid = sh.Pid(sh.PidGains(ki=1.0, integral_limit=0.1))
    for _ in range(2000):
        out = pid.update(1.0, DT)
    assert out == pytest.approx(0.1)
    assert pid.integral == pytest.approx(0.1)


def test_reset_clears_state():
    pid = sh.Pid(sh.PidGains(kp=1.0, ki=1.0, kd=1.0))
    for e in (1.0, 2.0, 3.0):
        pid.update(e, DT)
    pid.reset()
    assert pid.integral == 0.0 and pid.filtered_rate == 0.0
    assert pid.update(0.5, DT) == pytest.approx(0.5 + 0.5 * DT)  # no derivative from history


@pytest.mark.parametrize("field", ["kp", "ki", "kd", "tau_d", "integral_limit", "output_limit"])
@pytest.mark.parametrize("value", [-1.0, math.nan])
def test_bad_gains_raise_naming_the_field(field, value):
    with pytest.raises(ValueError, match=field):
        sh.PidGains(**{field: value})
    gains = sh.PidGains()
    with pytest.raises(ValueError, match=field):
        setattr(gains, field, value)
    assert getattr(gains, field) in (0.0, math.inf)  # unchanged by the failed assignment


def test_bad_update_arguments_raise():
    pid = sh.Pid(sh.PidGains(kp=1.0))
    with pytest.raises(ValueError, match="dt"):
        pid.update(1.0, 0.0)
    with pytest.raises(ValueError, match="error"):
        pid.update(math.nan, DT)
    ctl = sh.CascadedController()
    with pytest.raises(ValueError, match="velocity_ne"):
        ctl.update_outer([0.0, 0.0], [math.nan, 0.0], 0.0, 0.02)
    with pytest.raises(ValueError, match="dt"):
        ctl.update_inner([0, 0, 0], [0, 0, 0], 0.0, 0.0, 0.0, -1e-3)


# --- sign conventions ---------------------------------------------------------------------
def test_outer_loop_signs_and_heading_rotation():
    ctl = sh.CascadedController()
    trim = ctl.config.trim
    # Target 1 m north, heading north: pitch nose down (negative), no roll.
    cmd = ctl.update_outer([1.0, 0.0], [0.0, 0.0], 0.0, 0.02)
    assert cmd.pitch < trim.pitch and cmd.roll == pytest.approx(trim.roll)
    ctl.reset()
    # Target 1 m east, heading north: roll right (positive).
    cmd = ctl.update_outer([0.0, 1.0], [0.0, 0.0], 0.0, 0.02)
    assert cmd.roll > trim.roll and cmd.pitch == pytest.approx(trim.pitch)
    ctl.reset()
    # Heading east, target north = to the left: roll left, and the same magnitude.
    right = ctl.config.y.kp * 0.1 + ctl.config.y.ki * 0.1 * 0.02  # small: below the tilt limit
    cmd = ctl.update_outer([0.1, 0.0], [0.0, 0.0], math.pi / 2, 0.02)
    assert cmd.roll - trim.roll == pytest.approx(-right, rel=1e-9)
    assert cmd.pitch == pytest.approx(trim.pitch, abs=1e-12)
    ctl.reset()
    # Moving north with no position error: damping pitches nose up.
    cmd = ctl.update_outer([0.0, 0.0], [1.0, 0.0], 0.0, 0.02)
    assert cmd.pitch > trim.pitch


def test_velocity_only_mode_ignores_position_error():
    ctl = sh.CascadedController()
    ctl.position_feedback = False
    cmd = ctl.update_outer([5.0, -3.0], [0.0, 0.0], 0.3, 0.02)
    assert (cmd.roll, cmd.pitch) == pytest.approx((ctl.config.trim.roll, ctl.config.trim.pitch))
    cmd = ctl.update_outer([5.0, -3.0], [0.0, 1.0], 0.0, 0.02)  # still damps velocity
    assert cmd.roll < ctl.config.trim.roll
    ctl.position_feedback = True
    assert ctl.x_pid.integral == 0.0 and ctl.y_pid.integral == 0.0


def test_height_and_yaw_signs():
    ctl = sh.CascadedController()
    trim = ctl.config.trim
    out = ctl.update_inner([0, 0, 0], [0, 0, 0], 0.1, 0.0, 0.0, DT)  # target above
    assert out.rotor_speed > trim.rotor_speed
    # The yaw-torque feedforward: the rotor-speed offset W the command c produces (low-pass
    # tail_feedforward_tau, backward Euler: W = dt/(tau + dt) c after one step), its balancing
    # tail thrust k W (1 + W/(2 Omega_0)) plus tail_feedforward_lead times that thrust's rate.
    c = out.rotor_speed - trim.rotor_speed
    k, tau, lead, omega0 = trim.tail_per_rotor_speed, trim.tail_feedforward_tau, trim.tail_feedforward_lead, trim.rotor_speed
    w = DT / (tau + DT) * c
    expected = k * w * (1 + w / (2 * omega0)) + lead * k * (1 + w / omega0) * (c - w) / tau
    # The DC-motor drivetrain's spin-up reaction J dW/dt, led: J (dW/dt + lead d2W/dt2), the
    # second derivative a backward difference from rest.
    j = trim.tail_feedforward_inertia
    w_rate = (c - w) / tau
    expected += j * (w_rate + lead * w_rate / DT)
    assert out.tail_thrust == pytest.approx(trim.tail_thrust + expected, rel=1e-12)
    assert trim.tail_per_rotor_speed > 0 and (tau, lead) == (0.1, 0.05)  # the model's rotor-speed and tail lags
    # I_r / l_tr of the default (dc_motor) vehicle
    assert j == pytest.approx(sh.HelicopterParams().rotor_inertia / sh.HelicopterParams().tail_arm, rel=1e-12)
    ctl.reset()
    for _ in range(2000):  # held offset: the feedforward converges to its full value
        out = ctl.update_inner([0, 0, 0], [0, 0, 0], 0.01, 0.0, 0.0, DT)
    pid_yaw = ctl.yaw_pid.last_output
    c = out.rotor_speed - trim.rotor_speed
    assert out.tail_thrust == pytest.approx(trim.tail_thrust + k * c * (1 + c / (2 * omega0)) - pid_yaw, rel=1e-3)
    ctl.reset()
    out = ctl.update_inner([0, 0, 0], [0, 0, 0], 0.0, 0.5, 0.0, DT)  # climbing: damp it
    assert out.rotor_speed < trim.rotor_speed
    ctl.reset()
    out = ctl.update_inner([0, 0, 0], [0, 0, 0], 0.0, 0.0, 0.1, DT)  # target to starboard
    assert out.tail_thrust < trim.tail_thrust  # less tail thrust -> N = Q_mr - l_tr Y_tr > 0
    ctl.reset()
    # Heading error just past +pi is a small negative error after wrapping.
    out = ctl.update_inner([0, 0, 0], [0, 0, 0], 0.0, 0.0, math.pi + 0.1, DT)
    assert out.tail_thrust > trim.tail_thrust
    assert sh._core.wrap_angle(math.pi + 0.1) == pytest.approx(-math.pi + 0.1)


# Paper eq 7/8 (docs/model.md § Trim and linearisation): x = [u q theta a] and [v p phi b], input
# the cyclic at the rotor.
A_LON = np.array([[0, 0, -9.81, -9.81], [0, 0, 0, 834], [0, 1, 0, 0], [0.468, -1, 0, -122.4]])
A_LAT = np.array([[0, 0, 9.81, 9.81], [0, 0, 0, 4117], [0, 1, 0, 0], [-0.468, -1, 0, -122.4]])
B_CYC = np.array([0, 0, 0, 122.4])


def _closed_loop_step(channel: str, seconds: float = 6.0, yaw: float = 0.0, latency: int = 0):
    """Unit position step through the C++ controller on the paper's linear model with the
    servo lag (29 ms) and the 40 ms delay, dynamics 1 kHz, outer loop 50 Hz fed with the
    position and velocity of `latency` frames ago. Returns the position along the step
    direction (heading axes) at 1 kHz."""
    lateral = channel == "lateral"
    a = A_LAT if lateral else A_LON
    n = 6  # [vel rate angle flap servo position]
    tau = 0.029
    ac = np.zeros((n, n))
    ac[:4, :4] = a
    ac[:4, 4] = B_CYC
    ac[4, 4] = -1.0 / tau
    ac[5, 0] = 1.0
    bc = np.zeros(n)
    bc[4] = 1.0 / tau
    phi = scipy.linalg.expm(np.block([[ac, bc[:, None]], [np.zeros((1, n + 1))]]) * DT)
    ad, bd = phi[:n, :n], phi[:n, n]
    delay = collections.deque([0.0] * 40)
    ctl = sh.CascadedController()
    trim = ctl.config.trim
    x = np.zeros(n)
    direction = np.array([-math.sin(yaw), math.cos(yaw)]) if lateral else np.array([math.cos(yaw), math.sin(yaw)])
    out = []
    measured = collections.deque([(0.0, 0.0)] * latency)
    for k in range(int(round(seconds / DT))):
        if k % 20 == 0:
            measured.append((x[5], x[0]))
            pos, vel = measured.popleft()
            ctl.update_outer(direction * (1.0 - pos), direction * vel, yaw, 0.02)
        # The linear model is in deviations from the trim the controller works about.
        euler = [trim.roll + x[2], trim.pitch, yaw] if lateral else [trim.roll, trim.pitch + x[2], yaw]
        rates = [x[1], 0.0, 0.0] if lateral else [0.0, x[1], 0.0]
        c = ctl.update_inner(euler, rates, 0.0, 0.0, 0.0, DT)
        delay.append(c.d_lat - trim.d_lat if lateral else c.d_lon - trim.d_lon)
        x = ad @ x + bd * delay.popleft()
        out.append(x[5])
    return np.array(out)


@pytest.mark.parametrize("channel", ["lateral", "longitudinal"])
@pytest.mark.parametrize("yaw", [0.0, 2.0])
def test_default_gains_bring_the_linear_model_to_a_position_step(channel, yaw):
    y = _closed_loop_step(channel, yaw=yaw)
    assert y.max() < 1.5  # stable and moving the right way (a sign error diverges or goes < 0)
    assert abs(y[-1] - 1.0) < 0.01
    assert y.min() > -0.05


# --- configuration --------------------------------------------------------------------------
def test_config_json_round_trip(tmp_path):
    cfg = sh.ControllerConfig()
    cfg.roll.kp = 0.123
    cfg.yaw.output_limit = math.inf
    cfg.trim.rotor_speed = 299.0
    text = cfg.to_json()
    data = json.loads(text)  # strict JSON
    assert data["yaw"]["output_limit"] is None
    back = sh.ControllerConfig.from_json(text)
    assert back == cfg and back.roll.kp == 0.123 and math.isinf(back.yaw.output_limit)
    path = tmp_path / "gains.json"
    cfg.save(path)
    assert sh.ControllerConfig.load(path) == cfg
    assert back.copy() == back


def test_shipped_json_equals_the_cpp_defaults():
    assert sh.ControllerConfig.default() == sh.ControllerConfig()
    assert sh.control.default_config() == sh.ControllerConfig()


@pytest.mark.parametrize(
    "mutate, field",
    [
        (lambda d: d["pitch"].__setitem__("kd", float("nan")), "pitch.kd"),
        (lambda d: d["x"].__setitem__("output_limit", -0.1), "x.output_limit"),
        (lambda d: d["roll"].__setitem__("kq", 1.0), "kq"),
        (lambda d: d.__setitem__("rudder", {}), "rudder"),
        (lambda d: d["trim"].__setitem__("rotor_speed", -5.0), "trim.rotor_speed"),
        (lambda d: d["height"].__setitem__("kp", "fast"), "height.kp"),
    ],
)
def test_bad_config_data_raises_naming_the_field(mutate, field):
    data = sh.ControllerConfig().to_dict()
    mutate(data)
    with pytest.raises(ValueError, match=field.replace(".", r"\.")):
        sh.ControllerConfig.from_dict(data)


def test_malformed_json_raises_value_error():
    with pytest.raises(ValueError):
        sh.ControllerConfig.from_json("{not json")
    with pytest.raises(ValueError, match="nan"):
        sh.ControllerConfig.from_json('{"roll": {"kp": NaN}}')


def test_config_and_gains_pickle_round_trip():
    import pickle

    cfg = sh.ControllerConfig()
    cfg.pitch.kd = 0.0321
    cfg.x.output_limit = math.inf
    back = pickle.loads(pickle.dumps(cfg))
    assert back == cfg and back is not cfg
    g = pickle.loads(pickle.dumps(cfg.roll))
    assert g == cfg.roll


def test_integrator_stays_empty_while_ki_is_zero():
    pid = sh.Pid(sh.PidGains(kp=1.0))
    for _ in range(100):
        pid.update(1.0, DT)
    assert pid.integral == 0.0
    pid.gains = sh.PidGains(kp=1.0, ki=2.0)
    assert pid.update(1.0, DT) == pytest.approx(1.0 + 2.0 * DT)


@pytest.mark.parametrize("offset", [-40.0, -20.0, 20.0, 40.0])
def test_yaw_torque_feedforward_balances_the_main_rotor_torque(offset):
    """Held at a rotor-speed offset, the feedforward's tail thrust balances the model's main-rotor
    torque (N = Q_mr - l_tr Y_tr = 0) to well within the linear feedforward's error (~offset/(2 Omega_0))."""
    heli = sh.Helicopter()
    trim = heli.trim_hover()
    config = sh.ControllerConfig.default().with_trim(trim, heli.linearize(trim), heli.params)
    config.height.kp, config.height.ki, config.height.kd = 100.0, 0.0, 0.0
    ctl = sh.CascadedController(config)
    for _ in range(3000):  # 30 time constants of the feedforward's lag
        out = ctl.update_inner([0, 0, 0], [0, 0, 0], offset / 100.0, 0.0, 0.0, DT)
    assert out.rotor_speed == pytest.approx(trim.controls.rotor_speed + offset)
    state = trim.state
    state.rotor_speed = out.rotor_speed
    heli.reset(state, trim.controls)
    balancing = heli.rotor_outputs().torque / heli.params.tail_arm
    change = balancing - trim.controls.tail_thrust
    assert abs(change) > 0.1 * trim.controls.tail_thrust
    error = out.tail_thrust - balancing
    linear_error = trim.controls.tail_thrust + config.trim.tail_per_rotor_speed * offset - balancing
    assert abs(error) < 0.1 * abs(linear_error) and abs(error) < 0.02 * abs(change)


def test_field_lists_are_the_core_structs_own():
    # control.py's JSON round trip visits the fields the C++ visitors list; every data field of
    # the bound struct is among them, so a field added in C++ cannot be left out of the JSON.
    from snaphover import _core, control

    def data_fields(obj):
        return {n for n in dir(obj) if not n.startswith("_") and not callable(getattr(obj, n))}

    assert set(control.GAIN_FIELDS) == data_fields(_core.PidGains())
    assert set(control.TRIM_FIELDS) == data_fields(_core.ControllerTrim())
    assert set(control.GUST_FIELDS) == data_fields(_core.GustFeedforward())
    config = _core.ControllerConfig()
    assert all(isinstance(getattr(config, n), _core.PidGains) for n in control.PID_NAMES)
    assert {n for n in data_fields(config) if isinstance(getattr(config, n), _core.PidGains)} == set(control.PID_NAMES)
