"""SimResult (named arrays, .npz round trip, summary metrics) and the paper's figures, on a
synthetic result whose metrics are known in closed form."""
from __future__ import annotations

import math

import numpy as np
import pytest

import snaphover as sh
from snaphover import plotting
from snaphover.results import SimResult


def synthetic(n=501, fps=50.0):
    t = np.arange(n) / fps
    speed = 2.0 * np.exp(-t / 0.5)                      # 2 m/s decaying with tau = 0.5 s
    x = 2.0 * 0.5 * (1 - np.exp(-t / 0.5))
    position = np.stack([x, np.zeros(n), -(1.0 + 0.05 * np.sin(t))], axis=1)
    velocity = np.stack([speed, np.zeros(n), -0.05 * np.cos(t)], axis=1)
    euler = np.zeros((n, 3))
    euler[:, 2] = np.radians(3.0) * np.sin(t)             # yaw range 6 deg over >= pi s
    snap_t = 3.0
    k = int(round(snap_t * fps))
    snapshot_position = np.full((n, 2), np.nan)
    snapshot_position[k:] = position[k:, :2] - position[k, :2] + np.array([0.01, 0.0])
    height_estimate = -position[:, 2] + 0.02
    arrays = dict(
        t=t, position=position, velocity=velocity, euler=euler,
        flow_velocity=velocity[:, :2], flow_px=np.zeros((n, 2)),
        snapshot_position=snapshot_position, snapshot_displacement_px=np.nan_to_num(snapshot_position) * 300,
        height_estimate=height_estimate, vertical_velocity_estimate=-velocity[:, 2],
        loom=np.zeros(n), rotor_speed=np.full(n, 300.0),
        dyn_t=np.arange(10) * 1e-3, dyn_position=np.zeros((10, 3)),
    )
    return SimResult(arrays, status="ok", scenario="snapshot-2d", snapshot_time=snap_t, seed=7,
                     config={"duration": 10.0, "nested": {"w20": 5.0}})


def test_fields_and_summary():
    r = synthetic()
    assert r.position is r["position"] and "dyn_t" in r and r.ok
    assert not r.position.flags.writeable
    s = r.summary()
    assert s["speed_at_1s"] == pytest.approx(2.0 * math.exp(-2.0), rel=1e-3)
    assert s["time_speed_below_1"] == pytest.approx(0.5 * math.log(2.0), abs=0.02)
    assert s["heading_range_deg"] == pytest.approx(6.0, rel=1e-3)
    assert s["height_range"] == pytest.approx(0.1, rel=1e-3)
    assert s["snapshot_position_rms_error"] == pytest.approx(0.01)
    assert s["height_estimate_rms_error"] == pytest.approx(0.02)
    assert s["vertical_velocity_estimate_rms_error"] == pytest.approx(0.0, abs=1e-12)
    assert s["height_estimate_error_at_snapshot"] == pytest.approx(0.02)
    assert r.snapshot_index() == 150
    assert np.isnan(r.snapshot_truth()[149]).all() and (r.snapshot_truth()[150] == 0).all()


def test_save_load_round_trip(tmp_path):
    r = synthetic()
    path = r.save(tmp_path / "telemetry")
    assert path.name == "telemetry.npz"
    back = sh.SimResult.load(path)
    assert set(back) == set(r)
    for name in r:
        np.testing.assert_array_equal(back[name], r[name])
    assert (back.status, back.scenario, back.snapshot_time, back.seed) == ("ok", "snapshot-2d", 3.0, 7)
    assert back.config == {"duration": 10.0, "nested": {"w20": 5.0}}


def test_bad_input_is_rejected():
    with pytest.raises(ValueError, match="'position' has 3 rows"):
        SimResult({"t": np.zeros(4), "position": np.zeros((3, 3))})
    with pytest.raises(ValueError, match="reserved"):
        SimResult({"t": np.zeros(4), "status": np.zeros(4)})
    with pytest.raises(AttributeError, match="no field 'nope'"):
        _ = synthetic().nope


def test_figures_have_labelled_axes(tmp_path):
    r = synthetic()
    figs = plotting.figures(r)
    assert {"flow_and_snapshot", "position_and_velocity", "snapshot_vs_truth", "height_estimates"} <= set(figs)
    for name, fig in figs.items():
        for ax in fig.axes:
            assert "(" in ax.get_ylabel(), (name, ax.get_ylabel())   # a unit in parentheses
        assert fig.axes[-1].get_xlabel() == "Time (s)"
    paths = plotting.save_figures(r, tmp_path)
    assert all(p.stat().st_size > 5000 for p in paths.values())
    assert plotting.takeoff(r).axes[0].get_ylabel() == "Height (m)"
