"""The overlapped render (frames rendered ahead on a worker thread) against the serial order.

The servo delay (40 ms = two frames) decides the pose two frames ahead, so the loop renders
frames ahead from copies of the helicopter. That must change nothing: the telemetry is the
same bit for bit, and every frame but the first comes from the worker (no serial fallback).
With a shorter delay the look-ahead shrinks (one frame at 20 ms, none below a frame)."""
from __future__ import annotations

import numpy as np
import pytest

from snaphover import scenarios


def run(**overrides):
    loop = scenarios.snapshot_2d(seed=2, duration=0.6, **overrides).build()
    loop.run()
    return loop


@pytest.mark.parametrize("delay", [0.04, 0.02, 0.01])
def test_overlap_is_bit_identical_to_serial(delay):
    kw = {"helicopter.servo_delay": delay, "snapshot_time": 0.2}
    overlapped, serial = run(**kw), run(overlap_render=False, **kw)
    assert overlapped.status == serial.status == "ok"
    a, b = overlapped.telemetry(), serial.telemetry()
    assert a.keys() == b.keys()
    for name in a:
        np.testing.assert_array_equal(a[name], b[name], err_msg=name)
    frames = overlapped.timing["frames"]
    assert frames == 30 and serial.timing["serial_renders"] == frames
    # 20 ms and more: only the first frame is rendered on the loop's thread; below a frame
    # (20 ms) nothing can be rendered ahead.
    expected = 1 if delay >= 0.02 else frames
    assert overlapped.timing["serial_renders"] == expected


@pytest.mark.parametrize("stop", [
    {"initial_height": 0.3, "initial_velocity_ned": [0.0, 0.0, 3.0]},  # ground contact at 0.1 s
    {"max_distance": 0.5},                                              # fly-away at 0.26 s
])
def test_overlap_across_run_calls_and_divergence(stop):
    # Frames queued ahead survive between run() calls; a run that ends early stops the same
    # way in both modes (frames predicted below the ground are not rendered ahead).
    a = scenarios.snapshot_2d(seed=4, duration=0.6, **stop).build()
    while not a.finished:
        a.run(2)
    b = scenarios.snapshot_2d(seed=4, duration=0.6, overlap_render=False, **stop).build()
    b.run()
    assert a.diverged and a.status == b.status
    ta, tb = a.telemetry(), b.telemetry()
    for name in ta:
        np.testing.assert_array_equal(ta[name], tb[name], err_msg=name)
