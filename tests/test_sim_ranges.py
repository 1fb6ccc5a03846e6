"""Integer settings have ranges that make sense, checked before use.

Before: ``duration=85899346.92`` ran 50 frames and said "ok" (the frame count wrapped), 4.3e7 gave
a negative count, ``search_radius=2**31-1`` hung, ``refine_shift=2**30`` returned a result marked
valid. Now each is refused with a ValueError that names the setting.
"""
from __future__ import annotations

import pytest

import snaphover as sh
from snaphover import scenarios


@pytest.mark.parametrize("duration", [85899346.92, 4.3e7, 86400.01, float("inf")])
def test_a_duration_beyond_a_day_is_refused_before_any_count_can_wrap(duration):
    with pytest.raises(ValueError, match="duration"):
        scenarios.get("snapshot-2d", overrides={"duration": duration}).build()


def test_a_day_is_accepted():
    # The duration's range accepts a day; its dynamics-rate telemetry (23 GB) would not fit the
    # memory limit (tests/test_sim_memory.py), so this run records the camera rate only.
    loop = scenarios.get("snapshot-2d", overrides={"duration": 86400.0, "camera_enabled": False,
                                                   "horizontal_source": "truth", "record_dynamics": False,
                                                   "max_telemetry_bytes": 0}).build()
    assert loop.finished is False and loop.run(5) == 5


@pytest.mark.parametrize("settings, words", [
    (dict(search_radius=2**31 - 1), "search_radius"),
    (dict(search_radius=257), "search_radius"),
    (dict(refine_shift=2**30), "refine_shift"),
    (dict(max_iterations=10**6), "max_iterations"),
    (dict(row_stride=2**20), "row_stride"),
])
def test_accurate_i2a_integer_settings_are_bounded(settings, words):
    with pytest.raises(ValueError, match=words):
        sh.I2A.accurate(**settings)


@pytest.mark.parametrize("settings, words", [
    (dict(shift=2**30), "shift"), (dict(patch=2**30), "patch"), (dict(prefilter=2**30), "prefilter"),
    (dict(grid=2**30), "grid"),
])
def test_paper_i2a_integer_settings_are_bounded(settings, words):
    with pytest.raises(ValueError, match=words):
        sh.I2A.paper(**settings)


@pytest.mark.parametrize("texture", ["flat", "tiny"])
def test_a_run_whose_vision_never_works_stops_readably(texture):
    # Over a textureless ground the flow and snapshot are NaN in every frame: a vision-fed loop
    # with no valid measurement for max_vision_gap (0.5 s) stops, saying so. Catches a loop
    # that drifts away blind while its status says "ok".
    import numpy as np

    image = np.full((512, 512), 100, np.uint8) if texture == "flat" else np.full((1, 1), 100, np.uint8)
    r = scenarios.get("snapshot-2d", overrides={"duration": 3.0, "texture": image}).run()
    assert r.status.startswith("vision lost at t = ") and not r.ok
    assert r.t[-1] <= 0.5 + 0.02 + 1e-9
    # vision_lost_action = "continue": the scenario chooses to go on; the loss shows in the status,
    # result.ok and the telemetry (tests/test_sim_vision_loss.py checks the numbers).
    r = scenarios.get("snapshot-2d", overrides={"duration": 1.0, "texture": image,
                                                "vision_lost_action": "continue"}).run()
    assert r.status.startswith("ok; vision lost at t = ") and not r.ok and (r["flow_valid"] == 0).all()


def test_a_short_camera_dropout_does_not_stop_the_run():
    # 0.3 s of dropped frames are within the default 0.5 s: the run goes on.
    s = scenarios.snapshot_2d(seed=0, duration=5.0)
    s.config.events = [sh.Event(4.0, sh.EventKind.camera_dropout, 0.3)]
    assert s.run().ok
