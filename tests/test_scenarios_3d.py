"""The 3D snapshot hover (paper section 6) reproduced from telemetry with a fixed seed: height
from the snapshot scale change and climb rate from loom + accelerometer (eq 11-15)."""
from __future__ import annotations

import numpy as np
import pytest
from loom_checks import check_loom_follows_the_true_loom

import snaphover as sh
from snaphover import acceptance, scenarios


@pytest.fixture(scope="module")
def windy():
    return scenarios.snapshot_3d(seed=0).run()


@pytest.fixture(scope="module")
def calm():
    return scenarios.snapshot_3d(seed=0, wind_enabled=False, duration=4.0).run()


def test_timeline_and_fields(windy):
    r = windy
    assert r.ok, r.status
    assert r.snapshot_time == pytest.approx(0.04)
    assert np.isfinite(r.height_estimate).all() and np.isfinite(r.vertical_velocity_estimate).all()
    assert np.isfinite(r.scale_change[r.snapshot_index() + 1:]).all()
    assert r.config["height_filter"]["alpha"] == 0.1 and r.config["height_filter"]["beta"] == 0.1  # the paper's
    assert r.config["height_source"] == "snapshot"


def test_height_estimate_follows_the_true_height(windy):
    # Catches: an estimate that does not see the height move. One that merely sat at 1 m would
    # have an rms error equal to the height's own spread; the 2 cm rms of the acceptance bounds
    # (docs/model.md § Acceptance bounds) is in tests/test_scenarios_acceptance.py.
    s = windy.summary()
    assert s["height_estimate_rms_error"] <= 0.02
    assert np.corrcoef(windy.height_estimate, windy.height)[0, 1] > 0.85
    assert s["height_estimate_rms_error"] < 0.5 * np.std(windy.height)


def test_horizontal_position_held(windy):
    # Catches: an outer loop that does not hold the snapshot point in 3D (paper: "held within a
    # few cm"; the 2D acceptance bound: 8 cm from the point). The 3D estimate's error itself is
    # reported, not bounded: its scale is the vision height, whose error it inherits.
    s = windy.summary()
    assert s["max_distance_from_snapshot"] <= acceptance.HOLD


def test_calm_air_estimates_are_millimetre_accurate(calm):
    # Catches: a bias in the eq 11-15 filter or in the scale change (e.g. a wrong Z0 or a
    # first-order h = h_snap (1 - s) where 1 / (1 + s) is exact). In calm air the only errors
    # left are the vision's: accurate I2A's ~0.02 px over the ~100 px half-baseline of the scale
    # fit is 2e-4 in s, i.e. 0.2 mm at 1 m; the vibration's 0.08 px jitter moves the flow. So a
    # millimetre-level bound (3 mm rms, 2 cm/s) is an order above the physics, nowhere near a
    # broken estimate (centimetres).
    s = calm.summary()
    assert calm.ok, calm.status
    assert s["height_estimate_rms_error"] < 0.003
    assert s["vertical_velocity_estimate_rms_error"] < 0.02
    assert s["max_distance_from_snapshot"] < 0.01


def test_scale_change_sign_convention(windy):
    # s > 0 when the camera is lower than at the snapshot (the image has expanded). The
    # reference is the current snapshot: the scenario re-takes it beyond |s| = 6 %.
    r = windy
    k = r.snapshot_index() + 1
    count = r.snapshot_count
    taken = np.flatnonzero(np.diff(count, prepend=0) > 0)  # frames where a snapshot was (re-)taken
    reference = taken[np.searchsorted(taken, np.arange(len(count)), side="right") - 1]
    dh = (r.height - r.height[np.maximum(reference, 0)])[k:]
    big = np.abs(dh) > 0.02
    assert big.sum() > 20
    assert np.mean(np.sign(r.scale_change[k:][big]) == -np.sign(dh[big])) > 0.95


def test_similarity_loom_option_gives_the_same_estimates_in_calm_air(calm):
    # flow_similarity: the frame-to-frame loom from one similarity fit per pair instead of a flow
    # field (the snapshot is a similarity either way). Catches: a loom from the fit with the
    # wrong sign or scale (the height estimate would then part from the flow-field run's).
    r = scenarios.snapshot_3d(seed=0, wind_enabled=False, duration=4.0, flow_similarity=True).run()
    assert r.ok, r.status
    s, base = r.summary(), calm.summary()
    assert s["height_estimate_rms_error"] < 0.003
    assert s["snapshot_position_rms_error"] < 0.005
    # Independent of how loom is measured, the height estimate agrees with the flow-field run.
    assert np.abs(r.height_estimate - calm.height_estimate).max() < 0.005
    assert base["height_estimate_rms_error"] < 0.003


def test_loop_loom_follows_the_true_loom(windy):
    # The loop measures loom and flow from the frame-to-frame field at pyramid level 2 (the
    # scenario's flow_field_level; ~1/12 of the full field's cost). Catches: a loom of the
    # wrong sign or scale (a level's px taken for source px would scale it), a frame lag, a
    # noisy loom (see loom_checks). Seeds 0 and 1: the gusts differ.
    assert windy.config["flow_field_level"] == -1  # auto: level 2 for the 400 px camera
    assert scenarios.snapshot_3d(seed=0).config.resolved_flow_field_level() == 2
    check_loom_follows_the_true_loom(windy)
    check_loom_follows_the_true_loom(scenarios.snapshot_3d(seed=1, duration=6.0).run())


def test_full_resolution_field_gives_the_same_estimates_in_calm_air(calm):
    # flow_field_level = 0: the loop's loom and flow from the full-resolution field, the cost
    # the level-2 field saves. Catches: a level-2 loom or flow off in scale or sign (the height
    # estimate and the hold would part from the full field's run).
    r = scenarios.snapshot_3d(seed=0, wind_enabled=False, duration=4.0, flow_field_level=0).run()
    assert r.ok, r.status
    assert calm.config["flow_field_level"] == -1 and r.config["flow_field_level"] == 0
    # (seed 0: 0.23 mm apart, loom 2e-4 a frame at most)
    assert np.abs(r.height_estimate - calm.height_estimate).max() < 0.001
    assert np.nanmax(np.abs(r.loom - calm.loom)) / r.config["frame_rate"] < 5e-4
    assert r.summary()["height_estimate_rms_error"] < 0.003


def test_flow_field_level_setting_is_checked_and_auto_follows_the_camera():
    assert sh.ClosedLoopConfig().flow_field_level == 0  # the full field unless asked
    for bad in (-2, 5):
        with pytest.raises(ValueError, match="flow_field_level"):
            scenarios.snapshot_3d(seed=0, flow_field_level=bad).build()
    # a level whose image is smaller than its patch and shifts (level 4: an 8 px patch and
    # 1 px shifts; a 170 px camera's level 4 is 8 px, a 200 px camera's 10 px: fits)
    with pytest.raises(ValueError, match="flow_field_level"):
        scenarios.snapshot_3d(seed=0, resolution=170, flow_field_level=4).build()
    scenarios.snapshot_3d(seed=0, resolution=200, flow_field_level=4).build()
    # a paper-mode flow has no pyramid
    s = scenarios.snapshot_3d(seed=0, flow_field_level=1)
    s.config.flow = sh._core.I2AParams.paper()
    with pytest.raises(ValueError, match="flow_field_level"):
        s.build()
    s.config.flow_field_level = -1
    assert s.config.resolved_flow_field_level() == 0
    # Auto: the coarsest level keeping >= 80 px a side and the 32 px prefilter >= 8 px of the
    # level. A 200 px camera's level 2 (42 px) biases the loom by 1e-4 a frame (4 mm/s of
    # climb rate; level 1: 0.4e-4, the full field 0.1e-4).
    for resolution, level in [(400, 2), (200, 1), (180, 0), (800, 2)]:
        c = scenarios.snapshot_3d(seed=0, resolution=resolution).config
        assert c.flow_field_level == -1 and c.resolved_flow_field_level() == level, resolution
    c = scenarios.snapshot_3d(seed=0, flow_field_level=3).config
    assert c.resolved_flow_field_level() == 3


def test_resnapshot_on_scale_keeps_the_height_estimate_through_a_30_percent_climb():
    # Catches: a scale registration pushed past its range (beyond ~12 % it loses lock and the
    # height estimate runs away) and a re-take that jumps the estimate. Calm air, the height
    # reference climbs 1.0 -> 1.3 m at 0.3 m/s: with resnapshot_scale = 0.06 the snapshot is
    # re-taken each time |s| passes 6 % (at least 30 % / 6 % - 1 = 4 times), and the estimate
    # follows truth within the 2 cm rms bound through every re-take (each carries the filter's
    # error on as the new Z0). Checked by hand: resnapshot_scale = 0 loses the estimate
    # (0.83 m rms, and the loop diverges; fails).
    s = scenarios.snapshot_3d(seed=0, wind_enabled=False, duration=4.0, climb_rate=0.3)
    s.config.events = [sh.Event(0.5, sh.EventKind.height_target, 1.3)]
    r = s.run()
    assert r.ok, r.status
    assert r.height[-1] == pytest.approx(1.3, abs=0.02)
    assert r.snapshot_count[-1] >= 5
    err = r.height_estimate - r.height
    assert np.isfinite(err).all()
    assert np.sqrt(np.mean(err**2)) < 0.02
    assert np.abs(np.diff(r.height_estimate)).max() < 0.01  # no jump at a re-take (climb: 6 mm/frame)
