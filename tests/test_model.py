"""The H-610 model against independent expectations: the paper's matrices (eq 7/8), momentum
theory, rigid-body invariants, the linear model's own free response, the servo's analytic
step response."""
from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg
import scipy.optimize

import snaphover as sh

# Paper eq 7 and 8 (docs/model.md § Trim and linearisation), typed in here independently of the
# package.
PAPER_LON_A = np.array([[0, 0, -9.81, -9.81], [0, 0, 0, 834], [0, 1, 0, 0], [0.468, -1, 0, -122.4]])
PAPER_LAT_A = np.array([[0, 0, 9.81, 9.81], [0, 0, 0, 4117], [0, 1, 0, 0], [-0.468, -1, 0, -122.4]])
PAPER_B = np.array([[0], [0], [0], [122.4]])


@pytest.fixture(scope="module")
def heli():
    return sh.Helicopter()


@pytest.fixture(scope="module")
def trim(heli):
    return heli.trim_hover()


@pytest.fixture(scope="module")
def lin(heli, trim):
    return heli.linearize(trim)


def within_paper_tolerance(actual, expected):
    return np.abs(np.asarray(actual) - expected) <= 0.01 * np.abs(expected) + 0.01


# ---- eq 7/8 ------------------------------------------------------------------------------
def test_longitudinal_model_matches_paper_eq7(lin):
    lon = lin.longitudinal
    assert lon.states == ["u", "q", "theta", "a"]
    assert lon.inputs == ["d_lon"]
    assert lon.A.shape == (4, 4) and lon.B.shape == (4, 1)
    assert within_paper_tolerance(lon.A, PAPER_LON_A).all(), lon.A
    assert within_paper_tolerance(lon.B, PAPER_B).all(), lon.B


def test_lateral_model_matches_paper_eq8(lin):
    lat = lin.lateral
    assert lat.states == ["v", "p", "phi", "b"]
    assert lat.inputs == ["d_lat"]
    assert within_paper_tolerance(lat.A, PAPER_LAT_A).all(), lat.A
    assert within_paper_tolerance(lat.B, PAPER_B).all(), lat.B


def test_full_jacobian_shapes_and_names(lin):
    assert lin.A.shape == (16, 16) and lin.B.shape == (16, 4)
    assert lin.states[:6] == ["x", "y", "z", "u", "v", "w"]
    assert lin.inputs == ["d_lon", "d_lat", "rotor_speed", "tail_thrust"]
    # The rotor speed responds with rotor_speed_tau = 0.1 s about the hover (docs/model.md §
    # Drivetrain). With the default DC-motor drivetrain that is the shaft balance I_r (Omega' - r')
    # = Q_m - Q_mr, i.e. the rotor's speed relative to a fuselage held in yaw: the rows Omega - r of
    # A and B.
    i, r = lin.states.index("rotor_speed"), lin.states.index("r")
    assert lin.A[i, i] - lin.A[r, i] == pytest.approx(-1 / 0.1, rel=2e-3)
    assert lin.B[i, 2] - lin.B[r, 2] == pytest.approx(1 / 0.1, rel=2e-3)


def test_ideal_drivetrain_rotor_speed_is_a_first_order_lag_of_its_command():
    heli = sh.Helicopter(sh.HelicopterParams(drivetrain="ideal"))
    lin = heli.linearize(heli.trim_hover())
    i, r = lin.states.index("rotor_speed"), lin.states.index("r")
    assert lin.A[i, i] == pytest.approx(-1 / 0.1, rel=1e-6)
    assert lin.B[i, 2] == pytest.approx(1 / 0.1, rel=1e-6)
    assert lin.B[r, 2] == 0.0  # the fuselage feels Q_mr(Omega), not the command


def _unstable_complex_pair(A):
    ev = np.linalg.eigvals(A)
    pair = ev[(ev.real > 0) & (ev.imag > 0)]
    assert len(pair) == 1, ev
    return pair[0]


def test_unstable_complex_poles_of_eq7_and_eq8_appear_in_the_nonlinear_jacobian(lin):
    full = np.linalg.eigvals(lin.A)
    for paper_A in (PAPER_LON_A, PAPER_LAT_A):
        expected = _unstable_complex_pair(paper_A)
        nearest = full[np.argmin(np.abs(full - expected))]
        assert nearest.real > 0 and nearest.imag > 0
        assert abs(nearest - expected) < 0.02 * abs(expected), (nearest, expected)


# ---- trim ----------------------------------------------------------------------------------
def test_trim_residual_and_hover_balance(heli, trim):
    p = heli.params
    assert trim.residual < 1e-9
    assert np.all(np.isfinite(trim.state.position_ned))
    assert trim.state.position_ned[2] == pytest.approx(-1.0)
    # Zero velocity and rates; the servo outputs equal the steady commands.
    assert np.all(trim.state.velocity_body == 0) and np.all(trim.state.rates_body == 0)
    assert trim.controls.rotor_speed == trim.rotor_speed
    # Yaw balance: the tail thrust cancels the main-rotor torque; the tail thrust is a side
    # force, balanced by rolling the thrust vector (no rolling moment: b = 0 with h_tr = 0).
    rotor = _rotor_at(heli, trim)
    assert trim.tail_thrust * p.tail_arm == pytest.approx(rotor.torque, rel=1e-9)
    assert abs(trim.flap_b) < 1e-9 and abs(trim.flap_a) < 1e-9 and abs(trim.pitch) < 1e-9
    assert math.sin(trim.roll) == pytest.approx(-trim.tail_thrust / (p.mass * p.gravity), rel=1e-9)
    assert rotor.thrust == pytest.approx(p.mass * p.gravity * math.cos(trim.roll), rel=1e-9)


def _rotor_at(heli, trim):
    h = sh.Helicopter(heli.params)
    h.reset(trim)
    return h.rotor_outputs()


def test_trim_rotor_speed_from_momentum_theory(trim, heli):
    """Hover rotor speed from blade-element + momentum theory solved here with brentq."""
    p = heli.params
    sigma = p.blades * p.blade_chord / (math.pi * p.rotor_radius)
    a = p.lift_slope

    def ct_residual(ct):  # C_T = (a sigma/2)(theta0/3 - lambda/2), lambda = sqrt(C_T/2)
        return a * sigma / 2 * (p.blade_pitch / 3 - math.sqrt(ct / 2) / 2) - ct

    ct = scipy.optimize.brentq(ct_residual, 1e-6, 0.05)
    assert ct == pytest.approx(0.00298, rel=0.01)  # docs/model.md § The H-610 and its parameters
    thrust = p.mass * p.gravity * math.cos(trim.roll)
    area = math.pi * p.rotor_radius**2
    omega = math.sqrt(thrust / (ct * p.air_density * area)) / p.rotor_radius
    assert trim.rotor_speed == pytest.approx(omega, rel=1e-9)
    assert trim.rotor_speed == pytest.approx(302, rel=0.01)


def test_flapping_constants_from_rotor_physics(heli, trim):
    rotor = _rotor_at(heli, trim)
    p = heli.params
    gamma = p.air_density * p.lift_slope * p.blade_chord * p.rotor_radius**4 / p.blade_flap_inertia
    assert gamma == pytest.approx(6.49, rel=0.01)
    assert rotor.flap_tau == pytest.approx(16 / (gamma * trim.rotor_speed), rel=1e-12)
    assert 1 / rotor.flap_tau == pytest.approx(122.4, rel=0.01)
    assert rotor.blowback == pytest.approx(3.82e-3, rel=0.01)


def test_trim_in_steady_wind_holds_the_disc_against_blow_back(heli):
    """Air from behind (wind blowing north past a north-facing hover) blows the disc forward
    by Au u_air; with no fuselage drag the trim keeps a = 0 and theta = 0, so the cyclic must
    cancel the blow-back: d_lon = -Au u_air = +Au * 3 m/s."""
    windy = heli.trim_hover(wind_ned=(3.0, 0.0, 0.0))
    assert windy.residual < 1e-9
    assert abs(windy.flap_a) < 1e-9 and abs(windy.pitch) < 1e-9
    # Au from the blow-back formula (docs/model.md § Flapping) at the trimmed rotor speed
    # (translational lift lowers it).
    p = heli.params
    tip = windy.rotor_speed * p.rotor_radius
    thrust = p.mass * p.gravity * math.cos(windy.roll)
    ct = thrust / (p.air_density * math.pi * p.rotor_radius**2 * tip**2)
    sigma = p.blades * p.blade_chord / (math.pi * p.rotor_radius)
    au = 2 / tip * (8 * ct / (p.lift_slope * sigma) + math.sqrt(ct / 2))
    assert windy.rotor_speed < heli.trim_hover().rotor_speed
    assert windy.controls.d_lon == pytest.approx(au * 3.0, rel=1e-9)
    assert windy.state.velocity_body.tolist() == [0.0, 0.0, 0.0]


def test_specific_force_in_hover_is_minus_gravity_in_body_axes(heli, trim):
    h = sh.Helicopter(heli.params)
    h.reset(trim)
    f = h.specific_force_body()
    phi, theta, _ = trim.euler
    g = heli.params.gravity
    gravity_body = g * np.array([-math.sin(theta), math.cos(theta) * math.sin(phi), math.cos(theta) * math.cos(phi)])
    np.testing.assert_allclose(f, -gravity_body, atol=1e-9)


def test_forces_use_air_relative_velocity(heli, trim):
    """Moving at u = -3 m/s in still air and hovering in a 3 m/s wind give the same loads."""
    x = np.array(trim.state.position_ned.tolist() + [0, 0, 0] + trim.euler.tolist() + [0, 0, 0] +
                 [0.01, -0.02, trim.rotor_speed, trim.tail_thrust])
    u = trim.controls.to_array()
    x_moving = x.copy()
    x_moving[3] = -3.0  # body u, yaw 0, roll small: the air comes from ahead
    phi, theta, psi = trim.euler
    R = _body_to_ned(phi, theta, psi)
    wind = R @ np.array([3.0, 0, 0])
    f_moving = heli.derivatives(x_moving, u)
    f_wind = heli.derivatives(x, u, wind)
    dynamics = slice(9, 16)  # rates, flapping, rotor: driven only by loads
    np.testing.assert_allclose(f_moving[dynamics], f_wind[dynamics], rtol=1e-10, atol=1e-10)
    assert abs(f_wind[12]) > 1e-3  # and the wind really did something (blow-back)


def _body_to_ned(phi, theta, psi):
    cf, sf, ct, st, cp, sp = math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta), math.cos(psi), math.sin(psi)
    Rx = np.array([[1, 0, 0], [0, cf, -sf], [0, sf, cf]])
    Ry = np.array([[ct, 0, st], [0, 1, 0], [-st, 0, ct]])
    Rz = np.array([[cp, -sp, 0], [sp, cp, 0], [0, 0, 1]])
    return Rz @ Ry @ Rx


# ---- rigid body -----------------------------------------------------------------------------
def test_torque_free_rigid_body_conserves_momentum_and_energy():
    # The ideal drivetrain has no rotor inertia: the fuselage alone is the rigid body. (With the
    # DC motor the spinning rotor exchanges yaw momentum with it: tests/test_model_drivetrain.py.)
    params = sh.HelicopterParams(aerodynamics=False, gravity=0.0, ground_contact=False, drivetrain="ideal")
    h = sh.Helicopter(params)
    s = sh.HelicopterState()
    s.rates_body = np.array([5.0, 0.2, 0.3])  # mostly about x (the stable minor axis): no gimbal lock
    s.velocity_body = np.array([0.5, -0.2, 0.1])
    h.reset(s)
    hist = h.run(10_000)  # 10 s at 1 kHz
    I = np.array([params.ixx, params.iyy, params.izz])
    w = np.column_stack([hist.p, hist.q, hist.r])
    H_body = w * I
    energy = 0.5 * np.sum(I * w * w, axis=1)
    H_ned = np.array([_body_to_ned(f, t, p) @ hb for f, t, p, hb in zip(hist.phi, hist.theta, hist.psi, H_body)])
    H0 = np.linalg.norm(H_ned[0])
    assert np.max(np.abs(np.linalg.norm(H_body, axis=1) / H0 - 1)) < 1e-9
    assert np.max(np.linalg.norm(H_ned - H_ned[0], axis=1)) / H0 < 1e-9
    assert np.max(np.abs(energy / energy[0] - 1)) < 1e-9
    # The body really tumbles (the test is not trivially satisfied), and without forces the
    # CG moves in a straight line at constant NED velocity.
    assert np.ptp(hist.q) > 0.1
    v_ned0 = _body_to_ned(0, 0, 0) @ np.array([0.5, -0.2, 0.1])
    np.testing.assert_allclose([hist.x[-1], hist.y[-1], hist.z[-1]], v_ned0 * 10.0, rtol=1e-9)


# ---- free response vs linear model -----------------------------------------------------
def test_nonlinear_free_response_follows_the_linear_model(heli, trim, lin):
    h = sh.Helicopter(heli.params)
    rng = np.random.default_rng(1)
    dx0 = np.zeros(16)
    perturbed = [lin.states.index(n) for n in ("u", "v", "w", "p", "q", "r", "phi", "theta", "a", "b")]
    dx0[perturbed] = 1e-4 * rng.choice([-1.0, 1.0], size=len(perturbed))
    s = trim.state
    x_trim = np.concatenate([s.position_ned, s.velocity_body, s.euler, s.rates_body, [s.flap_a, s.flap_b, s.rotor_speed, s.tail_thrust]])
    x0 = x_trim + dx0
    start = sh.HelicopterState()
    start.position_ned, start.velocity_body, start.euler, start.rates_body = x0[0:3], x0[3:6], x0[6:9], x0[9:12]
    start.flap_a, start.flap_b, start.rotor_speed, start.tail_thrust = x0[12:16]
    start.servo = trim.controls
    h.reset(start, trim.controls)
    hist = h.run(50)  # 0.05 s, controls held at trim (the delay line is full of trim)
    dx_nonlinear = hist.data[:, :16] - x_trim
    dx_linear = np.array([scipy.linalg.expm(lin.A * t) @ dx0 for t in hist.t])
    scale = np.max(np.abs(dx_linear), axis=0) + 1e-12
    err = np.max(np.abs(dx_nonlinear - dx_linear), axis=0)
    # Second-order terms are ~ |dx|^2 = 1e-8: allow 1 % of each state's excursion.
    assert np.all(err <= 0.01 * scale + 1e-9), dict(zip(lin.states, err / scale))
    # ... and the response is not trivial: the rates moved by far more than their start.
    assert np.max(np.abs(dx_linear[:, lin.states.index("p")])) > 1e-3


# ---- servo: delay then lag -----------------------------------------------------------------
@pytest.mark.parametrize("channel, amplitude", [("d_lon", 0.01), ("d_lat", -0.01), ("rotor_speed", 5.0), ("tail_thrust", 0.01)])
def test_control_step_waits_40_ms_then_lags_tau_a(heli, trim, channel, amplitude):
    h = sh.Helicopter(heli.params)
    h.reset(trim)
    command = trim.controls.to_array()
    j = sh.INPUT_NAMES.index(channel)
    command[j] += amplitude
    hist = h.run(200, command)
    servo = hist["servo_" + channel] - trim.controls.to_array()[j]
    t = hist.t
    quiet = t <= 0.040 + 1e-12
    assert np.all(servo[quiet] == 0.0)
    # Nothing physical moves either before the delay has passed.
    dx = hist.data[quiet, :16] - hist.data[0, :16]
    assert np.max(np.abs(dx)) < 1e-12
    expected = amplitude * (1 - np.exp(-(t[~quiet] - 0.040) / 0.029))
    np.testing.assert_allclose(servo[~quiet], expected, rtol=1e-9, atol=1e-15)


def test_servo_rate_and_position_limits():
    params = sh.HelicopterParams(cyclic_rate_limit=1.0, cyclic_limit=0.1)
    h = sh.Helicopter(params)
    trim = h.trim_hover()
    h.reset(trim)
    command = trim.controls.to_array()
    command[0] = 0.5  # beyond the 0.1 rad limit
    hist = h.run(1500, command)
    slope = np.diff(hist.servo_d_lon) / h.dt
    assert np.max(slope) == pytest.approx(1.0, rel=1e-9)  # the rate limit binds
    assert hist.servo_d_lon[-1] == pytest.approx(0.1, abs=1e-12)  # then the position limit
    assert np.max(hist.servo_d_lon) <= 0.1


def test_rotor_speed_follows_its_command_with_first_order_lag():
    h = sh.Helicopter(sh.HelicopterParams(drivetrain="ideal"))
    trim = h.trim_hover()
    h.reset(trim)
    command = trim.controls.to_array()
    command[2] += 10.0
    hist = h.run(1500, command)
    assert hist.rotor_speed[-1] == pytest.approx(trim.rotor_speed + 10.0, abs=0.01)
    # More rotor speed, more thrust: the helicopter climbs (z decreases).
    assert hist.z[-1] < -1.05


def test_dc_motor_rotor_speed_settles_where_motor_and_rotor_torques_balance(heli, trim):
    # The ESC maps the command to the voltage that holds it in calm hover; in the climb the
    # higher speed causes, the rotor's torque differs from the hover's, so the speed settles
    # where Q_m = Q_mr (docs/model.md § Drivetrain) near, not at, the command.
    h = sh.Helicopter(heli.params)
    h.reset(trim)
    command = trim.controls.to_array()
    command[2] += 10.0
    hist = h.run(1500, command)
    assert abs(hist.rotor_speed[-1] - (trim.rotor_speed + 10.0)) < 2.0
    assert hist.z[-1] < -1.05


# ---- stepping API, determinism, divergence -------------------------------------------------
def test_run_with_control_array_equals_stepping(heli, trim):
    rng = np.random.default_rng(0)
    commands = np.tile(trim.controls.to_array(), (100, 1))
    commands[:, 0] += 0.01 * rng.standard_normal(100)
    a = sh.Helicopter(heli.params)
    a.reset(trim)
    hist = a.run(100, commands, wind_ned=np.tile([0.5, 0.0, 0.0], (100, 1)))
    b = sh.Helicopter(heli.params)
    b.reset(trim)
    for row in commands:
        b.step(row, (0.5, 0.0, 0.0))
    np.testing.assert_array_equal(hist.data[-1], b.record())
    assert a.time == pytest.approx(0.1)
    assert a["u"] == hist.u[-1] and a.state_dict()["theta"] == hist.theta[-1]
    assert hist.t.shape == (101,) and hist.data.shape == (101, 20)
    # Bit-for-bit repeatable.
    c = sh.Helicopter(heli.params)
    c.reset(trim)
    np.testing.assert_array_equal(c.run(100, commands, np.tile([0.5, 0.0, 0.0], (100, 1))).data, hist.data)


def test_divergence_stops_the_run_with_a_status():
    h = sh.Helicopter(sh.HelicopterParams(ground_contact=False))
    s = sh.HelicopterState()
    s.velocity_body = np.array([1e300, 0.0, 0.0])
    s.rates_body = np.array([0.0, 1e300, 0.0])
    h.reset(s)
    hist = h.run(1000)
    assert not hist.finite
    assert hist.steps_done < 1000
    assert not h.state_is_finite()


# ---- bad input --------------------------------------------------------------------------
@pytest.mark.parametrize(
    "field, value",
    [("mass", -0.1), ("mass", float("nan")), ("ixx", 0.0), ("iyy", float("inf")), ("izz", -1.0),
     ("rotor_radius", 0.0), ("servo_tau", -0.01), ("servo_delay", -0.04), ("air_density", 0.0),
     ("cyclic_limit", 0.0), ("rotor_speed_max", -5.0), ("gravity", float("nan")), ("blades", 0)],
)
def test_bad_params_raise_value_error_naming_the_field(field, value):
    with pytest.raises(ValueError, match=field):
        sh.HelicopterParams(**{field: value})
    p = sh.HelicopterParams()
    before = getattr(p, field)
    with pytest.raises(ValueError, match=field):
        setattr(p, field, value)
    assert getattr(p, field) == before  # unchanged after the failed set


def test_every_param_field_is_settable():
    # The ideal drivetrain: the DC motor's checks (hover voltage within the battery's, a rotor-speed
    # time constant the motor can reach) would refuse some of the one-at-a-time changes below.
    p = sh.HelicopterParams(drivetrain="ideal")
    fields = sh.HelicopterParams.fields()
    assert {"mass", "ixx", "iyy", "izz", "servo_tau", "servo_delay", "hub_height", "blade_pitch"} <= set(fields)
    for name in fields:
        value = getattr(p, name)
        new = (not value) if isinstance(value, bool) else (value * 1.5 if isinstance(value, float) and value else value)
        if name in ("rotor_speed_min", "blade_pitch", "gravity"):
            new = value
        setattr(p, name, new)
        assert getattr(p, name) == new
    assert sh.HelicopterParams(mass=0.12).mass == 0.12
    assert sh.HelicopterParams(rotor_inertia=4e-5, motor_constant=0.011).motor_constant == 0.011
    with pytest.raises(TypeError, match="no field"):
        sh.HelicopterParams(masss=0.1)


def test_bad_stepping_input_raises(heli, trim):
    h = sh.Helicopter(heli.params)
    h.reset(trim)
    with pytest.raises(ValueError, match="d_lat"):
        h.step(sh.Controls(0.0, float("nan"), 300.0, 0.07))
    with pytest.raises(ValueError, match="shape"):
        h.run(10, np.zeros((5, 4)))
    with pytest.raises(ValueError, match="wind_ned"):
        h.run(10, trim.controls, wind_ned=np.zeros((10, 2)))
    with pytest.raises(ValueError):
        h.run(10, [0.0, float("nan"), 300.0, 0.0])
    with pytest.raises(ValueError, match="dt"):
        sh.Helicopter(dt=0.0)
    with pytest.raises(ValueError, match="servo_delay"):
        sh.Helicopter(dt=3e-3)  # 40 ms is not a whole number of 3 ms steps
    assert sh.Helicopter(dt=2e-3).delay_steps == 20
    assert sh.Helicopter(sh.HelicopterParams(servo_delay=0.0)).delay_steps == 0
    with pytest.raises(ValueError, match="rotor_speed"):
        s = sh.HelicopterState()
        s.rotor_speed = -1.0
        h.reset(s)
    with pytest.raises(KeyError):
        h["speed"]


def test_run_releases_the_gil_so_python_threads_progress():
    """With a huge switch interval Python never preempts a thread, and the counting loop hands
    the GIL over only at sleep(0): it can count while the worker is inside advance() only if
    advance() releases the GIL itself."""
    import sys
    import threading
    import time

    h = sh.Helicopter(sh.HelicopterParams(ground_contact=False))
    trim = h.trim_hover()
    h.reset(trim)
    worker = threading.Thread(target=h.advance, args=(1_000_000, trim.controls))
    counted = 0
    interval = sys.getswitchinterval()
    sys.setswitchinterval(100.0)
    try:
        worker.start()
        while worker.is_alive():
            counted += 1
            time.sleep(0)
    finally:
        sys.setswitchinterval(interval)
    worker.join()
    assert h.steps == 1_000_000
    assert counted > 1000  # held GIL: a handful at most, around the thread's start and exit


def test_params_pickle_and_dict_round_trip():
    import pickle

    p = sh.HelicopterParams(mass=0.11, servo_delay=0.03, aerodynamics=True)
    q = pickle.loads(pickle.dumps(p))
    assert q == p and q.mass == 0.11
    assert sh.HelicopterParams(**p.to_dict()) == p
    assert "mass=0.11" in repr(p)


@pytest.mark.parametrize("speed, climb", [(0.0, 0.0), (3.0, 0.0), (8.0, 0.0), (0.0, -2.0), (0.0, 1.0), (2.0, 0.5), (0.0, 4.0)])
def test_rotor_loads_satisfy_blade_element_momentum_theory(heli, trim, speed, climb):
    """Thrust, inflow and torque at the trim rotor speed in forward flight, climb (w < 0) and
    descent (w > 0), checked against the equations of docs/model.md § Rotor thrust and
    inflow, evaluated here."""
    p = heli.params
    s = sh.HelicopterState()
    s.position_ned = np.array([0.0, 0.0, -1.0])
    s.velocity_body = np.array([speed, 0.0, climb])
    s.rotor_speed = trim.rotor_speed
    s.servo = trim.controls
    h = sh.Helicopter(heli.params)
    h.reset(s, trim.controls)
    out = h.rotor_outputs()
    tip = trim.rotor_speed * p.rotor_radius
    mu, mu_z = speed / tip, climb / tip
    sigma = p.blades * p.blade_chord / (math.pi * p.rotor_radius)
    lam = out.inflow
    ct = p.lift_slope * sigma / 2 * (p.blade_pitch * (1 / 3 + mu**2 / 2) + (mu_z - lam) / 2)
    assert out.thrust_coefficient == pytest.approx(ct, rel=1e-12)
    assert lam == pytest.approx(ct / (2 * math.sqrt(mu**2 + (lam - mu_z) ** 2)), rel=1e-10)
    area = math.pi * p.rotor_radius**2
    assert out.thrust == pytest.approx(ct * p.air_density * area * tip**2, rel=1e-12)
    cq = ct * (lam - mu_z) + sigma * p.profile_drag / 8 * (1 + 7 / 3 * mu**2)
    assert out.torque == pytest.approx(cq * p.air_density * area * tip**2 * p.rotor_radius, rel=1e-12)
    # Level disc, no flapping: thrust straight up the body z axis.
    np.testing.assert_allclose(out.force, [0.0, 0.0, -out.thrust], atol=1e-15)


def test_trim_does_not_depend_on_heading(heli, trim):
    turned = heli.trim_hover(yaw=1.0)
    assert turned.euler[2] == 1.0
    assert turned.rotor_speed == pytest.approx(trim.rotor_speed, rel=1e-12)
    assert turned.roll == pytest.approx(trim.roll, rel=1e-10)
    lin = heli.linearize(turned)
    np.testing.assert_allclose(lin.longitudinal.A, heli.linearize(trim).longitudinal.A, rtol=1e-6, atol=1e-6)


@pytest.mark.parametrize("block", ["longitudinal", "lateral"])
def test_nonlinear_free_response_follows_the_decoupled_paper_models(heli, trim, lin, block):
    """A 1e-4 perturbation of [u q theta a] (or [v p phi b]) alone: the nonlinear response over
    0.05 s follows expm(A t) of the 4x4 decoupled model, i.e. the blocks really decouple."""
    model = getattr(lin, block)
    idx = [lin.states.index(n) for n in model.states]
    s = trim.state
    x_trim = np.concatenate([s.position_ned, s.velocity_body, s.euler, s.rates_body, [s.flap_a, s.flap_b, s.rotor_speed, s.tail_thrust]])
    dx0 = 1e-4 * np.array([1.0, -1.0, 1.0, -1.0])
    x0 = x_trim.copy()
    x0[idx] += dx0
    start = sh.HelicopterState()
    start.position_ned, start.velocity_body, start.euler, start.rates_body = x0[0:3], x0[3:6], x0[6:9], x0[9:12]
    start.flap_a, start.flap_b, start.rotor_speed, start.tail_thrust = x0[12:16]
    start.servo = trim.controls
    h = sh.Helicopter(heli.params)
    h.reset(start, trim.controls)
    hist = h.run(50)
    nonlinear = hist.data[:, idx] - x_trim[idx]
    linear = np.array([scipy.linalg.expm(model.A * t) @ dx0 for t in hist.t])
    rel = np.max(np.abs(nonlinear - linear), axis=0) / np.max(np.abs(linear), axis=0)
    assert np.all(rel < 1e-3), dict(zip(model.states, rel))


def test_copy_continues_bit_for_bit_including_the_delay_line(heli, trim):
    import copy

    h = sh.Helicopter(heli.params)
    h.reset(trim)
    command = trim.controls.to_array()
    command[1] += 0.02
    h.run(25, command)  # the step is half-way through the 40 ms delay line
    twin = copy.deepcopy(h)
    assert twin is not h and twin.time == h.time
    a = h.run(100, trim.controls)
    b = twin.run(100, trim.controls)
    np.testing.assert_array_equal(a.data, b.data)
    assert np.ptp(a.servo_d_lat) > 0.01  # the delayed step came out of both delay lines
