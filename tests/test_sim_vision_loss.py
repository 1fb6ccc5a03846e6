"""A run that loses vision says so, with the cause, whether it stops or flies on.

Before: with ``max_vision_gap = 0`` (the only way to fly on) a run over a textureless ground
ended "ok" and nothing in ``summary()`` said that vision never worked; the stop message gave no
cause. Now ``vision_lost_action = "continue"`` flies on and the final status reads
"ok; vision lost at t = ... s: <cause>; ... s without a vision estimate ...", ``result.ok`` is
False and ``summary()`` has ``vision_lost_at`` and ``vision_lost_time``.

The expectations are the frame arithmetic of the rule, not numbers from a run: at 50 Hz the
first frame whose gap since the last valid measurement exceeds 0.5 s is 0.52 s after it, and
every frame of the gap counts one frame period.
"""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

import snaphover as sh
from snaphover import scenarios

FLAT = np.full((512, 512), 100, np.uint8)
PERIOD = 1.0 / 50.0


def _dropout(start: float, seconds: float):
    return [sh.Event(start, sh.EventKind.camera_dropout, seconds)]


@pytest.mark.parametrize("texture", [FLAT, np.full((1, 1), 100, np.uint8)], ids=["flat", "1x1"])
def test_flying_on_over_a_textureless_ground_reports_the_loss(texture):
    # Catches: a continuing run that says "ok" (or result.ok True) after vision never worked, a
    # loss missing from summary(), a lost time that counts a part of the gap only.
    s = scenarios.snapshot_2d(seed=1, duration=2.0, texture=texture, vision_lost_action="continue")
    r = s.run()
    assert len(r.t) == 100, "the run flew on to its end"
    assert r.status.startswith("ok; vision lost at t = 0.520 s: no texture (a uniform image"), r.status
    assert not r.ok
    assert r.vision_lost_at == pytest.approx(0.52, abs=1e-12)
    # The frames 1..99 without a measurement (the start counts as a known estimate); the last
    # frame's vision_gap telemetry (a second way of counting) says the same.
    assert r.vision_lost_time == pytest.approx(99 * PERIOD, abs=1e-9)
    assert r["vision_gap"][-1] == pytest.approx(r.vision_lost_time, abs=1e-9)
    assert "1.980 s without a vision estimate in 1 loss" in r.status
    summary = r.summary()
    assert summary["vision_lost_at"] == r.vision_lost_at and summary["vision_lost_time"] == r.vision_lost_time
    # And it survives a save and load.
    assert json.loads(sh.results.dumps_json(summary))["vision_lost_time"] == pytest.approx(1.98)


def test_stopping_says_the_cause(tmp_path):
    # Catches: a stop message without its cause.
    r = scenarios.snapshot_2d(duration=2.0, texture=FLAT).run()
    assert r.status.startswith("vision lost at t = 0.520 s: no texture"), r.status
    assert r.vision_lost_at == pytest.approx(0.52, abs=1e-12)
    loaded = sh.SimResult.load(r.save(tmp_path / "r.npz"))
    assert loaded.vision_lost_at == r.vision_lost_at and loaded.vision_lost_time == r.vision_lost_time


def test_a_long_camera_dropout_is_a_loss_with_its_cause():
    # 0.8 s of dropped frames from t = 1 s on grass: the last measured frame is 0.98 s, the gap
    # passes 0.5 s at the frame of 1.50 s; it spans the 40 dropped frames and the first frame
    # after, whose flow pair spans the dropout (snapshot at 3 s: none yet), 41 frames = 0.82 s.
    # Catches: a dropout loss reported as "no texture", a wrong lost time, a second loss.
    s = scenarios.snapshot_2d(seed=0, duration=2.5, vision_lost_action="continue")
    s.config.events = _dropout(1.0, 0.8)
    r = s.run()
    assert r.status.startswith("ok; vision lost at t = 1.500 s: no camera frames (a dropout)"), r.status
    assert r.vision_lost_time == pytest.approx(41 * PERIOD, abs=1e-9)
    assert "in 1 loss" in r.status
    s.set("vision_lost_action", "stop")
    r = s.run()
    assert r.status.startswith("vision lost at t = 1.500 s: no camera frames (a dropout)"), r.status


def test_a_gap_within_max_vision_gap_is_no_loss():
    # 0.3 s of dropped frames (< 0.5 s): ok, nothing lost, vision_lost_at missing (NaN, JSON null).
    # Catches: short gaps counted as losses.
    s = scenarios.snapshot_2d(seed=0, duration=2.0)
    s.config.events = _dropout(1.0, 0.3)
    r = s.run()
    assert r.status == "ok" and r.ok
    assert r.vision_lost_time == 0.0 and math.isnan(r.vision_lost_at)
    assert json.loads(sh.results.dumps_json(r.summary()))["vision_lost_at"] is None
    # The gap itself is in the telemetry: 16 frames (1.00 .. 1.30, the last one's flow spanning it).
    assert np.nanmax(r["vision_gap"]) == pytest.approx(16 * PERIOD, abs=1e-9)


def test_a_truth_fed_run_has_no_vision_loss_metric():
    # Not vision-fed: the metric does not apply (NaN), the gap telemetry is NaN.
    r = scenarios.snapshot_2d(duration=0.4, horizontal_source="truth", texture=FLAT).run()
    assert r.ok and math.isnan(r.vision_lost_time) and np.isnan(r["vision_gap"]).all()


@pytest.mark.parametrize("gap", [0.0, -1.0, float("inf"), float("nan")])
def test_max_vision_gap_must_be_positive(gap):
    # 0 used to mean "never"; flying on is now vision_lost_action = "continue".
    with pytest.raises(ValueError, match="max_vision_gap.*vision_lost_action"):
        scenarios.snapshot_2d(duration=0.1, max_vision_gap=gap).build()


def test_vision_lost_action_takes_its_names_only():
    with pytest.raises(ValueError, match="vision_lost_action must be one of"):
        scenarios.snapshot_2d(vision_lost_action="ignore")


@pytest.mark.parametrize("settings, cause", [
    ({"flow.min_gradient": 1e12}, "no valid flow (no snapshot yet)"),
    ({"flow.min_gradient": 1e12, "snapshot.min_gradient": 1e12, "snapshot_time": 0.0},
     "no valid flow and no valid snapshot registration"),
])
def test_a_textured_ground_that_gives_no_measurement_says_which_failed(settings, cause):
    # Grass, but validity thresholds no gradient can pass: the image has texture, so the cause
    # is the measurement, not "no texture". Catches: every loss blamed on the texture.
    r = scenarios.snapshot_2d(duration=1.0, **settings).run()
    assert r.status.startswith(f"vision lost at t = 0.520 s: {cause};"), r.status


def test_from_a_million_metres_up_the_ground_has_no_texture():
    # The third case: the mipmapped ground averages to one gray level. Catches: a
    # uniform image reported as a failed measurement instead of "no texture".
    r = scenarios.snapshot_2d(duration=1.0, initial_height=1e6, height_target=1e6, assumed_height=1e6).run()
    assert r.status.startswith("vision lost at t = 0.520 s: no texture (a uniform image"), r.status
