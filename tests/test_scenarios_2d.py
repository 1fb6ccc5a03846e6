"""The 2D snapshot scenario (paper section 5): its timeline, estimates and geometry on one seed.

The acceptance bounds (docs/model.md § Acceptance bounds) over several seeds are in
tests/test_scenarios_acceptance.py; the height and heading swings in gusts are reported
(scripts/paper_table.py, README), not tested against a number. Bounds here come from the model
page, the paper, geometry or a second method."""
from __future__ import annotations

import math

import numpy as np
import pytest

import snaphover as sh
from snaphover import acceptance, scenarios


@pytest.fixture(scope="module")
def windy():
    return scenarios.snapshot_2d(seed=0).run()


@pytest.fixture(scope="module")
def calm():
    return scenarios.snapshot_2d(seed=0, wind_enabled=False).run()


def test_run_completes_with_the_paper_timeline(windy):
    r = windy
    assert r.ok, r.status
    assert len(r.t) == 500 and r.t[-1] == pytest.approx(9.98)
    assert r.snapshot_time == pytest.approx(3.0)
    k = r.snapshot_index()
    assert np.isnan(r.snapshot_position[:k]).all() and np.isfinite(r.snapshot_position[k:]).all()
    assert (r.position_feedback[:k] == 0).all() and (r.position_feedback[k:] == 1).all()
    assert (r.velocity_feedback == 1).all()
    np.testing.assert_allclose(r.velocity[0], [2.0, 0.0, 0.0], atol=1e-12)
    assert r.height[0] == pytest.approx(1.0)


def test_optic_flow_damping_arrests_2_m_s_within_1_s(windy):
    s = windy.summary()
    assert s["initial_speed"] == pytest.approx(2.0)
    assert s["speed_at_1s"] < 1.0                      # paper: below 1 m/s in the first second
    assert s["time_speed_below_1"] < 1.0


def test_flow_velocity_estimate_follows_truth(windy):
    # Catches: a flow velocity with the wrong sign, axis or scale (px/frame -> m/s through the
    # focal length, frame rate and assumed height). A constant-zero estimate would have an rms
    # error equal to the true velocity's rms; a useful one is well under half of it.
    r = windy
    est = r.flow_velocity[1:]
    true = r.velocity[1:, :2]
    error = np.sqrt(np.mean(np.sum((est - true) ** 2, axis=1)))
    assert error < 0.5 * np.sqrt(np.mean(np.sum(true**2, axis=1)))
    # The braking second: the estimate carries the 2 m/s -> 0.5 m/s in the right direction.
    early = r.t[1:] < 1.0
    assert np.corrcoef(est[early, 0], true[early, 0])[0, 1] > 0.9


def test_snapshot_position_is_the_displacement_in_metres(calm):
    # Independent geometry (docs/model.md § Frames and signs): content (+cols, +rows) = (-f dy_b/h,
    # +f dx_b/h), rotated by the heading into NED, at the fixed 1 m scale; derotated by the attitude
    # change since the snapshot (the scenario's default).
    r = calm
    k = r.snapshot_index()
    f = (400 / 2) / math.tan(math.radians(60) / 2)
    px = r.snapshot_displacement_px[k:]
    xb = px[:, 1] / f
    yb = -px[:, 0] / f
    yaw = r.euler[k:, 2]
    north = np.cos(yaw) * xb - np.sin(yaw) * yb
    east = np.sin(yaw) * xb + np.cos(yaw) * yb
    # yaw in telemetry is the truth at the frame; the estimate used the IMU yaw one step
    # earlier: equal to ~1e-4 rad here.
    np.testing.assert_allclose(r.snapshot_position[k:, 0], north, atol=2e-4)
    np.testing.assert_allclose(r.snapshot_position[k:, 1], east, atol=2e-4)


def test_save_load_and_figures(windy, tmp_path):
    path = windy.save(tmp_path / "telemetry.npz")
    back = sh.SimResult.load(path)
    np.testing.assert_array_equal(back.snapshot_position, windy.snapshot_position)
    assert back.config["scenario"] == "snapshot-2d" and back.config["derotate"] is True
    from snaphover import plotting

    figs = plotting.save_figures(windy, tmp_path)
    assert {"flow_and_snapshot", "position_and_velocity", "snapshot_vs_truth", "velocity_vs_truth"} <= set(figs)


def test_same_seed_bit_identical_and_overlap_matches_serial():
    a = scenarios.snapshot_2d(seed=5, duration=1.0).run()
    b = scenarios.snapshot_2d(seed=5, duration=1.0).run()
    c = scenarios.snapshot_2d(seed=5, duration=1.0, overlap_render=False).run()
    d = scenarios.snapshot_2d(seed=6, duration=1.0).run()
    for name in a:
        np.testing.assert_array_equal(a[name], b[name], err_msg=name)
        np.testing.assert_array_equal(a[name], c[name], err_msg=name)
    assert not np.array_equal(a.position, d.position)


def test_resnapshot_keeps_estimating_over_metres_of_drift():
    # Position feedback off and weak damping: the gusts carry the vehicle ~2 m after the
    # snapshot. One snapshot loses lock (NaN or garbage); re-taking it every 30 px keeps
    # a continuous estimate with a few percent of the distance as error.
    kw = dict(seed=0, position_feedback_after_snapshot=False, **{"controller.x.kd": 0.05, "controller.y.kd": 0.05})
    r = scenarios.snapshot_2d(resnapshot_px=30.0, **kw).run()
    assert r.ok, r.status
    k = r.snapshot_index()
    truth = r.snapshot_truth()[k:]
    distance = np.hypot(truth[:, 0], truth[:, 1])
    assert distance.max() > 1.0
    assert r.snapshot_count[-1] > 10 and r.snapshot_count[k] == 1 and (r.snapshot_count[:k] == 0).all()
    error = np.hypot(*(r.snapshot_position[k:] - truth).T)
    assert np.isfinite(error).all()
    assert error.max() < 0.1 * distance.max()


def test_realistic_imu_noise_keeps_the_hover():
    # Catches: an estimator or feedforward that cannot take a real IMU's noise (the gust
    # observer and the IMU-aided flow velocity read the accelerometer every step). With
    # MEMS-grade white noise (0.07 m/s^2, 0.005 rad/s, 2 mrad per 1 kHz sample) the run must
    # still meet the 2D acceptance bounds (docs/model.md § Acceptance bounds).
    r = scenarios.snapshot_2d(seed=0, **{"imu.accel_noise": 0.07, "imu.gyro_noise": 0.005,
                                         "imu.attitude_noise": 0.002}).run()
    assert r.ok, r.status
    s = r.summary()
    assert s["snapshot_position_rms_error"] <= 0.01
    assert s["max_distance_from_snapshot"] <= acceptance.HOLD
