"""Integer settings have ranges that make sense, checked before use (issue 17, item 3).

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
    loop = scenarios.get("snapshot-2d", overrides={"duration": 86400.0, "camera_enabled": False,
                                                   "horizontal_source": "truth", "record_dynamics": False}).build()
    assert loop.finished is False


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
