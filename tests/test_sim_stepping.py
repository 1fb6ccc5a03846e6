"""Frame-by-frame stepping: ``ClosedLoop.step_frame()``.

Stepping is the same loop as ``run()``: the telemetry must be identical bit for bit, and what a
frame returns must be what the loop recorded for it (the image the vision saw, the IMU samples
of the frame's steps, the measurement, the estimate and the truth).
"""
from __future__ import annotations

import numpy as np
import pytest

from snaphover import scenarios


def telemetry_equal(a, b):
    assert a.keys() == b.keys()
    for key in a:
        np.testing.assert_array_equal(a[key], b[key], err_msg=key)


@pytest.mark.parametrize("name, seed", [("snapshot-2d", 0), ("snapshot-3d", 1)])
def test_stepping_gives_the_telemetry_of_run_bit_for_bit(name, seed):
    # Catches: a stepping path that runs the frame differently from run() (another order of the
    # stages, a missed wind draw or render-ahead job, an IMU sample drawn twice: checked failing
    # with an extra IMU draw while observing).
    scenario = scenarios.get(name, seed=seed, overrides={"duration": 1.0, "imu.gyro_noise": 0.005,
                                                         "imu.accel_noise": 0.05})
    reference = scenario.build()
    reference.run()
    stepped = scenario.build()
    observations = []
    while not stepped.finished:
        observations.append(stepped.step_frame())
    assert len(observations) == 50
    assert stepped.status == reference.status == "ok"
    assert observations[-1].status == "ok" and observations[0].status == "running"
    telemetry_equal(stepped.telemetry(), reference.telemetry())


def test_a_frame_observation_is_what_the_loop_recorded_for_that_frame():
    scenario = scenarios.get("snapshot-2d", seed=2, overrides={"duration": 0.5, "imu.gyro_noise": 0.01,
                                                               "imu.accel_bias": [0.0, 0.0, 0.2]})
    loop = scenario.build()
    obs = [loop.step_frame() for _ in range(10)]
    tel = loop.telemetry()
    n = round(1.0 / (loop.config.dt * loop.config.frame_rate))
    for k, o in enumerate(obs):
        assert o.frame == k and o.t == pytest.approx(k / 50.0)
        assert o.image.shape == (loop.config.camera_height, loop.config.camera_width) and o.image.dtype == np.uint8
        np.testing.assert_array_equal(o.truth["position"], tel["position"][k])
        np.testing.assert_array_equal(o.truth["euler"], tel["euler"][k])
        np.testing.assert_array_equal(o.vision.flow_px, tel["flow_px"][k])
        np.testing.assert_array_equal(o.vision.snapshot_px, tel["snapshot_displacement_px"][k])
        np.testing.assert_array_equal(o.estimate["velocity"], tel["velocity_estimate"][k])
        for key in ("accel", "gyro", "attitude"):
            assert o.imu[key].shape == (n, 3) and np.isfinite(o.imu[key]).all()
    # The IMU: the accelerometer carries its configured bias on z, the gyro its noise: the
    # attitude (no attitude noise) is the true attitude of the frame's first step.
    np.testing.assert_array_equal(obs[3].imu["attitude"][0], tel["dyn_euler"][3 * n])
    accel_error = np.concatenate([o.imu["accel"] for o in obs]) - tel["dyn_specific_force"][: 10 * n]
    np.testing.assert_allclose(accel_error, np.tile([0.0, 0.0, 0.2], (10 * n, 1)), atol=1e-12)
    gyro_error = np.concatenate([o.imu["gyro"] for o in obs]) - tel["dyn_rates"][: 10 * n]
    assert 0.007 < gyro_error.std() < 0.013
    # The image is the frame the vision saw: at frame 0 it equals what the loop shows as its image
    # right after that frame.
    loop2 = scenario.build()
    first = loop2.step_frame()
    np.testing.assert_array_equal(first.image, loop2.image)


def test_stepping_a_finished_or_diverged_loop_raises_with_its_status():
    loop = scenarios.get("snapshot-2d", seed=0, overrides={"duration": 0.06}).build()
    for _ in range(3):
        loop.step_frame()
    with pytest.raises(RuntimeError, match="ok"):
        loop.step_frame()
    # a loop that diverges: a ground limit 1 cm below the start height, which the gusts cross
    diverging = scenarios.get("snapshot-2d", seed=0, overrides={"duration": 10.0, "camera_enabled": False,
                                                               "horizontal_source": "truth", "min_height": 0.99})
    loop = diverging.build()
    while not loop.finished:
        last = loop.step_frame()
    assert loop.diverged and "ground" in last.status
    with pytest.raises(RuntimeError, match="ground"):
        loop.step_frame()


def test_scenario_result_of_a_stepped_loop_is_the_result_of_run():
    # Catches: a SimResult of a stepped loop that loses the status, the seed, the settings or
    # the snapshot time (summary() of it would then differ from run()'s).
    scenario = scenarios.get("snapshot-2d", seed=2, overrides={"duration": 3.2})
    loop = scenario.build()
    while not loop.finished:
        loop.step_frame()
    stepped, ran = scenario.result(loop), scenario.run()
    assert stepped.summary().keys() == ran.summary().keys()
    for key, value in ran.summary().items():
        np.testing.assert_equal(stepped.summary()[key], value, err_msg=key)
    with pytest.raises(TypeError, match="ClosedLoop"):
        scenario.result(ran)
