"""The vision height estimators (paper eq 11-15, bootstrap integrator; docs/model.md § Loom and
the height filter) on synthetic signals
with a known height trajectory: the filter must converge to the truth, smooth loom noise and
keep the sign conventions (everything up: height, climb rate, loom > 0 climbing)."""
from __future__ import annotations

import numpy as np
import pytest

import snaphover._core as core

G = 9.81
DT = 1e-3          # IMU step
FRAME = 20         # IMU steps per camera frame (50 Hz)


def trajectory(duration=10.0, mean=1.0, amplitude=0.2, frequency=0.3):
    """Height h(t), climb rate and vertical acceleration (all up) of a sinusoidal bob."""
    t = np.arange(int(round(duration / DT)) + 1) * DT
    omega = 2 * np.pi * frequency
    h = mean + amplitude * np.sin(omega * t)
    hdot = amplitude * omega * np.cos(omega * t)
    hddot = -amplitude * omega**2 * np.sin(omega * t)
    return t, h, hdot, hddot


def run_filter(params, h, hdot, hddot, loom_noise=0.0, range_noise=0.0, accel_bias=0.0, seed=1):
    """Drive the filter as the closed loop does: predict every IMU step, correct every frame."""
    rng = np.random.default_rng(seed)
    f = core.SnapshotHeightFilter(params)
    f.reset(h[0], hdot[0])
    z_est = np.empty_like(h)
    w_est = np.empty_like(h)
    z0 = h[0]
    for k in range(len(h)):
        if k > 0:
            # Specific force (NED down) of an accelerometer: a_down - g = -hddot - g.
            f.predict(-hddot[k - 1] - G + accel_bias, DT)
        if k > 0 and k % FRAME == 0:
            loom = hdot[k] / h[k] + loom_noise * rng.standard_normal()
            f.correct_climb_rate(loom)
            s = z0 / h[k] - 1.0   # image scale change against the snapshot (exact)
            f.correct_height(core.SnapshotHeightFilter.range_from_scale_change(z0, s) + range_noise * rng.standard_normal())
        z_est[k] = f.height
        w_est[k] = f.climb_rate
    return z_est, w_est


def rms(x):
    return float(np.sqrt(np.mean(np.square(x))))


def test_prediction_signs_match_an_accelerometer():
    f = core.SnapshotHeightFilter()
    f.reset(1.0)
    for _ in range(100):               # 0.1 s at 1 m/s^2 upward acceleration
        f.predict(-G - 1.0, DT)
    assert f.climb_rate == pytest.approx(0.1, rel=1e-9)
    assert f.height == pytest.approx(1.0 + 0.5 * 1.0 * 0.1**2, abs=1e-4)   # 1 + a t^2 / 2
    f.reset(1.0)
    for _ in range(100):               # at rest the accelerometer reads -g: nothing moves
        f.predict(-G, DT)
    assert f.climb_rate == 0.0 and f.height == 1.0


def test_loom_correction_sign_and_weight():
    f = core.SnapshotHeightFilter(core.HeightFilterParams(alpha=0.1, beta=0.1))
    f.reset(2.0)
    f.correct_climb_rate(0.5)          # climbing at 0.5 /s of 2 m = 1 m/s
    assert f.climb_rate == pytest.approx(0.1 * 0.5 * 2.0)
    f.correct_height(3.0)
    assert f.height == pytest.approx(0.9 * 2.0 + 0.1 * 3.0)


def test_range_from_scale_change():
    r = core.SnapshotHeightFilter.range_from_scale_change
    assert r(1.0, 0.0) == 1.0
    assert r(1.0, 1.0) == pytest.approx(0.5)       # image twice as large: half the height
    assert r(2.0, -0.5) == pytest.approx(4.0)      # image half as large: twice the height
    with pytest.raises(ValueError, match="scale change"):
        r(1.0, -1.0)


def test_filter_tracks_a_known_trajectory_exact_measurements():
    t, h, hdot, hddot = trajectory()
    params = core.HeightFilterParams(alpha=0.1, beta=0.1, loom_scale_by_estimate=True)
    z, w = run_filter(params, h, hdot, hddot)
    assert rms(z - h) < 1e-3
    assert rms(w - hdot) < 5e-3


def test_paper_form_scales_loom_by_z0():
    # With the paper's L Z0 the loom measurement is biased by h / Z0 away from Z0; the
    # accelerometer prediction keeps the estimate close anyway (a few mm on a 20 cm bob).
    t, h, hdot, hddot = trajectory()
    z, w = run_filter(core.HeightFilterParams(), h, hdot, hddot)
    assert rms(z - h) < 0.01
    assert rms(w - hdot) < 0.05


def test_filter_smooths_loom_noise_and_bounds_accelerometer_bias():
    t, h, hdot, hddot = trajectory()
    loom_noise = 0.5                   # 1/s per frame: 0.5 m/s raw climb-rate noise at 1 m
    params = core.HeightFilterParams(loom_scale_by_estimate=True)
    _, w = run_filter(params, h, hdot, hddot, loom_noise=loom_noise)
    # Eq 14 is a first-order filter of the measurement noise: std ratio sqrt(alpha / (2 - alpha)).
    ratio = rms(w - hdot) / (loom_noise * 1.0)
    assert ratio == pytest.approx(np.sqrt(0.1 / 1.9), rel=0.2)
    # An accelerometer bias b gives a bounded climb-rate error b dT_frame (1 - alpha) / alpha
    # and a bounded height error; without the corrections it integrates without bound.
    z, w = run_filter(params, h, hdot, hddot, range_noise=0.02, accel_bias=0.2)
    assert rms(z - h) < 0.02
    assert np.mean(w - hdot) == pytest.approx(-0.2 * 0.02 * 0.9 / 0.1, rel=0.3)
    z_open, _ = run_filter(core.HeightFilterParams(alpha=0.0, beta=0.0), h, hdot, hddot, accel_bias=0.2)
    assert abs(z_open[-1] - h[-1]) > 5.0


def test_params_are_validated():
    with pytest.raises(ValueError, match="alpha"):
        core.HeightFilterParams(alpha=1.5)
    p = core.HeightFilterParams()
    p.beta = float("nan")
    with pytest.raises(ValueError, match="beta"):
        core.SnapshotHeightFilter(p)
    with pytest.raises(ValueError, match="z0"):
        core.SnapshotHeightFilter().reset(0.0)


def test_loom_integrator_recovers_height_from_exact_frame_looms():
    t, h, hdot, hddot = trajectory(duration=4.0, mean=0.5, amplitude=0.4, frequency=0.1)
    frames = h[::FRAME]
    integ = core.LoomHeightIntegrator(frames[0])
    estimate = [frames[0]]
    for prev, cur in zip(frames[:-1], frames[1:]):
        loom = 1.0 - prev / cur          # what -(u_R - u_L)/(2d) measures for a pure climb
        assert np.sign(loom) == np.sign(cur - prev) or cur == prev
        estimate.append(integ.update(loom))
    np.testing.assert_allclose(estimate, frames, rtol=1e-12)
    assert integ.frames == len(frames) - 1


def test_loom_integrator_rejects_bad_input():
    integ = core.LoomHeightIntegrator(0.1)
    with pytest.raises(ValueError, match="loom_per_frame"):
        integ.update(float("nan"))
    with pytest.raises(ValueError, match="loom_per_frame"):
        integ.update(1.0)
    with pytest.raises(ValueError, match="initial_height"):
        core.LoomHeightIntegrator(-1.0)


# --- IMU-aided flow velocity (control/estimators.hpp) ---------------------------------------

def _flow_filter_run(gain, v0, a, error0=(0.0, 0.0), frames=30, steps=20, dt=1e-3):
    """Constant acceleration a from velocity v0; the flow of each frame is the true mean velocity
    over the frame interval. Returns the estimate error after each frame."""
    f = core.FlowVelocityFilter(core.VelocityFilterParams(gain))
    v0, a = np.asarray(v0, float), np.asarray(a, float)
    t = 0.0
    f.correct(v0 + np.asarray(error0))  # the first call initialises (here with an error)
    errors = []
    for _ in range(frames):
        t_start = t
        for _ in range(steps):
            f.predict(a, dt)
            t += dt
        flow = v0 + a * 0.5 * (t_start + t)  # mean of a linear velocity over the interval
        f.correct(flow)
        errors.append(f.velocity - (v0 + a * t))
    return np.array(errors)


def test_flow_velocity_filter_is_exact_for_constant_acceleration():
    e = _flow_filter_run(0.2, (0.3, -0.1), (0.5, 0.25))
    assert np.abs(e).max() < 1e-12


def test_flow_velocity_filter_error_decays_by_one_minus_gain_per_frame():
    e = _flow_filter_run(0.25, (0.0, 0.0), (0.2, 0.0), error0=(0.1, -0.05))
    # Prediction carries the error unchanged; each correction removes gain of it.
    np.testing.assert_allclose(e[:, 0], 0.1 * 0.75 ** np.arange(1, 31), rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(e[:, 1], -0.05 * 0.75 ** np.arange(1, 31), rtol=1e-9, atol=1e-15)


def test_flow_velocity_filter_settings_are_checked():
    with pytest.raises(ValueError, match="velocity_filter.gain"):
        core.VelocityFilterParams(1.5)
    with pytest.raises(ValueError, match="velocity_filter.gain"):
        core.VelocityFilterParams(float("nan"))
    f = core.FlowVelocityFilter(core.VelocityFilterParams(0.1))
    with pytest.raises(ValueError, match="acceleration_ne must be finite"):
        f.predict(np.array([np.nan, 0.0]), 1e-3)
    c = core.ClosedLoopConfig()
    c.camera_enabled = False
    c.horizontal_source = core.HorizontalSource.truth
    c.velocity_filter.gain = -0.1
    with pytest.raises(ValueError, match="velocity_filter.gain"):
        core.ClosedLoop(c)
