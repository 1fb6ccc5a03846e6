"""Thread rules of ClosedLoop.

run() and step_frame() run on one thread at a time: a second call, or a command, while one runs
raises RuntimeError ("busy"); telemetry() may be read from any thread during a run and is a
consistent copy of the rows so far. Before these rules, live telemetry corrupted the heap (5 of 5
tries) and two run() calls crashed or muddled the rows.
"""
from __future__ import annotations

import threading

import numpy as np
import pytest

from snaphover import scenarios


def scenario(duration=2.0):
    return scenarios.get("snapshot-2d", seed=1, overrides={"duration": duration})


def test_live_telemetry_during_a_run_is_a_consistent_copy():
    loop = scenario().build()
    worker = threading.Thread(target=loop.run)
    worker.start()
    reads = 0
    rows_seen = []
    while worker.is_alive():
        tel = loop.telemetry()
        camera_rows = {len(v) for k, v in tel.items() if not k.startswith("dyn_")}
        dynamics_rows = {len(v) for k, v in tel.items() if k.startswith("dyn_")}
        # every channel of a rate has the same rows: a consistent snapshot, never a torn one
        assert len(camera_rows) == 1 and len(dynamics_rows) == 1
        rows_seen.append(camera_rows.pop())
        reads += 1
    worker.join()
    assert reads > 1 and rows_seen == sorted(rows_seen)  # the rows so far, growing
    reference = scenario().build()
    reference.run()
    final, expected = loop.telemetry(), reference.telemetry()
    for key in expected:  # reading live changes nothing of the run
        np.testing.assert_array_equal(final[key], expected[key], err_msg=key)


def test_a_second_run_or_a_command_during_a_run_raises_busy():
    loop = scenario(duration=3.0).build()
    errors = []
    started = threading.Event()

    def first():
        started.set()
        loop.run()

    worker = threading.Thread(target=first)
    worker.start()
    started.wait()
    while not loop.running and worker.is_alive():
        pass
    if loop.running:
        for call in (loop.run, loop.step_frame, loop.take_snapshot,
                     lambda: loop.set_height_target(1.2), lambda: loop.set_controls(0, 0, 300, 0.07)):
            with pytest.raises(RuntimeError, match="busy"):
                call()
            errors.append(call)
    worker.join()
    assert len(errors) == 5, "the run ended before the checks (too fast a machine?)"
    assert loop.status == "ok" and loop.frame == 150  # the run itself was not disturbed
