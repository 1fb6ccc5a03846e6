"""Closed-loop features that had no test of their own: the speed-below snapshot
trigger, the height-estimate scale, IMU biases in the loop, the yaw-reference, horizontal-source
and velocity-feedback events, trim and hold in a mean wind, the vibrated render, derotation, the
paper's exact configuration, the velocity estimate and the re-snapshot with a vision height.

Every bound comes from an expectation that does not depend on today's numbers: geometry (the
conversions of docs/model.md § Frames and signs, f * angle), the steady state of the control law
with the config's own gains, the estimators' equations run on their own (the bound filter
classes), the servo delay (nothing a command changes can show before Td), or the acceptance
bounds (docs/model.md § Acceptance bounds). The comment above each closed-loop test names the
breakage it catches; each was checked by hand by breaking the feature through the config.

Runs are short (1-6 s) and use a 200 px camera where the feature allows; without a camera a run
costs milliseconds. Most use calm air: there nothing is random, so one run is the whole story;
where the outcome depends on a draw, several seeds or set-ups are run.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

import snaphover as sh
from snaphover import _core, scenarios

G = 9.81
FRAME_RATE = 50.0
T_FRAME = 1.0 / FRAME_RATE


def rms(x) -> float:
    return float(np.sqrt(np.mean(np.square(x))))


def calm_2d(**kw) -> scenarios.Scenario:
    """The 2D scenario in calm air with a 200 px camera (vision feedback)."""
    base = dict(seed=0, wind_enabled=False, resolution=200)
    base.update(kw)
    return scenarios.snapshot_2d(**base)


def truth_loop(**kw) -> scenarios.Scenario:
    """Truth feedback, no camera, calm, no vibration, starting at rest in hover trim."""
    base = dict(camera_enabled=False, horizontal_source="truth", initial_velocity_ned=[0.0, 0.0, 0.0],
                wind_enabled=False, vibration_enabled=False)
    base.update(kw)
    return scenarios.snapshot_2d(**base)


def run_loop(scenario: scenarios.Scenario):
    """(loop, telemetry dict): for the focal length and the trim besides the telemetry."""
    loop = scenario.build()
    loop.run()
    return loop, loop.telemetry()


def servo_delay(scenario: scenarios.Scenario) -> float:
    return scenario.config.helicopter.servo_delay


def max_tilt_acceleration(scenario: scenarios.Scenario) -> float:
    """The largest horizontal acceleration the outer loop may command: g tan(tilt limit)."""
    c = scenario.config.controller
    return G * math.tan(max(c.x.output_limit, c.y.output_limit))


# --- SnapshotTrigger.speed_below ------------------------------------------------------------

# Catches: a speed-below trigger that fires on time instead of speed, compares the wrong speed
# or a wrongly scaled one, or fires before the speed is low. Checked by hand: snapshot_trigger
# "time" (fires at t = 0) and assumed_height = 2 (flow speed doubled: fired at ~0.23 m/s truth)
# both fail it.
@pytest.mark.parametrize("velocity", [(2.0, 0.0), (0.0, -1.5), (1.2, 1.2)])
def test_speed_below_trigger_fires_when_the_flow_speed_first_drops_below_the_threshold(velocity):
    threshold = 0.5
    s = calm_2d(duration=2.0, initial_velocity_ned=[velocity[0], velocity[1], 0.0],
                snapshot_trigger="speed_below", snapshot_time=0.0, snapshot_threshold=threshold)
    r = s.run()
    assert r.ok, r.status
    k = r.snapshot_index()
    assert k is not None, "the speed fell from %.1f m/s but no snapshot was taken" % np.hypot(*velocity)
    # The contract (closed_loop.hpp): the trigger at frame k reads the last flow velocity,
    # measured at frame k - 1 (the frame pair k-2, k-1): below the threshold there, and not
    # below it at any earlier frame.
    flow_speed = np.hypot(r.flow_velocity[:, 0], r.flow_velocity[:, 1])
    assert flow_speed[k - 1] < threshold
    earlier = flow_speed[1:k - 1]
    assert np.isfinite(earlier).all() and (earlier >= threshold).all()
    # Against the truth: the flow measured the mean speed over [t_k-2, t_k-1], so the true
    # speed at t_k is the threshold within the flow's error (20 %: the attitude-change flow left
    # after derotation, see the derotation test) plus two frames of the largest deceleration
    # the tilt limit allows.
    tolerance = 0.2 * threshold + 2 * T_FRAME * max_tilt_acceleration(s)
    speed = r.horizontal_speed
    assert speed[k] == pytest.approx(threshold, abs=tolerance)
    # ... and it was not taken late either: the truth was above the threshold (same tolerance)
    # until two frames before, and it started well above.
    assert speed[0] > 2 * threshold
    assert (speed[:k - 2] > threshold - tolerance).all()
    # No position estimate before the snapshot.
    assert np.isnan(r.snapshot_position[:k]).all() and np.isfinite(r.snapshot_position[k]).all()


# Catches: the speed-below trigger ignoring snapshot_time (its earliest time) or firing while
# the speed is above the threshold. Checked by hand: snapshot_trigger "time" makes the
# unreachable-threshold run take a snapshot (fails).
def test_speed_below_trigger_waits_for_snapshot_time_and_never_fires_above_the_threshold():
    # A threshold every speed is below: the snapshot comes at the earliest allowed frame.
    r = calm_2d(duration=1.0, snapshot_trigger="speed_below", snapshot_time=0.5, snapshot_threshold=10.0).run()
    assert r.ok, r.status
    assert r.snapshot_time == pytest.approx(0.5)
    # A threshold no speed reaches: from 2 m/s, braking at the tilt limit's g tan(0.15) =
    # 1.5 m/s^2, the vehicle still moves at ~0.5 m/s after 1 s, nowhere near 1 mm/s: no
    # snapshot, no position estimate, no position feedback.
    r = calm_2d(duration=1.0, snapshot_trigger="speed_below", snapshot_time=0.0, snapshot_threshold=1e-3).run()
    assert r.ok, r.status
    assert math.isnan(r.snapshot_time)
    assert np.isnan(r.snapshot_position).all() and (r.snapshot_count == 0).all()
    assert (r.position_feedback == 0).all()


# --- ScaleMode.estimate -------------------------------------------------------------------

# Catches: scale_mode "estimate" not scaling by the height estimate, or "fixed" not by the
# assumed height. Checked by hand: scale_mode "fixed" in the estimate run (slope h_a/h instead
# of 1) and "estimate" in the fixed run both fail.
@pytest.mark.parametrize("height", [0.7, 1.5])
@pytest.mark.parametrize("mode", ["fixed", "estimate"])
def test_scale_mode_converts_image_angles_at_the_right_height(height, mode):
    # Coast (no velocity feedback, so both modes fly the same path) at a height other than the
    # assumed 1 m, with a snapshot at t = 0 and no position feedback. Geometry (docs/model.md §
    # Frames and signs): a displacement d at height h is d / h rad; times the scale height H it
    # reads d H / h. Fixed: H = assumed_height; estimate: H = the height (here the truth height
    # sensor).
    assumed = 1.0
    s = calm_2d(duration=1.0, initial_height=height, height_target=height, assumed_height=assumed,
                scale_mode=mode, initial_velocity_ned=[0.3, -0.15, 0.0], snapshot_time=0.0,
                position_feedback_after_snapshot=False, velocity_feedback_time=100.0)
    r = s.run()
    assert r.ok, r.status
    expected = assumed / height if mode == "fixed" else 1.0
    scale = assumed if mode == "fixed" else r.height
    np.testing.assert_allclose(r.scale_height, scale, rtol=1e-12)
    # Snapshot position against the true displacement since the snapshot (30 cm of travel).
    est, true = r.snapshot_position, r.snapshot_truth()
    assert np.isfinite(est).all() and np.hypot(*true[-1]) > 0.25
    slope = np.sum(est * true) / np.sum(true * true)
    assert slope == pytest.approx(expected, rel=0.03)
    # The flow velocity against the mean true velocity over each frame pair, likewise.
    flow = r.flow_velocity[1:]
    mean_v = 0.5 * (r.velocity[1:, :2] + r.velocity[:-1, :2])
    assert np.sum(flow * mean_v) / np.sum(mean_v * mean_v) == pytest.approx(expected, rel=0.03)


# --- IMU biases in the loop -----------------------------------------------------------------

# Catches: an attitude bias not reaching the inner loop, on the wrong axis or with the wrong
# sign. Checked by hand: the bias set to zero in the run (offset 0, not b/kp) fails.
@pytest.mark.parametrize("axis, bias", [(0, 0.02), (1, 0.02), (1, -0.015)])
def test_attitude_bias_is_flown_out_with_the_position_offset_the_gains_give(axis, bias):
    # The IMU reads roll/pitch + b. Holding position needs the true attitude at trim; in that
    # steady state the cyclic is the trim's and the rates are zero, so the attitude PID sees no
    # error: the measured angle equals the command, i.e. the command is trim + b. The position
    # loop (a PD: x.ki = y.ki = 0) gives that only at the offset e = b / kp:
    # pitch_cmd = trim - kp_x (-x)  =>  x = b / kp_x;  roll_cmd = trim + kp_y (-y)  =>
    # y = -b / kp_y (control/cascaded.hpp).
    b = [0.0, 0.0, 0.0]
    b[axis] = bias
    # The scenario gains have position integral action, which would fly the offset out: PD here.
    s = truth_loop(duration=6.0, **{"imu.attitude_bias": b, "controller.x.ki": 0.0, "controller.y.ki": 0.0})
    c = s.config.controller
    assert c.x.ki == 0.0 and c.y.ki == 0.0, "the expectation below is for PD position loops"
    loop, r = run_loop(s)
    assert loop.status == "ok", loop.status
    expected = [0.0, 0.0]
    if axis == 1:
        expected[0] = bias / c.x.kp
    else:
        expected[1] = -bias / c.y.kp
    np.testing.assert_allclose(r["position"][-1, :2], expected, rtol=0.03, atol=2e-4)
    # The true attitude is back at the trim (a tilted vehicle would be accelerating).
    np.testing.assert_allclose(r["euler"][-1, :2], loop.trim_euler[:2], atol=1e-3)


# Catches: a gyro bias not reaching the rate (D) input of the inner loops, or reaching it with
# the wrong sign or axis. Checked by hand: gyro_bias zero in the integral-off run fails.
@pytest.mark.parametrize("axis", [0, 1, 2])
@pytest.mark.parametrize("integral", [True, False])
def test_gyro_bias_gives_the_steady_attitude_error_of_the_pid_law(axis, integral):
    # The attitude comes from the IMU's attitude output, not from integrating the gyro, so a
    # gyro bias b enters only the D input (-gyro) of the roll, pitch and yaw PIDs. In steady
    # state (true rate 0, cyclic / tail at trim) the PID output is 0: kp e + ki I - kd b = 0.
    # With integral action the integrator takes kd b and e -> 0; without it e = kd b / kp,
    # which the position loop answers as for an attitude bias of e (test above):
    #   pitch: x = (kd/kp)_pitch b / kp_x;  roll: y = -(kd/kp)_roll b / kp_y;  yaw: psi = -(kd/kp)_yaw b.
    bias = 0.05
    b = [0.0, 0.0, 0.0]
    b[axis] = bias
    kw = {"imu.gyro_bias": b, "controller.x.ki": 0.0, "controller.y.ki": 0.0}  # PD position loops
    if not integral:
        kw.update({"controller.roll.ki": 0.0, "controller.pitch.ki": 0.0, "controller.yaw.ki": 0.0})
    s = truth_loop(duration=6.0, **kw)
    c = s.config.controller
    loop, r = run_loop(s)
    assert loop.status == "ok", loop.status
    pid = (c.roll, c.pitch, c.yaw)[axis]
    error_without_integral = pid.kd * bias / pid.kp
    offset = np.zeros(3)  # x, y (m), yaw (rad) without integral action
    if axis == 0:
        offset[1] = -error_without_integral / c.y.kp
    elif axis == 1:
        offset[0] = error_without_integral / c.x.kp
    else:
        offset[2] = -error_without_integral
    expected = np.zeros(3) if integral else offset
    final = np.array([r["position"][-1, 0], r["position"][-1, 1], r["euler"][-1, 2]])
    # 5 % of the integral-free offset (mm, mrad) covers the settling after 6 s; 0.1 mm / mrad
    # on the axes the bias does not drive.
    tolerance = np.where(offset != 0.0, 0.05 * np.abs(offset), 1e-4)
    assert np.all(np.abs(final - expected) <= tolerance), (final, expected, tolerance)


def velocity_filter_steady_error(gain: float, bias: float, steps_per_frame: int, dt: float) -> float:
    """The FlowVelocityFilter run on its own at rest with a constant accelerometer bias: its
    steady error right after a frame's correction (what the telemetry records)."""
    f = _core.FlowVelocityFilter(_core.VelocityFilterParams(gain))
    for _ in range(400):
        f.correct(np.zeros(2))
        for _ in range(steps_per_frame):
            f.predict(np.array([bias, 0.0]), dt)
    f.correct(np.zeros(2))
    return float(f.velocity[0])


# Catches: an accelerometer bias missing from the velocity filter's prediction, on the wrong
# axis, with the wrong sign, or not rotated to NED. Checked by hand: accel_bias zero in the
# run fails (error 0 instead of ~0.13 m/s).
@pytest.mark.parametrize("bias", [(0.2, 0.0), (0.0, -0.3)])
def test_accelerometer_bias_offsets_the_velocity_filter_as_its_equation_gives(bias):
    # Hover on the snapshot (vision position and velocity). The filter integrates the
    # accelerometer between frames and is pulled gain * (flow - mean) each frame: a bias b gives
    # the steady offset b T (1 - gain/2) / gain (0.13 m/s for 0.2 m/s^2 at gain 0.03), here
    # from the filter class itself. Level and at yaw 0, body x/y are north/east.
    s = calm_2d(duration=4.0, initial_velocity_ned=[0.0, 0.0, 0.0], snapshot_time=0.04,
                **{"imu.accel_bias": [bias[0], bias[1], 0.0]})
    r = s.run()
    assert r.ok, r.status
    gain = s.config.velocity_filter.gain
    assert gain > 0.0
    spf = s.config.steps_per_frame
    expected = [velocity_filter_steady_error(gain, b, spf, s.config.dt) for b in bias]
    assert expected[0] == pytest.approx(bias[0] * T_FRAME * (1 - gain / 2) / gain, rel=1e-3, abs=1e-9)
    late = r.t >= 2.5  # 3 filter time constants (T / gain = 0.67 s) after the start
    error = (r.velocity_estimate - r.velocity[:, :2])[late].mean(axis=0)
    np.testing.assert_allclose(error, expected, rtol=0.05, atol=0.005)


def height_filter_steady_error(alpha: float, beta: float, bias: float, steps_per_frame: int, dt: float):
    """The SnapshotHeightFilter on its own at rest with exact loom (0) and range (1 m) and an
    accelerometer bias (NED down): its steady (climb-rate, height) error after a frame."""
    f = _core.SnapshotHeightFilter(_core.HeightFilterParams(alpha=alpha, beta=beta))
    f.reset(1.0, 0.0)
    for _ in range(500):
        f.correct_climb_rate(0.0)
        f.correct_height(1.0)
        for _ in range(steps_per_frame):
            f.predict(-G + bias, dt)
    f.correct_climb_rate(0.0)
    f.correct_height(1.0)
    return f.climb_rate, f.height - 1.0


# Catches: an accelerometer z bias missing from (or entering with the wrong sign) the 3D height
# filter's prediction (eq 11-12). Checked by hand: accel_bias zero in the run fails.
@pytest.mark.parametrize("bias", [0.2, -0.3])
def test_accelerometer_bias_offsets_the_3d_height_filter_as_eq_11_15_give(bias):
    # Eq 11-15 with a bias b on the vertical specific force: the climb rate settles at
    # -(1 - alpha) b T / alpha (-36 mm/s for 0.2 m/s^2) and the height at (1 - beta)/beta T
    # (w - b T / 2) (-7 mm), here from the filter class run on its own. The gust feedforward also
    # reads the accelerometer (a z bias looks like a thrust change) and moves the vehicle; it is
    # off so that the hover stays quiet, which the filter's error does not depend on.
    s = scenarios.snapshot_3d(seed=0, duration=4.0, resolution=200, wind_enabled=False,
                              **{"imu.accel_bias": [0.0, 0.0, bias], "controller.gust.height": False,
                                 "controller.gust.yaw": False})
    r = s.run()
    assert r.ok, r.status
    hf = s.config.height_filter
    w_expected, z_expected = height_filter_steady_error(hf.alpha, hf.beta, bias, s.config.steps_per_frame, s.config.dt)
    assert w_expected == pytest.approx(-(1 - hf.alpha) * bias * T_FRAME / hf.alpha, rel=1e-6)
    late = r.t >= 2.0
    w_error = (r.vertical_velocity_estimate + r.velocity[:, 2])[late].mean()
    z_error = (r.height_estimate - r.height)[late].mean()
    # The loom adds at most ~1 mm/s of its own in calm air: 10 %.
    assert w_error == pytest.approx(w_expected, rel=0.1)
    # The range from the snapshot scale change carries a bias of a few % of the ~2 cm height
    # offset the accelerometer bias itself causes (~1 mm): 30 % of the 7-10 mm.
    assert z_error == pytest.approx(z_expected, rel=0.3)


# --- events: yaw_reference, horizontal_source, velocity_feedback ------------------------------

# Catches: a yaw-reference event ignored, applied early or late, or with the wrong sign.
# Checked by hand: the event's value 0 (heading never moves) and its time 0.5 s (moves before
# 1 s) both fail.
@pytest.mark.parametrize("step", [0.3, -0.2])
def test_yaw_reference_event_turns_the_heading_after_its_time_and_not_before(step):
    t_event = 1.0
    s = truth_loop(duration=4.0)
    s.config.events = [_core.Event(t_event, _core.EventKind.yaw_reference, step)]
    r = s.run()
    assert r.ok, r.status
    t, psi = r.dyn_t, r.dyn_euler[:, 2]
    # Nothing can move the heading before the tail command given at t_event has passed the
    # servo delay line: until t_event + Td the heading is the trim's, to rounding.
    assert np.abs(psi[t <= t_event + servo_delay(s) + 1e-9]).max() < 1e-9
    # After it the heading turns towards the new reference: past half of it within 1 s (the
    # yaw loop's crossover is a few rad/s), and on average near it afterwards.
    k = np.searchsorted(t, t_event + 1.0)
    assert psi[k] / step > 0.5
    assert np.mean(psi[t >= t_event + 0.5]) / step == pytest.approx(1.0, abs=0.5)


# Catches: a horizontal-source event ignored or applied at the wrong time (the vision hold
# of the snapshot point would never start, or start early). Checked by hand: without the
# horizontal_source event the run goes back to the origin (fails).
def test_horizontal_source_event_hands_over_to_vision_at_its_time():
    # Truth feedback flies a 0.36 m offset back to the origin. At t_event the source becomes
    # vision and a snapshot is taken: from then on the vehicle holds where it was at t_event.
    t_event = 0.5
    kw = dict(duration=3.0, resolution=200, horizontal_source="truth", wind_enabled=False,
              initial_velocity_ned=[0.0, 0.0, 0.0], initial_position_ne=[0.3, -0.2], snapshot_trigger="never")
    events = [_core.Event(t_event, _core.EventKind.horizontal_source, 1.0),
              _core.Event(t_event, _core.EventKind.take_snapshot)]
    base = scenarios.snapshot_2d(**kw).run()
    s = scenarios.snapshot_2d(**kw)
    s.config.events = events
    r = s.run()
    assert base.ok and r.ok, (base.status, r.status)
    assert r.snapshot_time == pytest.approx(t_event)
    # Identical until the first outer-loop command after the switch has passed the servo
    # delay; different after.
    same = r.t <= t_event + servo_delay(s) + 1e-9
    np.testing.assert_array_equal(r.position[same], base.position[same])
    assert not np.array_equal(r.position[~same], base.position[~same])
    # Truth holds the origin; vision holds the snapshot point (0.19 m away). Both to within a
    # few cm by the end (the paper's calm-air 2D run; docs/model.md § The scenarios and
    # what the paper reports).
    k = r.snapshot_index()
    assert np.hypot(*r.position[k, :2]) > 0.15
    assert np.hypot(*base.position[-1, :2]) < 0.03
    assert np.hypot(*(r.position[-1, :2] - r.position[k, :2])) < 0.03


# Catches: a velocity-feedback event ignored, applied at the wrong frame, or the outer loop
# not holding the trim attitude while the feedback is off. Checked by hand: without the event
# (never on) the speed stays ~1 m/s (fails); an event at 0.3 s moves the trajectory early (fails).
def test_velocity_feedback_event_starts_the_damping_at_its_time():
    t_event = 0.6
    kw = dict(duration=2.0, initial_velocity_ned=[1.0, 0.5, 0.0], snapshot_trigger="never",
              velocity_feedback_time=100.0)
    base = calm_2d(**kw).run()
    s = calm_2d(**kw)
    s.config.events = [_core.Event(t_event, _core.EventKind.velocity_feedback, 1.0)]
    loop, r = run_loop(s)
    assert base.ok and loop.status == "ok", (base.status, loop.status)
    t = r["t"]
    before = t < t_event - 1e-9
    np.testing.assert_array_equal(r["velocity_feedback"], np.where(before, 0.0, 1.0))
    # While off, the outer loop commands the trim attitude.
    np.testing.assert_array_equal(r["attitude_command"][before], np.tile(loop.trim_euler[:2], (before.sum(), 1)))
    same = t <= t_event + servo_delay(s) + 1e-9
    np.testing.assert_array_equal(r["position"][same], base.position[same])
    # Without damping the vehicle coasts (the model has no drag; only the flapping blow-back,
    # g Au u ~ 0.04 m/s^2 per m/s, acts until the pitch loop's cyclic takes it): it keeps
    # three quarters of its speed over the second after t_event. With the damping on, the
    # tilt limit allows g tan(0.15) = 1.5 m/s^2: more than half of the 1.1 m/s is gone within
    # that second (after the delay and lags).
    speed = np.hypot(r["velocity"][:, 0], r["velocity"][:, 1])
    k, k1 = np.searchsorted(t, t_event - 1e-9), np.searchsorted(t, t_event + 1.0)
    assert base.horizontal_speed[k1] > 0.75 * base.horizontal_speed[k]
    assert speed[k1] < 0.5 * speed[k]


# Catches: a velocity-feedback event with value 0 not turning the damping off (the outer loop
# must then hold the trim attitude). Checked by hand: the event's value 1 fails.
def test_velocity_feedback_event_can_turn_the_damping_off():
    t_event = 0.4
    s = calm_2d(duration=1.0, snapshot_trigger="never")
    s.config.events = [_core.Event(t_event, _core.EventKind.velocity_feedback, 0.0)]
    loop, r = run_loop(s)
    assert loop.status == "ok", loop.status
    after = r["t"] >= t_event - 1e-9
    assert (r["velocity_feedback"][~after] == 1).all() and (r["velocity_feedback"][after] == 0).all()
    assert not np.allclose(r["attitude_command"][~after], loop.trim_euler[:2])
    np.testing.assert_array_equal(r["attitude_command"][after], np.tile(loop.trim_euler[:2], (after.sum(), 1)))


# --- trim and hover in a mean wind --------------------------------------------------------

def blowback(params, rotor_speed: float, thrust: float) -> float:
    """docs/model.md § Flapping: Au = (2 / (Omega R)) (8 C_T / (a sigma) + sqrt(C_T / 2))."""
    R = params.rotor_radius
    sigma = params.blades * params.blade_chord / (math.pi * R)
    ct = thrust / (params.air_density * math.pi * R**2 * (rotor_speed * R) ** 2)
    a_sigma = params.lift_slope * sigma
    return 2.0 / (rotor_speed * R) * (8.0 * ct / a_sigma + math.sqrt(ct / 2.0))


@pytest.mark.parametrize("wind", [(2.0, 0.0, 0.0), (0.0, 2.0, 0.0), (-3.0, 1.0, 0.0), (1.0, -1.0, 0.0)])
def test_trim_in_a_mean_wind_tilts_the_rotor_command_into_the_wind(wind):
    # The forces of docs/model.md § Rotor thrust and inflow are the rotor thrust along the TPP
    # normal and the tail thrust: there is no fuselage drag and no rotor H-force. Holding still in a
    # wind then needs the same force balance as in calm air: a level TPP (flapping a = b = 0, no hub
    # moment) and the calm pitch (0). What the wind changes is the blow-back Au u_air of the
    # flapping (eq 1): the cyclic cancels it, d_lon = -Au u_air and d_lat = +Au v_air
    # (Alon = Blat = 1) with (u_air, v_air) the vehicle's body-axis air velocity (-wind at rest), i.e. the
    # commanded disc tilt (-d_lon, d_lat) (aft positive d_lon, right positive d_lat) points into the
    # wind, towards where it comes from.
    heli = sh.Helicopter()
    w = np.array(wind, dtype=float)
    calm = heli.trim_hover(1.0, 0.0)
    trim = heli.trim_hover(1.0, 0.0, w)
    assert trim.residual < 1e-8
    assert abs(trim.flap_a) < 1e-9 and abs(trim.flap_b) < 1e-9
    assert trim.pitch == pytest.approx(calm.pitch, abs=1e-9)
    # Body-axis air velocity of the vehicle at rest: -R^T wind.
    phi, theta = trim.roll, trim.pitch
    cph, sph, cth, sth = math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta)
    R = np.array([[cth, sph * sth, cph * sth], [0.0, cph, -sph], [-sth, sph * cth, cph * cth]])  # body -> NED, yaw 0
    air = -R.T @ w
    # The thrust balances the weight's body-z component (b = 0): T = m g cos(phi) cos(theta).
    p = heli.params
    thrust = p.mass * G * cph * cth
    au = blowback(p, trim.rotor_speed, thrust)
    assert trim.controls.d_lon == pytest.approx(-au * air[0], rel=0.01, abs=1e-12)
    assert trim.controls.d_lat == pytest.approx(au * air[1], rel=0.01, abs=1e-12)
    tilt = np.array([-trim.controls.d_lon, trim.controls.d_lat])
    into_wind = -w[:2] / np.linalg.norm(w[:2])
    assert np.dot(tilt, into_wind) / np.linalg.norm(tilt) > 0.99
    # Translational lift: the rotor carries the weight at a lower speed in any wind (mu^2 term
    # of C_T), so the trim rotor speed drops.
    assert trim.rotor_speed < calm.rotor_speed


# Catches: a closed loop that starts in a mean wind off its trim (the controller's operating
# point from the calm trim or the wrong wind, the mean wind not added to the dynamics). Checked
# by hand: controller_trim_from_model False (the controller keeps the calm trim) moves the
# vehicle by 3-6 cm (fails); wind_series = -mean wind (calm air, wind trim) fails.
@pytest.mark.parametrize("wind", [(2.0, 0.0, 0.0), (-1.0, 1.5, 0.0)])
def test_truth_loop_started_in_a_mean_wind_stays_put(wind):
    # The run starts in the trim for this wind and the controller's operating point is that
    # trim: an equilibrium. Nothing but the trim residual (< 1e-8 m/s^2) can move it: over
    # 3 s that is far below a micrometre. Without the gust feedforward (with it: the test below).
    s = truth_loop(duration=3.0, mean_wind=list(wind),
                   **{"controller.gust.yaw": False, "controller.gust.height": False})
    r = s.run()
    assert r.ok, r.status
    assert np.abs(r.dyn_wind - np.array(wind)).max() == 0.0
    assert np.abs(r.position[:, :2]).max() < 1e-6
    assert np.abs(r.height - 1.0).max() < 1e-6
    assert np.abs(r.euler[:, 2]).max() < 1e-6


# Catches: the vision loop failing to hold in a mean wind (off its trim, or the wind missing
# from the dynamics). Checked by hand: controller_trim_from_model False (24 cm) and
# wind_series = -mean wind (calm dynamics, wind trim: 7 cm) both fail.
def test_vision_loop_holds_the_snapshot_point_in_a_mean_wind():
    s = calm_2d(duration=3.0, initial_velocity_ned=[0.0, 0.0, 0.0], snapshot_time=0.04, mean_wind=[2.0, -1.0, 0.0],
                **{"controller.gust.yaw": False, "controller.gust.height": False})
    r = s.run()
    assert r.ok, r.status
    # In trim from the start: only the vision's own noise moves it (the paper's calm air:
    # within a few cm; millimetres expected).
    assert np.hypot(*(r.position[:, :2] - r.position[0, :2]).T).max() < 0.01
    assert np.abs(r.height - 1.0).max() < 0.01


# Catches: a gust observer whose zero point is the calm hover rather than the trim (a steady
# wind is then read as a permanent gust, turning the heading ~0.7 deg (yaw) and moving the
# height ~6 cm (height) in 2 m/s); checked by hand with that observer: both failed.
@pytest.mark.parametrize("feedforward", ["yaw", "height"])
def test_gust_feedforward_leaves_a_mean_wind_trim_alone(feedforward):
    # As test_truth_loop_started_in_a_mean_wind_stays_put with one gust feedforward on: an
    # observer referenced to the trim would see no gust in a steady wind. The bounds are far
    # below what the wind does today and well above what a non-exact fix would leave.
    flags = {"controller.gust.yaw": feedforward == "yaw", "controller.gust.height": feedforward == "height"}
    r = truth_loop(duration=3.0, mean_wind=[2.0, 0.0, 0.0], **flags).run()
    assert r.ok, r.status
    assert np.abs(r.position[:, :2]).max() < 1e-4
    assert np.abs(r.height - 1.0).max() < 1e-4
    assert np.abs(r.euler[:, 2]).max() < 1e-3


# --- vibration in the render --------------------------------------------------------------

def vibration_pair(resolution: int, frequency_hz: float, duration: float = 2.0):
    """The same truth-feedback hover (vision computed, not fed back) with and without the camera
    vibration: the dynamics are identical, only the rendered pose differs."""
    out = []
    for on in (True, False):
        kw = dict(duration=duration, resolution=resolution, horizontal_source="truth", wind_enabled=False,
                  initial_velocity_ned=[0.0, 0.0, 0.0], snapshot_time=0.0, vibration_enabled=on)
        if frequency_hz > 0:
            kw["vibration.frequency_hz"] = frequency_hz
        out.append(run_loop(scenarios.snapshot_2d(**kw)))
    (loop, on), (_, off) = out
    np.testing.assert_array_equal(on["position"], off["position"])
    return loop, on, off


def sinusoid_fit(t, y, frequency_hz):
    """Least-squares (cos, sin, constant) coefficients of y at frequency_hz."""
    X = np.column_stack([np.cos(2 * np.pi * frequency_hz * t), np.sin(2 * np.pi * frequency_hz * t), np.ones_like(t)])
    return np.linalg.lstsq(X, y, rcond=None)[0]


# Catches: vibration not applied to the rendered pose, applied with the wrong amplitude,
# frequency, axis or direction. Checked by hand: vibration_enabled False in the "on" run
# (amplitude 0), vibration.frequency_hz 10 instead of 12.5 and horizontal_accel 1 g all fail.
def test_vibration_moves_the_rendered_view_by_the_model_amplitude():
    # docs/model.md § Rotor vibration: 2 g horizontal at frequency f is a camera displacement of
    # amplitude A / (2 pi f)^2 (here at 12.5 Hz, a quarter of the frame rate, so that the frames
    # sample it at four phases: 3.2 mm, 0.55 px at 1 m with the 200 px camera). The snapshot
    # displacement of the vibrated run minus that of the still one is the offset seen through the
    # camera: content (+cols, +rows) = (-f dy_b / h, +f dx_b / h) (docs/model.md § Frames and
    # signs). The horizontal offset is a rotating imbalance (env/vibration.hpp):
    # x = -A/w^2 cos(w t), y = +A/w^2 sin(w t) at zero phase, so cols = -P sin(w t) and
    # rows = -P cos(w t).
    freq = 12.5
    loop, on, off = vibration_pair(200, freq)
    assert loop.status == "ok", loop.status
    amplitude_m = 2 * G / (2 * np.pi * freq) ** 2  # the paper's 2 g
    height = -on["position"][:, 2].mean()
    expected_px = loop.focal_px * amplitude_m / height
    t = on["t"]
    d = on["snapshot_displacement_px"] - off["snapshot_displacement_px"]
    cols = sinusoid_fit(t, d[:, 0], freq)
    rows = sinusoid_fit(t, d[:, 1], freq)
    assert cols[1] == pytest.approx(-expected_px, rel=0.05) and abs(cols[0]) < 0.05 * expected_px
    assert rows[0] == pytest.approx(-expected_px, rel=0.05) and abs(rows[1]) < 0.05 * expected_px
    # Without the vibration nothing at that frequency.
    for axis in range(2):
        c = sinusoid_fit(t, off["snapshot_displacement_px"][:, axis], freq)
        assert np.hypot(c[0], c[1]) < 0.01 * expected_px
    # The frame-to-frame flow sees the same offsets, differenced: content moved by
    # f/h (offset_k - offset_k-1); at a quarter period per frame its amplitude is sqrt(2) P.
    dflow = on["flow_px"][1:] - off["flow_px"][1:]
    amp = [np.hypot(*sinusoid_fit(t[1:], dflow[:, axis], freq)[:2]) for axis in range(2)]
    np.testing.assert_allclose(amp, math.sqrt(2) * expected_px, rtol=0.05)


# Catches: the default vibration (2 g at the trimmed rotor speed) not reaching the render or at
# the wrong frequency. Checked by hand: vibration_enabled False in the "on" run and
# vibration.frequency_hz = 45 both fail.
def test_default_once_per_rev_vibration_is_seen_aliased_at_its_amplitude():
    # docs/model.md § Rotor vibration: 2 g at the rotor frequency (Omega / 2 pi, 48 Hz): 0.22 mm, a
    # 0.075 px view offset with the 400 px camera at 1 m. Sampled at 50 frames/s it appears at
    # the alias |f - 50| ~ 2 Hz, with the same amplitude.
    loop, on, off = vibration_pair(400, 0.0)
    assert loop.status == "ok", loop.status
    freq = on["rotor_speed"][0] / (2 * np.pi)
    alias = abs(freq - round(freq / FRAME_RATE) * FRAME_RATE)
    assert 1.0 < alias < 4.0
    expected_px = loop.focal_px * 2 * G / (2 * np.pi * freq) ** 2 / (-on["position"][:, 2].mean())
    d = on["snapshot_displacement_px"] - off["snapshot_displacement_px"]
    for axis in range(2):
        c = sinusoid_fit(on["t"], d[:, axis], alias)
        assert np.hypot(c[0], c[1]) == pytest.approx(expected_px, rel=0.1)


# --- derotation ---------------------------------------------------------------------------

# Catches: derotation missing, with the wrong sign or scale (not f * attitude change), on the
# wrong axis, or not applied to the snapshot. Checked by hand: derotate False in the "on" run
# fails (residual = the whole rotation flow).
def test_derotation_removes_the_attitude_change_flow():
    # Truth feedback flies a 18 cm offset back (pitch and roll swing by tenths of a rad); the vision
    # runs alongside without feeding back, so derotate on/off fly the same path. Geometry
    # (docs/model.md § Frames and signs): between two frames the content moves by the translation
    # (-f dy_b / h, +f dx_b / h) plus, for attitude changes (d roll, d pitch), f (d roll, d pitch)
    # at the image centre (closed_loop.hpp). Averaged over the image the rotation's perspective adds
    # up to <(r/f)^2> ~ tan^2(fov/2)/3 = 11 %, so the flow without derotation is the translation
    # plus (1 - 1.2) f d(attitude), and with it the translation plus a remainder of at most ~20 % of
    # f d(attitude).
    runs = {}
    for derotate in (True, False):
        s = scenarios.snapshot_2d(seed=0, duration=2.0, resolution=200, wind_enabled=False, vibration_enabled=False,
                                  horizontal_source="truth", derotate=derotate, initial_velocity_ned=[0.0, 0.0, 0.0],
                                  initial_position_ne=[0.15, -0.1], snapshot_time=0.0)
        runs[derotate] = run_loop(s)
    (loop, on), (_, off) = runs[True], runs[False]
    assert loop.status == "ok", loop.status
    np.testing.assert_array_equal(on["position"], off["position"])
    f = loop.focal_px
    pos, euler = on["position"], on["euler"]
    h = -pos[:, 2]

    def translation_px(d_ned, yaw, height):
        dxb = np.cos(yaw) * d_ned[:, 0] + np.sin(yaw) * d_ned[:, 1]
        dyb = -np.sin(yaw) * d_ned[:, 0] + np.cos(yaw) * d_ned[:, 1]
        return np.column_stack([-f * dyb / height, f * dxb / height])

    # Frame to frame.
    trans = translation_px(np.diff(pos[:, :2], axis=0), 0.5 * (euler[1:, 2] + euler[:-1, 2]), 0.5 * (h[1:] + h[:-1]))
    rot = f * np.diff(euler[:, :2], axis=0)
    assert rms(rot) > 3 * rms(trans)  # the manoeuvre is rotation-dominated
    raw, derotated = off["flow_px"][1:], on["flow_px"][1:]
    for axis in range(2):
        gain = np.sum((raw - trans)[:, axis] * rot[:, axis]) / np.sum(rot[:, axis] ** 2)
        assert 0.95 < gain < 1.2, (axis, gain)
    assert rms(derotated - trans) < 0.2 * rms(rot)
    assert rms(derotated - trans) < 0.2 * rms(raw - trans)
    # Against the snapshot (taken at t = 0): displacement since then plus f (attitude - its
    # attitude at the snapshot).
    trans_s = translation_px(pos[:, :2] - pos[0, :2], euler[:, 2], h)
    rot_s = f * (euler[:, :2] - euler[0, :2])
    raw_s, derot_s = off["snapshot_displacement_px"], on["snapshot_displacement_px"]
    assert np.isfinite(derot_s).all()
    assert rms(derot_s - trans_s) < 0.2 * rms(rot_s)
    assert rms(raw_s - trans_s - rot_s) < 0.2 * rms(rot_s)


# --- the paper's configuration ------------------------------------------------------------

# Catches: the paper's configuration (single-step I2A, no derotation, raw flow) no longer
# completing, or the raw-flow path not being the raw flow. Checked by hand: velocity_filter.gain
# 0.03 (velocity_estimate != flow_velocity) fails; controller.roll.kp = 5 (an unstable roll
# loop: attitude limit) fails.
def test_the_papers_exact_configuration_completes_in_calm_air():
    # The paper's 2D set-up as the paper ran it: paper-mode I2A (400 px: its 128 px patch and +-32
    # px shift need 223 px), no derotation, the raw flow velocity (gain 0). With our gains the
    # attitude change enters the velocity and position feedback and the vehicle does not brake
    # (README, "Scenario settings beyond the paper"): it limit-cycles in pitch and roll and drifts
    # off the snapshot point, and the tilt swings move the (truth-sensed) height by more than the
    # paper's 10 cm. So the bound is the weakest one the acceptance bounds set for every run
    # (docs/model.md § Acceptance bounds): it completes (no ground contact, attitude within
    # max_attitude, no fly-away).
    s = scenarios.snapshot_2d(seed=0, duration=5.0, wind_enabled=False, i2a_mode="paper", derotate=False,
                              **{"velocity_filter.gain": 0.0})
    c = s.config
    assert c.camera_width == 400 and not c.derotate and c.velocity_filter.gain == 0.0
    paper = _core.I2AParams.paper()
    assert (paper.prefilter, paper.patch, paper.shift, paper.grid, paper.mode) == (32, 128, 32, 16, sh.I2AMode.paper)  # the paper's settings
    for i2a in (c.flow, c.snapshot):
        assert (i2a.prefilter, i2a.patch, i2a.shift, i2a.grid, i2a.mode) == (32, 128, 32, 16, sh.I2AMode.paper)
    r = s.run()
    assert r.ok, r.status
    assert r.snapshot_time == pytest.approx(3.0)
    # Gain 0: the outer loop damps with the raw flow, sample for sample.
    ok = np.isfinite(r.flow_velocity[:, 0])
    assert ok[1:].all()
    np.testing.assert_array_equal(r.velocity_estimate[ok], r.flow_velocity[ok])


# --- the velocity estimate ----------------------------------------------------------------

# Catches: a velocity estimate that does not follow the true velocity (wrong scale, sign,
# frame, lag) or an IMU-aided filter that does not beat the raw flow. Checked by hand:
# velocity_filter.gain 0 (the estimate is the raw flow: 16-18 cm/s rms error, 0.3 of the
# velocity's rms) and imu.accel_bias [0.5, 0, 0] fail.
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_velocity_estimate_follows_the_true_velocity(seed):
    # The 2D braking from 2 m/s in light gusts (W20 = 1 m/s; the seed draws them). The filter
    # (velocity_filter.gain g = 0.03) passes white flow noise with a std ratio of
    # sqrt(g / (2 - g)) = 0.12 and tracks the accelerometer without lag, so its error is a
    # fraction of one frame pair's flow error (half, leaving room for coloured flow error), and
    # small against the velocity's own rms (10 %).
    s = scenarios.snapshot_2d(seed=seed, duration=3.0, resolution=200, w20=1.0)
    r = s.run()
    assert r.ok, r.status
    v = r.velocity[1:, :2]
    mean_v = 0.5 * (r.velocity[1:, :2] + r.velocity[:-1, :2])  # what one frame pair's flow measures
    estimate, flow = r.velocity_estimate[1:], r.flow_velocity[1:]
    assert np.isfinite(estimate).all() and np.isfinite(flow).all()
    error = rms(estimate - v)
    assert error < 0.1 * rms(v)
    assert error < 0.5 * rms(flow - mean_v)


# --- re-snapshot with a vision height --------------------------------------------------------

# Catches: resnapshot_px not re-taking the snapshot, re-taking it early or late, or a re-take
# that breaks the position or height estimate. Checked by hand: resnapshot_px 0 (one snapshot,
# count 1) fails; an estimate that dropped the accumulated offset at each re-take (built from
# this run's telemetry) jumps by > 5 cm and fails the continuity check.
@pytest.mark.parametrize("velocity", [(0.25, 0.0), (0.0, -0.25), (0.3, -0.15)])
def test_resnapshot_with_a_vision_height_continues_the_estimate(velocity):
    # 3D: height from the snapshot scale change and loom (eq 11-15). Position feedback off, so
    # the vehicle drifts 6-9 cm while the flow damps it; with a 5 px threshold (2.9 cm at 1 m
    # with the 200 px camera) the snapshot is re-taken a few times.
    threshold = 5.0
    s = scenarios.snapshot_3d(seed=0, duration=3.0, resolution=200, wind_enabled=False,
                              initial_velocity_ned=[velocity[0], velocity[1], 0.0],
                              position_feedback_after_snapshot=False, resnapshot_px=threshold)
    loop, r = run_loop(s)
    assert loop.status == "ok", loop.status
    count, px = r["snapshot_count"], r["snapshot_displacement_px"]
    k0 = int(np.argmax(count >= 1))
    assert r["t"][k0] == pytest.approx(s.config.snapshot_time)
    retakes = np.nonzero(np.diff(count) > 0)[0] + 1
    retakes = retakes[retakes > k0]
    assert len(retakes) >= 1 and count[-1] == 1 + len(retakes)
    assert (np.diff(count) >= 0).all() and (np.diff(count) <= 1).all()
    # Re-taken exactly when the displacement against the current snapshot passes the
    # threshold (the recorded displacement is the one against the old snapshot).
    norm = np.hypot(px[:, 0], px[:, 1])
    assert np.isfinite(norm[k0:]).all()
    assert (norm[retakes] > threshold).all()
    others = np.setdiff1d(np.arange(k0, len(norm)), retakes)
    assert (norm[others] <= threshold).all()
    # The estimate continues: its error against the truth (relative to the first snapshot)
    # changes across a re-take by no more than a few mm (a frame's measurement noise; a lost
    # or mis-scaled offset would jump by a good part of the 2.9 cm re-take distance).
    truth = r["position"][:, :2] - r["position"][k0, :2]
    error = r["snapshot_position"] - truth
    step = np.hypot(*np.diff(error, axis=0).T)  # step[j]: from frame j to j + 1
    assert step[retakes - 1].max() < 0.005 and step[retakes].max() < 0.005
    # It drifted over more than two re-take distances, and the estimate kept within 10 % of the
    # distance (the bound of the 2D re-snapshot test in test_scenarios_2d.py).
    assert np.hypot(*truth[-1]) > 2 * threshold / loop.focal_px
    assert np.hypot(*error[-1]) < 0.1 * np.hypot(*truth[-1])
    # The height estimate becomes the new Z0 without a jump either.
    height_error = r["height_estimate"] + r["position"][:, 2]
    height_step = np.abs(np.diff(height_error))
    assert height_step[retakes - 1].max() < 0.005 and height_step[retakes].max() < 0.005
