"""`snaphover run`: writes telemetry.npz, summary.json and the figures; --set overrides."""
from __future__ import annotations

import json

import numpy as np
import pytest

import snaphover as sh
from snaphover import cli


def test_run_writes_telemetry_summary_and_figures(tmp_path, capsys):
    out = tmp_path / "run"
    code = cli.main(["run", "snapshot-2d", "--seed", "2", "--out", str(out), "--quiet",
                     "--set", "duration=1.2", "--set", "snapshot_time=0.6", "--set", "w20=2.0"])
    assert code == 0
    result = sh.SimResult.load(out / "telemetry.npz")
    assert result.seed == 2 and result.ok and len(result.t) == 60
    assert result.snapshot_time == pytest.approx(0.6)
    assert result.config["wind"]["w20"] == 2.0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["scenario"] == "snapshot-2d" and summary["frames"] == 60
    assert summary["speed_at_1s"] == pytest.approx(result.summary()["speed_at_1s"])
    assert "render" in summary["timing"]
    pngs = sorted(p.name for p in out.glob("*.png"))
    assert "snapshot_vs_truth.png" in pngs and "flow_and_snapshot.png" in pngs
    assert "snapshot-2d: ok" in capsys.readouterr().out


def test_bad_settings_are_reported(tmp_path, capsys):
    # A user's mistake: one line on stderr, exit status 2 (tests/test_cli_safety.py has the rest).
    assert cli.main(["run", "takeoff", "--out", str(tmp_path), "--set", "wind.gust=3"]) == 2
    assert "unknown setting 'wind.gust'" in capsys.readouterr().err
    # Values the C++ configuration rejects are reported the same way, before anything is written.
    assert cli.main(["run", "snapshot-2d", "--out", str(tmp_path / "bad"), "--set", "velocity_filter.gain=2"]) == 2
    assert "velocity_filter.gain must be in [0, 1], got 2" in capsys.readouterr().err
    assert not (tmp_path / "bad").exists()
    assert cli.main(["run", "takeoff", "--out", str(tmp_path), "--set", "duration"]) == 2
    assert "KEY=VALUE" in capsys.readouterr().err
    assert cli.main(["run", "hover-4d"]) == 2


def test_progress_bar_and_python_events(capsys):
    # A snapshot taken from Python between chunks of frames, and the progress bar.
    s = sh.scenarios.snapshot_2d(duration=1.0, snapshot_trigger="never", wind_enabled=False)
    taken = []

    def callback(loop):
        if loop.time >= 0.5 and not loop.has_snapshot:
            loop.take_snapshot()
            taken.append(loop.time)

    r = s.run(progress=True, chunk_frames=5, callback=callback)
    assert r.ok and taken == [0.5]
    assert r.snapshot_time == pytest.approx(0.5)
    assert np.isnan(r.snapshot_position[:25]).all() and np.isfinite(r.snapshot_position[25:]).all()
    assert "frame" in capsys.readouterr().err


def test_runs_in_threads_match_sequential_runs():
    # run() releases the GIL and every loop owns its renderer: a sweep over threads gives the
    # same telemetry as running one after the other.
    from concurrent.futures import ThreadPoolExecutor

    def one(seed):
        return sh.scenarios.snapshot_2d(seed=seed, duration=0.6, snapshot_time=0.3).run()

    sequential = [one(seed) for seed in (1, 2)]
    with ThreadPoolExecutor(max_workers=2) as pool:
        threaded = list(pool.map(one, (1, 2)))
    for a, b in zip(sequential, threaded):
        for name in ("position", "flow_px", "snapshot_displacement_px", "dyn_command"):
            np.testing.assert_array_equal(a[name], b[name], err_msg=name)
