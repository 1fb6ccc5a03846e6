"""The bootstrapped take-off (paper section 7): height integrated from frame-to-frame loom
from the known camera height on the ground, snapshot at the end of the climb, hover after."""
from __future__ import annotations

import numpy as np
import pytest
from loom_checks import check_loom_follows_the_true_loom

from snaphover import acceptance, scenarios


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
    # ... until the snapshot is first re-taken (beyond a 6 % scale change; then the height
    # estimate becomes the scale).
    first = r.snapshot_count == 1
    np.testing.assert_allclose(r.scale_height[first], r.integrated_height[k])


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
    # Catches: a hover that the integrated-height scale cannot hold (a scale off by the
    # take-off's error turns into a displacement error of the same fraction), and a rotor speed
    # that runs away. The 2D acceptance bounds on the snapshot point: 8 cm, 1 cm rms (+ the 10 %
    # scale error they allow the take-off: 1.1 cm; docs/model.md § Acceptance bounds).
    r = takeoff
    k = r.snapshot_index()
    s = r.summary()
    assert s["max_distance_from_snapshot"] <= acceptance.HOLD
    assert s["snapshot_position_rms_error"] <= 0.011
    after = r.height[k:]
    assert 0.5 < after.min() and after.max() < 1.5  # it stays at its ~1 m hover
    # The rotor speed works about its hover value, never near the 0 / 600 rad/s servo limits.
    assert np.abs(r.rotor_speed[k:] - 302.0).max() < 150.0


def test_loop_loom_follows_the_true_loom_through_the_climb(takeoff):
    # The take-off integrates the loop's loom (the frame-to-frame field at pyramid level 2);
    # the climb's loom is 0.02-0.04 a frame near the ground. Catches: a loom of the wrong scale
    # or sign, a frame lag, a noisy loom (see loom_checks).
    assert takeoff.config["flow_field_level"] == -1  # auto: level 2 for the 400 px camera
    check_loom_follows_the_true_loom(takeoff)
