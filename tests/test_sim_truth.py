"""The closed loop with truth feedback (no camera): the multi-rate plumbing, the tuned gains on
the nonlinear model, events, divergence statuses, seeds."""
from __future__ import annotations

import numpy as np
import pytest

import snaphover as sh
from snaphover import _core, acceptance, scenarios


def truth(**kw):
    base = dict(camera_enabled=False, horizontal_source="truth", initial_velocity_ned=[0.0, 0.0, 0.0],
                wind_enabled=False, vibration_enabled=False)
    base.update(kw)
    return scenarios.snapshot_2d(**base)


@pytest.mark.parametrize("offset", [(0.1, 0.0), (0.0, 0.1), (-0.07, 0.07)])
def test_tuned_gains_bring_a_10cm_offset_within_1cm_in_5s(offset):
    r = truth(initial_position_ne=list(offset), duration=6.0).run()
    assert r.ok, r.status
    t = r.t
    distance = np.hypot(r.position[:, 0], r.position[:, 1])
    assert distance[0] == pytest.approx(np.hypot(*offset))
    assert distance[t >= 5.0].max() < 0.01
    # Tilting costs lift (and the tail thrust couples into roll and yaw): a few cm of height.
    assert np.abs(r.height - 1.0).max() < 0.1


def test_rates_and_shapes_of_the_telemetry():
    r = truth(duration=2.0).run()
    assert len(r.t) == 100 and len(r.dyn_t) == 2000
    np.testing.assert_allclose(np.diff(r.t), 0.02)
    np.testing.assert_allclose(np.diff(r.dyn_t), 1e-3, atol=1e-12)
    # Camera-rate truth equals the dynamics-rate truth at the frame instants.
    np.testing.assert_array_equal(r.position, r.dyn_position[::20])
    # Without a camera nothing visual is estimated.
    assert np.isnan(r.flow_velocity).all() and np.isnan(r.snapshot_position).all()
    # In hover trim the accelerometer reads -g along the thrust.
    f = r.dyn_specific_force
    assert np.linalg.norm(f, axis=1) == pytest.approx(9.81, rel=1e-3)


def test_height_target_event_and_climb_ramp():
    s = truth(duration=10.0, climb_rate=0.25)
    s.config.events = [_core.Event(1.0, _core.EventKind.height_target, 1.5)]
    r = s.run()
    assert r.ok, r.status
    ref = r.height_reference
    assert ref[r.t < 1.0].max() == 1.0
    # the reference ramps at 0.25 m/s: 1.0 -> 1.5 m takes 2 s
    k = np.searchsorted(r.t, 2.0)
    assert ref[k] == pytest.approx(1.25, abs=0.01)
    assert ref[-1] == 1.5
    assert r.height[-1] == pytest.approx(1.5, abs=0.05)
    assert r.height[r.t < 1.0].max() == pytest.approx(1.0, abs=1e-6)


def test_divergence_gives_a_readable_status():
    # A descent into the ground (the reference ramps down at 0.5 m/s). (An instant 1 m step
    # down with the scenario gains' 150 rad/s height authority trips the attitude limit first:
    # the rotor's spin-down reaction yaws the fuselage faster than the tail answers.)
    s = truth(duration=5.0, climb_rate=0.5)
    s.config.events = [_core.Event(0.5, _core.EventKind.height_target, 0.001)]
    r = s.run()
    assert not r.ok and r.status.startswith("ground contact at t = ")
    assert r.t[-1] < 5.0 and r.height[-1] > 0.0
    s = truth(duration=5.0)
    s.config.controller.roll.kp = 5.0                    # 60x the tuned gain: unstable
    r = s.run()
    assert "attitude limit exceeded" in r.status and "roll" in r.status


def test_bad_settings_raise_value_errors_naming_the_field():
    with pytest.raises(ValueError, match="duration"):
        truth(duration=-1.0).run()
    with pytest.raises(ValueError, match="frame_rate"):
        truth(frame_rate=33.0).run()
    with pytest.raises(ValueError, match="unknown setting 'wind.nope'"):
        truth(**{"wind.nope": 1.0})
    with pytest.raises(ValueError, match="height_source must be one of"):
        truth(height_source="sonar")
    with pytest.raises(ValueError, match="camera_enabled"):
        truth(horizontal_source="vision").run()


def test_same_seed_same_run_and_seeds_differ():
    kw = dict(duration=2.0, wind_enabled=True, **{"imu.gyro_noise": 0.01, "imu.accel_noise": 0.1})
    a = truth(seed=3, **kw).run()
    b = truth(seed=3, **kw).run()
    c = truth(seed=4, **kw).run()
    for name in a:
        np.testing.assert_array_equal(a[name], b[name], err_msg=name)
    assert not np.array_equal(a.dyn_wind, c.dyn_wind)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_scenario_gains_hold_1m_hover_against_dryden_w20_5(seed):
    # Catches: scenario gains (scripts/tune_scenario_gains.py) that do not hold the hover with
    # perfect sensing: the horizontal hold within the 8 cm of the acceptance bounds
    # (docs/model.md § Acceptance bounds), never half-way to the ground,
    # and a yaw loop that removes most of the heading drift the same gusts cause without it
    # (yaw kp = ki = kd = 0, yaw gust feedforward on: the drift is the torque gusts' alone).
    # The height and heading swings themselves are reported (scripts/paper_table.py, README).
    r = truth(seed=seed, duration=10.0, wind_enabled=True, w20=5.0).run()
    assert r.ok, r.status
    assert np.hypot(r.position[:, 0], r.position[:, 1]).max() <= acceptance.HOLD
    assert np.abs(r.height - 1.0).max() < 0.5
    free = truth(seed=seed, duration=10.0, wind_enabled=True, w20=5.0)
    free.config.controller.yaw = sh.PidGains(kp=0.0, ki=0.0, kd=0.0)
    drift = free.run()
    held, unheld = r.summary()["heading_range_deg"], drift.summary()["heading_range_deg"]
    assert (not drift.ok) or held < 0.25 * unheld, (held, unheld)


def test_bad_camera_and_texture_settings_raise():
    s = scenarios.snapshot_2d(duration=0.1)
    with pytest.raises(ValueError, match="uint8"):
        s.set("texture", np.zeros((64, 64), dtype=np.float32))
    with pytest.raises(ValueError, match="texture must have dtype uint8"):
        s.config.texture = np.zeros((64, 64), dtype=np.float64)
    with pytest.raises(ValueError, match="does not exist"):
        s.set("texture", "/nonexistent/field.png")
    with pytest.raises(ValueError, match="smaller than the"):
        scenarios.snapshot_2d(duration=0.1, resolution=64).run()
    with pytest.raises(ValueError, match="camera_fov"):
        scenarios.snapshot_2d(duration=0.1, fov_deg=200.0).run()
    with pytest.raises(ValueError, match="alpha"):
        scenarios.snapshot_3d(duration=0.1, alpha=2.0).run()
    with pytest.raises(ValueError, match="i2a_mode must be"):
        scenarios.snapshot_2d(i2a_mode="fast")
    with pytest.raises(ValueError, match="initial_height"):
        scenarios.snapshot_2d(initial_height=0.01).run()


def test_gray_texture_array_and_small_camera_run():
    rng = np.random.default_rng(0)
    texture = (rng.random((256, 256)) * 255).astype(np.uint8)
    r = scenarios.snapshot_2d(duration=0.5, texture=texture, resolution=200,
                              **{"flow.patch": 64, "flow.shift": 8, "flow.prefilter": 8,
                                 "snapshot.patch": 64, "snapshot.prefilter": 8}).run()
    assert r.ok, r.status
    assert np.isfinite(r.flow_velocity[1:]).all()


def test_wind_series_constant_and_per_step():
    # A (3,) constant: every dynamics step sees it (no Dryden: wind_enabled False).
    s = truth(duration=0.2)
    s.config.wind_series = [0.5, -0.25, 0.1]
    r = s.run()
    assert r.ok, r.status
    assert np.array_equal(r.dyn_wind, np.tile([0.5, -0.25, 0.1], (len(r.dyn_t), 1)))
    # (n, 3): row i acts over step i, and a steady north wind pushes the helicopter south
    # first (it tilts into the wind only after the position error builds).
    s = truth(duration=1.0)
    series = np.zeros((1000, 3))
    series[:, 0] = np.linspace(0.0, 2.0, 1000)
    s.config.wind_series = series
    r = s.run()
    assert r.ok, r.status
    assert np.array_equal(r.dyn_wind, series)
    assert r.position[-1, 0] > 0.001  # blown downwind (+north)


def test_wind_series_rejects_bad_input():
    c = truth(duration=1.0).config
    with pytest.raises(ValueError, match="wind_series"):
        c.wind_series = np.zeros((10, 2))
    with pytest.raises(ValueError, match="wind_series"):
        c.wind_series = [0.0, np.nan, 0.0]
    c.wind_series = np.zeros((999, 3))  # one step short of the run
    with pytest.raises(ValueError, match="wind_series"):
        _core.ClosedLoop(c)
    c.wind_series = None
    assert c.wind_series.shape == (0, 3)


def test_fly_truth_given_wind():
    still = sh.control.fly_truth(duration=1.0, offset_ned=(0.05, 0.0, 0.0))
    zeros = sh.control.fly_truth(duration=1.0, offset_ned=(0.05, 0.0, 0.0), wind=np.zeros((1000, 3)))
    assert np.array_equal(still.data, zeros.data)
    blown = sh.control.fly_truth(duration=1.0, wind=(1.0, 0.0, 0.0))
    # Downwind (+north): the only wind force in the model is the rotor's blow-back (no fuselage
    # drag), which tilts the disc away from the wind; the loop then pulls it back.
    assert blown.finite and blown["x"][-1] > 0.0 and blown["x"].max() > 1e-4
