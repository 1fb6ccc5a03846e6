"""The closed loop's stages driven one at a time (cpp/sim/, bound in ``_core.stages``).

Each test checks a stage against an independent expectation: the event times and rates the
config states, the camera geometry, a second generator of the same gusts, the IMU's bias and
noise statistics. The whole loop is tested elsewhere (tests/test_sim_*.py).
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from snaphover import _core
from snaphover.vision import image_to_ned

stages = _core.stages
FPS = 50.0


def truth_config(**settings) -> _core.ClosedLoopConfig:
    """A camera-less config with the given settings (a small texture for those that turn the
    camera on: the config's validation asks for one, the stages never render)."""
    c = _core.ClosedLoopConfig()
    c.camera_enabled = False
    c.texture = np.full((64, 64), 128, np.uint8)
    c.horizontal_source = _core.HorizontalSource.truth
    c.height_source = _core.HeightSource.truth
    for key, value in settings.items():
        setattr(c, key, value)
    return c


# ----- render ahead: the invariant the overlap rests on ---------------------------------------

def test_render_ahead_renders_only_frames_the_servo_delay_has_decided():
    # A command reaches the rotor delay_steps steps later: floor(delay / frame) frames are decided.
    assert stages.render_lookahead_frames(40, 20, 2) == 2
    assert stages.render_lookahead_frames(39, 20, 2) == 1
    assert stages.render_lookahead_frames(19, 20, 2) == 0
    assert stages.render_lookahead_frames(200, 20, 2) == 2  # at most max_frames
    stages.check_render_ahead(2, 40, 20)  # exactly covered: allowed
    with pytest.raises(ValueError, match="delay"):
        stages.check_render_ahead(2, 39, 20)
    with pytest.raises(ValueError, match="at least one frame"):
        stages.check_render_ahead(0, 40, 20)


# ----- mission --------------------------------------------------------------------------------

def run_frames(mission, n, dt=1e-3, steps=20, has_snapshot=False):
    """Frames 0..n-1: begin_frame, then the dynamics steps' reference ramp; returns the frames
    at which the snapshot was due."""
    due = []
    for k in range(n):
        t = k / FPS
        if mission.begin_frame(t, has_snapshot, False, np.zeros(2)):
            due.append(k)
            has_snapshot = True
            mission.snapshot_taken()
        for s in range(steps):
            mission.step_reference(t + s * dt, dt)
    return due


def test_mission_fires_events_at_the_first_frame_at_or_after_their_time():
    c = truth_config(velocity_feedback_time=0.5, snapshot_trigger=_core.SnapshotTrigger.never)
    c.events = [_core.Event(0.31, _core.EventKind.yaw_reference, 0.7),
                _core.Event(0.2, _core.EventKind.velocity_feedback, 0.0)]
    m = stages.Mission(c)
    for k in range(40):
        m.begin_frame(k / FPS, False, False, np.zeros(2))
        t = k / FPS
        # the yaw event at 0.31 s fires at frame 16 (0.32 s), not at 15 (0.30 s)
        assert m.yaw_reference == (0.7 if t >= 0.32 - 1e-12 else 0.0)
        # damping: off from the start (time 0.5 not reached), switched on once at frame 25
        assert m.velocity_feedback == (t >= 0.5 - 1e-12)


def test_mission_snapshot_triggers():
    # Time trigger: the first frame at or after snapshot_time.
    c = truth_config(camera_enabled=True, snapshot_trigger=_core.SnapshotTrigger.time, snapshot_time=0.1)
    c.horizontal_source = _core.HorizontalSource.vision
    assert run_frames(stages.Mission(c), 20) == [5]
    # A request waits for a delivered frame: a dropout from 0.1 s for 0.1 s delays it to 0.2 s.
    c = truth_config(camera_enabled=True, snapshot_trigger=_core.SnapshotTrigger.never)
    c.horizontal_source = _core.HorizontalSource.vision
    c.events = [_core.Event(0.1, _core.EventKind.take_snapshot, 0.0),
                _core.Event(0.1, _core.EventKind.camera_dropout, 0.1)]
    m = stages.Mission(c)
    dropped = []
    due = []
    for k in range(20):
        if m.begin_frame(k / FPS, bool(due), False, np.zeros(2)):
            due.append(k)
        dropped.append(m.frame_dropped)
    assert due == [10]
    assert [k for k, d in enumerate(dropped) if d] == [5, 6, 7, 8, 9]


def test_mission_height_ramp_and_takeoff_trigger():
    # The reference climbs from 0.15 m at 0.3 m/s: it reaches 1 m after 0.85 / 0.3 = 2.833 s;
    # the take-off trigger fires snapshot_delay = 0.5 s later, at the first frame at or after it.
    c = truth_config(initial_height=0.15, height_target=1.0, climb_rate=0.3, camera_enabled=True,
                     snapshot_trigger=_core.SnapshotTrigger.takeoff_complete, snapshot_delay=0.5,
                     min_height=0.02)
    c.horizontal_source = _core.HorizontalSource.vision
    m = stages.Mission(c)
    heights = []
    due = []
    for k in range(250):
        t = k / FPS
        if m.begin_frame(t, bool(due), False, np.zeros(2)):
            due.append(k)
        for s in range(20):
            m.step_reference(t + s * 1e-3, 1e-3)
            heights.append(m.height_reference)
    heights = np.array(heights)
    t_steps = np.arange(len(heights)) * 1e-3
    expected = np.minimum(0.15 + 0.3 * (t_steps + 1e-3), 1.0)
    np.testing.assert_allclose(heights, expected, atol=1e-9)
    reached = 0.85 / 0.3
    assert due == [math.ceil((reached + 0.5) * FPS - 1e-6)]


def test_mission_reports_each_change_of_position_feedback_once():
    # The controller restarts its position integrators on each switch-on: it must hear each
    # change, and only changes.
    calls = []
    c = truth_config(horizontal_source=_core.HorizontalSource.vision, camera_enabled=True,
                     snapshot_trigger=_core.SnapshotTrigger.never)
    c.events = [_core.Event(0.1, _core.EventKind.position_feedback, 1.0),
                _core.Event(0.2, _core.EventKind.position_feedback, 1.0),
                _core.Event(0.3, _core.EventKind.position_feedback, 0.0)]
    m = stages.Mission(c, calls.append)
    for k in range(20):
        m.begin_frame(k / FPS, False, False, np.zeros(2))
    assert calls == [True, False]


# ----- estimation -----------------------------------------------------------------------------

def test_estimation_turns_pixels_into_ned_metres_with_the_camera_geometry():
    # Fixed scale (assumed height 1 m): the snapshot position is image_to_ned of its px at the
    # IMU heading; the flow velocity the same of the flow px times the frame rate.
    f = 346.41016151377545  # 400 px, 60 deg
    c = truth_config(horizontal_source=_core.HorizontalSource.vision, camera_enabled=True,
                     scale_mode=_core.ScaleMode.fixed, assumed_height=1.0)
    est = stages.Estimation(c, f)
    est.snapshot_taken(0.0)
    m = stages.VisionMeasurement()
    m.flow_px, m.flow_valid = np.array([1.5, -2.0]), True
    m.snapshot_px, m.snapshot_valid = np.array([-20.0, 35.0]), True
    yaw = 0.6
    est.correct(m, np.array([0.0, 0.0, yaw]), True, 1.0, 0.02)
    north, east = image_to_ned(-20.0, 35.0, f, 1.0, yaw)
    np.testing.assert_allclose(est.estimate.snapshot_position, [north, east], atol=1e-12)
    vn, ve = image_to_ned(1.5, -2.0, f, 1.0, yaw)
    np.testing.assert_allclose(est.estimate.flow_velocity, [vn * FPS, ve * FPS], atol=1e-12)
    # geometry by hand: content moving down the image (+rows) is the camera moving forward
    north0, east0 = image_to_ned(0.0, f * 0.1, f, 1.0, 0.0)
    assert north0 == pytest.approx(0.1) and east0 == pytest.approx(0.0, abs=1e-15)


def test_estimation_retake_rules():
    c = truth_config(horizontal_source=_core.HorizontalSource.vision, camera_enabled=True, resnapshot_px=40.0,
                     snapshot_lost_action=_core.SnapshotLostAction.resnapshot)
    est = stages.Estimation(c, 346.4)
    m = stages.VisionMeasurement()
    m.snapshot_px, m.snapshot_valid = np.array([30.0, 20.0]), True  # 36 px: within
    assert est.retake_due(m, True) == "none"
    m.snapshot_px = np.array([30.0, 30.0])  # 42 px: beyond
    assert est.retake_due(m, True) == "displaced"
    lost = stages.VisionMeasurement()  # no valid match
    assert est.retake_due(lost, True) == "lost"
    assert est.retake_due(lost, False) == "none"  # no snapshot yet: nothing to lose


# ----- wind schedule ----------------------------------------------------------------------------

@pytest.mark.parametrize("seed", [0, 3])
def test_wind_schedule_is_the_dryden_stream_plus_the_mean_frame_by_frame(seed):
    # A second generator of the same gusts, stepped directly, gives the same winds; how many
    # frames are kept ahead (the overlap) does not change the stream.
    c = truth_config(wind_enabled=True)
    c.wind.w20, c.wind.seed = 5.0, seed
    c.wind.mean_wind_ned = np.array([1.0, -0.5, 0.0])
    w = c.wind
    w.height = c.initial_height
    w.span = 2.0 * c.helicopter.rotor_radius
    reference = _core.DrydenGenerator(w, c.dt)
    expected = np.array([reference.step() + c.wind.mean_wind_ned for _ in range(5 * 20)])
    for kept in (1, 2):
        schedule = stages.WindSchedule(c, kept)
        got = []
        for k in range(5):
            schedule.draw_until(k + kept)
            got.extend(schedule.frame(k))
        np.testing.assert_array_equal(np.array(got), expected)
    schedule = stages.WindSchedule(c, 1)
    schedule.draw_until(3)
    with pytest.raises(ValueError, match="not kept"):
        schedule.frame(0)


# ----- IMU ---------------------------------------------------------------------------------------

def test_imu_adds_its_bias_and_seeded_noise_of_the_configured_std():
    p = _core.ImuParams()
    p.attitude_bias = np.array([0.01, -0.02, 0.03])
    p.gyro_noise = 0.05
    p.seed = 7
    imu = stages.ImuModel(p)
    euler, rates, force = np.array([0.1, 0.2, 0.3]), np.zeros(3), np.array([0.0, 0.0, -9.81])
    samples = [imu.sample(euler, rates, force) for _ in range(20000)]
    np.testing.assert_allclose(samples[0].euler, euler + p.attitude_bias, atol=1e-15)  # no attitude noise
    np.testing.assert_array_equal(samples[0].accel, force)
    gyro = np.array([s.rates for s in samples])
    # the std of 20000 normals is within 3 % of 0.05 (its standard error is 0.5 %)
    np.testing.assert_allclose(gyro.std(axis=0), 0.05, rtol=0.03)
    assert np.abs(gyro.mean(axis=0)).max() < 5 * 0.05 / math.sqrt(20000)
    again = stages.ImuModel(p)
    np.testing.assert_array_equal(again.sample(euler, rates, force).rates, samples[0].rates)


def test_a_stage_built_on_its_own_refuses_the_configuration_the_loop_would():
    # The validation is the core's (the stages' constructors), not the bindings': C++ callers
    # building a stage get it too.
    good = truth_config()
    c = truth_config()
    c.duration = -1.0
    for build in (lambda: stages.Mission(c), lambda: stages.Estimation(c, 300.0), lambda: stages.WindSchedule(c)):
        with pytest.raises(ValueError, match="duration"):
            build()
    assert stages.WindSchedule(good, frames_kept=3) is not None  # lag: frames_kept - 1
