"""A run's memory: its recorded telemetry is known before the first frame and kept once.

``ClosedLoopConfig.telemetry_estimate()`` gives the bytes the whole run records (from the
duration, the rates, record_dynamics / record_dynamics_every, record_frames and the image size,
record_states); a loop whose estimate exceeds ``max_telemetry_bytes`` (default: half the
available memory) is refused when it is built, before the first frame, by a
``TelemetryTooLarge`` (a ValueError) that names the size, the limit and the settings that shrink
it. The rows of the run are reserved up front and ``telemetry()`` hands them to NumPy without a
copy (read-only arrays that outlive the loop), so a run's peak memory is about its telemetry.
Before this, a 600 s 2D run recorded 171 MB of telemetry and peaked at 3x that during run()
(the loop's table, the copy telemetry() took of it, the arrays made from the copy), kept 2x
after, and a run longer than 10 minutes grew its tables by reallocation.
"""
from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import snaphover as sh
from snaphover import _core, scenarios


def scenario(duration=1.0, **overrides):
    return scenarios.get("snapshot-2d", seed=3, overrides={"duration": duration, **overrides})


def telemetry_bytes(loop):
    """The bytes a loop recorded, counted from its arrays (and state history)."""
    tel = loop.telemetry()
    by_table = {"camera": 0, "dynamics": 0, "images": 0}
    for name, array in tel.items():
        by_table["dynamics" if name.startswith("dyn_") else "images" if name.startswith("image_") else "camera"] += (
            array.nbytes)
    by_table["states"] = loop.state_history.nbytes if loop.config.record_states else 0
    return by_table


@pytest.mark.parametrize("overrides", [
    {},
    {"record_dynamics": False},
    {"record_dynamics_every": 3},
    {"record_dynamics_every": 7, "record_frames": 4},   # 7 does not divide the run's 1000 steps
    {"record_frames": 3, "resolution": 200},
    {"record_states": True},
])
def test_the_estimate_is_what_the_run_records(overrides):
    # Catches: an estimate that forgets a table or a channel (a field added to a record of
    # sim/records.hpp is counted by its schema, not by a list kept here), rounds the strided or
    # kept-image rows the wrong way, or counts images of an image size other than the camera's.
    s = scenario(duration=1.0, **overrides)
    loop = s.build()
    loop.run()
    assert loop.status == "ok"
    estimate = loop.config.telemetry_estimate()
    recorded = telemetry_bytes(loop)
    for table in ("camera", "dynamics", "images", "states"):
        assert estimate[table] == recorded[table], table
    assert estimate["total"] == sum(recorded.values())
    assert estimate["camera_rows"] == 50
    dynamics_steps = 50 * loop.config.steps_per_frame
    every = overrides.get("record_dynamics_every", 1)
    assert estimate["dynamics_rows"] == (0 if overrides.get("record_dynamics") is False else -(-dynamics_steps // every))


def test_a_run_over_its_limit_is_refused_before_the_first_frame_naming_the_size_and_the_settings():
    # Catches: no check (the run starts and grows without bound), a check after the run has
    # started (the loop exists), a message without the numbers or the way out, a limit set but
    # not honoured, or a suggested setting that does not shrink the estimate.
    s = scenario(duration=10.0)
    estimate = s.config.telemetry_estimate()
    assert estimate["total"] > 2_000_000  # 10 s: ~2.8 MB, most of it at the dynamics rate
    limit = 1_000_000
    s.set("max_telemetry_bytes", limit)
    with pytest.raises(sh.TelemetryTooLarge) as refused:
        s.build()
    error = refused.value
    assert isinstance(error, ValueError)
    assert error.estimate == estimate["total"] and error.limit == limit
    message = str(error)
    mb = f"{estimate['total'] / 1e6:.3g} MB"
    assert mb in message and str(estimate["total"]) in message and "1 MB" in message
    for setting in ("record_dynamics = False", "record_dynamics_every", "duration", "max_telemetry_bytes"):
        assert setting in message, setting
    with pytest.raises(sh.TelemetryTooLarge):
        s.run()  # the scenario's run is refused alike (and nothing ran)
    # What the message suggests fits: the camera-rate telemetry alone, or the stride it names
    # (and not one less), or the duration it names.
    assert scenario(duration=10.0, max_telemetry_bytes=limit, record_dynamics=False).build().frame == 0
    k = int(re.search(r"k = (\d+) fits", message).group(1))
    assert k > 1 and scenario(duration=10.0, max_telemetry_bytes=limit, record_dynamics_every=k).build().frame == 0
    with pytest.raises(sh.TelemetryTooLarge):
        scenario(duration=10.0, max_telemetry_bytes=limit, record_dynamics_every=k - 1).build()
    seconds = float(re.search(r"about ([0-9.e+-]+) s fits", message).group(1))
    assert 1.0 < seconds < 10.0 and scenario(duration=seconds, max_telemetry_bytes=limit).build().frame == 0
    # (and the duration said is not rounded down to whole seconds: 1 % more does not fit)
    with pytest.raises(sh.TelemetryTooLarge):
        scenario(duration=seconds * 1.01, max_telemetry_bytes=limit).build()
    # Kept images and states are named when they are what is recorded.
    with pytest.raises(sh.TelemetryTooLarge, match=r"record_frames = a larger n or 0 \(now 1.*record_states"):
        scenario(duration=10.0, max_telemetry_bytes=limit, record_frames=1, record_states=True).build()


def test_the_default_limit_is_half_the_available_memory_and_zero_is_none():
    # Catches: a default that refuses nothing (a day of 10 kHz telemetry, ~230 GB, starts), a
    # limit of 0 read as "nothing fits", or a bad limit or stride accepted.
    config = scenario().config
    assert config.max_telemetry_bytes == -1
    available = _core.available_memory()
    if available > 0:
        assert abs(config.telemetry_limit() - available // 2) < max(available // 20, 1 << 20)
    day = scenario(duration=86400.0, dt=1e-4)
    if day.config.telemetry_estimate()["total"] < day.config.telemetry_limit():
        pytest.skip("this machine has room for a day of 10 kHz telemetry")
    with pytest.raises(sh.TelemetryTooLarge, match="half the .* of memory available"):
        day.build()
    config.max_telemetry_bytes = 0
    assert config.telemetry_limit() == 0
    config.max_telemetry_bytes = 12345
    assert config.telemetry_limit() == 12345
    for key, value, match in (("max_telemetry_bytes", -2, "max_telemetry_bytes"),
                              ("record_dynamics_every", 0, "record_dynamics_every"),
                              ("record_dynamics_every", 2**31, "record_dynamics_every must be an integer of at most 31 bits"),
                              ("max_telemetry_bytes", 2**63, "max_telemetry_bytes must be an integer of at most 63 bits")):
        with pytest.raises(ValueError, match=match):
            scenario(**{key: value}).build()
    # The limit is a 64-bit number of bytes: more than 2 GiB is a limit the settings take.
    assert scenario(max_telemetry_bytes=3_000_000_000).config.telemetry_limit() == 3_000_000_000
    # An estimate of a config that is no valid run is refused, not a count that wrapped around.
    for field, value in (("duration", 1e12), ("dt", 1e-15)):
        config = scenario().config
        setattr(config, field, value)   # (a field set directly is checked when the config is used)
        with pytest.raises(ValueError, match=field):
            config.telemetry_estimate()


def test_a_recording_stride_keeps_every_kth_dynamics_row_and_changes_nothing_else():
    # Catches: rows picked by the step within the frame instead of the run's step (steps 0, k,
    # 2k, ... across frames: checked failing with the frame's step), a stride that changes the
    # run (a noise draw or a force evaluation skipped on the steps not recorded), or a stride of
    # 1 that differs from no stride.
    every_step = scenario(duration=0.5).build()
    every_step.run()
    one = scenario(duration=0.5, record_dynamics_every=1).build()
    one.run()
    seventh = scenario(duration=0.5, record_dynamics_every=7).build()
    seventh.run()
    a, b, c = every_step.telemetry(), one.telemetry(), seventh.telemetry()
    assert a.keys() == b.keys() == c.keys()
    for key in a:
        np.testing.assert_array_equal(a[key], b[key], err_msg=key)
        np.testing.assert_array_equal(a[key][::7] if key.startswith("dyn_") else a[key], c[key], err_msg=key)
    assert len(c["dyn_t"]) == -(-len(a["dyn_t"]) // 7)


def test_telemetry_is_read_only_rows_without_a_copy_that_outlive_the_loop():
    # Catches: a telemetry() that copies the rows (two calls share no memory), arrays a caller
    # can write into the loop's rows through, rows a later frame moves or changes (a view taken
    # mid-run must stay what it was; checked failing with half the camera rows reserved), or
    # arrays that dangle once the loop is gone.
    loop = scenario(duration=1.0).build()
    loop.run(20)
    early = loop.telemetry()
    early_copy = {k: v.copy() for k, v in early.items()}
    loop.run()
    final = loop.telemetry()
    for key, array in early.items():
        assert not array.flags.writeable
        assert np.shares_memory(array, final[key]), key
        np.testing.assert_array_equal(array, early_copy[key], err_msg=key)
        np.testing.assert_array_equal(array, final[key][: len(array)], err_msg=key)
    assert len(early["t"]) == 20 and len(final["t"]) == 50
    with pytest.raises(ValueError, match="read-only"):
        final["position"][0, 0] = 1.0
    result = scenarios.get("snapshot-2d", seed=3, overrides={"duration": 1.0}).run()
    del loop
    import gc

    gc.collect()
    for key, array in final.items():  # the loop is gone: the arrays still hold its rows
        np.testing.assert_array_equal(array, result[key], err_msg=key)


_PEAK = textwrap.dedent("""
    import gc, json, sys
    from snaphover import scenarios

    def rss(key):
        with open("/proc/self/status") as f:
            for line in f:
                if line.startswith(key + ":"):
                    return int(line.split()[1]) * 1024

    s = scenarios.get("snapshot-2d", seed=0, overrides=json.loads(sys.argv[1]))
    loop = s.build()
    loop.run(10)  # the renderer, the vision buffers and the worker thread exist from here on
    gc.collect()
    base = rss("VmRSS")
    with open("/proc/self/clear_refs", "w") as f:
        f.write("5")  # the peak (VmHWM) from now on
    loop.run()
    from snaphover.settings import result_from_loop  # what Scenario.run() returns
    result = result_from_loop(loop, s.name, s.seed, s.settings())
    print(json.dumps({"base": base, "peak": rss("VmHWM"), "status": result.status,
                      "telemetry": sum(a.nbytes for a in result.values())}))
""")


@pytest.mark.skipif(not os.path.exists("/proc/self/clear_refs"), reason="needs Linux's /proc to read the peak RSS")
def test_a_long_run_peaks_at_about_its_telemetry():
    # Catches: telemetry held twice or three times on its way to the result (the copy
    # telemetry() took, arrays copied from it, a SimResult copying again: measured 3-4x before)
    # or tables grown by reallocation (old and new buffers at once). In a fresh process, so that
    # the peak is this run's: 15 s at a 10 kHz dynamics rate records ~40 MB in ~5 s.
    overrides = {"duration": 15.0, "dt": 1e-4, "render.backend": "cpu"}
    out = subprocess.run([sys.executable, "-c", _PEAK, json.dumps(overrides)], capture_output=True, text=True,
                         timeout=300, env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)})
    assert out.returncode == 0, out.stderr
    m = json.loads(out.stdout.strip().splitlines()[-1])
    assert m["status"] == "ok" and m["telemetry"] > 35e6
    assert m["peak"] - m["base"] <= 1.2 * m["telemetry"], (
        f"peak {m['peak'] / 1e6:.1f} MB over a baseline of {m['base'] / 1e6:.1f} MB for {m['telemetry'] / 1e6:.1f} MB "
        f"of telemetry: {(m['peak'] - m['base']) / m['telemetry']:.2f}x")
