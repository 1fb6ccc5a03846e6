"""The acceptance bounds (docs/model.md § Acceptance bounds) for the three experiments, over
several seeds.

Every bound here is one of the acceptance bounds or the paper's, never a number taken from a
run: in W20 = 5 m/s gusts, for every seed, the 2D snapshot estimate within 1 cm rms of truth and
the vehicle within 8 cm of the snapshot point, the 3D height estimate within 2 cm rms, the
take-off height within 10 % at the snapshot, and every run completes; in calm air the paper's
2D numbers. ``scripts/paper_table.py`` runs seeds 0-9 of the same checks and reports the
height and heading swings beside truth-feedback runs; the suite runs SEEDS to stay quick.

Each test names the breakage it catches; each was checked by hand once (break it, watch it fail).
"""
from __future__ import annotations

import functools
import math

import numpy as np
import pytest

from snaphover import acceptance, scenarios

SEEDS = (0, 1, 2, 3)

@functools.lru_cache(maxsize=None)
def run(name: str, seed: int, calm: bool = False):
    overrides = {"wind_enabled": False} if calm else {}
    return scenarios.get(name, seed=seed, overrides=overrides).run()


# ---- every run completes ------------------------------------------------------------------
@pytest.mark.parametrize("name, seed", [(n, s) for n in ("snapshot-2d", "snapshot-3d", "takeoff") for s in SEEDS])
def test_every_run_completes(name, seed):
    # Catches: any divergence (an unstable gain, a sign error in a feedback path, a lost
    # estimate that the loop chases): the run then stops early with a readable status.
    # Checked by hand: roll kp = 5 (3D: attitude limit at 0.21 s), a wrong Z0 (3D
    # assumed_height = 1.2: attitude limit at 0.24 s), the paper's biased flow in the take-off
    # (ground contact at 4.2 s), and 3D without resnapshot_scale (seed 3 diverges) all fail.
    r = run(name, seed)
    assert r.ok, r.status
    assert r.t[-1] == pytest.approx(r.config["duration"] - 1.0 / r.config["frame_rate"])


# ---- 2D -----------------------------------------------------------------------------------
@pytest.mark.parametrize("seed", SEEDS)
def test_2d_snapshot_estimate_within_1cm_rms_and_vehicle_within_8cm(seed):
    # Catches: a wrong pixel-to-metre conversion (scale, axis or sign), a snapshot that loses
    # lock (missing samples make the rms NaN, and NaN fails), and position feedback that does
    # not hold. Checked by hand (seed 0): assumed_height = 1.5 gives 3.5 cm rms and 10 cm; x and
    # y kp = 0 drift 22 cm from the snapshot point; both fail.
    s = run("snapshot-2d", seed).summary()
    assert s["snapshot_position_finite_fraction"] == 1.0
    assert s["snapshot_position_rms_error"] <= acceptance.SNAPSHOT_RMS_2D          # within 1 cm rms of truth
    assert s["max_distance_from_snapshot"] <= acceptance.HOLD           # within 8 cm of the snapshot point


@pytest.mark.parametrize("seed", SEEDS)
def test_2d_optic_flow_damping_arrests_2_m_s_within_1_s(seed):
    # Catches: flow damping that never switches on or has the wrong sign or scale (the paper:
    # from 2 m/s to below 1 m/s within the first second). Checked by hand: velocity feedback
    # from t = 5 s leaves 1.86 m/s at 1 s (fails).
    s = run("snapshot-2d", seed).summary()
    assert s["initial_speed"] == pytest.approx(2.0)
    assert s["speed_at_1s"] < 1.0


def test_2d_calm_air_reproduces_the_paper():
    # Catches: flow damping too weak to brake (checked by hand: velocity feedback from t = 5 s,
    # 1.86 m/s at 1 s, fails) and a height or heading hold that misses the paper's numbers.
    # (With yaw kp = ki = 0 the heading still stays within 1.5 deg in calm air: the yaw
    # feedforward alone balances the braking's rotor-speed changes, so this test does not catch
    # that; the gust tests in test_control_closedloop.py and test_sim_truth.py do.)
    # The paper's 2D numbers (the acceptance bounds in calm air, docs/model.md § Acceptance bounds):
    # speed below 1 m/s at 1 s, height varying ~10 cm overall and ~2 cm during the snapshot
    # phase, heading < 4 deg. "~" is read as within a quarter: 12.5 cm and 2.5 cm.
    r = run("snapshot-2d", 0, calm=True)
    assert r.ok, r.status
    s = r.summary()
    assert s["speed_at_1s"] < 1.0
    assert s["height_range"] <= 0.125
    assert s["height_range_after_snapshot"] <= 0.025
    assert s["heading_range_deg"] < 4.0
    assert s["snapshot_position_rms_error"] <= acceptance.SNAPSHOT_RMS_2D


# ---- 3D -----------------------------------------------------------------------------------
@pytest.mark.parametrize("seed", SEEDS)
def test_3d_height_estimate_within_2cm_rms_and_follows_the_climb_rate(seed):
    # Catches: a wrong height scale or a height filter that the vision does not correct, and a
    # climb-rate estimate that is not estimated at all: a constant zero has an rms error equal
    # to the true climb rate's own rms, which the second bound refuses by construction (the
    # issue's example). Checked by hand: a wrong Z0 (assumed_height = 1.2) and alpha = beta = 0
    # with a 0.05 m/s^2 accelerometer bias both diverge (fail). (beta = 0 alone with an ideal
    # IMU stays at 1.7 cm over 10 s: the 2 cm bound does not catch that.) Also a re-take that
    # takes the filtered estimate (which lags a climb) as the new Z0 instead of the measured
    # range: checked by hand, seed 3 then accumulates 2.25 cm rms over 19 re-takes (fails).
    r = run("snapshot-3d", seed)
    s = r.summary()
    assert s["height_estimate_finite_fraction"] == 1.0
    assert s["height_estimate_rms_error"] <= acceptance.HEIGHT_RMS_3D             # within 2 cm rms
    climb = -r.velocity[:, 2]
    assert s["vertical_velocity_estimate_rms_error"] < 0.5 * math.sqrt(np.mean(climb**2))


# ---- take-off -----------------------------------------------------------------------------
@pytest.mark.parametrize("seed", SEEDS)
def test_takeoff_height_within_10_percent_at_the_snapshot(seed):
    # Catches: loom integrated with the wrong sign or scale (the integrated height then runs
    # away from the true one over the 0.85 m climb), and a snapshot that is never taken.
    # Checked by hand: the paper's single-step flow (loom ~2x too large) gives +145 % (fails).
    r = run("takeoff", seed)
    s = r.summary()
    assert math.isfinite(r.snapshot_time)
    assert abs(s["height_estimate_error_at_snapshot_relative"]) <= acceptance.TAKEOFF_HEIGHT_ERROR   # within 10 %
