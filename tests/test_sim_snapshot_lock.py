"""The closed loop with the snapshot's lock check: dropped camera frames, a lost
snapshot, and what follows it (``snapshot_lost_action``)."""
from __future__ import annotations

import math

import numpy as np
import pytest

import snaphover as sh
from snaphover import scenarios

LOST = 2.0  # telemetry value of LockState.lost


def _dropout(start: float, seconds: float):
    return [sh.Event(start, sh.EventKind.camera_dropout, seconds)]


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_estimate_after_dropped_frames_is_right_again(seed):
    # 2D in W20 = 5 m/s gusts, 1.5 s of dropped camera frames from t = 5 s: the vehicle flies
    # on the IMU-aided velocity alone and moves 4-13 cm; the first frame after is a jump for the
    # warm start. From then on the estimate must be valid and meet the 1 cm rms bound. Catches:
    # a warm start into a wrong minimum kept (checked by hand: snapshot_lock.enabled = False,
    # seed 0: a wrong lock, 17.8 cm off for the rest of the run; fails), a dropout that does
    # not drop frames, and a loop that does not come back to the snapshot after the dropout.
    s = scenarios.snapshot_2d(seed=seed)
    s.config.events = _dropout(5.0, 1.5)
    s.config.max_vision_gap = 2.0  # the dropout is meant: it outlasts the default 0.5 s
    r = s.run()
    assert r.ok, r.status
    dropped = r["frame_dropped"] == 1.0
    assert dropped.sum() == round(1.5 * r.config["frame_rate"])
    assert (r.snapshot_valid[dropped] == 0).all() and np.isnan(r.snapshot_position[dropped]).all()
    after = r.t >= 6.5
    assert (r.snapshot_valid[after] == 1).all()
    # The first frame after has no flow: its pair with the last delivered frame spans 1.5 s,
    # not one frame (read as one frame it would be a velocity spike of ~5 m/s). Then flow again.
    # Checked by hand: with the pair kept across the dropout this fails on every seed.
    first = int(np.flatnonzero(dropped)[-1]) + 1
    assert r.flow_valid[first] == 0 and (r.flow_valid[first + 1:] == 1).all()
    err = np.hypot(*(r.snapshot_position[after] - r.snapshot_truth()[after]).T)
    assert math.sqrt(np.mean(err**2)) <= 0.01


def _drift_away(action: str):
    # Calm air, 2 m/s forward, the snapshot at 0.04 s and no position feedback: the vehicle
    # brakes on the flow over ~1.4 m, far more than the 400 px (~1.15 m) image: the overlap runs
    # out and the snapshot is lost within the first half metre or so.
    s = scenarios.snapshot_2d(seed=0, wind_enabled=False, duration=4.0, snapshot_time=0.04,
                              position_feedback_after_snapshot=False)
    s.config.snapshot_lost_action = getattr(sh.SnapshotLostAction, action)
    return s.run()


def test_lost_snapshot_holds_velocity_and_reports_missing_estimates():
    # hold_velocity: from the loss on the estimate is missing (NaN, so every error metric of the
    # run is NaN, not a smaller number), the loss is an event and counted, and the loop keeps
    # flying on the velocity (the run completes). Catches: a lost registration returned as a
    # number, and a loss that is not reported.
    r = _drift_away("hold_velocity")
    assert r.ok, r.status
    events = [e["event"] for e in r.snapshot_events()]
    assert events[:2] == ["taken", "lost"]
    lost_at = next(e["frame"] for e in r.snapshot_events() if e["event"] == "lost")
    assert r["snapshot_lock"][lost_at] == LOST
    assert np.isnan(r.snapshot_position[lost_at]).all()
    s = r.summary()
    assert s["snapshot_lost_frames"] > 0
    assert math.isnan(s["snapshot_position_rms_error"])
    assert s["snapshot_position_finite_fraction"] < 1.0
    assert r.snapshot_count[-1] == 1


def test_lost_snapshot_resnapshot_carries_the_estimate_on():
    # resnapshot: the frame of the loss becomes the new snapshot, its offset the last trusted
    # estimate carried on by the velocity; the estimate continues. Over ~1.4 m of travel the
    # final estimate must stay within 10 % of the distance (the fixed 1 m scale and one
    # frame of dead reckoning per re-take). Catches: a re-take that restarts the estimate at
    # zero (off by the whole distance) or none at all (NaN).
    r = _drift_away("resnapshot")
    assert r.ok, r.status
    events = [e["event"] for e in r.snapshot_events()]
    assert "lost" in events and "retaken" in events
    assert r.snapshot_count[-1] >= 2
    truth = r.snapshot_truth()[-1]
    assert np.isfinite(r.snapshot_position[-1]).all()
    assert np.hypot(*(r.snapshot_position[-1] - truth)) <= 0.1 * np.hypot(*truth)


def test_camera_dropout_refuses_a_negative_duration():
    s = scenarios.snapshot_2d(seed=0, duration=0.2)
    s.config.events = _dropout(0.1, -1.0)
    with pytest.raises(ValueError, match="dropout"):
        s.run()
