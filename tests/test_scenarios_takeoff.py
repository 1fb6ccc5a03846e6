"""The bootstrapped take-off (paper section 7): height integrated from frame-to-frame loom
from the known camera height on the ground, snapshot at the end of the climb, hover after."""
from __future__ import annotations

import numpy as np
import pytest

from snaphover import scenarios


@pytest.fixture(scope="module")
def takeoff():
    return scenarios.bootstrapped_takeoff(seed=0).run()


def test_climb_and_snapshot_timeline(takeoff):
    r = takeoff
    assert r.ok, r.status
    assert r.height[0] == pytest.approx(0.15)
    # Reference: 0.15 -> 1 m at 0.3 m/s reaches 1 m at ~2.83 s; the snapshot 0.5 s later.
    assert r.snapshot_time == pytest.approx(0.85 / 0.3 + 0.5, abs=0.05)
    k = r.snapshot_index()
    assert np.isfinite(r.integrated_height[:k + 1]).all()
    # The integrated height is frozen at the snapshot: it is the scale from then on.
    assert (r.integrated_height[k:] == r.integrated_height[k]).all()
    np.testing.assert_allclose(r.scale_height[k:], r.integrated_height[k])


def test_integrated_height_at_the_snapshot_within_10_percent(takeoff):
    s = takeoff.summary()
    assert abs(s["height_estimate_error_at_snapshot_relative"]) < 0.10
    k = takeoff.snapshot_index()
    assert abs(takeoff.integrated_height[k] / takeoff.height[k] - 1.0) < 0.10


def test_height_estimate_follows_the_climb(takeoff):
    r = takeoff
    k = r.snapshot_index()
    climb = slice(0, k)
    assert np.corrcoef(r.height_estimate[climb], r.height[climb])[0, 1] > 0.98
    assert np.max(np.abs(r.height_estimate[climb] - r.height[climb]) / r.height[climb]) < 0.2


def test_stable_hover_after_the_snapshot(takeoff):
    r = takeoff
    k = r.snapshot_index()
    s = r.summary()
    # seed 0: 5.5 cm peak from the snapshot point, 0.7 cm rms estimate error (README)
    assert s["max_distance_from_snapshot"] < 0.08
    assert s["snapshot_position_rms_error"] < 0.012
    after = r.height[k:]
    assert 0.8 < after.min() and after.max() < 1.4
    # The rotor speed works about its hover value without running away: the gust feedforward
    # moves it by dOmega = -(dT / T) Omega / 2, tens of rad/s against W20 = 5 m/s gusts, never
    # near the 0 / 600 rad/s servo limits.
    assert np.abs(r.rotor_speed[k:] - 302.0).max() < 60.0
    assert abs(np.mean(r.rotor_speed[k:]) - 302.0) < 10.0
