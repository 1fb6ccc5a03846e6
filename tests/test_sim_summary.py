"""SimResult.summary() on synthetic results with known NaN patterns (no simulation): each
estimate's finite fraction over its window, error metrics NaN when a sample is missing and
equal to the analytic value when all are present; strict JSON (NaN -> null) for everything
written as JSON, including the CLI's summary.json."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

from snaphover import cli
from snaphover.results import SimResult, dumps_json, json_safe

FPS = 50.0
N = 100          # frames 0..99
K = 20           # snapshot frame (t = 0.4 s)


def strict_loads(text: str):
    """json.loads that rejects the non-standard NaN / Infinity / -Infinity tokens."""
    def reject(token):
        raise ValueError(f"non-standard JSON constant {token!r}")
    return json.loads(text, parse_constant=reject)


def make(config=None, snapshot_time=K / FPS, **override):
    """A hover at 1 m with known estimate errors; ``override`` replaces arrays."""
    t = np.arange(N) / FPS
    position = np.zeros((N, 3))
    position[:, 0] = 0.01 * t                      # drifting north at 1 cm/s
    position[:, 2] = -1.0
    velocity = np.zeros((N, 3))
    velocity[:, 0] = 0.01
    euler = np.zeros((N, 3))
    truth = position[:, :2] - position[K, :2]
    snapshot_position = np.full((N, 2), np.nan)
    snapshot_position[K:] = truth[K:] + np.array([0.003, 0.004])    # 5 mm off, every frame
    flow_velocity = np.tile([0.01, 0.0], (N, 1))
    flow_velocity[0] = np.nan                      # no frame pair yet at frame 0
    # Height error +-2 cm alternating: rms exactly 0.02 m. Climb-rate error 0.03 sin(2 pi j / 4):
    # the mean of sin^2 over whole periods of 4 samples is exactly 1/2, so rms = 0.03 / sqrt(2).
    j = np.arange(N)
    height_estimate = 1.0 + 0.02 * np.where(j % 2, 1.0, -1.0)
    vertical_velocity_estimate = 0.03 * np.sin(2 * np.pi * j / 4)
    arrays = dict(t=t, position=position, velocity=velocity, euler=euler,
                  snapshot_position=snapshot_position, flow_velocity=flow_velocity,
                  velocity_estimate=flow_velocity.copy(), height_estimate=height_estimate,
                  vertical_velocity_estimate=vertical_velocity_estimate)
    arrays.update(override)
    return SimResult(arrays, scenario="synthetic", snapshot_time=snapshot_time, config=config)


def test_all_present_gives_analytic_errors_and_full_fractions():
    s = make().summary()
    assert s["snapshot_position_finite_fraction"] == 1.0       # NaN before frame K is outside the window
    assert s["flow_velocity_finite_fraction"] == 1.0           # frame 0 is outside the window
    assert s["velocity_estimate_finite_fraction"] == 1.0
    assert s["height_estimate_finite_fraction"] == 1.0
    assert s["vertical_velocity_estimate_finite_fraction"] == 1.0
    assert s["snapshot_position_rms_error"] == pytest.approx(0.005, rel=1e-12)
    assert s["snapshot_position_max_error"] == pytest.approx(0.005, rel=1e-12)
    assert s["height_estimate_rms_error"] == pytest.approx(0.02, rel=1e-12)
    assert s["vertical_velocity_estimate_rms_error"] == pytest.approx(0.03 / math.sqrt(2), rel=1e-12)
    assert s["height_estimate_error_at_snapshot"] == pytest.approx(-0.02)   # frame K = 20 is even
    assert s["height_estimate_error_at_snapshot_relative"] == pytest.approx(-0.02)
    assert s["max_distance_from_snapshot"] == pytest.approx(0.01 * (N - 1 - K) / FPS)
    # Quantities this result does not carry, or does not estimate, are NaN (not applicable).
    for name in ("loom", "scale_change", "integrated_height"):
        assert math.isnan(s[f"{name}_finite_fraction"]), name


def test_missing_samples_give_fractions_and_nan_metrics():
    base = make()
    snap = base.snapshot_position.copy()
    snap[[30, 31, 50, 70, 71, 72, 90, 99]] = np.nan          # 8 of the 80 frames K..99
    flow = base.flow_velocity.copy()
    flow[10, 1] = np.nan                                     # one component is enough to miss
    flow[11] = np.nan                                        # 2 of the 99 frames 1..99
    height = base.height_estimate.copy()
    height[[K, 40, 41]] = np.nan                             # 3 of 100 frames, one at the snapshot
    climb = base.vertical_velocity_estimate.copy()
    climb[5] = np.inf                                        # inf is as missing as NaN
    s = make(snapshot_position=snap, flow_velocity=flow, height_estimate=height,
             vertical_velocity_estimate=climb).summary()
    assert s["snapshot_position_finite_fraction"] == (80 - 8) / 80
    assert s["flow_velocity_finite_fraction"] == (99 - 2) / 99
    assert s["height_estimate_finite_fraction"] == (100 - 3) / 100
    assert s["vertical_velocity_estimate_finite_fraction"] == (100 - 1) / 100
    for key in ("snapshot_position_rms_error", "snapshot_position_max_error", "height_estimate_rms_error",
                "vertical_velocity_estimate_rms_error", "height_estimate_error_at_snapshot",
                "height_estimate_error_at_snapshot_relative"):
        assert math.isnan(s[key]), key
    # The truth metrics do not depend on the estimates.
    assert s["max_distance_from_snapshot"] == pytest.approx(0.01 * (N - 1 - K) / FPS)
    assert s["height_range"] == 0.0


def test_a_single_missing_sample_makes_the_rms_missing():
    snap = make().snapshot_position.copy()
    snap[N - 1] = np.nan
    s = make(snapshot_position=snap).summary()
    assert s["snapshot_position_finite_fraction"] == 79 / 80
    assert math.isnan(s["snapshot_position_rms_error"]) and math.isnan(s["snapshot_position_max_error"])


def test_windows_follow_the_config():
    lost = np.full(N, np.nan)
    # Config says the height is estimated (3D snapshot): an all-NaN estimate is lost, fraction 0.
    s = make(config={"height_source": "snapshot", "camera_enabled": True},
             height_estimate=lost, vertical_velocity_estimate=lost, loom=lost, scale_change=lost).summary()
    assert s["height_estimate_finite_fraction"] == 0.0
    assert s["vertical_velocity_estimate_finite_fraction"] == 0.0
    assert s["loom_finite_fraction"] == 0.0
    assert s["scale_change_finite_fraction"] == 0.0
    assert math.isnan(s["height_estimate_rms_error"])
    assert math.isnan(s["integrated_height_finite_fraction"])   # not a bootstrap run
    # Height from a sensor (2D): the filter does not run, its channels do not apply.
    s = make(config={"height_source": "truth"}, height_estimate=lost, vertical_velocity_estimate=lost).summary()
    assert math.isnan(s["height_estimate_finite_fraction"]) and math.isnan(s["height_estimate_rms_error"])
    # Without the config key, an all-NaN channel is read as not estimated.
    s = make(height_estimate=lost).summary()
    assert math.isnan(s["height_estimate_finite_fraction"])
    # Camera off: the flow is not estimated even if the array is there.
    s = make(config={"camera_enabled": False}).summary()
    assert math.isnan(s["flow_velocity_finite_fraction"])
    # Bootstrap: integrated height over every frame.
    integrated = np.ones(N)
    integrated[:4] = np.nan
    r = make(config={"height_source": "bootstrap"}, integrated_height=integrated)
    assert r.summary()["integrated_height_finite_fraction"] == (N - 4) / N
    assert r.estimate_window("integrated_height") == slice(0, N)
    assert r.estimate_window("snapshot_position") == slice(K, N)
    assert r.estimate_window("flow_velocity") == slice(1, N)
    with pytest.raises(ValueError, match="no estimate window"):
        r.estimate_window("rotor_speed")


def test_no_snapshot_means_no_snapshot_metrics():
    s = make(snapshot_time=math.nan, snapshot_position=np.full((N, 2), np.nan)).summary()
    for key in ("snapshot_position_finite_fraction", "snapshot_position_rms_error", "snapshot_position_max_error",
                "max_distance_from_snapshot", "height_range_after_snapshot", "height_estimate_error_at_snapshot"):
        assert math.isnan(s[key]), key
    assert s["height_estimate_rms_error"] == pytest.approx(0.02)


def test_non_finite_truth_makes_ranges_missing():
    position = make().position.copy()
    position[-1] = np.nan                                    # e.g. the last row of a diverged run
    s = make(position=position).summary()
    assert math.isnan(s["height_range"]) and math.isnan(s["height_range_after_snapshot"])
    assert math.isnan(s["max_distance_from_snapshot"])
    euler = make().euler.copy()
    euler[3, 2] = np.nan
    assert math.isnan(make(euler=euler).summary()["heading_range_deg"])


def test_json_safe_and_dumps_json_are_strict():
    value = {
        "nan": math.nan, "inf": math.inf, "ninf": -math.inf, "np_nan": np.float64("nan"),
        "f32_inf": np.float32("inf"), "ok": 1.5, "int": np.int64(3), "bool": np.bool_(True),
        "array": np.array([[1.0, np.nan], [np.inf, 2.0]]), "tuple": (1, math.nan), 7: "int key",
        "complex": 1 + 2j, "none": None, "nested": {"deeper": [math.nan, {"x": np.nan}]},
    }
    text = dumps_json(value, indent=2)
    back = strict_loads(text)
    assert back == json_safe(value)
    assert back["nan"] is None and back["inf"] is None and back["ninf"] is None and back["np_nan"] is None
    assert back["f32_inf"] is None and back["ok"] == 1.5 and back["int"] == 3 and back["bool"] is True
    assert back["array"] == [[1.0, None], [None, 2.0]] and back["tuple"] == [1, None]
    assert back["7"] == "int key" and back["complex"] == [1.0, 2.0]
    assert back["nested"] == {"deeper": [None, {"x": None}]}
    with pytest.raises(ValueError):
        strict_loads(json.dumps({"x": math.nan}))           # the parser used here is strict
    # A summary with missing metrics is strict JSON, the missing ones null.
    summary = make(config={"height_source": "truth"}).summary()
    back = strict_loads(dumps_json(summary))
    assert back["height_estimate_rms_error"] is None and back["loom_finite_fraction"] is None
    assert back["snapshot_position_rms_error"] == pytest.approx(0.005)


def test_saved_config_is_strict_json(tmp_path):
    r = make(config={"w20": 5.0, "limit": math.inf, "bad": np.nan, "v": np.array([1.0, np.nan])})
    path = r.save(tmp_path / "telemetry.npz")
    with np.load(path, allow_pickle=False) as npz:
        config = strict_loads(str(npz["config_json"]))
    assert config == {"w20": 5.0, "limit": None, "bad": None, "v": [1.0, None]}
    assert SimResult.load(path).config == config


def test_cli_summary_json_is_strict(tmp_path):
    # A short 2D run: it does not estimate the height, so its height metrics are missing and
    # must be written as null.
    out = tmp_path / "run"
    code = cli.main(["run", "snapshot-2d", "--out", str(out), "--quiet", "--no-figures",
                     "--set", "duration=1.0", "--set", "snapshot_time=0.5"])
    result = SimResult.load(out / "telemetry.npz")
    assert code == (0 if result.ok else 1)
    text = (out / "summary.json").read_text()
    summary = strict_loads(text)
    assert "NaN" not in text and "Infinity" not in text
    assert summary["height_estimate_rms_error"] is None
    assert summary["height_estimate_finite_fraction"] is None
    expected = json_safe(result.summary())
    timing = summary.pop("timing")
    assert isinstance(timing, dict) and "render" in timing
    assert summary.keys() == expected.keys()
    for key, value in expected.items():
        if isinstance(value, float):
            assert summary[key] == pytest.approx(value, rel=1e-12), key
        else:
            assert summary[key] == value, key


def test_cli_linearize_json_is_strict(capsys):
    assert cli.main(["linearize", "--json"]) == 0
    report = strict_loads(capsys.readouterr().out)
    assert report["longitudinal"]["states"] == ["u", "q", "theta", "a"]
